"""Fuzzing what users hand in (hypothesis, part of the default run, 22 to 33 s in all here, with the same
examples on every run: tests/conftest.py; `bash tools/bootstrap.sh fuzz` draws fresh ones): random bytes of the
shipped YAML files, damaged results folders (journal, manifest, checkpoints) resumed and read, frozen
tables, replays and pass models. Each case ends in exit 0, or exit 2 with one line on stderr and
nothing written (or, for a resume that replays a game the damage changed, exit 1 with one line) —
never a traceback. The CLI runs in-process through its main() to keep this fast. (Random integers at
the C ABI are tests/test_core.py's.)"""

import contextlib
import importlib.util
import io
import json
import math
import os
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from tpot import passmodel
from tpot.league import load_results
from tpot.league.fields import to_plain
from tpot.league.results import ResultsError
from tpot.replay import Replay, ReplayError
from tpot.teams import TPOTSpec

from cli import run_cli, snapshot

ROOT = Path(__file__).resolve().parents[1]
TOURNAMENTS = ROOT / "tournaments"
SHIPPED = sorted(p.relative_to(TOURNAMENTS).as_posix() for p in TOURNAMENTS.rglob("*.yaml"))
LEAGUES = [f for f in SHIPPED if "/" not in f]
ONE_LINE = re.compile(r"[^\n]+\n")
# What a resume repaired before it stopped (tournament.py: a half-written last line dropped, its game to be
# played again): a notice of its own line, before the one line that says what is wrong.
RESUME_NOTICES = re.compile(r"(resume: [^\n]+\n)*")
_BASE = settings(deadline=None, database=None, print_blob=True,
                 suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])


def fuzz(n: int):
    """n random examples a run (a failure prints the blob that reproduces it: @reproduce_failure)."""
    return settings(_BASE, max_examples=n)


@contextlib.contextmanager
def chdir(path):
    old = Path.cwd()
    os.chdir(path)
    try:
        yield
    finally:
        os.chdir(old)

LEAGUE = """\
name: fuzz
seed: 5
game_cycles: 100
teams:
  learner: {kind: tpot-rl, feature: none}
  random: {kind: random}
phases:
  training: {games: 2}
  evaluation: {games: 1}
pairings:
  pairs: [[learner, random]]
replays: {training: [0]}
"""

FROZEN = """\
game_cycles: 100
teams:
  old: {kind: frozen, table: t.json}
  random: {kind: random}
phases:
  evaluation: {games: 1}
pairings:
  pairs: [[old, random]]
"""




def no_traceback(rc: int, err: str) -> None:
    assert "Traceback" not in err, err
    if rc != 0:
        assert ONE_LINE.fullmatch(err[RESUME_NOTICES.match(err).end():]), err


# ---- mutations -----------------------------------------------------------------------------------

ODD = st.one_of(
    st.none(), st.booleans(), st.integers(-2 ** 70, 2 ** 70), st.just(10 ** 400), st.floats(),
    st.text(max_size=6), st.just([]), st.just({}), st.lists(st.integers(-3, 3), max_size=3),
    st.lists(st.floats(), min_size=1, max_size=3), st.just([[0.0] * 2] * 3))


@st.composite
def byte_edits(draw, data: bytes) -> bytes:
    """Flips, inserts and deletes of random bytes (NUL, control bytes, invalid UTF-8 among them)."""
    data = bytearray(data)
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, max(0, len(data) - 1)))
        op = draw(st.sampled_from(["set", "insert", "delete", "truncate"]))
        b = draw(st.sampled_from([0, 7, 10, 27, 34, 44, 48, 57, 58, 91, 93, 123, 125, 0x80, 0xC3, 0xFF]) |
                 st.integers(0, 255))
        if op == "set" and data:
            data[i] = b
        elif op == "insert":
            data[i:i] = bytes([b])
        elif op == "delete" and data:
            del data[i]
        elif op == "truncate":
            del data[i:]
    return bytes(data)


def _paths(node, prefix=()):
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node[:4]):
            yield from _paths(v, prefix + (i,))


@st.composite
def json_edits(draw, doc):
    """The document with one value replaced by an odd one, or one key deleted."""
    doc = json.loads(json.dumps(doc))
    path = draw(st.sampled_from([p for p in _paths(doc) if p]))
    parent = doc
    for k in path[:-1]:
        parent = parent[k]
    if isinstance(parent, dict) and draw(st.booleans()) and draw(st.booleans()):
        del parent[path[-1]]
    else:
        parent[path[-1]] = draw(ODD)
    return doc


def _dumps(doc) -> str:
    return json.dumps(doc, allow_nan=True)


# ---- the shipped YAML files, as bytes ------------------------------------------------------------

@pytest.fixture(scope="module")
def shipped_copy(tmp_path_factory):
    dst = tmp_path_factory.mktemp("shipped") / "tournaments"
    shutil.copytree(TOURNAMENTS, dst)
    return dst


@fuzz(80)
@given(data=st.data())
def test_random_bytes_in_the_shipped_yaml(shipped_copy, data):
    name = data.draw(st.sampled_from(SHIPPED))
    target = shipped_copy / name
    original = target.read_bytes()
    edited = data.draw(byte_edits(original))
    # every draw before the write: a draw that ends the example (Hypothesis stops one that draws too much)
    # between the write and the finally would leave the shared copy edited for the next examples
    league = name if name in LEAGUES else data.draw(st.sampled_from(LEAGUES))
    target.write_bytes(edited)
    try:
        rc, out, err = run_cli(shipped_copy / league, "--dry-run")
    finally:
        target.write_bytes(original)
    assert rc in (0, 2)
    no_traceback(rc, err)


# ---- a finished results folder, damaged, then resumed and read -------------------------------------

@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    base = tmp_path_factory.mktemp("fuzz-finished")
    (base / "league.yaml").write_text(LEAGUE)
    with chdir(base):
        # no report page: drawing it imports matplotlib, whose font module cannot throw its C++ exceptions
        # under AddressSanitizer (the ASan step of tools/bootstrap.sh runs the replay fuzzer on this folder)
        assert run_cli("league.yaml", "--out", "done", "--no-progress", "--no-report")[0] == 0
    return base


FOLDER_FILES = ["results.jsonl", "manifest.json", "checkpoints/r000.json", "league.resolved.yaml"]


@fuzz(60)
@given(data=st.data())
def test_a_damaged_results_folder(finished, tmp_path_factory, data):
    work = tmp_path_factory.mktemp("damaged")
    shutil.copy(finished / "league.yaml", work / "league.yaml")
    folder = work / "done"
    shutil.copytree(finished / "done", folder)
    name = data.draw(st.sampled_from(FOLDER_FILES))
    path = folder / name
    raw = path.read_bytes()
    if name.endswith(".yaml") or data.draw(st.booleans()):
        path.write_bytes(data.draw(byte_edits(raw)))
    elif name == "results.jsonl":
        lines = raw.decode().splitlines(keepends=True)
        i = data.draw(st.integers(0, len(lines) - 1))
        how = data.draw(st.sampled_from(["edit", "drop", "repeat", "swap"]))
        if how == "edit":
            lines[i] = _dumps(data.draw(json_edits(json.loads(lines[i])))) + "\n"
        elif how == "drop":
            del lines[i]
        elif how == "repeat":
            lines.insert(data.draw(st.integers(0, len(lines))), lines[i])
        else:
            lines[i], lines[0] = lines[0], lines[i]
        path.write_text("".join(lines))
    else:
        path.write_text(_dumps(data.draw(json_edits(json.loads(raw)))))
    before = snapshot(folder)
    with chdir(work):
        try:
            load_results("done")
        except ResultsError as e:
            assert "\n" not in str(e)
        rc, out, err = run_cli("league.yaml", "--out", "done", "--resume", "--no-progress")
    assert rc in (0, 1, 2), err
    no_traceback(rc, err)
    if rc == 2:
        assert snapshot(folder) == before, "a refused resume wrote into the folder"
    if rc == 1:      # a game the damage changed came out as it really is: the folder is another league's
        assert "came out differently" in err
    if rc == 0:
        assert len(load_results(folder)) == 3


def test_a_journal_line_whose_phase_is_a_list(finished, tmp_path):
    """What the fuzz command once found (a TypeError traceback: a list looked up in a dict): one line."""
    shutil.copy(finished / "league.yaml", tmp_path / "league.yaml")
    shutil.copytree(finished / "done", tmp_path / "done")
    journal = tmp_path / "done" / "results.jsonl"
    lines = journal.read_text().splitlines(keepends=True)
    rec = json.loads(lines[0])
    rec["phase"] = []
    journal.write_text(json.dumps(rec) + "\n" + "".join(lines[1:]))
    message = "done/results.jsonl:1: phase: must be one of training, evaluation, got a JSON list"
    with chdir(tmp_path):
        with pytest.raises(ResultsError) as e:
            load_results("done")
        assert str(e.value) == message
        assert run_cli("league.yaml", "--out", "done", "--resume", "--no-progress") == \
            (2, "", f"tpot-tournament: {message}; cannot resume\n")


# ---- frozen tables -------------------------------------------------------------------------------

def _table() -> dict:
    spec = TPOTSpec(name="old")
    doc = spec.runtime(0).learner.to_json()
    doc["meta"] = {"spec": to_plain(spec.to_dict())}
    return doc


@fuzz(70)
@given(data=st.data())
def test_a_damaged_frozen_table(tmp_path_factory, data):
    work = tmp_path_factory.mktemp("table")
    (work / "league.yaml").write_text(FROZEN)
    doc = _table()
    if data.draw(st.integers(0, 3)) == 0:
        text = data.draw(byte_edits(_dumps(doc).encode()))
        (work / "t.json").write_bytes(text)
    else:
        (work / "t.json").write_text(_dumps(data.draw(json_edits(doc))))
    with chdir(work):
        rc, out, err = run_cli("league.yaml", "--out", "o", "--no-progress")
    assert rc in (0, 2), err
    no_traceback(rc, err)
    if rc == 2:
        assert not (work / "o").exists()


@pytest.mark.parametrize("key", ["alpha", "q_init"])
def test_a_frozen_table_with_a_401_digit_number(tmp_path, key):
    """What a fuzz run once found (an OverflowError traceback from math.isfinite): one line, exit 2."""
    (tmp_path / "league.yaml").write_text(FROZEN)
    doc = _table()
    doc["config"][key] = 10 ** 400
    (tmp_path / "t.json").write_text(_dumps(doc))
    with chdir(tmp_path):
        rc, out, err = run_cli("league.yaml", "--out", "o", "--no-progress")
    assert (rc, err) == (2, f"league.yaml:3: teams.old.table: t.json: not a table its team can play: config.{key} "
                            "must be a finite number, got an integer of 401 digits\n")
    assert not (tmp_path / "o").exists()


# ---- replays -------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def replay_path(finished):
    return next((finished / "done" / "replays").rglob("*.replay.npz"))


def _replay_tool():
    spec = importlib.util.spec_from_file_location("replay_tool_fuzz", ROOT / "tools" / "replay.py")
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    return tool


@fuzz(50)
@given(data=st.data())
def test_a_damaged_replay(replay_path, tmp_path_factory, data):
    import zipfile
    replay_bytes = replay_path.read_bytes()
    work = tmp_path_factory.mktemp("replay")
    path = work / "g.replay.npz"
    if data.draw(st.booleans()):
        path.write_bytes(data.draw(byte_edits(replay_bytes)))
    else:                      # a header edited inside a well-formed zip
        src = work / "src.npz"
        src.write_bytes(replay_bytes)
        meta = json.loads(np.load(src)["meta"].tobytes())
        meta = data.draw(json_edits(meta))
        buf = io.BytesIO()
        np.save(buf, np.frombuffer(_dumps(meta).encode(), np.uint8))
        with zipfile.ZipFile(src) as z, zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as out:
            for name in z.namelist():
                out.writestr(name, buf.getvalue() if name == "meta.npy" else z.read(name))
    try:
        rep = Replay.load(path)
        assert len(rep.frames) >= 1 and len(rep.teams) == 2
    except ReplayError as e:
        assert "\n" not in str(e)
    tool = _replay_tool()
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        rc = tool.main(["info", str(path)])
    assert rc in (0, 2)
    no_traceback(rc, err.getvalue())


# ---- pass models ---------------------------------------------------------------------------------

@fuzz(60)
@given(data=st.data())
def test_a_damaged_pass_model(tmp_path_factory, data):
    from tpot.match import Match
    work = tmp_path_factory.mktemp("model")
    doc = passmodel.load_model()
    plain = {**doc, "nodes": {k: doc["nodes"][k].tolist() for k in ("feature", "left", "right", "threshold",
                                                                     "p_success")}}
    if data.draw(st.integers(0, 3)) == 0:
        (work / "m.json").write_bytes(data.draw(byte_edits(_dumps(plain).encode())))
    else:
        (work / "m.json").write_text(_dumps(data.draw(json_edits(plain))))
    try:
        nodes = passmodel.load_nodes(work / "m.json")
    except ValueError as e:
        assert "\n" not in str(e)
    else:                      # what Python accepts, the core accepts too
        Match("random", "random", seed=1).set_pass_model(0, nodes)
        assert all(math.isfinite(float(x)) for x in nodes["threshold"])
    (work / "league.yaml").write_text("game_cycles: 100\nteams:\n  dt: {kind: tpot-rl, feature: dt, pass_model: m.json}"
                                      "\n  random: {kind: random}\nphases:\n  evaluation: {games: 1}\n")
    with chdir(work):
        rc, out, err = run_cli("league.yaml", "--dry-run")
    assert rc in (0, 2)
    no_traceback(rc, err)
