"""Every muscle's FMU chain as one participant: drive voltages and path lengths in, tensions out.

One step, Gauss-Seidel along the chain (motor -> gearbox -> cable -> body -> cable -> gearbox):
  A. with the body's new lengths, evaluate the feed-through outputs (cable tension, the torque the
     gearbox reflects onto the motor) from the motors' current states;
  B. set the stateful inputs (voltage, load torque) and doStep every instance from t_n to t_n+1;
  C. evaluate the feed-through outputs again from the new motor states: the tensions for the body.

With ``compiled=True`` (the default) A-C are one C call over every muscle (fmus.batch, the same
calls in the same order, so bit-identical); ``compiled=False`` keeps the Python loop below as the
reference.
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

import fmus
from cosim.participant import Participant
from cosim.wiring import check_wiring
from fmus.foreign import is_fmu_file, real_scalar


class _LogLines(logging.Handler):
    """Collects the FMUs' log (fmus.slave.LOG) as fmu.log lines, for a host in its own process."""

    def __init__(self):
        from fmus.slave import LOG, LOG_FORMAT

        super().__init__(logging.DEBUG)
        self.setFormatter(logging.Formatter(LOG_FORMAT))
        self.lines: list[str] = []
        LOG.addHandler(self)
        LOG.setLevel(logging.DEBUG)

    def emit(self, record) -> None:
        self.lines.append(self.format(record))

    def take(self) -> list[str]:
        out, self.lines = self.lines, []
        return out

    def close(self) -> None:
        from fmus.slave import LOG

        LOG.removeHandler(self)
        super().close()


class FmuHost(Participant):
    name = "fmu"

    def __init__(
        self,
        scenario,
        muscles: list[str],
        compiled: bool = True,
        duration_s: float | None = None,
        forward_log: bool = False,
    ):
        self.sc = scenario
        self.compiled = bool(compiled)
        self._batch = None
        self.wiring = check_wiring(scenario, scenario.source or "scenario")
        self.muscles = list(muscles)
        self.muscle_defaults = self._model_defaults()
        self.slots = self.wiring.slots()
        self.slot = {s: k for k, s in enumerate(self.slots)}
        self.values = np.zeros((len(self.slots), len(self.muscles)))
        self.instances: dict[str, list] = {}
        self._made_with = None  # (FMI version, parameters) the instances were made with
        self._log = (
            _LogLines() if forward_log else None
        )  # in its own process: its FMUs' log goes back with finish
        self.h = scenario.step
        self.t0 = float(scenario.start_time)  # the FMUs' clock: t = t0 + n h
        self.stop = self.t0 + (scenario.duration if duration_s is None else duration_s)
        self.n = 0

    # setup ---------------------------------------------------------------------------------------
    def _model_defaults(self) -> dict[str, dict[str, dict[str, float]]]:
        """Per muscle and element, the Hill properties the body model gives (an imported OpenSim
        model's) for every element whose FMU has parameters of those names; the scenario's win."""
        from body import load_model

        muscles = {m.name: m for m in load_model(self.sc.body.model).muscles}
        out: dict[str, dict[str, dict[str, float]]] = {}
        for name in self.muscles:
            hill = muscles[name].hill if name in muscles else None
            if hill is None:
                continue
            props = hill.model_dump()
            for e in self.wiring.elements:
                declared = self.wiring.variables[self.wiring.model(e, name)]
                if all(declared.get(k, {}).get("causality") == "parameter" for k in props):
                    out.setdefault(name, {})[e] = props
        return out

    def _params(self, muscle: str, element: str, L0: float, v0: float) -> dict[str, float]:
        """The element's parameters for this muscle, and the start values of its inputs the body feeds
        (its initial path length and speed, so an FMU initialises at the body's state)."""
        spec = self.sc.muscles
        declared = self.wiring.variables[self.wiring.model(element, muscle)]
        params = {}
        for (e, v), src in self.wiring.source.items():
            if e == element and src in (("body", "length"), ("body", "speed")) and "start" in declared[v]:
                params[v] = float(L0 if src[1] == "length" else v0)
        params.update(self.muscle_defaults.get(muscle, {}).get(element, {}))
        params.update(spec.parameters.get(element, {}))
        params.update(spec.overrides.get(muscle, {}).get(element, {}))
        if "L_rest" in declared and "L_rest" not in params:
            if spec.rest_length == "auto":
                k = params.get("k", declared.get("k", {}).get("start", 0.0)) or 0.0
                params["L_rest"] = L0 - (
                    spec.pretension_N / k if k > 0 else 0.0
                )  # stretched by T0/k: taut at T0
            else:
                params["L_rest"] = float(spec.rest_length)
        return params

    def init(self, info: dict) -> dict:
        """Instances at t = 0 with the parameters for these start lengths. Instances that already
        have exactly those parameters (the next trial from the same ready pose) are reset with
        fmiReset rather than made anew: same results, no instantiation, the compiled plan kept."""
        L0 = np.asarray(info["L0"], dtype=float)
        v0 = np.asarray(info.get("v0", np.zeros_like(L0)), dtype=float)
        version = int(info.get("fmi_version", 2))
        params = {
            e: [self._params(m, e, L0[k], v0[k]) for k, m in enumerate(self.muscles)]
            for e in self.wiring.elements
        }
        if self.instances and (version, params) == self._made_with:
            for insts in self.instances.values():
                for s in insts:
                    s.reset()
        else:
            self._free()

            def path(model):  # an FMU file is the version it is
                return Path(model) if is_fmu_file(model) else fmus.fmu_path(model, version=version)

            for e in self.wiring.elements:
                self.instances[e] = [
                    fmus.Slave(
                        path(self.wiring.model(e, m)), f"{m}.{e}", p, start_time=self.t0, stop_time=self.stop
                    )
                    for m, p in zip(self.muscles, params[e])
                ]
            self._compile()
            self._made_with = (version, params)
        self.values[:] = 0.0
        self.values[self.slot[("body", "length")]] = L0
        self.values[self.slot[("body", "speed")]] = v0
        for e, insts in self.instances.items():  # outputs at t = 0 (states and their start values)
            vr, rows = self._state_reads[e]
            for k, s in enumerate(insts):
                self.values[rows, k] = s.get_real(vr[k])
        self._evaluate()
        self.n = 0
        return {
            "slots": [f"{e}.{v}" for e, v in self.slots],
            "instances": sum(len(i) for i in self.instances.values()),
            "stepper": self.stepper,
        }

    def _compile(self) -> None:
        """Value references (per column: a muscle's element may be another FMU) and slot rows for
        every visit, so a step is only array moves and calls."""
        w, slot = self.wiring, self.slot

        def vrs(e, names):  # one array per distinct FMU, the same object for its columns (Slave caches it)
            made: dict[Path, np.ndarray] = {}
            return [made.setdefault(s.fmu_path, s.vrs(list(names))) for s in self.instances[e]]

        def reads(e, names):
            return vrs(e, names), np.array([slot[(e, v)] for v in names], dtype=np.intp)

        def writes(e, names):
            return vrs(e, names), np.array([slot[w.source[(e, v)]] for v in names], dtype=np.intp)

        self._visits = [(v.element, writes(v.element, v.inputs), reads(v.element, v.outputs)) for v in w.plan]
        self._state_writes = {e: writes(e, ins) for e, ins in w.state_inputs.items()}
        outs = {
            e: [v for v, d in w.variables[m].items() if d["causality"] == "output" and real_scalar(d)]
            for e, m in w.elements.items()
        }
        self._state_reads = {e: reads(e, names) for e, names in outs.items()}
        # the rows a step writes (voltage, length, speed) and the one it hands the body (tension)
        self._rows = (
            slot[("drive", "voltage")],
            slot[("body", "length")],
            slot[("body", "speed")],
            slot[w.to_master["tension"]],
        )
        self._excitation = slot.get(("drive", "excitation"))  # a slot only where the chain uses it
        self._batch = None
        self.stepper = "python"
        if self.compiled:
            from fmus.batch import BatchStepper

            order = list(self.instances)
            try:
                self._batch = BatchStepper(
                    [self.instances[e] for e in order],
                    [(order.index(e), ins, outs) for e, ins, outs in self._visits],
                    [self._state_writes[e] for e in order],
                    [self._state_reads[e] for e in order],
                    len(self.muscles),
                )
            except ValueError as e:  # e.g. an FMU with more variables in one call than batch.c takes
                self.stepper = f"python: the compiled stepper cannot take this chain ({e})"
                return
            self.stepper = "compiled"
            self._values_addr = self._batch._check_values(self.values)

    @property
    def tension_row(self) -> int:
        """The row of `values` that holds the tensions for the body."""
        return self._rows[3]

    # stepping -----------------------------------------------------------------------------------
    def _evaluate(self) -> None:
        vals = self.values
        for e, (in_vr, in_rows), (out_vr, out_rows) in self._visits:
            for k, s in enumerate(self.instances[e]):
                if len(in_rows):
                    s.set_real(in_vr[k], vals[in_rows, k])
                vals[out_rows, k] = s.get_real(out_vr[k])

    def step(self, n: int, inputs: np.ndarray, flags: int = 0) -> np.ndarray:
        """inputs: voltages, lengths, speeds (3 x M). Returns tensions (M) then every slot (S x M)."""
        M = len(self.muscles)
        T = self.tensions(n, inputs[:M], inputs[M : 2 * M], inputs[2 * M : 3 * M])
        return np.concatenate([T, self.values.ravel()])

    def tensions(self, n: int, volts: np.ndarray, lengths: np.ndarray, speeds: np.ndarray) -> np.ndarray:
        """One step from t_n (the module docstring's A-C) with these inputs (M each); the tensions
        for the body (M). `step` without its copy of every slot, for a trial's loop."""
        vals = self.values
        vals[self._rows[0]] = volts
        if self._excitation is not None:
            np.clip(volts / self.sc.drive.supply_V, 0.0, 1.0, out=vals[self._excitation])
        vals[self._rows[1]] = lengths
        vals[self._rows[2]] = speeds
        t = self.t0 + n * self.h
        if self._batch is not None:
            self._batch.step(vals, t, self.h, self._values_addr)
            self.n = n + 1
            return vals[self._rows[3]].copy()
        self._evaluate()
        ended = None
        for e, insts in self.instances.items():
            in_vr, in_rows = self._state_writes[e]
            out_vr, out_rows = self._state_reads[e]
            for k, s in enumerate(insts):
                s.set_real(in_vr[k], vals[in_rows, k])
                try:
                    s.do_step(t, self.h)
                except fmus.FMUTerminated as end:  # FMI 3.0: the step is complete; finish it, as batch.c does
                    if s.fmi_version == 2:
                        raise
                    ended = ended or end
                vals[out_rows, k] = s.get_real(out_vr[k])
        self._evaluate()
        self.n = n + 1
        if ended is not None:
            raise ended
        return vals[self._rows[3]].copy()

    def finish(self) -> dict:
        """The FMUs' log lines since the last finish, when this host forwards them (fmu.log's format)."""
        return {} if self._log is None else {"log": self._log.take()}

    def close(self) -> None:
        if self._log is not None:
            self._log.close()
        self._free()

    def _free(self) -> None:
        self._batch = None
        for insts in self.instances.values():
            for s in insts:
                s.close()
        self.instances = {}
        self._made_with = None
