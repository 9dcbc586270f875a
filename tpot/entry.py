"""The console commands' entry points: each loads its module inside a guard, so that a Ctrl-C while the
package, numpy and the core library load ends in the command's one interrupt line, not a traceback."""

import os
import sys

# A league's process plays its games itself (--jobs 1) or forks the workers that do (tpot.league.executors),
# and none of them calls BLAS. Set before numpy loads, one thread spares the CPU that OpenBLAS's pool spins
# away (about 0.1 s here as numpy loads, and again after every fork that the pool is made anew for), and
# forked workers inherit it. A value the user set is kept. The same limits as the workers'
# (tpot.league.executors.WORKER_THREAD_LIMITS, which imports numpy).
LEAGUE_THREAD_LIMITS = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}


def limit_league_threads() -> None:
    """This process's BLAS and OpenMP threads: one each (LEAGUE_THREAD_LIMITS) where the user set none; it
    must run before numpy loads."""
    for name, value in LEAGUE_THREAD_LIMITS.items():
        os.environ.setdefault(name, value)


def _interrupted(prog: str) -> int:
    print(f"\n{prog}: interrupted", file=sys.stderr)
    return 130


def tournament() -> int:
    """tpot-tournament (tpot.league.cli.main)."""
    limit_league_threads()
    try:
        from .league.cli import main
    except KeyboardInterrupt:
        return _interrupted("tpot-tournament")
    return main()


def train_pass_dt() -> int:
    """tpot-train-pass-dt (tpot.passdt.main)."""
    try:
        from .passdt import main
    except KeyboardInterrupt:
        return _interrupted("tpot-train-pass-dt")
    try:
        return main()
    except KeyboardInterrupt:
        return _interrupted("tpot-train-pass-dt")
