"""Replays: the compact file round trip, the rcg log (written and parsed back, frame conversions by
hand), the GIF, and the HTML page opened in a real headless Chromium whose screenshot shows the pitch
and both teams."""

import gzip
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from tpot import _core
from tpot.match import Match, Team
from tpot.replay import Replay, ReplayError, read_rcg, read_rcl, team0_attack_sign, write_rcg, write_rcl
from tpot.replay_view import DEFAULT_COLORS, PITCH_COLORS, write_gif, write_html

from browser import dump_dom, needs_chromium, screenshot

ROOT = Path(__file__).resolve().parents[1]
HALF = 200   # cycles per half: a 401-frame game


@pytest.fixture(scope="module")
def rep():
    m = Match(Team("random", name="Randoms"), Team("switching", name="Switchers"), seed=3, record=True,
              params={"half_cycles": HALF})
    m.play()
    return Replay.from_match(m, seed=3, notes={"run": 0, "phase": "training", "game": 7})


def test_recording_covers_the_game(rep):
    f = rep.frames
    assert len(f) == 2 * HALF + 1 and list(f["cycle"][:3]) == [0, 1, 2] and int(f["cycle"][-1]) == 2 * HALF
    assert _core.MODE_NAMES[f["play_mode"][0]] == "kick_off" and f["mode_team"][0] == 0
    assert _core.MODE_NAMES[f["play_mode"][HALF]] == "kick_off" and f["mode_team"][HALF] == 1   # 2nd half
    assert _core.MODE_NAMES[f["play_mode"][-1]] == "time_over"
    assert rep.teams == ("Randoms", "Switchers") and rep.params["half_cycles"] == HALF
    # Team 0 attacks +x, then -x after half time: its goalie (index 0) stands at -50 m, then at +50 m.
    assert list(team0_attack_sign(np.array([0, HALF - 1, HALF, 2 * HALF]), rep.params)) == [1, 1, -1, -1]
    assert f["pos"][0, 0, 0] == -5000 and f["pos"][HALF, 0, 0] == 5000


def test_save_load_is_exact_and_compact(rep, tmp_path):
    path = rep.save(tmp_path / "g.replay.npz")
    back = Replay.load(path)
    assert back.frames.dtype == _core.FRAME_DTYPE
    for name in ("cycle", "play_mode", "mode_team", "score", "ball", "pos", "body", "neck", "stamina", "flags"):
        assert np.array_equal(back.frames[name], rep.frames[name]), name
    assert back.meta == rep.meta and back.meta["notes"] == {"run": 0, "phase": "training", "game": 7}
    assert path.stat().st_size < rep.frames.nbytes / 3          # 240 bytes a frame in the core


def test_load_refuses_what_is_not_a_replay(tmp_path):
    with pytest.raises(ReplayError, match="no such replay file"):
        Replay.load(tmp_path / "missing.npz")
    (tmp_path / "text.npz").write_text("hello")
    with pytest.raises(ReplayError, match="not a replay file"):
        Replay.load(tmp_path / "text.npz")
    np.savez(tmp_path / "other.npz", x=np.zeros(3))
    with pytest.raises(ReplayError, match="no header"):
        Replay.load(tmp_path / "other.npz")


def test_rcg_parses_back_in_rcssservers_frame(rep, tmp_path):
    path = write_rcg(rep, tmp_path / "g.rcg")
    lines = path.read_text().splitlines()
    assert lines[0] == "ULG5" and lines[1].startswith("(server_param ") and lines[3].startswith("(player_type ")
    log = read_rcg(path)
    f = rep.frames
    assert log.version == 5 and np.array_equal(log.times, f["cycle"])
    assert log.server_param["goal_width"] == pytest.approx(rep.params["goal_width"], abs=1e-3)
    assert log.server_param["half_time"] == pytest.approx(HALF * 0.1)          # seconds, as rcssserver says
    pos = f["pos"].astype(float) / 100
    ball = f["ball"].astype(float) / 100
    # First half: y down and angles clockwise; second half turned by 180 degrees too (team 0 stays left).
    assert np.allclose(log.players[:HALF, :, 0], pos[:HALF, :, 0]) and np.allclose(log.players[:HALF, :, 1],
                                                                                   -pos[:HALF, :, 1])
    assert np.allclose(log.players[HALF:, :, 0], -pos[HALF:, :, 0]) and np.allclose(log.players[HALF:, :, 1],
                                                                                    pos[HALF:, :, 1])
    assert np.allclose(log.ball[:HALF], ball[:HALF] * [1, -1]) and np.allclose(log.ball[HALF:], ball[HALF:] * [-1, 1])
    assert log.players[0, 0, 0] == -50 and log.players[HALF, 0, 0] == -50     # team 0's goalie: always left
    body = f["body"].astype(float)
    assert np.allclose(np.cos(np.radians(log.body[:HALF])), np.cos(np.radians(-body[:HALF])), atol=1e-6)
    assert np.allclose(np.sin(np.radians(log.body[HALF:])), np.sin(np.radians(-(body[HALF:] + 180))), atol=1e-6)
    assert np.array_equal(log.stamina, f["stamina"])
    assert list(log.state[0]) == [0x3] + [0x1] * 10 + [0x3] + [0x1] * 10      # goalies 0x2, everyone standing
    modes = dict(log.playmodes)
    assert modes[0] == "kick_off_l" and modes[HALF] == "kick_off_r" and log.playmodes[-1] == (2 * HALF, "time_over")
    assert all(m in ("play_on", "time_over", "before_kick_off") or m[-2:] in ("_l", "_r") for _, m in log.playmodes)
    assert log.teams[0] == (0, "Randoms", "Switchers", 0, 0)
    assert log.teams[-1][3:] == rep.final_score
    # rcss-1998 has no speed limit (0 in the core); the header says what the 4.x server said: 32.
    assert rep.params["player_speed_max"] == 0 and rep.params["ball_speed_max"] == 0
    assert log.server_param["player_speed_max"] == 32 and log.server_param["ball_speed_max"] == 32
    assert log.player_types[0]["player_speed_max"] == 32


def test_rcg_reader_reports_the_broken_line(rep, tmp_path):
    path = write_rcg(rep, tmp_path / "g.rcg")
    lines = path.read_text().splitlines()
    show = next(i for i, line in enumerate(lines) if line.startswith("(show"))
    lines[show] = lines[show].rsplit(" ((r 11)", 1)[0] + ")"        # one player short
    bad = tmp_path / "bad.rcg"
    bad.write_text("\n".join(lines) + "\n")
    with pytest.raises(ReplayError, match=rf"bad.rcg:{show + 1}: a show line needs the ball and 22 players"):
        read_rcg(bad)
    (tmp_path / "v3.rcg").write_bytes(b"ULG3\x00")
    with pytest.raises(ReplayError, match="not an rcg text log"):
        read_rcg(tmp_path / "v3.rcg")


def test_gif_has_the_frames_asked_for(rep, tmp_path):
    path = write_gif(rep, tmp_path / "g.gif", start=100, end=160, every=5, fps=5, width_px=360)
    with Image.open(path) as im:
        assert im.format == "GIF" and im.n_frames == 12 and im.width == 360
        assert im.info["duration"] == 200 and im.info["loop"] == 0
    with pytest.raises(ValueError, match="no frames in cycles"):
        write_gif(rep, tmp_path / "none.gif", start=5000)


def _near(rgb: np.ndarray, color: str, tol: int) -> np.ndarray:
    target = np.array([int(color[k:k + 2], 16) for k in (1, 3, 5)])
    return (np.abs(rgb.astype(int) - target) <= tol).all(axis=-1)


def test_html_is_one_self_contained_file(rep, tmp_path):
    text = write_html(rep, tmp_path / "g.html").read_text()
    assert "<canvas" in text and "Randoms" in text and "Switchers" in text
    for ref in ("http://", "https://", "src=", "<link", "@import"):
        assert ref not in text, ref


@needs_chromium
def test_html_replay_in_headless_chromium_shows_pitch_and_players(rep, tmp_path):
    page = write_html(rep, tmp_path / "g.html")
    shot = screenshot(page.as_uri() + "#frame=150&pause", tmp_path / "shot.png", tmp_path / "profile")
    rgb = np.asarray(Image.open(shot).convert("RGB"))
    assert rgb.shape == (700, 1000, 3)
    grass = _near(rgb, PITCH_COLORS[0], 10) | _near(rgb, PITCH_COLORS[1], 10)
    assert grass.mean() > 0.5                                       # the pitch fills most of the window
    rows, cols = np.nonzero(grass)
    pitch = rgb[rows.min():rows.max() + 1, cols.min():cols.max() + 1]
    assert pitch.shape[1] > 800                                     # the canvas was laid out to the window
    home, away = (_near(pitch, c, 40).sum() for c in DEFAULT_COLORS)
    # Eleven discs of each colour on the canvas (r = 1 m at ~7.6 px/m: ~150 px each, less outline and number).
    assert home > 11 * 60 and away > 11 * 60, (home, away)
    white = _near(pitch, "#f4f4f4", 12).sum()
    assert white > 2000                                             # the lines


def _dom(page, fragment, tmp_path):
    return dump_dom(page.as_uri() + "#" + fragment, tmp_path / "profile")


@needs_chromium
def test_html_replay_controls_and_playback_speed_in_chromium(rep, tmp_path):
    page = write_html(rep, tmp_path / "g.html")
    paused = _dom(page, "frame=150&pause", tmp_path)
    assert '<span id="frame">cycle 150 / 400</span>' in paused and ">play</button>" in paused
    assert re.search(r'<input id="seek" type="range" min="0" value="0" step="1" title="seek" max="400">', paused)
    assert all(f'<option value="{v}"' in paused for v in ("0.25", "1", "4", "16"))
    # 3 s of virtual time at 4x real time (100 ms cycles): 120 cycles on.
    playing = _dom(page, "frame=100&speed=4", tmp_path)
    cycle = int(re.search(r'<span id="frame">cycle (\d+) / 400</span>', playing).group(1))
    assert 100 + 114 <= cycle <= 100 + 126 and ">pause</button>" in playing
    assert re.search(r'<span id="score">\d+ - \d+</span>', playing)


def _tool(*args, cwd):
    return subprocess.run([sys.executable, str(ROOT / "tools" / "replay.py"), *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=120)


def test_replay_tool_end_to_end(tmp_path):
    assert _tool("--help", cwd=tmp_path).returncode == 0
    r = _tool("record", "--home", "forward", "--away", "random", "--seed", "2", "--param", "half_cycles=100",
              "-o", "g.replay.npz", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("g.replay.npz: forward ") and "200 cycles" in r.stdout
    for cmd, out in (("html", "g.html"), ("rcg", "g.rcg"), ("gif", "g.gif")):
        r = _tool(cmd, "g.replay.npz", *(["--every", "20"] if cmd == "gif" else []), cwd=tmp_path)
        assert r.returncode == 0 and r.stdout.strip() == out, r.stderr
    assert len(read_rcg(tmp_path / "g.rcg").times) == 201
    r = _tool("info", "missing.replay.npz", cwd=tmp_path)
    assert r.returncode == 2 and "missing.replay.npz: no such replay file" in r.stderr


# ---- the command log (.rcl) ------------------------------------------------------------------------

def short_commands_game():
    """Three cycles of two teams of kind commands, a few of their players giving a command."""
    m = Match(Team("commands", name="Home"), Team("commands", name="Away"), seed=1, record=True)
    c = Match.commands(3)
    c["kind"][0, 0], c["a"][0, 0] = _core.CMD_DASH, 100
    c["kind"][0, 11], c["a"][0, 11], c["neck"][0, 11] = _core.CMD_TURN, -45.5, 30
    c["kind"][1, 9], c["a"][1, 9], c["b"][1, 9] = _core.CMD_KICK, 50, 10.25      # the kick-off taken
    c["kind"][1, 11], c["b"][1, 11] = _core.CMD_CATCH, -20
    c["kind"][2, 3], c["a"][2, 3] = _core.CMD_DASH, -27.123456789                 # %.6g, as the bridge sends it
    m.step(c)
    return m, c


def test_the_rcl_of_a_short_game_line_for_line(tmp_path):
    m, given = short_commands_game()
    commands = m.recorded_commands()
    assert commands.shape == (3, 22) and len(m.recording()) == 4      # a row per frame but the last
    assert (commands == given).all()
    said = {(0, 0): "(dash 100)", (0, 11): "(turn -45.5)(turn_neck 30)", (1, 9): "(kick 50 10.25)",
            (1, 11): "(catch -20)", (2, 3): "(dash -27.1235)"}
    expected = []
    for t in range(3):
        expected += {0: ["0,0\t(referee kick_off_l)"], 2: ["2,0\t(referee play_on)"]}.get(t, [])
        for i in range(22):
            name = f"{('Home', 'Away')[i // 11]}_{i % 11 + 1}"
            expected.append(f"{t},0\tRecv {name}: {said.get((t, i), '')}(done)")
    rep = Replay.from_match(m, seed=1)
    path = write_rcl(rep, commands, tmp_path / "g.rcl")
    assert path.read_text().splitlines() == expected
    gz = write_rcl(rep, commands, tmp_path / "g.rcl.gz")
    assert gzip.decompress(gz.read_bytes()) == path.read_bytes()
    got = [(c.time, c.team, c.unum, c.mode, c.name, c.args) for c in read_rcl(gz) if c.name != "done"]
    assert sum(c.name == "done" for c in read_rcl(gz)) == 3 * 22          # every answer ends in one
    assert got == [(0, "Home", 1, "kick_off_l", "dash", (100.0,)), (0, "Away", 1, "kick_off_l", "turn", (-45.5,)),
                   (0, "Away", 1, "kick_off_l", "turn_neck", (30.0,)),
                   (1, "Home", 10, "kick_off_l", "kick", (50.0, 10.25)), (1, "Away", 1, "kick_off_l", "catch", (-20.0,)),
                   (2, "Home", 4, "play_on", "dash", (-27.1235,))]
    with pytest.raises(ReplayError, match=r"^commands: must be \[frames - 1\]\[22\]"):
        write_rcl(rep, commands[:1], tmp_path / "x.rcl")


def test_no_commands_are_kept_without_record():
    m = Match(Team("forward"), Team("switching"), seed=1, params={"half_cycles": 20})
    m.play()
    assert m.recorded_commands().shape == (0, 22)


def test_the_stoppage_after_a_goal_and_the_referees_words(tmp_path):
    """A goal's pause (the clock stands): T,S counts the frames at one cycle, and the referee says goal_l_N."""
    frames = np.zeros(4, _core.FRAME_DTYPE)
    frames["cycle"] = [5, 6, 6, 7]
    frames["play_mode"] = [_core.MODE[m] for m in ("play_on", "goal", "goal", "kick_off")]
    frames["mode_team"] = [-1, 0, 0, 1]
    frames["score"][1:] = (1, 0)
    rep = Replay.from_frames(frames, names=("a", "b"))
    lines = write_rcl(rep, np.zeros((3, 22), _core.COMMAND_DTYPE), tmp_path / "g.rcl").read_text().splitlines()
    assert [ln for ln in lines if "referee" in ln] == ["5,0\t(referee play_on)", "6,0\t(referee goal_l_1)"]
    assert [ln.split("\t")[0] for ln in lines if ln.endswith("a_1: (done)")] == ["5,0", "6,0", "6,1"]


def test_read_rcl_keeps_the_commands_and_their_play_modes(tmp_path):
    path = tmp_path / "x.rcl"
    path.write_text("0,0\tRecv a_1: (init a (version 15) (goalie))\n"
                    "0,1\tRecv a_1: (synch_see)\n"
                    "0,15\t(referee kick_off_l)\n"
                    "0,15\tRecv a_1: (kick 100 -3.5)(turn_neck -10)(done)\n"
                    "0,15\tRecv b_11: (done)\n"
                    "0,15\t(referee play_on)\n"
                    "1,0\tRecv b_11: (change_view wide high)(dash 80.5)(done)\n"
                    "1,0\tSend a_1: (see 1 ...)\n")
    got = [(c.time, c.stoppage, c.team, c.unum, c.mode, c.name, c.args) for c in read_rcl(path)]
    assert got == [(0, 0, "a", 1, "before_kick_off", "init", ()), (0, 1, "a", 1, "before_kick_off", "synch_see", ()),
                   (0, 15, "a", 1, "kick_off_l", "kick", (100.0, -3.5)),
                   (0, 15, "a", 1, "kick_off_l", "turn_neck", (-10.0,)), (0, 15, "a", 1, "kick_off_l", "done", ()),
                   (0, 15, "b", 11, "kick_off_l", "done", ()),
                   (1, 0, "b", 11, "play_on", "change_view", ()), (1, 0, "b", 11, "play_on", "dash", (80.5,)),
                   (1, 0, "b", 11, "play_on", "done", ())]
    with pytest.raises(ReplayError, match="no such rcl file"):
        read_rcl(tmp_path / "none.rcl")
