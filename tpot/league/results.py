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

A game played on rcssserver (the league's ``server: rcssserver``) adds three optional keys:

    server      str   "rcssserver"
    rcg         str   the server's game log, relative to the folder ("rcg/NAME.rcg.gz"; NAME.rcl.gz beside)
    wall_s      float the game's wall time, the server's start to its end, s

A game on rcssserver that failed (the server died or hung, an external team crashed: tpot.rcss) is a
line of its own, with the game's place and the reason instead of its result:

    run, pairing, repeat, phase, game, home, away   as above
    server      str   "rcssserver"
    failed      str   why, in one line ("no (think) from the server for 5.0 s (cycle 2310): it hangs or is gone")

Its run stopped there. Every reader skips such a line (:func:`load_results`, and through it the
standings, the plots and the report; :func:`load_failures` returns them), and ``tpot-tournament --resume``
removes it and plays that game and the rest of its run again.

A kill can leave a half-written last line; :func:`load_results` refuses it (or, with
``allow_partial=True``, skips it), and ``tpot-tournament --resume`` removes it and plays that game again.
"""

from __future__ import annotations

import json
import os
import shlex
import tempfile
from pathlib import Path

from ..numbers import is_number, shown

RESULTS_FILE = "results.jsonl"
MANIFEST_FILE = "manifest.json"
RESULTS_SCHEMA = 1
RECORD_KEYS = ("run", "pairing", "repeat", "phase", "game", "home", "away", "home_goals", "away_goals", "seed",
               "cycles", "stats")
OPTIONAL_KEYS = ("server", "rcg", "wall_s")   # a game on rcssserver (tpot.rcss)
FAILED_KEYS = ("run", "pairing", "repeat", "phase", "game", "home", "away", "server", "failed")   # a failed game
MAX_REASON_CHARS = 2000
PHASE_ORDER = {"training": 0, "evaluation": 1}


class ResultsError(Exception):
    """A results folder that is missing, not a league's, unfinished or damaged."""


def record_key(rec: dict) -> tuple[int, int, int]:
    """(run, phase, game): unique per game; results sort by it."""
    return rec["run"], PHASE_ORDER[rec["phase"]], rec["game"]


MAX_LINE_BYTES = 1 << 20       # a game's line is about 2 KiB
MAX_INDEX = 2 ** 63 - 1        # counts and indices: a league seed is the largest (tpot.league.config)


def _is_int(v, lo: int = 0, hi: int = MAX_INDEX) -> bool:
    return isinstance(v, int) and is_number(v, integer=True, lo=lo, hi=hi)      # JSON integers: 3.0 is not one


def is_failure(rec: dict) -> bool:
    """Whether a journal line is a failed game's (FAILED_KEYS) rather than a game's result."""
    return "failed" in rec


def check_record(rec, where: str) -> None:
    """One journal line against the schema: its keys and the type and range of each value."""
    if not isinstance(rec, dict):
        raise ResultsError(f"{where}: record: must be a JSON object (a game), got a JSON {type(rec).__name__}")
    if is_failure(rec):
        _check_failure(rec, where)
        return
    missing = [k for k in RECORD_KEYS if k not in rec]
    if missing:
        raise ResultsError(f"{where}: record: lacks {', '.join(missing)} (results schema {RESULTS_SCHEMA})")
    extra = [k for k in rec if k not in RECORD_KEYS and k not in OPTIONAL_KEYS]
    if extra:
        raise ResultsError(f"{where}: record: unknown key {str(extra[0])[:40]!r} (results schema {RESULTS_SCHEMA})")
    _check_place(rec, where)
    for k in ("home_goals", "away_goals", "cycles"):
        if not _is_int(rec[k]):
            raise ResultsError(f"{where}: {k}: must be a whole number at least 0, got {_shown(rec[k])}")
    if not _is_int(rec["seed"], 0, 2 ** 32 - 1):
        raise ResultsError(f"{where}: seed: must be a 32-bit seed, got {_shown(rec['seed'])}")
    if "server" in rec and rec["server"] != "rcssserver":
        raise ResultsError(f"{where}: server: must be \"rcssserver\" where given, got {_shown(rec['server'])}")
    if "rcg" in rec and not (isinstance(rec["rcg"], str) and rec["rcg"]):
        raise ResultsError(f"{where}: rcg: must be the game log's path, got {_shown(rec['rcg'])}")
    if "wall_s" in rec and not (isinstance(rec["wall_s"], (int, float)) and not isinstance(rec["wall_s"], bool)
                                and rec["wall_s"] >= 0):
        raise ResultsError(f"{where}: wall_s: must be a number of seconds at least 0, got {_shown(rec['wall_s'])}")
    stats = rec["stats"]
    if not (isinstance(stats, dict) and set(stats) == {"home", "away"} and
            all(isinstance(v, dict) for v in stats.values())):
        raise ResultsError(f"{where}: stats: must be an object of home and away statistics")


def _check_place(rec: dict, where: str) -> None:
    """A line's place in the schedule (run, pairing, repeat, phase, game) and its teams."""
    for k in ("run", "pairing", "repeat", "game"):
        if not _is_int(rec[k]):
            raise ResultsError(f"{where}: {k}: must be a whole number at least 0, got {_shown(rec[k])}")
    if not isinstance(rec["phase"], str) or rec["phase"] not in PHASE_ORDER:     # a list is not even hashable
        raise ResultsError(f"{where}: phase: must be one of {', '.join(PHASE_ORDER)}, got {_shown(rec['phase'])}")
    for k in ("home", "away"):
        if not isinstance(rec[k], str) or not rec[k]:
            raise ResultsError(f"{where}: {k}: must be a team name, got {_shown(rec[k])}")


def _check_failure(rec: dict, where: str) -> None:
    missing = [k for k in FAILED_KEYS if k not in rec]
    if missing:
        raise ResultsError(f"{where}: record: a failed game's line lacks {', '.join(missing)} (results schema "
                           f"{RESULTS_SCHEMA})")
    extra = [k for k in rec if k not in FAILED_KEYS]
    if extra:
        raise ResultsError(f"{where}: record: unknown key {str(extra[0])[:40]!r} in a failed game's line (results "
                           f"schema {RESULTS_SCHEMA})")
    _check_place(rec, where)
    if rec["server"] != "rcssserver":
        raise ResultsError(f"{where}: server: must be \"rcssserver\", got {_shown(rec['server'])}")
    reason = rec["failed"]
    if not (isinstance(reason, str) and reason and "\n" not in reason and len(reason) <= MAX_REASON_CHARS):
        raise ResultsError(f"{where}: failed: must be the reason, one line of at most {MAX_REASON_CHARS} characters, "
                           f"got {_shown(reason)}")


def _shown(v) -> str:
    if isinstance(v, int) and not isinstance(v, bool) and v.bit_length() > 128:
        return shown(v)                             # "an integer of 401 digits"
    text = json.dumps(v) if isinstance(v, (int, float, str, bool, type(None))) else f"a JSON {type(v).__name__}"
    return text if len(text) <= 40 else text[:37] + "..."


def read_journal(path: str | os.PathLike) -> tuple[list[dict], bytes, int]:
    """(the complete records in file order, a half-written last line or b"", the size up to it). Each
    line is checked against the schema (ResultsError ``FILE:LINE: where: what``)."""
    path = Path(path)
    data = path.read_bytes()
    *lines, tail = data.split(b"\n")
    records = []
    for i, line in enumerate(lines, 1):
        if len(line) > MAX_LINE_BYTES:
            raise ResultsError(f"{path}:{i}: record: {len(line)} bytes, more than a game's line holds")
        try:
            rec = json.loads(line)
        except (ValueError, RecursionError):
            raise ResultsError(f"{path}:{i}: record: not a JSON object: the journal is damaged") from None
        check_record(rec, f"{path}:{i}")
        records.append(rec)
    return records, tail, len(data) - len(tail)


def check_schedule(records: list[dict], path: str | os.PathLike, n_runs: int, phases: dict,
                   runs: list | None = None) -> None:
    """The records (in file order) against the league's schedule: each game's run, phase and game exist
    (`phases`: name -> games per run), no game twice; with `runs` (tpot.league.schedule.Run per index),
    each line's pairing, repeat and teams are its run's."""
    seen: dict = {}
    for i, rec in enumerate(records, 1):
        where = f"{path}:{i}"
        run, phase, game = rec["run"], rec["phase"], rec["game"]
        if run >= n_runs:
            raise ResultsError(f"{where}: run: {run} is not a run of this league (it has runs 0..{n_runs - 1})")
        if phase not in phases:
            raise ResultsError(f"{where}: phase: this league plays no {phase} games")
        if game >= phases[phase]:
            raise ResultsError(f"{where}: game: {game} is not a {phase} game of this league (it plays "
                               f"0..{phases[phase] - 1})")
        if runs is not None:
            r = runs[run]
            for key, want in (("pairing", r.pairing), ("repeat", r.repeat), ("home", r.home), ("away", r.away)):
                if rec[key] != want:
                    raise ResultsError(f"{where}: {key}: run {run} has {key} {want!r}, the line {_shown(rec[key])}")
        key = (run, phase, game)
        if key in seen:
            raise ResultsError(f"{where}: game: run {run}, {phase} game {game} is also at line {seen[key]}: the "
                               f"journal is damaged")
        seen[key] = i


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
        try:
            self._f.write(json.dumps(record, separators=(",", ":")) + "\n")
            self._f.flush()
        except OSError as e:         # a full disk, an I/O error: name the file
            raise OSError(e.errno, e.strerror, str(self.path)) from None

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
        if path.stat().st_size > MAX_MANIFEST_BYTES:
            raise ResultsError(f"{path}: manifest: more than {MAX_MANIFEST_BYTES} bytes; not a tpot-tournament "
                               f"manifest")
        manifest = json.loads(path.read_text(encoding="utf-8"))
    except (ValueError, RecursionError):
        raise ResultsError(f"{path}: manifest: not valid JSON (UTF-8)") from None
    if not isinstance(manifest, dict):
        raise ResultsError(f"{path}: manifest: must be a JSON object, got a JSON {type(manifest).__name__}")
    if manifest.get("results_schema") != RESULTS_SCHEMA:
        raise ResultsError(f"{path}: results_schema: {_shown(manifest.get('results_schema'))}; this reader knows "
                           f"{RESULTS_SCHEMA}")
    check_manifest(manifest, path)
    return manifest


MAX_MANIFEST_BYTES = 64 << 20
MANIFEST_TYPES = {"format": str, "league": str, "seed": int, "config_sha256": str, "runs": int, "games_per_run": int,
                  "games_total": int, "phases": dict, "status": str, "sessions": list}


def check_manifest(manifest: dict, path) -> None:
    """The keys a reader and a resume rely on, of their types, and counts that agree with each other."""
    for k, tp in MANIFEST_TYPES.items():
        v = manifest.get(k)
        if k not in manifest:
            raise ResultsError(f"{path}: {k}: missing; not a tpot-tournament manifest")
        if not isinstance(v, tp) or isinstance(v, bool) or (tp is int and not _is_int(v)):
            what = {str: "a string", int: "a whole number at least 0", dict: "an object", list: "a list"}[tp]
            raise ResultsError(f"{path}: {k}: must be {what}, got {_shown(v)}")
    phases = manifest["phases"]
    if not phases or any(p not in PHASE_ORDER or not _is_int(n) for p, n in phases.items()):
        raise ResultsError(f"{path}: phases: must map training and/or evaluation to games per run")
    if sum(phases.values()) != manifest["games_per_run"] or \
            manifest["runs"] * manifest["games_per_run"] != manifest["games_total"]:
        raise ResultsError(f"{path}: games_total: {manifest['games_total']} is not runs x games_per_run "
                           f"({manifest['runs']} x {manifest['games_per_run']}, phases {sum(phases.values())})")
    if not all(isinstance(x, dict) for x in manifest["sessions"]):
        raise ResultsError(f"{path}: sessions: must be a list of objects")


def resume_command(manifest: dict, out: str | os.PathLike) -> str:
    """The command that finishes the league in `out`: the manifest's command (its league file, --set, --seed,
    --jobs, ...), its --out replaced by `out` and --resume added; a command that cannot resume (--dry-run)
    or a league started from Python (no command line) falls back to the manifest's league file. Every hint
    to resume (tpot-tournament itself after Ctrl-C, load_results, the plots, the report) is this one."""
    try:
        words = shlex.split(manifest["command"]) if isinstance(manifest.get("command"), str) else []
    except ValueError:
        words = []
    kept, positional, i = [], False, 1
    while i < len(words):
        w = words[i]
        takes_value = w in _VALUE_OPTIONS
        dropped = w in ("--out", "-o", "--resume", "--dry-run") or w.startswith("--out=") or w.startswith("-o")
        if not dropped:
            kept += words[i:i + 1 + takes_value]
            positional = positional or not w.startswith("-")
        i += 1 + takes_value
    if not positional:                             # a league played from Python: the manifest's league file
        league_file = manifest.get("league_file") if isinstance(manifest.get("league_file"), str) else "LEAGUE.yaml"
        kept.insert(0, league_file)
    return shlex.join(["tpot-tournament", *kept, "--out", str(out), "--resume"])


_VALUE_OPTIONS = {"--out", "-o", "--jobs", "-j", "--executor", "--address", "--set", "--seed"}   # tpot.league.cli


def _read_checked(out: Path) -> tuple[dict, Path, list[dict], bytes]:
    manifest = load_manifest(out)
    path = out / RESULTS_FILE
    if not path.is_file():
        raise ResultsError(f"{out}: no {RESULTS_FILE}")
    records, tail, _ = read_journal(path)
    check_schedule(records, path, manifest["runs"], manifest["phases"])
    return manifest, path, records, tail


def load_results(out_dir: str | os.PathLike, allow_partial: bool = False) -> list[dict]:
    """Every game of a league's results folder as a dict (schema above), sorted by (run, phase, game);
    a failed game's line is skipped (:func:`load_failures`).

    Raises ResultsError for a missing folder or journal, a damaged line, or (unless `allow_partial`) a
    league that has not finished: fewer games than scheduled, failed games or a half-written last line.
    """
    out = Path(out_dir)
    manifest, path, records, tail = _read_checked(out)
    resume = f"finish it with: {resume_command(manifest, out)}"
    if tail and not allow_partial:
        raise ResultsError(f"{path}: ends in a half-written line: the league was interrupted ({resume})")
    games = [r for r in records if not is_failure(r)]
    failed = len(records) - len(games)
    total = manifest.get("games_total")
    if not allow_partial and total is not None and len(games) < total:
        why = f" and {failed} failed game{'s' * (failed != 1)}" if failed else ""
        raise ResultsError(f"{path}: holds {len(games)} of {total} games{why}: the league is unfinished ({resume})")
    return sorted(games, key=record_key)


def load_failures(out_dir: str | os.PathLike) -> list[dict]:
    """The failed games' lines of a results folder (schema above), sorted by (run, phase, game): [] when
    none failed (or a resume has played them again)."""
    _, _, records, _ = _read_checked(Path(out_dir))
    return sorted((r for r in records if is_failure(r)), key=record_key)


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


_FILE_MODE = 0o666 & ~_umask()


def write_atomic(path: Path, text: str) -> None:
    """Writes a file by renaming a temporary one over it: a kill leaves the old file or the new one."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    except OSError as e:
        raise OSError(e.errno, e.strerror, str(path)) from None
    try:
        os.fchmod(fd, _FILE_MODE)      # mkstemp makes 0600; results are for everyone who may read the folder
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException as e:
        Path(tmp).unlink(missing_ok=True)
        if isinstance(e, OSError):     # a full disk, an I/O error: name the file
            raise OSError(e.errno, e.strerror, str(path)) from None
        raise
