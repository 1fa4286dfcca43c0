"""FMI co-simulation FMUs of the muscle actuators, written in C, built on this machine.

* ``MODELS`` -- the model names; ``describe(name)`` -- their variables (from model.yaml).
* ``build(out_dir=None, versions=(2, 3))`` -- compile the FMUs (``<Name>.fmu`` is FMI 2.0,
  ``<Name>_fmi3.fmu`` FMI 3.0); ``fmu_path(name, version=2)`` -- one cached FMU.
* ``Slave`` -- a fast ctypes importer for these (and similar) co-simulation FMUs;
  ``FMUError`` -- raised for any non-OK FMU status or a broken FMU file; ``FMUTerminated`` -- an
  FMU ended the simulation (a clean end, not a fault).
"""

from .build import BuildError, build, fmu_path
from .metadata import MODELS, describe
from .slave import FMUError, FMUTerminated, Slave

__all__ = ["MODELS", "describe", "build", "fmu_path", "BuildError", "Slave", "FMUError", "FMUTerminated"]
