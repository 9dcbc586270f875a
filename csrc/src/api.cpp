// api.cpp -- the extern "C" boundary: null checks, exceptions caught, statuses returned.
#include <new>
#include <type_traits>

#include "match.hpp"
#include "tpot/tpot.h"

#ifndef TPOT_VERSION
#define TPOT_VERSION "0.0.0"
#endif

namespace tp {
double clock_seconds();
bool bench_floor(const tp_params &P, int cycles, uint64_t seed, double *seconds, uint64_t *hash);
bool bench_floor_bare(const tp_params &P, int cycles, uint64_t seed, double *seconds, uint64_t *hash);
void set_box2d_timers(bool on);
bool box2d_timers_interposed();
void drill_def_default(tp_drill_def &d, int preset);
bool drills_run(const tp_drill_def &d, int64_t first, int n, float *attrs, int32_t *labels, float *heur,
                int32_t *cycles, int32_t *ends, char *err, size_t en);
}  // namespace tp

struct tp_match {
    tp::Match m;
};

using tp::Match;

namespace {

// Runs f on a match: f returns a status, or true on success and false for TP_ERR_ARG, with the match's
// message; exceptions become statuses, never cross the boundary.
template <class F>
tp_status guarded(tp_match *h, F f) {
    if (!h) return TP_ERR_NULL;
    try {
        h->m.err[0] = 0;
        if constexpr (std::is_same_v<decltype(f(h->m)), bool>)
            return f(h->m) ? TP_OK : TP_ERR_ARG;
        else
            return f(h->m);
    } catch (const std::bad_alloc &) {
        tp::fmt(h->m.err, sizeof h->m.err, "out of memory");
        return TP_ERR_MEMORY;
    } catch (...) {
        tp::fmt(h->m.err, sizeof h->m.err, "internal error");
        return TP_ERR_INTERNAL;
    }
}

bool valid_preset(int32_t p) { return p == TP_PRESET_RCSS1998 || p == TP_PRESET_RCSS19; }

// The calls' preconditions on the match's state (TP_ERR_STATE) and on index arguments (TP_ERR_RANGE),
// checked here so that each failure gets its own status; the rest of the validation, and the work, is
// the match's (TP_ERR_ARG).
template <class... A>
tp_status refuse(Match &m, tp_status status, const char *f, A... a) {
    m.fail(f, a...);
    return status;
}
tp_status ok_or_arg(bool ok) { return ok ? TP_OK : TP_ERR_ARG; }

tp_status step_state(Match &m) {
    if (m.players.n_pending > 0 || m.players.n_resume > 0)
        return refuse(m, TP_ERR_STATE,
                      "%d decisions are pending: answer them with tp_match_decide and continue with tp_match_run",
                      m.players.n_pending > 0 ? m.players.n_pending : m.players.n_resume);
    for (int t = 0; t < 2; ++t)
        if (m.server.team[t].def.kind == TP_TEAM_EXTERNAL)
            return refuse(m, TP_ERR_STATE, "team %d is of kind external: its decisions need tp_match_run", t);
    if (m.server.st.game_over) return refuse(m, TP_ERR_STATE, "the game is over (cycle %d)", m.server.st.cycle);
    return TP_OK;
}

tp_status run_state(Match &m) {
    for (int t = 0; t < 2; ++t)
        if (m.server.team[t].def.kind == TP_TEAM_COMMANDS)
            return refuse(m, TP_ERR_STATE, "team %d is of kind commands: drive it with tp_match_step", t);
    if (m.players.n_pending > 0)
        return refuse(m, TP_ERR_STATE, "%d decisions are pending: answer them with tp_match_decide first",
                      m.players.n_pending);
    return TP_OK;
}

tp_status player_index(Match &m, int32_t i, const char *what) {
    if (i < 0 || i >= TP_NUM_PLAYERS)
        return refuse(m, TP_ERR_RANGE, "%s %d out of range 0..%d", what, i, TP_NUM_PLAYERS - 1);
    return TP_OK;
}

// The benchmark floors: a bad argument gets its status, never a crash.
using FloorFn = bool (*)(const tp_params &, int, uint64_t, double *, uint64_t *);
tp_status bench(FloorFn floor, const tp_params *p, int32_t cycles, uint64_t seed, double *seconds, uint64_t *hash) {
    if (!p) return TP_ERR_NULL;
    if (cycles < 0) return TP_ERR_RANGE;
    if (!tp::params_validate(*p, nullptr, 0)) return TP_ERR_RANGE;
    try {
        return floor(*p, cycles, seed, seconds, hash) ? TP_OK : TP_ERR_INTERNAL;
    } catch (...) {
        return TP_ERR_INTERNAL;
    }
}

}  // namespace

extern "C" {

TP_API int32_t tp_abi_version(void) { return TP_ABI_VERSION; }
TP_API const char *tp_version_string(void) { return TPOT_VERSION; }

TP_API int32_t tp_param_count(void) { return tp::param_count(); }

TP_API tp_status tp_param_info_get(int32_t index, tp_param_info *out) {
    if (!out) return TP_ERR_NULL;
    return tp::param_info(index, out) ? TP_OK : TP_ERR_RANGE;
}

TP_API tp_status tp_params_default(tp_params *out, int32_t preset) {
    if (!out) return TP_ERR_NULL;
    if (!valid_preset(preset)) return TP_ERR_RANGE;
    tp::params_default(*out, preset);
    return TP_OK;
}

TP_API tp_status tp_params_validate(const tp_params *p, char *err, size_t n) {
    if (!p) return TP_ERR_NULL;
    return tp::params_validate(*p, err, n) ? TP_OK : TP_ERR_RANGE;
}

TP_API tp_status tp_match_def_default(tp_match_def *def, int32_t preset) {
    if (!def) return TP_ERR_NULL;
    if (!valid_preset(preset)) return TP_ERR_RANGE;
    std::memset(def, 0, sizeof *def);
    tp::params_default(def->params, preset);
    tp::default_team(def->team[0], def->params);
    tp::default_team(def->team[1], def->params);
    return TP_OK;
}

TP_API tp_status tp_match_create(const tp_match_def *def, tp_match **out, char *err, size_t n) {
    if (!out) return TP_ERR_NULL;
    *out = nullptr;
    if (!def) { tp::fmt(err, n, "def is null"); return TP_ERR_NULL; }
    try {
        auto *h = new tp_match;
        if (!h->m.init(*def, err, n)) {
            delete h;
            return TP_ERR_ARG;
        }
        *out = h;
        if (err && n) err[0] = 0;
        return TP_OK;
    } catch (const std::bad_alloc &) {
        tp::fmt(err, n, "out of memory");
        return TP_ERR_MEMORY;
    } catch (...) {
        tp::fmt(err, n, "internal error");
        return TP_ERR_INTERNAL;
    }
}

TP_API void tp_match_destroy(tp_match *h) { delete h; }

TP_API const char *tp_match_last_error(const tp_match *h) { return h ? h->m.err : "match is null"; }

TP_API const tp_state *tp_match_state(const tp_match *h) { return h ? &h->m.server.st : nullptr; }

TP_API uint64_t tp_match_hash(const tp_match *h) { return h ? h->m.hash() : 0; }

TP_API tp_status tp_match_step(tp_match *h, const tp_command *cmds, int32_t n_cycles) {
    return guarded(h, [&](Match &m) {
        tp_status s = step_state(m);
        return s != TP_OK ? s : ok_or_arg(m.step(cmds, n_cycles));
    });
}

TP_API tp_status tp_match_run(tp_match *h, int32_t max_cycles, tp_run_info *info) {
    return guarded(h, [&](Match &m) {
        tp_status s = run_state(m);
        return s != TP_OK ? s : ok_or_arg(m.run(max_cycles, info));
    });
}

TP_API const tp_decision *tp_match_decisions(const tp_match *h) { return h ? h->m.players.decisions : nullptr; }

TP_API tp_status tp_match_decide(tp_match *h, int32_t n, const int32_t *actions, const int32_t *features) {
    return guarded(h, [&](Match &m) {
        if (m.players.n_pending == 0 && n != 0)
            return refuse(m, TP_ERR_STATE, "%d decisions are pending, but %d answers were given", 0, n);
        if (n == m.players.n_pending && actions)
            for (int k = 0; k < n; ++k) {
                const tp_decision &d = m.players.decisions[k];
                if (actions[k] < 0 || actions[k] >= d.n_targets)
                    return refuse(m, TP_ERR_RANGE, "decision %d (player %d): action %d outside 0..%d", k, d.player,
                                  actions[k], d.n_targets - 1);
            }
        return ok_or_arg(m.decide(n, actions, features));
    });
}

TP_API tp_status tp_match_pass_attrs(tp_match *h, int32_t k, float *out, int32_t capacity) {
    return guarded(h, [&](Match &m) {
        if (m.players.n_pending <= 0) return refuse(m, TP_ERR_STATE, "decision %d is not pending (0 pending)", k);
        if (k < 0 || k >= m.players.n_pending)
            return refuse(m, TP_ERR_RANGE, "decision %d is not pending (%d pending)", k, m.players.n_pending);
        return ok_or_arg(m.pass_attrs(k, out, capacity));
    });
}

TP_API tp_status tp_match_events(tp_match *h, tp_event *buf, int32_t cap, int32_t *n_out) {
    return guarded(h, [&](Match &m) {
        if (!n_out) return m.fail("n_out is null");
        *n_out = 0;
        if (cap < 0) return m.fail("capacity %d is negative", cap);
        if (cap > 0 && !buf) return m.fail("buf is null");
        size_t avail = m.server.events.size() - m.server.events_head;
        size_t k = std::min(avail, size_t(cap));
        if (k) std::memcpy(buf, m.server.events.data() + m.server.events_head, k * sizeof(tp_event));
        m.server.events_head += k;
        if (m.server.events_head == m.server.events.size()) { m.server.events.clear(); m.server.events_head = 0; }
        *n_out = int32_t(k);
        return true;
    });
}

TP_API tp_status tp_match_counters(const tp_match *h, tp_counters *out) {
    auto *mh = const_cast<tp_match *>(h);
    return guarded(mh, [&](Match &m) {
        if (!out) return m.fail("out is null");
        *out = m.server.counters;
        return true;
    });
}

TP_API tp_status tp_match_timers(const tp_match *h, tp_timers *out) {
    auto *mh = const_cast<tp_match *>(h);
    return guarded(mh, [&](Match &m) {
        if (!out) return m.fail("out is null");
        for (int k = 0; k < TP_PHASE_COUNT; ++k) out->seconds[k] = double(m.server.clock.ns[k]) * 1e-9;
        return true;
    });
}

TP_API tp_status tp_match_outcomes(tp_match *h, tp_outcome *buf, int32_t cap, int32_t *n_out) {
    return guarded(h, [&](Match &m) {
        if (!n_out) return m.fail("n_out is null");
        *n_out = 0;
        if (cap < 0) return m.fail("capacity %d is negative", cap);
        if (cap > 0 && !buf) return m.fail("buf is null");
        size_t avail = m.players.outcomes.size() - m.players.outcomes_head;
        size_t k = std::min(avail, size_t(cap));
        if (k) std::memcpy(buf, m.players.outcomes.data() + m.players.outcomes_head, k * sizeof(tp_outcome));
        m.players.outcomes_head += k;
        if (m.players.outcomes_head == m.players.outcomes.size()) { m.players.outcomes.clear(); m.players.outcomes_head = 0; }
        *n_out = int32_t(k);
        return true;
    });
}

TP_API tp_status tp_match_set_pass_model(tp_match *h, int32_t team, const tp_pass_model_node *nodes, int32_t n) {
    return guarded(h, [&](Match &m) {
        if (team < 0 || team > 1) return refuse(m, TP_ERR_RANGE, "team %d outside 0..1", team);
        return ok_or_arg(m.set_pass_model(team, nodes, n));
    });
}

TP_API tp_status tp_match_trainer_ball(tp_match *h, float x, float y, float vx, float vy) {
    return guarded(h, [&](Match &m) { return m.trainer_ball(x, y, vx, vy); });
}

TP_API tp_status tp_match_trainer_player(tp_match *h, int32_t i, float x, float y, float vx, float vy, float body) {
    return guarded(h, [&](Match &m) {
        tp_status s = player_index(m, i, "player index");
        if (s != TP_OK) return s;
        if (!m.server.st.player_active[i]) return refuse(m, TP_ERR_STATE, "player %d is not on the pitch", i);
        return ok_or_arg(m.trainer_player(i, x, y, vx, vy, body));
    });
}

TP_API tp_status tp_match_trainer_mode(tp_match *h, int32_t mode, int32_t team) {
    return guarded(h, [&](Match &m) {
        if (mode < 0 || mode >= TP_MODE_COUNT)
            return refuse(m, TP_ERR_RANGE, "play mode %d is not a tp_mode (0..%d)", mode, TP_MODE_COUNT - 1);
        if (m.server.st.game_over) return refuse(m, TP_ERR_STATE, "the game is over");
        return ok_or_arg(m.trainer_mode(mode, team));
    });
}

TP_API tp_status tp_match_world_model(const tp_match *h, int32_t player, tp_world_model *out) {
    auto *mh = const_cast<tp_match *>(h);
    return guarded(mh, [&](Match &m) {
        if (!out) return refuse(m, TP_ERR_NULL, "out is null");
        tp_status s = player_index(m, player, "player index");
        if (s != TP_OK) return s;
        m.world_model_copy(player, out);
        return TP_OK;
    });
}

TP_API tp_status tp_match_world_models(const tp_match *h, const int32_t *players, int32_t n, tp_world_model *out) {
    auto *mh = const_cast<tp_match *>(h);
    return guarded(mh, [&](Match &m) {
        if (n < 0 || n > 1 << 20) return refuse(m, TP_ERR_RANGE, "n %d outside 0..%d", n, 1 << 20);
        if (n > 0 && (!players || !out)) return refuse(m, TP_ERR_NULL, "players and out must not be null");
        for (int k = 0; k < n; ++k)
            if (players[k] < 0 || players[k] >= TP_NUM_PLAYERS)
                return refuse(m, TP_ERR_RANGE, "players[%d] = %d out of range 0..%d", k, players[k],
                              TP_NUM_PLAYERS - 1);
        for (int k = 0; k < n; ++k) m.world_model_copy(players[k], out + k);
        return TP_OK;
    });
}

TP_API tp_status tp_match_recording(const tp_match *h, int32_t first, tp_frame *buf, int32_t cap, int32_t *n_out,
                                    int32_t *total) {
    auto *mh = const_cast<tp_match *>(h);
    return guarded(mh, [&](Match &m) {
        if (!n_out) return m.fail("n_out is null");
        *n_out = 0;
        int32_t size = int32_t(m.server.recording.size());
        if (total) *total = size;
        if (first < 0 || cap < 0) return m.fail("first %d and capacity %d must not be negative", first, cap);
        if (cap > 0 && !buf) return m.fail("buf is null");
        if (first >= size || cap == 0) return true;
        int32_t k = std::min(cap, size - first);
        std::memcpy(buf, m.server.recording.data() + first, size_t(k) * sizeof(tp_frame));
        *n_out = k;
        return true;
    });
}

TP_API tp_status tp_match_recorded_commands(const tp_match *h, int32_t first, tp_command *buf, int32_t cap,
                                            int32_t *n_out, int32_t *total) {
    auto *mh = const_cast<tp_match *>(h);
    return guarded(mh, [&](Match &m) {
        if (!n_out) return m.fail("n_out is null");
        *n_out = 0;
        const int32_t size = int32_t(m.sent.size() / TP_NUM_PLAYERS);
        if (total) *total = size;
        if (first < 0 || cap < 0) return m.fail("first %d and capacity %d must not be negative", first, cap);
        if (cap > 0 && !buf) return m.fail("buf is null");
        if (first >= size || cap == 0) return true;
        const int32_t k = std::min(cap, size - first);
        std::memcpy(buf, m.sent.data() + size_t(first) * TP_NUM_PLAYERS, size_t(k) * TP_NUM_PLAYERS * sizeof(tp_command));
        *n_out = k;
        return true;
    });
}

TP_API tp_status tp_drill_def_default(tp_drill_def *def, int32_t preset) {
    if (!def) return TP_ERR_NULL;
    if (!valid_preset(preset)) return TP_ERR_RANGE;
    tp::drill_def_default(*def, preset);
    return TP_OK;
}

TP_API tp_status tp_drills_run(const tp_drill_def *def, int64_t first, int32_t n, float *attrs, int32_t *labels,
                               float *heur, int32_t *cycles, int32_t *ends, char *err, size_t en) {
    if (!def) { tp::fmt(err, en, "def is null"); return TP_ERR_NULL; }
    try {
        return tp::drills_run(*def, first, n, attrs, labels, heur, cycles, ends, err, en) ? TP_OK : TP_ERR_ARG;
    } catch (const std::bad_alloc &) {
        tp::fmt(err, en, "out of memory");
        return TP_ERR_MEMORY;
    } catch (...) {
        tp::fmt(err, en, "internal error");
        return TP_ERR_INTERNAL;
    }
}

TP_API tp_status tp_bench_floor(const tp_params *p, int32_t cycles, uint64_t seed, double *seconds, uint64_t *hash) {
    return bench(tp::bench_floor, p, cycles, seed, seconds, hash);
}

TP_API tp_status tp_bench_floor_bare(const tp_params *p, int32_t cycles, uint64_t seed, double *seconds,
                                     uint64_t *hash) {
    return bench(tp::bench_floor_bare, p, cycles, seed, seconds, hash);
}

TP_API tp_status tp_box2d_timers(int32_t on, int32_t *interposed) {
    if (on != 0 && on != 1) return TP_ERR_RANGE;
    tp::set_box2d_timers(on != 0);
    if (interposed) {
        try {
            *interposed = tp::box2d_timers_interposed() ? 1 : 0;
        } catch (...) {
            return TP_ERR_INTERNAL;
        }
    }
    return TP_OK;
}

TP_API double tp_clock_seconds(void) { return tp::clock_seconds(); }

}  // extern "C"
