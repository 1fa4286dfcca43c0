"""Load a YAML file into a pydantic schema, turning every failure into one `InputError` line."""

from __future__ import annotations

import re
from pathlib import Path
from typing import TypeVar

import yaml
from pydantic import BaseModel, ValidationError

from common.errors import InputError

M = TypeVar("M", bound=BaseModel)


def read_mapping(path: Path) -> dict:
    """The top-level mapping of a YAML file, or an InputError saying why there is none."""
    path = Path(path)
    if not path.is_file():
        raise InputError(
            path, "", "file not found" if not path.exists() else "expected a file, got a directory"
        )
    try:
        text = path.read_bytes().decode("utf-8")
    except UnicodeDecodeError as e:
        raise InputError(path, "", f"expected UTF-8 YAML text, got binary data (byte {e.start})") from None
    if "\x00" in text:
        raise InputError(path, "", "expected YAML text, got binary data (NUL byte)")
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(e, "problem", None) or str(e).splitlines()[0]
        raise InputError(path, where, f"expected valid YAML: {problem}") from None
    except RecursionError:
        raise InputError(path, "", "expected valid YAML: nesting too deep") from None
    if data is None:
        raise InputError(path, "", "expected a YAML mapping, got an empty file")
    if not isinstance(data, dict):
        raise InputError(path, "", f"expected a YAML mapping at the top level, got {type(data).__name__}")
    return data


def _loc(loc: tuple) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


def validation_error(path: Path, err: ValidationError) -> InputError:
    """The first pydantic error as one line: field path and what was expected, with the bad value."""
    e = err.errors()[0]
    loc = _loc(
        tuple(p for p in e["loc"] if not (isinstance(p, str) and p.startswith(("function-", "tagged-union"))))
    )
    kind, msg = e["type"], e["msg"]
    if kind == "extra_forbidden":
        msg = "unknown key"
    elif kind == "missing":
        msg = "required field is missing"
    else:
        val = e.get("input")
        shown = repr(val)
        if len(shown) > 60:
            shown = shown[:57] + "..."
        msg = re.sub(r"^Input should (be )?", "", msg)
        msg = (
            f"expected {msg[0].lower()}{msg[1:]}"
            if not msg.lower().startswith(("expected", "value error"))
            else msg
        )
        msg = msg.replace("Value error, ", "")
        if kind not in ("value_error",):
            msg += f", got {shown}"
    m = re.match(r"^([A-Za-z_][\w\[\]\.]*): (.*)$", msg)
    if m:  # a validator that names the field itself, relative to where it runs
        sub = m.group(1)
        head, _, last = loc.rpartition(".")
        if not loc or sub.startswith(loc):
            loc = sub
        elif re.match(rf"{re.escape(last)}\b", sub):  # a list validator naming its own items
            loc = f"{head}.{sub}" if head else sub
        else:
            loc = f"{loc}.{sub}"
        msg = m.group(2)
    if len(err.errors()) > 1:
        msg += f" (and {len(err.errors()) - 1} more problem(s))"
    return InputError(path, loc, msg)


def load(path: Path, schema: type[M], **context) -> M:
    """Parse `path` with `schema`; pydantic context gets `file` (for relative paths) plus `context`."""
    return validate(path, read_mapping(path), schema, **context)


def validate(path: Path, data: dict, schema: type[M], **context) -> M:
    """`load` of the mapping already read from `path`."""
    try:
        return schema.model_validate(data, context={"file": Path(path), **context})
    except ValidationError as err:
        raise validation_error(path, err) from None
