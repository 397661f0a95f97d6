"""dcmwalk: DCM-based walking control for humanoid robots (C++ core, Python front end)."""
import os as _os
import sys as _sys

# The C++ core finds robot configs and the environment's share/ (robot descriptions) through these.
_os.environ.setdefault("DCMWALK_DATA_DIR", _os.path.join(_os.path.dirname(__file__), "data"))
_os.environ.setdefault("DCMWALK_SHARE", _os.path.join(_sys.prefix, "share"))

from . import _core  # noqa: E402

__version__ = _core.version()
ConfigError = _core.ConfigError
PlanError = _core.PlanError
# The controller as a component, ticked from any loop, and our MuJoCo plant (see python/component_bindings.cpp).
WalkingController = _core.WalkingController
Plant = _core.Plant
