"""Bodies: skeleton models read from YAML or OpenSim files, muscle path geometry, DART and pymunk
backends.

`load_model(path)` reads a model file (`.yaml`, or `.osim` translated by body.osim);
a URDF (`.urdf`), or a muscle file (YAML with a top-level `urdf:` key) on one, is read by body.urdf;
`load_body(model_path, engine)` returns an object with the `Body` interface (body.base).
"""

from pathlib import Path

from body import model as _schema
from body.base import Body
from common import yamlio

__all__ = ["Body", "load_body", "load_model"]


def with_task(model: _schema.BodyModel, task=None, collide=()) -> _schema.BodyModel:
    """The model with another task (if given) and more bones that collide (checked again)."""
    if task is None and not collide:
        return model
    data = model.model_dump()
    if task is not None:
        data["task"] = task.model_dump()
    for b in data["bones"]:
        b["collide"] = b["collide"] or b["name"] in collide
    return _schema.BodyModel.model_validate(data)


def load_model(path: Path) -> _schema.BodyModel:
    """Read and check a body model file: the platform's YAML, an OpenSim model (`.osim`), a URDF
    (`.urdf`) or a muscle file on a URDF (YAML with a top-level `urdf:` key)."""
    path = Path(path)
    if path.suffix.lower() == ".osim":
        from body.osim import read_osim, to_body_model

        return to_body_model(read_osim(path))
    if path.suffix.lower() == ".urdf":
        from body.urdf import read_urdf

        return read_urdf(path)
    data = yamlio.read_mapping(path)
    if "urdf" in data:
        from body.urdf import read_muscle_file

        return read_muscle_file(path, data)
    return yamlio.validate(path, data, _schema.BodyModel)


def load_body(
    model_path: Path,
    engine: str = "dart",
    target=None,
    seed: int = 0,
    friction: str = "solve",
    task=None,
    collide=(),
    substeps: int = 1,
) -> Body:
    """Read a model file and build it in the named engine ('dart' or 'pymunk'); a target
    (body.model.Target; default: the model's own `target` block) is placed by the seed.
    `friction` picks DART's joint friction solver ('solve': body.joint_friction, or 'dart');
    `task` (body.model.Task) replaces the model's, the bones named in `collide` collide too;
    `substeps`: DART steps per step (the tensions held)."""
    model = with_task(load_model(Path(model_path)), task, collide)
    target = target if target is not None else model.target
    if engine == "dart":
        from body.dart_body import DartBody

        return DartBody(model, target=target, seed=seed, friction=friction, substeps=substeps)
    if substeps != 1:
        raise ValueError("substeps are DART's: the pymunk engine takes none")
    if engine == "pymunk":
        from body.pymunk_body import PymunkBody

        return PymunkBody(model, source=Path(model_path), target=target, seed=seed)
    raise ValueError(f"unknown body engine {engine!r}: expected 'dart' or 'pymunk'")
