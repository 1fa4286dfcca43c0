"""Bodies: skeleton models read from YAML or OpenSim files, muscle path geometry, DART and pymunk
backends.

`load_model(path)` reads a model file (`.yaml`, or `.osim` translated by body.osim);
`load_body(model_path, engine)` returns an object with the `Body` interface (body.base).
"""

from pathlib import Path

from body import model as _schema
from body.base import Body

__all__ = ["Body", "load_body", "load_model"]


def load_model(path: Path) -> _schema.BodyModel:
    """Read and check a body model file: the platform's YAML, or an OpenSim model (`.osim`)."""
    path = Path(path)
    if path.suffix.lower() == ".osim":
        from body.osim import read_osim, to_body_model

        return to_body_model(read_osim(path))
    return _schema.load_model(path)


def load_body(
    model_path: Path, engine: str = "dart", target=None, seed: int = 0, friction: str = "solve"
) -> Body:
    """Read a model file and build it in the named engine ('dart' or 'pymunk'); a target
    (body.model.Target; default: the model's own `target` block) is placed by the seed.
    `friction` picks DART's joint friction solver ('solve': body.joint_friction, or 'dart')."""
    model = load_model(Path(model_path))
    target = target if target is not None else model.target
    if engine == "dart":
        from body.dart_body import DartBody

        return DartBody(model, target=target, seed=seed, friction=friction)
    if engine == "pymunk":
        from body.pymunk_body import PymunkBody

        return PymunkBody(model, source=Path(model_path), target=target, seed=seed)
    raise ValueError(f"unknown body engine {engine!r}: expected 'dart' or 'pymunk'")
