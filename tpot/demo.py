"""A demonstration match: python -m tpot.demo [--seed N] [--home KIND] [--away KIND]."""

from __future__ import annotations

import argparse
import time

from .match import Match, Team


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="Plays one 10-minute game between two scripted teams and prints the score.")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--home", default="random", help="random, switching, forward or idle")
    ap.add_argument("--away", default="switching")
    args = ap.parse_args(argv)
    m = Match(Team(args.home), Team(args.away), seed=args.seed)
    t0 = time.perf_counter()
    m.play()
    dt = time.perf_counter() - t0
    print(f"{args.home} {m.score[0]} - {m.score[1]} {args.away}   ({m.cycle} cycles in {dt:.2f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
