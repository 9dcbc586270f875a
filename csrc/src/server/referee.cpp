// referee.cpp -- play modes, goals, restarts and their placements, the clock, halves, offside.
#include <algorithm>

#include "server.hpp"

namespace tp {

namespace {
constexpr size_t kMaxQueuedEvents = size_t(1) << 20;
inline float sgn(float v) { return v < 0 ? -1.0f : 1.0f; }
}  // namespace

void Server::event(int kind, int t, int player, int mode, Vec2 at) {
    if (events.size() - events_head >= kMaxQueuedEvents) return;  // nobody is reading: stop queueing
    events.push_back(tp_event{st.cycle, kind, t, player, mode, at.x, at.y, at.x, at.y, 0.0f, 0});
}

void Server::call(int kind, int mode, int t, Vec2 at) {
    RefereeCall c;
    c.kind = kind;
    c.cycle = st.cycle;
    c.mode = mode;
    c.team = t;
    c.at = at;
    c.attack_sign[0] = st.attack_sign[0];
    c.attack_sign[1] = st.attack_sign[1];
    calls.push_back(c);
}

void Server::set_mode(int mode, int t) {
    if (st.play_mode == mode && st.mode_team == t) return;
    st.play_mode = mode;
    st.mode_team = t;
    st.mode_cycles = 0;
    mode_fresh = true;
    if (mode != TP_MODE_FREE_KICK) ball_holder = -1;
    if (mode != TP_MODE_PLAY_ON) std::fill(std::begin(offside_mark), std::end(offside_mark), false);
    event(TP_EV_MODE, t, -1, mode, bpos());
}

void Server::touch(int i) {
    const int t = team_of(i);
    if (P.offside && offside_mark[i] && st.play_mode == TP_MODE_PLAY_ON) {
        Vec2 at = ppos(i);
        at.x = clampf(at.x, -pitch.half_len, pitch.half_len);
        at.y = clampf(at.y, -pitch.half_wid, pitch.half_wid);
        event(TP_EV_OFFSIDE, t, i, st.play_mode, at);
        award_restart(TP_MODE_FREE_KICK, 1 - t, at, at, false);
        return;
    }
    if (st.last_touch < 0 || team_of(st.last_touch) != t)
        std::fill(std::begin(offside_mark), std::end(offside_mark), false);
    if (st.last_touch != i) {
        st.last_touch = i;
        event(TP_EV_TOUCH, t, i, st.play_mode, bpos());
    }
}

// At a kick by player `kicker`, its teammates in an offside position are marked: in the opponents'
// half, ahead of the ball and of the second-last opponent. Touching the ball while marked is offside.
void Server::mark_offside(int kicker) {
    const int t = team_of(kicker), o = 1 - t;
    float first = -1e9f, second = -1e9f;  // the two opponents nearest their own goal line, team frame x
    for (int k = 0; k < TP_TEAM_SIZE; ++k) {
        int j = o * TP_TEAM_SIZE + k;
        if (!st.player_active[j]) continue;
        float x = to_team(t, ppos(j)).x;
        if (x > first) { second = first; first = x; }
        else if (x > second) second = x;
    }
    float ball_x = to_team(t, bpos()).x;
    for (int k = 0; k < TP_TEAM_SIZE; ++k) {
        int j = t * TP_TEAM_SIZE + k;
        if (j == kicker || !st.player_active[j]) continue;
        float x = to_team(t, ppos(j)).x;
        offside_mark[j] = x > 0 && x > ball_x && x > second;
    }
}

void Server::award_restart(int mode, int t, Vec2 ball_at, Vec2 out_at, bool out_of_bounds) {
    place_ball(ball_at, Vec2());
    event(TP_EV_RESTART, t, -1, mode, ball_at);
    if (out_of_bounds) call(kCallOut, mode, t, out_at);
    set_mode(mode, t);
    clear_opponents();
}

void Server::kick_off(int t) {
    for (int k = 0; k < 2; ++k) {
        Vec2 spots[TP_TEAM_SIZE];
        team[k].kick_off_spots(k == t, on_pitch_mask(k), st.cycle, P, spots);
        for (int f = 0; f < TP_TEAM_SIZE; ++f) {
            int i = k * TP_TEAM_SIZE + f;
            if (!st.player_active[i]) continue;
            place_player(i, to_field(k, spots[f]), st.attack_sign[k] > 0 ? 0.0f : 180.0f);
        }
    }
    call(kCallKickOff, TP_MODE_KICK_OFF, t, Vec2());
    place_ball(Vec2(), Vec2());
    ball_holder = -1;
    event(TP_EV_RESTART, t, -1, TP_MODE_KICK_OFF, Vec2());
    set_mode(TP_MODE_KICK_OFF, t);
    clear_opponents();
}

void Server::clear_opponents() {
    if (!is_restart(st.play_mode) || st.mode_team < 0 || P.clear_distance <= 0) return;
    const int o = 1 - st.mode_team;
    const Vec2 b = bpos();
    const float r = P.clear_distance;
    for (int k = 0; k < TP_TEAM_SIZE; ++k) {
        int i = o * TP_TEAM_SIZE + k;
        if (!st.player_active[i]) continue;
        Vec2 p = ppos(i), d = p - b;
        bool moved = false;
        float l2 = d.len2();
        if (l2 < r * r) {
            Vec2 u = l2 > 1e-6f ? d * (1.0f / std::sqrt(l2)) : to_field(o, Vec2(-1, 0));
            p = b + u * (r + 0.01f);
            moved = true;
        }
        if (st.play_mode == TP_MODE_KICK_OFF && to_team(o, p).x > -0.01f) {
            Vec2 q = to_team(o, p);
            q.x = -0.5f - P.player_size;
            p = to_field(o, q);
            moved = true;
        }
        if (moved) {
            const float px = pitch.area_x;
            p = pitch.clamp_to_area(p);
            // Pushed against the edge of the playing area: slide along it until out of the circle.
            Vec2 e = p - b;
            if (e.len2() < r * r) {
                float dy = clampf(e.y, -r, r), dx = std::sqrt(std::max(0.0f, r * r - dy * dy)) + 0.01f;
                p.x = clampf(b.x + (e.x >= 0 ? dx : -dx), -px, px);
                if (dist2(p, b) < r * r) p.x = clampf(b.x - (e.x >= 0 ? dx : -dx), -px, px);
            }
            sync_bodies();
            body_player[i]->SetTransform(b2Vec2(p.x * kBox2dScale, p.y * kBox2dScale), 0);
            body_player[i]->SetLinearVelocity(b2Vec2(0, 0));
            st.player_pos[i][0] = p.x;
            st.player_pos[i][1] = p.y;
            st.player_vel[i][0] = st.player_vel[i][1] = 0;
        }
    }
}

void Server::referee() {
    const int mode = st.play_mode;
    if (ball_holder >= 0) {
        // A goalie holding the ball carries it in front of its body.
        if (mode == TP_MODE_FREE_KICK && st.mode_team == team_of(ball_holder)) {
            int g = ball_holder;
            Vec2 at = ppos(g) + polar(P.player_size + P.ball_size + 0.2f * P.kickable_margin, st.player_body[g]);
            place_ball(at, Vec2());
        } else {
            ball_holder = -1;
        }
    }
    if (mode == TP_MODE_BEFORE_KICK_OFF || mode == TP_MODE_GOAL || mode == TP_MODE_TIME_OVER) return;
    const Vec2 b = bpos(), a = prev_ball;
    const int lt = st.last_touch >= 0 ? team_of(st.last_touch) : -1;
    // rcssserver referee.cpp TouchRef::analyseImpl and Referee::crossGoalLine: the ball is out when it is
    // wholly over a line (its centre beyond the line + ball_size); a goal when it crosses the goal line there
    // within goal_width / 2 + goal_post_radius of the centre.
    const float out_x = pitch.half_len + P.ball_size, out_y = pitch.half_wid + P.ball_size;
    if (std::fabs(b.x) > out_x) {
        const float sx = sgn(b.x);
        float t = b.x != a.x ? (sx * out_x - a.x) / (b.x - a.x) : 1.0f;
        t = clampf(t, 0.0f, 1.0f);
        const float yc = a.y + t * (b.y - a.y);
        const Vec2 out_at(sx * pitch.half_len, clampf(yc, -pitch.half_wid, pitch.half_wid));
        const int attacker = st.attack_sign[0] == int(sx) ? 0 : 1, defender = 1 - attacker;
        if (std::fabs(yc) <= P.goal_width / 2 + P.goal_post_radius) {
            st.score[attacker] += 1;
            event(TP_EV_GOAL, attacker, st.last_touch, TP_MODE_GOAL, out_at);
            call(kCallOut, TP_MODE_GOAL, attacker, out_at);
            place_ball(Vec2(sx * (pitch.half_len + 1.0f), yc), Vec2());
            set_mode(TP_MODE_GOAL, attacker);
        } else if (lt == defender) {
            Vec2 at(sx * (pitch.half_len - P.corner_kick_margin), sgn(yc) * (pitch.half_wid - P.corner_kick_margin));
            award_restart(TP_MODE_CORNER_KICK, attacker, at, out_at, true);
        } else {
            Vec2 at(sx * (pitch.half_len - P.goal_area_length), sgn(yc) * (P.goal_area_width / 2));
            award_restart(TP_MODE_GOAL_KICK, defender, at, out_at, true);
        }
    } else if (std::fabs(b.y) > out_y) {
        const float sy = sgn(b.y);
        float t = b.y != a.y ? (sy * out_y - a.y) / (b.y - a.y) : 1.0f;
        t = clampf(t, 0.0f, 1.0f);
        const float xc = clampf(a.x + t * (b.x - a.x), -pitch.half_len, pitch.half_len);
        const Vec2 at(xc, sy * pitch.half_wid);
        // The team that did not touch it last throws in; untouched, the team defending that half.
        int taker = lt >= 0 ? 1 - lt : (xc * float(st.attack_sign[0]) > 0 ? 1 : 0);
        award_restart(TP_MODE_KICK_IN, taker, at, at, true);
    } else if (is_restart(st.play_mode)) {
        clear_opponents();
    }
}

void Server::advance_clock() {
    if (st.play_mode == TP_MODE_BEFORE_KICK_OFF || st.play_mode == TP_MODE_TIME_OVER) return;
    counters.cycles_by_mode[st.play_mode] += 1;
    // rcssserver stadium.cpp Stadium::step: in the pause after a goal the clock stands (stoppage time), and
    // it ticks once, in the cycle that ends the pause.
    const bool after_goal = st.play_mode == TP_MODE_GOAL && !mode_fresh;
    if (!after_goal) st.cycle += 1;
    // A mode set during this cycle has lasted no full cycle yet.
    if (!mode_fresh) st.mode_cycles += 1;
    mode_fresh = false;
    for (int &ban : catch_ban) if (ban > 0) ban -= 1;
    if (st.play_mode == TP_MODE_GOAL && st.mode_cycles >= P.after_goal_cycles) {
        kick_off(1 - st.mode_team);
        if (after_goal) st.cycle += 1;
    } else if (is_restart(st.play_mode) && P.drop_ball_cycles > 0 && st.mode_cycles >= P.drop_ball_cycles) {
        event(TP_EV_DROP_BALL, -1, -1, st.play_mode, bpos());
        set_mode(TP_MODE_PLAY_ON, -1);  // a restart not taken in time: the ball is dropped where it is
    }
    if (st.cycle >= st.half * P.half_cycles) {
        event(TP_EV_HALF, -1, -1, st.half, bpos());
        call(kCallHalfEnd, -1, -1, Vec2());
        if (st.half < P.halves) {
            st.half += 1;
            if (P.side_change) {
                st.attack_sign[0] = -st.attack_sign[0];
                st.attack_sign[1] = -st.attack_sign[1];
            }
            for (int i = 0; i < TP_NUM_PLAYERS; ++i) {  // the half-time break restores the players
                st.player_stamina[i] = P.stamina_max;
                st.player_effort[i] = P.effort_max;
                st.player_recovery[i] = 1.0f;
            }
            call(kCallHalfTime, -1, -1, Vec2());
            kick_off((st.half - 1) % 2);
        } else {
            set_mode(TP_MODE_TIME_OVER, -1);
            st.game_over = 1;
        }
    }
}

}  // namespace tp
