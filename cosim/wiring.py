"""Connections between the elements of a muscle chain, checked against the FMUs' variables.

From the scenario's connection list and each FMU's declared output dependencies this builds the
evaluation plan: the feed-through outputs in dependency order (Gauss-Seidel), grouped into one
set-inputs/get-outputs call per element visit. An algebraic loop is an input error.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import fmus
from common.errors import InputError
from fmus.foreign import describe_file, is_fmu_file, real_scalar, type_label

MASTER = ("drive", "body")
#: What the master itself offers to and takes from the FMU chain, per muscle.
#: `excitation`: the drive's voltage as a fraction of the supply, clipped to 0..1 (a muscle's).
MASTER_OUTPUTS = {"drive": ("voltage", "excitation"), "body": ("length", "speed")}
MASTER_INPUTS = {"body": ("tension",)}
#: The units of what the master offers and takes.
MASTER_UNITS = {
    ("drive", "voltage"): "V",
    ("drive", "excitation"): "1",
    ("body", "length"): "m",
    ("body", "speed"): "m/s",
    ("body", "tension"): "N",
}


@dataclass(frozen=True)
class Visit:
    element: str
    inputs: tuple[str, ...]  # inputs to set (from their sources) before reading the outputs
    outputs: tuple[str, ...]


@dataclass
class Wiring:
    elements: dict[str, str]  # element -> built-in FMU model name, or the absolute path of an FMU file
    source: dict[tuple[str, str], tuple[str, str]]  # (element, input) -> (element | drive | body, output)
    plan: list[Visit]  # feed-through evaluation, in order
    state_inputs: dict[str, tuple[str, ...]]  # per element, inputs set just before doStep
    to_master: dict[str, tuple[str, str]]  # body input -> (element, output)
    variables: dict[str, dict] = field(default_factory=dict)  # model -> fmus.describe(model) or describe_file
    per_muscle: dict[str, dict[str, str]] = field(default_factory=dict)  # element -> muscle -> its own model

    def model(self, element: str, muscle: str) -> str:
        """The model of `element` in `muscle`'s chain: its own (muscles.chain_overrides), else the chain's."""
        return self.per_muscle.get(element, {}).get(muscle, self.elements[element])

    def slots(self) -> list[tuple[str, str]]:
        """Every value the chain carries per muscle: master sources, then each element's outputs."""
        out = [("drive", "voltage"), ("body", "length"), ("body", "speed")]
        out += [("drive", "excitation")] if ("drive", "excitation") in self.source.values() else []
        for e, model in self.elements.items():
            out += [
                (e, v)
                for v, d in self.variables[model].items()
                if d["causality"] == "output" and real_scalar(d)
            ]
        return out


def element_model(path: Path | str, field_: str, model: str) -> tuple[str, dict]:
    """(model key, its variables) of one chain element: a built-in model, or an FMU file (relative
    to the scenario's folder) described by its own modelDescription.xml."""
    if is_fmu_file(model):
        p = Path(model)
        p = p if p.is_absolute() else Path(path).resolve().parent / p
        if not p.is_file():
            raise InputError(path, field_, f"expected an FMU file, got '{model}' (not found)")
        try:
            return str(p.resolve()), describe_file(p)
        except fmus.FMUError as e:
            raise InputError(path, field_, f"expected a usable co-simulation FMU: {e}") from None
    if model not in fmus.MODELS:
        raise InputError(
            path,
            field_,
            f"expected one of the FMU models {', '.join(fmus.MODELS)} or an .fmu file, got {model!r}",
        )
    return model, fmus.describe(model)


def check_wiring(scenario, path: Path | str) -> Wiring:
    """The scenario's chain checked against its FMUs' variables, in this order: the elements and the
    muscles' own models, each connection's two ends, every input connected, the parameters; then the
    evaluation plan. The first fault is an InputError naming `path` and the field."""
    spec = scenario.muscles
    ch = _read_chain(spec, path)
    source, to_master = _connect(ch, spec.connections)
    _check_inputs_connected(ch, source, to_master)
    for e, params in spec.parameters.items():
        _check_element_params(ch, f"muscles.parameters.{e}", e, params)
    for m, per in spec.overrides.items():
        for e, params in per.items():
            _check_element_params(ch, f"muscles.overrides.{m}.{e}", e, params, m)
    plan = _plan(
        {e: e for e in ch.chain}, _merged(ch), source, path, {e: ch.label[ch.chain[e]] for e in ch.chain}
    )
    state_inputs = {
        e: tuple(v for v, d in ch.variables[model].items() if d["causality"] == "input" and real_scalar(d))
        for e, model in ch.chain.items()
    }
    return Wiring(ch.chain, source, plan, state_inputs, to_master, ch.variables, ch.per_muscle)


@dataclass
class _Chain:
    """A scenario's chain as read: element -> model, the muscles' own models, every model's variables."""

    path: Path | str
    chain: dict[str, str]
    per_muscle: dict[str, dict[str, str]]
    variables: dict[str, dict]
    label: dict[str, str]  # model -> its name in messages (an FMU file's name)

    def models(self, e: str) -> list[str]:
        """Every model element `e` has: the chain's, then the muscles' own (each once, in order)."""
        return list(dict.fromkeys([self.chain[e], *self.per_muscle.get(e, {}).values()]))


def _face(variables: dict) -> set[tuple[str, str]]:
    """A model's inputs and outputs, by name and causality."""
    return {(n, x["causality"]) for n, x in variables.items() if x["causality"] in ("input", "output")}


def _read_chain(spec, path) -> _Chain:
    """The chain's elements and the muscles' own models (muscles.chain_overrides), each with the
    inputs and outputs of the element it stands in for."""
    where = "muscles.chain"
    variables: dict[str, dict] = {}
    chain: dict[str, str] = {}
    for e, model in spec.chain.items():
        if e in MASTER:
            raise InputError(
                path, f"{where}.{e}", f"'{e}' is reserved for the master; expected another element name"
            )
        chain[e], variables[chain[e]] = element_model(path, f"{where}.{e}", model)
    per_muscle: dict[str, dict[str, str]] = {}
    for m, per in spec.chain_overrides.items():
        for e, model in per.items():
            f = f"muscles.chain_overrides.{m}.{e}"
            if e not in chain:
                raise InputError(path, f, f"expected an element of the chain ({', '.join(chain)})")
            key, v = element_model(path, f, model)
            base = variables[chain[e]]
            if _face(v) != _face(base):
                want = ", ".join(
                    f"{x['causality']} {n}" for n, x in base.items() if x["causality"] in ("input", "output")
                )
                raise InputError(
                    path, f, f"expected a model with the inputs and outputs of {Path(chain[e]).name} ({want})"
                )
            variables.setdefault(key, v)
            per_muscle.setdefault(e, {})[m] = key
    label = {
        m: (Path(m).name if is_fmu_file(m) else m)
        for m in [*chain.values(), *(k for d in per_muscle.values() for k in d.values())]
    }
    return _Chain(path, chain, per_muscle, variables, label)


def _check_end(ch: _Chain, e: str, v: str, causality: str, field_: str) -> str | None:
    """Check one end of a connection; its unit (None: undeclared)."""
    path = ch.path
    if e in MASTER:
        allowed = (MASTER_OUTPUTS if causality == "output" else MASTER_INPUTS).get(e, ())
        if v not in allowed:
            role = "a source" if causality == "output" else "a destination"
            raise InputError(
                path, field_, f"expected {e}.{'|'.join(allowed) or '(nothing)'} as {role}, got {e}.{v}"
            )
        return MASTER_UNITS[(e, v)]
    if e not in ch.chain:
        raise InputError(
            path,
            field_,
            f"expected an element of the chain ({', '.join(list(ch.chain) + list(MASTER))}), got '{e}'",
        )
    units = set()
    for model in ch.models(e):
        m, info = ch.label[model], ch.variables[model].get(v)
        if info is None or info["causality"] != causality:
            have = [n for n, d in ch.variables[model].items() if d["causality"] == causality]
            raise InputError(path, field_, f"expected an {causality} of {m} ({', '.join(have)}), got '{v}'")
        if not real_scalar(info):
            raise InputError(
                path,
                field_,
                f"expected a scalar Real/Float64 {causality} of {m}, got '{v}' of type {type_label(info)}",
            )
        units.add(info.get("unit"))
    declared = sorted(u for u in units if u)
    if len(declared) > 1:
        raise InputError(
            path, field_, f"expected one unit for {e}.{v} in every muscle's model, got {', '.join(declared)}"
        )
    return declared[0] if declared else None


def _connect(ch: _Chain, connections: list[str]) -> tuple[dict, dict]:
    """Each connection checked at both ends: (element, input) -> its source, and body input -> source."""
    source: dict[tuple[str, str], tuple[str, str]] = {}
    to_master: dict[str, tuple[str, str]] = {}
    for k, c in enumerate(connections):
        f = f"muscles.connections[{k}]"
        a, b = (s.strip() for s in c.split("->"))
        (ae, av), (be, bv) = a.split("."), b.split(".")
        ua, ub = _check_end(ch, ae, av, "output", f), _check_end(ch, be, bv, "input", f)
        if ua and ub and ua != ub:
            raise InputError(
                ch.path, f, f"expected the same unit at both ends, got {a} in {ua} and {b} in {ub}"
            )
        if (be, bv) in source or (be == "body" and bv in to_master):
            raise InputError(ch.path, f, f"expected each input connected once, got a second source for {b}")
        if be == "body":
            to_master[bv] = (ae, av)
        else:
            source[(be, bv)] = (ae, av)
    return source, to_master


def _check_inputs_connected(ch: _Chain, source: dict, to_master: dict) -> None:
    """Every scalar Real input of the chain and of the body has a source (others keep their start)."""
    for e, model in ch.chain.items():
        for v, d in ch.variables[model].items():
            if d["causality"] == "input" and real_scalar(d) and (e, v) not in source:
                raise InputError(
                    ch.path,
                    "muscles.connections",
                    f"expected a connection into {e}.{v} ({ch.label[model]} input)",
                )
    for v in MASTER_INPUTS["body"]:
        if v not in to_master:
            raise InputError(ch.path, "muscles.connections", f"expected a connection into body.{v}")


def _check_element_params(ch: _Chain, field_: str, e: str, params: dict, muscle: str | None = None) -> None:
    """Against every model of the element, or the one of `muscle`'s chain."""
    if e not in ch.chain:
        raise InputError(ch.path, field_, f"expected an element of the chain ({', '.join(ch.chain)})")
    for model in ch.models(e) if muscle is None else [ch.per_muscle.get(e, {}).get(muscle, ch.chain[e])]:
        _check_params(ch.path, field_, params, ch.variables[model], ch.label[model])


def _merged(ch: _Chain) -> dict[str, dict]:
    """Per element, its variables over every muscle's models: an output feeds an input through if it
    does in any of them."""
    return {
        e: {
            v: {
                **d,
                "depends_on": sorted(
                    {i for mm in ch.models(e) for i in ch.variables[mm][v].get("depends_on", [])}
                ),
            }
            if d["causality"] == "output"
            else d
            for v, d in ch.variables[model].items()
        }
        for e, model in ch.chain.items()
    }


def _check_params(path, field_, params, have: dict, m: str) -> None:
    """Every name in `params` a scalar Real parameter of model `m` (its variables `have`)."""
    declared = {n for n, d in have.items() if d["causality"] == "parameter" and real_scalar(d)}
    for p in params:
        if p not in declared:
            if p in have and have[p]["causality"] == "parameter":
                raise InputError(
                    path,
                    f"{field_}.{p}",
                    f"expected a scalar Real/Float64 parameter of {m}, got '{p}' of type "
                    f"{type_label(have[p])}",
                )
            raise InputError(
                path, f"{field_}.{p}", f"expected a parameter of {m} ({', '.join(sorted(declared))})"
            )


def _plan(chain, variables, source, path, label) -> list[Visit]:
    """Topological order of the feed-through outputs (those that depend on inputs)."""
    nodes: list[tuple[str, str]] = []
    deps: dict[tuple[str, str], list[tuple[str, str]]] = {}
    for e, model in chain.items():
        for v, d in variables[model].items():
            if d["causality"] == "output" and real_scalar(d) and d.get("depends_on"):
                nodes.append((e, v))
    node_set = set(nodes)
    for n in nodes:
        e, v = n
        ups = [source[(e, i)] for i in variables[chain[e]][v]["depends_on"] if (e, i) in source]
        deps[n] = [u for u in ups if u in node_set]
    order: list[tuple[str, str]] = []
    done: set[tuple[str, str]] = set()
    pending = list(nodes)
    while pending:
        ready = [n for n in pending if all(u in done for u in deps[n])]
        if not ready:
            loop = ", ".join(f"{e}.{v}" for e, v in pending)
            vague = sorted(
                {
                    label[chain[e]]
                    for e, v in pending
                    if not variables[chain[e]][v].get("dependencies_declared", True)
                }
            )
            hint = ""
            if vague:
                hint = (
                    f" ({', '.join(vague)} declares no output dependencies, so each output may feed"
                    ' through every input: declare them in its modelDescription.xml, e.g. dependencies=""'
                    " for a state)"
                )
            raise InputError(
                path, "muscles.connections", f"expected no algebraic loop, got one through {loop}{hint}"
            )
        same = [r for r in ready if order and r[0] == order[-1][0]]
        n = (same or ready)[0]  # stay on the same element while we can: fewer calls per step
        order.append(n)
        done.add(n)
        pending.remove(n)
    visits: list[Visit] = []
    for e, v in order:
        if visits and visits[-1].element == e:
            prev = visits[-1]
            outs = prev.outputs + (v,)
        else:
            outs = (v,)
        ins = tuple(
            sorted(
                {i for o in outs for i in variables[chain[e]][o]["depends_on"] if (e, i) in source},
                key=list(variables[chain[e]]).index,
            )
        )
        visit = Visit(e, ins, outs)
        if visits and visits[-1].element == e:
            visits[-1] = visit
        else:
            visits.append(visit)
    return visits
