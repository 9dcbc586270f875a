"""Leagues: config errors (exact one-line messages), random mutations of the shipped files, the
schedule and seeds, Elo arithmetic, identical results whatever the executor, resume after kill -9, and
the tpot-tournament command end to end. Games are tiny (a few hundred cycles) to keep this fast."""

import importlib.util
import json
import shlex
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings, strategies as st

from tpot.league import load_league, load_results, play_league
from tpot.league.results import RESULTS_FILE, ResultsError, load_manifest
from tpot.league.schedule import pairings, round_robin, runs
from tpot.league.config import Pairings
from tpot.league.seeds import game_seed, runtime_seed
from tpot.league.standings import Row, elo, elo_of, format_standings, los, ranked_by_score, standings, to_csv
from tpot.league.tournament import resolved_yaml
from tpot.league.yamlio import ConfigError, display_path
from tpot.teams import load_frozen_spec

from cli import run_cli

ROOT = Path(__file__).resolve().parents[1]
TOURNAMENTS = ROOT / "tournaments"
HAS_PASS_MODEL = importlib.util.find_spec("tpot.passmodel") is not None

LEARNER = """\
kind: tpot-rl
feature: none
alpha: 0.02
"""

LEAGUE = """\
name: tiny
seed: 7
game_cycles: 200
teams:
  learner: teams/learner.yaml
  random: {kind: random}
phases:
  training: {games: 3}
  evaluation: {games: 2}
pairings:
  pairs: [[learner, random]]
"""



@pytest.fixture
def league_dir(tmp_path, monkeypatch):
    """A tiny league in a fresh folder, which is also the working directory (errors show short paths)."""
    (tmp_path / "teams").mkdir()
    (tmp_path / "teams" / "learner.yaml").write_text(LEARNER)
    (tmp_path / "league.yaml").write_text(LEAGUE)
    monkeypatch.chdir(tmp_path)
    return tmp_path


# ---- every error kind: exit 2, one exact line, nothing written ------------------------------------

ERRORS = [
    # (what, league text edits, team file text, extra files, extra args, the message)
    ("unknown key", [("phases:", "phase:")], None, {}, [],
     "league.yaml:7: league: unknown key 'phase' (did you mean 'phases'?)"),
    ("unknown key in a team file", [], LEARNER + "alpah: 0.1\n", {}, [],
     "teams/learner.yaml:4: teams.learner: unknown key 'alpah' for a tpot-rl team (did you mean 'alpha'?)"),
    ("key of another kind", [("{kind: random}", "{kind: random, alpha: 0.1}")], None, {}, [],
     "league.yaml:6: teams.random: unknown key 'alpha' for a random team (its keys: switch_interval_cycles, shoot_range, "
     "heur_threshold, passing, pass_model, formation, targets, goalie, view)"),
    ("a switching team's passing", [("{kind: random}", "{kind: switching, passing: dt}")], None, {}, [],
     "league.yaml:6: teams.random.passing: must be one of clear-line, pass-model, got 'dt'"),
    ("a switching team's pass model", [("{kind: random}", "{kind: switching, passing: pass-model, pass_model: no.json}")],
     None, {}, [],
     "league.yaml:6: teams.random.pass_model: cannot load pass model 'no.json': pass model 'no.json' not found (give a "
     "model file written by tpot-train-pass-dt, or 'default' for the shipped one)"),
    ("wrong type", [("{games: 3}", "{games: three}")], None, {}, [],
     "league.yaml:8: phases.training.games: must be an integer, got 'three'"),
    ("wrong type in a team file", [], LEARNER.replace("0.02", "fast"), {}, [],
     "teams/learner.yaml:3: teams.learner.alpha: must be a number, got 'fast'"),
    ("out of range", [], LEARNER.replace("0.02", "1.5"), {}, [],
     "teams/learner.yaml:3: teams.learner.alpha: must be within (0, 1], got 1.5"),
    ("out of range, with a unit", [("{kind: random}", "{kind: random, targets: [[0, 0], [60, 0]]}")], None, {}, [],
     "league.yaml:6: teams.random.targets[1]: x must be within [-52.5, 52.5] m, got 60"),
    ("W outside U", [], LEARNER + "W: [1]\n", {}, [],
     "teams/learner.yaml:4: teams.learner.W: must be a non-empty subset of U = {0} (|U| = 1), got [1]"),
    ("schedule out of order", [], LEARNER + "schedule: [[0, 1.0], [40, 0.5], [20, 0.1]]\n", {}, [],
     "teams/learner.yaml:4: teams.learner.schedule[2]: games must increase strictly, got 20 after 40"),
    ("missing team file", [("teams/learner.yaml", "teams/lerner.yaml")], None, {}, [],
     "league.yaml:5: teams.learner: team file 'teams/lerner.yaml' not found (did you mean 'teams/learner.yaml'?)"),
    ("circular team file include", [], "include: other.yaml\n", {"teams/other.yaml": "include: learner.yaml\n"}, [],
     "teams/other.yaml:1: teams.learner: circular team file include: teams/learner.yaml -> teams/other.yaml -> "
     "teams/learner.yaml"),
    ("empty league: no games", [("{games: 3}", "{games: 0}"), ("{games: 2}", "{games: 0}")], None, {}, [],
     "league.yaml:8: phases: the league plays no games: every phase has 0 games"),
    ("empty league: no teams", [("teams:\n  learner: teams/learner.yaml\n  random: {kind: random}\n", "teams: {}\n")],
     None, {}, [], "league.yaml:4: teams: the league plays no games: it has no teams"),
    ("empty league: a round robin of one", [("pairs: [[learner, random]]", "round_robin: [learner]")], None, {}, [],
     "league.yaml:11: pairings.round_robin: the league plays no games: a round robin needs at least 2 teams, got 1"),
    ("duplicate key", [("  random: {kind: random}\n", "  random: {kind: random}\n  random: {kind: switching}\n")],
     None, {}, [], "league.yaml:7: teams: duplicate key 'random' (first at line 6)"),
    ("duplicate key in a team file", [], LEARNER + "feature: heur\n", {}, [],
     "teams/learner.yaml:4: teams.learner: duplicate key 'feature' (first at line 2)"),
    ("unknown physics parameter", [("seed: 7\n", "seed: 7\nphysics: {ball_decya: 0.9}\n")], None, {}, [],
     "league.yaml:3: physics: unknown parameter 'ball_decya' (did you mean 'ball_decay'?)"),
    ("physics parameter out of range", [("seed: 7\n", "seed: 7\nphysics: {ball_decay: 1.5}\n")], None, {}, [],
     "league.yaml:3: physics.ball_decay: parameter ball_decay = 1.5 is outside [0, 1] 1/cycle"),
    ("game length set twice", [("seed: 7\n", "seed: 7\nphysics: {half_cycles: 50}\n")], None, {}, [],
     "league.yaml:4: game_cycles: game_cycles and physics.half_cycles both set the game length; keep one"),
    ("unknown team kind", [("{kind: random}", "{kind: randm}")], None, {}, [],
     "league.yaml:6: teams.random.kind: unknown team kind 'randm' (did you mean 'random'?)"),
    ("unknown team in a pair", [("[learner, random]", "[learner, randon]")], None, {}, [],
     "league.yaml:11: pairings.pairs[0][1]: unknown team 'randon' (did you mean 'random'?)"),
    ("a team against itself", [("[learner, random]", "[learner, learner]")], None, {}, [],
     "league.yaml:11: pairings.pairs[0]: a team cannot play itself (learner)"),
    ("YAML syntax", [("[[learner, random]]", "[[learner, random]")], None, {}, [],
     "league.yaml:12: YAML: while parsing a flow sequence; expected ',' or ']', but got '<stream end>'"),
    ("code in YAML", [("seed: 7", "seed: !!python/object/apply:os.system [echo]")], None, {}, [],
     "league.yaml:2: YAML: could not determine a constructor for the tag "
     "'tag:yaml.org,2002:python/object/apply:os.system'"),
    ("missing frozen table", [("{kind: random}", "{kind: frozen, table: t.json}")], None, {}, [],
     "league.yaml:6: teams.random.table: file 't.json' not found (looked for t.json)"),
    ("--set without =", [], None, {}, ["--set", "phases.training.games"],
     "--set:1: phases.training.games: expected KEY=VALUE (e.g. phases.training.games=10), got 'phases.training.games'"),
    ("--set out of range", [], None, {}, ["--set", "seed=1", "--set", "repeats=0"],
     "--set:2: repeats: must be within [1, 10000], got 0"),
    ("--set unknown key in a team given by file", [], None, {}, ["--set", "teams.learner.alpah=0.1"],
     "--set:1: teams.learner: unknown key 'alpah' for a tpot-rl team (did you mean 'alpha'?)"),
    ("--seed negative", [], None, {}, ["--seed", "-1"], "--seed:1: seed: must be within [0, 2^63 - 1], got -1"),
    ("paper_figure unknown", [("seed: 7\n", "seed: 7\npaper_figure: fig2\n")], None, {}, [],
     "league.yaml:3: paper_figure: must be one of fig2a, fig2b, got 'fig2' (did you mean 'fig2b'?)"),
    ("paper_figure fig2b of one pair", [("seed: 7\n", "seed: 7\npaper_figure: fig2b\n")], None, {}, [],
     "league.yaml:3: paper_figure: fig2b needs pairings.pairs of five [learner, opponent] pairs, (b.1) to (b.5) in "
     "the paper's order, sides: one"),
    ("paper_figure fig2a without training",
     [("  training: {games: 3}\n", ""), ("seed: 7\n", "seed: 7\npaper_figure: fig2a\n")], None, {}, [], "league.yaml:3: paper_figure: fig2a plots training games: the league has no training phase"),
]


@pytest.mark.parametrize("what,edits,team,files,args,message", ERRORS, ids=[e[0] for e in ERRORS])
def test_bad_input_is_one_line_and_writes_nothing(league_dir, what, edits, team, files, args, message):
    text = LEAGUE
    for old, new in edits:
        assert old in text
        text = text.replace(old, new)
    (league_dir / "league.yaml").write_text(text)
    if team is not None:
        (league_dir / "teams" / "learner.yaml").write_text(team)
    for name, content in files.items():
        (league_dir / name).write_text(content)
    before = sorted(p.name for p in league_dir.rglob("*"))
    rc, out, err = run_cli("league.yaml", "--out", "results", *args)
    assert (rc, err, out) == (2, message + "\n", "")
    assert sorted(p.name for p in league_dir.rglob("*")) == before


def test_set_paths_start_from_the_league_files_folder(league_dir, monkeypatch):
    elsewhere = league_dir / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    league = load_league(league_dir / "league.yaml", sets=["teams.other=teams/learner.yaml",
                                                           "teams.third={include: teams/learner.yaml, alpha: 0.5}"])
    assert league.teams["other"].source.endswith("teams/learner.yaml") and league.teams["third"].spec.alpha == 0.5
    with pytest.raises(ConfigError, match=r"^--set:1: teams.other: team file 'learner.yaml' not found"):
        load_league(league_dir / "league.yaml", sets=["teams.other=learner.yaml"])


def test_resolved_league_writes_r_o_as_a_mapping(league_dir):
    league = load_league("league.yaml", sets=["teams.learner.r_o={corner: 30}"])
    assert league.resolved()["teams"]["learner"]["r_o"] == {"q_max": 100.0, "corner": 30.0, "goal_kick": 10.0,
                                                            "kick_in_own_end": -10.0, "kick_in_their_end": 10.0}
    text = resolved_yaml(league)
    assert "r_o: {q_max: 100.0, corner: 30.0, goal_kick: 10.0, kick_in_own_end: -10.0, kick_in_their_end: 10.0}" in text
    Path("resolved.yaml").write_text(text)
    again = load_league("resolved.yaml")
    assert again.config_sha256() == league.config_sha256()
    assert again.teams["learner"].spec.reward_config() == league.teams["learner"].spec.reward_config()
    # The report's key changes how a league is drawn, not what it plays: the same fingerprint.
    assert load_league("league.yaml").config_sha256() == \
        load_league("league.yaml", sets=["paper_figure=fig2a"]).config_sha256()


def test_missing_league_file_and_bad_flags(league_dir):
    assert run_cli("leage.yaml") == (2, "", "leage.yaml:1: league: no such file (did you mean 'league.yaml'?)\n")
    rc, out, err = run_cli("league.yaml", "--jobs", "0")
    assert (rc, err) == (2, "tpot-tournament: argument --jobs/-j: must be at least 1, got 0\n")
    rc, out, err = run_cli("league.yaml", "--executor", "threads")
    assert rc == 2 and err.count("\n") == 1 and "invalid choice: 'threads'" in err
    assert run_cli("league.yaml", "--executor", "process", "--address", "auto") == \
        (2, "", "tpot-tournament: --address is for --executor ray, not process\n")
    assert not (league_dir / "out").exists()


def test_dt_teams_validate_and_need_the_pass_model():
    league = TOURNAMENTS / "paper-fig2b.yaml"
    rc, out, err = run_cli(league, "--dry-run")
    if HAS_PASS_MODEL:
        assert (rc, err) == (0, "")
        assert "r004  pairing 4   repeat 0      tpot-heur vs switching" in out
    else:
        shown = display_path(TOURNAMENTS / "teams" / "tpot-dt-w1.yaml")
        assert (rc, out) == (2, "")
        assert err == (f"{shown}:7: teams.tpot-dt-w1.pass_model: e = dt needs a pass model, and this installation "
                       f"has none (the module tpot.passmodel is missing)\n")
    # Without the dt teams, the same file is valid: the dt YAML itself is fine.
    rc, out, err = run_cli(league, "--dry-run", "--set", "teams.tpot-dt-w1={kind: random}",
                           "--set", "teams.tpot-dt-wu={kind: random}")
    assert (rc, err) == (0, "")
    assert "schedule: 5 pairs, 1 repeat(s): 5 runs, 1000 games" in out


# ---- random mutations of the shipped files: success or the one-line error, never a traceback ------

SHIPPED = sorted(str(p.relative_to(TOURNAMENTS)) for p in TOURNAMENTS.rglob("*.yaml"))
LEAGUES = [f for f in SHIPPED if "/" not in f]
ONE_LINE = re.compile(r"[^\n]+:\d+: [^\n]+: [^\n]+\n")
VALUES = st.one_of(
    st.none(), st.booleans(), st.integers(-10, 10 ** 20), st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=12), st.lists(st.integers(-100, 100), max_size=4),
    st.lists(st.lists(st.floats(-100, 100), min_size=2, max_size=2), max_size=12),
    st.dictionaries(st.text(max_size=6), st.integers(-5, 5), max_size=2),
    st.sampled_from(["all", "both", "one", "random", "switching", "tpot-rl", "frozen", "dt", "heur", "rand",
                     "none", "boltzmann", "estimate", "teams/random.yaml", "teams/tpot-u1.yaml", "teams/nope.yaml",
                     "tpot-u1.yaml", "quickstart.yaml"]))


def _paths(node, prefix=()):
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, prefix + (i,))


@st.composite
def mutations(draw):
    name = draw(st.sampled_from(SHIPPED))
    text = (TOURNAMENTS / name).read_text()
    how = draw(st.sampled_from(["replace", "delete", "rename", "cut", "insert", "duplicate line"]))
    if how in ("replace", "delete", "rename"):
        doc = yaml.safe_load(text)
        path = draw(st.sampled_from([p for p in _paths(doc) if p]))
        parent = doc
        for k in path[:-1]:
            parent = parent[k]
        last = path[-1]
        if how == "replace":
            parent[last] = draw(VALUES)
        elif how == "delete":
            del parent[last]
        elif isinstance(parent, dict):
            new = draw(st.one_of(st.text(min_size=1, max_size=10), st.just(str(last)[:-1] or "x"),
                                 st.just(str(last) + "s")))
            parent[new] = parent.pop(last)
        text = yaml.safe_dump(doc, sort_keys=False, allow_unicode=True)
    else:
        i = draw(st.integers(0, len(text)))
        if how == "cut":
            text = text[:i] + text[i + draw(st.integers(1, 40)):]
        elif how == "insert":
            text = text[:i] + draw(st.text(alphabet=" \n:-[]{},#&*!|>'\"%@`abc019.", min_size=1, max_size=8)) + text[i:]
        else:
            lines = text.splitlines(keepends=True)
            j = draw(st.integers(0, len(lines) - 1))
            text = "".join(lines[: j + 1] + [lines[j]] + lines[j + 1:])
    league = name if name in LEAGUES else draw(st.sampled_from(LEAGUES))
    return name, text, league


@pytest.fixture(scope="module")
def tournaments_copy(tmp_path_factory):
    dst = tmp_path_factory.mktemp("shipped") / "tournaments"
    shutil.copytree(TOURNAMENTS, dst)
    return dst


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(m=mutations())
def test_mutated_shipped_files_fail_in_one_line_or_pass(tournaments_copy, m):
    name, text, league = m
    target = tournaments_copy / name
    original = target.read_text()
    target.write_text(text)
    try:
        rc, out, err = run_cli(tournaments_copy / league, "--dry-run")
    finally:
        target.write_text(original)
    assert rc in (0, 2), err
    if rc == 2:
        assert ONE_LINE.fullmatch(err), err
        assert out == ""
    else:
        assert "schedule:" in out
        assert all(line.startswith("tpot-tournament: warning: team ") for line in err.splitlines()), err


def test_shipped_leagues_validate():
    for name in ("quickstart.yaml", "paper-fig2a.yaml"):
        assert run_cli(TOURNAMENTS / name, "--dry-run")[0] == 0
    q = load_league(TOURNAMENTS / "quickstart.yaml")
    assert [(r.home, r.away) for r in runs(q)] == [("tpot-u1", "random"), ("tpot-u1", "switching"),
                                                   ("tpot-heur", "random"), ("tpot-heur", "switching")]
    assert q.games_per_run() == 50 and q.game_cycles == 3000
    a = load_league(TOURNAMENTS / "paper-fig2a.yaml")
    assert [(p.name, p.games, p.learning) for p in a.phases] == [("training", 160, True)]
    assert a.game_cycles == 6000 and a.teams["tpot-u1"].spec.resolved_n_values() == 1
    assert a.teams["tpot-u1"].spec.schedule == ((0.0, 1.0), (40.0, 0.5), (80.0, 0.1), (120.0, 0.01))


# ---- the schedule and the seeds ------------------------------------------------------------------

def test_round_robin_by_the_circle_method():
    assert list(round_robin("ABCD")) == [(0, "A", "D"), (0, "C", "B"), (1, "C", "A"), (1, "B", "D"),
                                         (2, "A", "B"), (2, "D", "C")]
    assert list(round_robin("ABC")) == [(0, "B", "A"), (1, "A", "C"), (2, "C", "B")]
    for n in range(2, 11):
        teams = [f"t{i}" for i in range(n)]
        games = list(round_robin(teams))
        assert len({frozenset((h, a)) for _, h, a in games}) == len(games) == n * (n - 1) // 2
        for rnd in {r for r, _, _ in games}:          # nobody plays twice in a round
            playing = [t for r, h, a in games if r == rnd for t in (h, a)]
            assert len(playing) == len(set(playing))
        for t in teams:
            home = sum(h == t for _, h, _ in games)
            away = sum(a == t for _, _, a in games)
            assert abs(home - away) <= (1 if n % 2 == 0 else 0)
        both = list(pairings(Pairings("round_robin", teams=tuple(teams), sides="both")))
        assert sorted((p.home, p.away) for p in both) == sorted((h, a) for h in teams for a in teams if h != a)
        assert [p.index for p in both] == list(range(n * (n - 1)))


def test_pairs_sides_and_repeats(league_dir):
    p = list(pairings(Pairings("pairs", pairs=(("a", "b"), ("a", "c")), sides="both")))
    assert [(x.round, x.home, x.away) for x in p] == [(0, "a", "b"), (1, "a", "c"), (2, "b", "a"), (3, "c", "a")]
    league = load_league("league.yaml", ["repeats=3", "pairings.sides=both"])
    assert [(r.id, r.pairing, r.repeat, r.home, r.away) for r in runs(league)] == [
        ("r000", 0, 0, "learner", "random"), ("r001", 1, 0, "random", "learner"),
        ("r002", 0, 1, "learner", "random"), ("r003", 1, 1, "random", "learner"),
        ("r004", 0, 2, "learner", "random"), ("r005", 1, 2, "random", "learner")]
    assert runs(league).__next__().slug == "r000-learner-vs-random"


def test_seeds_are_a_spawn_tree_of_the_league_seed():
    root = np.random.SeedSequence(7)
    run3 = root.spawn(4)[3]
    assert game_seed(7, 3, "training", 5) == int(run3.spawn(2)[1].spawn(6)[5].generate_state(1, np.uint32)[0])
    assert runtime_seed(7, 3, 1) == int(np.random.SeedSequence(7, spawn_key=(3, 0, 1)).generate_state(1, np.uint32)[0])
    seeds = {game_seed(7, r, ph, g) for r in range(3) for ph in ("training", "evaluation") for g in range(50)}
    assert len(seeds) == 300
    assert game_seed(7, 0, "training", 0) != game_seed(8, 0, "training", 0)


# ---- Elo and standings ---------------------------------------------------------------------------

def test_elo_arithmetic():
    # 6 wins, 2 draws, 2 losses, with the prior's 2 draws: 6-4-2 in M = 12, s' = 8/12, Elo = -400 log10(1/2) = 120.41;
    # v = (6 (1/3)^2 + 4 (1/6)^2 + 2 (2/3)^2) / 12 = 0.138889, e = sqrt(v / 12) = 0.107583,
    # s' +- 1.959964 e = 0.877525 / 0.455808 -> Elo 342.09 / -30.79, margin (342.09 + 30.79) / 2 = 186.44.
    e, m = elo(6, 2, 2)
    assert e == pytest.approx(120.4120, abs=1e-4)
    assert m == pytest.approx(186.4366, abs=1e-4)
    assert elo_of(0.877525) == pytest.approx(342.08, abs=0.01)
    assert elo_of(0.455808) == pytest.approx(-30.79, abs=0.01)
    assert los(6, 2) == pytest.approx(0.5 * (1 + math.erf(4 / math.sqrt(16))))   # 0.92135
    # 5-0-5 -> 5-2-5 in 12: s' = 1/2, v = (5/4 + 0 + 5/4) / 12, e = sqrt(v / 12)
    e55 = math.sqrt(2.5 / 12 / 12)
    assert elo(5, 0, 5) == (0.0, pytest.approx((elo_of(0.5 + 1.959964 * e55) - elo_of(0.5 - 1.959964 * e55)) / 2,
                                               abs=1e-3))
    assert elo(0, 7, 0) == (0.0, 0.0)                   # every game drawn: no spread
    # 40 wins (the Fig. 2(b) team that won all its test games): 40-2-0 in 42, s' = 41/42, Elo +645.11;
    # v = (40 (1/42)^2 + 2 (1/2 - 41/42)^2) / 42 = 0.0113379, e = 0.0164301; the upper bound 0.976 + 0.032 is
    # kept at 41/42 (no 42 games with the prior score more), the lower 0.943988 -> Elo 490.67: margin 77.22.
    assert elo(40, 0, 0) == (pytest.approx(645.1135, abs=1e-4), pytest.approx((645.1135 - 490.6742) / 2, abs=1e-3))
    assert elo(0, 0, 40) == (pytest.approx(-645.1135, abs=1e-4), pytest.approx(77.2197, abs=1e-3))
    assert elo(4, 0, 0)[0] == pytest.approx(-400 * math.log10(1 / (5 / 6) - 1))     # 279.59, not inf
    assert all(math.isfinite(x) for w in range(6) for d in range(6) for l in range(6) if w + d + l
               for x in elo(w, d, l))
    assert all(math.isnan(x) for x in elo(0, 0, 0))
    assert los(0, 0) == 0.5


def test_standings_table_and_csv():
    g = lambda phase, h, a, gh, ga: {"phase": phase, "home": h, "away": a, "home_goals": gh, "away_goals": ga}
    recs = [g("training", "a", "b", 2, 0), g("training", "b", "a", 1, 1), g("training", "a", "c", 0, 3),
            g("evaluation", "a", "b", 1, 0)]
    rows = standings(recs, "training")
    # The teams played 3, 1 and 2 games: ranked by score per game (a's 4 points in 3 games rank below c's 3
    # in its one game), and the printed table says so.
    assert ranked_by_score(rows)
    assert [(r.team, r.games, r.wins, r.draws, r.losses, r.goals_for, r.goals_against, r.points) for r in rows] == [
        ("c", 1, 1, 0, 0, 3, 0, 3), ("a", 3, 1, 1, 1, 3, 4, 4), ("b", 2, 0, 1, 1, 1, 3, 1)]
    assert format_standings(recs, "training").splitlines()[0] == (
        "training standings (ranked by score per game (W + D/2) / games: the teams played different numbers of "
        "games)")
    assert Row("x", 4, 2, 2, 0).score == 0.75
    csv = to_csv(recs).splitlines()
    assert csv[0] == "phase,rank,team,games,wins,draws,losses,goals_for,goals_against,goal_diff,points,score,elo," \
                     "elo_margin,los"
    # c's one win is 1-2-0 with the prior: s' = 2/3, Elo = -400 log10(1/2) = +120.4, finite
    assert csv[1] == "training,1,c,1,1,0,0,3,0,3,3,1.0000,120.4,95.4,0.8413"
    # a: 1-3-1 in 5, s' = 1/2, v = 0.5 / 5, e = sqrt(0.1 / 5); bounds 0.5 +- 0.277181 -> margin Elo(0.777181) = 217.0
    assert csv[2] == "training,2,a,3,1,1,1,3,4,-1,4,0.5000,0.0,217.0,0.5000"
    # Equal game counts: by points, and no note.
    assert csv[-1] == "evaluation,2,b,1,0,0,1,0,1,-1,0,0.0000,-120.4,95.4,0.1587"
    assert format_standings(recs, "evaluation").splitlines()[0] == "evaluation standings"


# ---- identical results: serial, processes, Ray; and resume ----------------------------------------

TWO_RUNS = LEAGUE.replace(
    "  random: {kind: random}\n",
    "  random: {kind: random}\n  heur: {include: teams/learner.yaml, feature: heur, W: [1]}\n").replace(
    "pairs: [[learner, random]]", "pairs: [[learner, random], [heur, learner]]")


def _folder(out: Path) -> dict:
    """Everything in a results folder that must not depend on how it was played."""
    files = {p.relative_to(out).as_posix(): p.read_bytes() for p in sorted(out.rglob("*"))
             if p.is_file() and p.parts[-2] != "checkpoints" and p.name not in ("manifest.json", RESULTS_FILE, ".lock")
             and p.relative_to(out).parts[0] not in ("report.html", "report")}     # the page shows the sessions
    return {"games": load_results(out), **files}


def test_worker_processes_start_with_one_blas_thread(monkeypatch):
    """Worker processes inherit OPENBLAS_NUM_THREADS = OMP_NUM_THREADS = 1 (numpy reads them as it loads),
    a value the user set is kept, and the main process's environment is left as it was."""
    from tpot.league import executors
    monkeypatch.delenv("OPENBLAS_NUM_THREADS", raising=False)
    monkeypatch.setenv("OMP_NUM_THREADS", "3")
    show = [sys.executable, "-c", "import os; e = os.environ; print(e.get('OPENBLAS_NUM_THREADS'), e['OMP_NUM_THREADS'])"]
    with executors._worker_environment():
        child = subprocess.run(show, capture_output=True, text=True, check=True).stdout
    assert child == "1 3\n"
    assert "OPENBLAS_NUM_THREADS" not in os.environ and os.environ["OMP_NUM_THREADS"] == "3"
    assert executors._worker_env()["env_vars"]["OPENBLAS_NUM_THREADS"] == "1"      # Ray's workers too


def _threads_after_a_matmul(q):
    """In a worker: how many threads this process has once a BLAS product big enough to be threaded is done."""
    a = np.ones((400, 400))
    a @ a
    q.put(len(os.listdir("/proc/self/task")))


@pytest.mark.skipif(not Path("/proc/self/task").exists(), reason="counts threads in /proc")
def test_forked_workers_have_one_blas_thread_and_the_main_process_keeps_its_own(monkeypatch):
    """A forked worker inherits this process's OpenBLAS, thread count included: it is 1 while the workers
    fork, so a threaded BLAS call in one starts no thread; this process gets its count back."""
    from threadpoolctl import threadpool_info
    from tpot.league import executors
    if executors.WORKER_START_METHOD != "fork":
        pytest.skip("workers are spawned here (the environment test above covers them)")
    monkeypatch.delenv("OPENBLAS_NUM_THREADS", raising=False)
    before = [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]
    ctx = executors._worker_context()
    q = ctx.Queue()
    p = ctx.Process(target=_threads_after_a_matmul, args=(q,))
    with executors._worker_environment():
        p.start()
    assert q.get(timeout=60) == 1
    p.join()
    assert [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"] == before


def test_parallel_workers_take_the_runs_with_the_most_games_left_first():
    """A resumed league's runs have different numbers of games left (from their checkpoints): the longest go
    first, equal ones in run order, so that a short one does not leave a long one to start last."""
    from tpot.league.executors import longest_first
    phases = [{"games": 10}, {"games": 4}]
    starts = [{"phase": 1, "game": 3}, None, {"phase": 0, "game": 9}, {"phase": 1, "game": 0}, {"phase": 0, "game": 0}]
    tasks = [{"run": i, "phases": phases, "start": s} for i, s in enumerate(starts)]
    # games left: 1, 14, 5, 4, 14
    assert [t["run"] for t in longest_first(tasks)] == [1, 4, 2, 3, 0]


def test_a_league_played_from_python_keeps_one_blas_thread_until_its_workers_end(monkeypatch):
    """play_league in a process whose OpenBLAS has its pool: the count is 1 from the workers' start until
    they have ended, then this process's again (restoring it makes OpenBLAS's pool anew, whose threads spin:
    after the workers, not beside them)."""
    from threadpoolctl import threadpool_info
    from tpot.league import executors
    if executors.WORKER_START_METHOD != "fork":
        pytest.skip("workers are spawned here")
    monkeypatch.delenv("OPENBLAS_NUM_THREADS", raising=False)

    def blas():
        return [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]
    before = blas()
    monkeypatch.setattr(executors, "play_run", lambda task: iter([{"type": "game", "run": task["run"]}]))
    seen = [(msg["run"], blas()) for msg in executors.execute([{"run": 0}, {"run": 1}], "process", jobs=2)]
    assert sorted(seen) == [(0, [1] * len(before)), (1, [1] * len(before))]
    assert blas() == before


def _native_threads() -> int:
    """Threads of this process that Python did not start (OpenBLAS's pool), once Python's have ended."""
    import threading
    for _ in range(40):
        n = len(os.listdir("/proc/self/task")) - threading.active_count()
        if n == 0:
            break
        time.sleep(0.05)
    return n


@pytest.mark.skipif(not Path("/proc/self/task").exists(), reason="counts threads in /proc")
@pytest.mark.parametrize("user_value, jobs, expected", [(None, 1, "1 [1] 0"), (None, 2, "1 [1] 0"), ("2", 1, "2 [2] 1")])
def test_tpot_tournament_has_one_blas_thread_set_before_numpy_loads(league_dir, user_value, jobs, expected):
    """tpot-tournament limits its own process to one BLAS (and OpenMP) thread before numpy loads
    (tpot.entry), as its workers are: OpenBLAS then makes no pool, whose threads would spin as numpy loads
    and after each fork of the workers. After a league it has no thread but Python's; a value the user set
    is kept (and the pool with it)."""
    from tpot import entry
    from tpot.league import executors
    assert entry.LEAGUE_THREAD_LIMITS == executors.WORKER_THREAD_LIMITS
    (league_dir / "league.yaml").write_text(TWO_RUNS)
    code = ("import os, sys; from tpot import entry; "
            f"sys.argv = ['tpot-tournament', 'league.yaml', '--no-progress', '--no-report', '-j', '{jobs}']; "
            "rc = entry.tournament(); import test_league; from threadpoolctl import threadpool_info; "
            "print(rc, os.environ['OPENBLAS_NUM_THREADS'], [i['num_threads'] for i in threadpool_info() "
            "if i['user_api'] == 'blas'], test_league._native_threads())")
    env = {k: v for k, v in os.environ.items() if k not in entry.LEAGUE_THREAD_LIMITS}
    if user_value:
        env["OPENBLAS_NUM_THREADS"] = user_value
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "tests"), env.get("PYTHONPATH", "")])
    out = subprocess.run([sys.executable, "-c", code], cwd=league_dir, env=env, capture_output=True, text=True,
                         timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().splitlines()[-1] == f"0 {expected}"


def _holds_lock_file(path, q):
    """In a worker: whether any of its descriptors is open on the file at `path`."""
    lock = os.stat(path)
    fds = [int(fd) for fd in os.listdir("/proc/self/fd")]
    q.put(any(os.path.samestat(os.fstat(fd), lock) for fd in fds if _fstat_ok(fd)))


def _fstat_ok(fd):
    try:
        os.fstat(fd)
        return True
    except OSError:
        return False


@pytest.mark.skipif(not Path("/proc/self/fd").exists(), reason="lists descriptors in /proc")
def test_a_forked_worker_does_not_hold_the_folders_lock(tmp_path):
    from tpot.league import executors
    from tpot.league.lock import FolderLock
    if executors.WORKER_START_METHOD != "fork":
        pytest.skip("workers are spawned here (the descriptor is close-on-exec)")
    ctx = executors._worker_context()
    q = ctx.Queue()
    with FolderLock(tmp_path) as lock:
        p = ctx.Process(target=_holds_lock_file, args=(lock.path, q))
        p.start()
        assert q.get(timeout=60) is False
        p.join()
        assert os.path.samestat(os.fstat(lock._fd), os.stat(lock.path))      # the parent's is untouched


def test_a_worker_that_dies_is_an_executor_error(monkeypatch):
    from tpot.league import executors
    if executors.WORKER_START_METHOD != "fork":
        pytest.skip("the dying play_run reaches a forked worker only")
    def dies(task):
        time.sleep(0.3)          # lets the worker's queue send its "start" message first
        os._exit(3)
    monkeypatch.setattr(executors, "play_run", dies)
    with pytest.raises(executors.ExecutorError, match=r"^a worker process died \(exit code 3\) while playing runs r000$"):
        list(executors.execute([{"run": 0}], "process", jobs=1))


def test_same_results_serial_processes_and_ray(league_dir):
    import ray
    (league_dir / "league.yaml").write_text(TWO_RUNS)
    league = load_league("league.yaml")
    play_league(league, "serial", executor="serial", progress=False, log=lambda s: None)
    play_league(league, "process", executor="process", jobs=2, progress=False, log=lambda s: None)
    ray.init(address="local", num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        play_league(league, "ray", executor="ray", jobs=2, progress=False, log=lambda s: None)
    finally:
        ray.shutdown()
    ref = _folder(league_dir / "serial")
    assert len(ref["games"]) == 10
    assert sorted(ref) == ["games", "league.resolved.yaml", "standings.csv",
                           "tables/r000-learner-vs-random/learner.evaluation.json",
                           "tables/r000-learner-vs-random/learner.training.json",
                           "tables/r001-heur-vs-learner/heur.evaluation.json",
                           "tables/r001-heur-vs-learner/heur.training.json",
                           "tables/r001-heur-vs-learner/learner.evaluation.json",
                           "tables/r001-heur-vs-learner/learner.training.json"]
    assert _folder(league_dir / "process") == ref
    assert _folder(league_dir / "ray") == ref
    sessions = [load_manifest(league_dir / x)["sessions"][0] for x in ("serial", "process", "ray")]
    assert [s["executor"] for s in sessions] == ["serial", "process", "ray"]


def test_resume_after_kill_9(league_dir):
    league_text = TWO_RUNS.replace("game_cycles: 200", "game_cycles: 1000").replace("{games: 3}", "{games: 10}") \
                          .replace("{games: 2}", "{games: 4}")
    (league_dir / "league.yaml").write_text(league_text)
    assert run_cli("league.yaml", "--out", "whole", "--no-progress", "-j", "1")[0] == 0
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    proc = subprocess.Popen([sys.executable, "-m", "tpot.league.cli", "league.yaml", "--out", "killed",
                             "--no-progress", "-j", "2"], cwd=league_dir, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    journal = league_dir / "killed" / RESULTS_FILE
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and (not journal.exists() or journal.read_bytes().count(b"\n") < 4):
        time.sleep(0.005)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    done = journal.read_bytes().count(b"\n")
    assert 4 <= done < 28, "the league was not killed part way"
    with pytest.raises(ResultsError, match=r"holds \d+ of 28 games: the league is unfinished|ends in a half-written"):
        load_results(league_dir / "killed")
    rc, out, err = run_cli("league.yaml", "--out", "killed", "--no-progress", "-j", "2", "--resume")
    assert rc == 0 and (err == "" or re.fullmatch(r"resume: [^\n]+ ended in a half-written line [^\n]+\n", err))
    assert f"{28 - done} games played" in out
    assert _folder(league_dir / "killed") == _folder(league_dir / "whole")
    manifest = load_manifest(league_dir / "killed")
    assert [s["resume"] for s in manifest["sessions"]] == [False, True]
    assert manifest["status"] == "complete" and manifest["games_total"] == 28


def test_resume_redoes_a_half_written_last_line(league_dir):
    assert run_cli("league.yaml", "--out", "a", "--no-progress")[0] == 0
    whole = _folder(league_dir / "a")
    journal = league_dir / "a" / RESULTS_FILE
    data = journal.read_bytes()
    journal.write_bytes(data[:-40])                         # the last game's line, cut short
    with pytest.raises(ResultsError, match="ends in a half-written line: the league was interrupted"):
        load_results(league_dir / "a")
    assert len(load_results(league_dir / "a", allow_partial=True)) == 4
    rc, out, err = run_cli("league.yaml", "--out", "a", "--no-progress", "--resume")
    assert rc == 0 and "1 games played" in out
    assert err.startswith(f"resume: a/{RESULTS_FILE} ended in a half-written line (") and err.count("\n") == 1
    assert journal.read_bytes() == data
    assert _folder(league_dir / "a") == whole


def test_a_failing_run_exits_1_and_resumes(league_dir, monkeypatch):
    import tpot.league.runner as runner
    assert run_cli("league.yaml", "--out", "whole", "--no-progress")[0] == 0
    real, calls = runner.play_game, []

    def flaky(*args, **kwargs):
        calls.append(1)
        if len(calls) == 3:
            raise RuntimeError("the core said no")
        return real(*args, **kwargs)
    monkeypatch.setattr(runner, "play_game", flaky)
    rc, out, err = run_cli("league.yaml", "--out", "broken", "--no-progress")
    assert rc == 1 and out == ""
    warning, err = err.split("\n", 1)     # the league starts: its schedule's warning, then the worker's traceback
    assert warning.startswith("tpot-tournament: warning: team learner: its schedule's breakpoints at games ")
    assert err.startswith("Traceback (most recent call last):")
    assert err.splitlines()[-1] == "tpot-tournament: run r000 failed: RuntimeError: the core said no"
    assert load_manifest("broken")["status"] == "failed"
    assert len(load_results("broken", allow_partial=True)) == 2
    monkeypatch.setattr(runner, "play_game", real)
    rc, out, err = run_cli("league.yaml", "--out", "broken", "--no-progress", "--resume")
    assert (rc, err) == (0, "") and "3 games played" in out
    assert _folder(league_dir / "broken") == _folder(league_dir / "whole")


def test_results_folder_errors(league_dir):
    with pytest.raises(ResultsError, match="nope: no such results folder"):
        load_results(league_dir / "nope")
    (league_dir / "empty").mkdir()
    with pytest.raises(ResultsError, match=r"not a tpot-tournament results folder \(no manifest.json\)"):
        load_results(league_dir / "empty")
    assert run_cli("league.yaml", "--out", "r", "--no-progress")[0] == 0
    assert run_cli("league.yaml", "--out", "r") == \
        (2, "", "tpot-tournament: r: already holds a league's results; add --resume to finish it, or choose another "
                "--out\n")
    assert run_cli("league.yaml", "--out", "r", "--seed", "8", "--resume") == \
        (2, "", "tpot-tournament: r: holds league 'tiny' with other settings (it differs in: seed); resume with the "
                "same league file, --set and --seed, or choose another --out\n")
    assert run_cli("league.yaml", "--out", "empty", "--resume") == \
        (2, "", "tpot-tournament: empty: nothing to resume (no manifest.json); leave out --resume to start the "
                "league\n")
    rc, out, err = run_cli("league.yaml", "--out", "r", "--resume", "--no-progress")
    assert (rc, err) == (0, "") and "0 games played" in out


def test_one_resume_hint_the_manifests_command_with_resume(league_dir):
    """load_results (and so the plots and the report) hints the command that started the league, its --set and
    --seed kept, --resume added; that command finishes the league. The start printed the schedule's warning."""
    rc, out, err = run_cli("league.yaml", "--out", "mine", "--no-progress", "--no-report",
                           "--set", "phases.training.games=2", "--seed", "9")
    assert rc == 0 and err == ("tpot-tournament: warning: team learner: its schedule's breakpoints at games 40, 80, "
                               "120 lie beyond the league's 2 training games: training ends at 0.975, not 0.01 (set "
                               "teams.learner.schedule)\n")
    with open("mine/results.jsonl", "ab") as f:
        f.write(b'{"run": 0, "pha')
    hint = ("tpot-tournament league.yaml --no-progress --no-report --set phases.training.games=2 --seed 9 --out mine "
            "--resume")
    with pytest.raises(ResultsError) as e:
        load_results("mine")
    assert str(e.value) == f"mine/results.jsonl: ends in a half-written line: the league was interrupted (finish it " \
                           f"with: {hint})"
    rc, out, err = run_cli(*shlex.split(hint)[1:])
    assert (rc, err) == (0, "resume: mine/results.jsonl ended in a half-written line (15 bytes); that game is played "
                            "again\n")
    assert len(load_results("mine")) == 4


# ---- the command end to end ----------------------------------------------------------------------

def test_quickstart_end_to_end(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    rc, out, err = run_cli(TOURNAMENTS / "quickstart.yaml", "--out", "q", "-j", "1", "--set", "game_cycles=300",
                           "--set", "phases.training.games=3", "--set", "phases.evaluation.games=1",
                           "--set", "teams.tpot-u1.alpha=0.05")
    assert rc == 0
    assert "16/16" in err and "game" in err                    # the progress bar
    lines = out.splitlines()
    assert lines[0] == "training standings"
    assert lines[1].split() == ["#", "team", "games", "W", "D", "L", "GF", "GA", "pts", "score", "Elo", "±", "95%"]
    assert "runs (cumulative score)" in lines and lines[-1].startswith("16 games played in ")
    games = load_results("q")
    assert len(games) == 16
    assert set(games[0]) == {"run", "pairing", "repeat", "phase", "game", "home", "away", "home_goals", "away_goals",
                             "seed", "cycles", "stats"}
    assert [(g["run"], g["phase"], g["game"]) for g in games[:4]] == [
        (0, "training", 0), (0, "training", 1), (0, "training", 2), (0, "evaluation", 0)]
    assert all(g["cycles"] == 300 for g in games)
    home = games[0]["stats"]["home"]
    assert games[0]["stats"]["away"] == {} and len(home["chosen"]) == 8 and home["decisions"] == sum(home["chosen"])
    manifest = load_manifest("q")
    assert manifest["package_version"] == "0.1.0" and manifest["seed"] == 1 and manifest["status"] == "complete"
    assert manifest["command"].startswith("tpot-tournament ")
    assert manifest["command"].endswith("teams.tpot-u1.alpha=0.05")
    # The resolved league is a league file that plays the same games.
    resolved = load_league("q/league.resolved.yaml")
    assert resolved.config_sha256() == manifest["config_sha256"]
    assert resolved.teams["tpot-u1"].spec.alpha == 0.05
    # A learned table plays again as a frozen team, greedily.
    table = Path("q/tables/r001-tpot-u1-vs-switching/tpot-u1.training.json")
    doc = json.loads(table.read_text())
    assert doc["format"] == "tpot-rl-qtable" and doc["meta"]["phase"] == "training" and doc["meta"]["games"] == 3
    assert load_frozen_spec(table).alpha == 0.05
    Path("frozen.yaml").write_text(f"game_cycles: 300\nteams:\n  champion: {{kind: frozen, table: {table}}}\n"
                                   f"  switching: {{kind: switching}}\nphases:\n  evaluation: {{games: 2}}\n")
    rc, out, err = run_cli("frozen.yaml", "--out", "f", "--no-progress")
    assert (rc, err) == (0, "")
    games = load_results("f")
    assert [(g["home"], g["away"]) for g in games] == [("champion", "switching")] * 2 + [("switching", "champion")] * 2
    assert games[0]["stats"]["home"]["reinforcements"] == 0       # frozen: no updates of eq. 1


def test_dry_run_prints_the_schedule_and_writes_nothing(league_dir):
    rc, out, err = run_cli("league.yaml", "--dry-run", "--set", "pairings.sides=both", "--set", "repeats=2")
    assert (rc, err) == (0, "tpot-tournament: warning: team learner: its schedule's breakpoints at games 40, 80, 120 "
                            "lie beyond the league's 3 training games: training ends at 0.9625, not 0.01 (set "
                            "teams.learner.schedule)\n")
    assert "  learner  eps (probability of a random action) 1 at game 0 -> 0.5 at game 40 -> 0.1 at game 80 -> " \
           "0.01 at game 120" in out.splitlines()
    assert out.splitlines()[-5:] == [
        "schedule: 1 pairs, both sides, 2 repeat(s): 4 runs, 20 games",
        "  r000  pairing 0   repeat 0   learner vs random",
        "  r001  pairing 1   repeat 0    random vs learner",
        "  r002  pairing 0   repeat 1   learner vs random",
        "  r003  pairing 1   repeat 1    random vs learner"]
    assert sorted(p.name for p in league_dir.iterdir()) == ["league.yaml", "teams"]


def test_validating_a_league_builds_no_runtime(monkeypatch):
    from tpot.baselines import IQLRuntime
    from tpot.teams import ScriptedRuntime, TPOTRuntime

    def refuse(*args, **kwargs):
        raise AssertionError("validation built a runtime")

    for cls in (ScriptedRuntime, TPOTRuntime, IQLRuntime):
        monkeypatch.setattr(cls, "__init__", refuse)
    for name in ("quickstart.yaml", "baselines.yaml", "paper-fig2b.yaml"):
        league = load_league(ROOT / "tournaments" / name)
        assert league.teams


def test_no_report_leaves_the_page_out(league_dir):
    assert run_cli("league.yaml", "--out", "bare", "--no-progress", "--no-report")[0] == 0
    assert (league_dir / "bare" / "results.jsonl").is_file()
    assert not (league_dir / "bare" / "report.html").exists() and not (league_dir / "bare" / "report").exists()
