"""The outputs README.md and docs/ show are what this build prints (tools/docs_examples.py): each fenced
block after an ``<!-- output of: COMMAND -->`` marker is compared, line for line, with the command's
output on the default league's folder."""

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _tool():
    spec = importlib.util.spec_from_file_location("docs_examples_test", ROOT / "tools" / "docs_examples.py")
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    return tool


TOOL = _tool()


@pytest.fixture(scope="module")
def scratch(tmp_path_factory):
    """The default league played once (about 10 s), for every example."""
    return TOOL.Scratch(tmp_path_factory.mktemp("docs"))


def test_every_shown_output_is_what_this_build_prints(scratch):
    markers = 0
    for path in TOOL.documents():
        text = path.read_text(encoding="utf-8")
        markers += len(TOOL.examples(text))
        _, changed = TOOL.regenerate(text, scratch)
        assert changed == [], f"{path.relative_to(ROOT)}: stale outputs at {changed}; python tools/docs_examples.py " \
                              "writes them again"
    assert markers >= 4          # docs/league.md's standings, docs/tools.md's summary line, replay list and info


def test_a_shown_line_that_the_code_no_longer_prints_is_found_and_rewritten(scratch):
    shown = scratch.output("python tools/replay.py list out/quickstart")
    assert shown[0].startswith("r000-tpot-u1-vs-random/training-g0000  tpot-u1 ")
    doc = ("Recordings:\n\n<!-- output of: python tools/replay.py list out/quickstart -->\n```\n"
           "r000-tpot-u1-vs-random/training-g0000  tpot-u1 9 - 9 random\n```\n")
    new, changed = TOOL.regenerate(doc, scratch)
    assert changed == [(3, "python tools/replay.py list out/quickstart")]
    assert new == "Recordings:\n\n<!-- output of: python tools/replay.py list out/quickstart -->\n```\n" + \
        "".join(line + "\n" for line in shown) + "```\n"
    assert TOOL.regenerate(new, scratch) == (new, [])


def test_the_filter_and_bad_markers():
    with pytest.raises(TOOL.ExampleError, match="^no tool nope.py$"):
        _Fake().output("python tools/nope.py")
    with pytest.raises(TOOL.ExampleError, match="^not a command the docs run: ls -l$"):
        _Fake().output("ls -l")
    with pytest.raises(TOOL.ExampleError, match="^line 1: a marker must be followed by a fenced block$"):
        TOOL.examples("<!-- output of: tpot-tournament x.yaml -->\ntext\n")
    assert _Fake().output("tpot-tournament x.yaml | grep -v 'b'") == ["a", "c"]
    assert _Fake().output("tpot-tournament x.yaml | grep '^[bc]'") == ["b", "c"]


class _Fake(TOOL.Scratch):
    """A scratch folder whose one command has printed three lines."""

    def __init__(self):
        self.outputs = {"tpot-tournament x.yaml": "a\nb\nc\n"}

    def _in_folder(self, words, command):
        return TOOL._run(words)[1]
