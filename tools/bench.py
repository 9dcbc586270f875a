#!/usr/bin/env python3
"""Benchmarks of tpot-rl. Each prints its figures and, as its last line, one JSON object.

    python tools/bench.py core      # the soccer server alone vs a bare Box2D loop
    python tools/bench.py match     # full games with perception and skills; Python-driven decisions
    python tools/bench.py game      # learning games (e = none, heur, DT) vs a bare Box2D floor, phase by phase
    python tools/bench.py decision  # the learner's per-decision cost in Python
    python tools/bench.py pass-dt   # passing drills per second, pass-model evaluation per decision
    python tools/bench.py league    # a small league with 1 and 2 worker processes, beside the same games bare
    python tools/bench.py rcss      # games on the real rcssserver vs the same server with 22 trivial clients
    python tools/bench.py stats --home forward --away switching [--games N] [--preset P] [--param NAME=VALUE]
                                    # game statistics (tpot.stats): shots, conversion, passes, restarts, speeds

Every figure is the median of --repeats runs; each comparison is measured in the same process, with
its baseline interleaved, because these machines are noisy.

The floors are Box2D loops with the match's bodies, units and step settings and no rules. `core` and
`match` use tp_bench_floor: 22 players, the ball and the goal posts, random dashes pulled back at the
pitch's edge, random kicks. `game` also runs tp_bench_floor_bare: the 22 players and the ball only, each
body's velocity written, one step and every position read back a cycle, no random draws -- the least a
soccer server on Box2D pays for these bodies. Its learning games (the shipped team files tpot-u1,
tpot-heur and tpot-dt-w1 against switching.yaml, tpot.game.play_game) are broken down by the core's phase
timers (Match.timers: physics, referee, perception, world_model, skills, decisions, records, other);
"python" is the rest of each game's wall time: the decision loop, the learner, the match's creation in
Python. The floors run on Box2D as it comes, its own profiling timers (b2Timer) running, and `game`
also times the bare floor without them (bare_floor_untimed_ms), as the core runs Box2D
(tpot._core.box2d_timers; docs/core.md): the least a soccer server on this Box2D pays, and the floor of
the targets (issue 30): ratio_dt_untimed, the e = DT game over it, <= 1.5; ratio_none_untimed <= 1.4.
ratio_dt, over the timed bare floor, is issue 17's reference, kept beside them.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from contextlib import contextmanager
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tpot.entry import limit_league_threads  # noqa: E402

# Before numpy loads: one BLAS thread, as tpot-tournament gives a league's process (tpot.entry). No benchmark
# calls BLAS; OpenBLAS's pool would spin beside the first timings, and again after each fork of `league`.
limit_league_threads()

import numpy as np  # noqa: E402

from tpot import _core  # noqa: E402
from tpot.league.cli import _positive  # noqa: E402  (the league CLI's whole-number check)
from tpot.match import Match, Team, make_params  # noqa: E402

CYCLES = 6000


def median_ms(samples):
    return statistics.median(samples) * 1000.0


def script(seed: int, cycles: int = CYCLES) -> np.ndarray:
    """The fixed random script: every player dashes, turns or kicks every cycle."""
    rng = np.random.default_rng(seed)
    c = Match.commands(cycles)
    c["kind"] = rng.integers(1, 4, size=c.shape)
    dash = rng.uniform(-30, 100, c.shape)
    turn = rng.uniform(-180, 180, c.shape)
    kick = rng.uniform(0, 100, c.shape)
    c["a"] = np.where(c["kind"] == 1, dash, np.where(c["kind"] == 2, turn, kick))
    c["b"] = rng.uniform(-180, 180, c.shape)
    return c


@contextmanager
def box2d_as_it_comes():
    """Box2D's own profiling timers running, as Box2D 2.4.1 comes. The floors are measured so: the fixed
    reference every target was set against. The core itself runs Box2D without them (docs/core.md, Box2D's
    timers): a match saves what they cost, a floor does not."""
    _core.box2d_timers(True)
    try:
        yield
    finally:
        _core.box2d_timers(False)


def floor_seconds(params, seed, bare=False) -> float:
    with box2d_as_it_comes():
        seconds, _ = _core.bench_floor(params, CYCLES, seed, bare=bare)
    return seconds


def bench_core(repeats: int) -> dict:
    params = make_params()
    cmds = script(1)
    ours, floor = [], []
    for r in range(repeats):
        floor.append(floor_seconds(params, r))
        m = Match(Team("commands"), Team("commands"), seed=r)
        t0 = time.perf_counter()
        m.step(cmds)
        ours.append(time.perf_counter() - t0)
    ours_ms, floor_ms = median_ms(ours), median_ms(floor)
    res = {
        "benchmark": "core",
        "cycles": CYCLES,
        "repeats": repeats,
        "game_ms": round(ours_ms, 2),
        "floor_ms": round(floor_ms, 2),
        "cycles_per_s": round(CYCLES / (ours_ms / 1000.0)),
        "floor_cycles_per_s": round(CYCLES / (floor_ms / 1000.0)),
        "ratio": round(ours_ms / floor_ms, 3),
    }
    print(f"core: {CYCLES} cycles, 22 players dashing/turning/kicking by a fixed script")
    print(f"  ours   {ours_ms:8.1f} ms  {res['cycles_per_s']:>8} cycles/s")
    print(f"  floor  {floor_ms:8.1f} ms  {res['floor_cycles_per_s']:>8} cycles/s  (bare Box2D, same bodies and steps)")
    print(f"  ratio  {res['ratio']:.3f}  (target <= 1.5; >= 40000 cycles/s)")
    return res


def _python_random_policy(seed):
    rng = np.random.default_rng(seed)

    def decide(match, decisions):
        return [int(rng.integers(0, d["n_targets"])) for d in decisions]
    return decide


def bench_match(repeats: int) -> dict:
    params = make_params()
    native, driven, floor = [], [], []
    decisions = 0
    for r in range(repeats):
        floor.append(floor_seconds(params, r))
        m = Match(Team("random"), Team("switching"), seed=r)
        t0 = time.perf_counter()
        m.play()
        native.append(time.perf_counter() - t0)
        m = Match(Team("external"), Team("switching"), seed=r)
        policy = _python_random_policy(r)
        count = [0]

        def counting(match, decs, policy=policy, count=count):
            count[0] += len(decs)
            return policy(match, decs)
        t0 = time.perf_counter()
        m.play(counting)
        driven.append(time.perf_counter() - t0)
        decisions += count[0]
    native_ms, driven_ms, floor_ms = median_ms(native), median_ms(driven), median_ms(floor)
    res = {
        "benchmark": "match",
        "repeats": repeats,
        "game_ms": round(native_ms, 1),
        "floor_game_ms": round(floor_ms, 1),
        "ratio": round(native_ms / floor_ms, 3),
        "python_driven_game_ms": round(driven_ms, 1),
        "python_driven_ratio": round(driven_ms / native_ms, 3),
        "decisions_per_game": round(decisions / repeats, 1),
    }
    print("match: a full 6000-cycle game, random vs switching, perception and skills for all 22")
    print(f"  all native      {native_ms:8.1f} ms")
    print(f"  floor           {floor_ms:8.1f} ms   ratio {res['ratio']:.3f} (target <= 2.0)")
    print(f"  Python-driven   {driven_ms:8.1f} ms   ratio {res['python_driven_ratio']:.3f} (target <= 1.3), "
          f"{res['decisions_per_game']} decisions per game")
    return res


def bench_decision(repeats: int) -> dict:
    """The learner's cost per decision in Python: features e(s, a) for all actions, B(s), the choice, as a
    game asks it (TPOTRuntime.decide_slot on the match's DecisionSlots)."""
    from tpot.game import play_game
    from tpot.match import DecisionSlots
    from tpot.teams import ScriptedSpec, TPOTSpec

    out = {"benchmark": "decision", "repeats": repeats}
    print("decision: features to chosen action, per decision, in Python (TPOT-RL team vs switching)")
    for feature in ("none", "rand", "heur"):
        spec = TPOTSpec("tpot", feature=feature)
        rt = spec.runtime(0)
        opp = ScriptedSpec("switching", kind="switching").runtime(0)
        # Real decisions from a game, replayed through the learner many times.
        captured = []
        orig = rt.decide_slot

        def capture(slots, k, orig=orig):
            captured.append(slots.record(k).copy())
            return orig(slots, k)
        rt.decide_slot = capture
        play_game((rt, opp), seed=1, game=50)
        rt.decide_slot = orig
        slots = DecisionSlots(np.array(captured, _core.DECISION_DTYPE))
        per = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            for _ in range(20):
                for k in range(len(captured)):
                    rt.decide_slot(slots, k)
            per.append((time.perf_counter() - t0) / (20 * len(captured)))
        us = statistics.median(per) * 1e6
        out[f"decide_us_{feature}"] = round(us, 2)
        print(f"  e = {feature:5s} {us:6.2f} us per decision ({len(captured)} decisions of a real game)")
    # The whole round trip per decision inside a learning game: the game's time over a native game's.
    native, learning, n_dec = [], [], 0
    for r in range(repeats):
        m = Match(Team("random"), Team("switching"), seed=r)
        t0 = time.perf_counter()
        m.play()
        native.append(time.perf_counter() - t0)
        rt = TPOTSpec("tpot", feature="heur").runtime(r)
        opp = ScriptedSpec("switching", kind="switching").runtime(r)
        t0 = time.perf_counter()
        res = play_game((rt, opp), seed=r, game=10)
        learning.append(time.perf_counter() - t0)
        n_dec += res.stats[0]["decisions"]
    n_dec /= repeats
    extra_us = (statistics.median(learning) - statistics.median(native)) / n_dec * 1e6
    out.update({"learning_game_ms": round(median_ms(learning), 1), "native_game_ms": round(median_ms(native), 1),
                "decisions_per_game": round(n_dec, 1), "round_trip_us": round(extra_us, 1),
                "decide_us": out["decide_us_heur"]})
    print(f"  learning game (e = heur) {out['learning_game_ms']} ms vs all-native {out['native_game_ms']} ms: "
          f"{extra_us:.1f} us per decision all told ({n_dec:.0f} decisions)   (target: decide <= 30 us)")
    return out


def _decision_points(nodes, seed: int, wanted: int):
    """Yields (match, k) at real decision points of a game: an external team (with the pass model loaded)
    that passes to random targets, against the switching team."""
    m = Match(Team("external"), Team("switching"), seed=seed)
    m.set_pass_model(0, nodes)
    rng = np.random.default_rng(seed)
    seen = 0
    while seen < wanted:
        info = m.run_raw()
        if info.reason == _core.RUN_GAME_OVER:
            return
        if info.reason == _core.RUN_DECISION:
            for k in range(info.n_decisions):
                yield m, k
            seen += info.n_decisions
            m.decide([int(rng.integers(0, 8)) for _ in range(info.n_decisions)])


def bench_pass_dt(repeats: int) -> dict:
    from tpot import passdt, passmodel
    n = 2000
    cfg = passdt.DrillConfig(seed=1)
    d = cfg.drill_def()
    single = []
    for r in range(repeats):
        t0 = time.perf_counter()
        _core.run_drills(d, r * n, n)
        single.append(time.perf_counter() - t0)
    workers = os.cpu_count() or 1
    t0 = time.perf_counter()
    passdt.run_drills(cfg, n * workers * 2, workers=workers, chunk=n // 2)
    parallel_s = time.perf_counter() - t0

    # The core's work per decision for the pass model: the 200 attributes of every kick target
    # (Players::pass_attributes_all, the code fill_decision runs) timed through the raw binding call at real
    # decision points, ctypes overhead included. Per decision: `repeats` timings of `loops` calls; the
    # fastest is the cost when nothing else wants the CPU (these machines are shared), the mean what it
    # cost under the load of the moment. The tree's walk comes on top: the Python evaluator counts its
    # tests per target (the core's walk is a few ns per test).
    nodes = passmodel.load_nodes("default")
    buf = np.zeros((_core.MAX_TARGETS, _core.NUM_PASS_ATTRS), np.float32)
    call, addr, cap = _core.lib.tp_match_pass_attrs, buf.ctypes.data, buf.size
    best, mean, attrs_seen, dt_seen, loops = [], [], [], [], 40
    for m, k in _decision_points(nodes, seed=3, wanted=300):
        ptr, targets = m._handle.ptr, int(m.decisions[k]["n_targets"])
        runs = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            for _ in range(loops):
                call(ptr, k, addr, cap)
            runs.append((time.perf_counter() - t0) / loops)
        best.append(min(runs))
        mean.append(sum(runs) / len(runs))
        attrs_seen.append(buf[:targets].copy())
        dt_seen.append(m.decisions[k]["dt_success"][:targets].copy())
    # Checked after the timings: the tree's evaluation in numpy between them slowed the next decision's
    # calls by about a quarter on this machine (cause not found; the calls themselves are the same).
    attrs = np.concatenate(attrs_seen)
    if not np.array_equal(np.concatenate(dt_seen), passmodel.evaluate(nodes, attrs)):
        raise AssertionError("the core's dt_success differs from the model evaluated on its attributes")
    t0 = time.perf_counter()
    for _ in range(loops):
        _core.lib.tp_abi_version()
    call_overhead_us = (time.perf_counter() - t0) / loops * 1e6
    decision_us = statistics.median(best) * 1e6
    loaded_us = statistics.median(mean) * 1e6
    tests = passmodel.mean_path_length(nodes, attrs)
    drills_per_s = n / statistics.median(single)
    res = {
        "benchmark": "pass-dt",
        "repeats": repeats,
        "drills_per_s": round(drills_per_s, 1),
        "drills_per_s_parallel": round(n * workers * 2 / parallel_s, 1),
        "workers": workers,
        "decision_eval_us": round(decision_us, 2),
        "decision_eval_p90_us": round(float(np.percentile(best, 90)) * 1e6, 2),
        "decision_eval_loaded_us": round(loaded_us, 2),
        "decisions_timed": len(best),
        "targets_per_decision": 8,
        "ctypes_call_us": round(call_overhead_us, 2),
        "tree_nodes": len(nodes),
        "tree_tests_per_target": round(tests, 2),
    }
    print(f"pass-dt: passing drills in the core, and the pass model's cost per decision (default model, "
          f"{len(nodes)} nodes)")
    print(f"  drills      {drills_per_s:8.0f} /s in one process, {res['drills_per_s_parallel']:.0f} /s on {workers}")
    print(f"  decision    {decision_us:8.2f} us median over {len(best)} decisions (p90 {res['decision_eval_p90_us']:.2f}; "
          f"{loaded_us:.2f} under the load of the moment) for the attributes of all 8 targets, a ctypes call "
          f"(~{call_overhead_us:.2f} us bare) included; the tree adds {tests:.1f} tests per target "
          f"(target <= 10 us)")
    return res


GAME_TEAMS = (("none", "tpot-u1"), ("heur", "tpot-heur"), ("dt", "tpot-dt-w1"))   # e, its team file
GAME_PHASES = (*_core.PHASE_NAMES, "python")


def bench_game(repeats: int) -> dict:
    """Full learning games (TPOT-RL with e = none (|U| = 1), heur and DT (|W| = 1), the shipped team files,
    against the switching team, through tpot.game.play_game) beside two Box2D floors, with the core's
    phase timers (Match.timers) breaking each game's wall time down; what is not inside the core's calls
    (the decision loop, the learner, Match creation in Python) is "python"."""
    from tpot import stats
    from tpot.game import play_game

    teams = Path(__file__).resolve().parents[1] / "tournaments" / "teams"
    specs = {e: stats.team_spec(str(teams / f"{name}.yaml")) for e, name in GAME_TEAMS}
    switching = stats.team_spec(str(teams / "switching.yaml"))
    params = make_params()
    interposed = _core.box2d_timers(False)
    bare, bare_untimed, floor = [], [], []
    wall = {e: [] for e in specs}
    phases = {e: {k: [] for k in GAME_PHASES} for e in specs}
    cycles = {e: [] for e in specs}
    decisions = {e: [] for e in specs}
    for r in range(repeats):
        bare.append(floor_seconds(params, r, bare=True))
        bare_untimed.append(_core.bench_floor(params, CYCLES, r, bare=True)[0])   # as the core runs Box2D
        floor.append(floor_seconds(params, r))
        for e, spec in specs.items():
            runtimes = (spec.runtime(r), switching.runtime(r))
            t0 = time.perf_counter()
            # Game 50 of the paper's schedule: a random action with probability 0.4, else the learner's.
            res = play_game(runtimes, seed=r, game=50, timers=True)
            seconds = time.perf_counter() - t0
            wall[e].append(seconds)
            for k, v in res.timers.items():
                phases[e][k].append(v)
            phases[e]["python"].append(seconds - sum(res.timers.values()))
            cycles[e].append(res.cycles)
            decisions[e].append(res.stats[0]["decisions"])
    bare_ms, untimed_ms, floor_ms = median_ms(bare), median_ms(bare_untimed), median_ms(floor)
    out = {"benchmark": "game", "cycles": CYCLES, "repeats": repeats, "bare_floor_ms": round(bare_ms, 1),
           "bare_floor_untimed_ms": round(untimed_ms, 1), "box2d_timers_interposed": interposed,
           "floor_ms": round(floor_ms, 1)}
    breakdown, per_cycle = {}, {}
    print(f"game: learning games (TPOT-RL vs switching, {CYCLES} cycles) beside the Box2D floors")
    print(f"  bare floor    {bare_ms:8.1f} ms  (tp_bench_floor_bare: 22 players and the ball, velocities written, one "
          f"step, positions read; no rules)")
    print(f"  bare untimed  {untimed_ms:8.1f} ms  (the same without Box2D's profiling timers, as the core runs "
          f"Box2D{'' if interposed else '; not interposed here: the same Box2D as above'})")
    print(f"  floor         {floor_ms:8.1f} ms  (tp_bench_floor: also goal posts, random dashes, pulled back at the "
          f"edges, random kicks)")
    for e in specs:
        game_ms = median_ms(wall[e])
        n_cycles = statistics.median(cycles[e])
        breakdown[e] = {k: round(median_ms(v), 2) for k, v in phases[e].items()}
        per_cycle[e] = {k: round(statistics.median(v) / n_cycles * 1e6, 2) for k, v in phases[e].items()}
        out[f"learning_game_ms_{e}"] = round(game_ms, 1)
        out[f"ratio_{e}"] = round(game_ms / bare_ms, 3)
        out[f"ratio_{e}_untimed"] = round(game_ms / untimed_ms, 3)
        out[f"decisions_per_game_{e}"] = round(statistics.median(decisions[e]), 1)
        print(f"  e = {e:4s}      {game_ms:8.1f} ms  {game_ms / bare_ms:5.2f} x bare floor, "
              f"{game_ms / floor_ms:5.2f} x floor; {out[f'decisions_per_game_{e}']:.0f} decisions of the learner")
    out["breakdown"] = breakdown
    out["breakdown_us_per_cycle"] = per_cycle
    print("  per game, ms (median of each phase; us per cycle of the game clock in brackets):")
    print("    " + f"{'phase':12s}" + "".join(f"{'e = ' + e:>20s}" for e in specs))
    for k in GAME_PHASES:
        print("    " + f"{k:12s}" + "".join(f"{breakdown[e][k]:10.2f} ({per_cycle[e][k]:6.2f})" for e in specs))
    print(f"  ratio_dt_untimed {out['ratio_dt_untimed']:.3f}  (the learning game with e = DT over the bare floor "
          f"without Box2D's timers, the least a server on this Box2D pays; target <= 1.5), ratio_none_untimed "
          f"{out['ratio_none_untimed']:.3f} (target <= 1.4); over the bare floor with them (issue 17's reference): "
          f"ratio_dt {out['ratio_dt']:.3f}")
    return out


LEAGUE_BENCH = """\
name: bench
seed: 1
game_cycles: 6000
teams:
  tpot-u1: {root}/tournaments/teams/tpot-u1.yaml
  tpot-heur: {root}/tournaments/teams/tpot-heur.yaml
  random: {root}/tournaments/teams/random.yaml
  switching: {root}/tournaments/teams/switching.yaml
phases:
  training: {{games: 10}}
  evaluation: {{games: 2}}
pairings:
  pairs: [[tpot-u1, random], [tpot-u1, switching], [tpot-heur, random], [tpot-heur, switching]]
"""


def _worker_start_seconds(jobs: int) -> float:
    """How long `jobs` league worker processes take to start and end, started as the process executor
    starts them (tpot.league.executors: forked on Linux, spawned with tpot imported and the core loaded
    elsewhere)."""
    from tpot.league import executors
    ctx = executors._worker_context()
    tasks = ctx.Queue()
    t0 = time.perf_counter()
    procs = [ctx.Process(target=executors._worker_main, args=(tasks, None), daemon=True) for _ in range(jobs)]
    with executors._worker_environment():
        for p in procs:
            p.start()
    for _ in procs:
        tasks.put(None)
    for p in procs:
        p.join()
    return time.perf_counter() - t0


def _bare_games(league, runs) -> dict:
    """The games of `runs` (tpot.league.schedule.Run) as the league plays them -- the same teams, seeds, game
    clock and learning as tpot.league.runner gives them -- each through tpot.game.play_game and nothing
    else: no messages, journal, checkpoints or tables. Returns (run, phase, game) -> (score, cycles, stats)."""
    from tpot.game import play_game
    from tpot.league.runner import build_spec, make_task
    from tpot.league.seeds import game_seed, runtime_seed
    out = {}
    for run in runs:
        task = make_task(league, run)
        runtimes = [build_spec(team).runtime(runtime_seed(league.seed, run.index, side))
                    for side, team in enumerate(task["teams"])]
        for phase in task["phases"]:
            for rt in runtimes:
                if hasattr(rt, "set_learning"):
                    rt.set_learning(phase["learning"])
            for g in range(phase["games"]):
                res = play_game(runtimes, params=task["physics"], preset=task["preset"],
                                seed=game_seed(league.seed, run.index, phase["name"], g), game=phase["clock_offset"] + g)
                out[(run.index, phase["name"], g)] = ([int(x) for x in res.score], int(res.cycles), res.stats)
    return out


def _check_same_games(bare: dict, folder: Path) -> None:
    """The bare games are the league's: each game's score, cycles and statistics as in its journal."""
    from tpot.league import load_results
    league = {(r["run"], r["phase"], r["game"]): ([r["home_goals"], r["away_goals"]], r["cycles"],
                                                   [r["stats"]["home"], r["stats"]["away"]])
              for r in load_results(folder)}
    if json.dumps(sorted(league.items()), sort_keys=True) != json.dumps(sorted(bare.items()), sort_keys=True):
        raise AssertionError("the bare games differ from the league's: they are not the same games")


def _cpu_seconds() -> float:
    """CPU seconds (user + system) of this process, all its threads, and of its children that have ended and
    been waited for (RUSAGE_CHILDREN: the league's workers, which the process executor joins)."""
    import resource
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return time.process_time() + children.ru_utime + children.ru_stime


def _all_children_reaped() -> None:
    """No worker process of this one is left unwaited-for, so that RUSAGE_CHILDREN holds all their CPU
    (multiprocessing.active_children also waits for any that has ended)."""
    import multiprocessing
    alive = multiprocessing.active_children()
    if alive:
        raise RuntimeError(f"{len(alive)} worker processes still running after the league: their CPU would be missed")


def _pair_job(league, runs) -> None:
    """A process of the machine's pair speedup: the bare games of `runs`."""
    _bare_games(league, runs)


def _machine_seconds(league, runs, n: int) -> tuple[float, float]:
    """Seconds until `n` processes, each playing the bare games of `runs`, all started at once as the process
    executor starts its workers, have all ended (the later one's end); and their CPU seconds, all told."""
    from tpot.league import executors
    ctx = executors._worker_context()
    procs = [ctx.Process(target=_pair_job, args=(league, runs), daemon=True) for _ in range(n)]
    t0, c0 = time.perf_counter(), _cpu_seconds()
    with executors._worker_environment():
        for p in procs:
            p.start()
    for p in procs:
        p.join()
    if any(p.exitcode != 0 for p in procs):
        raise RuntimeError("a pair-speedup process failed")
    return time.perf_counter() - t0, _cpu_seconds() - c0


PAIR_SPREAD_TARGET = 0.05     # the machine pair speedup's spread, (max - min) / median, of the last `repeats` rounds
MAX_ROUNDS_PER_REPEAT = 4     # at most 4 x repeats rounds while the spread stays above it


def _spread(samples) -> float:
    return (max(samples) - min(samples)) / statistics.median(samples)


def bench_league(repeats: int) -> dict:
    """A small league (4 runs of 12 ten-minute games, two learners) in rounds. A round plays: the machine's
    pair speedup's alone half (one process playing the bare games of the league's first two runs, a
    worker's share); the league serially (--jobs 1); the league with 2 worker processes (--jobs 2); the pair
    half (two processes playing that share at once); then the same 48 games bare, each through
    tpot.game.play_game in this process and nothing else (checked to be the league's games: score, cycles
    and statistics). The leagues are played end to end (worker start-up, journal and checkpoints included;
    the report page a league then draws, serial and the same for any --jobs, is timed once apart:
    report_s). The pair speedup, 2 x alone / pair, is what this machine's CPUs give two independent jobs,
    the most a 2-worker league can get (two busy vCPUs slow each other, so it is below 2); the one-process
    runs are next to each other in a round, and so are the two-process ones, so that a neighbour's load
    weighs alike on a round's speedup and on its pair speedup.

    The rounds go on until the pair speedup's spread over the last `repeats` rounds, (max - min) / median, is
    under 5 % (at most 4 x repeats rounds); every figure is the median over those last rounds, and
    speedup_over_pair the median of each round's speedup over its own pair speedup. CPU time is user +
    system time of every process: --jobs 1 is this process's; --jobs 2 is this process's (all its threads)
    and its workers' (ended and waited for: RUSAGE_CHILDREN; the bench checks that none is left). Load on
    the machine slows what runs but CPU time much less, so league_over_game_cpu (all of --jobs 2's CPU per
    game over a bare game's) is the league's own cost, but for what two processes at once cost the machine
    in CPU time (machine_pair_cpu_ratio: the pair's CPU time over the alone one's); wall time gives the
    speedup. Beside them, what bounds the speedup: the workers' start-up (worker_start_s, which a longer
    league amortises; the serial run has none) and the main process's CPU in --jobs 2 (main_cpu_s_jobs2:
    the journal, the checkpoints, the messages)."""
    from tpot.report import write_report
    import shutil
    import tempfile

    from tpot.league import load_league, play_league
    from tpot.league.schedule import runs as schedule_runs

    load_before = os.getloadavg()[0]      # other users of the machine skew the speedup: say how busy it was
    tmp = Path(tempfile.mkdtemp(prefix="tpot-bench-league-"))
    keys = ("s1", "s2", "cpu1", "cpu2", "main_cpu2", "bare_cpu", "start", "alone", "pair", "alone_cpu", "pair_cpu",
            "speedup", "pair_speedup", "over_pair")
    samples = {k: [] for k in keys}
    report_s = None
    try:
        path = tmp / "bench.yaml"
        path.write_text(LEAGUE_BENCH.format(root=Path(__file__).resolve().parents[1]))
        league = load_league(path)
        runs = list(schedule_runs(league))
        n_games = len(runs) * league.games_per_run()
        share = runs[: len(runs) // 2]
        max_rounds = MAX_ROUNDS_PER_REPEAT * repeats

        def machine(n: int, key: str) -> None:
            seconds, cpu = _machine_seconds(league, share, n)
            samples[key].append(seconds)
            samples[f"{key}_cpu"].append(cpu / n)

        def play(jobs: int, executor: str) -> Path:
            out = tmp / f"out-{len(samples[f's{jobs}'])}-{jobs}"
            t0, c0, m0 = time.perf_counter(), _cpu_seconds(), time.process_time()
            play_league(league, out, executor=executor, jobs=jobs, progress=False, log=lambda s: None, report=False)
            _all_children_reaped()
            samples[f"s{jobs}"].append(time.perf_counter() - t0)
            samples[f"cpu{jobs}"].append(_cpu_seconds() - c0)
            if jobs == 2:
                samples["main_cpu2"].append(time.process_time() - m0)
            return out

        for r in range(max_rounds):
            samples["start"].append(_worker_start_seconds(2))
            # The one-process runs next to each other, then the two-process ones: a neighbour's load, which
            # comes and goes, then weighs alike on a round's speedup and on its pair speedup.
            machine(1, "alone")
            serial = play(1, "serial")
            if report_s is None:
                t0 = time.perf_counter()
                write_report(serial)
                report_s = time.perf_counter() - t0
            shutil.rmtree(play(2, "process"))
            machine(2, "pair")
            c0 = time.process_time()
            bare = _bare_games(league, runs)
            samples["bare_cpu"].append(time.process_time() - c0)
            _check_same_games(bare, serial)
            shutil.rmtree(serial)
            samples["speedup"].append(samples["s1"][-1] / samples["s2"][-1])
            samples["pair_speedup"].append(2 * samples["alone"][-1] / samples["pair"][-1])
            samples["over_pair"].append(samples["speedup"][-1] / samples["pair_speedup"][-1])
            print(f"  round {r + 1}: speedup {samples['speedup'][-1]:.3f}, machine pair {samples['pair_speedup'][-1]:.3f} "
                  f"({samples['over_pair'][-1]:.3f} of it); CPU a game: --jobs 2 "
                  f"{samples['cpu2'][-1] / n_games * 1000:.1f} ms, --jobs 1 {samples['cpu1'][-1] / n_games * 1000:.1f}, "
                  f"bare {samples['bare_cpu'][-1] / n_games * 1000:.1f}", flush=True)
            if r + 1 >= repeats and _spread(samples["pair_speedup"][-repeats:]) < PAIR_SPREAD_TARGET:
                break
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    rounds = len(samples["s1"])
    med = {k: statistics.median(v[-repeats:]) for k, v in samples.items()}
    ms_per_game = {k: med[k] / n_games * 1000 for k in ("cpu1", "cpu2", "bare_cpu")}
    res = {
        "benchmark": "league",
        "runs": len(runs),
        "games": n_games,
        "game_cycles": league.game_cycles,
        "repeats": repeats,
        "rounds": rounds,
        "seconds_jobs1": round(med["s1"], 2),
        "seconds_jobs2": round(med["s2"], 2),
        "games_per_s_jobs1": round(n_games / med["s1"], 3),
        "games_per_s_jobs2": round(n_games / med["s2"], 3),
        "speedup": round(med["speedup"], 3),
        "machine_pair_speedup": round(med["pair_speedup"], 3),
        "speedup_over_pair": round(med["over_pair"], 3),
        "pair_spread": round(_spread(samples["pair_speedup"][-repeats:]), 3),
        "speedup_spread": round(_spread(samples["speedup"][-repeats:]), 3),
        "over_pair_spread": round(_spread(samples["over_pair"][-repeats:]), 3),
        "machine_alone_s": round(med["alone"], 2),
        "machine_pair_s": round(med["pair"], 2),
        "machine_pair_cpu_ratio": round(med["pair_cpu"] / med["alone_cpu"], 3),
        "league_cpu_ms_per_game": round(ms_per_game["cpu2"], 2),
        "league_cpu_ms_per_game_jobs1": round(ms_per_game["cpu1"], 2),
        "game_cpu_ms_per_game": round(ms_per_game["bare_cpu"], 2),
        "league_over_game_cpu": round(ms_per_game["cpu2"] / ms_per_game["bare_cpu"], 3),
        "league_jobs1_over_game_cpu": round(ms_per_game["cpu1"] / ms_per_game["bare_cpu"], 3),
        "worker_start_s": round(med["start"], 3),
        "speedup_ceiling": round(med["s1"] / (med["s1"] / 2 + med["start"]), 3),
        "main_cpu_s_jobs2": round(med["main_cpu2"], 3),
        "report_s": round(report_s, 2),
        "cpus": os.cpu_count(),
        "load_avg_1min_before": round(load_before, 2),
        "load_avg_1min_after": round(os.getloadavg()[0], 2),
    }
    spread_note = "" if res["pair_spread"] < PAIR_SPREAD_TARGET else \
        f" (still above {PAIR_SPREAD_TARGET:.0%} after {rounds} rounds: a busy spell)"
    print(f"league: {n_games} games of {league.game_cycles} cycles in {len(runs)} runs (2 learners vs random and "
          f"switching); medians of the last {repeats} of {rounds} rounds")
    print(f"  --jobs 1 (serial)     {med['s1']:6.2f} s  {res['games_per_s_jobs1']:6.2f} games/s  "
          f"{res['league_cpu_ms_per_game_jobs1']:6.1f} ms of CPU a game")
    print(f"  --jobs 2 (processes)  {med['s2']:6.2f} s  {res['games_per_s_jobs2']:6.2f} games/s  "
          f"{res['league_cpu_ms_per_game']:6.1f} ms of CPU a game, all processes")
    print(f"  the same games bare   {res['game_cpu_ms_per_game']:6.1f} ms of CPU a game (tpot.game.play_game alone): "
          f"league_over_game_cpu {res['league_over_game_cpu']:.3f} (target <= 1.1), --jobs 1 "
          f"{res['league_jobs1_over_game_cpu']:.3f}")
    print(f"  speedup {res['speedup']:.3f} against the machine's pair speedup {res['machine_pair_speedup']:.3f}; "
          f"a round's speedup over its pair speedup {res['speedup_over_pair']:.3f} (median; target >= 0.95, spread "
          f"{res['over_pair_spread']:.1%}); the pair's spread {res['pair_spread']:.1%}{spread_note}; 1-minute load "
          f"average {res['load_avg_1min_before']} before, {res['load_avg_1min_after']} after")
    print(f"  the machine: a worker's share of the games (the first {len(share)} runs, bare) takes "
          f"{med['alone']:.2f} s alone, {med['pair']:.2f} s for two processes at once, each using "
          f"{res['machine_pair_cpu_ratio']:.3f} x the CPU time of one alone (machine_pair_cpu_ratio: what two at "
          f"once cost in CPU time here, in --jobs 2 too)")
    print(f"  2 workers start in {med['start']:.2f} s: with the runs shared perfectly, at most "
          f"{res['speedup_ceiling']:.3f}; the main process used {res['main_cpu_s_jobs2']:.2f} s of CPU in --jobs 2")
    print(f"  the league's report page (not in the times above) takes {report_s:.2f} s more, whatever --jobs")
    return res


BENCHES = {"core": bench_core, "match": bench_match, "decision": bench_decision, "pass-dt": bench_pass_dt,
           "league": bench_league, "game": bench_game}


def _param(text: str):
    name, sep, value = text.partition("=")
    if not sep or not name:
        raise argparse.ArgumentTypeError(f"expected NAME=VALUE, got {text!r}")
    try:
        number = float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{name}: {value!r} is not a number") from None
    return name, int(number) if number.is_integer() and "." not in value else number


def main_stats(argv) -> int:
    from tpot import stats
    from tpot.league import ConfigError
    ap = argparse.ArgumentParser(prog="bench.py stats", description="Game statistics (tpot.stats) of N games "
                                 "between two teams; the last line is JSON.")
    ap.add_argument("--home", required=True, help="random, switching, forward, idle, a team YAML file or a frozen "
                    "table (.json)")
    ap.add_argument("--away", required=True, help="as --home")
    ap.add_argument("--games", type=int, default=20, help="games, seeds SEED..SEED+N-1 (default 20)")
    ap.add_argument("--preset", default="rcss-1998", choices=sorted(_core.PRESETS))
    ap.add_argument("--param", type=_param, action="append", default=[], metavar="NAME=VALUE",
                    help="a parameter override (repeatable)")
    ap.add_argument("--seed", type=int, default=0, help="seed of the first game (default 0)")
    args = ap.parse_args(argv)
    if args.games < 1:
        ap.error("--games must be at least 1")
    try:
        home, away = stats.team_spec(args.home), stats.team_spec(args.away)
        params = dict(args.param)
        t0 = time.perf_counter()
        res = stats.measure(home, away, args.games, args.preset, params, args.seed)
    except (ConfigError, ValueError, KeyError, OSError) as e:
        print(f"bench.py stats: {e.args[0] if isinstance(e, KeyError) else e}", file=sys.stderr)
        return 2
    res = {"benchmark": "stats", "home_team": args.home, "away_team": args.away, "preset": args.preset,
           "params": params, "seed": args.seed, **res, "seconds": round(time.perf_counter() - t0, 1)}
    print(f"stats: {args.home} (home) vs {args.away} (away), {args.games} games, {args.preset}"
          + (f", {params}" if params else "") + f"; score {res['score'][0]}-{res['score'][1]}")
    print(stats.format_table(res))
    print(json.dumps(res))
    return 0


def bench_rcss(repeats: int) -> dict:
    """Full games (6000 cycles, rcss-1998) on rcssserver in synch mode: the floor is the server with 22
    trivial clients (the bridge's sockets, each think answered with one command, nothing perceived or
    thought); against it, our scripted teams (forward vs switching) and a learning TPOT-RL team (e = DT,
    |W| = 1, Python at its decisions) against switching, each a fresh server, interleaved."""
    import tempfile

    from tpot.game import play_game
    from tpot.rcss import RcssMatch, rcssserver_path
    from tpot.stats import team_spec

    if rcssserver_path() is None:
        raise SystemExit("bench.py rcss: rcssserver is not installed (bash tools/bootstrap.sh rcssserver)")
    teams = Path(__file__).resolve().parents[1] / "tournaments" / "teams"
    learner_spec, switching = team_spec(str(teams / "tpot-dt-w1.yaml")), team_spec("switching")
    times = {"floor": [], "scripted": [], "learning": []}
    with tempfile.TemporaryDirectory(prefix="bench-rcss-") as tmp:
        for r in range(repeats):
            t0 = time.perf_counter()
            with RcssMatch(Team("idle", name="floor_l"), Team("idle", name="floor_r"), log_dir=tmp, name=f"floor{r}",
                           trivial=True) as m:
                m.play()
            times["floor"].append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            with RcssMatch(Team("forward", name="forward"), Team("switching", name="switching"), log_dir=tmp,
                           name=f"scripted{r}", seed=r) as m:
                m.play()
            times["scripted"].append(time.perf_counter() - t0)
            rts = [learner_spec.runtime(r), switching.runtime(r)]
            t0 = time.perf_counter()
            play_game(rts, seed=r, server="rcssserver", rcss_log=(tmp, f"learning{r}"), names=("tpot-dt", "switching"))
            times["learning"].append(time.perf_counter() - t0)
            print(f"rcss {r + 1}/{repeats}: floor {times['floor'][-1]:.2f} s, scripted {times['scripted'][-1]:.2f} s, "
                  f"learning {times['learning'][-1]:.2f} s", flush=True)
    med = {k: statistics.median(v) for k, v in times.items()}
    res = {"benchmark": "rcss", "cycles": CYCLES, "repeats": repeats, "cpus": os.cpu_count(),
           "floor_s": round(med["floor"], 2), "scripted_s": round(med["scripted"], 2),
           "learning_s": round(med["learning"], 2),
           "ratio_scripted": round(med["scripted"] / med["floor"], 3),
           "ratio_learning": round(med["learning"] / med["floor"], 3),
           "all_s": {k: [round(x, 2) for x in v] for k, v in times.items()}}
    print(f"rcss: floor (22 trivial clients) {res['floor_s']} s, forward vs switching {res['scripted_s']} s "
          f"(x{res['ratio_scripted']}), tpot-dt-w1 vs switching {res['learning_s']} s (x{res['ratio_learning']})")
    return res


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] == ["stats"]:
        return main_stats(argv[1:])
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("which", choices=sorted([*BENCHES, "rcss", "stats"]))
    ap.add_argument("--repeats", type=_positive, default=5, help="runs per figure (median), default 5")
    args = ap.parse_args(argv)
    res = (bench_rcss if args.which == "rcss" else BENCHES[args.which])(args.repeats)
    print(json.dumps(res))
    return 0


if __name__ == "__main__":
    sys.exit(main())
