"""The learned pass-evaluation feature e = dt, made as the paper's layered learning makes it: the layer below
TPOT-RL, trained off-line on passing drills.

1. Drills (``run_drills``): the core plays passing drills (tp_drills_run, csrc/src/drills.cpp): a passer with
   the ball, teammates and opponents at random around it, everyone on the game's skills; the passer kicks
   toward a target and the label is the paper's: success (1), the ball reaches its destination or a
   teammate gets it (or it goes out and the passer's team restarts); failure (0), an opponent gets it (or
   the opponents restart); miss (2), neither (only the passer gets it back, or nothing within max_cycles).
   Each drill also says how it ended (``_core.DRILL_END_NAMES``). Drill k depends only on the seed and k,
   so chunks run in parallel processes give the same data whatever the chunking.
2. Attributes: the 200 pass attributes from the passer's own world model at the moment of the kick
   (csrc/src/players/features.cpp, names in tpot.passmodel.ATTRIBUTE_NAMES).
3. Training (``train``): misses are left out (they are neither class); scikit-learn's entropy decision
   tree plays C4.5 on the rest. Pruning is minimal cost-complexity pruning, its strength chosen on a
   validation split by the one-standard-error rule; the confidence of a prediction is its leaf's class
   probability. The report gives held-out accuracy against the majority class and against e = heur,
   with confusion matrices.
4. The model is written as JSON (tpot.passmodel) and the core evaluates it at every decision point.

    tpot-train-pass-dt                                  # the shipped model, from its seed
    tpot-train-pass-dt --out tpot/data/pass_dt.json     # ... written over the shipped file
    tpot-train-pass-dt --check tpot/data/pass_dt.json   # train and check that it is reproduced exactly
    tpot-train-pass-dt --drills 20000 --out small.json  # a smaller budget
"""

from __future__ import annotations

import argparse
import copy
import json
import math
import multiprocessing
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

import numpy as np

from . import _core
from .passmodel import ATTRIBUTE_NAMES, evaluate, load_model, mean_path_length, nodes_from_sklearn, save_model

__all__ = ["split_seed", "DrillConfig", "Drills", "TrainConfig", "TrainResult", "run_drills", "train", "format_report",
           "main"]

DEFAULT_SEED = 1998
DEFAULT_DRILLS = 100_000
DEFAULT_CHUNK = 1000
# The pruning strengths tried: cost-complexity alpha, the weighted entropy (bits times the node's share of
# the training drills) that each extra leaf of a subtree must save for the subtree to be kept.
DEFAULT_ALPHAS = (2e-5, 5e-5, 1e-4, 2e-4, 3e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2)
HEUR_THRESHOLD = 0.5   # e = heur calls a kick a success at this obstruction-free index or more (features.py)
TARGET_MODES = {"targets": 0, "mixed": 1}
# tp_drill_def.goal_label: what success means for the kick at the opponent goal (a shot in games and drills):
# a goal (as a shot), or the ball reaching the point of the goal line the shot is aimed at (as a pass).
GOAL_LABELS = {"shot": 0, "pass": 1}


def split_seed(seed: int) -> tuple[int, int]:
    """A run's one seed split into (the drills' seed, the tree's random state)."""
    drills, tree = np.random.SeedSequence(seed).generate_state(2, np.uint64)
    return int(drills), int(tree % np.uint64(2**32))


# ---- drills --------------------------------------------------------------------------------------

@dataclass(frozen=True)
class DrillConfig:
    """What the drills look like (tp_drill_def); None keeps the core's default (tp_drill_def_default)."""

    preset: str = "rcss-1998"
    seed: int = 0                              # the drills' seed (tp_drill_def.seed)
    n_mates: tuple[int, int] | None = None     # teammates besides the passer, min..max (default 1..5)
    n_opps: tuple[int, int] | None = None      # opponents, min..max (default 1..6)
    radius_m: float | None = None              # others are placed within this distance of the passer (25 m)
    warmup_cycles: int | None = None           # cycles of looking around before the kick (10)
    target_mode: str = "targets"               # "targets": a kick target; "mixed": a teammate half the time
    pressure_percent: int | None = None        # share of drills with an opponent 1.5..4.5 m from the passer (20)
    max_cycles: int | None = None              # a drill gives up this many cycles after the kick (120)
    goal_label: str = "shot"                   # the kick at the goal as the label sees it: "shot" (success: a
                                               # goal) or "pass" (success: the ball reaches the shot's aim point)

    def drill_def(self) -> _core.DrillDef:
        if self.preset not in _core.PRESETS:
            raise ValueError(f"unknown preset {self.preset!r}; choose one of {', '.join(_core.PRESETS)}")
        if self.target_mode not in TARGET_MODES:
            raise ValueError(f"unknown target mode {self.target_mode!r}; choose one of {', '.join(TARGET_MODES)}")
        d = _core.new_drill_def(self.preset)
        d.seed = _core.check_int(self.seed, "seed", 0, _core.UINT64_MAX)
        if self.n_mates is not None:
            d.n_mates_min, d.n_mates_max = (_core.check_int(v, "n_mates") for v in self.n_mates)
        if self.n_opps is not None:
            d.n_opps_min, d.n_opps_max = (_core.check_int(v, "n_opps") for v in self.n_opps)
        if self.radius_m is not None:
            d.radius = _core.check_float(self.radius_m, "radius_m")
        if self.warmup_cycles is not None:
            d.warmup_cycles = _core.check_int(self.warmup_cycles, "warmup_cycles")
        if self.pressure_percent is not None:
            d.pressure_percent = _core.check_int(self.pressure_percent, "pressure_percent")
        if self.max_cycles is not None:
            d.max_cycles = _core.check_int(self.max_cycles, "max_cycles")
        d.target_mode = TARGET_MODES[self.target_mode]
        if self.goal_label not in GOAL_LABELS:
            raise ValueError(f"unknown goal label {self.goal_label!r}; choose one of {', '.join(GOAL_LABELS)}")
        d.goal_label = GOAL_LABELS[self.goal_label]
        return d

    def describe(self) -> dict:
        """The drill def as plain data, defaults filled in (for the model's metadata)."""
        d = self.drill_def()
        return {"preset": self.preset, "seed": int(d.seed), "n_mates": [d.n_mates_min, d.n_mates_max],
                "n_opps": [d.n_opps_min, d.n_opps_max], "radius_m": round(float(d.radius), 4),
                "region_min": [round(float(v), 4) for v in d.region_min],
                "region_max": [round(float(v), 4) for v in d.region_max],
                "warmup_cycles": d.warmup_cycles, "target_mode": self.target_mode,
                "pressure_percent": d.pressure_percent,
                "reach_radius_m": d.reach_radius_x100 / 100.0, "max_cycles": int(d.max_cycles),
                "goal_label": self.goal_label}


@dataclass
class Drills:
    """Drills first..first+n-1: attributes [n, 200] float32, labels [n] (0 failure, 1 success, 2 miss),
    heur [n], cycles [n] (from the kick to the end), ends [n] (how each ended: _core.DRILL_END_NAMES)."""

    first: int
    attrs: np.ndarray
    labels: np.ndarray
    heur: np.ndarray
    cycles: np.ndarray
    ends: np.ndarray

    def __len__(self) -> int:
        return len(self.labels)

    def slice(self, lo: int, hi: int) -> "Drills":
        return Drills(self.first + lo, self.attrs[lo:hi], self.labels[lo:hi], self.heur[lo:hi], self.cycles[lo:hi],
                      self.ends[lo:hi])

    def decided(self) -> "Drills":
        """The drills that are not misses, in order (so their numbers, from `first` on, have gaps)."""
        keep = self.labels != _core.DRILL_MISS
        return Drills(self.first, self.attrs[keep], self.labels[keep], self.heur[keep], self.cycles[keep],
                      self.ends[keep])

    def end_counts(self) -> dict[str, int]:
        """Drills by how they ended, in the core's order."""
        counts = np.bincount(self.ends, minlength=len(_core.DRILL_END_NAMES))
        return {name: int(counts[k]) for k, name in enumerate(_core.DRILL_END_NAMES)}


def _drill_chunk(def_bytes: bytes, first: int, n: int):
    """A worker's share: drills first..first+n-1 (each process loads the core itself)."""
    return first, _core.run_drills(_core.DrillDef.from_buffer_copy(def_bytes), first, n)


def run_drills(config: DrillConfig | _core.DrillDef, n: int, *, first: int = 0, workers: int = 1,
               chunk: int = DEFAULT_CHUNK, progress=None) -> Drills:
    """Runs n drills, numbered first.., in `workers` processes (1: in this process), `chunk` per call.
    The result does not depend on workers or chunk. progress: a tqdm-like object with update(k), or None."""
    n = _core.check_int(n, "n", 0, 2 ** 63 - 1)
    first = _core.check_int(first, "first", 0, 2 ** 63 - 1)
    if workers < 1 or chunk < 1:
        raise ValueError(f"workers = {workers} and chunk = {chunk} must be at least 1")
    d = config.drill_def() if isinstance(config, DrillConfig) else config
    out = Drills(first, np.zeros((n, _core.NUM_PASS_ATTRS), np.float32), np.zeros(n, np.int32),
                 np.zeros(n, np.float32), np.zeros(n, np.int32), np.zeros(n, np.int32))
    pieces = [(first + lo, min(chunk, n - lo)) for lo in range(0, n, chunk)]

    def put(start, arrays):
        lo = start - first
        for dst, src in zip((out.attrs, out.labels, out.heur, out.cycles, out.ends), arrays):
            dst[lo:lo + len(src)] = src
        if progress is not None:
            progress.update(len(arrays[1]))

    if workers == 1 or len(pieces) <= 1:
        for start, k in pieces:
            put(start, _core.run_drills(d, start, k))
        return out
    def_bytes = bytes(d)
    # Workers fork where the platform can (no re-import of the caller's main script; they only call the
    # core, never BLAS, so the parent's threads do not matter); elsewhere each one spawns and loads the core.
    ctx = multiprocessing.get_context("fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn")
    with ProcessPoolExecutor(max_workers=min(workers, len(pieces)), mp_context=ctx) as pool:
        futures = [pool.submit(_drill_chunk, def_bytes, start, k) for start, k in pieces]
        for fut in as_completed(futures):
            put(*fut.result())
    return out


# ---- training ------------------------------------------------------------------------------------

@dataclass(frozen=True)
class TrainConfig:
    """How the tree is grown and pruned, and how the drills are split (by drill number, in this order:
    fit, validation, test)."""

    seed: int = DEFAULT_SEED              # the tree's random state derives from it
    test_fraction: float = 0.2            # the last drills: the held-out test set
    validation_fraction: float = 0.25     # of the rest, the last ones: choose the pruning strength
    min_samples_leaf: int = 5             # no leaf holds fewer training drills (C4.5's minimum is 2)
    alphas: tuple[float, ...] = DEFAULT_ALPHAS

    def tree_params(self) -> dict:
        return {"criterion": "entropy", "min_samples_leaf": self.min_samples_leaf,
                "random_state": split_seed(self.seed)[1]}


@dataclass
class TrainResult:
    clf: object                     # the fitted sklearn DecisionTreeClassifier (on the training drills)
    nodes: np.ndarray               # its nodes for the core (_core.PASS_NODE_DTYPE)
    report: dict                    # figures (see format_report)
    test: Drills = field(repr=False, default=None)


def _split(n: int, cfg: TrainConfig) -> tuple[int, int]:
    """(n_fit, n_train): drills [0, n_fit) fit the trees of the pruning search, [n_fit, n_train) validate
    them, [0, n_train) fit the final tree, [n_train, n) test it."""
    n_test = int(round(n * cfg.test_fraction))
    n_train = n - n_test
    n_fit = n_train - int(round(n_train * cfg.validation_fraction))
    if n_test < 1 or n_fit < 2 or n_train - n_fit < 1:
        raise ValueError(f"{n} decided drills (misses left out) are too few to split into fit, validation and "
                         "test sets")
    return n_fit, n_train


def _pruned(full, alpha: float, X, y, params):
    """The tree that fitting with ccp_alpha = alpha gives: scikit-learn grows the full tree, then prunes it
    (BaseDecisionTree._prune_tree), so pruning a copy of one full tree gives every alpha's tree at the
    cost of one fit. Falls back to a refit where that private step is not there."""
    from sklearn.tree import DecisionTreeClassifier
    if hasattr(full, "_prune_tree"):
        c = copy.deepcopy(full)
        c.ccp_alpha = alpha
        c._prune_tree()
        return c
    return DecisionTreeClassifier(ccp_alpha=alpha, **params).fit(X, y)


def _confusion(actual: np.ndarray, predicted: np.ndarray) -> list[list[int]]:
    """[[failure predicted failure, failure predicted success], [success predicted failure, success ...]]."""
    return [[int(np.sum((actual == a) & (predicted == p))) for p in (0, 1)] for a in (0, 1)]


def _calibration(p: np.ndarray, actual: np.ndarray, bins: int = 5) -> list[dict]:
    out = []
    edges = np.linspace(0.0, 1.0, bins + 1)
    for k in range(bins):
        lo, hi = edges[k], edges[k + 1]
        sel = (p >= lo) & ((p < hi) if k < bins - 1 else (p <= hi))
        n = int(sel.sum())
        out.append({"p_from": round(float(lo), 3), "p_to": round(float(hi), 3), "drills": n,
                    "success_rate": round(float(actual[sel].mean()), 4) if n else None})
    return out


def train(drills: Drills, cfg: TrainConfig = TrainConfig(), progress=None) -> TrainResult:
    """Fits and prunes the tree on the drills and reports on the held-out ones (see the module docstring).
    Misses are neither success nor failure: they are counted and left out before the split."""
    from sklearn.tree import DecisionTreeClassifier
    import sklearn

    ran, drills = drills, drills.decided()
    X, y = drills.attrs, drills.labels
    if not np.all(np.isfinite(X)):
        raise ValueError("the drills' attributes hold non-finite values")
    n = len(drills)
    n_fit, n_train = _split(n, cfg)
    params = cfg.tree_params()
    t0 = time.perf_counter()

    # The pruning strength: the full tree on the fit drills, pruned at each alpha, scored on validation.
    full = DecisionTreeClassifier(**params).fit(X[:n_fit], y[:n_fit])
    if progress is not None:
        progress.update(1)
    X_val, y_val = X[n_fit:n_train], y[n_fit:n_train]
    grid = []
    for alpha in cfg.alphas:
        c = _pruned(full, alpha, X[:n_fit], y[:n_fit], params)
        grid.append({"alpha": alpha, "leaves": int(c.get_n_leaves()),
                     "validation_accuracy": float(c.score(X_val, y_val))})
        if progress is not None:
            progress.update(1)
    best = max(g["validation_accuracy"] for g in grid)
    se = math.sqrt(best * (1 - best) / len(y_val))
    # One-standard-error rule: the strongest pruning whose accuracy is within one standard error of the best.
    chosen = max((g for g in grid if g["validation_accuracy"] >= best - se), key=lambda g: g["alpha"])
    alpha = chosen["alpha"]

    # The model: a plain fit on all training drills at that strength.
    clf = DecisionTreeClassifier(ccp_alpha=alpha, **params).fit(X[:n_train], y[:n_train])
    if progress is not None:
        progress.update(1)
    train_seconds = time.perf_counter() - t0
    nodes = nodes_from_sklearn(clf)

    test = drills.slice(n_train, n)
    p = evaluate(nodes, test.attrs)
    pred = (p >= 0.5).astype(np.int32)
    majority = int(np.mean(y[:n_train]) >= 0.5)
    heur_pred = (test.heur >= HEUR_THRESHOLD).astype(np.int32)
    acc = lambda pr: round(float(np.mean(pr == test.labels)), 4)  # noqa: E731
    order = np.argsort(-clf.feature_importances_, kind="stable")[:10]
    report = {
        "drills": len(ran), "first_drill": ran.first, "misses": len(ran) - n, "ends": ran.end_counts(),
        "decided_drills": n, "fit_drills": n_fit, "validation_drills": n_train - n_fit,
        "train_drills": n_train, "test_drills": n - n_train,
        "success_rate_train": round(float(np.mean(y[:n_train])), 4),
        "success_rate_test": round(float(np.mean(test.labels)), 4),
        "pruning": {"rule": "one standard error", "grid": grid, "best_validation_accuracy": best,
                    "standard_error": round(se, 5), "alpha": alpha},
        "tree": {"nodes": int(clf.tree_.node_count), "leaves": int(clf.get_n_leaves()),
                 "depth": int(clf.get_depth()),
                 "mean_tests_per_evaluation": round(mean_path_length(nodes, test.attrs), 2)},
        "test_accuracy": {"dt": acc(pred), "majority": acc(np.full_like(pred, majority)), "heur": acc(heur_pred)},
        "majority_class": "success" if majority else "failure",
        "heur_threshold": HEUR_THRESHOLD,
        "confusion": {"rows": "actual failure, success", "columns": "predicted failure, success",
                      "dt": _confusion(test.labels, pred), "heur": _confusion(test.labels, heur_pred)},
        "calibration": _calibration(p, test.labels),
        "top_attributes": [{"attribute": ATTRIBUTE_NAMES[k], "importance": round(float(clf.feature_importances_[k]), 4)}
                           for k in order if clf.feature_importances_[k] > 0],
        "tree_params": {**params, "ccp_alpha": alpha},
        "sklearn": sklearn.__version__,
        "train_seconds": round(train_seconds, 2),
    }
    return TrainResult(clf, nodes, report, test)


def format_report(report: dict) -> str:
    """The report as text (what the command prints)."""
    a = report["test_accuracy"]
    cd, ch = report["confusion"]["dt"], report["confusion"]["heur"]
    t = report["tree"]
    lines = [
        f"drills: {report['drills']}, of which {report['misses']} misses left out; decided "
        f"{report['decided_drills']} (train {report['train_drills']}, of which validation "
        f"{report['validation_drills']}; test {report['test_drills']}); success rate "
        f"{report['success_rate_train']:.3f} train, {report['success_rate_test']:.3f} test",
        "how the drills ended: " + ", ".join(f"{k} {v}" for k, v in report["ends"].items()),
        "pruning (cost-complexity alpha: leaves, validation accuracy): " + ", ".join(
            f"{g['alpha']:g}: {g['leaves']}, {g['validation_accuracy']:.4f}" for g in report["pruning"]["grid"]),
        f"chosen alpha {report['pruning']['alpha']:g} (one-standard-error rule, SE "
        f"{report['pruning']['standard_error']:.4f}); tree: {t['nodes']} nodes, {t['leaves']} leaves, depth "
        f"{t['depth']}, {t['mean_tests_per_evaluation']} tests per evaluation",
        f"held-out accuracy: dt {a['dt']:.4f}   majority ({report['majority_class']}) {a['majority']:.4f}   "
        f"heur (index >= {report['heur_threshold']}) {a['heur']:.4f}",
        "confusion (rows actual, columns predicted: failure, success):",
        f"  dt    failure {cd[0][0]:7d} {cd[0][1]:7d}    heur  failure {ch[0][0]:7d} {ch[0][1]:7d}",
        f"        success {cd[1][0]:7d} {cd[1][1]:7d}          success {ch[1][0]:7d} {ch[1][1]:7d}",
        "confidence calibration (P(success) bin: drills, actual success rate): " + ", ".join(
            f"[{c['p_from']:.1f}, {c['p_to']:.1f}]: {c['drills']}, "
            + ("-" if c["success_rate"] is None else f"{c['success_rate']:.3f}") for c in report["calibration"]),
        "most important attributes: " + ", ".join(
            f"{x['attribute']} {x['importance']:.3f}" for x in report["top_attributes"][:6]),
    ]
    return "\n".join(lines)


# ---- the command ---------------------------------------------------------------------------------

def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="tpot-train-pass-dt", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="With the defaults this reproduces the shipped model, tpot/data/pass_dt.json.")
    ap.add_argument("--drills", type=int, default=DEFAULT_DRILLS, help=f"drills to run (default {DEFAULT_DRILLS})")
    ap.add_argument("--seed", type=int, default=DEFAULT_SEED, help=f"seed of drills and tree (default {DEFAULT_SEED})")
    ap.add_argument("--preset", default="rcss-1998", choices=sorted(_core.PRESETS), help="server parameters")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="drill processes (default: all cores)")
    ap.add_argument("--chunk", type=int, default=DEFAULT_CHUNK, help=f"drills per core call (default {DEFAULT_CHUNK})")
    ap.add_argument("--mates", type=int, nargs=2, metavar=("MIN", "MAX"), help="teammates besides the passer (1 5)")
    ap.add_argument("--opps", type=int, nargs=2, metavar=("MIN", "MAX"), help="opponents (1 6)")
    ap.add_argument("--radius", type=float, help="m: others are placed this close to the passer (25)")
    ap.add_argument("--warmup-cycles", type=int, help="cycles of looking around before the kick (10)")
    ap.add_argument("--pressure", type=int, metavar="PERCENT",
                    help="share of drills in which an opponent presses the passer from 1.5..4.5 m (20)")
    ap.add_argument("--max-cycles", type=int, help="a drill gives up this many cycles after the kick (120)")
    ap.add_argument("--target-mode", choices=sorted(TARGET_MODES), default="targets",
                    help="kick targets only, or a teammate half the time")
    ap.add_argument("--goal-label", choices=sorted(GOAL_LABELS), default="shot",
                    help="the kick at the goal succeeds when it scores (shot, default) or reaches its aim (pass)")
    ap.add_argument("--min-samples-leaf", type=int, default=TrainConfig.min_samples_leaf)
    ap.add_argument("--out", default="pass_dt.json", help="model file to write (default ./pass_dt.json)")
    ap.add_argument("--report", help="report file (default: the model's name with .report.json)")
    ap.add_argument("--check", metavar="MODEL", help="do not write: check that training reproduces MODEL's tree")
    ap.add_argument("--no-progress", action="store_true", help="no progress bars")
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    from tqdm import tqdm

    if args.drills < 10:
        print("tpot-train-pass-dt: --drills must be at least 10", file=sys.stderr)
        return 2
    drill_cfg = DrillConfig(preset=args.preset, seed=split_seed(args.seed)[0],
                            n_mates=tuple(args.mates) if args.mates else None,
                            n_opps=tuple(args.opps) if args.opps else None, radius_m=args.radius,
                            warmup_cycles=args.warmup_cycles, target_mode=args.target_mode,
                            pressure_percent=args.pressure, max_cycles=args.max_cycles,
                            goal_label=args.goal_label)
    train_cfg = TrainConfig(seed=args.seed, min_samples_leaf=args.min_samples_leaf)
    try:
        drill_def = drill_cfg.drill_def()
        _core.run_drills(drill_def, 0, 0)   # the core checks the def before any process starts
        ref = load_model(args.check)["nodes"] if args.check else None
    except (ValueError, FileNotFoundError, _core.CoreError) as err:
        print(f"tpot-train-pass-dt: {err}", file=sys.stderr)
        return 2

    t0 = time.perf_counter()
    with tqdm(total=args.drills, unit="drill", desc="drills", disable=args.no_progress, file=sys.stderr) as bar:
        drills = run_drills(drill_def, args.drills, workers=args.workers, chunk=args.chunk, progress=bar)
    drill_seconds = time.perf_counter() - t0
    with tqdm(total=len(train_cfg.alphas) + 2, unit="step", desc="training", disable=args.no_progress,
              file=sys.stderr) as bar:
        result = train(drills, train_cfg, progress=bar)
    report = dict(result.report)
    report["drill_seconds"] = round(drill_seconds, 2)
    report["drills_per_s"] = round(args.drills / drill_seconds, 1)
    report["workers"] = args.workers
    print(format_report(report))
    print(f"time: drills {drill_seconds:.1f} s ({report['drills_per_s']:.0f}/s on {args.workers} processes), "
          f"training {report['train_seconds']:.1f} s")

    training = {
        "seed": args.seed, "drills": args.drills, "drill_def": drill_cfg.describe(),
        "tree_params": report["tree_params"], "sklearn": report["sklearn"], "tpot": _core.version(),
        "misses": report["misses"], "ends": report["ends"],
        "split": {k: report[k] for k in ("fit_drills", "validation_drills", "train_drills", "test_drills")},
        "test_accuracy": report["test_accuracy"], "confusion": report["confusion"],
    }
    if args.check:
        same = len(ref) == len(result.nodes) and all(np.array_equal(ref[f], result.nodes[f]) for f in ref.dtype.names)
        if same:
            print(f"reproduces {args.check} exactly ({len(ref)} nodes)")
            return 0
        print(f"does NOT reproduce {args.check}: {len(result.nodes)} nodes trained, {len(ref)} in the file")
        return 1
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    save_model(out, result.nodes, training)
    report_path = Path(args.report) if args.report else out.with_suffix(".report.json")
    report_path.write_text(json.dumps(report, indent=1) + "\n", encoding="utf-8")
    print(f"wrote {out} and {report_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
