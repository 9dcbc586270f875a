"""A league's results folder, and the public API to read it (plots and other tools use this).

    >>> from tpot.league.results import load_results
    >>> games = load_results("out/quickstart")          # every game, as dicts, in schedule order
    >>> sum(g["home_goals"] for g in games if g["phase"] == "evaluation" and g["home"] == "tpot-u1")

``results.jsonl`` is an append-only journal: one JSON object per line and per game, written when the
game ends, in the order games end (runs played at once interleave). The schema (docs/league.md, kept
stable; ``manifest.json`` holds its version, ``results_schema``):

    run         int   the run: pairing x repeat, 0-based (tpot.league.schedule.runs)
    pairing     int   the pairing's index in the schedule
    repeat      int   the repeat, 0-based
    phase       str   "training" (learning on) or "evaluation" (learning frozen)
    game        int   the game's index within its run and phase, 0-based (training: the schedule's clock)
    home, away  str   team names (home kicks off; sides change at half time)
    home_goals, away_goals   int
    seed        int   the game's seed (tpot.league.seeds)
    cycles      int   cycles played
    stats       {"home": {...}, "away": {...}}: each side's learner statistics of this game, {} for a
                scripted team (tpot.game.play_game: decisions, reinforcements, all_filtered, and per action
                available, chosen, filtered; reinforcements_by_position; reward_sum; forward_actions)

A kill can leave a half-written last line; :func:`load_results` refuses it (or, with
``allow_partial=True``, skips it), and ``tpot-tournament --resume`` removes it and plays that game again.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

RESULTS_FILE = "results.jsonl"
MANIFEST_FILE = "manifest.json"
RESULTS_SCHEMA = 1
RECORD_KEYS = ("run", "pairing", "repeat", "phase", "game", "home", "away", "home_goals", "away_goals", "seed",
               "cycles", "stats")
PHASE_ORDER = {"training": 0, "evaluation": 1}


class ResultsError(Exception):
    """A results folder that is missing, not a league's, unfinished or damaged."""


def record_key(rec: dict) -> tuple[int, int, int]:
    """(run, phase, game): unique per game; results sort by it."""
    return rec["run"], PHASE_ORDER[rec["phase"]], rec["game"]


def read_journal(path: str | os.PathLike) -> tuple[list[dict], bytes, int]:
    """(the complete records in file order, a half-written last line or b"", the size up to it)."""
    path = Path(path)
    data = path.read_bytes()
    *lines, tail = data.split(b"\n")
    records = []
    for i, line in enumerate(lines, 1):
        try:
            rec = json.loads(line)
        except ValueError:
            raise ResultsError(f"{path}:{i}: not a JSON record: the journal is damaged") from None
        if not isinstance(rec, dict) or any(k not in rec for k in RECORD_KEYS) or rec["phase"] not in PHASE_ORDER:
            raise ResultsError(f"{path}:{i}: not a game record of results schema {RESULTS_SCHEMA}")
        records.append(rec)
    return records, tail, len(data) - len(tail)


def drop_partial_line(path: str | os.PathLike) -> bytes:
    """Cuts a half-written last line off the journal; returns what was cut (b"" if nothing)."""
    _, tail, size = read_journal(path)
    if tail:
        with open(path, "r+b") as f:
            f.truncate(size)
    return tail


class Journal:
    """Appends game records to results.jsonl, a whole line per write, flushed at once."""

    def __init__(self, path: str | os.PathLike):
        self.path = Path(path)
        self._f = open(self.path, "a", encoding="utf-8", newline="\n")

    def append(self, record: dict) -> None:
        self._f.write(json.dumps(record, separators=(",", ":")) + "\n")
        self._f.flush()

    def close(self) -> None:
        self._f.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def load_manifest(out_dir: str | os.PathLike) -> dict:
    """manifest.json of a results folder (package version, seed, command line, status, counts)."""
    out = Path(out_dir)
    if not out.is_dir():
        raise ResultsError(f"{out}: no such results folder")
    path = out / MANIFEST_FILE
    if not path.is_file():
        raise ResultsError(f"{out}: not a tpot-tournament results folder (no {MANIFEST_FILE})")
    try:
        manifest = json.loads(path.read_text(encoding="utf-8"))
    except ValueError:
        raise ResultsError(f"{path}: not valid JSON") from None
    if manifest.get("results_schema") != RESULTS_SCHEMA:
        raise ResultsError(f"{path}: results schema {manifest.get('results_schema')!r}; this reader knows "
                           f"{RESULTS_SCHEMA}")
    return manifest


def load_results(out_dir: str | os.PathLike, allow_partial: bool = False) -> list[dict]:
    """Every game of a league's results folder as a dict (schema above), sorted by (run, phase, game).

    Raises ResultsError for a missing folder or journal, a damaged line, or (unless `allow_partial`) a
    league that has not finished: fewer games than scheduled or a half-written last line.
    """
    out = Path(out_dir)
    manifest = load_manifest(out)
    path = out / RESULTS_FILE
    if not path.is_file():
        raise ResultsError(f"{out}: no {RESULTS_FILE}")
    records, tail, _ = read_journal(path)
    resume = f"finish it with: tpot-tournament {manifest.get('league_file', 'LEAGUE.yaml')} --out {out} --resume"
    if tail and not allow_partial:
        raise ResultsError(f"{path}: ends in a half-written line: the league was interrupted ({resume})")
    seen = {}
    for i, rec in enumerate(records, 1):
        key = record_key(rec)
        if key in seen:
            raise ResultsError(f"{path}:{i}: game {rec['game']} of run {rec['run']} ({rec['phase']}) is also at "
                               f"line {seen[key]}: the journal is damaged")
        seen[key] = i
    total = manifest.get("games_total")
    if not allow_partial and total is not None and len(records) < total:
        raise ResultsError(f"{path}: holds {len(records)} of {total} games: the league is unfinished ({resume})")
    return sorted(records, key=record_key)
