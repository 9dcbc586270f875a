"""The team kinds a league can name: one table, :data:`TEAM_KINDS` (at the end of this module).

Each kind has its spec dataclass (the YAML fields, by their annotations; ``spec.runtime(seed)`` is the
live team, ``spec.check()`` what the runtime would refuse), the fields it fixes, its rules (ranges,
choices and whole-spec checks, see :mod:`tpot.league.fields`), and for a learning kind the format of the
tables it saves and their loader. The scripted kinds are the core's own (``tpot._core.SCRIPTED_KINDS``,
from the library's tp_team_kind). ``frozen`` plays a saved table (a file a league wrote under
``tables/``, ``TPOTLearner.save`` or ``IQLRuntime.save``) greedily, without learning.
"""

from __future__ import annotations

import functools
import importlib.util
from dataclasses import dataclass, field
from typing import Callable

from .. import _core, baselines, learner
from ..features import FEATURES, n_values_problem
from ..learner import read_table
from ..teams import SCRIPTED_KINDS, ScriptedSpec, TPOTSpec, load_frozen_spec
from ..match import PASS_CHOICES
from .fields import Context, KindRules, in_range, non_empty, one_of, points_on_pitch
from .yamlio import ConfigError, YDict, YList, display_path, suggest


@dataclass(frozen=True)
class FrozenSpec:
    """A saved TPOT-RL table played greedily (kind ``frozen``); `table` is the file, found relative to the
    YAML file that names it."""

    name: str
    table: str = field(metadata={"path": True})

    def tpot_spec(self):
        """The team the table was learned by, frozen (its spec's frozen_from = the table): the loader of the
        kind whose tables have the file's format (a TPOT-RL table when none has)."""
        doc = read_table(self.table)
        fmt = doc.get("format") if isinstance(doc, dict) else None
        kind = next((k for k in TEAM_KINDS.values() if k.table_format is not None and k.table_format == fmt),
                    TEAM_KINDS["tpot-rl"])
        return kind.load_frozen(self.table, name=self.name)

    def check(self) -> None:
        self.tpot_spec().check()

    def runtime(self, seed: int = 0):
        return self.tpot_spec().runtime(seed)


@dataclass(frozen=True)
class ExternalSpec:
    """Another team's program (kind ``external``): `command` is its start script as RoboCup teams ship it,
    run by a shell with ``{host}`` and ``{port}`` filled in (the game's rcssserver); it plays only on
    rcssserver (a league's ``server: rcssserver``). See docs/league.md."""

    name: str
    command: str = ""
    connect_timeout_s: float = 30.0

    def check(self) -> None:
        if not self.command.strip():
            raise ValueError("an external team needs its command")

    def runtime(self, seed: int = 0):
        from ..rcss import ExternalRuntime
        return ExternalRuntime(self)

    def to_dict(self) -> dict:
        return {"name": self.name, "command": self.command, "connect_timeout_s": self.connect_timeout_s,
                "type": "external"}


def _external_check(spec: "ExternalSpec", body: YDict, where: str, ctx: Context) -> None:
    if "{port}" not in spec.command:
        raise ConfigError(body.value_loc("command"), f"{where}.command",
                          "must name the server's port as {port} (and its address as {host}), got "
                          f"{spec.command[:60]!r}")


EXTERNAL_RULES = KindRules(fields={"command": non_empty, "connect_timeout_s": in_range(1.0, 600.0, "s")},
                           checks=[_external_check])


# ---- the pass model that e = dt needs ------------------------------------------------------------

@functools.lru_cache(maxsize=None)
def pass_model_problem(name: str) -> str | None:
    """Why pass model `name` cannot be loaded here, or None when it can."""
    if importlib.util.find_spec("tpot.passmodel") is None:
        return "e = dt needs a pass model, and this installation has none (the module tpot.passmodel is missing)"
    try:
        from ..passmodel import load_nodes
        load_nodes(name)
    except Exception as e:  # noqa: BLE001 - whatever the loader refuses is reported as one line
        return f"cannot load pass model {name!r}: {' '.join(str(e).split())}"
    return None


def _check_dt(spec: TPOTSpec, body: YDict, where: str) -> None:
    if spec.feature == "dt":
        problem = pass_model_problem(spec.pass_model)
        if problem:
            key = "pass_model" if "pass_model" in body else "feature"
            raise ConfigError(body.value_loc(key), f"{where}.{key}", problem)


# ---- tpot-rl --------------------------------------------------------------------------------------

R_O_NAMES = ("q_max", "corner", "goal_kick", "kick_in_own_end", "kick_in_their_end")   # tpot.reward.RewardConfig


def _r_o_names(value, where, loc, ctx, raw=None):
    for name, _ in value:
        if name not in R_O_NAMES:
            at = raw.key_loc(name) if isinstance(raw, YDict) else loc
            raise ConfigError(at, where, f"unknown r_o entry {name!r}; choose among {', '.join(R_O_NAMES)}"
                                         f"{suggest(name, R_O_NAMES)}")


def _tpot_check(spec: TPOTSpec, body: YDict, where: str, ctx: Context) -> None:
    loc = body.value_loc
    problem = n_values_problem(spec.feature, spec.n_values)
    if problem:
        raise ConfigError(loc("n_values"), f"{where}.n_values", f"{problem}, got {spec.n_values}")
    n = spec.resolved_n_values()
    if spec.W is not None:
        bad = [u for u in spec.W if not 0 <= u < n]
        if not spec.W or bad:
            U = "{" + ", ".join(map(str, range(n))) + "}"
            raise ConfigError(loc("W"), f"{where}.W", f"must be a non-empty subset of U = {U} (|U| = {n}), "
                                                      f"got [{', '.join(map(str, spec.W))}]")
    sched = spec.schedule
    if not sched:
        raise ConfigError(loc("schedule"), f"{where}.schedule", "needs at least one [game, value] point")
    for i, (g, v) in enumerate(sched):
        w = f"{where}.schedule[{i}]"
        at = body["schedule"].item_loc(i) if isinstance(body.get("schedule"), list) else loc("schedule")
        if g < 0:
            raise ConfigError(at, w, f"game must be at least 0, got {g:g}")
        if i and g <= sched[i - 1][0]:
            raise ConfigError(at, w, f"games must increase strictly, got {g:g} after {sched[i - 1][0]:g}")
        if spec.exploration == "epsilon" and not 0.0 <= v <= 1.0:
            raise ConfigError(at, w, f"the probability of a random action must be within [0, 1], got {v:g}")
        if spec.exploration == "boltzmann" and v < 0.0:
            raise ConfigError(at, w, f"the Boltzmann temperature must be at least 0, got {v:g}")
    if spec.sample_cycles > spec.t_lim:
        raise ConfigError(loc("sample_cycles"), f"{where}.sample_cycles",
                          f"must be at most t_lim = {spec.t_lim} cycles, got {spec.sample_cycles}")
    _check_dt(spec, body, where)


_PLACES = {
    "formation": points_on_pitch(_core.TEAM_SIZE, _core.TEAM_SIZE),
    "targets": points_on_pitch(1, _core.MAX_TARGETS),
    "goalie": in_range(-1, _core.TEAM_SIZE - 1),
    "view": one_of(_core.VIEW_MODES),
}

TPOT_RULES = KindRules(fields={
    "feature": one_of(tuple(FEATURES)),
    "n_values": in_range(1, 16),
    "alpha": in_range(0.0, 1.0, lo_open=True),
    "exploration": one_of(("epsilon", "boltzmann")),
    "empty": one_of(("random", "estimate")),
    "t_lim": in_range(1, 100_000, "cycles"),
    "sample_cycles": in_range(1, 100_000, "cycles"),
    "phi": in_range(1.0, 1e6),
    "r_o": _r_o_names,
    "heur_threshold": in_range(0.0, 1.0),
    "pass_model": non_empty,
    **_PLACES,
}, checks=[_tpot_check], hidden={"frozen_from"})

def _scripted_check(spec, body: YDict, where: str, ctx: Context) -> None:
    if spec.kind == "switching" and spec.passing == "pass-model":
        problem = pass_model_problem(spec.pass_model)
        if problem:
            key = "pass_model" if "pass_model" in body else "passing"
            raise ConfigError(body.value_loc(key), f"{where}.{key}", problem)


SCRIPTED_RULES = KindRules(fields={"switch_interval_cycles": in_range(0, 10_000_000, "cycles"),
                                   "shoot_range": in_range(0.0, 150.0, "m"),
                                   "heur_threshold": in_range(0.0, 1.0),
                                   "passing": one_of(tuple(PASS_CHOICES)),
                                   "pass_model": non_empty, **_PLACES}, checks=[_scripted_check])


# ---- frozen ---------------------------------------------------------------------------------------

def _frozen_check(spec: FrozenSpec, body: YDict, where: str, ctx: Context) -> None:
    """A frozen table is checked whole before the league starts: its team spec as a league team's (the
    same rules, on this league's pitch), and every value of the table (finite Q, counts, the shapes its
    configuration gives) by loading it as the team will."""
    at, w = body.value_loc("table"), f"{where}.table"
    shown = display_path(spec.table)

    def refuse(e: Exception, why: str):
        what = e.strerror if isinstance(e, OSError) and e.strerror else " ".join(str(e).split())
        what = what.removeprefix(f"{spec.table}: ")
        raise ConfigError(at, w, f"{shown}: {why}: {what[:300]}") from None

    try:
        doc = read_table(spec.table)
        inner = spec.tpot_spec()
    except (OSError, ValueError, KeyError, TypeError, AttributeError, RecursionError) as e:
        refuse(e, "not a learned table with its team spec")
    _check_table_spec(doc, spec, f"{w} ({shown}) meta.spec", at, ctx)
    if getattr(inner, "feature", None) == "dt":
        problem = pass_model_problem(inner.pass_model)
        if problem:
            raise ConfigError(at, w, f"the table was learned with e = dt: {problem}")
    try:
        inner.runtime(0)
    except (ValueError, KeyError, TypeError, OSError) as e:
        refuse(e, "not a table its team can play")


def _check_table_spec(doc: dict, spec: FrozenSpec, where: str, at, ctx: Context) -> None:
    """The team spec a table carries, validated as if a league file had written it."""
    kind = "iql" if doc.get("format") == baselines.FORMAT else "tpot-rl"
    body = _as_yaml(doc["meta"]["spec"], at)
    for k in ("name", "type", "frozen_from"):
        body.pop(k, None)
    body["kind"] = kind
    ctx.build_team(spec.name, body, None, where, ctx, {})


def _as_yaml(value, at):
    """JSON data as the YAML reader would give it (mappings and lists that know where they were written)."""
    if isinstance(value, dict):
        d = YDict(loc=at)
        for k, v in value.items():
            d[k] = _as_yaml(v, at)
        return d
    if isinstance(value, list):
        return YList([_as_yaml(v, at) for v in value], loc=at)
    return value


FROZEN_RULES = KindRules(checks=[_frozen_check])


def _grid(value, where, loc, ctx, raw=None):
    if value is not None and not all(1 <= g <= 32 for g in value):
        raise ConfigError(loc, where, f"each cell count must be within [1, 32], got [{', '.join(map(str, value))}]")


IQL_RULES = KindRules(fields={
    "grid": _grid,
    "alpha": in_range(0.0, 1.0, lo_open=True),
    "gamma": in_range(0.0, 1.0, hi_open=True),
    "t_lim": in_range(1, 100_000, "cycles"),
    "sample_cycles": in_range(1, 100_000, "cycles"),
    "phi": in_range(1.0, 1e6),
    "r_o": _r_o_names,
    **_PLACES,
})


# ---- the table ------------------------------------------------------------------------------------

@dataclass(frozen=True)
class TeamKind:
    """One kind of team a league can name."""

    spec: type                                  # the spec dataclass (fields, check(), runtime(seed))
    fixed: dict = field(default_factory=dict)   # fields the kind fixes (a scripted kind: the core's kind)
    rules: KindRules = field(default_factory=KindRules)
    table_format: str | None = None             # the "format" of the tables its runtime saves
    load_frozen: Callable | None = None         # (table, name=...) -> the spec that plays the table frozen


TEAM_KINDS: dict[str, TeamKind] = {
    **{kind: TeamKind(ScriptedSpec, {"kind": kind}, SCRIPTED_RULES) for kind in SCRIPTED_KINDS},
    "tpot-rl": TeamKind(TPOTSpec, rules=TPOT_RULES, table_format=learner.FORMAT, load_frozen=load_frozen_spec),
    "iql": TeamKind(baselines.IQLSpec, rules=IQL_RULES, table_format=baselines.FORMAT,
                    load_frozen=baselines.load_frozen_spec),
    "frozen": TeamKind(FrozenSpec, rules=FROZEN_RULES),
    "external": TeamKind(ExternalSpec, rules=EXTERNAL_RULES),
}
