"""Playing a league into a results folder, and finishing one that was stopped.

The main process alone writes the folder; workers only send messages (:mod:`tpot.league.executors`).
For each game, in this order: its line in ``results.jsonl`` (appended, flushed), the learned tables if it
ended a phase, its recording if the league's ``replays`` chose it, then the run's checkpoint (the
learners' state after it, written by renaming a temporary file). A kill at any point therefore leaves a
journal that is at least as far as the checkpoint, and ``--resume`` restarts each unfinished run from its
checkpoint, plays again the games the journal already holds (checking that each comes out the same,
without writing it twice), and carries on. A half-written last line is cut off first, and that game is
played again.

A game on rcssserver that fails is recorded as a line of its own (tpot.league.results), its run stops
there and the other runs play on; the league then ends with GamesFailed, and ``--resume`` removes those
lines and plays the games again, with the rest of their runs.

Folder layout (docs/league.md):

    results.jsonl          one line per game (tpot.league.results)
    standings.csv          per phase and team: W-D-L, goals, points, Elo ± 95 % (tpot.league.standings)
    tables/RUN/TEAM.PHASE.json   each learner's table at the end of each phase (tpot.learner format;
                                 play one with kind: frozen)
    league.resolved.yaml   the league with every default filled in (a valid league file)
    manifest.json          package version, seed, command line, counts, status, sessions
    checkpoints/RUN.json   resume state (internal)
    replays/RUN/PHASE-gGAME.replay.npz   the games the league's replays key records (tpot.league.replays)
    report.html, report/   the report page and its figures, written when the league ends (tpot.report)
"""

from __future__ import annotations

import datetime as _dt
import json
import os
import platform
import shlex
import time
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Sequence

import numpy as np
import yaml

from .. import __version__
from ..learner import Schedule
from .config import League
from .executors import execute
from .lock import FolderBusy, FolderLock
from .results import (MANIFEST_FILE, RESULTS_FILE, RESULTS_SCHEMA, Journal, ResultsError, check_schedule,
                      drop_partial_line, is_failure, load_manifest, read_journal, record_key, write_atomic)
from .replays import save_recording
from .runner import check_start, make_task
from .schedule import Run, runs as schedule_runs
from .standings import format_run_scores, format_standings, phases_played, to_csv

RESOLVED_FILE = "league.resolved.yaml"
STANDINGS_FILE = "standings.csv"
TABLES_DIR = "tables"
CHECKPOINTS_DIR = "checkpoints"
MANIFEST_FORMAT = "tpot-tournament-results"


class LeagueError(Exception):
    """A bad request (an occupied folder, a resume of something else): one line, nothing written."""


class FolderFault(RuntimeError):
    """The results folder could not be written (a full disk, an I/O error, a folder that cannot be made):
    one line naming the file. What was written is whole; --resume finishes the league once it is fixed,
    when it had started (`resumable`: its manifest was written)."""

    def __init__(self, message: str, resumable: bool = False):
        super().__init__(message)
        self.resumable = resumable


class RunFailed(RuntimeError):
    """A run raised an error, or came out differently on resume; `detail` holds the worker's traceback."""

    def __init__(self, message: str, detail: str = ""):
        super().__init__(message)
        self.detail = detail


class GamesFailed(RuntimeError):
    """Games on rcssserver failed (tpot.league.runner.GameFailed): each is a line of the journal and its run
    stopped there, while the other runs played on; ``failures`` holds those lines. --resume plays them
    again, with the rest of their runs."""

    def __init__(self, message: str, failures: list):
        super().__init__(message)
        self.failures = failures


def _failed_message(failures: list, recorded: int, total: int, journal: Path) -> str:
    """One line: how many games failed, which and why (the first three), and what the journal holds."""
    n = len(failures)
    shown = "; ".join(f"r{f['run']:03d} {f['phase']} game {f['game']}: {f['failed']}" for f in failures[:3])
    more = f"; {n - 3} more in {journal}" if n > 3 else ""
    return (f"{n} game{'s' * (n != 1)} failed ({shown}{more}) and {'its run' if n == 1 else 'their runs'} "
            f"stopped there; {recorded} of {total} games are recorded in {journal}")


@dataclass
class Outcome:
    out: Path
    records: list            # every game, sorted by (run, phase, game)
    played: int              # games played in this session
    total: int               # games in the league
    elapsed_s: float


def _now() -> str:
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


def resolved_yaml(league: League) -> str:
    head = (f"# The league as tpot-tournament {__version__} ran it, every default filled in (from {league.file}).\n"
            f"# It is a league file itself: tpot-tournament {RESOLVED_FILE} plays the same games.\n")
    return head + yaml.safe_dump(league.resolved(), sort_keys=False, default_flow_style=None, width=110)


def default_out(league: League) -> Path:
    return Path("out") / league.name


def plan(league: League) -> list[Run]:
    return list(schedule_runs(league))


def describe_plan(league: League) -> str:
    """What --dry-run prints: the league, its teams and its schedule."""
    runs = plan(league)
    total = len(runs) * league.games_per_run()
    phases = ", ".join(f"{p.name} {p.games} games ({'learning' if p.learning else 'frozen'})" for p in league.phases)
    lines = [f"league {league.name} ({league.file}): seed {league.seed}, preset {league.preset}, "
             f"{league.game_cycles}-cycle games" + (f", physics {league.physics}" if league.physics else ""),
             f"phases per run: {phases}",
             "teams:"]
    width = max(len(n) for n in league.teams)
    for t in league.teams.values():
        lines.append(f"  {t.name:<{width}}  {t.kind:<10} {_team_summary(t)}" +
                     (f"  [{t.source}]" if t.source else ""))
    schedules = [(t.name, t.spec) for t in league.teams.values()
                 if getattr(t.spec, "schedule", None) and not getattr(t.spec, "frozen_from", None)]
    if schedules:
        lines.append("exploration schedules (by training game; piecewise linear, constant after the last point):")
        for name, spec in schedules:
            lines.append(f"  {name:<{width}}  {_schedule_text(spec)}")
    pr = league.pairings
    how = (f"round robin of {len(pr.teams)} teams" if pr.mode == "round_robin" else f"{len(pr.pairs)} pairs") + \
          (", both sides" if pr.sides == "both" else "")
    lines.append(f"schedule: {how}, {league.repeats} repeat(s): {len(runs)} runs, {total} games")
    w2 = max(len(r.home) for r in runs)
    for r in runs:
        lines.append(f"  r{r.index:03d}  pairing {r.pairing:<3} repeat {r.repeat:<3} {r.home:>{w2}} vs {r.away}")
    return "\n".join(lines)


def _schedule_text(spec) -> str:
    symbol = "T" if getattr(spec, "exploration", "epsilon") == "boltzmann" else "eps"
    what = "temperature" if symbol == "T" else "probability of a random action"
    return f"{symbol} ({what}) " + " -> ".join(f"{v:g} at game {g:g}" for g, v in spec.schedule)


def schedule_warnings(league: League) -> list[str]:
    """One line per learner whose schedule changes after the league's last training game."""
    training = sum(p.games for p in league.phases if p.learning)
    out = []
    for t in league.teams.values():
        sched = getattr(t.spec, "schedule", None)
        if not sched or getattr(t.spec, "frozen_from", None):
            continue
        beyond = [g for g, _ in sched if g > training]
        if beyond:
            reached = Schedule(tuple(sched))(training)
            out.append(f"warning: team {t.name}: its schedule's breakpoints at game{'s' * (len(beyond) > 1)} "
                       f"{', '.join(f'{g:g}' for g in beyond)} lie beyond the league's {training} training games: "
                       f"training ends at {reached:g}, not {sched[-1][1]:g} (set teams.{t.name}.schedule)")
    return out


def _team_summary(t) -> str:
    f = t.fields
    if t.kind == "tpot-rl":
        spec = t.spec
        W = "{" + ", ".join(map(str, spec.resolved_W())) + "}"
        return f"e={spec.feature} |U|={spec.resolved_n_values()} W={W} alpha={spec.alpha:g} {spec.exploration}"
    if t.kind == "frozen":
        return f"table {f.get('table')}"
    shown = {k: v for k, v in f.items() if v not in (None, 0, "normal", ())}
    return " ".join(f"{k}={v}" for k, v in shown.items())


# ---- checkpoints and tables ----------------------------------------------------------------------

def _checkpoint_path(out: Path, run: int) -> Path:
    return out / CHECKPOINTS_DIR / f"r{run:03d}.json"


CHECKPOINT_KEYS = ("config_sha256", "run", "games_done", "next", "complete", "checkpointable", "states")
MAX_CHECKPOINT_BYTES = 256 << 20


def _read_checkpoint(out: Path, league: League, run: Run, sha: str) -> dict | None:
    """A run's checkpoint, checked whole (its learners' states restored into fresh teams); None when the
    run has none. A damaged one is refused (LeagueError): deleting it plays the run again from its start,
    which gives the same games."""
    path = _checkpoint_path(out, run.index)
    if not path.exists():
        return None

    def bad(where, what):
        raise LeagueError(f"{path}: {where}: {what}; delete it to play run {run.id} again from its start")

    try:
        if path.stat().st_size > MAX_CHECKPOINT_BYTES:
            bad("checkpoint", f"more than {MAX_CHECKPOINT_BYTES} bytes")
        ck = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError, RecursionError) as e:
        bad("checkpoint", "not valid JSON" if not isinstance(e, OSError) else e.strerror or str(e))
    if not isinstance(ck, dict) or sorted(ck) != sorted(CHECKPOINT_KEYS):
        bad("checkpoint", f"must be an object of {', '.join(CHECKPOINT_KEYS)}")
    if ck["config_sha256"] != sha:
        bad("config_sha256", "the checkpoint is of another league or other settings")
    if ck["run"] != run.index or isinstance(ck["run"], bool):
        bad("run", f"must be {run.index}, got {ck['run']!r:.40}")
    nxt, n_phases = ck["next"], len(league.phases)
    ok = isinstance(nxt, dict) and sorted(nxt) == ["game", "phase"] and \
        all(isinstance(v, int) and not isinstance(v, bool) for v in nxt.values())
    if not ok or not (0 <= nxt["phase"] < n_phases and 0 <= nxt["game"] < league.phases[nxt["phase"]].games or
                      (nxt["phase"], nxt["game"]) == (n_phases, 0)):
        bad("next", "must be the next game of the run's schedule ({phase, game})")
    if ck["games_done"] != _games_before(league, nxt["phase"], nxt["game"]) or isinstance(ck["games_done"], bool):
        bad("games_done", f"must be {_games_before(league, nxt['phase'], nxt['game'])}, the games before next")
    if ck["complete"] is not (nxt["phase"] == n_phases):
        bad("complete", f"must be {str(nxt['phase'] == n_phases).lower()}")
    if not isinstance(ck["checkpointable"], bool):
        bad("checkpointable", "must be true or false")
    states = ck["states"]
    if ck["checkpointable"]:
        if not (isinstance(states, list) and len(states) == 2 and all(x is None or isinstance(x, dict)
                                                                      for x in states)):
            bad("states", "must be the two sides' states (objects or null)")
        try:
            check_start(make_task(league, run, {"phase": nxt["phase"], "game": nxt["game"], "states": states}))
        except Exception as e:  # noqa: BLE001 - whatever a team refuses to restore is reported as one line
            bad("states", " ".join(str(e).split())[:300] or type(e).__name__)
    elif states is not None:
        bad("states", "must be null for a run that cannot be checkpointed")
    return ck


def _remove_stale_temporaries(out: Path) -> int:
    """Deletes the temporary files (``*.tmp``) a killed league left behind; the folder's lock is held,
    so none is being written. Returns how many."""
    n = 0
    for folder, dirs, files in os.walk(out):
        for name in files:
            if name.endswith(".tmp"):
                Path(folder, name).unlink(missing_ok=True)
                n += 1
    return n


def _games_before(league: League, phase_index: int, game: int) -> int:
    return sum(p.games for p in league.phases[:phase_index]) + game


def _save_tables(out: Path, league: League, run: Run, msg: dict) -> None:
    phase = msg["record"]["phase"]
    for side, name in enumerate((run.home, run.away)):
        state, meta = msg["states"][side], msg["metas"][side]
        if state is None or meta is None:
            continue
        doc = dict(state)
        doc["meta"] = {**meta, "league": league.name, "run": run.index, "phase": phase, "team": name,
                       "side": ("home", "away")[side], "games": msg["record"]["game"] + 1}
        write_atomic(out / TABLES_DIR / run.slug / f"{name}.{phase}.json", json.dumps(doc, indent=1) + "\n")


# ---- the league ----------------------------------------------------------------------------------

def _new_manifest(league: League, sha: str, runs: list, total: int) -> dict:
    return {
        "format": MANIFEST_FORMAT, "results_schema": RESULTS_SCHEMA, "package_version": __version__,
        "league": league.name, "league_file": league.file, "seed": league.seed, "config_sha256": sha,
        "command": None, "runs": len(runs), "games_per_run": league.games_per_run(), "games_total": total,
        "phases": {p.name: p.games for p in league.phases}, "status": "running", "created": _now(), "finished": None,
        "python": platform.python_version(), "numpy": np.__version__, "platform": platform.platform(),
        "sessions": [],
    }


def _resume_manifest(out: Path, league: League, sha: str) -> dict:
    try:
        manifest = load_manifest(out)
    except ResultsError as e:
        raise LeagueError(f"{e}; cannot resume") from None
    if manifest.get("format") != MANIFEST_FORMAT:
        raise LeagueError(f"{out / MANIFEST_FILE}: not a tpot-tournament manifest; cannot resume")
    if manifest.get("config_sha256") != sha:
        differs = ""
        try:
            old = yaml.safe_load((out / RESOLVED_FILE).read_text(encoding="utf-8"))
            new = league.resolved()
            keys = [k for k in new if old.get(k) != new[k]] + [k for k in old if k not in new]
            differs = f" (it differs in: {', '.join(keys) or 'the files it reads'})"
        except (OSError, ValueError, yaml.YAMLError, AttributeError, RecursionError):
            pass
        raise LeagueError(f"{out}: holds league {manifest.get('league')!r} with other settings{differs}; resume with "
                          f"the same league file, --set and --seed, or choose another --out")
    return manifest


def _check_fresh(out: Path) -> None:
    if any((out / f).exists() for f in (MANIFEST_FILE, RESULTS_FILE)):
        raise LeagueError(f"{out}: already holds a league's results; add --resume to finish it, or choose "
                          f"another --out")


def _fault(e: OSError, out: Path) -> FolderFault:
    where = e.filename if e.filename is not None else out
    return FolderFault(f"{where}: {e.strerror or e}", resumable=(out / MANIFEST_FILE).is_file())


def play_league(league: League, out: str | Path, *, executor: str = "serial", jobs: int = 1, resume: bool = False,
                address: str | None = None, argv: Sequence[str] = (), progress: bool = True,
                log: Callable[[str], None] = print, report: bool = True) -> Outcome:
    """Plays (or, with `resume`, finishes) a league into the folder `out`, holding the folder's lock
    (tpot.league.lock) throughout, and then, with `report`, writes its report page (tpot.report).
    LeagueError: a bad request, nothing written; FolderFault: the folder could not be written; RunFailed: a
    run failed."""
    out = Path(out)
    if resume and not (out / MANIFEST_FILE).is_file():
        raise LeagueError(f"{out}: nothing to resume (no {MANIFEST_FILE}); leave out --resume to start the league")
    if not resume and out.exists() and not out.is_dir():
        raise LeagueError(f"{out}: exists and is not a folder; choose another --out")
    lock = FolderLock(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
        lock.acquire()
    except FolderBusy as e:
        raise LeagueError(str(e)) from None
    except OSError as e:
        raise _fault(e, out) from None
    try:
        if not resume:
            _check_fresh(out)        # under the lock: two fresh starts at once cannot both pass
        return _play_locked(league, out, executor=executor, jobs=jobs, resume=resume, address=address, argv=argv,
                            progress=progress, log=log, report=report)
    except OSError as e:
        raise _fault(e, out) from None
    finally:
        lock.release()


def _play_locked(league: League, out: Path, *, executor: str, jobs: int, resume: bool, address: str | None,
                 argv: Sequence[str], progress: bool, log: Callable[[str], None], report: bool) -> Outcome:
    t0 = time.perf_counter()
    runs = plan(league)
    per_run = league.games_per_run()
    total = len(runs) * per_run
    sha = league.config_sha256()
    journal_path = out / RESULTS_FILE
    records: list = []
    checkpoints: dict = {}
    if resume:
        # Everything the folder holds is checked before anything in it is written.
        manifest = _resume_manifest(out, league, sha)
        tail = b""
        if journal_path.is_file():
            try:
                records, tail, _ = read_journal(journal_path)
                check_schedule(records, journal_path, len(runs), {p.name: p.games for p in league.phases}, runs)
            except ResultsError as e:
                raise LeagueError(f"{e}; cannot resume") from None
        checkpoints = {run.index: _read_checkpoint(out, league, run, sha) for run in runs}
        _remove_stale_temporaries(out)
        records, dropped = _replayed_lines(journal_path, records, tail, league, checkpoints, per_run)
        if tail:
            log(f"resume: {journal_path} ended in a half-written line ({len(tail)} bytes); that game is "
                f"played again")
        for line in dropped:
            log(f"resume: {line}")
    else:
        write_atomic(out / RESOLVED_FILE, resolved_yaml(league))
        manifest = _new_manifest(league, sha, runs, total)
        manifest["command"] = shlex.join(["tpot-tournament", *argv])
        for line in schedule_warnings(league):     # once, as the league starts: why its results may surprise
            log(f"tpot-tournament: {line}")
    session = {"started": _now(), "argv": list(argv), "executor": executor, "jobs": jobs, "resume": resume,
               "games_played": 0, "elapsed_s": None, "status": "running"}
    manifest["sessions"].append(session)
    manifest["status"] = "running"
    write_atomic(out / MANIFEST_FILE, json.dumps(manifest, indent=1) + "\n")

    by_run: dict = defaultdict(dict)
    for rec in records:
        by_run[rec["run"]][(rec["phase"], rec["game"])] = rec
    tasks = []
    for run in runs:
        have = by_run[run.index]
        ck = checkpoints.get(run.index)
        if ck and ck.get("complete") and len(have) == per_run:
            continue
        start = None
        if ck and ck.get("checkpointable") and not ck.get("complete") and ck["games_done"] <= len(have):
            start = {"phase": ck["next"]["phase"], "game": ck["next"]["game"], "states": ck["states"]}
        tasks.append(make_task(league, run, start, out))

    played = 0
    failures: list = []
    status = "failed"
    cum = defaultdict(lambda: [0, 0])
    for rec in records:
        cum[(rec["run"], rec["phase"])][0] += rec["home_goals"]
        cum[(rec["run"], rec["phase"])][1] += rec["away_goals"]
    bar = _progress(total, len(records), league.name, progress)
    journal = Journal(journal_path)
    try:
        for msg in execute(tasks, executor, jobs, address, log):
            if msg["type"] == "error":
                raise RunFailed(f"run r{msg['run']:03d} failed: {msg['error']}", msg.get("traceback", ""))
            if msg["type"] == "failed":      # a game on rcssserver: recorded, its run ends, the others play on
                rec = msg["record"]
                failures.append(rec)
                if (rec["phase"], rec["game"]) not in by_run[rec["run"]]:
                    journal.append(rec)
                if bar is not None:
                    bar.set_postfix_str(f"{len(failures)} failed: r{rec['run']:03d} {rec['phase']} game {rec['game']}",
                                        refresh=False)
                continue
            rec = msg["record"]
            run = runs[rec["run"]]
            have = by_run[run.index]
            key = (rec["phase"], rec["game"])
            if key in have:
                if json.dumps(have[key], sort_keys=True) != json.dumps(rec, sort_keys=True):
                    raise RunFailed(f"run {run.id}, {rec['phase']} game {rec['game']} came out differently from "
                                    f"the line in {journal_path}: that folder was written by another version of "
                                    f"tpot-rl or another league; start it again in a new --out")
            else:
                journal.append(rec)
                have[key] = rec
                played += 1
                session["games_played"] = played
                c = cum[(run.index, rec["phase"])]
                c[0] += rec["home_goals"]
                c[1] += rec["away_goals"]
                if bar is not None:
                    bar.set_postfix_str(f"{run.id} {rec['phase']} {run.home} {c[0]}-{c[1]} {run.away}", refresh=False)
                    bar.update(1)
            if msg["phase_end"]:
                _save_tables(out, league, run, msg)
            if msg.get("recording") is not None:
                try:
                    save_recording(out, league, run.slug, rec, msg["recording"])
                except OSError as e:
                    raise OSError(e.errno, e.strerror, str(out / "replays" / run.slug)) from None
            nxt = msg["next"]
            complete = nxt["phase"] >= len(league.phases)
            ck = {"config_sha256": sha, "run": run.index,
                  "games_done": _games_before(league, nxt["phase"], nxt["game"]), "next": nxt, "complete": complete,
                  "checkpointable": bool(msg["checkpointable"]),
                  "states": msg["states"] if msg["checkpointable"] else None}
            write_atomic(_checkpoint_path(out, run.index), json.dumps(ck, separators=(",", ":")))
        status = "complete" if not failures else "games failed"
    except KeyboardInterrupt:
        status = "interrupted"
        raise
    finally:
        # With an error on its way out, a second one (the disk is still full) must not hide it.
        try:
            journal.close()
        except OSError:
            if status == "complete":
                raise
        if bar is not None:
            bar.close()
        elapsed = time.perf_counter() - t0
        all_records = sorted((r for have in by_run.values() for r in have.values()), key=record_key)
        try:
            if status == "complete" and len(all_records) == total:
                write_atomic(out / STANDINGS_FILE, to_csv(all_records))
                manifest["finished"] = _now()
            elif status == "complete":
                status = "incomplete"
            shown = "failed" if status == "games failed" else status
            session.update(status=shown, elapsed_s=round(elapsed, 3))
            if failures:
                session["games_failed"] = len(failures)
            manifest["status"] = shown
            write_atomic(out / MANIFEST_FILE, json.dumps(manifest, indent=1) + "\n")
        except OSError:
            if status in ("complete", "incomplete", "games failed"):
                raise
    if report and status in ("complete", "incomplete", "games failed"):
        _write_report(out, log)
    if failures:
        raise GamesFailed(_failed_message(sorted(failures, key=record_key), len(all_records), total, journal_path),
                          failures)
    return Outcome(out, all_records, played, total, elapsed)


def _replayed_lines(path: Path, records: list, tail: bytes, league: League, checkpoints: dict,
                    per_run: int) -> tuple[list, list]:
    """The journal as a resume starts from it: without a half-written last line, without the failed games'
    lines (those games are played again), and, on rcssserver, without the games after a run's checkpoint
    (a kill between a game's line and its checkpoint): rcssserver seeds itself from the clock, so such a
    game played again cannot come out as its line says, and is played anew instead. The file is rewritten
    (by a rename) only when a line goes. Returns the records kept and a log line per kind of line removed."""
    def index(rec):
        return _games_before(league, [p.name for p in league.phases].index(rec["phase"]), rec["game"])

    def kept_before(run):        # on rcssserver: the games of the run that its checkpoint has seen
        ck = checkpoints.get(run)
        if ck is None:
            return 0
        return ck["games_done"] if ck["checkpointable"] else (per_run if ck["complete"] else 0)

    failed = [r for r in records if is_failure(r)]
    past = [r for r in records if not is_failure(r) and league.server == "rcssserver" and
            index(r) >= kept_before(r["run"])]
    if not failed and not past:
        if tail:
            drop_partial_line(path)
        return records, []
    gone = {id(r) for r in failed + past}
    lines = path.read_bytes().split(b"\n")[:len(records)]     # every complete line is a record (read_journal)
    kept = [r for r in records if id(r) not in gone]
    write_atomic(path, "".join(line.decode("utf-8") + "\n" for line, r in zip(lines, records) if id(r) not in gone))
    said = []
    if failed:
        n = len(failed)
        said.append(f"{n} failed game{'s' * (n != 1)} removed from {path}: {'it is' if n == 1 else 'they are'} "
                    f"played again, with the rest of {'its run' if n == 1 else 'their runs'}")
    if past:
        n = len(past)
        said.append(f"{n} game{'s' * (n != 1)} of {path} after {'its' if n == 1 else 'their'} run's checkpoint "
                    f"removed: rcssserver cannot play a game again as it was, so {'it is' if n == 1 else 'they are'} "
                    f"played anew")
    return kept, said


def _write_report(out: Path, log: Callable[[str], None]) -> None:
    """report.html (tpot.report); a page that cannot be drawn costs the league nothing but a line."""
    try:
        from ..report import write_report      # the page draws with tpot.plots, which reads tpot.league
        write_report(out)
    except Exception as e:  # noqa: BLE001 - the results are written; say why the page is not
        log(f"report: {out / 'report.html'} not written: {type(e).__name__}: {e} (python tools/report.py {out})")


def _progress(total: int, done: int, name: str, enabled: bool):
    if not enabled:
        return None
    from tqdm import tqdm
    return tqdm(total=total, initial=done, desc=name, unit="game", dynamic_ncols=True, smoothing=0.05, leave=True)


def report(outcome: Outcome) -> str:
    """The printed summary: standings per phase and each run's cumulative score."""
    recs = outcome.records
    parts = [format_standings(recs, phase) for phase in phases_played(recs)]
    parts.append(format_run_scores(recs))
    rate = outcome.played / outcome.elapsed_s if outcome.elapsed_s > 0 else 0.0
    page = outcome.out / "report.html"
    parts.append(f"{outcome.played} games played in {outcome.elapsed_s:.1f} s ({rate:.2f} games/s); "
                 f"results in {outcome.out}/" + (f", the report in {page}" if page.is_file() else ""))
    return "\n\n".join(parts)
