"""The files a team reads (learned tables, pass models), read through one door so that they can travel.

A league validates its teams where it starts, then plays them wherever its executor puts them: in this
process, in worker processes, or on the nodes of a Ray cluster, which need not share a filesystem with
the machine that started the league. So the main process reads every file a run's teams name into the
run's task (:func:`tpot.league.runner.make_task`), and the worker plays the run inside
:func:`provide`, where :func:`read_text` answers from the task rather than from the disk: a path means
the same bytes on every node, and a file changed or removed after the league started changes nothing.
Outside :func:`provide`, :func:`read_text` reads the disk.
"""

from __future__ import annotations

import contextlib
import os
from pathlib import Path
from typing import Iterator, Mapping

_provided: dict[str, str] = {}      # path as the team names it -> the file's text (the run being played)


@contextlib.contextmanager
def provide(files: Mapping[str, str]) -> Iterator[None]:
    """Within the block, :func:`read_text` of each path in `files` returns its text from `files`."""
    saved = dict(_provided)
    _provided.update(files)
    try:
        yield
    finally:
        _provided.clear()
        _provided.update(saved)


def read_text(path: str | os.PathLike, max_bytes: int | None = None) -> str:
    """The text of a file a team names: the provided copy when there is one, else the file (UTF-8).
    OSError when it cannot be read; ValueError when it is larger than `max_bytes` or not UTF-8."""
    key = str(path)
    if key in _provided:
        text = _provided[key]
    else:
        p = Path(path)
        with open(p, "rb") as f:
            size = os.fstat(f.fileno()).st_size
            if max_bytes is not None and size > max_bytes:
                raise ValueError(f"{path}: {size} bytes, more than the {max_bytes} such a file may hold")
            data = f.read()
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError as e:
            raise ValueError(f"{path}: not UTF-8 text ({e.reason} at byte {e.start})") from None
    if max_bytes is not None and len(text) > max_bytes:
        raise ValueError(f"{path}: {len(text)} characters, more than the {max_bytes} such a file may hold")
    return text
