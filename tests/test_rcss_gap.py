"""The sim-to-server gap's figures (tools/rcss_gap.py), computed the same way on both servers from each
game's logs: the command-log figures of a real rcssserver game recorded under tests/data (a 200-cycle game
of forward against switching), of a hand-written log, and of a core game, whose .rcl must say what its
players gave (Match.recorded_commands) in the play modes of its frames."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from tpot import _core
from tpot.game import play_game
from tpot.replay import Replay, write_rcg, write_rcl
from tpot.stats import team_spec

ROOT = Path(__file__).resolve().parents[1]
TRANSCRIPT = Path(__file__).parent / "data" / "rcss" / "forward-vs-switching-200.rcl.gz"


@pytest.fixture(scope="module")
def gap():
    spec = importlib.util.spec_from_file_location("rcss_gap_test", ROOT / "tools" / "rcss_gap.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_figures_of_a_real_servers_command_log(gap):
    # Counted by hand from the file (zcat | awk, the referee's last word before each Recv line): 22 players
    # sent 55 kicks (power 3627.1456 in all), 1873 dashes (73581.05) and 831 turns in play_on, in 4184
    # answers, 1425 of them without a kick, dash, turn or catch.
    f = gap.rcl_figures(TRANSCRIPT)
    assert f["kicks"] == 55 / 22 and f["dashes"] == 1873 / 22 and f["turns"] == 831 / 22
    assert f["no_body_command"] == 1425 / 4184
    assert f["kick_power"] == pytest.approx(65.9481026, abs=1e-7)
    assert f["dash_power"] == pytest.approx(39.2851312333, abs=1e-9)


def test_the_figures_of_a_hand_written_log(gap, tmp_path):
    path = tmp_path / "g.rcl"
    path.write_text("0,0\tRecv a_1: (init a (version 15) (goalie))\n"
                    "0,3\t(referee kick_off_l)\n"
                    "0,3\tRecv a_1: (kick 100 0)(done)\n"          # a kick-off: not in play_on
                    "0,3\t(referee play_on)\n"
                    "0,3\tRecv b_2: (dash 60)(done)\n"             # after the referee's word, in the same cycle
                    "1,0\tRecv a_1: (kick 20 30)(turn_neck 5)(done)\n"
                    "1,0\tRecv b_2: (turn 10)(done)\n"
                    "1,0\tRecv a_2: (turn_neck 30)(done)\n"        # an answer without a body command
                    "2,0\tRecv a_1: (kick 40 0)(done)\n"
                    "2,0\t(referee kick_in_r)\n"
                    "2,0\tRecv b_2: (dash 100)(done)\n")           # in kick_in_r
    assert gap.rcl_figures(path) == {"kicks": 2 / 3, "dashes": 1 / 3, "turns": 1 / 3, "kick_power": 30.0,
                                     "dash_power": 60.0, "no_body_command": 1 / 5}


def test_a_core_games_command_log_says_what_its_players_gave(gap, tmp_path):
    runtimes = [team_spec("forward").runtime(1), team_spec("switching").runtime(2)]
    r = play_game(runtimes, seed=4, record=True, commands=True, params={"half_cycles": 300})
    rep = Replay.from_frames(r.recording, seed=4, names=("forward", "switching"), overrides={"half_cycles": 300})
    path = write_rcg(rep, tmp_path / "g.rcg")
    write_rcl(rep, r.commands, tmp_path / "g.rcl.gz")
    f = gap.game_figures(path)
    on = r.recording["play_mode"][:-1] == _core.MODE["play_on"]          # row k: the mode of frame k
    kinds = r.commands["kind"][on]
    for name, kind in (("kicks", _core.CMD_KICK), ("dashes", _core.CMD_DASH), ("turns", _core.CMD_TURN)):
        assert f[name] == (kinds == kind).sum() / 22
    body = np.isin(kinds, (_core.CMD_KICK, _core.CMD_DASH, _core.CMD_TURN, _core.CMD_CATCH))
    assert f["no_body_command"] == (~body).sum() / body.size
    kicks = r.commands[on][kinds == _core.CMD_KICK]
    assert f["kicks"] > 1 and f["kick_power"] == pytest.approx(float(np.mean(kicks["a"].astype(np.float64))), rel=1e-5)
    assert (f["goals_home"], f["goals_away"]) == r.score
