#!/usr/bin/env python3
"""A league's report page: writes DIR/report.html (figures in DIR/report/), also for a running league.

    python tools/report.py out/quickstart             # -> out/quickstart/report.html; open it in a browser

tpot-tournament writes the page when a league ends (and after --resume); this rewrites it, e.g. while
the league still runs (the page then says "partial" and shows the games so far). Standings with Elo,
a cross-table, each pairing's scores and figures, the learners' statistics and Q-values, the recorded
games in the HTML player, and the league as resolved; see docs/tools.md.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tpot.league import ResultsError  # noqa: E402


def main(argv=None) -> int:
    doc = __doc__.split("\n\n")
    ap = argparse.ArgumentParser(prog="report.py", description=doc[0], epilog="\n\n".join(doc[1:]),
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir", metavar="DIR", help="a tpot-tournament results folder")
    args = ap.parse_args(argv)
    from tpot.report import write_report
    try:
        path = write_report(args.dir)
    except ResultsError as e:
        print(f"report.py: error: {e}", file=sys.stderr)
        return 2
    print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
