"""The games a league records (its ``replays`` key), as replay files in its results folder.

    replays/RUN/PHASE-gGAME.replay.npz      e.g. replays/r000-tpot-u1-vs-random/training-g0159.replay.npz

Each is a :class:`tpot.replay.Replay` whose ``notes`` hold the league, run, pairing, repeat, phase, game
and final score (the game's line in results.jsonl says the same). Written by the main process after the
game's journal line; a resumed league writes a replayed game's recording again, identical.

    >>> from tpot.league.replays import list_recordings, load_recording
    >>> [r["name"] for r in list_recordings("out/quickstart")]
    ['r000-tpot-u1-vs-random/training-g0000', ...]
    >>> rep = load_recording("out/quickstart", "r000-tpot-u1-vs-random/training-g0000")
"""

from __future__ import annotations

import os
from pathlib import Path

from ..replay import Replay, ReplayError
from .config import League

REPLAYS_DIR = "replays"
SUFFIX = ".replay.npz"


def recording_name(slug: str, phase: str, game: int) -> str:
    return f"{slug}/{phase}-g{game:04d}"


def save_recording(out: str | os.PathLike, league: League, slug: str, record: dict, frames) -> Path:
    """Writes one recorded game (its results.jsonl record and the core's frames) into the folder."""
    home, away = record["home"], record["away"]
    goalies = tuple(int(getattr(league.teams[t].spec, "goalie", 0) or 0) for t in (home, away))
    notes = {"league": league.name, "run": record["run"], "pairing": record["pairing"], "repeat": record["repeat"],
             "phase": record["phase"], "game": record["game"], "score": [record["home_goals"], record["away_goals"]]}
    rep = Replay.from_frames(frames, preset=league.preset, overrides=league.params_overrides(), seed=record["seed"],
                             names=(home, away), goalies=goalies, notes=notes)
    path = Path(out) / REPLAYS_DIR / (recording_name(slug, record["phase"], record["game"]) + SUFFIX)
    path.parent.mkdir(parents=True, exist_ok=True)
    return rep.save(path)


def list_recordings(out: str | os.PathLike) -> list[dict]:
    """The recorded games of a results folder, in (run, phase, game) order: dicts with name, path, run,
    phase, game, home, away, score."""
    root = Path(out) / REPLAYS_DIR
    if not Path(out).is_dir():
        raise ReplayError(f"{out}: no such results folder")
    rows = []
    for path in sorted(root.glob(f"*/*{SUFFIX}")):
        rep = Replay.load(path)
        n = rep.meta.get("notes", {})
        rows.append({"name": f"{path.parent.name}/{path.name[:-len(SUFFIX)]}", "path": path, "run": n.get("run"),
                     "phase": n.get("phase"), "game": n.get("game"), "home": rep.teams[0], "away": rep.teams[1],
                     "score": rep.final_score})
    order = {"training": 0, "evaluation": 1}
    return sorted(rows, key=lambda r: (r["run"], order.get(r["phase"], 9), r["game"]))


def load_recording(out: str | os.PathLike, name: str) -> Replay:
    """The recording `name` (as :func:`list_recordings` gives it) of a results folder."""
    path = Path(out) / REPLAYS_DIR / (name.removesuffix(SUFFIX) + SUFFIX)
    if not path.is_file():
        names = [r["name"] for r in list_recordings(out)] if Path(out).is_dir() else []
        hint = f"; it has: {', '.join(names[:6])}{' ...' if len(names) > 6 else ''}" if names else \
            " (it has no recorded games: see the league's replays key)"
        raise ReplayError(f"{out}: no recording {name!r}{hint}")
    return Replay.load(path)
