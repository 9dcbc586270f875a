// team_def.cpp -- a team's def: its defaults, its validation, and the rules of its sheet (formation,
// kick-off spots) that the server and the players share.
#include "rules.hpp"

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
    t.shoot_range = 20.0f;
    t.heur_threshold = 0.5f;
}

bool validate_team(const tp_team_def &t, int k, const tp_params &p, char *err, size_t n) {
    if (t.kind < 0 || t.kind >= TP_TEAM_KIND_COUNT) {
        fmt(err, n, "team %d: kind %d is not a tp_team_kind (0..%d)", k, t.kind, TP_TEAM_KIND_COUNT - 1); return false;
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
    if (!finite(t.shoot_range) || t.shoot_range < 0 || t.shoot_range > 150) {
        fmt(err, n, "team %d: shoot_range %g outside [0, 150] m", k, double(t.shoot_range)); return false;
    }
    if (!finite(t.heur_threshold) || t.heur_threshold < 0 || t.heur_threshold > 1) {
        fmt(err, n, "team %d: heur_threshold %g outside [0, 1]", k, double(t.heur_threshold)); return false;
    }
    if (t.pass_choice & ~1) {
        fmt(err, n, "team %d: pass_choice %d must be 0 (clear line) or 1 (pass model)", k, t.pass_choice); return false;
    }
    Pitch pitch;
    pitch.init(p);
    for (int f = 0; f < TP_TEAM_SIZE; ++f) {
        float x = t.formation[f][0], y = t.formation[f][1];
        if (!finite(x) || !finite(y) || !pitch.in_area(x, y)) {
            fmt(err, n, "team %d: formation[%d] = (%g, %g) is not on the pitch (|x| <= %g, |y| <= %g m)", k, f,
                double(x), double(y), double(pitch.area_x), double(pitch.area_y));
            return false;
        }
    }
    for (int a = 0; a < t.n_targets; ++a) {
        float x = t.targets[a][0], y = t.targets[a][1];
        if (!finite(x) || !finite(y) || !pitch.in_area(x, y)) {
            fmt(err, n, "team %d: targets[%d] = (%g, %g) is not on the pitch (|x| <= %g, |y| <= %g m)", k, a,
                double(x), double(y), double(pitch.area_x), double(pitch.area_y));
            return false;
        }
    }
    return true;
}

void TeamSheet::init(const tp_team_def &d, int k) {
    def = d;
    side = k;
    if (def.active == 0) def.active = 0x7FF;
    if (def.t_lim_cycles == 0) def.t_lim_cycles = 300;
    if (def.sample_cycles == 0) def.sample_cycles = 10;
    int g = def.goalie;
    goalie_player = (g >= 0 && (def.active >> g & 1)) ? k * TP_TEAM_SIZE + g : -1;
}

// Their home positions pulled into their own half; the other team's also out of the centre circle;
// players that would overlap are spread along y; the kicking team's player nearest the centre stands at
// the ball.
int TeamSheet::kick_off_spots(bool kicking, unsigned on_pitch, int cycle, const tp_params &P, Vec2 *spots) const {
    const float r_clear = P.clear_distance + 0.5f, gap = 2.0f * P.player_size + 0.3f;
    int kicker = -1;
    float best = 1e18f;
    for (int f = 0; f < TP_TEAM_SIZE; ++f) {
        Vec2 p = formation_point(f, cycle, P);
        p.x = std::min(p.x, -1.0f - P.player_size);
        if (!kicking && p.len() < r_clear) {
            p = p.len2() > 1e-6f ? p * (r_clear / p.len()) : Vec2(-r_clear, 0);
            p.x = std::min(p.x, -1.0f - P.player_size);
        }
        for (int g = 0; g < f; ++g) {  // spread players that would stand on each other
            int guard = 0;
            while (dist2(p, spots[g]) < gap * gap && guard++ < 40) p.y += (p.y >= 0 ? gap : -gap);
        }
        spots[f] = p;
        int i = side * TP_TEAM_SIZE + f;
        if (kicking && (on_pitch >> f & 1) && i != goalie_player && p.len2() < best) {
            best = p.len2();
            kicker = f;
        }
    }
    if (kicker >= 0) spots[kicker] = Vec2(-(P.player_size + P.ball_size + 0.3f * P.kickable_margin), 0.0f);
    return kicker;
}

}  // namespace tp
