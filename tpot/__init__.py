"""tpot-rl: team-partitioned, opaque-transition reinforcement learning (Stone & Veloso, RoboCup-98),
with the simulated 11-vs-11 soccer world it was made for.

``CoreError`` and ``__version__`` come from the binding (:mod:`tpot._core`, which loads the core library)
when first asked for, so that ``import tpot`` alone loads nothing: the commands (:mod:`tpot.entry`) can
then answer a Ctrl-C from their first moment."""

__all__ = ["CoreError", "__version__"]


def __getattr__(name: str):
    if name == "CoreError":
        from ._core import CoreError
        return CoreError
    if name == "__version__":
        from ._core import version
        return version()
    raise AttributeError(f"module 'tpot' has no attribute {name!r}")
