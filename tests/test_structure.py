"""The core's structure: the players' code cannot reach the server's true state.

CMakeLists.txt builds csrc/src/players/ as its own object library whose include path
(TPOT_PLAYERS_INCLUDES) lacks csrc/src/server/. These tests compile the players' sources with exactly
that include path (every one must compile), show that a players' source including the server's state
header does not, and check that no include in the players' reach steps out of its folder with a
relative path (which an include path cannot stop)."""

import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "csrc" / "src"
PLAYERS = SRC / "players"
CXX = shutil.which("c++") or shutil.which("g++")

pytestmark = pytest.mark.skipif(CXX is None, reason="needs a C++ compiler")


def players_include_dirs() -> list[Path]:
    """The players' include directories, as CMakeLists.txt sets them."""
    text = (ROOT / "CMakeLists.txt").read_text()
    m = re.search(r"set\(TPOT_PLAYERS_INCLUDES ([^)]*)\)", text)
    assert m, "CMakeLists.txt must set TPOT_PLAYERS_INCLUDES"
    subs = {"${TPOT_INCLUDE}": str(ROOT / "csrc" / "include"), "${TPOT_SRC}": str(SRC)}
    dirs = []
    for word in m.group(1).split():
        for k, v in subs.items():
            word = word.replace(k, v)
        dirs.append(Path(word))
    return dirs


def compile_players_source(path: Path) -> subprocess.CompletedProcess:
    args = [CXX, "-std=c++17", "-fsyntax-only", "-Wall"]
    args += [f"-I{d}" for d in players_include_dirs()]
    return subprocess.run(args + [str(path)], capture_output=True, text=True)


def test_the_players_include_path_lacks_the_server():
    dirs = players_include_dirs()
    assert SRC / "server" not in dirs and SRC not in dirs
    assert SRC / "players" in dirs and SRC / "senses" in dirs
    # The library really builds the players with that path.
    text = (ROOT / "CMakeLists.txt").read_text()
    assert "target_include_directories(tpot_players PRIVATE ${TPOT_PLAYERS_INCLUDES})" in text


@pytest.mark.parametrize("source", sorted(p.name for p in PLAYERS.glob("*.cpp")))
def test_players_sources_compile_without_the_server(source):
    r = compile_players_source(PLAYERS / source)
    assert r.returncode == 0, r.stderr


@pytest.mark.parametrize("header", ["server.hpp", "senses.hpp", "match.hpp"])
def test_a_players_source_that_includes_the_server_does_not_compile(tmp_path, header):
    probe = PLAYERS / f"_probe_{header.replace('.', '_')}.cpp"
    probe.write_text(f'#include "players.hpp"\n#include "{header}"\nint probe() {{ return 0; }}\n')
    try:
        r = compile_players_source(probe)
    finally:
        probe.unlink()
    assert r.returncode != 0
    # senses.hpp is on the path (beside sensation.hpp) but needs server.hpp, which is not
    missing = "server.hpp" if header == "senses.hpp" else header
    assert f"{missing}: No such file or directory" in r.stderr, r.stderr


def test_no_include_in_the_players_reach_steps_out_of_its_folder():
    reach = [PLAYERS, SRC / "senses", SRC / "common"]
    for folder in reach:
        for f in folder.iterdir():
            if f.suffix not in (".cpp", ".hpp") or f.name in ("senses.hpp", "perception.cpp"):
                continue  # the senses' own files are the server's side
            for inc in re.findall(r'#include\s+"([^"]+)"', f.read_text()):
                assert "/" not in inc or inc.startswith("tpot/"), f"{f.relative_to(ROOT)} includes {inc}"
