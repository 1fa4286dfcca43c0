"""The zenoh bus: participants in other processes, reached by one query per step.

Peer mode, scouting off, explicit endpoints: the master listens, hosts connect. Keys are
`cosim/<run key>/<participant>`. A message is one op byte then its body:
  I + JSON (init) · S + int64 step + int32 flags + float64 values (step) · F (finish: end-of-run
  figures as JSON) · J + JSON (a request, e.g. a trial) · C (close) · P (ping).
A reply is O + body, or E + UTF-8 error text. Hosts take queries on zenoh's callback thread and
hand them to their main thread through a queue, so zenoh never waits on our work.
The master's init (and the learner's hello to a worker) carries a `cosim` block: the run key and the
scenario's identity (`scenario_id`: name, file, sha256 of its content). A host or worker started for
another run or scenario replies with the reason and stops (`Refused`): it is never mixed into a run.
"""

from __future__ import annotations

import json
import queue
import struct
import time
from pathlib import Path

import numpy as np
import zenoh

from cosim.errors import RunError
from cosim.participant import Participant

_HDR = struct.Struct("<qi")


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
        body = self._ask(b"S" + _HDR.pack(n, flags) + np.ascontiguousarray(inputs, dtype=np.float64).tobytes(),
                         f"step {n}")
        self.wall_s += time.perf_counter() - t0
        return np.frombuffer(body, dtype=np.float64)

    def finish(self) -> dict:
        return json.loads(self._ask(b"F", "finish"))

    def close(self) -> None:
        try:
            self._ask(b"C", "close", timeout=min(self.timeout, 2.0))
        except RunError:
            pass
        try:
            self._querier.undeclare()
        except Exception:
            pass


def serve(participant: Participant, session: zenoh.Session, run_key: str, timeout_s: float,
          identity: dict | None = None) -> None:
    """Answer the master's queries until it says close; give up if it is silent for timeout_s.
    A master whose init (or hello request) names another run key or scenario than `identity` is
    refused: the reply is the error, then serve raises it (Refused) and the participant stops."""
    inbox: queue.Queue = queue.Queue()
    token = session.liveliness().declare_token(key(run_key, participant.name))
    qable = session.declare_queryable(key(run_key, participant.name), inbox.put)
    try:
        joined = False
        while True:
            try:
                q = inbox.get(timeout=timeout_s)
            except queue.Empty:
                state = "went silent" if joined else "never asked"
                raise RunError(f"{participant.name} host: the master {state} for {timeout_s:g} s on key "
                               f"{key(run_key, participant.name)}; stopping") from None
            msg = q.payload.to_bytes() if q.payload is not None else b""
            op = msg[:1]
            try:
                if op == b"P":
                    out = b"O"
                elif op == b"I":
                    info = json.loads(msg[1:])
                    check_identity(participant.name, run_key, identity, info.pop("cosim", None))
                    joined = True
                    out = b"O" + json.dumps(participant.init(info)).encode()
                elif op == b"S":
                    n, flags = _HDR.unpack_from(msg, 1)
                    values = np.frombuffer(msg, dtype=np.float64, offset=1 + _HDR.size)
                    out = b"O" + participant.step(n, values, flags).tobytes()
                elif op == b"J":
                    req = json.loads(msg[1:])
                    check_identity(participant.name, run_key, identity, req.pop("cosim", None))
                    joined = True
                    out = b"O" + json.dumps(participant.request(req)).encode()
                elif op == b"F":
                    out = b"O" + json.dumps(participant.finish()).encode()
                elif op == b"C":
                    q.reply(q.key_expr, b"O")
                    q.drop()
                    return
                else:
                    out = b"E" + f"{participant.name} host: unknown message op {op!r}".encode()
            except Refused as e:  # tell the master why, then stop: we are not part of its run
                q.reply(q.key_expr, b"E" + str(e).encode("utf-8", "replace"))
                q.drop()
                raise
            except Exception as e:  # reported to the master, which stops the run with it
                out = b"E" + str(e).encode("utf-8", "replace")
            q.reply(q.key_expr, out)
            q.drop()
    finally:
        for entity in (qable, token):
            try:
                entity.undeclare()
            except Exception:
                pass
        participant.close()
