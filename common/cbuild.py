"""Compile C with the system compiler, into a cache shared by everything the project compiles.

One compiler (``$CC``, default ``cc``), one set of flags and one cache root,
``$XDG_CACHE_HOME/cosim/`` (default ``~/.cache``): the FMUs (``fmus.build``, under ``fmus/``)
and the project's own compiled helpers (the FMU batch stepper, the muscle-path kernel, each under
its own name) are keyed by what determines their binary -- sources, flags, compiler and its
version -- and built in a temporary directory renamed into place, so concurrent processes don't
collide and an unchanged source is never rebuilt.
"""

from __future__ import annotations

import hashlib
import os
import platform
import subprocess
import tempfile
from pathlib import Path

CFLAGS = ["-O3", "-fPIC", "-shared", "-std=c99", "-Wall", "-fvisibility=hidden"]
LIBS = ["-lm"]


class BuildError(RuntimeError):
    """The C compiler failed (or is missing); the message carries its stderr."""


def compiler() -> list[str]:
    """The C compiler command: ``$CC`` split into words, default ``cc``."""
    return (os.environ.get("CC") or "cc").split()


_VERSION_CACHE: dict[tuple[str, ...], str] = {}


def compiler_version(cc: list[str]) -> str:
    """``cc --version``'s output (asked once per process): part of every cache key."""
    key = tuple(cc)
    if key not in _VERSION_CACHE:
        try:
            r = subprocess.run([*cc, "--version"], capture_output=True, text=True, timeout=60)
        except (OSError, subprocess.SubprocessError) as e:
            raise BuildError(f"C compiler {' '.join(cc)!r} not usable: {e}") from e
        if r.returncode != 0:
            raise BuildError(f"'{' '.join(cc)} --version' failed:\n{r.stderr}")
        _VERSION_CACHE[key] = r.stdout
    return _VERSION_CACHE[key]


def shared_library_suffix() -> str:
    return ".dylib" if platform.system() == "Darwin" else ".so"


def cache_root() -> Path:
    """``$XDG_CACHE_HOME/cosim`` (default ``~/.cache/cosim``): one folder per compiled thing."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "cosim"


def build_library(source: Path, name: str, headers: tuple[Path, ...] = ()) -> Path:
    """Compile one C file into a shared library under ``cache_root()/<name>/<hash>/``, keyed by
    the source, the `headers` it includes, the flags and the compiler; return its path (built on
    first use)."""
    source = Path(source)
    cc = compiler()
    h = hashlib.sha256()
    h.update(repr((cc, CFLAGS, LIBS, platform.machine(), platform.system())).encode())
    h.update(compiler_version(cc).encode())
    h.update(source.read_bytes())
    for header in headers:
        h.update(Path(header).read_bytes())
    out = cache_root() / name / h.hexdigest()[:20] / (name + shared_library_suffix())
    if out.is_file():
        return out
    out.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix=f"{name}-build-", dir=out.parent) as tmp:
        lib = Path(tmp) / out.name
        cmd = [*cc, *CFLAGS, "-o", str(lib), str(source), *LIBS]
        try:
            r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        except (OSError, subprocess.SubprocessError) as e:
            raise BuildError(f"building {source.name}: cannot run the C compiler: {e}") from e
        if r.returncode != 0:
            raise BuildError(
                f"building {source.name} failed (exit {r.returncode}):\n$ {' '.join(cmd)}\n{r.stderr.strip()}"
            )
        os.replace(lib, out)
    return out
