"""Leagues on the real rcssserver (``server: rcssserver``): a short league of a learning TPOT-RL team (e =
dt, with the pass model) against the switching team, its table then played frozen; every game's score is
the score in the server's own log, which the league keeps (gzip) and tools/replay.py opens; a server that
never starts, or is killed mid-game, and an external team that crashes or never connects: the game is a
failed line of the journal, its run stops there, the other runs play on, the league exits 1 in one line,
and --resume plays the game again."""

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tpot.league.cli import main
from tpot.league.config import load_league
from tpot.rcss import rcg_score, rcssserver_path
from tpot.replay import Replay

ROOT = Path(__file__).resolve().parents[1]
TEAMS = ROOT / "tournaments" / "teams"

pytestmark = pytest.mark.skipif(rcssserver_path() is None, reason="needs rcssserver (bash tools/bootstrap.sh rcssserver)")


def league_file(tmp_path, body: str, name="rcss-league") -> Path:
    path = tmp_path / f"{name}.yaml"
    path.write_text(f"name: {name}\nseed: 5\npreset: rcss-1998\nserver: rcssserver\ngame_cycles: 400\n" + body)
    return path


def journal(out: Path) -> list[dict]:
    return [json.loads(line) for line in (out / "results.jsonl").read_text().splitlines()]


def test_a_learning_league_then_its_table_frozen_on_rcssserver(tmp_path, capsys):
    learn = league_file(tmp_path, f"""
teams:
  tpot-dt: {{include: {TEAMS / 'tpot-dt-w1.yaml'}}}
  switching: {TEAMS / 'switching.yaml'}
phases:
  training: {{games: 2}}
  evaluation: {{games: 1}}
pairings:
  pairs: [[tpot-dt, switching]]
""")
    out = tmp_path / "out"
    assert main([str(learn), "--out", str(out), "--no-progress"]) == 0
    games = journal(out)
    assert [(g["phase"], g["game"]) for g in games] == [("training", 0), ("training", 1), ("evaluation", 0)]
    for g in games:
        assert g["server"] == "rcssserver" and g["cycles"] == 400 and 0 < g["wall_s"] < 60
        names, score, last = rcg_score(out / g["rcg"])
        assert names == ("tpot-dt", "switching") and last == 400
        assert (g["home_goals"], g["away_goals"]) == score          # the league's score is the log's
        assert (out / g["rcg"].replace(".rcg.gz", ".rcl.gz")).is_file()
        assert Replay.from_rcg(out / g["rcg"]).final_score == score
    training = [g["stats"]["home"] for g in games if g["phase"] == "training"]
    assert all(s["decisions"] > 10 and s["reinforcements"] > 0 for s in training)   # learning from its own eyes
    assert games[-1]["stats"]["home"]["reinforcements"] == 0 and games[-1]["stats"]["home"]["decisions"] > 0
    assert (out / "report.html").is_file()
    table = out / "tables" / "r000-tpot-dt-vs-switching" / "tpot-dt.training.json"
    frozen = league_file(tmp_path, f"""
teams:
  champion: {{kind: frozen, table: {table}}}
  switching: {TEAMS / 'switching.yaml'}
phases:
  evaluation: {{games: 1}}
pairings:
  pairs: [[champion, switching]]
""", name="rcss-frozen")
    out2 = tmp_path / "out2"
    assert main([str(frozen), "--out", str(out2), "--no-progress"]) == 0
    (g,) = journal(out2)
    assert g["stats"]["home"]["decisions"] > 0 and g["stats"]["home"]["reinforcements"] == 0
    assert (g["home_goals"], g["away_goals"]) == rcg_score(out2 / g["rcg"])[1]


def test_server_rcssserver_by_set_and_a_typo(tmp_path):
    core = ROOT / "tournaments" / "quickstart.yaml"
    assert load_league(core).server == "core"
    assert load_league(core, ["server=rcssserver"]).server == "rcssserver"
    assert load_league(core).config_sha256() != load_league(core, ["server=rcssserver"]).config_sha256()
    assert "server" not in load_league(core).resolved()        # a core league's fingerprint is unchanged
    from tpot.league.yamlio import ConfigError
    with pytest.raises(ConfigError, match=r"^--set:1: server: must be one of core, rcssserver, got "
                                          r"'rcsserver' \(did you mean 'rcssserver'\?\)$"):
        load_league(core, ["server=rcsserver"])


# Two evaluation games of the forward team against the switching team, one run.
FORWARD_VS_SWITCHING_TWICE = f"""
teams:
  forward: {TEAMS / 'forward.yaml'}
  switching: {TEAMS / 'switching.yaml'}
phases:
  evaluation: {{games: 2}}
pairings:
  pairs: [[forward, switching]]
"""


def test_a_server_that_never_starts_is_a_failed_line_and_resume_plays_it(tmp_path):
    league = league_file(tmp_path, FORWARD_VS_SWITCHING_TWICE)
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "tpot.league.cli", str(league), "--out", str(out), "--no-progress"]
    env = {"PATH": "/usr/bin:/bin", "RCSSSERVER": "/bin/false"}     # a server that exits at once, every time
    r = subprocess.run(cmd, capture_output=True, text=True, env=env)
    assert r.returncode == 1
    assert r.stderr.strip() == (
        f"tpot-tournament: 1 game failed (r000 evaluation game 0: rcssserver did not start on a free port: no "
        f"output) and its run stopped there; 0 of 2 games are recorded in {out}/results.jsonl; finish the league "
        f"with: tpot-tournament {league} --no-progress --out {out} --resume")
    assert journal(out) == [{"run": 0, "pairing": 0, "repeat": 0, "phase": "evaluation", "game": 0, "home": "forward",
                             "away": "switching", "server": "rcssserver",
                             "failed": "rcssserver did not start on a free port: no output"}]
    assert json.loads((out / "manifest.json").read_text())["status"] == "failed"
    assert 'id="failed"' in (out / "report.html").read_text()
    r = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, env={"PATH": "/usr/bin:/bin"})
    assert r.returncode == 0, r.stderr
    assert r.stderr.strip() == (f"resume: 1 failed game removed from {out}/results.jsonl: it is played again, with "
                                f"the rest of its run")
    assert [(g["game"], "failed" in g) for g in journal(out)] == [(0, False), (1, False)]
    assert 'id="failed"' not in (out / "report.html").read_text()


def external_league(tmp_path, command: str, extra: str = "") -> Path:
    return league_file(tmp_path, f"""
teams:
  theirs: {{kind: external, command: "{command}"{extra}}}
  switching: {TEAMS / 'switching.yaml'}
phases:
  evaluation: {{games: 1}}
pairings:
  pairs: [[switching, theirs]]
""", name="rcss-external")


def processes_with(text: str) -> list[int]:
    found = []
    for proc in Path("/proc").iterdir():
        if proc.name.isdigit():
            try:
                if text.encode() in (proc / "cmdline").read_bytes():
                    found.append(int(proc.name))
            except OSError:
                pass
    return found


def test_an_external_team_plays_our_team_on_the_real_server(tmp_path):
    marker = f"ext{tmp_path.name[-6:]}"
    command = f"{sys.executable} -m tpot.rcss_team --host {{host}} --port {{port}} --team forward --name theirs " \
              f"--half-cycles 200 --timeout 7.{len(marker)} # {marker}"
    out = tmp_path / "out"
    assert main([str(external_league(tmp_path, command)), "--out", str(out), "--no-progress"]) == 0
    (g,) = journal(out)
    names, score, last = rcg_score(out / g["rcg"])
    assert names == ("switching", "theirs") and last == 400 and (g["home_goals"], g["away_goals"]) == score
    import gzip
    rcl = gzip.open(out / g["rcg"].replace(".rcg.gz", ".rcl.gz"), "rt").read()
    assert rcl.count("Recv theirs_") > 11 * 400 and rcl.count("Recv switching_") > 11 * 400
    assert processes_with(marker) == []                 # its start script is gone with the game


@pytest.mark.parametrize("command, extra, why", [
    ("exit 3 # {port}", "", "the external team theirs exited with status 3 before its 11 players connected (no output)"),
    ("sleep 60 # {port}", ", connect_timeout_s: 1.5",
     "the external team theirs did not connect its 11 players within 1.5 s (11 of 22 players in)"),
])
def test_an_external_team_that_crashes_or_never_connects(tmp_path, command, extra, why):
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "tpot.league.cli", str(external_league(tmp_path, command, extra)), "--out", str(out),
           "--no-progress"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 1
    assert r.stderr.strip() == (f"tpot-tournament: 1 game failed (r000 evaluation game 0: {why}) and its run stopped "
                                f"there; 0 of 1 games are recorded in {out}/results.jsonl; finish the league with: "
                                f"tpot-tournament {cmd[3]} --no-progress --out {out} --resume")
    assert [g["failed"] for g in journal(out)] == [why]
    assert processes_with("sleep 60") == []


def _ppid(pid: int) -> int:
    try:
        return int(Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[1])
    except (OSError, IndexError, ValueError):
        return 0


def servers(binary: Path, under: int | None = None) -> list[int]:
    """The pids of running rcssserver processes (this binary), those descended from `under` when given."""
    found = []
    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit():
            continue
        try:
            if Path(os.readlink(proc / "exe")) != binary:
                continue
        except OSError:
            continue
        pid = int(proc.name)
        p = pid
        while under is not None and p > 1 and p != under:
            p = _ppid(p)
        if under is None or p == under:
            found.append(pid)
    return found


def servers_writing_into(binary: Path, folder: Path) -> list[int]:
    """The pids of running rcssserver processes (this binary) whose output goes to a file in `folder` (a
    league's server writes its own to OUT/rcg/NAME.server.log): a league's servers, told apart from those of
    any other suite running on this machine."""
    found = []
    for pid in servers(binary):
        try:
            if Path(os.readlink(f"/proc/{pid}/fd/1")).is_relative_to(folder):
                found.append(pid)
        except OSError:
            continue
    return found


def test_a_server_killed_mid_game_is_a_failed_line_the_other_runs_play_on_and_resume_finishes(tmp_path):
    """Two runs of two games; the server of r000's first game is killed (SIGKILL) mid-game: its line is a
    failed game's, r000 stops there, r001 plays both its games, the league exits 1 in one line, and nothing
    is left running. --resume removes the failed line, plays r000's two games and writes the report."""
    league = league_file(tmp_path, f"""
teams:
  forward: {TEAMS / 'forward.yaml'}
  random: {TEAMS / 'random.yaml'}
  switching: {TEAMS / 'switching.yaml'}
phases:
  evaluation: {{games: 2}}
pairings:
  pairs: [[forward, switching], [random, switching]]
""").read_text().replace("game_cycles: 400", "game_cycles: 1000")
    path = tmp_path / "kill.yaml"
    path.write_text(league)
    out = tmp_path / "out"
    binary = rcssserver_path().resolve()
    cmd = [sys.executable, "-m", "tpot.league.cli", str(path), "--out", str(out), "--no-progress", "--jobs", "1"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    log = out / "rcg" / "r000-forward-vs-switching-evaluation-0000.server.log"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and (not log.is_file() or log.read_text(errors="replace").count(" connected.") < 22):
        time.sleep(0.05)
    time.sleep(0.5)                                    # the game under way (1000 cycles take about 1.5 s)
    victims = servers(binary, proc.pid)
    assert len(victims) == 1, victims
    os.kill(victims[0], signal.SIGKILL)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 1, stderr
    games = journal(out)
    assert [(g["run"], g["game"], "failed" in g) for g in games] == [(0, 0, True), (1, 0, False), (1, 1, False)]
    why = r"(player \d+: the server is gone \(connection refused\)|no \(think\) from the server for 5\.0 s " \
          r"\(cycle \d+\): it hangs or is gone)"
    assert re.fullmatch(why, games[0]["failed"]), games[0]
    assert re.fullmatch(
        rf"tpot-tournament: 1 game failed \(r000 evaluation game 0: {why}\) and its run stopped there; 2 of 4 games "
        rf"are recorded in {re.escape(str(out))}/results\.jsonl; finish the league with: tpot-tournament "
        rf"{re.escape(str(path))} --no-progress --jobs 1 --out {re.escape(str(out))} --resume", stderr.strip()), stderr
    assert servers_writing_into(binary, out) == []      # no server of the league's is left running
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["status"] == "failed" and manifest["sessions"][-1]["games_failed"] == 1
    r = subprocess.run(cmd + ["--resume"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    games = journal(out)
    assert sorted((g["run"], g["game"]) for g in games) == [(0, 0), (0, 1), (1, 0), (1, 1)]
    assert not any("failed" in g for g in games)
    for g in games:
        assert (g["home_goals"], g["away_goals"]) == rcg_score(out / g["rcg"])[1] and g["cycles"] == 1000
    assert json.loads((out / "manifest.json").read_text())["status"] == "complete"
    page = (out / "report.html").read_text()
    assert 'data-partial="false"' in page and 'id="failed"' not in page


def test_a_game_journaled_after_its_runs_checkpoint_is_played_anew_on_resume(tmp_path):
    """A kill between a game's line and its run's checkpoint (here: the checkpoint put back by one game):
    rcssserver cannot play that game again as it was, so the resume removes its line and plays it anew,
    instead of refusing the folder because the game came out differently."""
    league = league_file(tmp_path, FORWARD_VS_SWITCHING_TWICE)
    out = tmp_path / "out"
    assert main([str(league), "--out", str(out), "--no-progress", "--no-report"]) == 0
    first = journal(out)
    ck_path = out / "checkpoints" / "r000.json"
    ck = json.loads(ck_path.read_text())
    ck.update(games_done=1, next={"phase": 0, "game": 1}, complete=False)
    ck_path.write_text(json.dumps(ck))
    r = subprocess.run([sys.executable, "-m", "tpot.league.cli", str(league), "--out", str(out), "--no-progress",
                        "--no-report", "--resume"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stderr.strip() == (f"resume: 1 game of {out}/results.jsonl after its run's checkpoint removed: "
                                f"rcssserver cannot play a game again as it was, so it is played anew")
    again = journal(out)
    assert [g["game"] for g in again] == [0, 1] and again[0] == first[0]
    assert (again[1]["home_goals"], again[1]["away_goals"]) == rcg_score(out / again[1]["rcg"])[1]
