"""The learned pass-evaluation feature (e = dt): drills, attributes, the tree's file and its evaluation in
the core, the training command."""

import hashlib
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tpot import _core, passdt, passmodel
from tpot.match import Match, Team
from tpot.teams import TPOTSpec

ROOT = Path(__file__).resolve().parents[1]
BLOCK = 8                       # numbers per player in the attributes
OPP0, MATE0, SUMMARY = 16, 104, 184
NAME = {n: k for k, n in enumerate(passmodel.ATTRIBUTE_NAMES)}
PASS_FEATURES_SHA256 = "7759b4ca367bbb722a4885994c08e1e2d5d601a5f4a07db00d1ddd49542e0b31"


@pytest.fixture(scope="module")
def small_model(tmp_path_factory):
    """A model trained by the command on a tiny budget, with its drills and report."""
    out = tmp_path_factory.mktemp("model") / "m.json"
    rc = passdt.main(["--drills", "1500", "--seed", "7", "--workers", "2", "--chunk", "200", "--out", str(out),
                      "--no-progress"])
    assert rc == 0
    return out


# ---- drills ---------------------------------------------------------------------------------------

def test_drills_do_not_depend_on_chunking_or_processes():
    cfg = passdt.DrillConfig(seed=11)
    one = passdt.run_drills(cfg, 48, workers=1, chunk=48)
    many = passdt.run_drills(cfg, 48, workers=2, chunk=5)
    part = passdt.run_drills(cfg, 20, first=28, workers=1, chunk=7)
    for field in ("attrs", "labels", "heur", "cycles", "ends"):
        assert np.array_equal(getattr(one, field), getattr(many, field))
        assert np.array_equal(getattr(one, field)[28:], getattr(part, field))
    other = passdt.run_drills(passdt.DrillConfig(seed=12), 48)
    assert not np.array_equal(one.attrs, other.attrs)


def test_an_unobstructed_short_pass_to_a_teammate_succeeds():
    # One teammate within 8 m, no opponents; half the drills pass to the teammate itself.
    cfg = passdt.DrillConfig(seed=3, n_mates=(1, 1), n_opps=(0, 0), radius_m=8.0, target_mode="mixed")
    d = passdt.run_drills(cfg, 300)
    targets = np.array([list(t) for t in cfg.drill_def().targets][:8], np.float32)
    to_mate = ~np.any(np.all(d.attrs[:, None, 2:4] == targets[None], axis=2), axis=1)
    assert 120 < to_mate.sum() < 180
    # 138 of 141 succeed; 2 are misses (kicks behind the passer's back that it gets back itself); one fails,
    # a slow pass nobody took that rolled over the end line 91 cycles later (the opponents' goal kick).
    assert np.bincount(d.labels[to_mate], minlength=3).tolist() == [1, 138, 2]
    assert np.all(d.attrs[:, NAME["opps_known"]] == 0)
    # No opponent known: every opponent block holds the sentinels.
    sentinel = [150, 180, 150, 180, 150, -100, 100, 0]
    assert np.all(d.attrs[:, OPP0:MATE0].reshape(-1, 11, BLOCK) == np.array(sentinel, np.float32))


def test_a_pass_into_a_wall_of_opponents_fails():
    cfg = passdt.DrillConfig(seed=4, n_mates=(0, 0), n_opps=(11, 11), radius_m=4.0)
    d = passdt.run_drills(cfg, 200)
    assert np.all(d.labels == _core.DRILL_FAILURE)
    assert d.end_counts()["opponent"] == 200
    assert np.median(d.cycles) <= 2
    assert d.attrs[:, NAME["opps_known"]].mean() > 8


def test_drills_give_up_after_max_cycles():
    assert _core.new_drill_def().max_cycles == 120
    full = passdt.run_drills(passdt.DrillConfig(seed=6), 200)
    short = passdt.run_drills(passdt.DrillConfig(seed=6, max_cycles=10), 200)
    late = full.cycles > 10   # the same drills, cut short: those not decided by cycle 10 are misses there
    assert 10 < late.sum() < 190
    assert np.all(short.labels[late] == _core.DRILL_MISS) and np.all(short.cycles[late] == 10)
    assert np.all(short.ends[late] == _core.DRILL_ENDS["nobody"])
    assert np.array_equal(short.labels[~late], full.labels[~late])
    assert np.array_equal(short.attrs, full.attrs)
    bad = passdt.DrillConfig(seed=6, max_cycles=5).drill_def()
    with pytest.raises(_core.CoreError, match="max_cycles 5 outside 10..10000"):
        _core.run_drills(bad, 0, 1)


def test_the_goal_label_judges_the_kick_at_the_goal_as_a_shot_or_as_a_pass_to_its_aim():
    assert _core.new_drill_def().goal_label == 0
    shot = passdt.run_drills(passdt.DrillConfig(seed=6), 3000, workers=2)
    as_pass = passdt.run_drills(passdt.DrillConfig(seed=6, goal_label="pass"), 3000, workers=2)
    # The same drills and the same kicks: only the end of some shots changes, to "target", because the ball
    # reached the point of the goal line it was aimed at before it scored (a success either way), went out
    # or was taken (a failure as a shot).
    assert np.array_equal(shot.attrs, as_pass.attrs)
    ended = shot.ends != as_pass.ends
    assert np.all(as_pass.ends[ended] == _core.DRILL_ENDS["target"])
    changed = shot.labels != as_pass.labels
    assert (ended.sum(), changed.sum()) == GOAL_LABEL_CHANGED
    assert np.all(as_pass.labels[changed] == _core.DRILL_SUCCESS)
    bad = passdt.DrillConfig(seed=6).drill_def()
    bad.goal_label = 2
    with pytest.raises(_core.CoreError, match=r"goal_label 2 must be 0 \(a shot\) or 1 \(a pass to its aim\)"):
        _core.run_drills(bad, 0, 1)
    with pytest.raises(ValueError, match="unknown goal label 'goal'; choose one of shot, pass"):
        passdt.DrillConfig(goal_label="goal").drill_def()


GOAL_LABEL_CHANGED = (29, 11)   # (ends, labels) changed of the 3000 drills of seed 6 in the main world


def test_labels_agree_with_heur_and_the_race_for_the_ball():
    d = passdt.run_drills(passdt.DrillConfig(seed=5), 1500, workers=2, chunk=250).decided()
    assert 1300 < len(d) < 1500 and np.all(d.labels != _core.DRILL_MISS)
    assert 0.3 < d.labels.mean() < 0.7
    clear = d.heur >= 0.5
    assert d.labels[clear].mean() > d.labels[~clear].mean() + 0.15
    # A positive race margin (the first opponent comes later than a teammate or the target) mostly succeeds.
    margin = d.attrs[:, NAME["race_margin"]]
    assert d.labels[margin > 10].mean() > 0.8
    assert d.labels[margin < -3].mean() < 0.15
    assert np.all(np.isfinite(d.attrs))
    assert np.all((d.cycles >= 1) & (d.cycles <= _core.new_drill_def().max_cycles))


# The paper's labels (section 4) of each way a drill can end (docs/pass-dt.md, section 1).
END_LABEL = {"teammate": "success", "target": "success", "goal": "success", "restart_ours": "success",
             "opponent": "failure", "restart_theirs": "failure", "own_goal": "failure",
             "passer": "miss", "nobody": "miss"}


def test_labels_are_the_papers_success_failure_and_miss():
    assert _core.DRILL_LABELS == {"failure": 0, "success": 1, "miss": 2}
    assert set(_core.DRILL_END_NAMES) == set(END_LABEL)
    d = passdt.run_drills(passdt.DrillConfig(seed=5), 1500, workers=2, chunk=250)
    expected = np.array([_core.DRILL_LABELS[END_LABEL[_core.DRILL_END_NAMES[e]]] for e in d.ends])
    assert np.array_equal(d.labels, expected)
    counts = d.end_counts()
    assert sum(counts.values()) == 1500
    assert counts["teammate"] > 400 and counts["opponent"] > 400 and counts["passer"] > 15


def _fixed_drill(passer, target, *, mates=0, opps=0, reach_cm=10, max_cycles=120, seed=1):
    """A drill def with one layout: the passer always at `passer`, one kick target."""
    d = passdt.DrillConfig(seed=seed, n_mates=(mates, mates), n_opps=(opps, opps), max_cycles=max_cycles).drill_def()
    d.region_min[0] = d.region_max[0] = passer[0]
    d.region_min[1] = d.region_max[1] = passer[1]
    d.n_targets = 1
    d.targets[0][0], d.targets[0][1] = target
    d.reach_radius_x100 = reach_cm
    return d


def test_a_pass_out_over_the_touch_line_fails():
    # Alone 0.5 m from the touch line (y = 34 m), the passer kicks to a point on the line 3 m ahead: with
    # the ball's noise about half the kicks end just over the line, a kick-in for the opponents (failure);
    # in the others the ball stops on the pitch and only the passer fetches it (miss); no end line is near.
    d = passdt.run_drills(_fixed_drill((0.0, 33.5), (3.0, 34.0)), 100)
    counts = {k: v for k, v in d.end_counts().items() if v}
    assert set(counts) <= {"restart_theirs", "passer", "target"}
    assert 30 <= counts["restart_theirs"] <= 70 and counts.get("target", 0) <= 3
    assert np.array_equal(d.labels == _core.DRILL_FAILURE, d.ends == _core.DRILL_ENDS["restart_theirs"])
    assert np.all(d.labels[d.ends == _core.DRILL_ENDS["passer"]] == _core.DRILL_MISS)


def test_a_pass_that_nobody_reaches_is_a_miss():
    # Alone in midfield, a kick toward a point 40 m away (beyond one kick's reach) and 15 cycles to wait:
    # the ball stops short, and nobody but the passer can get it.
    d = passdt.run_drills(_fixed_drill((0.0, 0.0), (40.0, 0.0), max_cycles=15), 100)
    assert np.all(d.labels == _core.DRILL_MISS)
    counts = d.end_counts()
    assert counts["nobody"] + counts["passer"] == 100 and counts["nobody"] > 50
    assert np.all(d.cycles[d.ends == _core.DRILL_ENDS["nobody"]] == 15)


def test_a_bad_drill_def_is_refused_with_the_cores_message():
    with pytest.raises(_core.CoreError, match=r"opponents 3..12 must lie within 0..11 with min <= max"):
        passdt.run_drills(passdt.DrillConfig(n_opps=(3, 12)), 4)
    with pytest.raises(ValueError, match="unknown target mode 'teammates'"):
        passdt.DrillConfig(target_mode="teammates").drill_def()


def test_attribute_names_follow_the_cores_layout():
    names = passmodel.ATTRIBUTE_NAMES
    assert len(names) == len(set(names)) == _core.NUM_PASS_ATTRS
    assert names[OPP0] == "opp1_dist_ball" and names[MATE0 - 1] == "opp11_conf"
    assert names[MATE0] == "mate1_dist_ball" and names[SUMMARY - 1] == "mate10_conf"
    assert names[SUMMARY] == "opps_cone10" and names[-1] == "mates_before_first_opp"


def test_attributes_at_a_decision_describe_the_kick():
    m = Match(Team("external"), Team("random"), seed=2)
    info = m.run()
    assert info.reason == "decision"
    d = info.decisions[0]
    a = m.pass_attributes(0)
    assert a.shape == (8, 200)
    targets = np.array(d["target_pos"][:8])
    assert np.array_equal(a[:, 2:4], targets)
    ball = np.array(d["ball_pos"])
    assert a[:, NAME["kick_length"]] == pytest.approx(np.hypot(*(targets - ball).T), abs=1e-4)
    # Blocks are ordered by interception cycle.
    icpt = a[:, OPP0 + 6:MATE0:BLOCK]
    assert np.all(np.diff(icpt, axis=1) >= 0)
    assert np.all(a[:, NAME["race_margin"]] == icpt[:, 0] - np.minimum(a[:, MATE0 + 6],
                                                                       a[:, NAME["ball_cycles_to_target"]]))


def _pass_features_sha256(decisions: int = 200) -> str:
    """sha256 of the pass attributes (Match.pass_attributes) and the core's dt_success at the first
    `decisions` decision points of a game of an external team (the shipped model, random targets) against
    the switching team, then of the attributes of 40 drills (one target each)."""
    m = Match(Team("external"), Team("switching"), seed=3)
    m.set_pass_model(0, passmodel.load_nodes("default"))
    rng = np.random.default_rng(3)
    h = hashlib.sha256()
    seen = 0
    while seen < decisions:
        info = m.run()
        assert info.reason == "decision"
        for k, d in enumerate(info.decisions):
            h.update(m.pass_attributes(k).tobytes())
            h.update(np.asarray(d["dt_success"][:d["n_targets"]], np.float32).tobytes())
        seen += info.n_decisions
        m.decide([int(rng.integers(0, 8)) for _ in info.decisions])
    h.update(passdt.run_drills(passdt.DrillConfig(seed=5), 40, workers=1, chunk=40).attrs.tobytes())
    return h.hexdigest()


def test_pass_features_at_real_decisions_are_pinned():
    # Recorded with the target-by-target code before Players::pass_attributes_all (commit 3025101, where it
    # was d7b8c0f1...; the batched code gave the same), and again with that code on the world of quiet
    # cycles (commit 6a75c3b: other games, another model) before the batched code was merged into it: the
    # batched attributes are the same floats, bit for bit. Change it only in a commit that changes them,
    # and say so there.
    assert _pass_features_sha256() == PASS_FEATURES_SHA256


# ---- the model file -------------------------------------------------------------------------------

def test_float32_thresholds_keep_the_meaning_of_the_test():
    rng = np.random.default_rng(0)
    x = rng.normal(0, 10, 2000).astype(np.float32)
    nxt = np.nextafter(x, np.float32(np.inf))
    mid = x.astype(np.float64) / 2 + nxt.astype(np.float64) / 2   # sklearn's thresholds: midpoints
    for t64 in (mid, rng.normal(0, 10, 2000), x.astype(np.float64)):
        t32 = passmodel.threshold_to_float32(t64)
        assert t32.dtype == np.float32
        for probe in (x, nxt, np.nextafter(x, np.float32(-np.inf))):
            assert np.array_equal(probe <= t32, probe.astype(np.float64) <= t64)
    # Plain rounding to nearest would get half of the midpoints wrong.
    assert np.any((nxt <= mid.astype(np.float32)) != (nxt.astype(np.float64) <= mid))


def test_the_model_round_trips(small_model, tmp_path):
    doc = json.loads(small_model.read_text())
    assert doc["format"] == "tpot-rl-pass-model" and doc["version"] == 1 and doc["n_attributes"] == 200
    assert doc["attributes"] == list(passmodel.ATTRIBUTE_NAMES)
    assert doc["training"]["seed"] == 7 and doc["training"]["drills"] == 1500
    nodes = passmodel.load_nodes(small_model)
    assert nodes.dtype == _core.PASS_NODE_DTYPE and len(nodes) == len(doc["nodes"]["feature"]) >= 3
    again = tmp_path / "again.json"
    passmodel.save_model(again, nodes, doc["training"])
    assert again.read_text() == small_model.read_text()
    assert np.array_equal(passmodel.load_nodes(again), nodes)


def test_the_command_writes_its_report_and_reproduces_from_its_seed(small_model, tmp_path, capsys):
    report = json.loads(small_model.with_suffix(".report.json").read_text())
    acc = report["test_accuracy"]
    # The misses are counted and left out; the decided drills are split 60/20/20 by drill number.
    drills = passdt.run_drills(passdt.DrillConfig(seed=passdt.split_seed(7)[0]), 1500)
    misses = int(np.sum(drills.labels == _core.DRILL_MISS))
    assert report["drills"] == 1500 and report["misses"] == misses and 20 < misses < 200
    assert report["ends"] == drills.end_counts()
    assert report["ends"]["passer"] + report["ends"]["nobody"] == misses
    decided = 1500 - misses
    n_test = round(decided * 0.2)
    assert report["decided_drills"] == decided
    assert report["test_drills"] == n_test and report["train_drills"] == decided - n_test
    assert report["validation_drills"] == round((decided - n_test) * 0.25)
    assert acc["dt"] > acc["majority"] + 0.1 and acc["dt"] > acc["heur"] + 0.05
    conf = np.array(report["confusion"]["dt"])
    assert conf.sum() == n_test and (conf[0, 0] + conf[1, 1]) / n_test == pytest.approx(acc["dt"], abs=1e-4)
    # Another run, another worker count and chunking: the same file, byte for byte.
    out = tmp_path / "m2.json"
    assert passdt.main(["--drills", "1500", "--seed", "7", "--workers", "1", "--chunk", "1500", "--out", str(out),
                        "--no-progress"]) == 0
    assert out.read_bytes() == small_model.read_bytes()
    printed = capsys.readouterr().out
    assert "held-out accuracy: dt" in printed and "confusion" in printed
    assert f"drills: 1500, of which {misses} misses left out; decided {decided}" in printed
    assert passdt.main(["--drills", "1500", "--seed", "7", "--check", str(small_model), "--no-progress"]) == 0
    assert f"reproduces {small_model} exactly" in capsys.readouterr().out
    assert passdt.main(["--drills", "1500", "--seed", "8", "--check", str(small_model), "--no-progress"]) == 1


def test_core_evaluation_equals_sklearn(small_model):
    # The same tree, fitted through scikit-learn's public API with the chosen pruning strength.
    from sklearn.tree import DecisionTreeClassifier
    report = json.loads(small_model.with_suffix(".report.json").read_text())
    drills = passdt.run_drills(passdt.DrillConfig(seed=passdt.split_seed(7)[0]), 1500).decided()
    n_train = report["train_drills"]
    clf = DecisionTreeClassifier(**report["tree_params"]).fit(drills.attrs[:n_train], drills.labels[:n_train])
    nodes = passmodel.load_nodes(small_model)
    assert np.array_equal(passmodel.nodes_from_sklearn(clf), nodes)
    # Held-out drills: the Python evaluator (the core's float32 arithmetic) against predict_proba.
    held_out = drills.attrs[n_train:]
    sk = clf.predict_proba(held_out)[:, list(clf.classes_).index(1)].astype(np.float32)
    assert np.array_equal(passmodel.evaluate(nodes, held_out), sk)
    # Game decisions: the core's own dt_success against predict_proba on the core's attributes.
    m = Match(Team("external"), Team("switching"), seed=4)
    m.set_pass_model(0, nodes)
    rng = np.random.default_rng(0)
    checked = 0
    while checked < 40:
        info = m.run()
        assert info.reason == "decision"
        for k, d in enumerate(info.decisions):
            attrs = m.pass_attributes(k)
            sk = clf.predict_proba(attrs)[:, list(clf.classes_).index(1)].astype(np.float32)
            assert np.array_equal(d["dt_success"][:8], sk)
            checked += 1
        m.decide(rng.integers(0, 8, info.n_decisions).tolist())


def test_sklearn_conversion_handles_one_class_and_checks_labels():
    from sklearn.tree import DecisionTreeClassifier
    x = np.zeros((4, 200), np.float32)
    nodes = passmodel.nodes_from_sklearn(DecisionTreeClassifier().fit(x, [1, 1, 1, 1]))
    assert len(nodes) == 1 and nodes[0]["p_success"] == 1.0 and nodes[0]["left"] == -1
    with pytest.raises(ValueError, match=r"the tree's classes are \[0, 2\]"):
        passmodel.nodes_from_sklearn(DecisionTreeClassifier().fit(x, [0, 2, 0, 2]))


def _model_doc(**changes):
    doc = {"format": "tpot-rl-pass-model", "version": 1, "n_attributes": 200,
           "attributes": list(passmodel.ATTRIBUTE_NAMES),
           "nodes": {"feature": [197, -1, -1], "left": [1, -1, -1], "right": [2, -1, -1],
                     "threshold": [0.5, 0.0, 0.0], "p_success": [0.0, 0.25, 0.875]}, "training": {}}
    for key, value in changes.items():
        if key.startswith("nodes."):
            doc["nodes"][key[6:]] = value
        elif value is None:
            del doc[key]
        else:
            doc[key] = value
    return doc


@pytest.mark.parametrize("changes, message", [
    ({"format": "something-else"}, "not a tpot-rl pass model (format is 'something-else', expected "
                                   "'tpot-rl-pass-model')"),
    ({"version": 2}, "pass-model version 2 is not supported (this tpot-rl reads version 1)"),
    ({"n_attributes": 199}, "the model reads 199 attributes, the core computes 200"),
    ({"attributes": ["x"] * 200}, "attribute 0 is 'x' but the core's is 'kicker_x': the model was trained on "
                                  "another attribute layout; retrain it (tpot-train-pass-dt)"),
    ({"nodes": None}, "'nodes' is missing"),
    ({"nodes.p_success": [0.0, 0.25]}, "the node arrays differ in length (feature 3, left 3, right 3, "
                                       "threshold 3, p_success 2)"),
    ({"nodes.left": [1.5, -1, -1]}, "nodes.left must hold integers"),
    ({"nodes.feature": [200, -1, -1]}, "node 0: feature 200 outside 0..199"),
    ({"nodes.left": [0, -1, -1]}, "node 0: children 0, 2 must lie in 1..2"),
    ({"nodes.right": [2, 5, -1]}, "node 1: a leaf must have left = right = -1 (got -1, 5)"),
    ({"nodes.p_success": [0.0, 1.5, 0.5]}, "node 1: p_success 1.5 outside [0, 1]"),
    ({"nodes.feature": [], "nodes.left": [], "nodes.right": [], "nodes.threshold": [], "nodes.p_success": []},
     "the tree has no nodes"),
])
def test_malformed_model_files_are_refused(tmp_path, changes, message):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(_model_doc(**changes)))
    with pytest.raises(ValueError) as err:
        passmodel.load_nodes(path)
    assert str(err.value) == f"{path}: {message}"


def test_files_that_are_not_models(tmp_path):
    path = tmp_path / "x.json"
    path.write_text("{not json")
    with pytest.raises(ValueError, match=r"x.json: not a pass model: invalid JSON \(Expecting property name"):
        passmodel.load_nodes(path)
    path.write_text("[1, 2]")
    with pytest.raises(ValueError, match=r"x.json: not a tpot-rl pass model \(format is 'list'"):
        passmodel.load_nodes(path)
    with pytest.raises(FileNotFoundError, match="pass model 'nope.json' not found"):
        passmodel.load_nodes("nope.json")
    good = tmp_path / "good.json"
    good.write_text(json.dumps(_model_doc()))
    nodes = passmodel.load_nodes(good)
    x = np.zeros((2, 200), np.float32)
    x[1, 197] = 1.0
    assert passmodel.evaluate(nodes, x).tolist() == [0.25, 0.875]


# ---- the shipped model ----------------------------------------------------------------------------

def test_the_shipped_model_loads_and_plays():
    nodes = passmodel.load_nodes("default")
    doc = passmodel.load_model("default")
    assert doc["training"]["seed"] == passdt.DEFAULT_SEED and doc["training"]["drills"] == passdt.DEFAULT_DRILLS
    assert len(nodes) >= 15
    # A league's e = dt team loads it by itself (TPOTRuntime.begin_game) and the core fills dt_success.
    spec = TPOTSpec(name="dt", feature="dt")
    rt = spec.runtime(seed=0)
    m = Match(rt.team(), Team("random"), seed=1)
    rt.begin_game(m, 0, 0.0, 1)
    info = m.run()
    assert info.reason == "decision"
    p = info.decisions[0]["dt_success"][:8]
    assert np.all((p >= 0) & (p <= 1))
    assert np.array_equal(p, passmodel.evaluate(nodes, m.pass_attributes(0)))


def test_the_package_data_is_declared_for_the_wheel():
    text = (ROOT / "pyproject.toml").read_text()
    assert 'tpot-train-pass-dt = "tpot.entry:train_pass_dt"' in text      # tpot.passdt.main, Ctrl-C guarded
    assert (ROOT / "tpot" / "data" / "pass_dt.json").is_file()


@pytest.mark.slow
def test_the_command_reproduces_the_shipped_model():
    rc = subprocess.run([sys.executable, "-m", "tpot.passdt", "--check", str(ROOT / "tpot" / "data" / "pass_dt.json"),
                         "--no-progress"], cwd=ROOT, capture_output=True, text=True)
    assert rc.returncode == 0, rc.stdout + rc.stderr
    assert "exactly" in rc.stdout


def test_the_command_refuses_bad_arguments(tmp_path, capsys):
    assert passdt.main(["--drills", "100", "--opps", "3", "12", "--out", str(tmp_path / "m.json")]) == 2
    assert "tpot-train-pass-dt: opponents 3..12 must lie within 0..11 with min <= max" in capsys.readouterr().err
    assert passdt.main(["--drills", "100", "--check", str(tmp_path / "none.json")]) == 2
    assert f"tpot-train-pass-dt: pass model '{tmp_path / 'none.json'}' not found" in capsys.readouterr().err
    assert passdt.main(["--drills", "5"]) == 2
    assert not (tmp_path / "m.json").exists()


def test_the_tree_in_games_tool_splits_the_kicks_it_follows(capsys):
    """tools/pass_tree_in_games.py (docs/pass-dt.md, "In games"): every followed kick is in exactly one of
    "all 8 filtered" and "others", and the first splits into opponent-at-ball or not; a kick with an
    opponent at the ball and all 8 filtered fails; the printed JSON is the returned figures."""
    sys.path.insert(0, str(ROOT / "tools"))
    try:
        import pass_tree_in_games as tool
    finally:
        sys.path.remove(str(ROOT / "tools"))
    rows = tool.play("switching", seed=300, model="default")
    all8 = [d for d in rows if d["all8"]]
    at_ball = [d for d in all8 if d["opp_at_ball"]]
    # This game (seed 300, the shipped model, players who secure a contested ball first): 266 kicks followed,
    # 18 with all 8 filtered, none of them with an opponent at the ball (before issue 29's main world: 312,
    # 55 and 46, none of which succeeded).
    assert (len(rows), len(all8), len(at_ball), sum(d["ok"] for d in at_ball)) == (266, 18, 0, 0)
    assert tool.main(["--opponent", "switching", "--games", "1", "--seed", "300"]) == 0
    res = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert res["kicks"] == len(rows)
    assert res["all8_filtered"]["share"] == round(len(all8) / len(rows), 3)
    assert abs(res["all8_filtered"]["share"] + res["others"]["share"] - 1.0) < 2e-3
    assert abs(res["all8_opponent_at_ball"]["share"] + res["all8_no_opponent_at_ball"]["share"]
               - res["all8_filtered"]["share"]) < 2e-3
