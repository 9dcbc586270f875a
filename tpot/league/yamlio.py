"""YAML in, with every key's file and line remembered, duplicate keys refused, and one-line errors.

Configs are read with PyYAML's safe loader (plain data only: nothing is executed or imported from a
config). The loader differs from ``yaml.safe_load`` in two ways: a key written twice in one mapping is an
error (PyYAML keeps the last one silently), and mappings and lists come back as :class:`YDict` and
:class:`YList`, which carry the location of each key and value so that validation can say where a value
was written. Every problem is a :class:`ConfigError`, printed as one line::

    tournaments/quickstart.yaml:12: teams.learner.alpha: must be within (0, 1], got 1.5
"""

from __future__ import annotations

import difflib
import os
import re
from pathlib import Path
from typing import Iterable, NamedTuple

import yaml
from yaml.nodes import MappingNode, ScalarNode, SequenceNode


class Loc(NamedTuple):
    """Where a value was written: a file (as shown to the user) and a 1-based line."""

    file: str
    line: int


class ConfigError(Exception):
    """A bad input: ``FILE:LINE: where: what is wrong`` (what is wrong may end with "did you mean ...")."""

    def __init__(self, loc: Loc, where: str, what: str):
        super().__init__(f"{loc.file}:{loc.line}: {where}: {what}")
        self.loc, self.where, self.what = loc, where, what


class YDict(dict):
    """A mapping read from YAML: ``loc`` of the mapping, ``key_locs[k]`` and ``value_locs[k]`` of each entry."""

    def __init__(self, *args, loc: Loc | None = None, base_dir: Path | None = None, **kwargs):
        super().__init__(*args, **kwargs)
        self.loc = loc or Loc("<none>", 1)
        self.base_dir = base_dir or Path.cwd()   # relative paths written in this mapping start here
        self.key_locs: dict = {}
        self.value_locs: dict = {}
        self.base_dirs: dict = {}                  # per key, where a merge or --set brought it from elsewhere

    def base_dir_of(self, key) -> Path:
        return self.base_dirs.get(key, self.base_dir)

    def key_loc(self, key) -> Loc:
        return self.key_locs.get(key, self.loc)

    def value_loc(self, key) -> Loc:
        return self.value_locs.get(key, self.key_loc(key))


class YList(list):
    """A list read from YAML: ``loc`` of the list, ``item_locs[i]`` of each item."""

    def __init__(self, *args, loc: Loc | None = None):
        super().__init__(*args)
        self.loc = loc or Loc("<none>", 1)
        self.item_locs: list = []

    def item_loc(self, i: int) -> Loc:
        return self.item_locs[i] if 0 <= i < len(self.item_locs) else self.loc


def display_path(path: str | os.PathLike) -> str:
    """A path as errors show it: relative to the working directory when below it, else absolute."""
    p = Path(path).resolve()
    try:
        return str(p.relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(p)


def suggest(name, options: Iterable) -> str:
    """' (did you mean 'x'?)' for the closest of options, or ''."""
    if not isinstance(name, str):
        return ""
    close = difflib.get_close_matches(name, [str(o) for o in options], n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _make_loader(file: str, base_dir: Path):
    class Loader(yaml.SafeLoader):
        pass

    def mark_loc(mark) -> Loc:
        return Loc(file, mark.line + 1)

    def construct_map(loader, node):
        data = YDict(loc=mark_loc(node.start_mark), base_dir=base_dir)
        yield data
        loader.flatten_mapping(node)
        for key_node, value_node in node.value:
            key = loader.construct_object(key_node, deep=True)
            try:
                hash(key)
            except TypeError:
                raise yaml.constructor.ConstructorError(None, None, "a key must be a plain value, not a list or "
                                                        "mapping", key_node.start_mark) from None
            data[key] = loader.construct_object(value_node, deep=True)
            data.key_locs[key] = mark_loc(key_node.start_mark)
            data.value_locs[key] = mark_loc(value_node.start_mark)

    def construct_seq(loader, node):
        data = YList(loc=mark_loc(node.start_mark))
        yield data
        for item in node.value:
            data.append(loader.construct_object(item, deep=True))
            data.item_locs.append(mark_loc(item.start_mark))

    Loader.add_constructor("tag:yaml.org,2002:map", construct_map)
    Loader.add_constructor("tag:yaml.org,2002:seq", construct_seq)
    return Loader


_MERGE = "tag:yaml.org,2002:merge"


def _refuse_duplicates(node, file: str, where: str, seen_nodes: set) -> None:
    """Walks the composed document: a key written twice in one mapping is an error. Keys brought in by a
    merge (<<) may be overridden, as YAML intends."""
    if id(node) in seen_nodes:
        return
    seen_nodes.add(id(node))
    if isinstance(node, MappingNode):
        first: dict = {}
        for key_node, value_node in node.value:
            if isinstance(key_node, ScalarNode) and key_node.tag != _MERGE:
                key = key_node.value
                if key in first:
                    raise ConfigError(Loc(file, key_node.start_mark.line + 1), where or "league",
                                      f"duplicate key {key!r} (first at line {first[key]})")
                first[key] = key_node.start_mark.line + 1
                child = f"{where}.{key}" if where else key
            else:
                child = where
            _refuse_duplicates(value_node, file, child, seen_nodes)
    elif isinstance(node, SequenceNode):
        for i, item in enumerate(node.value):
            _refuse_duplicates(item, file, f"{where}[{i}]", seen_nodes)


MAX_YAML_BYTES = 1 << 20      # a league or team file; the shipped ones are under 4 KiB
MAX_YAML_NODES = 20_000       # scalars, lists and mappings in one document (the shipped ones: under 400);
                              # PyYAML composes 5,000 to 20,000 a second


def _count_nodes(loader_class):
    """Makes the loader refuse a document of more than MAX_YAML_NODES nodes while composing it, before the
    time it takes grows with a huge list (aliases are counted once: they share their node)."""
    def compose_node(self, parent, index):
        self.node_count = getattr(self, "node_count", 0) + 1
        if self.node_count > MAX_YAML_NODES:
            raise yaml.YAMLError(f"more than {MAX_YAML_NODES} values in one document")
        return yaml.composer.Composer.compose_node(self, parent, index)
    loader_class.compose_node = compose_node
    return loader_class


def parse_yaml(text: str, file: str, root: str = "", base_dir: Path | None = None):
    """Parses one YAML document (safe: plain data only). Raises ConfigError with the file and line; `root`
    is the path errors give the document's top level ("" for a league file, e.g. "teams.learner" for a
    team file); `base_dir` is where relative paths in it start (default the working directory)."""
    if len(text) > MAX_YAML_BYTES:
        raise ConfigError(Loc(file, 1), "YAML", f"{len(text)} characters: more than a league's YAML holds "
                                                f"(at most {MAX_YAML_BYTES})")
    loader = None
    try:
        loader = _count_nodes(_make_loader(file, base_dir or Path.cwd()))(text)   # reading refuses NUL and
        node = loader.get_single_node()                                           # control characters
        if node is None:
            return None
        _refuse_duplicates(node, file, root, set())
        return loader.construct_document(node)
    except ConfigError:
        raise
    except yaml.MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        line = mark.line + 1 if mark is not None else 1
        what = "; ".join(str(x) for x in (e.context, e.problem) if x) or "not valid YAML"
        raise ConfigError(Loc(file, line), "YAML", " ".join(what.split())) from None
    except yaml.reader.ReaderError as e:
        line = text.count("\n", 0, e.position) + 1
        char = f"#x{e.character:04x}" if isinstance(e.character, int) else repr(e.character)
        raise ConfigError(Loc(file, line), "YAML", f"character {char} is not allowed ({e.reason})") from None
    except yaml.YAMLError as e:
        raise ConfigError(Loc(file, 1), "YAML", " ".join(str(e).split())) from None
    except RecursionError:
        raise ConfigError(Loc(file, 1), "YAML", "nested too deeply") from None
    except ValueError as e:      # e.g. an integer beyond Python's 4300-digit limit for converting text
        digits = re.search(r"integer string conversion: value has (\d+) digits", str(e))
        what = (f"must hold finite numbers, got an integer of {digits.group(1)} digits" if digits
                else " ".join(str(e).split()))
        raise ConfigError(Loc(file, 1), "YAML", what) from None
    finally:
        if loader is not None:
            loader.dispose()


def read_yaml(path: str | os.PathLike, shown: str | None = None, root: str = ""):
    """Reads and parses a YAML file; `shown` is the name errors use (default :func:`display_path`)."""
    shown = shown or display_path(path)
    try:
        size = os.stat(path).st_size
        if size > MAX_YAML_BYTES:
            raise ConfigError(Loc(shown, 1), "YAML", f"{size} bytes: more than a league's YAML holds "
                                                     f"(at most {MAX_YAML_BYTES})")
        text = Path(path).read_text(encoding="utf-8")
    except UnicodeDecodeError as e:
        raise ConfigError(Loc(shown, 1), "YAML", f"not UTF-8 text ({e.reason})") from None
    except OSError as e:
        raise ConfigError(Loc(shown, 1), "file", e.strerror or str(e)) from None
    return parse_yaml(text, shown, root, Path(path).resolve().parent)
