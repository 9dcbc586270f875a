"""tpot.stats: the game-statistics definitions on hand-built event streams, and the instrument end to end."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tpot import _core, stats
from tpot.match import Match, Team

EV = _core.EVENT
ROOT = Path(__file__).resolve().parents[1]
HL = 52.5


def ev(cycle, kind, team=-1, player=-1, mode=1, x=0.0, y=0.0, a=None, b=None, speed=0.0, info=0):
    return (cycle, EV[kind], team, player, mode, x, y, x if a is None else a, y if b is None else b, speed, info)


def stream(*rows):
    return np.array(list(rows), _core.EVENT_DTYPE)


def kick(cycle, player, seq, x, y, aim, speed, shot=False, dribble=False):
    info = seq | (_core.KICK_SHOT if shot else 0) | (_core.KICK_DRIBBLE if dribble else 0)
    return ev(cycle, "kick", player // 11, player, x=x, y=y, a=aim[0], b=aim[1], speed=speed, info=info)


def test_a_shot_that_scores_counts_its_distance_band_and_last_kick_speed():
    # Player 9 (team 0) shoots from 12 m in front of the +x goal in two kicks; the ball goes in.
    e = stream(
        ev(10, "touch", 0, 9, x=40.5, y=0.0),
        kick(10, 9, 1, 40.5, 0.0, (HL, 6.3), 1.1, shot=True),
        kick(11, 9, 2, 41.0, 0.1, (HL, 6.3), 1.6, shot=True),
        ev(20, "goal", 0, 9, mode=7, x=HL, y=5.0),
        ev(20, "mode", 0, -1, mode=7),
    )
    g = stats.game_counts(e, None, HL)
    assert g.goals == [1, 0]
    assert g.shots[0] == [(pytest.approx(12.0), pytest.approx(1.6), True)]
    res = stats.summarize([g])
    assert res["shots_per_game"] == 1 and res["conversion_lt15"] == 1.0 and res["conversion_10_15"] == 1.0
    assert res["conversion_15_20"] is None and res["shot_speed_p50"] == pytest.approx(1.6)
    assert res["home"]["shots_per_game"] == 1 and res["away"]["shots_per_game"] == 0


def test_a_saved_shot_and_a_shot_at_the_other_goal():
    # Player 20 (team 1) shoots at the -x goal from 25 m; the goalie of team 0 catches it.
    e = stream(
        kick(5, 20, 1, -27.5, 0.0, (-HL, -6.3), 2.0, shot=True),
        ev(12, "touch", 0, 0, x=-50.0, y=-1.0),
        ev(12, "catch", 0, 0, x=-50.0, y=-1.0),
        ev(12, "goal", 1, 20, mode=7),       # a later goal does not belong to the shot
    )
    g = stats.game_counts(e, None, HL)
    assert g.shots[1] == [(pytest.approx(25.0), pytest.approx(2.0), False)]
    assert g.catches == [1, 0]
    res = stats.summarize([g])
    assert res["conversion_25_30"] == 0.0 and res["conversion_lt15"] is None and res["catches_per_game"] == 1


def test_pass_completion_is_the_next_touch_by_a_teammate():
    e = stream(
        kick(1, 3, 1, 0, 0, (10, 0), 1.0),          # pass 1: a teammate (5) touches next
        ev(3, "touch", 0, 3),                       # the passer itself: ignored
        ev(8, "touch", 0, 5),
        kick(9, 5, 1, 10, 0, (20, 0), 1.0),         # pass 2: an opponent (14) touches next
        ev(15, "touch", 1, 14),
        kick(16, 14, 1, 0, 0, (0, 34), 1.0),        # pass 3: out of bounds (a kick-in)
        ev(30, "restart", 0, -1, mode=3),
        kick(40, 7, 1, 0, 0, (5, 5), 0.5),          # pass 4: the passer decides again before anyone touches
        kick(41, 7, 2, 0, 0, (5, 5), 0.7),          # ... its own second kick is the same sequence
        kick(50, 7, 1, 0, 0, (9, 9), 0.5),          # pass 5: teammate 8 next
        ev(55, "touch", 0, 8),
        kick(60, 8, 1, 0, 0, (9, 9), 0.5, dribble=True),   # a dribble: no pass
    )
    g = stats.game_counts(e, None, HL)
    assert g.passes == [4, 1] and g.passes_completed == [2, 0] and g.dribbles == [1, 0]
    assert g.possession_changes == 2               # touches by 3, 5 (team 0), 14 (team 1), 8 (team 0)
    res = stats.summarize([g])
    assert res["pass_completion"] == 0.4
    assert res["restarts_per_game"]["kick_in"] == 1


def test_possession_changes_count_touches_by_the_other_team():
    e = stream(ev(1, "touch", 0, 1), ev(2, "touch", 0, 2), ev(3, "touch", 1, 12), ev(4, "touch", 0, 3),
               ev(5, "touch", 0, 3))
    assert stats.game_counts(e, None, HL).possession_changes == 2


def test_restarts_drop_balls_and_contacts():
    e = stream(
        ev(1, "restart", 0, mode=2), ev(2, "restart", 1, mode=5), ev(3, "restart", 1, mode=4),
        ev(4, "drop_ball", mode=5),
        # contacts: ball speed before, after, player speed, turn
        ev(5, "contact", 0, 1, a=1.0, b=0.1, speed=0.2, info=170),    # stopped
        ev(6, "contact", 0, 1, a=1.0, b=0.9, speed=0.2, info=45),     # deflected
        ev(7, "contact", 0, 1, a=1.0, b=0.9, speed=0.2, info=5),      # neither
        ev(8, "contact", 1, 13, a=0.0, b=1.2, speed=1.0, info=0),     # a launch by a running player
    )
    res = stats.summarize([stats.game_counts(e, None, HL)])
    assert res["restarts_per_game"] == {"kick_off": 1, "kick_in": 0, "corner_kick": 1, "goal_kick": 1,
                                        "free_kick": 0, "drop_ball": 1}
    assert res["contacts_per_game"] == 4 and res["contact_stops_per_game"] == 1
    assert res["contact_deflections_per_game"] == 1 and res["contact_stop_share"] == 0.333
    assert res["launches_per_game"] == 1 and res["launch_speed_p50"] == pytest.approx(1.2)


def test_counters_give_speed_percentiles_and_the_nearest_players_dashes():
    hist = np.zeros(_core.SPEED_BINS, np.int64)
    hist[10] = 50        # 50 player-cycles at 0.10..0.11 m/cycle
    hist[95] = 50        # 50 at 0.95..0.96
    counters = {"cycles_by_mode": {"play_on": 90, "kick_in": 10}, "player_speed": hist, "nearest_cycles": 90,
                "nearest_dash": 45, "nearest_reduced_dash": 9, "catch_commands": 3}
    res = stats.summarize([stats.game_counts(stream(), counters, HL)])
    assert res["player_speed_p50"] == pytest.approx(0.105) and res["player_speed_p90"] == pytest.approx(0.955)
    assert res["nearest_dash_share"] == 0.5 and res["nearest_reduced_dash_share"] == 0.1
    assert res["play_on_share"] == 0.9 and res["catch_commands_per_game"] == 3


def test_the_core_reports_kicks_with_aim_sequence_and_speed():
    m = Match(Team("forward"), Team("switching"), seed=3, params={"half_cycles": 600})
    m.play()
    e = m.events()
    kicks = e[e["kind"] == EV["kick"]]
    assert len(kicks) > 20
    seq = kicks["info"] & _core.KICK_SEQ_MASK
    # a kick adds up to 1.6 m/cycle to the ball's speed
    assert seq.min() >= 1 and np.all(kicks["speed"] > 0) and np.all(kicks["speed"] < 2 * 1.6)
    shots = kicks[(kicks["info"] & _core.KICK_SHOT) != 0]
    assert len(shots) and np.all(np.abs(np.abs(shots["a"]) - HL) < 1e-3)   # aimed at a goal line
    c = m.counters()
    # Every simulated cycle is counted; the clock stands for 49 of the 51 cycles of each goal's pause.
    assert sum(c["cycles_by_mode"].values()) == 1200 + 49 * sum(m.score) and c["player_speed"].sum() > 0
    assert 0 < c["nearest_dash"] <= c["nearest_cycles"] and c["nearest_reduced_dash"] <= c["nearest_dash"]


def test_bench_stats_prints_a_table_and_json(tmp_path):
    out = subprocess.run([sys.executable, str(ROOT / "tools" / "bench.py"), "stats", "--home", "forward", "--away",
                          "switching", "--games", "1", "--param", "half_cycles=300"],
                         capture_output=True, text=True, check=True).stdout
    res = json.loads(out.strip().splitlines()[-1])
    for key in ("goals_per_game", "shots_per_game", "conversion_lt15", "conversion_0_5", "conversion_30_plus",
                "shot_speed_p50", "shot_speed_p90", "catches_per_game", "passes_per_game", "pass_completion",
                "restarts_per_game", "possession_changes_per_game", "player_speed_p50", "player_speed_p90",
                "nearest_reduced_dash_share"):
        assert key in res
    assert res["games"] == 1 and res["cycles_per_game"] == 600 + 49 * sum(res["score"])
    table = out.splitlines()[1:-1]
    assert table[0].split() == ["figure", "all", "home", "away"]
    assert [r for r in table if r.split()[0] == "shots_per_game"][0].split()[1] == f"{res['shots_per_game']:.3f}"


def test_bench_stats_plays_a_tpot_team_from_its_yaml_and_refuses_a_bad_team():
    args = [sys.executable, str(ROOT / "tools" / "bench.py"), "stats", "--away", "random", "--games", "1",
            "--param", "half_cycles=200"]
    r = subprocess.run(args + ["--home", str(ROOT / "tournaments" / "teams" / "tpot-heur.yaml")],
                       capture_output=True, text=True, check=True)
    assert json.loads(r.stdout.strip().splitlines()[-1])["passes_per_game"] > 0
    r = subprocess.run(args + ["--home", "forwrd"], capture_output=True, text=True)
    assert r.returncode == 2 and "forwrd" in r.stderr and "Traceback" not in r.stderr


def test_measure_plays_a_frozen_table_greedily(tmp_path):
    from tpot.league.fields import to_plain
    from tpot.teams import TPOTSpec
    spec = TPOTSpec("learned", feature="heur", empty="estimate")
    rt = spec.runtime(0)
    rt.learner.save(tmp_path / "t.json", {"spec": to_plain(spec.to_dict())})
    frozen = stats.team_spec(str(tmp_path / "t.json"))
    res = stats.measure(frozen, stats.team_spec("random"), games=1, params={"half_cycles": 200})
    assert res["games"] == 1 and res["home"]["passes_per_game"] + res["home"]["shots_per_game"] > 0
