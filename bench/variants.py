"""A scenario file with some fields changed, for a bench: written beside the original (so its
relative paths still resolve, and processes that read the file, a split host, the learner, the
workers, see the change), removed afterwards."""

from __future__ import annotations

from contextlib import contextmanager
from pathlib import Path

import yaml


def _merge(a: dict, b: dict) -> dict:
    return {**a, **{k: _merge(a.get(k) or {}, v) if isinstance(v, dict) else v for k, v in b.items()}}


@contextmanager
def scenario_variant(source: Path, changes: dict, label: str):
    """Path of `source` with `changes` (nested dicts) merged in, as `.<stem>.<label>.yaml`."""
    source = Path(source).resolve()
    path = source.with_name(f".{source.stem}.{label}.yaml")
    path.write_text(yaml.safe_dump(_merge(yaml.safe_load(source.read_text()), changes)))
    try:
        yield path
    finally:
        path.unlink(missing_ok=True)
