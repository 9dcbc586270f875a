#!/usr/bin/env python3
"""Regenerates docs/reproduction.md: the paper's Figure 2(a), Figure 2(b) and learning statistics beside
ours, the baselines, and the sensitivity runs, with their plots.

    python tools/reproduce.py                  # everything (about 7 minutes on 2 idle cores)
    python tools/reproduce.py --jobs 2 --out out/reproduction
    python tools/reproduce.py --leagues-at-once 1   # one league after another (their wall times apart)
    python tools/reproduce.py --report-only    # rewrite the document from finished results

Each league runs with tpot-tournament into OUT/NAME and is resumed if it was interrupted, so the command
can be run again after a stop. The numbers in the document come only from those results folders. Two
leagues play at a time (--leagues-at-once), Fig. 2(a) and 2(b) first, so that one league's last runs do
not leave the other workers idle; the results are the same whatever --jobs and --leagues-at-once are.
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tpot.league.results import ResultsError, load_manifest, load_results  # noqa: E402

REPEATS_FIG = 5
# name, league file, --set overrides
LEAGUES = [
    ("fig2a", "tournaments/paper-fig2a.yaml", [f"repeats={REPEATS_FIG}"]),
    ("fig2b", "tournaments/paper-fig2b.yaml", [f"repeats={REPEATS_FIG}"]),
    ("baselines", "tournaments/baselines.yaml", []),
    ("sens-r-o", "tournaments/sensitivity/r-o-goals-only.yaml", []),
    ("sens-switching", "tournaments/sensitivity/switching-interval.yaml", []),
    ("sens-actions", "tournaments/sensitivity/actions-16.yaml", []),
    ("sens-formation", "tournaments/sensitivity/formation-442.yaml", []),
    ("sens-empty-heur", "tournaments/sensitivity/empty-and-heur.yaml", []),
    ("sens-pass-model", "tournaments/sensitivity/pass-model-drills.yaml", None),   # needs its model first
]
PAPER_2B = {"tpot-u1": (127, 139), "tpot-dt-w1": (172, 113), "tpot-dt-wu": None, "tpot-rand-w2": None,
            "tpot-heur": None}
LABEL_2B = {"tpot-u1": "2(b.1) \\|U\\| = 1", "tpot-dt-w1": "2(b.2) e = DT, \\|W\\| = 1",
            "tpot-dt-wu": "2(b.3) e = DT, W = U", "tpot-rand-w2": "2(b.4) e = rand, \\|W\\| = 2",
            "tpot-heur": "2(b.5) e = heur"}
PAPER_2B_TEXT = {"tpot-u1": "loses 127-139", "tpot-dt-w1": "wins 172-113",
                 "tpot-dt-wu": "between (b.1) and (b.2)", "tpot-rand-w2": "noticeably worse than DT",
                 "tpot-heur": "worse than DT"}


_PRINT = threading.Lock()     # two leagues' threads print whole lines


def say(line: str) -> None:
    with _PRINT:
        sys.stdout.write(line + "\n")
        sys.stdout.flush()


def run(cmd: list[str], log: Path) -> None:
    say("+ " + " ".join(cmd))
    with open(log, "a", encoding="utf-8") as f:
        r = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT, cwd=ROOT)
    if r.returncode != 0:
        sys.exit(f"reproduce: {' '.join(cmd)} failed (exit {r.returncode}); see {log}")


def league_done(out: Path) -> bool:
    try:
        return load_manifest(out).get("status") == "complete"
    except ResultsError:
        return False


def play(name: str, file: str, sets: list[str], out_root: Path, jobs: int) -> Path:
    out = out_root / name
    if league_done(out):
        say(f"= {name}: finished already ({out})")
        return out
    cmd = [sys.executable, "-m", "tpot.league.cli", file, "--out", str(out), "--jobs", str(jobs), "--no-progress"]
    for s in sets:
        cmd += ["--set", s]
    if (out / "manifest.json").is_file():
        cmd.append("--resume")
    t0 = time.time()
    run(cmd, out_root / f"{name}.log")
    WALL[name] = time.time() - t0
    say(f"= {name}: {WALL[name] / 60:.1f} minutes")
    return out


WALL: dict[str, float] = {}   # seconds each league played in this call (a finished one plays nothing)


# ---- statistics ----------------------------------------------------------------------------------

def by_run(games, team, phase):
    runs = {}
    for g in games:
        if g["phase"] != phase or team not in (g["home"], g["away"]):
            continue
        runs.setdefault(g["run"], []).append(g)
    return [sorted(v, key=lambda g: g["game"]) for _, v in sorted(runs.items())]


def side_of(g, team):
    return "home" if g["home"] == team else "away"


def goals(g, team):
    s = side_of(g, team)
    o = "away" if s == "home" else "home"
    return g[f"{s}_goals"], g[f"{o}_goals"]


def scores(games, team, phase):
    """(for, against) summed over each run's games of the phase."""
    out = []
    for rg in by_run(games, team, phase):
        f = sum(goals(g, team)[0] for g in rg)
        a = sum(goals(g, team)[1] for g in rg)
        out.append((f, a))
    return out


def learner_stats(games, team, phase):
    """Summed learner statistics of a team in a phase (over all its runs)."""
    acc = None
    n_games = 0
    for g in games:
        if g["phase"] != phase or team not in (g["home"], g["away"]):
            continue
        s = g["stats"][side_of(g, team)]
        if not s:
            return None
        n_games += 1
        if acc is None:
            acc = {"decisions": 0, "reinforcements": 0, "all_filtered": 0,
                   "available": np.zeros(len(s["available"])), "chosen": np.zeros(len(s["chosen"])),
                   "filtered": np.zeros(len(s["filtered"])), "forward": s.get("forward_actions", [0, 1, 2])}
        for k in ("decisions", "reinforcements", "all_filtered"):
            acc[k] += s[k]
        for k in ("available", "chosen", "filtered"):
            acc[k] += np.asarray(s[k])
    if acc is None:
        return None
    acc["games"] = n_games
    fwd = acc["forward"]
    acc["forward_share"] = acc["chosen"][fwd].sum() / max(1.0, acc["available"][fwd].sum())
    acc["filtered_share"] = acc["filtered"].sum() / max(1.0, len(acc["filtered"]) * acc["decisions"])
    return acc


def mean_sd(vals):
    if not vals:
        return float("nan"), float("nan")
    m = statistics.mean(vals)
    sd = statistics.stdev(vals) if len(vals) > 1 else 0.0
    return m, sd


def fmt_scores(sc):
    f = [x[0] for x in sc]
    a = [x[1] for x in sc]
    (mf, sf), (ma, sa) = mean_sd(f), mean_sd(a)
    per = ", ".join(f"{x}-{y}" for x, y in sc)
    return f"{mf:.1f} ± {sf:.1f} – {ma:.1f} ± {sa:.1f}", per


def diff_stats(sc):
    d = [f - a for f, a in sc]
    return mean_sd(d)


# Student's t quantile t(0.975, df) for df = 1..30, for 95 % intervals over a handful of runs.
_T975 = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145,
         2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048,
         2.045, 2.042)


def t975(df: int) -> float:
    return _T975[min(df, len(_T975)) - 1] if df >= 1 else float("nan")


def ci95(vals):
    """Mean and the half-width of its 95 % t interval."""
    m, sd = mean_sd(vals)
    n = len(vals)
    return m, (t975(n - 1) * sd / n ** 0.5 if n > 1 else float("nan"))


def welch_ci95(a, b):
    """Mean of a minus mean of b and the half-width of Welch's 95 % interval for it."""
    (ma, sa), (mb, sb) = mean_sd(a), mean_sd(b)
    va, vb = sa * sa / len(a), sb * sb / len(b)
    se = (va + vb) ** 0.5
    if se == 0:
        return ma - mb, 0.0
    df = (va + vb) ** 2 / ((va * va / (len(a) - 1) if len(a) > 1 else 0) + (vb * vb / (len(b) - 1) if len(b) > 1 else 0))
    return ma - mb, t975(max(1, int(df))) * se


def verdict(m, h, sign=1):
    """'holds' when the 95 % interval lies on the claimed side of 0, 'reversed' on the other, else 'not shown'."""
    lo, hi = m - h, m + h
    if sign * lo > 0 and sign * hi > 0:
        return "holds"
    if sign * lo < 0 and sign * hi < 0:
        return "reversed"
    return "not shown (the interval contains 0)"


# ---- the document ----------------------------------------------------------------------------------

def copy_plots(src: Path, dst_dir: Path, prefix: str, keep: tuple[str, ...]) -> list[str]:
    dst_dir.mkdir(parents=True, exist_ok=True)
    names = []
    for p in sorted((src / "plots").glob("*.png")):
        if p.stem not in keep:
            continue
        name = f"{prefix}-{p.name}"
        shutil.copyfile(p, dst_dir / name)
        names.append(name)
    return names


def report(out_root: Path, doc_path: Path) -> None:
    img_dir = doc_path.parent / "img" / "reproduction"
    R = {name: out_root / name for name, _, _ in LEAGUES}
    res = {name: load_results(path) for name, path in R.items()}
    lines = []
    w = lines.append

    # Fig. 2(a)
    a_games = res["fig2a"]
    a_sc = scores(a_games, "tpot-u1", "training")
    a_st = learner_stats(a_games, "tpot-u1", "training")
    n_a = len(by_run(a_games, "tpot-u1", "training")[0])
    reinf_pg = a_st["reinforcements"] / (11 * a_st["games"])
    tried = a_st["reinforcements"] / 11 / len(a_sc) / 8    # as the paper: 1490 / 8 = 186.3
    first40 = [sum(goals(g, "tpot-u1")[0] - goals(g, "tpot-u1")[1] for g in rg[:40]) for rg in
               by_run(a_games, "tpot-u1", "training")]
    last40 = [sum(goals(g, "tpot-u1")[0] - goals(g, "tpot-u1")[1] for g in rg[-40:]) for rg in
              by_run(a_games, "tpot-u1", "training")]

    # Fig. 2(b)
    b_games = res["fig2b"]
    b_rows = {t: scores(b_games, t, "evaluation") for t in LABEL_2B}
    dt = learner_stats(b_games, "tpot-dt-w1", "evaluation")
    dt_train = learner_stats(b_games, "tpot-dt-w1", "training")
    heur = learner_stats(b_games, "tpot-heur", "evaluation")

    # plots
    for name in ("fig2a", "fig2b", "baselines"):
        for tool in ("plot_cumulative_goals.py", "plot_scores.py"):
            if name == "fig2a" and tool == "plot_scores.py":
                continue
            subprocess.run([sys.executable, str(ROOT / "tools" / tool), str(R[name]), "--formats", "png"],
                           check=True, cwd=ROOT, stdout=subprocess.DEVNULL)
    subprocess.run([sys.executable, str(ROOT / "tools" / "plot_learning.py"), str(R["fig2b"]), "--formats", "png"],
                   check=True, cwd=ROOT, stdout=subprocess.DEVNULL)
    if img_dir.exists():
        shutil.rmtree(img_dir)
    copy_plots(R["fig2a"], img_dir, "fig2a", ("cumulative-goals",))
    copy_plots(R["fig2b"], img_dir, "fig2b", ("scores", "cumulative-goals", "actions-r001-tpot-dt-w1",
                                              "q-r001-tpot-dt-w1", "actions-r004-tpot-heur"))
    copy_plots(R["baselines"], img_dir, "baselines", ("cumulative-goals", "scores"))

    w("# Reproducing the paper")
    w("")
    w("Stone & Veloso, *Team-Partitioned, Opaque-Transition Reinforcement Learning* (RoboCup-98): Figure 2(a),")
    w("Figure 2(b) and the learning statistics of section 4, beside what this implementation gives. Every")
    w("number below comes from the results folders written by `python tools/reproduce.py` (see the end).")
    w("")
    w("## Summary")
    w("")
    w("| | paper | here (mean ± sd over repeats) |")
    w("|---|---|---|")
    w(f"| Fig. 2(a): \\|U\\| = 1 vs the random team, 160 games | \"vastly outperform[s]\" | "
      f"{fmt_scores(a_sc)[0]} over 160 games ({len(a_sc)} runs) |")
    for t, label in LABEL_2B.items():
        paper = f"{PAPER_2B[t][0]}-{PAPER_2B[t][1]}" if PAPER_2B[t] else PAPER_2B_TEXT[t]
        w(f"| Fig. {label}, 40 test games vs switching | {paper} | {fmt_scores(b_rows[t])[0]} |")
    w(f"| Fig. 2(b), goals a test game, pooled | about 7 | "
      f"{sum(f + a for t in LABEL_2B for f, a in b_rows[t]) / max(1, sum(len(b_rows[t]) * 40 for t in LABEL_2B)):.2f} |")
    w(f"| reinforcements per player per game (Fig. 2(a) run) | 9.3 | {reinf_pg:.1f} |")
    w(f"| each action tried, per player, over 160 games | 186.3 | {tried:.1f} |")
    w(f"| forward actions chosen when available (e = DT, \\|W\\| = 1, test) | 64.6 % | {100 * dt['forward_share']:.1f} % |")
    w(f"| action options filtered out (e = DT, \\|W\\| = 1, test) | 39.6 % | {100 * dt['filtered_share']:.1f} % |")
    w(f"| all 8 filtered out (e = DT, \\|W\\| = 1, test) | 0 of 10,400 | {dt['all_filtered']} of {dt['decisions']} "
      f"({100 * dt['all_filtered'] / max(1, dt['decisions']):.1f} %) |")
    w("")
    w("## Figure 2(a): learning against the randomly passing team")
    w("")
    w(f"TPOT-RL with \\|U\\| = 1 (`tournaments/paper-fig2a.yaml`), {len(a_sc)} independent runs of {n_a} "
      "ten-minute games each, the paper's exploration schedule (1 → .5 at game 40 → .1 at 80 → .01 from 120).")
    w("")
    w("![Fig. 2(a)](img/reproduction/fig2a-cumulative-goals.png)")
    w("")
    w(f"- Cumulative score after 160 games, per run: {fmt_scores(a_sc)[1]}.")
    w(f"- Goal difference over the first 40 games (mostly random play): {mean_sd(first40)[0]:.1f} ± "
      f"{mean_sd(first40)[1]:.1f}; over the last 40: {mean_sd(last40)[0]:.1f} ± {mean_sd(last40)[1]:.1f}.")
    w(f"- {a_st['reinforcements'] / 11 / len(a_sc):.0f} action-reinforcement pairs per player per run "
      f"(paper: 1490), {reinf_pg:.1f} per game (paper: 9.3); each of the 8 actions was tried {tried:.1f} times "
      "per player per run (paper: 186.3).")
    w("")
    w("## Figure 2(b): against the switching team")
    w("")
    w(f"Five configurations (`tournaments/paper-fig2b.yaml`), each {REPEATS_FIG} independent runs of 160 "
      "training games followed by 40 test games with learning frozen; the score is the cumulative score of "
      "the 40 test games.")
    w("")
    w("![Fig. 2(b)](img/reproduction/fig2b-scores.png)")
    w("")
    w("| configuration | paper | here: mean ± sd | goal difference | per run |")
    w("|---|---|---|---|---|")
    for t, label in LABEL_2B.items():
        paper = f"{PAPER_2B[t][0]}-{PAPER_2B[t][1]}" if PAPER_2B[t] else PAPER_2B_TEXT[t]
        m, per = fmt_scores(b_rows[t])
        dm, dsd = diff_stats(b_rows[t])
        w(f"| {label[2:]} | {paper} | {m} | {dm:+.1f} ± {dsd:.1f} | {per} |")
    w("")
    w("Goal difference per run: mean and 95 % interval (Student's t over the runs):")
    w("")
    w("| configuration | goal difference, mean [95 % interval] |")
    w("|---|---|")
    diffs = {t: [f - a for f, a in b_rows[t]] for t in LABEL_2B}
    for t, label in LABEL_2B.items():
        m, h = ci95(diffs[t])
        w(f"| {label[2:]} | {m:+.1f} [{m - h:+.1f}, {m + h:+.1f}] |")
    w("")
    w("### The paper's claims, one by one")
    w("")
    w("Each claim compares goal differences over the 40 test games, per run; the interval is Welch's 95 % "
      "interval of the difference of the means (a claim against the switching team: Student's interval of "
      "the mean). *holds*: the interval lies on the paper's side of 0; *reversed*: on the other side.")
    w("")
    w("| claim (paper) | difference, mean [95 % interval] | here |")
    w("|---|---|---|")
    claims = [
        ("e = DT, \\|W\\| = 1 beats \\|U\\| = 1 (172-113 against 127-139)", "tpot-dt-w1", "tpot-u1"),
        ("e = DT, \\|W\\| = 1 beats e = rand, \\|W\\| = 2 (\"noticeably worse than DT\")", "tpot-dt-w1", "tpot-rand-w2"),
        ("e = DT, \\|W\\| = 1 beats e = heur (\"worse than DT\")", "tpot-dt-w1", "tpot-heur"),
        ("e = DT, \\|W\\| = 1 beats e = DT, W = U (\"when \\|W\\| = 1 performance is better\")", "tpot-dt-w1", "tpot-dt-wu"),
        ("e = DT, W = U beats \\|U\\| = 1 (\"the DT also helps learning when W = U\")", "tpot-dt-wu", "tpot-u1"),
    ]
    for text, a_t, b_t in claims:
        m, h = welch_ci95(diffs[a_t], diffs[b_t])
        w(f"| {text} | {m:+.1f} [{m - h:+.1f}, {m + h:+.1f}] | {verdict(m, h)} |")
    for text, t, sign in (("\\|U\\| = 1 loses to the switching team (127-139)", "tpot-u1", -1),
                          ("e = DT, \\|W\\| = 1 beats the switching team (172-113)", "tpot-dt-w1", 1)):
        m, h = ci95(diffs[t])
        w(f"| {text} | {m:+.1f} [{m - h:+.1f}, {m + h:+.1f}] | {verdict(m, h, sign)} |")
    w("")
    test_goals = sum(f + a for t in LABEL_2B for f, a in b_rows[t])
    test_games = sum(len(rg) for t in LABEL_2B for rg in by_run(b_games, t, "evaluation"))
    w("### The environment statistics (issue 14's calibration, docs/fidelity.md)")
    w("")
    w("| statistic | paper | here |")
    w("|---|---|---|")
    w(f"| goals a test game, pooled over the five configurations | about 7 ((172 + 113) / 40 = 7.1) | "
      f"{test_goals / max(1, test_games):.2f} ({test_games} games) |")
    w(f"| e = DT, \\|W\\| = 1, training: options filtered / decisions with all 8 filtered | 39.6 % / 0 of 10,400 | "
      f"{100 * dt_train['filtered_share']:.1f} % / {100 * dt_train['all_filtered'] / max(1, dt_train['decisions']):.1f} % |")
    w(f"| reinforcements per player per game (Fig. 2(a)) | 9.3 | {reinf_pg:.1f} |")
    w(f"| actions per team per game (e = DT, \\|W\\| = 1, test) | 260 | {dt['decisions'] / dt['games']:.0f} |")
    w(f"| forward share (e = DT, \\|W\\| = 1, test) | 64.6 % | {100 * dt['forward_share']:.1f} % |")
    w("")
    w("## Learning statistics (e = DT, \\|W\\| = 1)")
    w("")
    w("| | paper | here, training | here, test |")
    w("|---|---|---|---|")
    w(f"| forward actions chosen when available after filtering | 64.6 % (6437/9967) | "
      f"{100 * dt_train['forward_share']:.1f} % | {100 * dt['forward_share']:.1f} % "
      f"({int(dt['chosen'][dt['forward']].sum())}/{int(dt['available'][dt['forward']].sum())}) |")
    w(f"| action options filtered out | 39.6 % | {100 * dt_train['filtered_share']:.1f} % | "
      f"{100 * dt['filtered_share']:.1f} % |")
    w(f"| decisions with all 8 filtered out | 0 of 10,400 | {dt_train['all_filtered']} of {dt_train['decisions']} | "
      f"{dt['all_filtered']} of {dt['decisions']} |")
    w(f"| actions per game (the team) | 260 (10,400 / 40) | {dt_train['decisions'] / dt_train['games']:.0f} | "
      f"{dt['decisions'] / dt['games']:.0f} |")
    if heur:
        w(f"| the same for e = heur (test): forward / filtered / all filtered | | | "
          f"{100 * heur['forward_share']:.1f} % / {100 * heur['filtered_share']:.1f} % / {heur['all_filtered']} of "
          f"{heur['decisions']} |")
    w("")
    w("![Actions of e = DT, |W| = 1 in run r001](img/reproduction/fig2b-actions-r001-tpot-dt-w1.png)")
    w("")
    w("![Q-values of e = DT, |W| = 1 in run r001](img/reproduction/fig2b-q-r001-tpot-dt-w1.png)")
    w("")
    w("![Actions of e = heur in run r004](img/reproduction/fig2b-actions-r004-tpot-heur.png)")
    w("")

    # baselines
    bl = res["baselines"]
    w("## TPOT-RL against the usual approach")
    w("")
    w("`tournaments/baselines.yaml`: independent Q-learning bootstrapping from the next state on a coarse grid "
      "(the \"typical RL\" of the paper's section 5) and a hand-coded always-forward team, beside TPOT-RL, "
      "each against the switching team, 3 runs of 160 + 40 games.")
    w("")
    w("![baselines](img/reproduction/baselines-cumulative-goals.png)")
    w("")
    w("| team | training, 160 games | test, 40 games |")
    w("|---|---|---|")
    for t in ("tpot-u1", "tpot-dt-w1", "iql", "forward"):
        w(f"| {t} | {fmt_scores(scores(bl, t, 'training'))[0]} | {fmt_scores(scores(bl, t, 'evaluation'))[0]} |")
    w("")

    # sensitivity
    w("## Sensitivity to our reconstructions")
    w("")
    w("Each row changes one thing that [docs/reconstructions.md](reconstructions.md) lists as a reconstruction "
      "(or a choice of ours), 3 runs of 160 + 40 games against the switching team; the reference is Fig. 2(b) "
      "above.")
    w("")
    w("| reconstruction | variant | team | test score, mean ± sd | goal difference | reference |")
    w("|---|---|---|---|---|---|")
    ref = {t: diff_stats(b_rows[t]) for t in LABEL_2B}
    sens = [
        ("r_o table (Fig. 1(b))", "only goals count when the ball goes out", "sens-r-o", ["tpot-u1", "tpot-dt-w1"]),
        ("switching schedule", "changes side every 1000 cycles, not each half", "sens-switching",
         ["tpot-u1", "tpot-dt-w1"]),
        ("action set (Fig. 1(a))", "16 kick targets instead of 8", "sens-actions", ["tpot-u1", "tpot-dt-w1"]),
        ("formation", "the learners in a 4-4-2", "sens-formation", ["tpot-u1", "tpot-dt-w1"]),
        ("empty B(s)", "the rough estimates (not a random action)", "sens-empty-heur", ["dt-w1-empty-estimate"]),
        ("heur threshold", "0.3 instead of 0.5", "sens-empty-heur", ["heur-t03"]),
        ("heur threshold", "0.7 instead of 0.5", "sens-empty-heur", ["heur-t07"]),
        ("DT drills", "no pressing opponent in the drills", "sens-pass-model", ["dt-w1-no-pressure"]),
    ]
    ref_of = {"tpot-u1": "tpot-u1", "tpot-dt-w1": "tpot-dt-w1", "dt-w1-empty-estimate": "tpot-dt-w1",
              "heur-t03": "tpot-heur", "heur-t07": "tpot-heur", "dt-w1-no-pressure": "tpot-dt-w1"}
    for what, variant, league, teams in sens:
        for t in teams:
            sc = scores(res[league], t, "evaluation")
            dm, dsd = diff_stats(sc)
            rm, rsd = ref[ref_of[t]]
            w(f"| {what} | {variant} | {t} | {fmt_scores(sc)[0]} | {dm:+.1f} ± {dsd:.1f} | {rm:+.1f} ± {rsd:.1f} |")
    w("")
    w(ANALYSIS)
    w("")
    w("## Regenerating this document")
    w("")
    w("```sh")
    w("python tools/reproduce.py --jobs 2          # plays every league below, then writes this file")
    w("python tools/reproduce.py --report-only     # only rewrites it from finished results")
    w("```")
    w("")
    w("| league | file | games |")
    w("|---|---|---|")
    for name, file, _ in LEAGUES:
        man = load_manifest(R[name])
        w(f"| {name} | `{file}` | {man.get('games_total')} |")
    w("")
    w(wall_time_paragraph(R))
    doc_path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    print(f"wrote {doc_path}")


def wall_time_paragraph(folders: dict) -> str:
    """The reproduction's wall time, from the leagues' manifests (each league's creation to its finish):
    Fig. 2 (a and b), the first two leagues to play, and every league, first start to last finish."""
    from datetime import datetime

    def span(names):
        mans = [load_manifest(folders[n]) for n in names]
        start = min(datetime.fromisoformat(m["created"]) for m in mans)
        end = max(datetime.fromisoformat(m["finished"]) for m in mans)
        return (end - start).total_seconds() / 60, sum(m.get("games_total", 0) for m in mans)

    names = [name for name, _, _ in LEAGUES]
    fig2_min, fig2_games = span(["fig2a", "fig2b"])
    all_min, games = span(names)
    return (f"**Wall time.** These results took {all_min:.1f} minutes to play ({games} games, the leagues' "
            f"first start to last finish, the training of the second pass model included), Fig. 2 (a and b, "
            f"{fig2_games} games) {fig2_min:.1f} of them, with `python tools/reproduce.py --jobs 2` on this "
            "project's 2-core machine; the paper's own figures cost about 27 hours of real-time soccer per run.")


ANALYSIS_FILE = ROOT / "docs" / "reproduction-analysis.md"
ANALYSIS = ANALYSIS_FILE.read_text(encoding="utf-8") if ANALYSIS_FILE.is_file() else ""


def play_league(name: str, file: str, sets: list[str] | None, out_root: Path, jobs: int) -> Path:
    """One league of LEAGUES, with what it needs first (the pass model trained without pressure)."""
    if sets is None:   # the pass model trained on drills without pressure
        model = out_root / "pass_dt_no_pressure.json"
        if not model.is_file():
            run([sys.executable, "-m", "tpot.passdt", "--pressure", "0", "--out", str(model),
                 "--no-progress"], out_root / "pass-model.log")
        sets = [f"teams.dt-w1-no-pressure.pass_model={model}"]
    return play(name, file, sets, out_root, jobs)


def play_all(out_root: Path, jobs: int, at_once: int) -> float:
    """Every league, `at_once` of them at a time (each with `jobs` workers): first Fig. 2(a) and 2(b)
    together, then the others. A league's last runs leave workers idle (5 runs on 2 workers keep one busy
    for the last run alone); a second league beside it fills them. Returns Fig. 2's wall time in seconds."""
    from concurrent.futures import ThreadPoolExecutor

    def stage(leagues) -> None:
        with ThreadPoolExecutor(max_workers=max(1, at_once)) as pool:
            futures = [pool.submit(play_league, *lg, out_root, jobs) for lg in leagues]
        errors = [f.exception() for f in futures if f.exception() is not None]
        if errors:     # run()'s exit, raised in a thread: the first league that failed ends the command
            raise errors[0]

    fig2 = [lg for lg in LEAGUES if lg[0] in ("fig2a", "fig2b")]
    t0 = time.time()
    stage(fig2)
    fig2_s = time.time() - t0
    stage([lg for lg in LEAGUES if lg not in fig2])
    return fig2_s


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="out/reproduction", help="results folders (default out/reproduction)")
    ap.add_argument("--jobs", type=int, default=2, help="worker processes of each league (default 2)")
    ap.add_argument("--leagues-at-once", type=int, default=2,
                    help="leagues played at the same time, Fig. 2(a) and 2(b) first (default 2; 1: one by one)")
    ap.add_argument("--report-only", action="store_true", help="do not play: rewrite the document from results")
    ap.add_argument("--doc", default="docs/reproduction.md")
    args = ap.parse_args(argv)
    out_root = (ROOT / args.out).resolve()
    t0 = time.time()
    fig2_s = None
    if not args.report_only:
        out_root.mkdir(parents=True, exist_ok=True)
        fig2_s = play_all(out_root, args.jobs, args.leagues_at_once)
    unfinished = [name for name, _, _ in LEAGUES if not league_done(out_root / name)]
    if unfinished:    # --report-only on a folder not (fully) played: one line, not a traceback
        print(f"reproduce: {out_root}: league{'s' if len(unfinished) > 1 else ''} {', '.join(unfinished)} "
              f"not finished there; play them first: python tools/reproduce.py --out {args.out}", file=sys.stderr)
        return 2
    report(out_root, ROOT / args.doc)
    if not args.report_only:
        if any(n in WALL for n in ("fig2a", "fig2b")):
            print(f"reproduce: Fig. 2 (a and b) played in {fig2_s / 60:.1f} minutes")
        print(f"reproduce: done in {(time.time() - t0) / 60:.0f} minutes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
