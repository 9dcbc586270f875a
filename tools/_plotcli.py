"""What the plot tools share: the results folder argument, the output folder, formats, and errors."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tpot.league import ResultsError  # noqa: E402
from tpot.plots import LeagueResults, save_figure  # noqa: E402


def parser(prog: str, description: str, epilog: str) -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog=prog, description=description, epilog=epilog,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir", metavar="DIR", help="a tpot-tournament results folder")
    ap.add_argument("-o", "--out", metavar="FOLDER", help="where the figures go (default: DIR/plots)")
    ap.add_argument("--formats", default="png,svg", help="comma-separated file formats (default: png,svg)")
    ap.add_argument("--partial", action="store_true",
                    help="plot an unfinished league (a running or stopped one) from the games it has")
    return ap


def run(prog: str, ap: argparse.ArgumentParser, argv, make) -> int:
    """Parses argv, loads the folder, and calls make(results, args) -> [(stem, figure)]; saves each."""
    args = ap.parse_args(argv)
    formats = tuple(f.strip().lstrip(".") for f in args.formats.split(",") if f.strip())
    try:
        res = LeagueResults.load(args.dir, allow_partial=args.partial)
        figures = make(res, args)
    except (ResultsError, ValueError) as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return 2
    out = Path(args.out) if args.out else Path(args.dir) / "plots"
    for stem, fig in figures:
        for path in save_figure(fig, out, stem, formats):
            print(path)
    return 0
