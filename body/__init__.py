"""Bodies: skeleton models read from YAML, muscle path geometry, DART and pymunk backends.

`load_body(model_path, engine)` returns an object with the `Body` interface (body.base).
"""

from body.base import Body, load_body

__all__ = ["Body", "load_body"]
