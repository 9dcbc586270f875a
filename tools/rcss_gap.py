#!/usr/bin/env python3
"""The sim-to-server gap: the same pairings on the core and on rcssserver, their game statistics side by
side with 95 % intervals (docs/fidelity.md, "The real server"). Run by tools/calibrate.py --server
rcssserver, or alone:

    python tools/rcss_gap.py --tables DIR --games 20 --jobs 2 [--out out/rcss-gap]
    python tools/rcss_gap.py --from out/rcss-gap      # the tables again, from the .rcg and .rcl files kept there

The pairings: forward vs switching, random vs switching, and a frozen TPOT-RL team of each feature
(|U| = 1, e = heur, e = DT |W| = 1, e = rand |W| = 2: the tables DIR/*/NAME.training.json a league wrote)
against the switching team, each --games games with the rcss-1998 preset. Every figure is computed the
same way on both servers, from each game's .rcg and .rcl alone (the core's written by tpot.replay.write_rcg
and write_rcl from its recording and the commands its players gave, rcssserver's its own), never from the
core's true state: from the .rcg, goals, restarts by kind, the share of play_on, where the ball was, how
fast the ball and the players moved; from the .rcl, the commands the players sent in play_on (kicks,
dashes and turns per player, their mean power, and the share of answers without a body command). The
last line is JSON.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

FEATURES = {"tpot-u1": "|U| = 1", "tpot-heur": "e = heur", "tpot-dt-w1": "e = DT, |W| = 1",
            "tpot-rand-w2": "e = rand, |W| = 2"}
FIGURES = {   # name: what it is (per game unless said)
    "goals_home": "goals of the home (left) team",
    "goals_away": "goals of the away (right) team",
    "kick_ins": "kick-ins",
    "corner_kicks": "corner kicks",
    "goal_kicks": "goal kicks",
    "free_kicks": "free kicks (after a goalie's catch)",
    "offences": "offences called (catch faults, offside...: a free kick to the other side)",
    "play_on_share": "share of the cycles in play_on",
    "ball_x_home": "mean ball x in play_on, m, the home team attacking +x",
    "ball_in_away_half": "share of play_on with the ball in the away team's half",
    "ball_speed": "mean ball speed in play_on, m/cycle",
    "player_speed": "mean player speed in play_on, m/cycle",
    # from the .rcl: the commands the server received while the play mode was play_on
    "kicks": "kick commands per player in play_on",
    "dashes": "dash commands per player in play_on",
    "turns": "turn commands per player in play_on",
    "kick_power": "mean power of a kick command in play_on",
    "dash_power": "mean power of a dash command in play_on",
    "no_body_command": "share of the players' answers in play_on with no kick, dash, turn or catch",
}


def rcl_figures(path: Path) -> dict:
    """The compared figures of one game from its command log (.rcl) alone: every command a player sent
    while the referee's last word was play_on (rcssserver's: as they came; the core's: tpot.replay.write_rcl),
    per player (those that sent anything) and game."""
    from tpot.replay import read_rcl
    commands = read_rcl(path)
    players = len({(c.team, c.unum) for c in commands})
    on = [c for c in commands if c.mode == "play_on"]
    power = {name: [c.args[0] for c in on if c.name == name and c.args] for name in ("kick", "dash")}
    count = {name: sum(1 for c in on if c.name == name) for name in ("kick", "dash", "turn")}
    answers = idle = 0              # an answer ends with (done); the body commands are those the server moves by
    body = False
    for c in on:
        if c.name == "done":
            answers += 1
            idle += not body
            body = False
        elif c.name in ("kick", "dash", "turn", "catch"):
            body = True
    return {"kicks": count["kick"] / max(players, 1), "dashes": count["dash"] / max(players, 1),
            "turns": count["turn"] / max(players, 1),
            "kick_power": float(np.mean(power["kick"])) if power["kick"] else float("nan"),
            "dash_power": float(np.mean(power["dash"])) if power["dash"] else float("nan"),
            "no_body_command": idle / answers if answers else float("nan")}


def game_figures(rcg: Path) -> dict:
    """Every figure of one game: its .rcg's and those of the .rcl beside it (NAME.rcl or NAME.rcl.gz)."""
    stem = rcg.name.split(".rcg")[0]
    rcl = next((p for p in (rcg.with_name(stem + ".rcl.gz"), rcg.with_name(stem + ".rcl")) if p.is_file()),
               rcg.with_name(stem + ".rcl"))
    return {**rcg_figures(rcg), **rcl_figures(rcl)}


def rcg_figures(path: Path) -> dict:
    """The compared figures of one game, from its .rcg alone."""
    from tpot.replay import read_rcg
    log = read_rcg(path)
    times = log.times
    keep = np.r_[True, times[1:] != times[:-1]]            # one show per cycle (the last before a mode change counts)
    t, ball, players = times[keep], log.ball[keep], log.players[keep]
    modes = sorted(log.playmodes)
    words = np.array([""] * len(t), dtype=object)
    k = 0
    current = "before_kick_off"
    for i, ti in enumerate(t):
        while k < len(modes) and modes[k][0] <= ti:
            current = modes[k][1]
            k += 1
        words[i] = current
    on = words == "play_on"
    counts = {"kick_ins": ("kick_in_l", "kick_in_r"), "corner_kicks": ("corner_kick_l", "corner_kick_r"),
              "goal_kicks": ("goal_kick_l", "goal_kick_r"), "free_kicks": ("free_kick_l", "free_kick_r")}
    out = {name: sum(1 for _, w in modes if w in words_) for name, words_ in counts.items()}
    offences = ("catch_fault_", "free_kick_fault_", "back_pass_", "offside_", "foul_", "illegal_defense_")
    out["offences"] = sum(1 for _, w in modes if w.startswith(offences))
    score = log.teams[-1][3:5] if log.teams else (0, 0)
    out["goals_home"], out["goals_away"] = int(score[0]), int(score[1])
    out["play_on_share"] = float(on.mean())
    # consecutive play_on cycles only: speeds from position differences
    step = on[1:] & on[:-1] & (np.diff(t) == 1)
    bx = ball[:, 0]
    out["ball_x_home"] = float(bx[on].mean())
    out["ball_in_away_half"] = float((bx[on] > 0).mean())
    out["ball_speed"] = float(np.hypot(*np.diff(ball, axis=0)[step].T).mean())
    d = np.diff(players, axis=0)[step]
    out["player_speed"] = float(np.hypot(d[..., 0], d[..., 1]).mean())
    return out


def _team(name: str, tables: Path | None):
    from tpot.stats import team_spec
    if name in FEATURES:
        found = sorted(tables.glob(f"*/{name}.training.json")) if tables else []
        if not found:
            raise SystemExit(f"rcss_gap: no table {name}.training.json under {tables}")
        from tpot.league.kinds import FrozenSpec
        return FrozenSpec(name=name, table=str(found[0]))
    return team_spec(name)


def play_pairing(job: tuple) -> dict:
    """Plays one pairing's games on one server; returns the per-game figures."""
    server, home, away, games, tables, out, seed0 = job
    from tpot.game import play_game
    from tpot.match import make_params
    from tpot.replay import Replay, write_rcg, write_rcl
    folder = Path(out) / server / f"{home}-vs-{away}"
    folder.mkdir(parents=True, exist_ok=True)
    specs = [_team(home, Path(tables) if tables else None), _team(away, Path(tables) if tables else None)]
    runtimes = [specs[0].runtime(seed0), specs[1].runtime(seed0 + 1)]
    rows, walls = [], []
    for g in range(games):
        seed = seed0 + g
        t0 = time.perf_counter()
        if server == "core":
            r = play_game(runtimes, seed=seed, game=float(g), record=True, commands=True)
            rep = Replay.from_frames(r.recording, params=make_params("rcss-1998"), seed=seed, names=(home, away))
            path = write_rcg(rep, folder / f"g{g:03d}.rcg")
            write_rcl(rep, r.commands, folder / f"g{g:03d}.rcl.gz")
        else:
            r = play_game(runtimes, seed=seed, game=float(g), server="rcssserver", rcss_log=(str(folder), f"g{g:03d}"),
                          names=(home, away))
            path = Path(r.rcg)
        walls.append(time.perf_counter() - t0)
        fig = game_figures(path)
        assert (fig["goals_home"], fig["goals_away"]) == tuple(r.score), (path, r.score)
        rows.append(fig)
    return {"server": server, "home": home, "away": away, "games": rows, "wall_s": walls}


def from_logs(out: Path) -> list[dict]:
    """The per-game figures of every game kept under out/SERVER/HOME-vs-AWAY/ (the .rcg and .rcl files a
    run left, finished or not), as play_pairing returns them (without wall times)."""
    results = []
    for server in ("core", "rcssserver"):
        for folder in sorted((out / server).glob("*-vs-*")):
            home, _, away = folder.name.partition("-vs-")
            logs = sorted(folder.glob("g*.rcg")) + sorted(folder.glob("g*.rcg.gz"))
            rows = []
            for path in logs:
                try:
                    rows.append(game_figures(path))
                except Exception as e:  # noqa: BLE001 - a game still being written is left out
                    print(f"rcss_gap: {path}: left out ({' '.join(str(e).split())[:80]})", file=sys.stderr)
            results.append({"server": server, "home": home, "away": away, "games": rows, "wall_s": [float("nan")]})
    return results


def interval(values) -> tuple[float, float]:
    """Mean and the half-width of its 95 % interval (normal approximation, sample standard deviation)."""
    v = np.asarray(values, np.float64)
    if len(v) < 2:
        return float(v.mean()), float("nan")
    return float(v.mean()), 1.96 * float(v.std(ddof=1)) / math.sqrt(len(v))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tables", type=Path, help="a league folder's tables/ (frozen teams)")
    ap.add_argument("--from", dest="from_dir", type=Path, help="only read the .rcg and .rcl files a run left in this folder")
    ap.add_argument("--games", type=int, default=20)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", type=Path, default=ROOT / "out" / "rcss-gap")
    ap.add_argument("--seed", type=int, default=1000)
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    if args.from_dir is not None:
        results = from_logs(args.from_dir)
    else:
        if args.tables is None:
            ap.error("--tables is needed to play (or --from to read a run's logs)")
        pairings = [("forward", "switching"), ("random", "switching")] + [(f, "switching") for f in FEATURES]
        jobs = [(server, h, a, args.games, str(args.tables), str(args.out), args.seed)
                for h, a in pairings for server in ("core", "rcssserver")]
        with ProcessPoolExecutor(max_workers=args.jobs) as ex:
            results = list(ex.map(play_pairing, jobs))
    wall = time.perf_counter() - t0
    table = {}
    for r in results:
        key = f"{r['home']} vs {r['away']}"
        table.setdefault(key, {})[r["server"]] = {
            "figures": {name: interval([g[name] for g in r["games"]]) for name in FIGURES},
            "games": len(r["games"]), "wall_s_per_game": float(np.median(r["wall_s"]))}
    for key, by in table.items():
        if set(by) != {"core", "rcssserver"}:
            continue
        print(f"\n{key} ({by['core']['games']} games on the core, {by['rcssserver']['games']} on rcssserver; a game "
              f"{by['core']['wall_s_per_game']:.2f} s on the core, {by['rcssserver']['wall_s_per_game']:.2f} s on rcssserver)")
        print(f"  {'figure':20s} {'core':>17s} {'rcssserver':>17s}")
        for name in FIGURES:
            (a, da), (b, db) = by["core"]["figures"][name], by["rcssserver"]["figures"][name]
            print(f"  {name:20s} {a:9.3f} ± {da:5.3f} {b:9.3f} ± {db:5.3f}")
    print(f"\nwall {wall:.0f} s")
    print(json.dumps({"benchmark": "rcss-gap", "games": args.games, "pairings": table, "wall_s": round(wall, 1)}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
