import os
import re
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"


def write_variant(folder: Path, base: str = "single_muscle", name: str = "variant.yaml", **changes) -> Path:
    """A shipped scenario rewritten into `folder` with absolute model paths; `a__b=v` sets a.b
    (None drops it)."""
    data = yaml.safe_load((SCENARIOS / f"{base}.yaml").read_text())
    models, model = ROOT / "body" / "models", data["body"]["model"]
    data["body"]["model"] = str(
        next(p for p in (models / f"{model}.yaml", models / f"{model}.osim") if p.is_file())
    )
    if data.get("learning", {}).get("seeds"):
        data["learning"]["seeds"] = str(ROOT / "body" / "models" / data["learning"]["seeds"])
    for dotted, value in changes.items():
        node = data
        *parents, last = dotted.split("__")
        for p in parents:
            node = node.setdefault(p, {})
        if value is None:
            node.pop(last, None)
        else:
            node[last] = value
    path = Path(folder) / name
    path.write_text(yaml.safe_dump(data))
    return path


SEED_VARIATIONS = 2  # short_learning's: 12 seed presentations (10 designed, 2 varied), not the shipped 30


def short_learning(folder: Path, presentations: int = 12, name: str = "variant.yaml", **changes) -> Path:
    """reach_learning_2d at test size: trials of 1.5 s and 2 seed variations (the shipped 30 seed
    presentations would be most of a short run), then `presentations`; for what a run does
    (files, resume, determinism, faults), not for what its seeding lets it learn."""
    changes = {
        "learning__config__trial_max_s": 1.5,
        "learning__config__n_seed_variations": SEED_VARIATIONS,
        **changes,
    }
    return write_variant(
        folder, "reach_learning_2d", name, learning__presentations=presentations, duration=1.5, **changes
    )


@pytest.fixture(scope="module")
def small_planar(tmp_path_factory) -> Path:
    """reach_learning_2d at test size (`short_learning`), under its own file name, once per module."""
    return short_learning(tmp_path_factory.mktemp("scenario"), name="reach_learning_2d.yaml")


@pytest.fixture
def scenario_file(tmp_path):
    """Write a variant of a shipped scenario (dotted keys override) and return its path."""

    def make(base: str = "single_muscle", name: str = "variant.yaml", **changes):
        return write_variant(tmp_path, base, name, **changes)

    return make


@pytest.fixture
def endpoint():
    """A loopback endpoint on a free port, reserved for the whole test (cosim.endpoints.reserved_endpoint):
    a process the test starts later listens on it, and nothing else is given it meanwhile."""
    from cosim.endpoints import reserved_endpoint

    with reserved_endpoint("tcp/127.0.0.1:0") as ep:
        yield ep


def wait_listening(endpoint: str, proc: subprocess.Popen, timeout: float = 120.0) -> None:
    """Until the process listens on `endpoint` (a TCP connection is accepted), or fail."""
    import socket
    import time

    host, port = endpoint[4:].rsplit(":", 1)
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        assert proc.poll() is None, f"exited with code {proc.returncode} before listening on {endpoint}"
        try:
            socket.create_connection((host, int(port)), timeout=1.0).close()
            return
        except OSError:
            time.sleep(0.05)
    raise AssertionError(f"nothing listens on {endpoint} after {timeout} s")


def cosim(*args, timeout=120, cwd=None):
    """Run the CLI as a user would; returns (exit code, stdout, stderr)."""
    p = subprocess.run(
        [sys.executable, "-m", "cosim", *map(str, args)],
        capture_output=True,
        text=True,
        timeout=timeout,
        stdin=subprocess.DEVNULL,
        cwd=cwd,
    )
    return p.returncode, p.stdout, p.stderr


_BAR = re.compile(r"(\d+)/(\d+) \[")  # a tqdm progress bar's count: "1200/20000 ["


class Child:
    """A `cosim ...` process a test starts, its stderr read in the background (it can never block
    on a full pipe): the test waits on what it writes (a line, the progress bar's step count)
    with a deadline, instead of sleeping and hoping. Use in `with`: killed on the way out."""

    def __init__(self, *args):
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "cosim", *map(str, args)],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
        )
        self._text, self._ended = "", False
        self._cond = threading.Condition()
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self) -> None:
        fd = self.proc.stderr.fileno()
        while chunk := os.read(fd, 65536):
            with self._cond:
                self._text += chunk.decode("utf-8", "replace")
                self._cond.notify_all()
        with self._cond:
            self._ended = True
            self._cond.notify_all()

    def wait_for(self, pattern: str, timeout: float = 120.0) -> re.Match:
        """The first match of `pattern` in what the process wrote, once it is there."""
        with self._cond:
            self._cond.wait_for(lambda: re.search(pattern, self._text) or self._ended, timeout)
            m = re.search(pattern, self._text)
        assert m, f"not written within {timeout} s: {pattern!r}; the process wrote: {self._text[-2000:]!r}"
        return m

    def wait_steps(self, n: int, timeout: float = 120.0) -> None:
        """Until its progress bar shows at least `n` steps done."""
        with self._cond:
            ok = self._cond.wait_for(lambda: self._steps() >= n or self._ended, timeout)
        assert ok and self._steps() >= n, f"fewer than {n} steps within {timeout} s: {self._text[-2000:]!r}"

    def _steps(self) -> int:
        return max((int(m.group(1)) for m in _BAR.finditer(self._text)), default=0)

    def finish(self, timeout: float = 120.0) -> tuple[int, str]:
        """Its exit code and everything it wrote to stderr."""
        code = self.proc.wait(timeout=timeout)
        self._reader.join(timeout)
        return code, self._text

    def lines(self) -> list[str]:
        """What it wrote, without the progress bar's redraws."""
        return [x for x in re.split(r"[\r\n]", self._text) if x.strip() and not _BAR.search(x)]

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
        self.proc.wait()


def read_rrd(path) -> dict[str, dict]:
    """What a .rrd holds (rerun.chunk.RrdReader), by entity path: {'static': {component: its last
    value}, 'times': sim_time of each row (s, sorted), 'data': {component: the rows' values}}."""
    import rerun.chunk as rc

    out: dict[str, dict] = {}
    for chunk in rc.RrdReader(str(path)).stream().to_chunks():
        e = out.setdefault(chunk.entity_path.lstrip("/"), {"static": {}, "times": [], "data": {}})
        rb = chunk.to_record_batch()
        components = [n for n in rb.schema.names if ":" in n and not n.startswith("rerun.")]
        if chunk.is_static:
            e["static"].update({n: rb.column(n).to_pylist()[-1] for n in components})
            continue
        e["times"] += (rb.column("sim_time").to_numpy().astype("int64") / 1e9).tolist()
        for n in components:
            e["data"].setdefault(n, []).extend(rb.column(n).to_pylist())
    for e in out.values():
        order = np.argsort(e["times"], kind="stable")
        e["times"] = np.asarray(e["times"])[order]
        e["data"] = {n: [v[k] for k in order] for n, v in e["data"].items()}
    return out
