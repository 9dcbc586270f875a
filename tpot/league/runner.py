"""Playing one run, in whatever process it lands: the worker's side of a league.

A worker receives a *task*: plain data (:func:`make_task`) naming the two teams by their kind's spec
class and fields, the physics, the phases and the seeds' root; never a live object (ctypes handles do
not travel, so each worker loads the core library itself when it imports tpot). :func:`play_run` builds
the two runtimes, then plays the run's training games as one continuous run (learning carries over from
game to game; the exploration schedule's clock is the game's index), then its evaluation games with
learning frozen. It yields one message per game: the game's record (a line of results.jsonl) and the
state of each side's learner, from which the main process writes checkpoints and learned tables; or, for
a game on rcssserver that failed, its failed line, and nothing more of the run.

A task may start from a checkpoint (``start``): the learners' states after some game, restored into
fresh runtimes; every game is seeded on its own (:mod:`tpot.league.seeds`), so the games after it come
out exactly as in an uninterrupted run.
"""

from __future__ import annotations

import importlib
import traceback
from dataclasses import fields as dc_fields
from pathlib import Path
from typing import Iterator

from ..game import play_game
from ..inputs import provide, read_text
from ..teams import ScriptedRuntime
from .config import League
from .fields import to_plain
from .kinds import TEAM_KINDS
from .schedule import Run
from .seeds import game_seed, runtime_seed


def make_task(league: League, run: Run, start: dict | None = None, out: Path | None = None) -> dict:
    """The plain-data specification of one run (what a worker receives), with the text of every file its
    teams read (``files``: tables, pass models; see :mod:`tpot.inputs`), so that no worker needs the
    league's filesystem. On rcssserver (``server``) the server's logs of each game go to
    ``out/rcg/`` (a folder the worker's machine shares with the league's)."""
    teams, files = [], {}
    for name in (run.home, run.away):
        entry = league.teams[name]
        kind = TEAM_KINDS[entry.kind]
        cls = kind.spec
        teams.append({"name": name, "kind": entry.kind, "spec_class": f"{cls.__module__}:{cls.__qualname__}",
                      "fixed": dict(kind.fixed), "fields": dict(entry.fields)})
        for path in input_files(entry.spec):
            files[path] = read_text(path)
    return {
        "league": league.name, "league_seed": league.seed, "run": run.index, "pairing": run.pairing,
        "repeat": run.repeat, "slug": run.slug, "preset": league.preset, "physics": league.params_overrides(),
        "teams": teams,
        "phases": [{"name": p.name, "games": p.games, "learning": p.learning, "clock_offset": p.clock_offset}
                   for p in league.phases],
        "start": start, "files": files,
        "replays": {phase: sorted(games) for phase, games in league.recorded_games(run.index).items()},
        "server": league.server, "rcg_dir": str(Path(out) / "rcg") if out is not None else "rcg",
    }


def input_files(spec) -> list[str]:
    """The files a team reads while it plays, as it names them: a frozen team's table (and what the team
    it was learned by reads), an e = dt team's pass model unless it is the shipped one."""
    from ..passmodel import DEFAULT_MODEL
    files = [v for v in (getattr(spec, "table", None), getattr(spec, "frozen_from", None)) if isinstance(v, str)]
    model = getattr(spec, "pass_model", None)
    if getattr(spec, "feature", None) == "dt" and isinstance(model, str) and model != DEFAULT_MODEL:
        files += [model, str(Path(model))]
    inner = getattr(spec, "tpot_spec", None)       # kind frozen: the team the table was learned by
    if callable(inner):
        files += input_files(inner())
    return list(dict.fromkeys(files))


def build_spec(team: dict):
    """A team's spec from its plain description: the spec class is imported by the name the registry gave."""
    module, _, qualname = team["spec_class"].partition(":")
    cls = importlib.import_module(module)
    for part in qualname.split("."):
        cls = getattr(cls, part)
    names = {f.name for f in dc_fields(cls)}
    values = {k: v for k, v in {**team["fixed"], **team["fields"]}.items() if k in names}
    return cls(name=team["name"], **values)


# ---- a runtime's state between games -------------------------------------------------------------
# A TPOT-RL runtime carries its learner (Q, visits, counters) from game to game; everything else is
# reseeded at each game's start. Another kind may offer state_dict() / load_state_dict(d).

def checkpointable(rt) -> bool:
    """Whether the runtime's state between games is known (else a resumed run starts over at game 0)."""
    return (hasattr(rt, "state_dict") and hasattr(rt, "load_state_dict")) or _has_table(rt) or \
        isinstance(rt, ScriptedRuntime)


def _has_table(rt) -> bool:
    learner = getattr(rt, "learner", None)
    return learner is not None and hasattr(learner, "to_json") and hasattr(type(learner), "from_json")


def runtime_state(rt) -> dict | None:
    """What a runtime carries to its next game, as JSON-able data (None: nothing)."""
    if hasattr(rt, "state_dict"):
        return rt.state_dict()
    if _has_table(rt):
        return rt.learner.to_json()
    return None


def restore_state(rt, state: dict | None, seed: int) -> None:
    if state is None:
        return
    if hasattr(rt, "load_state_dict"):
        rt.load_state_dict(state)
        return
    if getattr(rt, "learner", None) is None:
        raise ValueError(f"team {rt.spec.name} has no table to restore")
    learning = rt.learner.learning
    learner = type(rt.learner).from_json(state, seed=seed)
    if learner.config != rt.learner.config:
        raise ValueError(f"the table of team {rt.spec.name} in the checkpoint has another configuration than the "
                         f"team's")
    rt.learner = learner
    rt.learner.learning = learning


def table_meta(rt) -> dict | None:
    """The metadata a learned table is saved with (its team spec, so that kind frozen can play it)."""
    spec = getattr(rt, "spec", None)
    if spec is None or not _has_table(rt):
        return None
    return {"spec": to_plain(spec.to_dict())}


# ---- the run -------------------------------------------------------------------------------------

def play_run(task: dict) -> Iterator[dict]:
    """Plays one run (from its start) and yields a message per game. A game on rcssserver that failed is
    a ``failed`` message (its journal line, the reason in one line) and ends the run there: its learners
    would carry on from a game that was not played. Any other failure is an error message (with the
    traceback) and ends the run."""
    try:
        yield from _play_run(task)
    except Exception as e:  # noqa: BLE001 - reported to the main process, which stops the league
        yield {"type": "error", "run": task["run"], "error": f"{type(e).__name__}: {e}",
               "traceback": traceback.format_exc()}


def _runtimes(task: dict) -> tuple[list, dict]:
    """The run's two teams, restored to the task's start; and the start."""
    run, seed = task["run"], task["league_seed"]
    specs = [build_spec(t) for t in task["teams"]]
    side_seeds = [runtime_seed(seed, run, side) for side in (0, 1)]
    runtimes = [spec.runtime(s) for spec, s in zip(specs, side_seeds)]
    start = task.get("start") or {"phase": 0, "game": 0, "states": [None, None]}
    for rt, state, s in zip(runtimes, start["states"], side_seeds):
        restore_state(rt, state, s)
    return runtimes, start


def check_start(task: dict) -> None:
    """Builds the run's teams and restores them to the task's start, as a worker will: whatever a team
    refuses (a damaged checkpoint) raises here, in the main process, before anything is written."""
    with provide(task.get("files", {})):
        _runtimes(task)


def _play_run(task: dict) -> Iterator[dict]:
    with provide(task.get("files", {})):
        yield from _play_games(task)


class GameFailed(RuntimeError):
    """A game on rcssserver failed (the server died, hung or never started; an external team crashed):
    ``str(e)`` is the reason in one line. The run stops there; the journal records the failure and a
    resumed league plays the game again."""


def _play_on_rcssserver(task: dict, runtimes, phase: dict, g: int, gseed: int, names: tuple[str, str]):
    """One game on a fresh rcssserver. A failure whose cause was ours, before any player thought (the
    server did not start on the ports we gave it, or did not let our teams in: nothing has learned), is
    tried once more, with new ports; any other, or a second, is GameFailed."""
    from ..rcss import RcssError
    name = f"{task['slug']}-{phase['name']}-{g:04d}"
    for attempt in (0, 1):
        try:
            return play_game(runtimes, params=task["physics"], preset=task["preset"], seed=gseed,
                             game=phase["clock_offset"] + g, server="rcssserver",
                             rcss_log=(task["rcg_dir"], name), names=names)
        except RcssError as e:
            if attempt == 0 and getattr(e, "before_kick_off", False):
                continue
            raise GameFailed(" ".join(str(e).split())[:2000]) from None
    raise AssertionError("unreachable")


def _play_games(task: dict) -> Iterator[dict]:
    run, seed = task["run"], task["league_seed"]
    runtimes, start = _runtimes(task)
    metas = [table_meta(rt) for rt in runtimes]
    resumable = all(checkpointable(rt) for rt in runtimes)
    home, away = (t["name"] for t in task["teams"])
    for pi, phase in enumerate(task["phases"]):
        if pi < start["phase"]:
            continue
        for rt in runtimes:
            if hasattr(rt, "set_learning"):
                rt.set_learning(phase["learning"])
        first = start["game"] if pi == start["phase"] else 0
        n = phase["games"]
        for g in range(first, n):
            gseed = game_seed(seed, run, phase["name"], g)
            recorded = g in task.get("replays", {}).get(phase["name"], ())
            server = task.get("server", "core")
            if server == "core":
                res = play_game(runtimes, params=task["physics"], preset=task["preset"], seed=gseed,
                                game=phase["clock_offset"] + g, record=recorded)
            else:
                try:
                    res = _play_on_rcssserver(task, runtimes, phase, g, gseed, (home, away))
                except GameFailed as e:     # the run ends here: the next game would start from this one
                    yield {"type": "failed", "run": run, "record": {
                        "run": run, "pairing": task["pairing"], "repeat": task["repeat"], "phase": phase["name"],
                        "game": g, "home": home, "away": away, "server": server, "failed": str(e)}}
                    return
            record = {
                "run": run, "pairing": task["pairing"], "repeat": task["repeat"], "phase": phase["name"],
                "game": g, "home": home, "away": away,
                "home_goals": int(res.score[0]), "away_goals": int(res.score[1]),
                "seed": gseed, "cycles": int(res.cycles),
                "stats": {"home": res.stats[0], "away": res.stats[1]},
            }
            if server != "core":
                record["server"] = server
                record["rcg"] = f"rcg/{Path(res.rcg).name}"   # in the league's folder (its .rcl beside it)
                record["wall_s"] = round(res.wall_s, 2)
            last = g == n - 1
            nxt = (pi + 1, 0) if last else (pi, g + 1)
            yield {"type": "game", "run": run, "record": record, "phase_end": last,
                   "next": {"phase": nxt[0], "game": nxt[1]},
                   "states": [runtime_state(rt) for rt in runtimes], "metas": metas, "checkpointable": resumable,
                   "recording": res.recording}
