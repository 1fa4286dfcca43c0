"""Connections between the elements of a muscle chain, checked against the FMUs' variables.

From the scenario's connection list and each FMU's declared output dependencies this builds the
evaluation plan: the feed-through outputs in dependency order (Gauss-Seidel), grouped into one
set-inputs/get-outputs call per element visit. An algebraic loop is an input error.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import fmus
from cosim.errors import InputError

MASTER = ("drive", "body")


@dataclass(frozen=True)
class Visit:
    element: str
    inputs: tuple[str, ...]  # inputs to set (from their sources) before reading the outputs
    outputs: tuple[str, ...]


@dataclass
class Wiring:
    elements: dict[str, str]  # element -> FMU model name
    source: dict[tuple[str, str], tuple[str, str]]  # (element, input) -> (element | drive | body, output)
    plan: list[Visit]  # feed-through evaluation, in order
    state_inputs: dict[str, tuple[str, ...]]  # per element, inputs set just before doStep
    to_master: dict[str, tuple[str, str]]  # body input -> (element, output)
    variables: dict[str, dict] = field(default_factory=dict)  # model -> fmus.describe(model)

    def slots(self) -> list[tuple[str, str]]:
        """Every value the chain carries per muscle: master sources, then each element's outputs."""
        out = [("drive", "voltage"), ("body", "length"), ("body", "speed")]
        for e, model in self.elements.items():
            out += [(e, v) for v, d in self.variables[model].items() if d["causality"] == "output"]
        return out


def check_wiring(scenario, path: Path | str) -> Wiring:
    from cosim.scenario import MASTER_INPUTS, MASTER_OUTPUTS

    spec = scenario.muscles
    where = "muscles.chain"
    variables: dict[str, dict] = {}
    for e, model in spec.chain.items():
        if e in MASTER:
            raise InputError(path, f"{where}.{e}", f"'{e}' is reserved for the master; expected another element name")
        if model not in fmus.MODELS:
            raise InputError(path, f"{where}.{e}", f"expected one of the FMU models {', '.join(fmus.MODELS)}, got {model!r}")
        variables[model] = fmus.describe(model)

    def var(e: str, v: str, causality: str, field_: str):
        if e in MASTER:
            allowed = (MASTER_OUTPUTS if causality == "output" else MASTER_INPUTS).get(e, ())
            if v not in allowed:
                raise InputError(path, field_, f"expected {e}.{'|'.join(allowed) or '(nothing)'} as {'a source' if causality == 'output' else 'a destination'}, got {e}.{v}")
            return
        if e not in spec.chain:
            raise InputError(path, field_, f"expected an element of the chain ({', '.join(list(spec.chain) + list(MASTER))}), got '{e}'")
        info = variables[spec.chain[e]].get(v)
        if info is None or info["causality"] != causality:
            have = [n for n, d in variables[spec.chain[e]].items() if d["causality"] == causality]
            raise InputError(path, field_, f"expected an {causality} of {spec.chain[e]} ({', '.join(have)}), got '{v}'")

    source: dict[tuple[str, str], tuple[str, str]] = {}
    to_master: dict[str, tuple[str, str]] = {}
    for k, c in enumerate(spec.connections):
        f = f"muscles.connections[{k}]"
        a, b = (s.strip() for s in c.split("->"))
        (ae, av), (be, bv) = a.split("."), b.split(".")
        var(ae, av, "output", f)
        var(be, bv, "input", f)
        if (be, bv) in source or (be == "body" and bv in to_master):
            raise InputError(path, f, f"expected each input connected once, got a second source for {b}")
        if be == "body":
            to_master[bv] = (ae, av)
        else:
            source[(be, bv)] = (ae, av)
    for e, model in spec.chain.items():
        for v, d in variables[model].items():
            if d["causality"] == "input" and (e, v) not in source:
                raise InputError(path, "muscles.connections", f"expected a connection into {e}.{v} ({model} input)")
    for v in MASTER_INPUTS["body"]:
        if v not in to_master:
            raise InputError(path, "muscles.connections", f"expected a connection into body.{v}")
    for k, e in enumerate(spec.parameters):
        _check_params(path, f"muscles.parameters.{e}", e, spec.parameters[e], spec.chain, variables)
    for m, per in spec.overrides.items():
        for e, params in per.items():
            _check_params(path, f"muscles.overrides.{m}.{e}", e, params, spec.chain, variables)

    plan = _plan(spec.chain, variables, source, path)
    state_inputs = {e: tuple(v for v, d in variables[model].items() if d["causality"] == "input")
                    for e, model in spec.chain.items()}
    return Wiring(dict(spec.chain), source, plan, state_inputs, to_master, variables)


def _check_params(path, field_, e, params, chain, variables):
    if e not in chain:
        raise InputError(path, field_, f"expected an element of the chain ({', '.join(chain)})")
    declared = {n for n, d in variables[chain[e]].items() if d["causality"] == "parameter"}
    for p in params:
        if p not in declared:
            raise InputError(path, f"{field_}.{p}", f"expected a parameter of {chain[e]} ({', '.join(sorted(declared))})")


def _plan(chain, variables, source, path) -> list[Visit]:
    """Topological order of the feed-through outputs (those that depend on inputs)."""
    nodes: list[tuple[str, str]] = []
    deps: dict[tuple[str, str], list[tuple[str, str]]] = {}
    for e, model in chain.items():
        for v, d in variables[model].items():
            if d["causality"] == "output" and d.get("depends_on"):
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
            raise InputError(path, "muscles.connections", f"expected no algebraic loop, got one through {loop}")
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
        ins = tuple(sorted({i for o in outs for i in variables[chain[e]][o]["depends_on"] if (e, i) in source},
                           key=list(variables[chain[e]]).index))
        visit = Visit(e, ins, outs)
        if visits and visits[-1].element == e:
            visits[-1] = visit
        else:
            visits.append(visit)
    return visits
