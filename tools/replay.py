#!/usr/bin/env python3
"""Match replays: record one, list a league's, and turn one into a GIF, an HTML page or an rcg log.

    python tools/replay.py record --home random --away switching --seed 1 -o game.replay.npz
    python tools/replay.py list out/quickstart                    # the games a league recorded
    python tools/replay.py html out/quickstart r000-tpot-u1-vs-random/training-g0000   # -> DIR/replays/...html
    python tools/replay.py html game.replay.npz                   # -> game.html (one file, any browser)
    python tools/replay.py gif game.replay.npz --start 0 --end 600 # -> game.gif
    python tools/replay.py rcg game.replay.npz                    # -> game.rcg (rcssmonitor, soccerwindow2)
    python tools/replay.py info game.replay.npz
    python tools/replay.py html out/fig2b-rcss/rcg/r000-tpot-u1-vs-switching-training-0000.rcg.gz  # rcssserver's log

A REPLAY argument is a replay file (.replay.npz, see tpot.replay) or a league's results folder followed
by the name of one of its recordings, as `list` prints it. See docs/tools.md.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tpot.replay import Replay, ReplayError, write_rcg  # noqa: E402


def _colors(text: str) -> tuple[str, str]:
    parts = [p.strip() for p in text.split(",")]
    if len(parts) != 2 or not all(parts):
        raise argparse.ArgumentTypeError(f"expected HOME,AWAY colours (e.g. '#ffd400,#e0203c'), got {text!r}")
    return parts[0], parts[1]


def _param(text: str) -> tuple[str, float]:
    name, _, value = text.partition("=")
    try:
        return name.strip(), float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected NAME=VALUE (e.g. half_cycles=600), got {text!r}") from None


def _open(args) -> tuple[Replay, Path]:
    """The replay the arguments name, and the path outputs are named after."""
    src = Path(args.replay)
    if src.is_dir():
        from tpot.league.replays import REPLAYS_DIR, load_recording
        if not args.name:
            raise ReplayError(f"{src} is a folder: name one of its recordings (python tools/replay.py list {src})")
        return load_recording(src, args.name), src / REPLAYS_DIR / args.name
    if args.name:
        raise ReplayError(f"{src}: not a results folder (NAME goes with a league's folder only)")
    if src.name.endswith((".rcg", ".rcg.gz")):   # rcssserver's own log (a league on server: rcssserver)
        return Replay.from_rcg(src), src.with_name(src.name.removesuffix(".gz").removesuffix(".rcg"))
    return Replay.load(src), src


def _out(args, base: Path, suffix: str) -> Path:
    if args.output:
        return Path(args.output)
    name = base.name
    for ext in (".npz", ".replay"):
        name = name.removesuffix(ext)
    return base.with_name(name + suffix)


def cmd_record(args) -> None:
    from tpot.match import Match, Team
    m = Match(Team(args.home, name=args.home), Team(args.away, name=args.away), preset=args.preset,
              params=dict(args.param), seed=args.seed, record=True)
    m.play()
    out = Path(args.output or f"{args.home}-{args.away}-{args.seed}.replay.npz")
    Replay.from_match(m, seed=args.seed).save(out)
    print(f"{out}: {args.home} {m.score[0]} - {m.score[1]} {args.away}, {m.cycle} cycles")


def cmd_list(args) -> None:
    from tpot.league.replays import list_recordings
    rows = list_recordings(args.dir)
    if not rows:
        print(f"{args.dir}: no recorded games (a league records those its replays key names; docs/league.md)")
    for r in rows:
        print(f"{r['name']}  {r['home']} {r['score'][0]} - {r['score'][1]} {r['away']}")


def cmd_info(args) -> None:
    rep, _ = _open(args)
    f = rep.frames
    print(f"{rep.teams[0]} {rep.final_score[0]} - {rep.final_score[1]} {rep.teams[1]}")
    first, last = int(f['cycle'][0]), int(f['cycle'][-1])
    # a frame per step: one a cycle, and more while the clock stands (the pause after a goal)
    standing = len(f) - (last - first + 1)
    print(f"cycles {first}..{last}, {len(f)} frames ({last - first + 1} cycles + {standing} while the clock stood), "
          f"preset {rep.meta.get('preset')}, seed {rep.meta.get('seed')}, pitch {rep.params['pitch_length']:g} x "
          f"{rep.params['pitch_width']:g} m")
    for k, v in rep.meta.get("notes", {}).items():
        print(f"{k}: {v}")


def cmd_html(args) -> None:
    from tpot.replay_view import write_html
    rep, base = _open(args)
    out = write_html(rep, _out(args, base, ".html"), colors=args.colors, title=args.title)
    print(out)


def cmd_gif(args) -> None:
    from tpot.replay_view import write_gif
    rep, base = _open(args)
    out = write_gif(rep, _out(args, base, ".gif"), start=args.start, end=args.end, every=args.every, fps=args.fps,
                    width_px=args.width, colors=args.colors)
    print(out)


def cmd_rcg(args) -> None:
    rep, base = _open(args)
    print(write_rcg(rep, _out(args, base, ".rcg")))


def main(argv=None) -> int:
    from tpot.replay_view import DEFAULT_COLORS
    ap = argparse.ArgumentParser(prog="replay.py", description=__doc__.split("\n\n")[0],
                                 epilog="See docs/tools.md for the formats and examples.")
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def with_replay(p):
        p.add_argument("replay", metavar="REPLAY", help="a replay file (.replay.npz), or a league's results folder")
        p.add_argument("name", metavar="NAME", nargs="?", help="with a folder: the recording's name (see list)")
        p.add_argument("-o", "--output", help="output file (default: REPLAY with the new extension)")
        return p

    p = sub.add_parser("record", help="play one match of two core team kinds and record it")
    p.add_argument("--home", default="random", help="home team kind: random, switching, forward, idle (random)")
    p.add_argument("--away", default="switching", help="away team kind (switching)")
    p.add_argument("--seed", type=int, default=0, help="the match's seed (0)")
    p.add_argument("--preset", default="rcss-1998", help="parameter preset (rcss-1998)")
    p.add_argument("--param", type=_param, action="append", default=[], metavar="NAME=VALUE",
                   help="override a core parameter, e.g. half_cycles=600 (repeatable)")
    p.add_argument("-o", "--output", help="replay file (default: HOME-AWAY-SEED.replay.npz)")
    p.set_defaults(run=cmd_record)

    p = sub.add_parser("list", help="the recorded games of a league's results folder")
    p.add_argument("dir", metavar="DIR", help="a tpot-tournament results folder")
    p.set_defaults(run=cmd_list)

    with_replay(sub.add_parser("info", help="teams, score, length and notes of a replay")).set_defaults(run=cmd_info)

    p = with_replay(sub.add_parser("html", help="one self-contained HTML page that plays the replay"))
    p.add_argument("--colors", type=_colors, default=DEFAULT_COLORS, metavar="HOME,AWAY",
                   help=f"team colours (default {','.join(DEFAULT_COLORS)})")
    p.add_argument("--title", help="page title (default: the teams and the final score)")
    p.set_defaults(run=cmd_html)

    p = with_replay(sub.add_parser("gif", help="an animated GIF of part of the replay"))
    p.add_argument("--start", type=int, default=0, help="first cycle (0)")
    p.add_argument("--end", type=int, default=None, help="stop before this cycle (default: the end)")
    p.add_argument("--every", type=int, default=2, help="keep one cycle in EVERY (2)")
    p.add_argument("--fps", type=float, default=10.0, help="GIF frames per second (10: with --every 2, twice "
                                                           "real time)")
    p.add_argument("--width", type=int, default=720, help="width in pixels (720)")
    p.add_argument("--colors", type=_colors, default=DEFAULT_COLORS, metavar="HOME,AWAY",
                   help=f"team colours (default {','.join(DEFAULT_COLORS)})")
    p.set_defaults(run=cmd_gif)

    with_replay(sub.add_parser("rcg", help="the RoboCup text game log (ULG5) for rcssmonitor / soccerwindow2")
                ).set_defaults(run=cmd_rcg)

    args = ap.parse_args(argv)
    try:
        args.run(args)
    except (ReplayError, ValueError, KeyError) as e:
        msg = e.args[0] if isinstance(e, KeyError) and e.args else e
        print(f"replay.py: error: {msg}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
