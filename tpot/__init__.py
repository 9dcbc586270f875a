"""tpot-rl: team-partitioned, opaque-transition reinforcement learning (Stone & Veloso, RoboCup-98),
with the simulated 11-vs-11 soccer world it was made for."""

from ._core import CoreError, version as _core_version

__version__ = _core_version()

__all__ = ["CoreError", "__version__"]
