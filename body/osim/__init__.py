"""OpenSim 4.x model files (.osim) read as data, without OpenSim: `read_osim(path)` returns an
`OsimModel` of OpenSim's own objects and names (bodies, joints and their frames and coordinates,
coupler constraints, muscles with their geometry paths, wrap objects), in the file's units (SI,
radians), with nothing computed. What the platform does without (display geometry, markers,
probes, controllers, forces that are not muscles) is listed in `OsimModel.dropped`; bad input is a
one-line `InputError` naming the file and the element path
(e.g. `JointSet/CustomJoint[elbow]/SpatialTransform/rotation1/function`). Names are kept verbatim.

OpenSim 3.x files (Version 30000: joints nested in bodies) are rewritten into the 4.x layout first,
as OpenSim 4 does (body.osim.legacy); older files and OpenSim 4 pre-releases are refused by version.
`to_body_model(model)` translates it into the platform's body model (body.osim.translate).
"""

from body.osim.reader import CURVES, read_osim
from body.osim.translate import to_body_model
from body.osim.types import *  # noqa: F403
from body.osim.types import OsimModel

__all__ = ["CURVES", "OsimModel", "read_osim", "to_body_model"]
