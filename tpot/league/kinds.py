"""The team kinds a league knows beyond tpot.teams: ``frozen``, and the rules of the built-in kinds.

``frozen`` plays a saved TPOT-RL table (a file a league wrote under ``tables/``, or
``TPOTLearner.save``) greedily, without learning. The rules give the built-in kinds' fields their ranges
and choices (the types come from the dataclasses themselves, see :mod:`tpot.league.fields`).
"""

from __future__ import annotations

import functools
import importlib.util
from dataclasses import dataclass, field

from .. import _core, baselines  # noqa: F401 - importing the baselines registers their kinds (iql)
from ..features import FEATURES
from ..teams import TEAM_KINDS, ScriptedSpec, TPOTSpec, load_frozen_spec, register_team_kind
from .fields import Context, in_range, non_empty, one_of, points_on_pitch, register_rules
from .yamlio import ConfigError, YDict, suggest


@dataclass(frozen=True)
class FrozenSpec:
    """A saved TPOT-RL table played greedily (kind ``frozen``); `table` is the file, found relative to the
    YAML file that names it."""

    name: str
    table: str = field(metadata={"path": True})

    def tpot_spec(self):
        """The team the table was learned by, frozen (its spec's frozen_from = the table): a TPOT-RL table, or
        an IQL baseline's."""
        import json
        with open(self.table, encoding="utf-8") as f:
            fmt = json.load(f).get("format")
        if fmt == baselines.FORMAT:
            return baselines.load_frozen_spec(self.table, name=self.name)
        return load_frozen_spec(self.table, name=self.name)

    def runtime(self, seed: int = 0):
        return self.tpot_spec().runtime(seed)


if "frozen" not in TEAM_KINDS:
    register_team_kind("frozen", FrozenSpec)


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
    if spec.feature == "none" and spec.n_values not in (None, 1):
        raise ConfigError(loc("n_values"), f"{where}.n_values", f"e = none has |U| = 1, got {spec.n_values}")
    if spec.feature == "heur" and spec.n_values not in (None, 2):
        raise ConfigError(loc("n_values"), f"{where}.n_values",
                          f"e = heur has |U| = 2 (failure, success), got {spec.n_values}")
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

register_rules(TPOTSpec, fields={
    "feature": one_of(FEATURES),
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
}, checks=[_tpot_check], hidden=["frozen_from"])

register_rules(ScriptedSpec, fields={"switch_interval_cycles": in_range(0, 10_000_000, "cycles"),
                                     "shoot_range": in_range(0.0, 150.0, "m"),
                                     "heur_threshold": in_range(0.0, 1.0), **_PLACES})


# ---- frozen ---------------------------------------------------------------------------------------

def _frozen_check(spec: FrozenSpec, body: YDict, where: str, ctx: Context) -> None:
    at, w = body.value_loc("table"), f"{where}.table"
    try:
        inner = spec.tpot_spec()
    except (OSError, ValueError, KeyError, TypeError, AttributeError) as e:
        what = e.strerror if isinstance(e, OSError) and e.strerror else " ".join(str(e).split())
        raise ConfigError(at, w, f"not a learned table with its team spec: {what}") from None
    if inner.feature == "dt":
        problem = pass_model_problem(inner.pass_model)
        if problem:
            raise ConfigError(at, w, f"the table was learned with e = dt: {problem}")


register_rules(FrozenSpec, checks=[_frozen_check])
