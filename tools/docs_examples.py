#!/usr/bin/env python3
"""Regenerates the example outputs that docs/ shows from this build, or says which no longer match it.

    python tools/docs_examples.py            # rewrite every shown output in README.md and docs/*.md
    python tools/docs_examples.py --check    # list the ones that differ (exit 1), change nothing

A shown output is a fenced block right after a marker line naming the command that prints it:

    <!-- output of: python tools/replay.py list out/quickstart -->

The command is one of the README's: ``tpot-tournament ARGS`` or ``python tools/NAME.py ARGS``, optionally
followed by ``| grep [-v] 'REGEX'`` (keep, or drop, the lines that match), for a line that holds a wall
time. Every command runs in one scratch folder where ``out/quickstart`` is the default league's results
folder, as the README's ``bash tools/bootstrap.sh league`` leaves it (played here with --no-report), and
the tools run in this process. tests/test_docs.py runs --check: an example that no longer matches what
the code prints fails the suite.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.util
import io
import os
import re
import shlex
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tpot.league.cli import main as tournament_main  # noqa: E402

DOCS = ROOT / "docs"
MARKER = re.compile(r"^<!-- output of: (.+?) -->$")
QUICKSTART = "tpot-tournament tournaments/quickstart.yaml"


class ExampleError(Exception):
    """A marker whose command cannot run (a typo in the docs): one line."""


def _tool(name: str):
    path = ROOT / "tools" / name
    if not path.is_file():
        raise ExampleError(f"no tool {name}")
    if str(path.parent) not in sys.path:          # the tools import their helpers (_plotcli) beside them
        sys.path.insert(0, str(path.parent))
    spec = importlib.util.spec_from_file_location(f"docs_example_{path.stem}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _run(words: list[str]) -> tuple[int, str]:
    """(exit status, stdout) of one command, in this process and the current folder."""
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
        if words[0] == "tpot-tournament":
            rc = tournament_main(words[1:])
        elif words[0] == "python" and len(words) > 1 and words[1].startswith("tools/"):
            rc = _tool(words[1][len("tools/"):]).main(words[2:])
        else:
            raise ExampleError(f"not a command the docs run: {shlex.join(words)}")
    return rc or 0, out.getvalue()


class Scratch:
    """A folder holding out/quickstart, where the docs' commands run, each once."""

    def __init__(self, folder: Path):
        self.folder = folder
        (folder / "tournaments").symlink_to(ROOT / "tournaments")
        self.outputs: dict[str, str] = {}
        self.outputs[QUICKSTART] = self._in_folder(
            (QUICKSTART + " --no-progress --no-report").split(), QUICKSTART)

    def _in_folder(self, words: list[str], command: str) -> str:
        old = Path.cwd()
        os.chdir(self.folder)
        try:
            rc, text = _run(words)
        finally:
            os.chdir(old)
        if rc != 0:
            raise ExampleError(f"{command}: exit status {rc}")
        return text

    def output(self, marker_command: str) -> list[str]:
        """The lines that `marker_command` (COMMAND [| grep [-v] 'REGEX']) prints."""
        command, _, pipe = marker_command.partition("|")
        command = command.strip()
        if command not in self.outputs:
            self.outputs[command] = self._in_folder(shlex.split(command), command)
        lines = self.outputs[command].splitlines()
        if pipe:
            words = shlex.split(pipe)
            invert = words[1:2] == ["-v"]
            if words[0] != "grep" or len(words) != 2 + invert:
                raise ExampleError(f"{marker_command}: the only filter is | grep [-v] 'REGEX'")
            pattern = re.compile(words[-1])
            lines = [line for line in lines if bool(pattern.search(line)) != invert]
        return lines


def examples(text: str) -> list[tuple[int, str, int, int]]:
    """(marker line number from 1, command, first and past-last line index of the block's body) of each
    marked block of a document."""
    lines = text.splitlines()
    found = []
    for i, line in enumerate(lines):
        m = MARKER.match(line)
        if not m:
            continue
        if i + 1 >= len(lines) or not lines[i + 1].startswith("```"):
            raise ExampleError(f"line {i + 1}: a marker must be followed by a fenced block")
        end = next((j for j in range(i + 2, len(lines)) if lines[j].startswith("```")), None)
        if end is None:
            raise ExampleError(f"line {i + 1}: the block is not closed")
        found.append((i + 1, m.group(1), i + 2, end))
    return found


def regenerate(text: str, scratch: Scratch) -> tuple[str, list[tuple[int, str]]]:
    """The document with every marked block rewritten, and (line, command) of the blocks that changed."""
    lines = text.splitlines()
    changed = []
    for marker_line, command, start, end in reversed(examples(text)):
        new = scratch.output(command)
        if lines[start:end] != new:
            changed.append((marker_line, command))
            lines[start:end] = new
    return "\n".join(lines) + ("\n" if text.endswith("\n") else ""), sorted(changed)


def documents() -> list[Path]:
    """The README and docs/*.md."""
    return [ROOT / "README.md", *sorted(DOCS.glob("*.md"))]


def update(docs: list[Path], folder: Path, write: bool) -> list[str]:
    """`FILE:LINE: COMMAND` for each shown output that differs from what this build prints (commands run in
    `folder`); with `write`, those blocks are rewritten."""
    scratch = Scratch(folder)
    out = []
    for path in docs:
        text = path.read_text(encoding="utf-8")
        new, changed = regenerate(text, scratch)
        shown = path.relative_to(ROOT) if path.is_relative_to(ROOT) else path
        out += [f"{shown}:{line}: {command}" for line, command in changed]
        if changed and write:
            path.write_text(new, encoding="utf-8")
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="docs_examples.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="list the shown outputs that differ; change nothing")
    args = ap.parse_args(argv)
    try:
        with tempfile.TemporaryDirectory(prefix="tpot-docs-") as tmp:
            differ = update(documents(), Path(tmp), write=not args.check)
    except ExampleError as e:
        print(f"docs_examples.py: {e}", file=sys.stderr)
        return 2
    for line in differ:
        print(("stale: " if args.check else "rewritten: ") + line)
    return 1 if args.check and differ else 0


if __name__ == "__main__":
    sys.exit(main())
