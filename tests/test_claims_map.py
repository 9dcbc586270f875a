"""tools/worlds.py and tools/claims_map.py: the worlds of issue 29's map, the leagues that play them, and the
figures of one world, checked against hand computations (the map itself is a command: it plays 26,000 games)."""

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))

import claims_map  # noqa: E402
import worlds  # noqa: E402


def test_every_combination_of_the_free_choices_is_a_world_and_the_main_one_comes_first():
    ws = worlds.all_worlds()
    assert len(ws) == 16 and ws[0] == worlds.MAIN
    assert len({worlds.name(w) for w in ws}) == 16
    assert all(worlds.parse(worlds.name(w)) == w for w in ws)
    assert worlds.parse("") == worlds.MAIN
    assert worlds.parse("empty=random") == {**worlds.MAIN, "empty": "random"}
    with pytest.raises(ValueError, match=r"world 'empty=none': 'empty=none' is not one of passing=clear-line\|pass-model; "
                                         r"contested=at-once\|secure; empty=random\|estimate; goal_label=shot\|pass"):
        worlds.parse("empty=none")
    with pytest.raises(ValueError, match="no world is named 'main'"):
        worlds.parse("main")


def test_a_world_is_a_set_of_overrides_of_the_shipped_leagues():
    teams_2b = {"tpot-u1", "tpot-dt-w1", "tpot-dt-wu", "tpot-rand-w2", "tpot-heur", "switching"}
    models = {"pass": Path("/m/pass.json"), "shot": Path("/m/shot.json")}
    assert worlds.league_sets(worlds.MAIN, teams_2b, models) == []
    flip = {k: next(v for v in vals if v != worlds.MAIN[k]) for k, vals in worlds.CHOICES.items()}
    sets = worlds.league_sets(flip, teams_2b, models)
    hold = worlds.HOLD_CYCLES if flip["contested"] == "secure" else 0
    model = str(models[flip["goal_label"]])
    expected = [f"physics.hold_contested={hold}", f"teams.switching.passing={flip['passing']}",
                f"teams.tpot-dt-w1.pass_model={model}", f"teams.tpot-dt-wu.pass_model={model}"]
    if flip["passing"] == "pass-model":
        expected.append(f"teams.switching.pass_model={model}")
    expected += [f"teams.tpot-dt-w1.empty={flip['empty']}", f"teams.tpot-heur.empty={flip['empty']}"]
    assert sets == expected
    # Fig. 2(a)'s league has no switching team and no e = DT: only the physics reaches it.
    assert worlds.league_sets(flip, {"tpot-u1", "random"}, models) == [f"physics.hold_contested={hold}"]


def test_teams_play_once_for_all_the_worlds_their_games_do_not_depend_on():
    base = {"passing": "clear-line", "contested": "at-once", "empty": "random", "goal_label": "shot"}
    other = {**base, "empty": "estimate", "goal_label": "pass"}
    # |U| = 1 reads neither the pass model nor an empty B(s); the switching team here passes by a clear line.
    assert worlds.team_key(base, "tpot-u1") == worlds.team_key(other, "tpot-u1")
    assert worlds.team_key(base, "tpot-dt-wu") != worlds.team_key(other, "tpot-dt-wu")   # its pass model
    assert worlds.team_key(base, "tpot-heur") != worlds.team_key(other, "tpot-heur")     # its empty B(s)
    # A switching team that passes by its pass model makes every team depend on the goal label.
    model = {**base, "passing": "pass-model"}
    assert worlds.team_key(model, "tpot-u1") != worlds.team_key({**model, "goal_label": "pass"}, "tpot-u1")


def test_the_map_plays_43_team_variants_in_6_leagues():
    # Each league is one opponent world (the physics and the switching team). Variants of each team over the 15
    # worlds besides the main one, less the main world's own (read from the reproduction's league): |U| = 1
    # and rand 2 (clear-line) + 4 (pass-model: x goal label) - 1 = 5 each; DT, W = U 2 x 2 x 2 - 1 = 7; heur
    # (6 x 2 empty) - 1 = 11; DT, |W| = 1 16 - 1 = 15.
    plan = claims_map.plan(worlds.MAIN)
    assert len(plan) == 6
    per_team = {}
    for spec in plan.values():
        for team, _ in spec["teams"].values():
            per_team[team] = per_team.get(team, 0) + 1
    assert per_team == {"tpot-u1": 5, "tpot-rand-w2": 5, "tpot-dt-wu": 7, "tpot-heur": 11, "tpot-dt-w1": 15}


def test_a_league_file_is_the_shipped_teams_with_the_worlds_overrides(tmp_path):
    plan = claims_map.plan(worlds.MAIN)
    models = {"pass": tmp_path / "p.json", "shot": tmp_path / "s.json"}
    for lname, spec in plan.items():
        text = claims_map.league_file(lname, spec, models, tmp_path).read_text()
        assert f"name: {lname}\n" in text and "repeats: 3\n" in text
        assert text.count(", switching]") == len(spec["teams"])
        hold = spec["opponent"]["contested"] != worlds.MAIN["contested"]
        assert ("hold_contested" in text) == hold


def _game(team, run, phase, f, a, stats=None):
    s = stats or {"decisions": 10, "reinforcements": 10, "all_filtered": 1, "available": [5] * 8,
                  "chosen": [2, 1, 1, 1, 1, 1, 2, 1], "filtered": [5, 0, 0, 0, 0, 0, 0, 0],
                  "forward_actions": [0, 1, 2]}
    return {"run": run, "game": 0, "phase": phase, "home": team, "away": "switching", "home_goals": f,
            "away_goals": a, "stats": {"home": s, "away": {}}}


def test_a_worlds_claims_are_welch_intervals_signed_to_the_papers_side():
    games = []
    diffs = {"tpot-dt-w1": [10, 12, 14], "tpot-u1": [0, 2, 4], "tpot-dt-wu": [5, 5, 8], "tpot-rand-w2": [20, 22, 24],
             "tpot-heur": [11, 12, 13]}
    for t, ds in diffs.items():
        for r, d in enumerate(ds):
            run = f"r{r}-{t}"
            games.append(_game(t, run, "training", 1, 1))
            games.append(_game(t, run, "evaluation", d + 3, 3))
    rows = {t: (games, t) for t in diffs}
    fig = claims_map.world_figures(worlds.MAIN, rows)
    c = fig["claims"]
    # dt-w1 against u1: means 12 and 2, sds 2 and 2, se = sqrt(4/3 + 4/3) = 1.633, Welch df = 4, t = 2.776:
    # 10 +- 4.533.
    assert c["dt_w1_beats_u1"] == {"diff": 10.0, "lo": 5.47, "hi": 14.53, "verdict": "holds"}
    assert c["dt_w1_beats_rand_w2"]["verdict"] == "reversed" and c["dt_w1_beats_rand_w2"]["diff"] == -10.0
    assert c["dt_w1_beats_heur"]["verdict"] == "not shown"
    # u1 against the switching team: mean +2, sd 2, t(2) = 4.303: 2 +- 4.969, signed for "loses": -2 [-6.97, +2.97].
    assert c["u1_loses_to_switching"] == {"diff": -2.0, "lo": -6.97, "hi": 2.97, "verdict": "not shown"}
    assert fig["runs"] == 3
    # 15 test games, (d + 6) goals each: the d sum to 36 + 6 + 18 + 66 + 36 = 162, and 6 * 15 = 90; the switching team scored 3 in each.
    assert fig["env"]["test_goals_per_game"] == 16.8
    assert fig["switching_goals_per_test_game"] == 3.0
    # Per test decision (10 a game): action 0 filtered 5 times, chosen twice; 1 of 10 decisions had all filtered.
    assert fig["actions"]["tpot-dt-w1"] == {"chosen": [0.2, 0.1, 0.1, 0.1, 0.1, 0.1, 0.2, 0.1],
                                            "filtered": [0.5, 0, 0, 0, 0, 0, 0, 0]}
    assert fig["env"]["dt_all_filtered_share"] == 0.1
    assert fig["env"]["dt_filtered_share"] == round(5 / 80, 4)
    assert fig["env"]["forward_share"] == round(4 / 15, 4)


def test_the_map_of_unfinished_leagues_is_one_line_and_exit_2(tmp_path, capsys):
    assert claims_map.main(["--report-only", "--out", str(tmp_path / "map"), "--main", str(tmp_path / "fig2b"),
                            "--doc", str(tmp_path / "claims-map.md")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"claims_map: not finished: {tmp_path / 'fig2b'}, map-hold-line, map-hold-model-pass, "
                   f"map-hold-model-shot, map-once-line, map-once-model-pass, map-once-model-shot; play them: python "
                   f"tools/claims_map.py --out {tmp_path / 'map'} --main {tmp_path / 'fig2b'}"]
    assert not (tmp_path / "claims-map.md").exists()
