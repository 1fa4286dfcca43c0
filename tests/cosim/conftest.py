import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"


def write_variant(folder: Path, base: str = "single_muscle", name: str = "variant.yaml", **changes) -> Path:
    """A shipped scenario rewritten into `folder` with absolute model paths; `a__b=v` sets a.b
    (None drops it)."""
    data = yaml.safe_load((SCENARIOS / f"{base}.yaml").read_text())
    data["body"]["model"] = str(ROOT / "body" / "models" / f"{data['body']['model']}.yaml")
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


@pytest.fixture
def scenario_file(tmp_path):
    """Write a variant of a shipped scenario (dotted keys override) and return its path."""

    def make(base: str = "single_muscle", name: str = "variant.yaml", **changes):
        return write_variant(tmp_path, base, name, **changes)

    return make


@pytest.fixture
def endpoint():
    """A loopback endpoint on a free port, reserved for the whole test (cosim.master.reserved_endpoint):
    a process the test starts later listens on it, and nothing else is given it meanwhile."""
    from cosim.master import reserved_endpoint

    with reserved_endpoint("tcp/127.0.0.1:0") as ep:
        yield ep


def cosim(*args, timeout=120, cwd=None):
    """Run the CLI as a user would; returns (exit code, stdout, stderr)."""
    p = subprocess.run([sys.executable, "-m", "cosim", *map(str, args)], capture_output=True, text=True,
                       timeout=timeout, stdin=subprocess.DEVNULL, cwd=cwd)
    return p.returncode, p.stdout, p.stderr
