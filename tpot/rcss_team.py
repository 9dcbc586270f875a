"""One of our teams as another program would play on rcssserver: 11 clients in this process, connected
to a running server (the side it gives them), played to the game's end. What a RoboCup team's start
script does; a league's team of kind external can run it:

    command: python -m tpot.rcss_team --host {host} --port {port} --team forward --name ours

--team: a scripted kind (random, switching, forward). The preset and overrides must be the server's (the
bridge compares them and refuses a game where they differ). Exit status 0 after the game, 1 with one
line on stderr when it fails, 2 for bad arguments."""

from __future__ import annotations

import argparse
import sys

from . import _core
from .match import Match, Team
from .rcss import team_name


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tpot.rcss_team", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--host", default="127.0.0.1")
    ap.add_argument("--port", type=int, required=True)
    ap.add_argument("--team", required=True, choices=[k for k in _core.SCRIPTED_KINDS if k != "idle"])
    ap.add_argument("--name", required=True, help="the team's name (cut to 15 characters)")
    ap.add_argument("--preset", default="rcss-1998", choices=sorted(_core.PRESETS))
    ap.add_argument("--half-cycles", type=int, default=None, help="the league's game_cycles / 2")
    ap.add_argument("--timeout", type=float, default=10.0, help="s without a message before giving up")
    try:
        args = ap.parse_args(argv)
    except SystemExit as e:
        return int(e.code or 0)
    params = {"half_cycles": args.half_cycles} if args.half_cycles else None
    try:
        core = Match(Team(args.team), Team("idle"), preset=args.preset, params=params)
        handle = _core.RcssHandle(core._def, args.host, args.port, _core.RCSS_ANY_SIDE,
                                  (team_name(args.name), "other"), int(args.timeout * 1000))
        while handle.run(1 << 30).reason != _core.RUN_GAME_OVER:
            pass
        handle.close()
    except (_core.CoreError, ValueError) as e:
        print(f"tpot.rcss_team: {' '.join(str(e).split())}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
