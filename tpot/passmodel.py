"""The pass model (e = dt) on disk and in memory: a binary decision tree over the 200 pass attributes.

The core evaluates the tree itself, at every decision point and for every kick target
(``tp_match_set_pass_model``; the result is ``tp_decision.dt_success``). This module owns the tree's file
format, its conversion from a fitted scikit-learn tree, and a vectorised Python evaluator that gives the
same numbers as the core (for tests and reports).

File format: JSON, never pickle, so that a model file can be read, diffed and trusted::

    {"format": "tpot-rl-pass-model", "version": 1,
     "n_attributes": 200, "attributes": ["kicker_x", ...],           # the names of ATTRIBUTE_NAMES
     "nodes": {"feature": [...], "left": [...], "right": [...],        # one entry per node, root first;
               "threshold": [...], "p_success": [...]},                # children come after their parent
     "training": {...}}                                                # how the model was made (free form)

Node k tests ``attrs[feature[k]] <= threshold[k]`` and goes to ``left[k]`` if true, else ``right[k]``;
leaves have feature = left = right = -1 and carry ``p_success``, the leaf's class probability of success
(the confidence of C4.5's leaves). Thresholds are float32 values: the attributes are float32 and the
core compares in float32.
"""

from __future__ import annotations

import functools
import importlib.resources
import json
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from . import _core, inputs
from .numbers import is_number

__all__ = ["FORMAT", "VERSION", "ATTRIBUTE_NAMES", "DEFAULT_MODEL", "load_nodes", "load_model", "save_model",
           "nodes_from_sklearn", "evaluate", "mean_path_length", "threshold_to_float32", "validate_nodes"]

FORMAT = "tpot-rl-pass-model"
VERSION = 1
DEFAULT_MODEL = "default"   # load_nodes("default"): the model shipped in tpot/data/pass_dt.json
_DEFAULT_FILE = "pass_dt.json"
_NODE_FIELDS = ("feature", "left", "right", "threshold", "p_success")


def _attribute_names() -> list[str]:
    # The layout of Players::pass_attributes (csrc/src/players/features.cpp), where each one is documented.
    names = ["kicker_x", "kicker_y", "target_x", "target_y", "kick_length", "kick_direction", "kick_off_body",
             "target_to_opp_goal", "target_to_own_goal", "kicker_to_opp_goal", "ball_conf", "stamina_fraction",
             "opps_known", "mates_known", "target_to_touch_line", "target_to_end_line"]
    block = ("dist_ball", "angle_at_ball", "dist_target", "angle_at_target", "dist_segment", "along_line",
             "interception_cycle", "conf")
    names += [f"opp{k}_{f}" for k in range(1, _core.TEAM_SIZE + 1) for f in block]
    names += [f"mate{k}_{f}" for k in range(1, _core.TEAM_SIZE) for f in block]
    names += ["opps_cone10", "opps_cone20", "opps_cone30", "mates_cone20", "opps_within5_target",
              "opps_within10_target", "mates_within5_target", "mates_within10_target", "opp_nearest_segment",
              "kick_speed", "kicks_needed", "ball_cycles_to_target", "ball_cycles_to_out", "race_margin",
              "opps_before_target", "mates_before_first_opp"]
    assert len(names) == _core.NUM_PASS_ATTRS
    return names


ATTRIBUTE_NAMES: tuple[str, ...] = tuple(_attribute_names())


# ---- thresholds ----------------------------------------------------------------------------------

def threshold_to_float32(t64: np.ndarray) -> np.ndarray:
    """The largest float32 t32 <= t64, elementwise: for every float32 x, ``x <= t32`` exactly when
    ``x <= t64``. (scikit-learn's trees compare float32 inputs with float64 thresholds.)"""
    t64 = np.asarray(t64, np.float64)
    t32 = t64.astype(np.float32)
    above = t32.astype(np.float64) > t64
    t32[above] = np.nextafter(t32[above], np.float32(-np.inf))
    return t32


# ---- validation ----------------------------------------------------------------------------------

MAX_NODES = 1_000_000        # the shipped tree has 95 nodes; a tree grown on a million drills stays far below
MAX_DEPTH = 256              # tests from the root to a leaf (the shipped tree: 9)
MAX_MODEL_BYTES = 256 << 20  # a model file of MAX_NODES nodes takes about 60 MB


def validate_nodes(nodes: np.ndarray, where: str = "pass model") -> None:
    """The core's checks (csrc/src/match.cpp, Match::set_pass_model), in Python, with ValueError; and the caps,
    MAX_NODES nodes and MAX_DEPTH tests from the root to a leaf."""
    n = len(nodes)
    if n == 0:
        raise ValueError(f"{where}: the tree has no nodes")
    if n > MAX_NODES:
        raise ValueError(f"{where}: the tree has {n} nodes, more than {MAX_NODES}")
    feature, left, right = (nodes[k].astype(np.int64) for k in ("feature", "left", "right"))
    threshold, p = nodes["threshold"], nodes["p_success"]
    k_all = np.arange(n)
    leaf = left < 0
    bad = np.flatnonzero(leaf & ((left != -1) | (right != -1)))
    first = {int(bad[0]): "leaf"} if len(bad) else {}
    checks = (
        ("p", leaf & ~(np.isfinite(p) & (p >= 0.0) & (p <= 1.0))),
        ("feature", ~leaf & ~((feature >= 0) & (feature < _core.NUM_PASS_ATTRS))),
        ("children", ~leaf & ~((k_all < left) & (left < n) & (k_all < right) & (right < n))),
        ("threshold", ~leaf & ~np.isfinite(threshold)),
    )
    for what, mask in checks:
        hits = np.flatnonzero(mask)
        if len(hits) and int(hits[0]) not in first:
            first[int(hits[0])] = what
    if first:
        k = min(first)
        what = first[k]
        if what == "leaf":
            raise ValueError(f"{where}: node {k}: a leaf must have left = right = -1 (got {left[k]}, {right[k]})")
        if what == "p":
            raise ValueError(f"{where}: node {k}: p_success {p[k]:g} outside [0, 1]")
        if what == "feature":
            raise ValueError(f"{where}: node {k}: feature {feature[k]} outside 0..{_core.NUM_PASS_ATTRS - 1}")
        if what == "children":
            raise ValueError(f"{where}: node {k}: children {left[k]}, {right[k]} must lie in {k + 1}..{n - 1}")
        raise ValueError(f"{where}: node {k}: threshold is not finite")
    frontier, depth = np.array([0]), 0        # children come after their parents: the walk ends
    while len(frontier):
        inner = frontier[~leaf[frontier]]
        if len(inner) and depth == MAX_DEPTH:
            raise ValueError(f"{where}: the tree is more than {MAX_DEPTH} tests deep")
        frontier = np.unique(np.concatenate([left[inner], right[inner]]))
        depth += 1


def _nodes_from_columns(cols: Mapping[str, Sequence], where: str) -> np.ndarray:
    if not isinstance(cols, Mapping):
        raise ValueError(f"{where}: 'nodes' must be an object of arrays {', '.join(_NODE_FIELDS)}")
    for key in _NODE_FIELDS:
        if key not in cols:
            raise ValueError(f"{where}: nodes.{key} is missing")
        if not isinstance(cols[key], list):
            raise ValueError(f"{where}: nodes.{key} must be an array")
    lengths = {key: len(cols[key]) for key in _NODE_FIELDS}
    if lengths["feature"] > MAX_NODES:
        raise ValueError(f"{where}: the tree has {lengths['feature']} nodes, more than {MAX_NODES}")
    if len(set(lengths.values())) != 1:
        raise ValueError(f"{where}: the node arrays differ in length ("
                         + ", ".join(f"{k} {v}" for k, v in lengths.items()) + ")")
    nodes = np.zeros(lengths["feature"], _core.PASS_NODE_DTYPE)
    for key in ("feature", "left", "right"):
        values = cols[key]
        if not all(isinstance(v, int) and not isinstance(v, bool) for v in values):
            raise ValueError(f"{where}: nodes.{key} must hold integers")
        if not all(is_number(v, integer=True, ctype="int32") for v in values):
            raise ValueError(f"{where}: nodes.{key} holds values beyond 32 bits")
        nodes[key] = values
    for key in ("threshold", "p_success"):
        values = cols[key]
        if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
            raise ValueError(f"{where}: nodes.{key} must hold numbers")
        if not all(isinstance(v, float) or is_number(v) for v in values):    # NaN is refused below, by name
            raise ValueError(f"{where}: nodes.{key} holds an integer beyond a float")
    threshold, p_success = (np.asarray(cols[k], np.float64) for k in ("threshold", "p_success"))
    # A threshold written with more digits than a float32 holds keeps its meaning (x <= t) when rounded down.
    with np.errstate(over="ignore"):           # beyond float32: infinite, refused below
        nodes["threshold"] = threshold_to_float32(threshold)
        nodes["p_success"] = p_success.astype(np.float32)
    validate_nodes(nodes, where)
    return nodes


# ---- files ---------------------------------------------------------------------------------------

@functools.cache
def _default_file():
    """The shipped model's file (finding the package's resources costs ~0.3 ms; it is read every time)."""
    return importlib.resources.files("tpot") / "data" / _DEFAULT_FILE


def _resolve(path_or_name: str | Path) -> tuple[str, str]:
    """(text, where) of a model file, or of the shipped default."""
    if str(path_or_name) == DEFAULT_MODEL:
        return _default_file().read_text(encoding="utf-8"), f"tpot/data/{_DEFAULT_FILE}"
    p = Path(path_or_name)
    try:
        return inputs.read_text(p, MAX_MODEL_BYTES), str(p)
    except FileNotFoundError:
        raise FileNotFoundError(f"pass model {str(p)!r} not found (give a model file written by "
                                f"tpot-train-pass-dt, or {DEFAULT_MODEL!r} for the shipped one)") from None


def load_model(path_or_name: str | Path = DEFAULT_MODEL) -> dict[str, Any]:
    """The whole model document, checked, with its nodes as a structured array (key "nodes")."""
    return _model_from_text(*_resolve(path_or_name))


def _model_from_text(text: str, where: str) -> dict[str, Any]:
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as err:
        raise ValueError(f"{where}: not a pass model: invalid JSON ({err})") from None
    except RecursionError:
        raise ValueError(f"{where}: not a pass model: JSON nested too deeply") from None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        got = doc.get("format") if isinstance(doc, dict) else type(doc).__name__
        raise ValueError(f"{where}: not a tpot-rl pass model (format is {got!r}, expected {FORMAT!r})")
    if doc.get("version") != VERSION:
        raise ValueError(f"{where}: pass-model version {doc.get('version')!r} is not supported "
                         f"(this tpot-rl reads version {VERSION})")
    if doc.get("n_attributes") != _core.NUM_PASS_ATTRS:
        raise ValueError(f"{where}: the model reads {doc.get('n_attributes')!r} attributes, the core computes "
                         f"{_core.NUM_PASS_ATTRS}")
    names = doc.get("attributes")
    if not isinstance(names, list) or len(names) != len(ATTRIBUTE_NAMES):
        raise ValueError(f"{where}: 'attributes' must list the {_core.NUM_PASS_ATTRS} attribute names")
    if names != list(ATTRIBUTE_NAMES):
        bad = next(k for k, (a, b) in enumerate(zip(names, ATTRIBUTE_NAMES)) if a != b)
        raise ValueError(f"{where}: attribute {bad} is {names[bad]!r} but the core's is {ATTRIBUTE_NAMES[bad]!r}: "
                         "the model was trained on another attribute layout; retrain it (tpot-train-pass-dt)")
    if "nodes" not in doc:
        raise ValueError(f"{where}: 'nodes' is missing")
    doc = dict(doc)
    doc["nodes"] = _nodes_from_columns(doc["nodes"], where)
    return doc


def load_nodes(path_or_name: str | Path = DEFAULT_MODEL) -> np.ndarray:
    """The tree of a model file (or of "default", the shipped model) as a structured array of
    ``_core.PASS_NODE_DTYPE``, ready for ``Match.set_pass_model``. Malformed files raise ValueError.
    A file is read every time, but text already checked is not parsed and checked again: a team with
    e = dt loads its model before every game, and the checks cost ~2.5 ms (a sixth of a learning game's
    Python)."""
    text, where = _resolve(path_or_name)
    known = _NODES_READ.get(where)
    if known is not None and known[0] == text:
        return known[1].copy()
    nodes = _model_from_text(text, where)["nodes"]
    _NODES_READ[where] = (text, nodes.copy())
    return nodes


_NODES_READ: dict[str, tuple[str, np.ndarray]] = {}   # load_nodes: where -> (the text read, its checked nodes)


def save_model(path: str | Path, nodes: np.ndarray, training: Mapping[str, Any] | None = None) -> None:
    """Writes a model file (validated first). Each float32 is written as the exact decimal of its value,
    so the file reads back bit for bit."""
    nodes = np.asarray(nodes, _core.PASS_NODE_DTYPE)
    validate_nodes(nodes, str(path))
    doc = {
        "format": FORMAT,
        "version": VERSION,
        "n_attributes": _core.NUM_PASS_ATTRS,
        "attributes": list(ATTRIBUTE_NAMES),
        "nodes": {
            "feature": nodes["feature"].tolist(),
            "left": nodes["left"].tolist(),
            "right": nodes["right"].tolist(),
            "threshold": [float(v) for v in nodes["threshold"]],
            "p_success": [float(v) for v in nodes["p_success"]],
        },
        "training": dict(training or {}),
    }
    text = json.dumps(doc, indent=1, sort_keys=False) + "\n"
    Path(path).write_text(text, encoding="utf-8")


# ---- from scikit-learn, and evaluation -------------------------------------------------------------

def nodes_from_sklearn(clf) -> np.ndarray:
    """The core's nodes of a fitted ``DecisionTreeClassifier`` on labels {0 = failure, 1 = success}.

    Leaves carry the class probability of success exactly as ``predict_proba`` computes it (the leaf's
    weighted class fractions), rounded to float32; thresholds are rounded down to float32
    (threshold_to_float32) so that the core's float32 test takes the same branch as scikit-learn's."""
    tree = clf.tree_
    classes = [int(c) for c in clf.classes_]
    if not set(classes) <= {0, 1}:
        raise ValueError(f"the tree's classes are {classes}, expected labels 0 (failure) and 1 (success)")
    n = tree.node_count
    left, right = tree.children_left.astype(np.int64), tree.children_right.astype(np.int64)
    idx = np.arange(n)
    internal = left >= 0
    if np.any(left[internal] <= idx[internal]) or np.any(right[internal] <= idx[internal]):
        raise ValueError("the tree's children do not come after their parents")
    value = tree.value[:, 0, :].astype(np.float64)
    proba = value / value.sum(axis=1, keepdims=True)
    p_success = proba[:, classes.index(1)] if 1 in classes else np.zeros(n)
    nodes = np.zeros(n, _core.PASS_NODE_DTYPE)
    nodes["feature"] = np.where(internal, tree.feature, -1)
    nodes["left"] = np.where(internal, left, -1)
    nodes["right"] = np.where(internal, right, -1)
    nodes["threshold"] = np.where(internal, threshold_to_float32(tree.threshold), np.float32(0))
    nodes["p_success"] = np.where(internal, np.float32(0), p_success.astype(np.float32))
    validate_nodes(nodes, "converted tree")
    return nodes


def evaluate(nodes: np.ndarray, attrs: np.ndarray) -> np.ndarray:
    """P(success) of each row of attrs [n, 200] (float32), as the core computes it: float32 [n]."""
    attrs = np.asarray(attrs, np.float32)
    if attrs.ndim != 2 or attrs.shape[1] != _core.NUM_PASS_ATTRS:
        raise ValueError(f"attrs must have shape (n, {_core.NUM_PASS_ATTRS}), got {attrs.shape}")
    feature, left, right = nodes["feature"], nodes["left"], nodes["right"]
    threshold = nodes["threshold"].astype(np.float32)
    at = np.zeros(len(attrs), np.int64)
    rows = np.arange(len(attrs))
    live = left[at] >= 0
    while live.any():
        r, k = rows[live], at[live]
        go_left = attrs[r, feature[k]] <= threshold[k]
        at[r] = np.where(go_left, left[k], right[k])
        live = left[at] >= 0
    return nodes["p_success"][at].astype(np.float32)


def mean_path_length(nodes: np.ndarray, attrs: np.ndarray) -> float:
    """Mean number of tests on the path from the root to the leaf, over the rows of attrs."""
    attrs = np.asarray(attrs, np.float32)
    at = np.zeros(len(attrs), np.int64)
    steps = np.zeros(len(attrs), np.int64)
    live = nodes["left"][at] >= 0
    while live.any():
        k = at[live]
        go_left = attrs[np.flatnonzero(live), nodes["feature"][k]] <= nodes["threshold"][k]
        at[live] = np.where(go_left, nodes["left"][k], nodes["right"][k])
        steps[live] += 1
        live = nodes["left"][at] >= 0
    return float(steps.mean()) if len(steps) else 0.0
