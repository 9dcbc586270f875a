#!/usr/bin/env python3
"""Where the paper's Fig. 2(b) claims hold (issue 29): Fig. 2(b)'s five configurations against the switching
team, 3 runs of 160 + 40 games each, on every world of tools/worlds.py (each combination of the free
choices no source settles), and per world its environment statistics, the seven claims of
docs/reproduction.md (holds / reversed / not shown, with the 95 % interval), the switching team's goals
per test game and, per action, the shares filtered and chosen.

    python tools/claims_map.py --jobs 2                              # play what is missing, then write the map
    python tools/claims_map.py --main out/reproduction/fig2b         # the main world's row from that league
    python tools/claims_map.py --report-only                         # only write the map from finished leagues

The main world's row is the reproduction's Fig. 2(b) league (5 runs; --main, by default
out/reproduction/fig2b, which `python tools/reproduce.py` plays). A team whose games depend on none of the
choices a world changes from the main one (worlds.team_key) plays them once: the map reads those runs from
the main world's league, and a league of its own otherwise. The leagues are written as league files into
--out and played with tpot-tournament (a league already finished is read as it is, a stopped one resumed),
one progress line per league. Writes docs/claims-map.json, docs/claims-map.md (with
docs/claims-map-analysis.md's text, if present) and docs/img/claims-map.png.

The map is a finding, not a knob: no world, skill or parameter is chosen by it.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
sys.path.insert(0, str(ROOT))

import worlds  # noqa: E402
from calibrate import CONFIGS, TARGETS  # noqa: E402
from reproduce import by_run, ci95, goals, league_done, learner_stats, play, say, welch_ci95  # noqa: E402
from tpot.league.results import load_results  # noqa: E402

RUNS = 3
SEED = 1998
# id: (text, team a, team b or None for a claim against the switching team, sign: + when a beats b / a wins)
CLAIMS = {
    "dt_w1_beats_u1": ("e = DT, |W| = 1 beats |U| = 1", "tpot-dt-w1", "tpot-u1", 1),
    "dt_w1_beats_rand_w2": ("e = DT, |W| = 1 beats e = rand, |W| = 2", "tpot-dt-w1", "tpot-rand-w2", 1),
    "dt_w1_beats_heur": ("e = DT, |W| = 1 beats e = heur", "tpot-dt-w1", "tpot-heur", 1),
    "dt_w1_beats_dt_wu": ("e = DT, |W| = 1 beats e = DT, W = U", "tpot-dt-w1", "tpot-dt-wu", 1),
    "dt_wu_beats_u1": ("e = DT, W = U beats |U| = 1", "tpot-dt-wu", "tpot-u1", 1),
    "u1_loses_to_switching": ("|U| = 1 loses to the switching team", "tpot-u1", None, -1),
    "dt_w1_beats_switching": ("e = DT, |W| = 1 beats the switching team", "tpot-dt-w1", None, 1),
}
SHORT = {"passing": {"clear-line": "line", "pass-model": "model"}, "contested": {"at-once": "once", "secure": "hold"},
         "empty": {"random": "rand", "estimate": "est"}, "goal_label": {"shot": "shot", "pass": "pass"}}


# ---- the leagues ---------------------------------------------------------------------------------------

def opponent_world(world: dict) -> dict:
    """What the whole league shares: the physics and the switching team (its passing and pass model)."""
    o = {"contested": world["contested"], "passing": world["passing"]}
    if world["passing"] == "pass-model":
        o["goal_label"] = world["goal_label"]
    return o


def variant_name(team: str, key: tuple) -> str:
    k = dict(key)
    parts = [SHORT[c][k[c]] for c in ("goal_label", "empty") if c in k and team in _depends(c)]
    return "_".join([team, *parts])


def _depends(choice: str) -> tuple[str, ...]:
    return worlds.DT_TEAMS if choice == "goal_label" else worlds.FILTERING_TEAMS


def plan(main_world: dict) -> dict:
    """{league name: {"opponent": opponent world, "teams": {variant: (team, key)}}} for the teams of every world
    but the main one whose key differs from the main world's."""
    leagues: dict = {}
    for world in worlds.all_worlds():
        if world == main_world:
            continue
        for team in CONFIGS:
            key = worlds.team_key(world, team)
            if key == worlds.team_key(main_world, team):
                continue
            opp = opponent_world(world)
            lname = "map-" + "-".join(SHORT[c][v] for c, v in opp.items())
            leagues.setdefault(lname, {"opponent": opp, "teams": {}})["teams"][variant_name(team, key)] = (team, key)
    return leagues


def league_file(lname: str, spec: dict, models: dict, folder: Path) -> Path:
    """Writes the league file of one opponent world: its team variants, each against the switching team."""
    opp = spec["opponent"]
    base = {**worlds.MAIN, **opp}
    teams_dir = ROOT / "tournaments" / "teams"
    lines = [f"# written by tools/claims_map.py: Fig. 2(b)'s teams against the switching team in the world(s) {opp}",
             f"name: {lname}", f"seed: {SEED}", "preset: rcss-1998", "game_cycles: 6000", "teams:"]
    for variant, (team, key) in sorted(spec["teams"].items()):
        world = {**base, **dict(key)}
        over = {}
        if team in worlds.DT_TEAMS and world["goal_label"] != worlds.MAIN["goal_label"]:
            over["pass_model"] = str(models[world["goal_label"]])
        if team in worlds.FILTERING_TEAMS and world["empty"] != worlds.MAIN["empty"]:
            over["empty"] = world["empty"]
        body = ", ".join([f"include: {teams_dir / (team + '.yaml')}", *(f"{k}: {v}" for k, v in over.items())])
        lines.append(f"  {variant}: {{{body}}}")
    sw = {}
    if opp["passing"] != worlds.MAIN["passing"]:
        sw["passing"] = opp["passing"]
    if opp["passing"] == "pass-model" and base["goal_label"] != worlds.MAIN["goal_label"]:
        sw["pass_model"] = str(models[base["goal_label"]])
    lines.append("  switching: {" + ", ".join([f"include: {teams_dir / 'switching.yaml'}",
                                                 *(f"{k}: {v}" for k, v in sw.items())]) + "}")
    if opp["contested"] != worlds.MAIN["contested"]:
        hold = worlds.HOLD_CYCLES if opp["contested"] == "secure" else 0
        lines += ["physics:", f"  hold_contested: {hold}"]
    lines += ["phases:", "  training: {games: 160}", "  evaluation: {games: 40}", "pairings:", "  pairs:"]
    lines += [f"    - [{v}, switching]" for v in sorted(spec["teams"])]
    lines.append(f"repeats: {RUNS}")
    path = folder / f"{lname}.yaml"
    text = "\n".join(lines) + "\n"
    if not path.is_file() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")
    return path


# ---- the figures of one world --------------------------------------------------------------------------

def world_rows(world: dict, main_world: dict, main_games: list, league_games: dict, leagues: dict) -> dict:
    """{team: (games, name in them)} of a world's five configurations."""
    rows = {}
    for team in CONFIGS:
        key = worlds.team_key(world, team)
        if world == main_world or key == worlds.team_key(main_world, team):
            rows[team] = (main_games, team)
            continue
        for lname, spec in leagues.items():
            variant = variant_name(team, key)
            if spec["opponent"] == opponent_world(world) and variant in spec["teams"]:
                rows[team] = (league_games[lname], variant)
                break
        else:
            raise KeyError(f"no league plays {team} in {worlds.name(world)}")
    return rows


def test_diffs(games: list, team: str) -> list[int]:
    return [sum(goals(g, team)[0] - goals(g, team)[1] for g in rg) for rg in by_run(games, team, "evaluation")]


def world_figures(world: dict, rows: dict) -> dict:
    diffs = {t: test_diffs(g, n) for t, (g, n) in rows.items()}
    claims = {}
    for cid, (_, a, b, sign) in CLAIMS.items():
        m, h = welch_ci95(diffs[a], diffs[b]) if b else ci95(diffs[a])
        d, lo, hi = sign * m, sign * m - h, sign * m + h
        verdict = "holds" if lo > 0 else "reversed" if hi < 0 else "not shown"
        claims[cid] = {"diff": round(d, 2), "lo": round(lo, 2), "hi": round(hi, 2), "verdict": verdict}
    goals_all = switching = n_games = 0
    actions = {}
    for t, (g, n) in rows.items():
        for rg in by_run(g, n, "evaluation"):
            for game in rg:
                f, a = goals(game, n)
                goals_all += f + a
                switching += a
                n_games += 1
        st = learner_stats(g, n, "evaluation")
        dec = max(1, st["decisions"])
        actions[t] = {"chosen": [round(float(c) / dec, 4) for c in st["chosen"]],
                      "filtered": [round(float(c) / dec, 4) for c in st["filtered"]]}
    g_dt, n_dt = rows["tpot-dt-w1"]
    train, test = learner_stats(g_dt, n_dt, "training"), learner_stats(g_dt, n_dt, "evaluation")
    env = {"test_goals_per_game": round(goals_all / max(1, n_games), 3),
           "dt_filtered_share": round(float(train["filtered_share"]), 4),
           "dt_all_filtered_share": round(train["all_filtered"] / max(1, train["decisions"]), 4),
           "actions_per_team_per_game": round(test["decisions"] / test["games"], 1),
           "forward_share": round(float(test["forward_share"]), 4)}
    runs = {t: len(by_run(g, n, "evaluation")) for t, (g, n) in rows.items()}
    return {"name": worlds.name(world), "main": False, "runs": min(runs.values()), "runs_per_team": runs,
            "choices": dict(world), "env": env, "claims": claims,
            "switching_goals_per_test_game": round(switching / max(1, n_games), 3), "actions": actions}


# ---- the document --------------------------------------------------------------------------------------

CELL = {"holds": "**holds**", "reversed": "*reversed*", "not shown": "not shown"}


def heat_map(doc: dict, path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap

    rows = doc["worlds"]
    ids = list(CLAIMS)
    code = {"reversed": 0, "not shown": 1, "holds": 2}
    grid = np.array([[code[w["claims"][c]["verdict"]] for c in ids] for w in rows])
    fig, ax = plt.subplots(figsize=(11, 0.42 * len(rows) + 2.2))
    ax.imshow(grid, cmap=ListedColormap(["#d7301f", "#d9d9d9", "#1a9850"]), vmin=0, vmax=2, aspect="auto")
    for r, w in enumerate(rows):
        for c, cid in enumerate(ids):
            cl = w["claims"][cid]
            ax.text(c, r, f"{cl['diff']:+.0f}\n[{cl['lo']:+.0f}, {cl['hi']:+.0f}]", ha="center", va="center", fontsize=6.5)
    ax.set_xticks(range(len(ids)), [CLAIMS[c][0].replace(" beats ", "\nbeats ").replace(" loses ", "\nloses ")
                                    for c in ids], fontsize=7)
    ax.set_yticks(range(len(rows)), [("* " if w["main"] else "") + w["name"] for w in rows], fontsize=7)
    ax.set_title("Fig. 2(b)'s claims by world: green holds, red reversed, grey not shown "
                 "(goal difference on the paper's side, 95 % interval)", fontsize=9)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_doc(doc: dict, md: Path, img: Path, analysis: Path) -> None:
    heat_map(doc, img)
    rows = doc["worlds"]
    out = []
    w = out.append
    w("# Where the paper's Fig. 2(b) claims hold: a map over the free choices")
    w("")
    w("Written by `python tools/claims_map.py` (issue 29) from its leagues; the figures are also in "
      "[claims-map.json](claims-map.json). Each world is one value of each free choice of `tools/worlds.py`, "
      "choices no source settles (docs/fidelity.md says what the sources do say); the main world, marked *, is "
      "the shipped default, fixed and committed before any Fig. 2(b) league was played on it. Each world plays "
      "Fig. 2(b)'s five configurations against the switching team, 160 training games and 40 test games per run "
      f"({RUNS} runs; the main world's 5 are the reproduction's, docs/reproduction.md). A claim's difference is "
      "signed so that positive is the paper's side: *holds* when its 95 % interval lies above 0, *reversed* "
      "below, otherwise not shown. Teams whose games depend on none of the choices a world changes from the "
      "main one play the main world's runs.")
    w("")
    w("The choices: **passing**, the switching team's receiver by a clear kick line (`clear-line`) or by its "
      "pass model (`pass-model`); **contested**, a player whose ball an opponent can reach within a cycle "
      f"decides at once (`at-once`) or first turns the ball away for up to {worlds.HOLD_CYCLES} cycles "
      "(`secure`); **empty**, an empty B(s) met with a random action (`random`) or the rough Q estimates "
      "(`estimate`); **goal_label**, the pass tree's label of the kick at the goal: a success when it scores "
      "(`shot`) or when it reaches its aim point (`pass`).")
    w("")
    w("![the claims by world](img/claims-map.png)")
    w("")
    w("## The claims")
    w("")
    w("| world | " + " | ".join(CLAIMS[c][0].replace("|", "\\|") for c in CLAIMS) + " |")
    w("|---|" + "---|" * len(CLAIMS))
    for r in rows:
        cells = [f"{CELL[r['claims'][c]['verdict']]} {r['claims'][c]['diff']:+.1f} "
                 f"[{r['claims'][c]['lo']:+.1f}, {r['claims'][c]['hi']:+.1f}]" for c in CLAIMS]
        w(f"| {'* ' if r['main'] else ''}{r['name']} | " + " | ".join(cells) + " |")
    w("")
    w("How often each claim holds, by the value of each choice (worlds where it holds / worlds with that value):")
    w("")
    w("| choice = value | " + " | ".join(CLAIMS[c][0].replace("|", "\\|") for c in CLAIMS) + " |")
    w("|---|" + "---|" * len(CLAIMS))
    for choice, values in worlds.CHOICES.items():
        for v in values:
            sub = [r for r in rows if r["choices"][choice] == v]
            cells = []
            for c in CLAIMS:
                held = sum(r["claims"][c]["verdict"] == "holds" for r in sub)
                rev = sum(r["claims"][c]["verdict"] == "reversed" for r in sub)
                cells.append(f"{held}/{len(sub)}" + (f" ({rev} reversed)" if rev else ""))
            w(f"| {choice} = {v} | " + " | ".join(cells) + " |")
    w("")
    w("## The worlds' environment statistics")
    w("")
    w("The calibration's figures (tools/calibrate.py; the bands issue 29 set), and the switching team's goals "
      "per test game, pooled over the five configurations:")
    w("")
    w("| world | test goals a game | DT filtered (training) | all 8 filtered | actions a team a game (DT, test) "
      "| forward share (DT, test) | switching's goals a test game | runs |")
    w("|---|---|---|---|---|---|---|---|")
    bands = {k: v[1] for k, v in TARGETS.items()}
    w("| bands | " + " | ".join(f"{bands[k][0]:g}-{bands[k][1]:g}" for k in
                              ("test_goals_per_game", "dt_filtered_share", "dt_all_filtered_share",
                               "actions_per_team_per_game", "forward_share")) + " | | |")
    for r in rows:
        e = r["env"]
        w(f"| {'* ' if r['main'] else ''}{r['name']} | {e['test_goals_per_game']:.2f} | "
          f"{100 * e['dt_filtered_share']:.1f} % | {100 * e['dt_all_filtered_share']:.1f} % | "
          f"{e['actions_per_team_per_game']:.0f} | {100 * e['forward_share']:.1f} % | "
          f"{r['switching_goals_per_test_game']:.2f} | {r['runs']} |")
    w("")
    w("## Per action: filtered and chosen (test games)")
    w("")
    w("Shares of each configuration's test decisions, per action (the 8 targets of Fig. 1(a): their goal, "
      "their corners, the halfway flags, our corners, our goal). *filtered*: e = DT, |W| = 1's filter dropped "
      "it; *chosen*: it was taken.")
    w("")
    w("| world | DT \\|W\\| = 1 filtered | DT \\|W\\| = 1 chosen | \\|U\\| = 1 chosen | heur chosen |")
    w("|---|---|---|---|---|")
    pct = lambda xs: " ".join(f"{100 * x:.0f}" for x in xs)  # noqa: E731
    for r in rows:
        a = r["actions"]
        w(f"| {'* ' if r['main'] else ''}{r['name']} | {pct(a['tpot-dt-w1']['filtered'])} | "
          f"{pct(a['tpot-dt-w1']['chosen'])} | {pct(a['tpot-u1']['chosen'])} | {pct(a['tpot-heur']['chosen'])} |")
    w("")
    if analysis.is_file():
        w(analysis.read_text(encoding="utf-8").rstrip())
        w("")
    md.write_text("\n".join(out), encoding="utf-8")


# ---- main ----------------------------------------------------------------------------------------------

def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=ROOT / "out" / "claims-map", help="leagues (default out/claims-map)")
    ap.add_argument("--main", type=Path, default=ROOT / "out" / "reproduction" / "fig2b",
                    help="the main world's finished Fig. 2(b) league (default out/reproduction/fig2b)")
    ap.add_argument("--jobs", type=int, default=2, help="games played at once (default 2)")
    ap.add_argument("--report-only", action="store_true", help="play nothing: write the map from finished leagues")
    ap.add_argument("--doc", type=Path, default=ROOT / "docs" / "claims-map.md", help="the page to write")
    args = ap.parse_args(argv)
    if args.jobs < 1:
        ap.error("--jobs must be at least 1")
    main_world = dict(worlds.MAIN)
    leagues = plan(main_world)
    t0 = time.perf_counter()
    if not args.report_only:
        args.out.mkdir(parents=True, exist_ok=True)
        models = worlds.ensure_models(worlds.CHOICES["goal_label"], args.out / "models", args.jobs)
        for k, (lname, spec) in enumerate(sorted(leagues.items()), 1):
            file = league_file(lname, spec, models, args.out)
            say(f"claims-map: league {k}/{len(leagues)} {lname}: {len(spec['teams'])} teams x {RUNS} runs")
            play(lname, str(file), [], args.out, args.jobs)
    missing = [n for n in sorted(leagues) if not league_done(args.out / n)]
    if not league_done(args.main):
        missing.insert(0, str(args.main))
    if missing:
        print(f"claims_map: not finished: {', '.join(missing)}; play them: python tools/claims_map.py "
              f"--out {args.out} --main {args.main}", file=sys.stderr)
        return 2
    main_games = load_results(args.main)
    league_games = {n: load_results(args.out / n) for n in leagues}
    doc = {"worlds": []}
    for world in worlds.all_worlds():
        fig = world_figures(world, world_rows(world, main_world, main_games, league_games, leagues))
        fig["main"] = world == main_world
        doc["worlds"].append(fig)
    json_path = args.doc.with_suffix(".json")
    json_path.write_text(json.dumps(doc, indent=1) + "\n", encoding="utf-8")
    write_doc(doc, args.doc, args.doc.parent / "img" / "claims-map.png", args.doc.with_name("claims-map-analysis.md"))
    say(f"claims-map: wrote {args.doc}, {json_path} ({len(doc['worlds'])} worlds) in {time.perf_counter() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
