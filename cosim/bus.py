"""The zenoh bus: participants in other processes, reached by one query per step.

Peer mode, scouting off, explicit endpoints: the master listens, hosts connect. Keys are
`cosim/<run key>/<participant>`. A message is one op byte then its body:
  I + JSON (init) · S + int64 step + int32 flags + float64 values (step) · F (finish: end-of-run
  figures as JSON) · J + JSON (a request, e.g. a trial) · C (close) · P (ping).
A reply is O + body, or E + UTF-8 error text. Everything but steps is a zenoh query on the
participant's key, answered on the host's main thread. Steps, the hot path, are published on
`<key>/step` and answered on `<key>/out` (O + int64 step + float64 values, or E + text), by the
host on zenoh's callback thread: a put/subscribe round trip costs about 2/3 of a query's here.
A silent host is caught by a watchdog thread that ends the master's wait with a timeout mark.
The master's init (and the learner's hello to a worker) carries a `cosim` block: the run key and the
scenario's identity (`scenario_id`: name, file, sha256 of its content). A host or worker started for
another run or scenario replies with the reason and stops (`Refused`): it is never mixed into a run.
"""

from __future__ import annotations

import json
import queue
import struct
import threading
import time
from pathlib import Path

import numpy as np
import zenoh

from cosim.errors import RunError
from cosim.participant import Participant

_HDR = struct.Struct("<qi")
_STEP = struct.Struct("<q")


class Refused(RunError):
    """A participant will not join: the master's run or scenario is not the one it was started for."""


def scenario_id(scenario) -> dict | None:
    """Who a participant was started for: the scenario's name and a hash of its file's content.
    Sent by the master in init (Remote) and hello (Pool) and compared by the host or worker."""
    src = getattr(scenario, "source", None)
    if src is None:
        return None
    import hashlib

    try:
        digest = hashlib.sha256(Path(src).read_bytes()).hexdigest()[:16]
    except OSError:
        return None
    return {"name": scenario.name, "sha256": digest, "file": Path(src).name}


def _ident_text(ident: dict | None) -> str:
    return "unknown" if not ident else f"'{ident.get('name')}' ({ident.get('file')}, sha256 {ident.get('sha256')})"


def check_identity(name: str, run_key: str, identity: dict | None, theirs: dict | None) -> None:
    """Refuse a master of another run or another scenario (`theirs`: the 'cosim' block it sent)."""
    if theirs is None:
        return  # a master that does not say (a test driving a participant by hand)
    if theirs.get("run_key") not in (None, run_key):
        raise Refused(f"{name}: refused to join: the master's run key is '{theirs.get('run_key')}', this "
                      f"participant was started for run key '{run_key}'")
    ours = identity
    if ours is not None and theirs.get("scenario") is not None and theirs["scenario"].get("sha256") != ours["sha256"]:
        raise Refused(f"{name}: refused to join run '{run_key}': the master runs scenario "
                      f"{_ident_text(theirs['scenario'])}, this participant was started for {_ident_text(ours)}")


def config(listen: str | None = None, connect: str | None = None) -> zenoh.Config:
    c = zenoh.Config()
    c.insert_json5("mode", '"peer"')
    c.insert_json5("scouting/multicast/enabled", "false")
    c.insert_json5("scouting/gossip/enabled", "false")
    c.insert_json5("listen/endpoints", json.dumps([listen] if listen else []))
    c.insert_json5("connect/endpoints", json.dumps([connect] if connect else []))
    return c


def open_session(listen: str | None = None, connect: str | None = None) -> zenoh.Session:
    try:
        return zenoh.open(config(listen, connect))
    except Exception as e:  # zenoh raises ZError with the reason (port taken, bad endpoint)
        raise RunError(f"zenoh: cannot open a session ({'listen ' + listen if listen else 'connect ' + str(connect)}): {e}") from None


def key(run_key: str, participant: str) -> str:
    return f"cosim/{run_key}/{participant}"


class Remote:
    """The master's handle on a participant in another process."""

    def __init__(self, session: zenoh.Session, run_key: str, name: str, timeout_s: float, endpoint: str,
                 process=None, identity: dict | None = None):
        self.session, self.name, self.timeout = session, name, timeout_s
        self.key, self.endpoint = key(run_key, name), endpoint
        self.run_key, self.identity = run_key, identity
        self.process = process  # a child process (subprocess.Popen) we started for it, if any
        self.wall_s = 0.0
        self._querier = session.declare_querier(self.key, timeout=timeout_s)
        self._step_pub = session.declare_publisher(self.key + "/step")
        self._out = session.declare_subscriber(self.key + "/out")  # a FIFO: recv() in step()
        self._waiting = 0.0  # monotonic time step() started waiting, 0 when not
        self._step_n = -1  # the step it waits for (a mark names it: a late one is ignored)
        self._closed = threading.Event()
        self._mark = session.declare_publisher(self.key + "/out")
        self._left = session.liveliness().declare_subscriber(self.key, self._on_liveliness)
        threading.Thread(target=self._watch, name=f"watch-{name}", daemon=True).start()

    def _on_liveliness(self, sample) -> None:
        """The host's token vanished (zenoh saw its link drop): end a step's wait now."""
        if sample.kind == zenoh.SampleKind.DELETE and self._waiting:
            self._mark.put(b"T" + _STEP.pack(self._step_n))

    def _watch(self) -> None:
        """End a step's wait that outlasts the timeout, or whose host process exited: recv() has
        no timeout, so a mark on /out does it."""
        while not self._closed.wait(0.25):
            since = self._waiting
            if since and (time.monotonic() - since > self.timeout
                          or (self.process is not None and self.process.poll() is not None)):
                self._mark.put(b"T" + _STEP.pack(self._step_n))

    def _gone(self, what: str) -> RunError:
        """No reply: say whether the participant's process died (and how), else that it is silent."""
        p = self.process
        if p is not None:
            try:
                code = p.wait(timeout=1.0)
            except Exception:
                code = None
            if code is not None:
                how = f"was killed by signal {-code}" if code < 0 else f"exited with code {code}"
                return RunError(f"participant '{self.name}' (process {p.pid}) {how} during {what}")
        return RunError(f"participant '{self.name}' did not answer {what} within {self.timeout:g} s "
                        f"on {self.endpoint} (key {self.key}): it is gone or never joined")

    def _ask(self, payload: bytes, what: str, timeout: float | None = None) -> bytes:
        querier = self._querier if timeout is None else None
        replies = querier.get(payload=payload) if querier else self.session.get(self.key, payload=payload, timeout=timeout)
        for r in replies:
            if r.ok is None:
                raise RunError(f"participant '{self.name}': {what}: {r.err.payload.to_string()}")
            body = r.ok.payload.to_bytes()
            if body[:1] == b"E":
                raise RunError(body[1:].decode("utf-8", "replace"))
            return body[1:]
        raise self._gone(what)

    def wait(self, process=None) -> None:
        """Ping until the participant answers; a missing peer is an error after the timeout."""
        deadline = time.monotonic() + self.timeout
        while time.monotonic() < deadline:
            if process is not None and process.poll() is not None:
                raise RunError(f"participant '{self.name}' exited with code {process.returncode} before joining the bus")
            try:
                self._ask(b"P", "ping", timeout=0.5)
                return
            except RunError:
                time.sleep(0.05)
        raise RunError(f"participant '{self.name}' did not join the bus on {self.endpoint} (key {self.key}) "
                       f"within {self.timeout:g} s")

    def init(self, info: dict) -> dict:
        info = {**info, "cosim": {"run_key": self.run_key, "scenario": self.identity}}
        return json.loads(self._ask(b"I" + json.dumps(info).encode(), "init"))

    def step(self, n: int, inputs: np.ndarray, flags: int = 0) -> np.ndarray:
        t0 = time.perf_counter()
        self._step_n, self._waiting = n, time.monotonic()
        self._step_pub.put(b"S" + _HDR.pack(n, flags) + np.ascontiguousarray(inputs, dtype=np.float64).tobytes())
        try:
            while True:
                body = self._out.recv().payload.to_bytes()
                if body[:1] == b"O":
                    if _STEP.unpack_from(body, 1)[0] != n:
                        continue  # an answer to an earlier step that timed out
                    self.wall_s += time.perf_counter() - t0
                    return np.frombuffer(body, dtype=np.float64, offset=1 + _STEP.size)
                if body[:1] == b"E":
                    raise RunError(body[1:].decode("utf-8", "replace"))
                if body[:1] == b"T" and _STEP.unpack_from(body, 1)[0] == n:
                    raise self._gone(f"step {n}")
        finally:
            self._waiting = 0.0

    def finish(self) -> dict:
        return json.loads(self._ask(b"F", "finish"))

    def close(self) -> None:
        try:
            self._ask(b"C", "close", timeout=min(self.timeout, 2.0))
        except RunError:
            pass
        self._closed.set()
        for entity in (self._left, self._querier, self._step_pub, self._out, self._mark):
            try:
                entity.undeclare()
            except Exception:
                pass


def serve(participant: Participant, session: zenoh.Session, run_key: str, timeout_s: float,
          identity: dict | None = None) -> None:
    """Answer the master's queries until it says close; give up if it is silent for timeout_s.
    A master whose init (or hello request) names another run key or scenario than `identity` is
    refused: the reply is the error, then serve raises it (Refused) and the participant stops.
    Steps (short: the hot path) are answered on zenoh's callback thread, with no hand-over;
    queries (init, trials, finish: maybe long, and zenoh's thread must not stall) come to this
    thread through a queue. A lock keeps the participant to one message at a time (the master
    asks one at a time anyway)."""
    inbox: queue.Queue = queue.Queue()
    lock = threading.Lock()
    state = {"joined": False, "last": time.monotonic()}

    def reply(q, msg: bytes) -> bool:
        """Answer one query; True when serving should stop (close, or a refused master)."""
        try:
            out, stop = _handle(participant, msg, run_key, identity, state)
        except Refused as e:  # tell the master why, then stop: we are not part of its run
            q.reply(q.key_expr, b"E" + str(e).encode("utf-8", "replace"))
            q.drop()
            raise
        except Exception as e:  # reported to the master, which stops the run with it
            out, stop = b"E" + str(e).encode("utf-8", "replace"), False
        q.reply(q.key_expr, out)
        q.drop()
        return stop

    k = key(run_key, participant.name)
    out = session.declare_publisher(k + "/out")

    def on_step(sample) -> None:
        msg = sample.payload.to_bytes()
        state["last"] = time.monotonic()
        with lock:
            try:
                n, values = _step(participant, msg)
                res = b"O" + _STEP.pack(n) + values
            except Exception as e:  # reported to the master, which stops the run with it
                res = b"E" + str(e).encode("utf-8", "replace")
            out.put(res)

    def on_query(q) -> None:
        state["last"] = time.monotonic()
        inbox.put((q, q.payload.to_bytes() if q.payload is not None else b""))

    # the step subscriber first: declarations reach the master in order, so once it sees the
    # queryable (its ping is answered) it knows where to publish steps, and none is lost
    steps = session.declare_subscriber(k + "/step", on_step)
    qable = session.declare_queryable(k, on_query)
    token = session.liveliness().declare_token(k)
    try:
        while True:
            try:
                item = inbox.get(timeout=min(timeout_s, 0.5))
            except queue.Empty:
                if time.monotonic() - state["last"] <= timeout_s:
                    continue
                how = "went silent" if state["joined"] else "never asked"
                raise RunError(f"{participant.name} host: the master {how} for {timeout_s:g} s on key "
                               f"{k}; stopping") from None
            with lock:
                if reply(*item):
                    return
    finally:
        for entity in (steps, qable, out, token):
            try:
                entity.undeclare()
            except Exception:
                pass
        with lock:
            participant.close()


def _handle(participant: Participant, msg: bytes, run_key: str, identity: dict | None, state: dict) -> tuple[bytes, bool]:
    """One message: (the reply, whether to stop serving)."""
    op = msg[:1]
    if op == b"S":  # a step as a query (bench/bus_latency.py compares it with put/subscribe)
        return b"O" + _step(participant, msg)[1], False
    if op == b"P":
        return b"O", False
    if op in (b"I", b"J"):
        req = json.loads(msg[1:])
        check_identity(participant.name, run_key, identity, req.pop("cosim", None))
        state["joined"] = True
        out = participant.init(req) if op == b"I" else participant.request(req)
        return b"O" + json.dumps(out).encode(), False
    if op == b"F":
        return b"O" + json.dumps(participant.finish()).encode(), False
    if op == b"C":
        return b"O", True
    return b"E" + f"{participant.name} host: unknown message op {op!r}".encode(), False


def _step(participant: Participant, msg: bytes) -> tuple[int, bytes]:
    """An S message's step: its number and the participant's outputs, as bytes."""
    n, flags = _HDR.unpack_from(msg, 1)
    return n, participant.step(n, np.frombuffer(msg, dtype=np.float64, offset=1 + _HDR.size), flags).tobytes()
