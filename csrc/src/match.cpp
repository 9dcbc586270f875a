// match.cpp -- building a match from its def, and the defaults of a def.
#include "match.hpp"

#include <algorithm>

namespace tp {

namespace {

// 4-3-3 for the team attacking +x (docs/reconstructions.md): GK; D left..right; M; F.
const float kFormation433[TP_TEAM_SIZE][2] = {
    {-50, 0}, {-35, 20}, {-35, 7}, {-35, -7}, {-35, -20}, {-10, 20}, {-10, 0}, {-10, -20},
    {20, 20}, {20, 0}, {20, -20}};

}  // namespace

void default_team(tp_team_def &t, const tp_params &p) {
    std::memset(&t, 0, sizeof t);
    t.kind = TP_TEAM_RANDOM;
    t.goalie = 0;
    t.view_mode = TP_VIEW_NORMAL;
    t.record_outcomes = 0;
    float hl = p.pitch_length / 2, hw = p.pitch_width / 2;
    float sx = hl / 52.5f, sy = hw / 34.0f;
    for (int f = 0; f < TP_TEAM_SIZE; ++f) {
        t.formation[f][0] = kFormation433[f][0] * sx;
        t.formation[f][1] = kFormation433[f][1] * sy;
    }
    // The 8 markers of Fig. 1(a): the opponent goal and corners (the 3 "forward" actions), the halfway
    // flags, our own corners and goal.
    const float targets[8][2] = {{hl, 0}, {hl, hw}, {hl, -hw}, {0, hw}, {0, -hw}, {-hl, hw}, {-hl, -hw}, {-hl, 0}};
    t.n_targets = 8;
    std::memcpy(t.targets, targets, sizeof targets);
}

bool validate_team(const tp_team_def &t, int k, const tp_params &p, char *err, size_t n) {
    if (t.kind < TP_TEAM_COMMANDS || t.kind > TP_TEAM_EXTERNAL) {
        fmt(err, n, "team %d: kind %d is not a tp_team_kind (0..5)", k, t.kind); return false;
    }
    if (t.goalie < -1 || t.goalie >= TP_TEAM_SIZE) {
        fmt(err, n, "team %d: goalie %d outside -1..10", k, t.goalie); return false;
    }
    if (t.n_targets < 1 || t.n_targets > TP_MAX_TARGETS) {
        fmt(err, n, "team %d: n_targets %d outside 1..%d", k, t.n_targets, TP_MAX_TARGETS); return false;
    }
    if (t.view_mode < 0 || t.view_mode > 2) {
        fmt(err, n, "team %d: view_mode %d outside 0..2", k, t.view_mode); return false;
    }
    if (t.switch_interval_cycles < 0) {
        fmt(err, n, "team %d: switch_interval_cycles %d is negative", k, t.switch_interval_cycles); return false;
    }
    if ((t.record_outcomes & ~1) || (t.perfect_vision & ~1)) {
        fmt(err, n, "team %d: record_outcomes and perfect_vision must be 0 or 1", k); return false;
    }
    if (t.t_lim_cycles < 0 || t.t_lim_cycles > 1000000 || t.sample_cycles < 0 || t.sample_cycles > 100000) {
        fmt(err, n, "team %d: t_lim_cycles %d and sample_cycles %d must lie in 0..1000000 and 0..100000", k,
            t.t_lim_cycles, t.sample_cycles);
        return false;
    }
    if (t.active < 0 || t.active > 0x7FF) {
        fmt(err, n, "team %d: active mask 0x%x has bits beyond the 11 positions", k, unsigned(t.active)); return false;
    }
    float xl = p.pitch_length / 2 + p.pitch_margin, yl = p.pitch_width / 2 + p.pitch_margin;
    for (int f = 0; f < TP_TEAM_SIZE; ++f) {
        float x = t.formation[f][0], y = t.formation[f][1];
        if (!finite(x) || !finite(y) || std::fabs(x) > xl || std::fabs(y) > yl) {
            fmt(err, n, "team %d: formation[%d] = (%g, %g) is not on the pitch (|x| <= %g, |y| <= %g m)", k, f,
                double(x), double(y), double(xl), double(yl));
            return false;
        }
    }
    for (int a = 0; a < t.n_targets; ++a) {
        float x = t.targets[a][0], y = t.targets[a][1];
        if (!finite(x) || !finite(y) || std::fabs(x) > xl || std::fabs(y) > yl) {
            fmt(err, n, "team %d: targets[%d] = (%g, %g) is not on the pitch (|x| <= %g, |y| <= %g m)", k, a,
                double(x), double(y), double(xl), double(yl));
            return false;
        }
    }
    return true;
}

Match::~Match() { delete world; }

bool Match::init(const tp_match_def &d, char *e, size_t n) {
    def = d;
    P = d.params;
    if (!params_validate(P, e, n)) return false;
    for (int k = 0; k < 2; ++k)
        if (!validate_team(d.team[k], k, P, e, n)) return false;
    if (d.record & ~1) { fmt(e, n, "record must be 0 or 1"); return false; }
    if (d.start_before_kick_off & ~1) { fmt(e, n, "start_before_kick_off must be 0 or 1"); return false; }

    half_len = P.pitch_length / 2;
    half_wid = P.pitch_width / 2;
    kickable_area = P.player_size + P.ball_size + P.kickable_margin;
    for (int k = 0; k < 2; ++k) {
        team[k].def = d.team[k];
        if (team[k].def.active == 0) team[k].def.active = 0x7FF;
        if (team[k].def.t_lim_cycles == 0) team[k].def.t_lim_cycles = 300;
        if (team[k].def.sample_cycles == 0) team[k].def.sample_cycles = 10;
        int g = team[k].def.goalie;
        team[k].goalie_player = (g >= 0 && (team[k].def.active >> g & 1)) ? k * TP_TEAM_SIZE + g : -1;
        for (int f = 0; f < TP_TEAM_SIZE; ++f) {
            float x = team[k].def.formation[f][0] / (half_len / 52.5f);
            team[k].line[f] = (f == g) ? 0 : (x < -22 ? 1 : (x < 5 ? 2 : 3));
        }
    }
    // Distance covered from rest in k cycles of full dashes, at full effort, one cycle lost to a turn.
    {
        float v = 0, x = 0;
        reach[0] = 0;
        for (int k = 1; k <= kMaxPredict; ++k) {
            if (k > 1) {
                float a = P.power_max * P.dash_power_rate * P.effort_max;
                if (P.player_accel_max > 0) a = std::min(a, P.player_accel_max);
                v += a;
                if (P.player_speed_max > 0) v = std::min(v, P.player_speed_max);
                x += v;
                v *= P.player_decay;
            }
            reach[k] = x;
        }
    }
    {
        float g = 0, dk = 1;
        for (int k = 0; k <= kMaxPredict; ++k) {
            geom[k] = g;
            g += dk;
            dk *= P.ball_decay;
        }
    }
    conf_table[0] = 1.0f;
    for (int a = 1; a < kConfTable; ++a) conf_table[a] = conf_table[a - 1] * P.wm_conf_decay;
    for (int v = 0; v < 3; ++v) {
        float f = v == TP_VIEW_NARROW ? 0.5f : (v == TP_VIEW_NORMAL ? 1.0f : 2.0f);
        sight_interval[v] = P.sight_interval_ms * f;
        view_half_angle[v] = std::min(180.0f, P.visible_angle * f / 2);
    }

    build_distance_table();
    rng_motion.seed(d.seed, 1);
    rng_percept.seed(d.seed, 2);
    rng_team[0].seed(d.seed, 3);
    rng_team[1].seed(d.seed, 4);

    std::memset(&st, 0, sizeof st);
    std::memset(cmd, 0, sizeof cmd);
    std::memset(decisions, 0, sizeof decisions);
    st.attack_sign[0] = 1;
    st.attack_sign[1] = -1;
    st.half = 1;
    st.last_touch = -1;
    st.mode_team = -1;
    for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
        int t = team_of(i), f = i % TP_TEAM_SIZE;
        st.player_active[i] = (team[t].def.active >> f) & 1;
        st.player_stamina[i] = P.stamina_max;
        st.player_effort[i] = P.effort_max;
        st.player_recovery[i] = 1.0f;
        // Sights are staggered: clients connect at different times.
        brain[i].next_sight_ms = std::fmod(float(i) * 37.0f, sight_interval[team[t].def.view_mode]);
    }
    build_world();
    kick_off_team_first = 0;
    kick_off(0);
    if (d.start_before_kick_off) set_mode(TP_MODE_BEFORE_KICK_OFF, -1);
    prev_ball = bpos();
    // Before the kick-off every player has had a look at the pitch.
    for (int i = 0; i < TP_NUM_PLAYERS; ++i)
        if (st.player_active[i] && perceives(team_of(i))) {
            brain[i].wm.self_pos = ppos(i);
            brain[i].wm.self_body = st.player_body[i];
            if (team[team_of(i)].def.perfect_vision) perfect_sight(i); else sight(i);
        }
    perceive();
    if (def.record) record_frame();
    return true;
}

}  // namespace tp
