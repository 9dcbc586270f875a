"""Leagues on the real rcssserver (``server: rcssserver``): a short league of a learning TPOT-RL team (e =
dt, with the pass model) against the switching team, its table then played frozen; every game's score is
the score in the server's own log, which the league keeps (gzip) and tools/replay.py opens; a server that
never starts fails the run in one line, and --resume plays the game again."""

import json
import subprocess
import sys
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


def test_a_server_that_never_starts_fails_the_run_in_one_line_and_resume_plays_it(tmp_path):
    league = league_file(tmp_path, f"""
teams:
  forward: {TEAMS / 'forward.yaml'}
  switching: {TEAMS / 'switching.yaml'}
phases:
  evaluation: {{games: 2}}
pairings:
  pairs: [[forward, switching]]
""")
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "tpot.league.cli", str(league), "--out", str(out), "--no-progress"]
    env = {"PATH": "/usr/bin:/bin", "RCSSSERVER": "/bin/false"}
    r = subprocess.run(cmd, capture_output=True, text=True, env=env)
    assert r.returncode == 1
    assert r.stderr.strip() == ("tpot-tournament: run r000 failed: evaluation game 0 on rcssserver failed: "
                                "rcssserver did not start on a free port: no output")
    assert not (out / "results.jsonl").exists() or journal(out) == []
    r = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, env={"PATH": "/usr/bin:/bin"})
    assert r.returncode == 0, r.stderr
    assert [g["game"] for g in journal(out)] == [0, 1]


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
    assert r.stderr.strip() == f"tpot-tournament: run r000 failed: evaluation game 0 on rcssserver failed: {why}"
    assert processes_with("sleep 60") == []
