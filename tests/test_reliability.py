"""The promises of docs/reliability.md: one writer per results folder, no orphans after kill -9, stale
temporaries removed on resume, every input checked before anything is written (exit 2, one exact
line), faults while writing (exit 1, one line naming the file, then --resume), and the caps."""

import contextlib
import importlib.util
import io
import json
import os
import re
import resource
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest

from tpot import passmodel
from tpot.league import load_results
from tpot.league.fields import to_plain
from tpot.league.lock import FolderLock
from tpot.league.results import RESULTS_FILE, ResultsError, load_failures, load_manifest
from tpot.replay import Replay, ReplayError
from tpot.teams import TPOTSpec

from cli import run_cli, snapshot

ROOT = Path(__file__).resolve().parents[1]
PROG = "tpot-tournament"

LEAGUE = """\
name: tiny
seed: 7
game_cycles: 200
teams:
  learner: {kind: tpot-rl, feature: none}
  random: {kind: random}
phases:
  training: {games: 3}
  evaluation: {games: 2}
pairings:
  pairs: [[learner, random]]
"""

FROZEN = """\
game_cycles: 200
teams:
  old: {kind: frozen, table: t.json}
  random: {kind: random}
phases:
  evaluation: {games: 1}
pairings:
  pairs: [[old, random]]
"""




def table_doc(**spec_fields) -> dict:
    spec = TPOTSpec(name="old", **spec_fields)
    doc = spec.runtime(0).learner.to_json()
    doc["meta"] = {"spec": to_plain(spec.to_dict())}
    return doc


@pytest.fixture
def here(tmp_path, monkeypatch):
    (tmp_path / "league.yaml").write_text(LEAGUE)
    monkeypatch.chdir(tmp_path)
    return tmp_path


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """A finished tiny league's folder (copy it before changing it)."""
    base = tmp_path_factory.mktemp("finished")
    (base / "league.yaml").write_text(LEAGUE)
    cwd = os.getcwd()
    os.chdir(base)
    try:
        assert run_cli("league.yaml", "--out", "done", "--no-progress")[0] == 0
    finally:
        os.chdir(cwd)
    return base / "done"


# ---- Ctrl-C at any moment ------------------------------------------------------------------------

INTERRUPTED = re.compile(rf"\n{PROG}: interrupted(; finish the league with: {PROG} league.yaml --no-progress "
                         rf"--jobs 2 --out o --resume)?\n")


@pytest.mark.parametrize("delay_s", [0.1, 0.2, 0.3, 0.45, 0.7, 1.0])
def test_ctrl_c_at_any_moment_ends_in_the_one_interrupt_line(here, delay_s):
    """Ctrl-C (SIGINT to the process group, as a terminal sends it) while Python loads the package, while the
    league is validated, as its workers start and while they play: exit 130 and one line, no traceback and
    no "Exception ignored" (the workers ignore it; the main process stops them)."""
    (here / "league.yaml").write_text(LEAGUE.replace("game_cycles: 200", "game_cycles: 3000")
                                      .replace("feature: none}", "feature: none, schedule: [[0, 1.0], [3, 0.1]]}")
                                      .replace("training: {games: 3}", "training: {games: 1000}")
                                      .replace("pairs: [[learner, random]]", "pairs: [[learner, random], [random, learner]]"))
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    proc = subprocess.Popen([sys.executable, "-c", "import sys; from tpot.entry import tournament; sys.exit(tournament())",
                             "league.yaml", "--no-progress", "--jobs", "2", "--out", "o"], cwd=here, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    time.sleep(delay_s)
    os.killpg(proc.pid, signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 130 and INTERRUPTED.fullmatch(err), err


# ---- one writer per folder -----------------------------------------------------------------------

HOLDER = re.compile(r"pid (\d+) on [^,]+, since \S+")


def test_a_second_writer_exits_2_naming_the_holder(here):
    (here / "r").mkdir()
    with FolderLock(here / "r"):
        for args in ([], ["--resume"]):
            rc, out, err = run_cli("league.yaml", "--out", "r", "--no-progress", *args)
            if args:       # nothing to resume yet: that is said first, without touching the lock
                assert (rc, err) == (2, f"{PROG}: r: nothing to resume (no manifest.json); leave out --resume to "
                                        f"start the league\n")
                continue
            assert (rc, out) == (2, "")
            m = re.fullmatch(rf"{PROG}: r: in use by another tpot-tournament \(([^)]*)\); wait for it to finish, "
                             rf"or choose another --out\n", err)
            assert m and HOLDER.fullmatch(m.group(1)) and HOLDER.fullmatch(m.group(1)).group(1) == str(os.getpid())
            assert socket.gethostname() in err
        assert sorted(p.name for p in (here / "r").iterdir()) == [".lock"]
    assert run_cli("league.yaml", "--out", "r", "--no-progress")[0] == 0       # free again
    with FolderLock(here / "r"):
        rc, out, err = run_cli("league.yaml", "--out", "r", "--no-progress", "--resume")
        assert rc == 2 and err.startswith(f"{PROG}: r: in use by another tpot-tournament (pid {os.getpid()} ")


def _children_of(pid: int) -> set[int]:
    """Every live descendant of pid (from /proc)."""
    parent = {}
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                stat = (d / "stat").read_text()
            except OSError:
                continue
            parent[int(d.name)] = int(stat.rsplit(")", 1)[1].split()[1])
    out, todo = set(), [pid]
    while todo:
        p = todo.pop()
        kids = [c for c, pp in parent.items() if pp == p]
        out.update(kids)
        todo.extend(kids)
    return out


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state not in ("Z", "X")


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads the process tree from /proc")
def test_kill_9_leaves_no_orphans_frees_the_lock_and_resume_cleans_up(here):
    text = LEAGUE.replace("game_cycles: 200", "game_cycles: 1000").replace("{games: 3}", "{games: 12}") \
                 .replace("pairs: [[learner, random]]", "pairs: [[learner, random], [random, learner]]")
    (here / "league.yaml").write_text(text)
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    proc = subprocess.Popen([sys.executable, "-m", "tpot.league.cli", "league.yaml", "--out", "k", "--no-progress",
                             "-j", "2"], cwd=here, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    journal = here / "k" / RESULTS_FILE
    deadline = time.monotonic() + 90
    while time.monotonic() < deadline and (not journal.exists() or journal.read_bytes().count(b"\n") < 2):
        time.sleep(0.01)
    children = _children_of(proc.pid)
    assert len(children) >= 2, "the workers were not running"
    for args in (["--resume"], []):       # a resume, or a fresh start on the same folder
        rc, out, err = run_cli("league.yaml", "--out", "k", "--no-progress", *args)
        assert rc == 2 and err.startswith(f"{PROG}: k: in use by another tpot-tournament (pid {proc.pid} ")
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    t0 = time.monotonic()
    while any(_alive(c) for c in children) and time.monotonic() - t0 < 10:
        time.sleep(0.01)
    gone_s = time.monotonic() - t0
    assert not any(_alive(c) for c in children), "a worker outlived its parent"
    assert gone_s < 2.0, f"the workers took {gone_s:.2f} s to go"
    print(f"workers gone {gone_s:.3f} s after kill -9 of the league")
    done = journal.read_bytes().count(b"\n")
    assert done < 28, "the league was not killed part way"
    # What a kill can leave half-made: temporary files beside tables, checkpoints and replays.
    for stale in ("checkpoints/r000.json.abc123.tmp", "tables/r000-learner-vs-random/learner.training.json.x.tmp",
                  "replays/r000-learner-vs-random/.training-g0000.replay.npz.99.tmp"):
        (here / "k" / stale).parent.mkdir(parents=True, exist_ok=True)
        (here / "k" / stale).write_bytes(b"half")
    rc, out, err = run_cli("league.yaml", "--out", "k", "--no-progress", "--resume")      # the lock is free
    assert rc == 0, err
    assert not list((here / "k").rglob("*.tmp"))
    assert len(load_results(here / "k")) == 28


def _start_time(pid: int) -> int | None:
    try:
        return int(Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[19])
    except OSError:
        return None


def _alive_as(pid: int, start: int) -> bool:
    """Whether the process pid that started at `start` (clock ticks) still runs: not one that got its pid."""
    return _alive(pid) and _start_time(pid) == start


def _marked(marker: bytes) -> dict[int, int]:
    """Every live process whose environment holds `marker`: pid -> start time."""
    out = {}
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                if marker in (d / "environ").read_bytes().split(b"\0") and _alive(int(d.name)):
                    out[int(d.name)] = _start_time(int(d.name))
            except OSError:
                continue
    return out


RAY_PROGRAMS = {"gcs/gcs_server": "gcs_server", "raylet/raylet": "raylet", "dashboard/agent.py": "ray::DashboardAgent",
                "runtime_env/agent/main.py": "ray::RuntimeEnvAgent"}


def _name(pid: int) -> str:
    """What a process is: argv[0] (a Ray worker or agent names itself there, `ray::...`), or the Ray
    program it runs (an agent that has not yet named itself)."""
    try:
        argv = Path(f"/proc/{pid}/cmdline").read_bytes().decode(errors="replace").split("\0")
    except OSError:
        return ""
    for path, name in RAY_PROGRAMS.items():
        if any(a.endswith("/ray/" + path) for a in argv[:3]):
            return name
    return argv[0].rsplit("/", 1)[-1]


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads the process tree from /proc")
def test_the_reaper_ends_its_session_and_nothing_else(tmp_path):
    """tpot.league.reaper without Ray: a fake Ray package whose 'raylet' starts a child that ignores
    SIGTERM and then exits itself (the child is reparented, as Ray's agents are after kill -9)."""
    from tpot.league import reaper

    fake_ray = tmp_path / "ray"
    fake_ray.mkdir()
    (fake_ray / "raylet.py").write_text(
        "import subprocess, sys, time\n"
        "agent = subprocess.Popen([sys.executable, '-c', 'import signal, time; "
        "signal.signal(signal.SIGTERM, signal.SIG_IGN); print(1, flush=True); time.sleep(60)'], "
        "stdout=subprocess.PIPE)\n"
        "agent.stdout.readline()\n"
        "print(agent.pid, flush=True)\n"
        "time.sleep(float(sys.argv[1]))\n")
    sleeper = [sys.executable, "-c", "import time; time.sleep(60)"]
    before = subprocess.Popen([sys.executable, str(fake_ray / "raylet.py"), "60"], stdout=subprocess.PIPE)
    before_agent = int(before.stdout.readline())
    sidecar = reaper.start(str(fake_ray))
    others = []
    try:
        raylet = subprocess.Popen([sys.executable, str(fake_ray / "raylet.py"), "1.5"], stdout=subprocess.PIPE)
        agent = int(raylet.stdout.readline())
        others = [subprocess.Popen(sleeper), before]          # not Ray's program; started before the reaper
        keep = {p.pid: _start_time(p.pid) for p in others} | {before_agent: _start_time(before_agent)}
        agent_start = _start_time(agent)
        raylet.wait()                 # the 'raylet' is gone; its 'agent' lives on, reparented
        assert _alive_as(agent, agent_start)
        t0 = time.monotonic()
        sidecar.close()
        assert sidecar.proc.returncode == 0
        gone_s = time.monotonic() - t0
        assert not _alive_as(agent, agent_start), "the reaper left its session's process"
        assert gone_s < reaper.GRACE_S + 1.0
        assert all(_alive_as(p, t) for p, t in keep.items()), "the reaper killed a process not of its session"
    finally:
        for p in others:
            p.kill()
            p.wait()
        if _alive(before_agent):
            os.kill(before_agent, signal.SIGKILL)


def test_no_reaper_without_proc(monkeypatch):
    from tpot.league import reaper
    monkeypatch.setattr(reaper, "PROC", "/no/such/proc")
    assert not reaper.available() and reaper.start("/somewhere/ray") is None


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads the process tree from /proc")
def test_kill_9_of_a_league_on_its_own_ray_leaves_no_ray_process(here):
    pytest.importorskip("ray")
    text = LEAGUE.replace("game_cycles: 200", "game_cycles: 1000").replace("{games: 3}", "{games: 12}") \
                 .replace("pairs: [[learner, random]]", "pairs: [[learner, random], [random, learner]]")
    (here / "league.yaml").write_text(text)
    # Ray's own temp folder for this test (short: it holds Unix sockets), which every process of the Ray
    # session inherits in its environment: a Ray process that renamed itself is still found by it.
    ray_tmp = tempfile.mkdtemp(prefix="tpr", dir="/tmp")
    marker = f"RAY_TMPDIR={ray_tmp}".encode()
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""),
           "RAY_TMPDIR": ray_tmp, "RAY_USAGE_STATS_ENABLED": "0", "RAY_ENABLE_UV_RUN_RUNTIME_ENV": "0"}
    proc = subprocess.Popen([sys.executable, "-m", "tpot.league.cli", "league.yaml", "--out", "k", "--no-progress",
                             "--executor", "ray", "-j", "2"], cwd=here, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        journal = here / "k" / RESULTS_FILE
        # Ray's agents are started late, and on a loaded machine one may die (of Ray's own time-outs) before
        # the games start: the session's core and a Ray worker or agent are what the test waits for.
        wanted, session, names = {"gcs_server", "raylet"}, {}, set()
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and proc.poll() is None:
            session = {p: t for p, t in _marked(marker).items() if p != proc.pid}
            names = {_name(p) for p in session}
            if (wanted <= names and any(n.startswith("ray::") for n in names) and journal.exists()
                    and journal.read_bytes().count(b"\n") >= 2):
                break
            time.sleep(0.05)
        assert proc.poll() is None and wanted <= names, (sorted(names), proc.stderr.read().decode())
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        t0 = time.monotonic()
        while (any(_alive_as(p, t) for p, t in session.items()) or _marked(marker)) and time.monotonic() - t0 < 10:
            time.sleep(0.02)
        gone_s = time.monotonic() - t0
        left = {_name(p) for p, t in session.items() if _alive_as(p, t)} | {_name(p) for p in _marked(marker)}
        assert not left, f"Ray's processes outlived the league: {sorted(left)}"
        assert gone_s < 3.0, f"Ray's processes took {gone_s:.2f} s to go"
        print(f"{len(session)} Ray processes ({', '.join(sorted(names))}) gone {gone_s:.3f} s after kill -9 of the "
              f"league")
        assert journal.read_bytes().count(b"\n") < 28, "the league was not killed part way"
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        for p in _marked(marker):          # whatever a failure left
            os.kill(p, signal.SIGKILL)
        shutil.rmtree(ray_tmp, ignore_errors=True)


# ---- bad input: exit 2, one line, nothing written ------------------------------------------------

def _nan_q(d):
    d["q"][3][2][0] = float("nan")


BAD_TABLES = [
    ("NaN in Q", _nan_q,
     "league.yaml:3: teams.old.table: t.json: not a table its team can play: q[3, 2, 0] is nan, not a finite number"),
    ("off-pitch target", lambda d: d["meta"]["spec"].update(targets=[[60, 0]] * 8),
     "league.yaml:3: teams.old.table (t.json) meta.spec.targets[0]: x must be within [-52.5, 52.5] m, got 60"),
    ("view xray", lambda d: d["meta"]["spec"].update(view="xray"),
     "league.yaml:3: teams.old.table (t.json) meta.spec.view: must be one of narrow, normal, wide, got 'xray'"),
    ("goalie 99", lambda d: d["meta"]["spec"].update(goalie=99),
     "league.yaml:3: teams.old.table (t.json) meta.spec.goalie: must be within [-1, 10], got 99"),
    ("t_lim 1e9", lambda d: d["meta"]["spec"].update(t_lim=1e9),
     "league.yaml:3: teams.old.table (t.json) meta.spec.t_lim: must be within [1, 100000] cycles, got 1000000000.0"),
    ("scalar visits", lambda d: d.update(visits=3),
     "league.yaml:3: teams.old.table: t.json: not a table its team can play: visits must be an array of shape "
     "[11, 8, 1], got 3"),
    ("game NaN", lambda d: d.update(game=float("nan")),
     "league.yaml:3: teams.old.table: t.json: not a table its team can play: game must be a number within [0, 1e12], "
     "got nan"),
    ("meta a list", lambda d: d.update(meta=[]),
     "league.yaml:3: teams.old.table: t.json: not a learned table with its team spec: the table has no team spec in "
     "its metadata"),
    ("a huge table", lambda d: d["config"].update(n_actions=10 ** 6),
     "league.yaml:3: teams.old.table: t.json: not a table its team can play: the table would hold 11000000 values "
     "(11 x 1000000 x 1), more than 10000000"),
    ("negative counts", lambda d: d["stats"]["decisions"].__setitem__(0, -1),
     "league.yaml:3: teams.old.table: t.json: not a table its team can play: stats.decisions must hold counts (at "
     "least 0), got -1"),
]


@pytest.mark.parametrize("what,edit,message", BAD_TABLES, ids=[b[0] for b in BAD_TABLES])
def test_a_bad_frozen_table_is_refused_before_anything_is_written(here, what, edit, message):
    doc = table_doc()
    edit(doc)
    (here / "t.json").write_text(json.dumps(doc))
    (here / "league.yaml").write_text(FROZEN)
    assert run_cli("league.yaml", "--out", "o", "--dry-run") == (2, "", message + "\n")
    assert run_cli("league.yaml", "--out", "o") == (2, "", message + "\n")
    assert not (here / "o").exists()


def test_frozen_table_deep_json_and_not_utf8(here):
    (here / "league.yaml").write_text(FROZEN)
    (here / "t.json").write_text("[" * 100_000 + "]" * 100_000)
    assert run_cli("league.yaml", "--dry-run") == \
        (2, "", "league.yaml:3: teams.old.table: t.json: not a learned table with its team spec: JSON nested too "
                "deeply\n")
    (here / "t.json").write_bytes(b'{"format": "\xff"}')
    assert run_cli("league.yaml", "--dry-run") == \
        (2, "", "league.yaml:3: teams.old.table: t.json: not a learned table with its team spec: not UTF-8 text "
                "(invalid start byte at byte 12)\n")
    (here / "t.json").write_text(json.dumps(table_doc()))
    assert run_cli("league.yaml", "--dry-run")[0] == 0


def _copy(finished: Path, here: Path) -> Path:
    shutil.copytree(finished, here / "done")
    return here / "done"


def _line(folder: Path, i: int, **changes) -> None:
    lines = (folder / RESULTS_FILE).read_text().splitlines(keepends=True)
    rec = json.loads(lines[i])
    rec.update(changes)
    lines[i] = json.dumps(rec) + "\n"
    (folder / RESULTS_FILE).write_text("".join(lines))


def _duplicate_line(folder: Path) -> None:
    lines = (folder / RESULTS_FILE).read_text().splitlines(keepends=True)
    (folder / RESULTS_FILE).write_text("".join(lines + [lines[1]]))


BAD_FOLDERS = [
    # (what, the change, the resume's line, load_results' message or None when it reads no such file)
    ("wrong-typed journal line", lambda f: _line(f, 2, home_goals="2"),
     "done/results.jsonl:3: home_goals: must be a whole number at least 0, got \"2\"; cannot resume",
     "done/results.jsonl:3: home_goals: must be a whole number at least 0, got \"2\""),
    ("a line moved to run 99", lambda f: _line(f, 4, run=99),
     "done/results.jsonl:5: run: 99 is not a run of this league (it has runs 0..0); cannot resume",
     "done/results.jsonl:5: run: 99 is not a run of this league (it has runs 0..0)"),
    ("a game beyond the phase", lambda f: _line(f, 4, game=7),
     "done/results.jsonl:5: game: 7 is not a evaluation game of this league (it plays 0..1); cannot resume",
     "done/results.jsonl:5: game: 7 is not a evaluation game of this league (it plays 0..1)"),
    ("a line of another pairing", lambda f: _line(f, 0, home="random", away="learner"),
     "done/results.jsonl:1: home: run 0 has home 'learner', the line \"random\"; cannot resume", None),
    ("a duplicated line", _duplicate_line,
     "done/results.jsonl:6: game: run 0, training game 1 is also at line 2: the journal is damaged; cannot resume",
     "done/results.jsonl:6: game: run 0, training game 1 is also at line 2: the journal is damaged"),
    ("deep JSON in the journal", lambda f: (f / RESULTS_FILE).write_text("[" * 100_000 + "]" * 100_000 + "\n"),
     "done/results.jsonl:1: record: not a JSON object: the journal is damaged; cannot resume",
     "done/results.jsonl:1: record: not a JSON object: the journal is damaged"),
    ("a manifest that is a list", lambda f: (f / "manifest.json").write_text("[1, 2]"),
     "done/manifest.json: manifest: must be a JSON object, got a JSON list; cannot resume",
     "done/manifest.json: manifest: must be a JSON object, got a JSON list"),
    ("a manifest without sessions",
     lambda f: (f / "manifest.json").write_text(json.dumps(
         {k: v for k, v in json.loads((f / "manifest.json").read_text()).items() if k != "sessions"})),
     "done/manifest.json: sessions: missing; not a tpot-tournament manifest; cannot resume",
     "done/manifest.json: sessions: missing; not a tpot-tournament manifest"),
    ("junk checkpoint", lambda f: (f / "checkpoints" / "r000.json").write_text('{"run": 0}'),
     "done/checkpoints/r000.json: checkpoint: must be an object of config_sha256, run, games_done, next, complete, "
     "checkpointable, states; delete it to play run r000 again from its start", None),
    ("a checkpoint whose Q is NaN", lambda f: (f / "checkpoints" / "r000.json").write_text(
        (f / "checkpoints" / "r000.json").read_text().replace('"q":[[[0.0', '"q":[[[NaN', 1)
        .replace('"complete":true', '"complete":false').replace('"next":{"phase":2,"game":0}',
                                                                '"next":{"phase":1,"game":1}')
        .replace('"games_done":5', '"games_done":4')),
     "done/checkpoints/r000.json: states: q[0, 0, 0] is nan, not a finite number; delete it to play run r000 again "
     "from its start", None),
    ("deep JSON in a checkpoint", lambda f: (f / "checkpoints" / "r000.json").write_text("[" * 100_000),
     "done/checkpoints/r000.json: checkpoint: not valid JSON; delete it to play run r000 again from its start", None),
]


@pytest.mark.parametrize("what,change,message,load_message", BAD_FOLDERS, ids=[b[0] for b in BAD_FOLDERS])
def test_a_damaged_results_folder_is_refused_on_resume_and_by_load_results(finished, here, what, change, message,
                                                                          load_message):
    folder = _copy(finished, here)
    change(folder)
    before = snapshot(folder)
    assert run_cli("league.yaml", "--out", "done", "--resume", "--no-progress") == (2, "", f"{PROG}: {message}\n")
    assert snapshot(folder) == before
    if load_message is not None:
        with pytest.raises(ResultsError) as e:
            load_results(folder)
        assert str(e.value) == str(folder.parent / load_message) or str(e.value) == load_message
    elif "journal" not in what and "line" not in what:
        assert len(load_results(folder)) == 5        # a checkpoint is not a result


def test_a_non_utf8_resolved_league_is_one_line(finished, here):
    folder = _copy(finished, here)
    (folder / "league.resolved.yaml").write_bytes(b"name: \xff\xfe\n")
    rc, out, err = run_cli("league.yaml", "--out", "done", "--resume", "--seed", "8")
    assert (rc, out) == (2, "") and err == (f"{PROG}: done: holds league 'tiny' with other settings; resume with the "
                                            f"same league file, --set and --seed, or choose another --out\n")
    assert run_cli("done/league.resolved.yaml", "--dry-run") == \
        (2, "", "done/league.resolved.yaml:1: YAML: not UTF-8 text (invalid start byte)\n")


INPUT_BYTES = [
    ("NUL in YAML", LEAGUE.replace("seed: 7", "seed: 7\x00"), [],
     "league.yaml:2: YAML: character #x0000 is not allowed (special characters are not allowed)"),
    ("a control character in YAML", LEAGUE.replace("tiny", "ti\x07ny"), [],
     "league.yaml:1: YAML: character #x0007 is not allowed (special characters are not allowed)"),
    ("NUL in --set", LEAGUE, ["--set", "name=a\x00b"],
     "--set:1: YAML: character #x0000 is not allowed (special characters are not allowed)"),
    ("a 400-digit integer in YAML", LEAGUE.replace("seed: 7", "seed: " + "9" * 400), [],
     "league.yaml:2: seed: must be within [0, 2^63 - 1], got an integer of 400 digits"),
    ("a 400-digit integer in --set", LEAGUE, ["--set", "phases.training.games=" + "9" * 400],
     "--set:1: phases.training.games: must be within [0, 1000000], got an integer of 400 digits"),
    ("a 400-digit integer in --seed", LEAGUE, ["--seed", "9" * 400],
     "--seed:1: seed: must be within [0, 2^63 - 1], got an integer of 400 digits"),
    ("a 400-digit coordinate", LEAGUE.replace("{kind: random}", "{kind: random, targets: [[1" + "0" * 400 + ", 0]]}"),
     [], "league.yaml:6: teams.random.targets[0]: must be an [x, y] point in metres, got [an integer of 401 digits, "
         "0]"),
    ("a 400-digit physics value", LEAGUE.replace("seed: 7", "seed: 7\nphysics: {half_cycles: 1" + "0" * 400 + "}"),
     [], "league.yaml:3: physics.half_cycles: parameter half_cycles must be a finite number, got an integer of 401 "
         "digits"),
    ("a 400-digit physics value in --set", LEAGUE, ["--set", "physics.ball_decay=1" + "0" * 400],
     "--set:1: physics.ball_decay: parameter ball_decay must be a finite number, got an integer of 401 digits"),
    ("a 400-digit alpha in --set", LEAGUE, ["--set", "teams.learner.alpha=1" + "0" * 400],
     "--set:1: teams.learner.alpha: must be a finite number, got an integer of 401 digits"),
    ("an int32 physics value out of its C type", LEAGUE.replace("seed: 7", "seed: 7\nphysics: {half_cycles: 4294967296}"),
     [], "league.yaml:3: physics.half_cycles: parameter half_cycles must be an integer within [-2147483648, "
         "2147483647] (a C int32), got 4294967296"),
    ("a 5000-digit integer", LEAGUE.replace("seed: 7", "seed: " + "9" * 5000), [],
     "league.yaml:1: YAML: must hold finite numbers, got an integer of 5000 digits"),
    ("a huge YAML file", LEAGUE + "#" * (1 << 20), [],
     f"league.yaml:1: YAML: {len(LEAGUE) + (1 << 20)} bytes: more than a league's YAML holds (at most 1048576)"),
    ("an 8-million-entry list", LEAGUE.replace("seed: 7", "seed: [" + "0," * 8_000_000 + "0]"), [],
     "league.yaml:1: YAML: 16000207 bytes: more than a league's YAML holds (at most 1048576)"),
    ("a 500,000-entry list, within the size cap", LEAGUE.replace("seed: 7", "seed: [" + "0," * 500_000 + "0]"),
     [], "league.yaml:1: YAML: more than 20000 values in one document"),
]


@pytest.mark.parametrize("what,text,args,message", INPUT_BYTES, ids=[b[0] for b in INPUT_BYTES])
def test_odd_bytes_and_huge_numbers_are_one_line(here, what, text, args, message):
    (here / "league.yaml").write_text(text)
    t0 = time.perf_counter()
    assert run_cli("league.yaml", "--out", "o", *args) == (2, "", message + "\n")
    assert time.perf_counter() - t0 < 10
    assert not (here / "o").exists()


def test_caps_on_the_schedule(here):
    teams = "".join(f"  t{i}: {{kind: random}}\n" for i in range(101))
    (here / "league.yaml").write_text(f"teams:\n{teams}phases:\n  evaluation: {{games: 1}}\n")
    assert run_cli("league.yaml", "--dry-run") == \
        (2, "", "league.yaml:1: pairings.round_robin: a round robin of at most 100 teams, got 101\n")
    (here / "league.yaml").write_text(LEAGUE)
    rc, out, err = run_cli("league.yaml", "--dry-run", "--set", "repeats=10000", "--set",
                           "pairings.pairs=" + json.dumps([["learner", "random"]] * 11))
    assert (rc, err) == (2, "--set:1: repeats: the schedule has 110000 runs (pairings x repeats), more than 100000\n")


# ---- faults while writing: exit 1, one line naming the file; --resume finishes --------------------

def test_an_unwritable_out_is_one_line(here):
    (here / "afile").write_text("x")
    for out, message in (("/proc/x", "/proc/x: No such file or directory"),
                         ("afile/sub", "afile/sub: Not a directory")):
        rc, o, err = run_cli("league.yaml", "--out", out, "--no-progress")
        assert (rc, o, err) == (1, "", f"{PROG}: {message}\n")


def test_a_full_disk_exits_1_naming_the_file_and_resume_finishes(here, finished):
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}

    def small_files():          # writes beyond 6 KB fail (EFBIG), as on a full disk
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (6000, 6000))
    proc = subprocess.run([sys.executable, "-m", "tpot.league.cli", "league.yaml", "--out", "full", "--no-progress"],
                          cwd=here, env=env, capture_output=True, text=True, preexec_fn=small_files, timeout=120)
    assert proc.returncode == 1 and proc.stdout == ""
    assert re.fullmatch(rf"{PROG}: warning: [^\n]+\n{PROG}: full/\S+: File too large; fix that and finish the league with: "
                        rf"{PROG} league.yaml --no-progress --out full --resume\n", proc.stderr), proc.stderr
    rc, out, err = run_cli("league.yaml", "--out", "full", "--no-progress", "--resume")
    assert rc == 0 and (err == "" or err.startswith("resume: full/results.jsonl ended in a half-written line"))
    assert load_results(here / "full") == load_results(finished)
    assert load_manifest(here / "full")["status"] == "complete"


# ---- games that fail on rcssserver: a line each, the other runs play on, --resume plays them again --

FAILING = """\
name: failing
seed: 7
game_cycles: 200
server: rcssserver
teams:
  forward: {kind: forward}
  random: {kind: random}
  switching: {kind: switching}
phases:
  evaluation: {games: 2}
pairings:
  pairs: [[forward, switching], [random, switching]]
"""


def test_games_that_fail_on_rcssserver_are_lines_of_the_journal_that_readers_skip(here, monkeypatch):
    """A stand-in rcssserver that exits at once fails every game: each start is tried 3 times with new ports
    (tpot.rcss.RcssServer) and each game once more (its cause may be ours), then it is a failed line. The
    real server's tests are tests/test_rcss_league.py's."""
    server = here / "rcssserver"
    server.write_text(f"#!/bin/sh\necho started >> {here / 'starts'}\nexit 1\n")
    server.chmod(0o755)
    monkeypatch.setenv("RCSSSERVER", str(server))
    (here / "failing.yaml").write_text(FAILING)
    reason = "rcssserver did not start on a free port: no output"
    again = f"{PROG} failing.yaml --no-progress --out f --resume"
    rc, out, err = run_cli("failing.yaml", "--out", "f", "--no-progress")
    assert (rc, out) == (1, "")
    assert err == (f"{PROG}: 2 games failed (r000 evaluation game 0: {reason}; r001 evaluation game 0: {reason}) and "
                   f"their runs stopped there; 0 of 4 games are recorded in f/results.jsonl; finish the league with: "
                   f"{again}\n")
    lines = sorted((json.loads(x) for x in (here / "f" / RESULTS_FILE).read_text().splitlines()),
                   key=lambda x: x["run"])                 # two jobs: in either order
    assert [(x["run"], x["phase"], x["game"], x["failed"]) for x in lines] == [(0, "evaluation", 0, reason),
                                                                               (1, "evaluation", 0, reason)]
    assert (here / "starts").read_text().count("started") == 2 * 2 * 3      # 2 games, tried twice, 3 starts each
    assert load_results(here / "f", allow_partial=True) == []
    assert [x["run"] for x in load_failures(here / "f")] == [0, 1]
    with pytest.raises(ResultsError) as e:
        load_results("f")
    assert str(e.value) == (f"f/results.jsonl: holds 0 of 4 games and 2 failed games: the league is unfinished "
                            f"(finish it with: {again})")
    assert load_manifest(here / "f")["status"] == "failed"
    assert load_manifest(here / "f")["sessions"][-1]["games_failed"] == 2
    page = (here / "f" / "report.html").read_text()
    assert page.count("<li>r00") == 2 and again in page
    # The resume removes the failed lines and plays those games again (failing again: one line each, never two).
    rc, out, err = run_cli("failing.yaml", "--out", "f", "--no-progress", "--resume")
    assert rc == 1 and err.splitlines()[0] == ("resume: 2 failed games removed from f/results.jsonl: they are played "
                                               "again, with the rest of their runs")
    assert [x["run"] for x in load_failures(here / "f")] == [0, 1]


@pytest.mark.parametrize("change, message", [
    ({"failed": ""}, 'failed: must be the reason, one line of at most 2000 characters, got ""'),
    ({"failed": "a\nb"}, 'failed: must be the reason, one line of at most 2000 characters, got "a\\nb"'),
    ({"server": "core"}, 'server: must be "rcssserver", got "core"'),
    ({"home_goals": 1}, "record: unknown key 'home_goals' in a failed game's line (results schema 1)"),
    ({"phase": "warmup"}, 'phase: must be one of training, evaluation, got "warmup"'),
])
def test_a_damaged_failed_line_is_one_line(here, change, message):
    from tpot.league.results import check_record
    line = {"run": 0, "pairing": 0, "repeat": 0, "phase": "evaluation", "game": 0, "home": "a", "away": "b",
            "server": "rcssserver", "failed": "the server is gone"}
    check_record(line, "x:1")
    with pytest.raises(ResultsError) as e:
        check_record({**line, **change}, "x:1")
    assert str(e.value) == f"x:1: {message}"
    with pytest.raises(ResultsError, match=r"^x:1: record: a failed game's line lacks server \(results schema 1\)$"):
        check_record({k: v for k, v in line.items() if k != "server"}, "x:1")


# ---- pass models and replays ---------------------------------------------------------------------

def _chain(n: int) -> np.ndarray:
    """A tree that is one long path: node k tests and goes to k + 1 or to the leaf beside it."""
    nodes = np.zeros(2 * n + 1, passmodel._core.PASS_NODE_DTYPE)
    for k in range(n):
        nodes[2 * k] = (0, 2 * k + 2, 2 * k + 1, 0.5, 0.0)
        nodes[2 * k + 1] = (-1, -1, -1, 0.0, 0.5)
    nodes[2 * n] = (-1, -1, -1, 0.0, 0.5)
    return nodes


def test_pass_model_caps(tmp_path):
    passmodel.validate_nodes(_chain(passmodel.MAX_DEPTH))
    with pytest.raises(ValueError, match=r"^m: the tree is more than 256 tests deep$"):
        passmodel.validate_nodes(_chain(passmodel.MAX_DEPTH + 1), "m")
    big = {k: [0] * (passmodel.MAX_NODES + 1) for k in ("feature", "left", "right", "threshold", "p_success")}
    doc = {"format": passmodel.FORMAT, "version": passmodel.VERSION, "n_attributes": passmodel._core.NUM_PASS_ATTRS,
           "attributes": list(passmodel.ATTRIBUTE_NAMES), "nodes": big}
    (tmp_path / "big.json").write_text(json.dumps(doc))
    t0 = time.perf_counter()
    with pytest.raises(ValueError, match=r"big.json: the tree has 1000001 nodes, more than 1000000$"):
        passmodel.load_nodes(tmp_path / "big.json")
    assert time.perf_counter() - t0 < 10
    (tmp_path / "deep.json").write_text("[" * 100_000)
    with pytest.raises(ValueError, match=r"deep.json: not a pass model: JSON nested too deeply$"):
        passmodel.load_nodes(tmp_path / "deep.json")


@pytest.fixture(scope="module")
def replay_file(tmp_path_factory):
    from tpot.match import Match
    m = Match("random", "switching", seed=1, record=True, params={"half_cycles": 100})
    m.play()
    path = tmp_path_factory.mktemp("replay") / "g.replay.npz"
    Replay.from_match(m, seed=1).save(path)
    return path


def _rewrite(src: Path, dst: Path, **entries) -> None:
    with zipfile.ZipFile(src) as z, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as out:
        for name in z.namelist():
            out.writestr(name, entries.pop(name, z.read(name)))
        for name, data in entries.items():
            out.writestr(name, data)


def _npy(a: np.ndarray) -> bytes:
    buf = io.BytesIO()
    np.save(buf, a)
    return buf.getvalue()


def test_replay_header_and_zip_bomb(replay_file, tmp_path, monkeypatch):
    meta = lambda m: _npy(np.frombuffer(json.dumps(m).encode(), np.uint8))   # noqa: E731
    _rewrite(replay_file, tmp_path / "list.npz", **{"meta.npy": meta([1, 2])})
    with pytest.raises(ReplayError, match=r"list.npz: not a tpot-replay file$"):
        Replay.load(tmp_path / "list.npz")
    good = Replay.load(replay_file).meta
    _rewrite(replay_file, tmp_path / "teams.npz", **{"meta.npy": meta({**good, "teams": "ab"})})
    with pytest.raises(ReplayError, match=r"teams.npz: damaged replay header: teams must be two names$"):
        Replay.load(tmp_path / "teams.npz")
    _rewrite(replay_file, tmp_path / "params.npz", **{"meta.npy": meta({**good, "params": {}})})
    with pytest.raises(ReplayError, match=r"params.npz: damaged replay header: params.\w+ must be a number within "
                                          r"\[[-\d.e+]+, [-\d.e+]+\], got None$"):
        Replay.load(tmp_path / "params.npz")
    # A bomb: a column that unpacks far beyond what its frames can hold (here the cap is made small).
    monkeypatch.setattr("tpot.replay.MAX_FRAMES", 50)
    with pytest.raises(ReplayError, match=r"g.replay.npz: not a replay file \(entry \w+.npy unpacks to \d+ bytes, "
                                          r"more than a replay's \d+\)$"):
        Replay.load(replay_file)
    monkeypatch.undo()
    spec = importlib.util.spec_from_file_location("replay_tool", ROOT / "tools" / "replay.py")
    tool = importlib.util.module_from_spec(spec)        # the command a user runs on a replay
    spec.loader.exec_module(tool)
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        assert tool.main(["info", str(tmp_path / "list.npz")]) == 2
    assert err.getvalue() == f"replay.py: error: {tmp_path / 'list.npz'}: not a tpot-replay file\n"
