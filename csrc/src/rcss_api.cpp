// rcss_api.cpp -- the extern "C" boundary of a game on rcssserver (tpot.h, tp_rcss_*): null checks,
// exceptions caught, statuses returned.
#include <new>
#include <string>

#include "rcss_game.hpp"
#include "tpot/tpot.h"

struct tp_rcss {
    tp::RcssGame g;
};

namespace {

template <class F>
tp_status guarded(tp_rcss *h, F f) {
    if (!h) return TP_ERR_NULL;
    try {
        if (h->g.failed) return TP_ERR_STATE;   // the reason stays in the last error
        h->g.err[0] = 0;
        if (f(h->g)) return TP_OK;
        return h->g.failed ? TP_ERR_STATE : TP_ERR_ARG;
    } catch (const std::bad_alloc &) {
        tp::fmt(h->g.err, sizeof h->g.err, "out of memory");
        return TP_ERR_MEMORY;
    } catch (...) {
        tp::fmt(h->g.err, sizeof h->g.err, "internal error");
        return TP_ERR_INTERNAL;
    }
}

void copy_err(char *err, size_t n, const char *msg) {
    if (err && n) tp::fmt(err, n, "%s", msg);
}

}  // namespace

extern "C" {

TP_API tp_status tp_rcss_create(const tp_match_def *def, const char *host, int32_t port, int32_t sides,
                                const char *name_left, const char *name_right, int32_t timeout_ms,
                                const char *netns, tp_rcss **out, char *err, size_t err_len) {
    if (!def || !out) return TP_ERR_NULL;
    *out = nullptr;
    tp_rcss *h = nullptr;
    try {
        h = new tp_rcss();
        if (!h->g.init(*def, host, port, sides, name_left, name_right, timeout_ms, netns)) {
            copy_err(err, err_len, h->g.err);
            const tp_status s = h->g.failed ? TP_ERR_STATE : TP_ERR_ARG;
            delete h;
            return s;
        }
    } catch (const std::bad_alloc &) {
        delete h;
        copy_err(err, err_len, "out of memory");
        return TP_ERR_MEMORY;
    } catch (...) {
        delete h;
        copy_err(err, err_len, "internal error");
        return TP_ERR_INTERNAL;
    }
    *out = h;
    return TP_OK;
}

TP_API void tp_rcss_destroy(tp_rcss *h) {
    try {
        delete h;
    } catch (...) {
    }
}

TP_API const char *tp_rcss_last_error(const tp_rcss *h) { return h ? h->g.err : "game is null"; }

TP_API tp_status tp_rcss_run(tp_rcss *h, int32_t max_cycles, tp_run_info *info) {
    return guarded(h, [&](tp::RcssGame &g) { return g.run(max_cycles, info); });
}

TP_API const tp_decision *tp_rcss_decisions(const tp_rcss *h) { return h ? h->g.players.decisions : nullptr; }

TP_API tp_status tp_rcss_decide(tp_rcss *h, int32_t n, const int32_t *actions, const int32_t *features) {
    return guarded(h, [&](tp::RcssGame &g) { return g.decide(n, actions, features); });
}

TP_API tp_status tp_rcss_pass_attrs(tp_rcss *h, int32_t k, float *out, int32_t capacity) {
    return guarded(h, [&](tp::RcssGame &g) { return g.pass_attrs(k, out, capacity); });
}

TP_API tp_status tp_rcss_set_pass_model(tp_rcss *h, int32_t team, const tp_pass_model_node *nodes, int32_t n) {
    return guarded(h, [&](tp::RcssGame &g) { return g.set_pass_model(team, nodes, n); });
}

TP_API tp_status tp_rcss_outcomes(tp_rcss *h, tp_outcome *buf, int32_t cap, int32_t *n_out) {
    if (!h) return TP_ERR_NULL;
    if (!n_out || (cap > 0 && !buf)) return TP_ERR_NULL;
    if (cap < 0) return TP_ERR_RANGE;
    tp::Players &p = h->g.players;
    const size_t avail = p.outcomes.size() - p.outcomes_head;
    const size_t k = std::min(avail, size_t(cap));
    if (k) std::memcpy(buf, p.outcomes.data() + p.outcomes_head, k * sizeof(tp_outcome));
    p.outcomes_head += k;
    if (p.outcomes_head == p.outcomes.size()) { p.outcomes.clear(); p.outcomes_head = 0; }
    *n_out = int32_t(k);
    return TP_OK;
}

TP_API tp_status tp_rcss_world_model(const tp_rcss *h, int32_t player, tp_world_model *out) {
    if (!h || !out) return TP_ERR_NULL;
    if (player < 0 || player >= TP_NUM_PLAYERS) return TP_ERR_RANGE;
    h->g.players.world_model_copy(player, out);
    return TP_OK;
}

TP_API tp_status tp_rcss_score(const tp_rcss *h, int32_t *left, int32_t *right, int32_t *cycle) {
    if (!h || !left || !right || !cycle) return TP_ERR_NULL;
    *left = h->g.score[0];
    *right = h->g.score[1];
    *cycle = h->g.cycle;
    return TP_OK;
}

TP_API tp_status tp_rcss_conf(const tp_params *params, int32_t which, char *buf, size_t len, size_t *needed,
                              char *err, size_t err_len) {
    if (!params || !needed) return TP_ERR_NULL;
    if (which != 0 && which != 1) return TP_ERR_RANGE;
    try {
        char why[TP_ERROR_LEN] = {0};
        if (!tp::params_validate(*params, why, sizeof why)) { copy_err(err, err_len, why); return TP_ERR_ARG; }
        std::string text;
        if (!tp::rcss::conf_text(*params, which, text, why, sizeof why)) { copy_err(err, err_len, why); return TP_ERR_ARG; }
        *needed = text.size() + 1;
        if (buf && len) {
            const size_t k = std::min(len - 1, text.size());
            std::memcpy(buf, text.data(), k);
            buf[k] = 0;
        }
        return TP_OK;
    } catch (...) {
        copy_err(err, err_len, "internal error");
        return TP_ERR_INTERNAL;
    }
}

TP_API tp_status tp_rcss_parse(const char *msg, size_t len, int32_t *kind, char *err, size_t err_len) {
    if (!msg || !kind) return TP_ERR_NULL;
    try {
        namespace r = tp::rcss;
        char why[TP_ERROR_LEN] = {0};
        const r::MsgKind k = r::message_kind(msg, len);
        *kind = k;
        bool ok = true;
        switch (k) {
        case r::kMsgInit: { r::InitMsg m; ok = r::parse_init(msg, len, m, why, sizeof why); break; }
        case r::kMsgSenseBody: { r::SenseBodyMsg m; ok = r::parse_sense_body(msg, len, m, why, sizeof why); break; }
        case r::kMsgSee: {
            static thread_local r::SeeMsg m;
            ok = r::parse_see(msg, len, m, why, sizeof why);
            if (ok) {   // and through the localisation, as a player would take it
                tp_params P;
                tp::params_default(P, TP_PRESET_RCSS19);
                r::SelfModel self;
                static thread_local tp::See out;
                r::localise(P, self, m, "TPOT", 0, out);
            }
            break;
        }
        case r::kMsgHear: { r::HearMsg m; ok = r::parse_hear(msg, len, m, why, sizeof why); break; }
        case r::kMsgServerParam: case r::kMsgPlayerParam: { r::ParamList m; ok = r::parse_params(msg, len, m, why, sizeof why); break; }
        default: break;
        }
        if (!ok) { copy_err(err, err_len, why); return TP_ERR_ARG; }
        return TP_OK;
    } catch (...) {
        copy_err(err, err_len, "internal error");
        return TP_ERR_INTERNAL;
    }
}

}  // extern "C"
