// rules.hpp -- what the server and the players both know, each rule in one place: the pitch and its
// areas, the kick model, the ball's path past a body, the view modes, and a team's sheet (its def, its
// formation at a given cycle, its kick-off spots). Nothing here holds or reads the true state.
#pragma once

#include <algorithm>

#include "common.hpp"
#include "params.hpp"

namespace tp {

inline bool is_restart(int mode) {
    return mode == TP_MODE_KICK_OFF || mode == TP_MODE_KICK_IN || mode == TP_MODE_CORNER_KICK ||
           mode == TP_MODE_GOAL_KICK || mode == TP_MODE_FREE_KICK;
}
inline int team_of(int player) { return player / TP_TEAM_SIZE; }

// Team t may kick in this play mode: in play on, and at its own restarts.
inline bool may_kick(int mode, int mode_team, int t) {
    if (mode == TP_MODE_PLAY_ON) return true;
    return is_restart(mode) && mode_team == t;
}

// The pitch: its half length and width, the playing area around it (pitch_margin wider on every side:
// where players and the ball may be), and the kickable area.
struct Pitch {
    float half_len = 0, half_wid = 0;   // m
    float area_x = 0, area_y = 0;       // m: half extents of the playing area
    float kickable_area = 0;            // m: player_size + ball_size + kickable_margin

    void init(const tp_params &P) {
        half_len = P.pitch_length / 2;
        half_wid = P.pitch_width / 2;
        area_x = half_len + P.pitch_margin;
        area_y = half_wid + P.pitch_margin;
        kickable_area = P.player_size + P.ball_size + P.kickable_margin;
    }
    bool in_area(float x, float y) const { return !(std::fabs(x) > area_x || std::fabs(y) > area_y); }
    Vec2 clamp_to_area(Vec2 p) const { return Vec2(clampf(p.x, -area_x, area_x), clampf(p.y, -area_y, area_y)); }
    // A team-frame point in the team's own penalty area (up to 1 m behind its goal line).
    bool in_own_penalty_area(const tp_params &P, Vec2 q) const {
        return q.x <= -half_len + P.penalty_area_length && q.x >= -half_len - 1.0f &&
               std::fabs(q.y) <= P.penalty_area_width / 2;
    }
};

// The ball's place relative to a kicker whose body faces body_deg: its direction off the body (deg) and
// its gap to the body (m).
struct KickPlace {
    float dir_diff, gap;
};
inline KickPlace kick_place(const tp_params &P, Vec2 rel, float body_deg) {
    float d = rel.len();
    return {d > 0 ? std::fabs(norm_deg(angle_deg(rel) - body_deg)) : 0.0f,
            std::max(0.0f, d - P.player_size - P.ball_size)};
}

// The server's kick model: the share of a kick's power that reaches the ball, for a ball at rel from the
// kicker whose body faces body_deg: 1 - 0.25 (its direction off the body) / 180 - 0.25 (its gap to the
// body) / kickable_margin, and no less than 0. The ball's acceleration is power * kick_power_rate * this.
inline float kick_power_factor(const tp_params &P, Vec2 rel, float body_deg) {
    const KickPlace k = kick_place(P, rel, body_deg);
    return std::max(0.0f, 1.0f - 0.25f * k.dir_diff / 180.0f - 0.25f * k.gap / P.kickable_margin);
}

// The fastest a ball can leave a kick: full power, perfectly placed, within ball_speed_max.
inline float max_kick_speed(const tp_params &P) {
    float vmax = P.power_max * P.kick_power_rate;
    if (P.ball_speed_max > 0) vmax = std::min(vmax, P.ball_speed_max);
    return vmax;
}

// Does the straight path of a ball at B along the unit vector u run through the body of the player at S
// (within 5 cm)? Then the kick skill first kicks the ball around the body.
inline bool path_through_body(const tp_params &P, Vec2 S, Vec2 B, Vec2 u) {
    Vec2 sb = S - B;
    float along = sb.dot(u);
    float body_r = P.player_size + P.ball_size + 0.05f;
    return along > 0 && (sb - u * along).len2() < body_r * body_r;
}

// The view modes: how often a sight comes (ms), the half angle of the view cone (deg) and its cosine, by
// tp_view_mode.
struct ViewModes {
    float interval_ms[3] = {}, half_angle[3] = {}, cos_half[3] = {};
    void init(const tp_params &P) {
        for (int v = 0; v < 3; ++v) {
            float f = v == TP_VIEW_NARROW ? 0.5f : (v == TP_VIEW_NORMAL ? 1.0f : 2.0f);
            interval_ms[v] = P.sight_interval_ms * f;
            half_angle[v] = std::min(180.0f, P.visible_angle * f / 2);
            cos_half[v] = std::cos(half_angle[v] * kDeg);
        }
    }
};

// What everyone knows of a team: its def (the zero-means-default fields resolved) and its goalie, whose
// shirt tells it apart (the rules of the game require it).
struct TeamSheet {
    tp_team_def def{};
    int side = 0;             // team index, 0 or 1
    int goalie_player = -1;   // player index or -1

    void init(const tp_team_def &d, int k);
    // Formation position f at this cycle, team frame; the switching team squeezes the whole formation's
    // width into one half of the pitch, and changes that half every switch interval (default: each half).
    Vec2 formation_point(int f, int cycle, const tp_params &P) const {
        Vec2 base(def.formation[f][0], def.formation[f][1]);
        if (def.kind == TP_TEAM_SWITCHING && f != def.goalie) {
            const float half_wid = P.pitch_width / 2;
            int interval = def.switch_interval_cycles > 0 ? def.switch_interval_cycles : P.half_cycles;
            float side_y = (cycle / interval) % 2 == 0 ? 1.0f : -1.0f;
            base.y = side_y * (2.0f + (base.y + half_wid) * (half_wid - 4.0f) / (2.0f * half_wid));
        }
        return base;
    }
    // Where the team's players stand at a kick-off (team frame), with whether the team kicks it off and
    // which of its positions are on the pitch (bit f); returns the kick-off taker's position or -1.
    int kick_off_spots(bool kicking, unsigned on_pitch, int cycle, const tp_params &P, Vec2 *spots) const;
};

void default_team(tp_team_def &t, const tp_params &p);
bool validate_team(const tp_team_def &t, int k, const tp_params &p, char *err, size_t n);

}  // namespace tp
