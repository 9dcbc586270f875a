"""The console commands' entry points: each loads its module inside a guard, so that a Ctrl-C while the
package, numpy and the core library load ends in the command's one interrupt line, not a traceback."""

import sys


def _interrupted(prog: str) -> int:
    print(f"\n{prog}: interrupted", file=sys.stderr)
    return 130


def tournament() -> int:
    """tpot-tournament (tpot.league.cli.main)."""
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
