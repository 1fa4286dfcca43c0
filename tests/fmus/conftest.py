"""Shared fixtures: the six FMUs are built once per test session into a temp dir."""

from __future__ import annotations

from pathlib import Path

import pytest

import fmus
from fmus.build import fmu_filename


@pytest.fixture(scope="session")
def fmu_dir(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("fmus")
    fmus.build(out)
    return out


@pytest.fixture(scope="session")
def fmu_file(fmu_dir):
    """fmu_file(name, version) -> path of the built FMU."""

    def get(name: str, version: int = 2) -> Path:
        return fmu_dir / fmu_filename(name, version)

    return get


@pytest.fixture
def slave(fmu_file):
    """slave(name, version=2, params=None, instance=...) -> an open Slave, closed afterwards."""
    opened = []

    def make(name: str, version: int = 2, params=None, instance: str | None = None):
        s = fmus.Slave(fmu_file(name, version), instance or f"test.{name}", params)
        opened.append(s)
        return s

    yield make
    for s in opened:
        s.close()
