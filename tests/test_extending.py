"""docs/core.md "Extending": its two worked examples, applied to a copy of the tree, do what the page says.

- The defensive team: the patch touches at most two files (tpot.h, players/teams.cpp); the core built from
  the patched copy knows the kind, Python picks it up without an edit (tpot._core reads the kinds from the
  library), a game plays, the team kicks to the targets its policy names, and a league may name it.
- The feature e = near: the patch touches at most two files (here one, tpot/features.py); a TPOT-RL team
  with feature near plays a game, its values are the hand-computed ones, and a league may name it.
"""

import os
import re
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

import tpot._core

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "core.md"


def doc_patches() -> list[str]:
    section = DOC.read_text().split("## Extending", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```diff\n(.*?)```", section, re.S)


def patched_files(patch: str) -> list[str]:
    return re.findall(r"^\+\+\+ b/(\S+)", patch, re.M)


def apply(patch: str, tree: Path) -> None:
    r = subprocess.run(["patch", "-p1", "--batch", "--forward", "-d", str(tree)], input=patch, text=True,
                       capture_output=True)
    assert r.returncode == 0, f"the patch in docs/core.md no longer applies:\n{r.stdout}{r.stderr}"


def tool(name: str) -> str:
    """A build tool from the environment running the tests (the bootstrap's .venv has cmake and ninja)."""
    here = Path(sysconfig.get_path("scripts")) / name
    found = str(here) if here.is_file() else shutil.which(name)
    if found is None:
        pytest.fail(f"{name} is needed to build the core (bash tools/bootstrap.sh test installs it)")
    return found


def run_python(code: str, env: dict) -> str:
    # from / so that the checkout's own tpot (the working directory's) does not shadow the patched copy
    r = subprocess.run([sys.executable, "-c", code], env={**os.environ, **env}, capture_output=True, text=True,
                       cwd="/", timeout=300)
    assert r.returncode == 0, r.stderr
    return r.stdout


LEAGUE = """\
name: extending
teams:
  new: {team}
  random: {{kind: random}}
phases:
  training: {{games: 1}}
pairings:
  pairs: [[new, random]]
"""


def dry_run(league: Path, env: dict) -> int:
    r = subprocess.run([sys.executable, "-m", "tpot.league.cli", str(league), "--dry-run"],
                       env={**os.environ, **env}, capture_output=True, text=True, cwd="/")
    assert r.returncode == 0, r.stderr
    return r.returncode


def test_the_doc_has_both_examples_of_at_most_two_files():
    team, feature = doc_patches()
    assert patched_files(team) == ["csrc/include/tpot/tpot.h", "csrc/src/players/teams.cpp"]
    assert patched_files(feature) == ["tpot/features.py"]


def test_a_new_scripted_team(tmp_path):
    team, _ = doc_patches()
    tree = tmp_path / "tree"
    tree.mkdir()
    shutil.copy(ROOT / "CMakeLists.txt", tree)
    shutil.copytree(ROOT / "csrc", tree / "csrc")
    apply(team, tree)
    build = tmp_path / "build"
    # -O1 without link-time optimisation: a quick build; the example's behaviour does not depend on it.
    subprocess.run([tool("cmake"), "-S", str(tree), "-B", str(build), "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Debug",
                    "-DCMAKE_CXX_FLAGS=-O1", "-DCMAKE_INTERPROCEDURAL_OPTIMIZATION=OFF", "-DTPOT_COPY_TO_SOURCE=OFF",
                    f"-DCMAKE_MAKE_PROGRAM={tool('ninja')}"], check=True, capture_output=True)
    r = subprocess.run([tool("cmake"), "--build", str(build)], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout[-3000:]
    out = run_python("""
import numpy as np
from tpot import _core
from tpot.match import Match, Team
from tpot.teams import SCRIPTED_KINDS
assert "defensive" in SCRIPTED_KINDS, SCRIPTED_KINDS
m = Match(Team("defensive"), Team("random"), seed=3)
m.play()
actions = []
while len(ev := m.events()):
    actions += ev[(ev["kind"] == _core.EVENT["decision"]) & (ev["team"] == 0)]["mode"].tolist()
# its kicks go to the halfway flags (3, 4) and the opponent corners (1, 2) only
assert len(actions) > 20 and set(actions) <= {1, 2, 3, 4} and {3, 4} & set(actions), actions
print("score", m.score, "decisions", len(actions))
""", {"TPOT_CORE_LIB": str(build / "libtpot_core.so")})
    assert out.startswith("score")
    (tmp_path / "league.yaml").write_text(LEAGUE.format(team="{kind: defensive}"))
    assert dry_run(tmp_path / "league.yaml", {"TPOT_CORE_LIB": str(build / "libtpot_core.so")}) == 0


def test_a_new_feature(tmp_path):
    _, feature = doc_patches()
    tree = tmp_path / "tree"
    shutil.copytree(ROOT / "tpot", tree / "tpot", ignore=shutil.ignore_patterns("*.so", "__pycache__"))
    apply(feature, tree)
    lib = tpot._core.lib._name
    out = run_python("""
import numpy as np
from tpot.features import FEATURES, make_feature
from tpot.game import play_game
from tpot.teams import ScriptedSpec, TPOTSpec
e = make_feature("near")
d = {"ball_pos": np.array([10.0, 0.0]), "target_pos": np.array([[52.5, 0.0], [0.0, 34.0], [-52.5, -34.0]])}
assert e.n_values == 2 and e.values(d, 3) == [0, 0, 0], e.values(d, 3)
d["ball_pos"] = np.array([30.0, 10.0])        # 24.6 m, 38.4 m and 91.3 m from the three targets
assert e.values(d, 3) == [1, 0, 0], e.values(d, 3)
d["ball_pos"] = np.array([0.0, 20.0])         # 56.2 m, 14 m and 75.3 m
assert e.values(d, 3) == [0, 1, 0], e.values(d, 3)
learner = TPOTSpec("near-team", feature="near").runtime(seed=0)
opponent = ScriptedSpec("random", kind="random").runtime()
result = play_game((learner, opponent), seed=1, game=0)
assert learner.learner.stats.decisions.sum() > 0
print("score", result.score)
""", {"PYTHONPATH": str(tree), "TPOT_CORE_LIB": str(lib)})
    assert out.startswith("score")
    (tmp_path / "league.yaml").write_text(LEAGUE.format(team="{kind: tpot-rl, feature: near}"))
    env = {"PYTHONPATH": str(tree), "TPOT_CORE_LIB": str(lib)}
    assert dry_run(tmp_path / "league.yaml", env) == 0
    (tmp_path / "league.yaml").write_text(LEAGUE.format(team="{kind: tpot-rl, feature: near, n_values: 3}"))
    r = subprocess.run([sys.executable, "-m", "tpot.league.cli", str(tmp_path / "league.yaml"), "--dry-run"],
                       env={**os.environ, **env}, capture_output=True, text=True, cwd="/")
    assert r.returncode == 2
    assert r.stderr.endswith("league.yaml:3: teams.new.n_values: e = near has |U| = 2 (far, near), got 3\n"), r.stderr
