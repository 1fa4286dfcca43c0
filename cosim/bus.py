"""The zenoh bus: participants in other processes, reached by one query per step.

Peer mode, scouting off, explicit endpoints: the master listens, hosts connect. Keys are
`cosim/<run key>/<participant>`. A message is one op byte then its body:
  I + JSON (init) · S + int64 step + int32 flags + float64 values (step) · F (finish: end-of-run
  figures as JSON) · J + JSON (a request, e.g. a trial) · C (close) · P (ping).
A reply is O + body, or E + UTF-8 error text. Hosts take queries on zenoh's callback thread and
hand them to their main thread through a queue, so zenoh never waits on our work.
"""

from __future__ import annotations

import json
import queue
import struct
import time

import numpy as np
import zenoh

from cosim.errors import RunError
from cosim.participant import Participant

_HDR = struct.Struct("<qi")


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

    def __init__(self, session: zenoh.Session, run_key: str, name: str, timeout_s: float, endpoint: str):
        self.session, self.name, self.timeout = session, name, timeout_s
        self.key, self.endpoint = key(run_key, name), endpoint
        self.wall_s = 0.0
        self._querier = session.declare_querier(self.key, timeout=timeout_s)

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
        raise RunError(f"participant '{self.name}' did not answer {what} within {self.timeout:g} s "
                       f"on {self.endpoint} (key {self.key}): it is gone or never joined")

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


def serve(participant: Participant, session: zenoh.Session, run_key: str, timeout_s: float) -> None:
    """Answer the master's queries until it says close; give up if it is silent for timeout_s."""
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
                    joined = True
                    out = b"O" + json.dumps(participant.init(json.loads(msg[1:]))).encode()
                elif op == b"S":
                    n, flags = _HDR.unpack_from(msg, 1)
                    values = np.frombuffer(msg, dtype=np.float64, offset=1 + _HDR.size)
                    out = b"O" + participant.step(n, values, flags).tobytes()
                elif op == b"J":
                    joined = True
                    out = b"O" + json.dumps(participant.request(json.loads(msg[1:]))).encode()
                elif op == b"F":
                    out = b"O" + json.dumps(participant.finish()).encode()
                elif op == b"C":
                    q.reply(q.key_expr, b"O")
                    q.drop()
                    return
                else:
                    out = b"E" + f"{participant.name} host: unknown message op {op!r}".encode()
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
