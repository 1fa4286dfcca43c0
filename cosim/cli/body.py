"""The body commands: `cosim body check MODEL.osim` says what an OpenSim model holds and what the
platform imports of it; `cosim body lengths MODEL --poses POSES.json` measures its muscle paths."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import click

#: The curves the platform's muscle FMU uses
PLATFORM_CURVES = "De Groote-Fregly 2016"


def summary(model) -> dict:
    """What an OsimModel holds, by kind: bodies, joints, coordinates, muscles, wraps, drops."""
    from body.osim import CURVES

    coupled = {c.dependent_coordinate_name for c in model.constraints}
    coords = model.coordinates
    free = [c.name for c in coords if not (c.locked or c.prescribed or c.name in coupled)]
    points = Counter(p.type for m in model.muscles for p in m.path.points)
    classes = Counter(m.type for m in model.muscles)
    return {
        "file": model.file,
        "name": model.name,
        "version": model.version,
        "gravity": list(model.gravity),
        "bodies": [b.name for b in model.bodies],
        "joints": dict(Counter(j.type for j in model.joints)),
        "coordinates": {
            "count": len(coords),
            "dof": len(free),
            "locked": [c.name for c in coords if c.locked],
            "coupled": sorted(coupled),
            "prescribed": [c.name for c in coords if c.prescribed],
            "motion_types": dict(Counter(c.motion_type for c in coords)),
        },
        "muscles": dict(classes),
        "muscle_count": len(model.muscles),
        "curves": {k: CURVES.get(k, "curves of its own") for k in classes},
        "platform_curves": PLATFORM_CURVES,
        "path_points": dict(points),
        "wrap_objects": dict(Counter(w.type for w in model.wrap_objects)),
        "dropped": list(model.warnings),
    }


def imported(model) -> tuple[dict, Exception | None]:
    """What the platform makes of an OsimModel (its bones, DOF, muscles), and the InputError that
    says why it cannot import it (or None)."""
    from body.osim import to_body_model
    from common.errors import InputError

    try:
        b = to_body_model(model)
    except InputError as e:
        return {"ok": False, "error": str(e)}, e
    return {
        "ok": True,
        "bones": len(b.bones),
        "massless": sum(1 for x in b.bones if x.mass == 0),
        "dof": b.dofs,
        "muscles": len(b.muscles),
        "conditional_points": sum(1 for m in b.muscles for p in m.path if p.when is not None),
        "wraps": sum(len(m.wraps) for m in b.muscles),
    }, None


def _counts(d: dict) -> str:
    return ", ".join(f"{k} {v}" for k, v in sorted(d.items(), key=lambda kv: (-kv[1], kv[0]))) or "none"


def report(s: dict) -> str:
    """The summary as lines of text."""
    c = s["coordinates"]
    lines = [
        f"{s['file']}: model {s['name']!r} (OpenSim document version {s['version']})",
        f"bodies {len(s['bodies'])}: {', '.join(s['bodies']) or 'none'}",
        f"joints {sum(s['joints'].values())}: {_counts(s['joints'])}",
        f"coordinates {c['count']} ({_counts(c['motion_types'])}): {c['dof']} DOF free; "
        f"locked: {', '.join(c['locked']) or 'none'}; coupled: {', '.join(c['coupled']) or 'none'}"
        + (f"; prescribed: {', '.join(c['prescribed'])}" if c["prescribed"] else ""),
        f"muscles {s['muscle_count']}: {_counts(s['muscles'])}",
        f"path points: {_counts(s['path_points'])}",
        f"wrap objects {sum(s['wrap_objects'].values())}: {_counts(s['wrap_objects'])}",
    ]
    for k, v in s["curves"].items():
        lines.append(f"curves: {k}: {v}; the platform's muscle FMU uses {s['platform_curves']}'s")
    lines.append(f"dropped {len(s['dropped'])}" + (":" if s["dropped"] else ""))
    shown = [d for d in s["dropped"] if "/attached_geometry:" not in d]
    if len(shown) < len(s["dropped"]):
        lines.append(f"  display geometry of {len(s['dropped']) - len(shown)} frames (not needed)")
    by_why: dict[str, list[str]] = {}
    for d in shown:
        element, why = d[len("dropped ") :].split(": ", 1)
        by_why.setdefault(why, []).append(element)
    for why, elements in by_why.items():
        if len(elements) > 3:
            lines.append(f"  {len(elements)} x {why}: {', '.join(elements[:3])}, ...")
        else:
            lines += [f"  {e}: {why}" for e in elements]
    p = s.get("platform")
    if p and p["ok"]:
        lines.append(
            f"platform: {p['bones']} bones ({p['massless']} massless, between a joint's axes), "
            f"{p['dof']} DOF, {p['muscles']} muscles, {p['conditional_points']} conditional points, "
            f"{p['wraps']} wraps"
        )
    elif p:
        lines.append("platform: cannot import it (below)")
    return "\n".join(lines)


@click.group()
def body() -> None:
    """Bodies from files of other tools: check a model, measure its muscle paths."""


@body.command("check")
@click.argument("model_file", type=click.Path(dir_okay=False))
@click.option(
    "--json", "json_out", type=click.Path(dir_okay=False), default=None, help="Also write the report as JSON."
)
def body_check(model_file, json_out) -> None:
    """Read an OpenSim model (.osim, OpenSim 3.3 or 4.x) and list its bodies, joints, coordinates, muscles,
    wrap objects, what the platform drops and what it imports; exit 2 with one line if it cannot be
    read or imported."""
    from body.osim import read_osim
    from common.files import atomic_write_json

    model = read_osim(model_file)
    platform, error = imported(model)
    s = summary(model) | {"platform": platform}
    click.echo(report(s))
    if json_out:
        atomic_write_json(json_out, s, end="\n", indent=2)
    if error is not None:
        raise error


def read_poses(path: str) -> list[dict[str, float]]:
    """A JSON list of poses, each an object of numbers by coordinate name (bad input: InputError)."""
    import json
    import math

    from common.errors import InputError

    try:
        data = json.loads(Path(path).read_text())
    except OSError as e:
        raise InputError(path, "", f"cannot read the file: {e.strerror}") from None
    except ValueError as e:
        raise InputError(path, "", f"expected JSON: {e}") from None
    if not isinstance(data, list):
        raise InputError(path, "", f"expected a list of poses, got {type(data).__name__}")
    for k, pose in enumerate(data):
        if not isinstance(pose, dict):
            raise InputError(
                path, f"[{k}]", f"expected an object of coordinate values, got {type(pose).__name__}"
            )
        for name, v in pose.items():
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise InputError(path, f"[{k}].{name}", f"expected a finite number, got {v!r}")
    return data


@body.command("lengths")
@click.argument("model_file", type=click.Path(dir_okay=False))
@click.option(
    "--poses",
    "poses_file",
    type=click.Path(dir_okay=False),
    default=None,
    help="JSON list of poses: objects of coordinate values by name (default: one pose, the defaults).",
)
@click.option(
    "--json",
    "json_out",
    type=click.Path(dir_okay=False),
    default=None,
    help="Write the result here (default: stdout).",
)
def body_lengths(model_file, poses_file, json_out) -> None:
    """Muscle path lengths (m) and moment arms (m, -dL/dq as OpenSim signs them) of a body model
    (.yaml or .osim) at each pose."""
    import json

    from body import load_model
    from body.geometry import path_geometry
    from common.errors import InputError
    from common.files import atomic_write_json

    model = load_model(Path(model_file))
    poses = [{}] if poses_file is None else read_poses(poses_file)
    coords = {c.name for c in model.free_coordinates()}
    for k, pose in enumerate(poses):
        for name in pose:
            why = model.not_free(name)
            if why is not None:
                raise InputError(
                    poses_file, f"[{k}].{name}", f"{why}; expected one of {', '.join(sorted(coords))}"
                )
    result = path_geometry(model, poses)
    if json_out:
        atomic_write_json(json_out, result, end="\n", indent=1)
        click.echo(f"{len(poses)} poses, {len(model.muscles)} muscles: {json_out}", err=True)
    else:
        click.echo(json.dumps(result, indent=1))
