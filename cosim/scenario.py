"""The scenario file: what to simulate, how long, with which muscles, drives, logs and bus.

Relative paths in a scenario are relative to the scenario file. A body model may also be named
by the stem of a file in the `body/models` folder of the package (e.g. `forearm`).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, field_validator, model_validator

from body.model import Target, Task
from common import yamlio
from common.errors import InputError

Finite = Annotated[float, Field(allow_inf_nan=False)]
Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]

MODELS_DIR = Path(__file__).resolve().parent.parent / "body" / "models"
#: The scenarios that ship with the platform: `scenarios/` of a checkout, `cosim/scenarios/` of a wheel.
SCENARIOS_DIR = next(
    (
        d
        for d in (
            Path(__file__).resolve().parent / "scenarios",
            Path(__file__).resolve().parent.parent / "scenarios",
        )
        if d.is_dir()
    ),
    Path(__file__).resolve().parent / "scenarios",
)

#: Which FMU each element of a muscle is, and how the elements, the body and the drive connect.
DEFAULT_CHAIN = {"motor": "DCMotor", "gearbox": "Gearbox", "cable": "ElasticCable"}
DEFAULT_CONNECTIONS = [
    "drive.voltage -> motor.V",
    "gearbox.tau_m -> motor.tau_load",
    "motor.omega -> gearbox.omega_m",
    "motor.theta -> gearbox.theta_m",
    "cable.tau_s -> gearbox.tau_s",
    "gearbox.theta_s -> cable.theta_s",
    "gearbox.omega_s -> cable.omega_s",
    "body.length -> cable.L_path",
    "body.speed -> cable.v_path",
    "cable.T -> body.tension",
]
#: The signals `logging.signals` may name: (element, variable, unit) of the chain slot each one plots.
SIGNALS = {
    "V": ("drive", "voltage", "V"),
    "i": ("motor", "i", "A"),
    "omega": ("motor", "omega", "rad/s"),
    "T": ("cable", "T", "N"),
    "L": ("body", "length", "m"),
    "delta": ("cable", "delta", "m"),
    "theta_s": ("gearbox", "theta_s", "rad"),
    "u": ("drive", "excitation", "1"),
    "a": ("muscle", "a", "1"),  # a Hill muscle chain's (its element named muscle)
    "F": ("muscle", "T", "N"),
}


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


def _resolve(value: str, info: ValidationInfo) -> Path:
    base = Path(info.context["file"]).parent if info.context and "file" in info.context else Path.cwd()
    p = Path(value)
    for suffix in (".yaml", ".osim"):  # a shipped model by name
        if not p.suffix and not p.is_absolute() and (MODELS_DIR / f"{value}{suffix}").is_file():
            return MODELS_DIR / f"{value}{suffix}"
    p = p if p.is_absolute() else (base / p)
    if not p.is_file():
        raise ValueError(f"expected an existing model file, got '{value}' (not found)")
    return p.resolve()


class BodySpec(Strict):
    engine: Literal["dart", "pymunk"] = "dart"
    model: Path
    #: A bottle on a static base, placed by the scenario's seed (DART only).
    target: Target | None = None
    #: Per-muscle cable pretension (N) in the initial pose: sets that cable's L_rest to
    #: L0 - T/k (L0 the path length in the model's initial pose, k the cable stiffness).
    pretension_N: dict[str, Annotated[float, Field(ge=0, allow_inf_nan=False)]] = Field(default_factory=dict)
    #: Joint Coulomb friction (DART): solved by body.joint_friction, or by DART's own LCP (slower;
    #: its impulses ignore the implicit dampers and springs, see body/joint_friction.py).
    joint_friction: Literal["solve", "dart"] = "solve"
    #: The bones the task watches (head, hands), in place of the model's (e.g. an imported one's)
    task: Task | None = None
    #: Bones that collide besides the model's own (e.g. an imported model's hand, for the bottle)
    collide: list[str] = Field(default_factory=list)
    #: DART steps per communication step, the tensions held (DART only): a smaller integration
    #: error of the skeleton at the same coupling (docs/results/2026-12-24-bring-your-own-body.md)
    substeps: Annotated[int, Field(ge=1, le=100)] = 1

    @field_validator("model", mode="before")
    @classmethod
    def _model(cls, v, info: ValidationInfo):
        if not isinstance(v, str) or not v:
            raise ValueError(f"expected a model file path or name, got {v!r}")
        return _resolve(v, info)


class Waveform(Strict):
    """A piecewise-linear voltage (V) over time (s), held at its last value after the last point."""

    t: list[Annotated[float, Field(ge=0, allow_inf_nan=False)]] = Field(min_length=1)
    V: list[Finite] = Field(min_length=1)

    @model_validator(mode="after")
    def _shape(self):
        if len(self.t) != len(self.V):
            raise ValueError(f"expected t and V of the same length, got {len(self.t)} and {len(self.V)}")
        if any(b <= a for a, b in zip(self.t, self.t[1:])):
            raise ValueError("expected strictly increasing times t")
        return self


class DriveSpec(Strict):
    supply_V: Positive = 12.0
    waveforms: dict[str, Waveform] = Field(default_factory=dict)

    @model_validator(mode="after")
    def _range(self):
        for name, w in self.waveforms.items():
            for k, v in enumerate(w.V):
                if abs(v) > self.supply_V:
                    raise ValueError(
                        f"waveforms.{name}.V[{k}]: expected |V| <= supply_V = {self.supply_V}, got {v}"
                    )
        return self


Params = dict[str, Finite]


class MuscleSpec(Strict):
    chain: dict[str, str] = Field(default_factory=lambda: dict(DEFAULT_CHAIN))
    connections: list[str] = Field(default_factory=lambda: list(DEFAULT_CONNECTIONS))
    parameters: dict[str, Params] = Field(default_factory=dict)
    overrides: dict[str, dict[str, Params]] = Field(default_factory=dict)
    # per muscle, another model (built-in or FMU file) for some elements; same inputs and outputs
    chain_overrides: dict[str, dict[str, str]] = Field(default_factory=dict)
    rest_length: Literal["auto"] | Positive = "auto"
    pretension_N: Annotated[float, Field(ge=0, allow_inf_nan=False)] = 0.0

    @field_validator("connections")
    @classmethod
    def _conn_form(cls, conns: list[str]):
        for k, c in enumerate(conns):
            if not re.fullmatch(r"\s*\w+\.\w+\s*->\s*\w+\.\w+\s*", c):
                raise ValueError(
                    f"connections[{k}]: expected 'element.variable -> element.variable', got {c!r}"
                )
        return conns


class LoggingSpec(Strict):
    rrd: bool = True
    decimation: Annotated[int, Field(ge=1)] = 5
    signals: list[Literal["V", "i", "omega", "T", "L", "delta", "theta_s", "u", "a", "F"]] = Field(
        default_factory=lambda: ["V", "i", "omega", "T", "L"]
    )


class BusSpec(Strict):
    endpoint: str = "tcp/127.0.0.1:0"
    processes: list[Literal["fmu", "body"]] = Field(default_factory=list)
    timeout_s: Positive = 10.0
    # "shared": the master and the hosts it starts run on one CPU (cosim.affinity); "free": anywhere
    cpus: Literal["shared", "free"] = "shared"

    @field_validator("endpoint")
    @classmethod
    def _endpoint(cls, v: str):
        if not re.fullmatch(r"tcp/[\w.\-\[\]:]+:\d{1,5}", v):
            raise ValueError(f"expected a zenoh endpoint like 'tcp/127.0.0.1:7447', got {v!r}")
        return v


class Scenario(Strict):
    name: str = Field(min_length=1, pattern=r"^[A-Za-z0-9_\-]+$")
    step: Positive = 0.003
    duration: Positive
    start_time: Annotated[float, Field(allow_inf_nan=False)] = (
        0.0  # s: the FMUs' start; they stop at start_time + duration
    )
    seed: Annotated[int, Field(ge=0)] = 0
    body: BodySpec
    muscles: MuscleSpec = Field(default_factory=MuscleSpec)
    drive: DriveSpec = Field(default_factory=DriveSpec)
    logging: LoggingSpec = Field(default_factory=LoggingSpec)
    bus: BusSpec = Field(default_factory=BusSpec)
    #: a learning run's block: its schema is cosim.learning.scenario's, not the runtime's
    learning: dict[str, Any] | None = None
    source: Path | None = Field(default=None, exclude=True)

    @property
    def n_steps(self) -> int:
        """Whole communication steps in the duration (integer time base: t = n · step)."""
        return int(round(self.duration / self.step))

    @model_validator(mode="after")
    def _steps(self):
        if self.step > self.duration:
            raise ValueError(f"step: expected step <= duration ({self.duration} s), got {self.step}")
        if abs(self.n_steps * self.step - self.duration) > 1e-9 * max(1.0, self.duration):
            raise ValueError(
                f"duration: expected a whole number of steps of {self.step} s, got {self.duration}"
            )
        return self


def shipped_scenarios() -> list[Path]:
    """The scenario files that ship with the platform."""
    return sorted(SCENARIOS_DIR.glob("*.yaml"))


def scenario_path(name: str | Path) -> Path:
    """`name` itself where that file exists or names a folder; else the shipped scenario of that name."""
    p = Path(name)
    if p.exists() or len(p.parts) != 1:
        return p
    shipped = SCENARIOS_DIR / (p.name if p.suffix else f"{p.name}.yaml")
    return shipped if shipped.is_file() else p


def load_scenario(path: Path, physics: bool = True, schema: type[Scenario] = Scenario) -> Scenario:
    """Read, check and cross-check a scenario (muscle names against the body model, FMU variables).

    `path` may name a shipped scenario (`single_muscle`). `physics=False` checks the schema only and
    imports no engine or FMU code (the learner's way).
    """
    path = scenario_path(path)
    sc = yamlio.load(path, schema)
    sc = sc.model_copy(update={"source": path.resolve()})
    if not physics:
        return sc
    from body import load_model
    from cosim.wiring import check_wiring

    model = load_model(sc.body.model)
    if sc.body.engine == "pymunk":
        from body.pymunk_body import PymunkBody

        PymunkBody.check_planar(model, sc.body.model)
        if sc.body.substeps != 1:
            raise InputError(path, "body.substeps", "expected 1 for the pymunk engine (substeps are DART's)")
    bones = [b.name for b in model.bones]
    named = [("body.task.head", sc.body.task.head)] if sc.body.task else []
    named += [(f"body.task.hands[{k}]", h) for k, h in enumerate(sc.body.task.hands if sc.body.task else ())]
    named += [(f"body.collide[{k}]", b) for k, b in enumerate(sc.body.collide)]
    for field_, bone in named:
        if bone is not None and bone not in bones:
            raise InputError(path, field_, f"expected a bone of model '{model.name}' ({', '.join(bones)})")
        if bone is not None and model.bones[bones.index(bone)].shape is None:
            raise InputError(path, field_, f"expected a bone with a shape; '{bone}' is a massless frame")
    if (
        sc.body.engine == "dart"
        and sc.body.joint_friction == "solve"
        and any(b.joint.friction > 0 for b in model.bones)
    ):
        from body.joint_friction import unsupported

        why = unsupported(model)
        if why is not None:
            raise InputError(path, "body.joint_friction", f"expected 'dart' for this model: {why}")
    muscles = [m.name for m in model.muscles]
    if not muscles:
        raise InputError(sc.body.model, "muscles", "expected at least one muscle in the body model")
    for name in sc.drive.waveforms:
        if name not in muscles:
            raise InputError(
                path,
                f"drive.waveforms.{name}",
                f"expected a muscle of model '{model.name}' ({', '.join(muscles)})",
            )
    for field_ in ("overrides", "chain_overrides"):
        for name in getattr(sc.muscles, field_):
            if name not in muscles:
                raise InputError(
                    path,
                    f"muscles.{field_}.{name}",
                    f"expected a muscle of model '{model.name}' ({', '.join(muscles)})",
                )
    for name in sc.body.pretension_N:
        if name not in muscles:
            raise InputError(
                path,
                f"body.pretension_N.{name}",
                f"expected a muscle of model '{model.name}' ({', '.join(muscles)})",
            )
    wiring = check_wiring(sc, path)
    slots = set(wiring.slots())
    if "signals" not in sc.logging.model_fields_set:  # the defaults: those this chain carries
        signals = [s for s in sc.logging.signals if SIGNALS[s][:2] in slots]
        sc = sc.model_copy(update={"logging": sc.logging.model_copy(update={"signals": signals})})
    for k, name in enumerate(sc.logging.signals):
        if SIGNALS[name][:2] not in slots:
            raise InputError(
                path,
                f"logging.signals[{k}]",
                f"expected a signal the chain carries; '{name}' is "
                f"{'.'.join(SIGNALS[name][:2])}, which it has not",
            )
    if sc.body.pretension_N:
        sc = _pretension_overrides(sc, model, wiring, path)
    return sc


def _pretension_overrides(sc: Scenario, model, wiring, path: Path) -> Scenario:
    """Turn body.pretension_N into per-muscle cable L_rest overrides (rest lengths from the model's pose)."""
    from body.model import rest_kinematics
    from body.paths import MusclePaths

    paths = MusclePaths(model)
    L0 = dict(zip(paths.names, paths.evaluate(*rest_kinematics(model), q=model.positions({})).length))
    cable = [e for e, m in wiring.elements.items() if "L_rest" in wiring.variables[m]]
    if len(cable) != 1:
        raise InputError(
            path, "body.pretension_N", "expected exactly one chain element with an L_rest parameter"
        )
    e = cable[0]
    overrides = {m: {el: dict(p) for el, p in o.items()} for m, o in sc.muscles.overrides.items()}
    for name, T in sc.body.pretension_N.items():
        params = overrides.setdefault(name, {}).setdefault(e, {})
        if "L_rest" in params:
            raise InputError(
                path,
                f"muscles.overrides.{name}.{e}.L_rest",
                "expected either L_rest or body.pretension_N, not both",
            )
        k = params.get(
            "k",
            sc.muscles.parameters.get(e, {}).get("k", wiring.variables[wiring.model(e, name)]["k"]["start"]),
        )
        params["L_rest"] = float(L0[name] - T / k)
    return sc.model_copy(update={"muscles": sc.muscles.model_copy(update={"overrides": overrides})})
