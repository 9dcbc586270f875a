"""The league command run in-process, as the tests of leagues, reliability and fuzzing use it."""

import contextlib
import io
from pathlib import Path

from tpot.league.cli import main


def run_cli(*args) -> tuple[int, str, str]:
    """tpot-tournament ARGS in this process: (exit code, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main([str(a) for a in args])
    return rc, out.getvalue(), err.getvalue()


def snapshot(folder: Path) -> dict:
    """Every file below `folder` (bytes), but the lock's note of its last holder."""
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*"))
            if p.is_file() and p.name != ".lock"}
