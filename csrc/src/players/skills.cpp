// skills.cpp -- the players' skills (stamina management: players.hpp): interception, moving to a point, the kick, the
// goalie, the neck; and the home position of the formation. All of it reads the player's own world model
// and body sense.
#include <algorithm>

#include "lanes.hpp"
#include "players.hpp"

namespace tp {

namespace {
// How many of 4 lanes are off, from their bits: a table of 16 nibbles (__builtin_popcount is a library
// call without -mpopcnt).
int lanes_off(unsigned bits) { return int(0x0112122312232334ull >> (4 * bits) & 15u); }
}  // namespace

// The ball's predicted path from this player's estimate under ball decay, path.at(k) = p0 + v0 G_k with
// the geometric sums G_k = (1 - decay^k) / (1 - decay) tabulated at init. own_intercept returns the first
// k at which the ball is within 0.8 of the kickable area of where the player can be by then, or
// kMaxPredict + 1. Since the ball covers at most |v0| G_k and the player reach_k, cycles that fail
// dist(player, p0) <= |v0| G_k + reach_k pace + r cannot be it: they are skipped.
int Players::own_intercept(int i, BallPath &path) const {
    const WorldModel &w = brain[i].wm;
    const float r = pitch.kickable_area * 0.8f, pace = own_pace(i);
    path = BallPath{w.ball.pos, w.ball.vel, geom};
    const float d0 = dist(w.self_pos, w.ball.pos), speed = w.ball.vel.len();
    // The condition's right side grows with k, so the first k that passes it is the number of k that
    // fail. Counted without jumps (a binary search's jumps were mispredicted half the time): first the
    // blocks of 8 cycles whose last cycle fails, then the cycles that fail in the block after them, both
    // 4 at a time (lane by lane the same sums, in the same order).
    auto fails = [&](int k) { return int(!(d0 <= speed * geom[k] + reach[k] * pace + r)); };
    static_assert(kMaxPredict == 80, "the blocks of 8 below cover 0..79, then 80");
    const F4 d0s = splat4(d0), speeds = splat4(speed), paces = splat4(pace), rs = splat4(r);
    int blocks = 0;
    for (int q = 0; q < 12; q += 4) {   // the blocks' last cycles side by side (geom_blk, reach_blk)
        const I4 pass = d0s <= speeds * load4(geom_blk + q) + load4(reach_blk + q) * paces + rs;
        blocks += lanes_off(lane_bits(pass) | (q == 8 ? 0xcu : 0u));   // the two padding lanes: never off
    }
    int lo = 8 * blocks;
    if (blocks == 10) {
        lo += fails(kMaxPredict);
    } else {
        for (int k = 8 * blocks; k < 8 * blocks + 8; k += 4) {
            const I4 pass = d0s <= speeds * load4(geom + k) + load4(reach + k) * paces + rs;
            lo += lanes_off(lane_bits(pass));
        }
    }
    // Then the first cycle from lo at which the player is there, 4 cycles at a time while they last.
    const F4 sx = splat4(w.self_pos.x), sy = splat4(w.self_pos.y);
    const F4 px = splat4(path.p0.x), py = splat4(path.p0.y), vx = splat4(path.v0.x), vy = splat4(path.v0.y);
    int k = lo;
    for (; k + 3 <= kMaxPredict; k += 4) {
        const F4 g = load4(geom + k), lim = load4(reach + k) * paces + rs;
        const F4 dx = sx - (px + vx * g), dy = sy - (py + vy * g);
        const unsigned there = lane_bits(dx * dx + dy * dy <= lim * lim);
        if (there) return k + __builtin_ctz(there);
    }
    for (; k <= kMaxPredict; ++k) {
        float lim = reach[k] * pace + r;
        if (dist2(w.self_pos, path.at(k)) <= lim * lim) return k;
    }
    return kMaxPredict + 1;
}

// The speed a kick needs for the ball to stop d metres away under ball decay (d = v0 / (1 - decay)),
// up to the hard kick's speed.
float Players::kick_speed_for(float d) const { return capped_kick_speed(d * (1.0f - P.ball_decay)); }

// A pass to a teammate arrives with pass_end_speed left: v0 = v_end + d (1 - decay).
float Players::pass_speed_for(float d) const {
    return capped_kick_speed(P.pass_end_speed + d * (1.0f - P.ball_decay));
}

float Players::capped_kick_speed(float v) const { return std::min(v, hard_kick_speed()); }

// CMUnited's kicks add kicks up: CP_shot_speed 2.0 m/cycle, "our average shot speed" (CMUnited-99's
// parameter defaults, made for the 4.x/5.x server), where one kick of the rcssserver 4.x gives at most
// power_max * kick_power_rate = 1.6. A server whose one kick is faster (rcss-19: 2.7) needs no more.
float Players::hard_kick_speed() const {
    float v = std::max(max_kick_speed(P), kShotSpeed);
    return P.ball_speed_max > 0 ? std::min(v, P.ball_speed_max) : v;
}

unsigned Players::on_pitch_mask(int t) const {
    unsigned m = 0;
    for (int f = 0; f < TP_TEAM_SIZE; ++f)
        if (brain[t * TP_TEAM_SIZE + f].on_pitch) m |= 1u << f;
    return m;
}

Vec2 Players::home_position(int i) const {
    const int t = team_of(i), f = i % TP_TEAM_SIZE;
    const TeamRuntime &T = team[t];
    const WorldModel &w = brain[i].wm;
    if (i == T.sheet.goalie_player) return to_field(t, Vec2(-pitch.half_len + 1.5f, 0));
    const Vec2 base = T.formation[T.formation_half][f];   // TeamSheet::formation_point now
    const bool sw = T.sheet.def.kind == TP_TEAM_SWITCHING;
    Vec2 b = w.ball.seen >= 0 ? to_team(t, w.ball.pos) : Vec2();
    Vec2 h(base.x + P.formation_shift_x * b.x, base.y + (sw ? 0.0f : P.formation_shift_y * b.y));
    // Outfield players do not retreat into their own goal area, nor wait on the opponents' goal line.
    h.x = clampf(h.x, T.home_lo.x, T.home_hi.x);
    h.y = clampf(h.y, T.home_lo.y, T.home_hi.y);
    return to_field(t, h);
}

tp_command Players::go_to(int i, Vec2 target, float tol, float power, bool face_ball) {
    Brain &b = brain[i];
    const WorldModel &w = b.wm;
    tp_command c{};
    Vec2 d = target - w.self_pos;
    float dd = d.len();
    // The body's speed only where a turn needs it (a dash does not).
    auto turn = [&](float ang) {
        c.kind = TP_CMD_TURN;
        c.a = clampf(ang * (1.0f + P.inertia_moment * w.self_vel.len()), P.moment_min, P.moment_max);
    };
    // Whether v lies surely within 0.1 deg less than lim of the body's direction (tan_lim = tan of
    // that): its angle off the body, as norm_deg(angle_deg(v) - self_body) makes it (fast_atan2_deg is
    // within 1e-3 deg), is then within lim, and need not be worked out. The body's direction is kept
    // while the body has not turned (a dash does not turn it); anything in doubt (v zero, NaN) is not
    // within.
    auto surely_within = [&](Vec2 v, float tan_lim) {
        if (!(w.self_body == b.body_deg)) {
            b.body_deg = w.self_body;
            b.body_dir = polar(1.0f, w.self_body);
        }
        const float along = v.dot(b.body_dir);
        return along > 0.0f && std::fabs(b.body_dir.cross(v)) <= tan_lim * along;
    };
    if (dd <= tol) {
        if (face_ball && w.ball.seen >= 0) {
            const Vec2 v = w.ball.pos - w.self_pos;
            if (surely_within(v, 0.5750f)) return c;   // tan(29.9 deg)
            float ang = norm_deg(angle_deg(v) - w.self_body);
            if (std::fabs(ang) > 30.0f) turn(ang);
        }
        return c;
    }
    // Turn when the target is off by more than the tolerance's angle, and never within 12 deg (the
    // tolerance's angle is needed only beyond those).
    if (!surely_within(d, 0.2107f)) {   // tan(11.9 deg)
        float ang = norm_deg(angle_deg(d) - w.self_body);
        if (std::fabs(ang) > 12.0f && std::fabs(ang) > std::max(12.0f, fast_atan2_deg(tol, dd))) {
            turn(ang);
            return c;
        }
    }
    // Dash no harder than needed to arrive: the acceleration that covers the rest in one cycle.
    float need = (dd - 0.5f * tol) / std::max(1e-4f, P.dash_power_rate * b.body.effort);
    c.kind = TP_CMD_DASH;
    c.a = clampf(std::min(power, need), 0.0f, P.power_max);
    return c;
}


tp_command Players::intercept(int i, int &k_out) {
    BallPath path;
    int k = own_intercept(i, path);
    k_out = k;
    Vec2 target = path.at(std::min(k, kMaxPredict));
    return go_to(i, target, pitch.kickable_area * 0.5f, chase_power(i), true);
}

void Players::start_kick(int i, Vec2 target, float speed) {
    Brain &b = brain[i];
    b.kicking = true;
    b.kick_cycles = 0;
    b.kick_target = target;
    b.kick_speed = speed;
    b.kick_info = 0;
    b.one_kick = false;
}

// Kick the ball toward kick_target so that it leaves with kick_speed. When the straight path runs
// through the kicker's own body, the ball is first kicked around the body. When one kick cannot reach
// the wanted velocity, a preparation kick may first put the ball where a second kick, added to the
// ball's own velocity, gets more (hard_kick_plan: CMUnited's kicks over several cycles, the 4.02
// server's kicks that accelerate the ball); otherwise the sideways error is cancelled first and the rest
// goes along the line, and the next cycle kicks again while the ball is still kickable.
tp_command Players::kick_skill(int i) {
    Brain &b = brain[i];
    WorldModel &w = b.wm;
    tp_command c{};
    const Vec2 S = w.self_pos, B = w.ball.pos, Vb = w.ball.vel;
    const float body = w.self_body;
    Vec2 to = b.kick_target - B;
    float tl = to.len();
    Vec2 u = tl > 1e-4f ? to * (1.0f / tl) : polar(1.0f, body);
    Vec2 v_des = u * b.kick_speed;
    const bool around = path_through_body(P, S, B, u);
    if (around) {
        float phi_b = angle_deg(B - S), phi_t = angle_deg(u);
        float phi_q = phi_b + clampf(norm_deg(phi_t - phi_b), -90.0f, 90.0f);
        Vec2 Q = S + polar(P.player_size + P.ball_size + 0.5f * P.kickable_margin, phi_q);
        v_des = Q - B;
    }
    const float factor = kick_power_factor(P, B - S, body);
    float eff_max = P.power_max * P.kick_power_rate * factor;
    if (eff_max <= 1e-6f) return c;
    Vec2 a = v_des - Vb;
    float al = a.len();
    if (al > eff_max) {
        Vec2 ud = v_des.len2() > 1e-8f ? v_des * (1.0f / v_des.len()) : u;
        Vec2 perp = Vb - ud * Vb.dot(ud);
        float pl = perp.len();
        float best_now = pl >= eff_max ? 0.0f : Vb.dot(ud) + std::sqrt(eff_max * eff_max - pl * pl);
        Vec2 v1;
        if (!around && b.kick_cycles < kMaxHardKicks - 1 && hard_kick_plan(i, u, b.kick_speed, best_now, eff_max, v1)) {
            a = v1 - Vb;
        } else if (pl >= eff_max) {
            a = -perp * (eff_max / pl);
        } else {
            a = -perp + ud * std::sqrt(eff_max * eff_max - pl * pl);
        }
        al = std::min(a.len(), eff_max);
    }
    c.kind = TP_CMD_KICK;
    c.a = clampf(al / (P.kick_power_rate * factor), 0.0f, P.power_max);
    c.b = norm_deg(angle_deg(a) - body);
    w.ball.vel = Vb + a;  // what the kicker expects the ball to do
    return c;
}

// A preparation kick (CMUnited's kick_hard_moderate, reconstructed): a place Q in the kickable area
// around where the kicker will be next cycle, to which one kick now sends the ball (v1 = Q - B), such
// that the final kick there, added to the ball's velocity decay * v1, gives the most speed along u,
// up to `want`. Chosen only when it beats the best single kick now by 0.1 m/cycle and no opponent is
// close enough to take the ball while the kicker kicks twice. Candidates: 24 directions round the body
// at 4 gaps; the ball's way to Q and its final line from Q must both keep clear of the body.
bool Players::hard_kick_plan(int i, Vec2 u, float want, float best_now, float eff_now, Vec2 &v1_out) const {
    const int t = team_of(i);
    const WorldModel &w = brain[i].wm;
    const Vec2 S = w.self_pos, B = w.ball.pos, Vb = w.ball.vel;
    const float body = w.self_body;
    for (int k = 0; k < TP_TEAM_SIZE; ++k) {
        const Estimate &e = w.player[(1 - t) * TP_TEAM_SIZE + k];
        if (conf(e.seen) < P.wm_min_conf) continue;
        const float near = pitch.kickable_area + kHardKickOpponentRoom;
        if (dist2(e.pos, B) < near * near) return false;
    }
    const Vec2 S1 = S + w.self_vel, S2 = S1 + w.self_vel * P.player_decay;
    const float body_r = P.player_size + P.ball_size, room = pitch.kickable_area - 0.25f - body_r;
    if (room <= 0.05f) return false;
    const float rate = P.power_max * P.kick_power_rate;
    float best = best_now + 0.1f;
    bool found = false;
    // The 24 directions' cosines and sines once, not at every gap: polar(r, a) is r times them.
    float cos_d[24], sin_d[24];
    for (int d = 0; d < 24; ++d) {
        const Vec2 u_d = polar(1.0f, body + 15.0f * float(d));
        cos_d[d] = u_d.x;
        sin_d[d] = u_d.y;
    }
    for (int g = 0; g < 4; ++g) {
        const float r = body_r + 0.15f + room * float(g) / 3.0f;
        for (int d = 0; d < 24; ++d) {
            const Vec2 Q = S1 + Vec2(r * cos_d[d], r * sin_d[d]);   // polar(r, body + 15 d)
            const Vec2 v1 = Q - B;
            if ((v1 - Vb).len2() > eff_now * eff_now) continue;
            const float l1 = v1.len();
            if (l1 > 1e-3f && (path_through_body(P, S, B, v1 * (1.0f / l1)) || path_through_body(P, S1, B, v1 * (1.0f / l1))))
                continue;
            if (path_through_body(P, S2, Q, u)) continue;
            const float eff2 = rate * kick_power_factor(P, Q - S1, body);
            const Vec2 w1 = v1 * P.ball_decay;
            const float perp = std::fabs(w1.cross(u));
            if (perp >= eff2) continue;
            const float s = std::min(want, w1.dot(u) + std::sqrt(eff2 * eff2 - perp * perp));
            if (s > best) { best = s; v1_out = v1; found = true; }
        }
    }
    return found;
}

// The nearest opponent (by i's world model) who can reach i's ball within a cycle: within the kickable
// area plus one full dash from rest of it (reach[2]: reach counts a cycle for a turn first). -1 if none.
int Players::contesting_opponent(int i) const {
    const int t = team_of(i);
    const WorldModel &w = brain[i].wm;
    const float lim = pitch.kickable_area + reach[2];
    float best = lim * lim;
    int who = -1;
    for (int k = 0; k < TP_TEAM_SIZE; ++k) {
        const int j = (1 - t) * TP_TEAM_SIZE + k;
        const Estimate &e = w.player[j];
        if (conf(e.seen) < P.wm_min_conf) continue;
        const float d2 = dist2(e.pos, w.ball.pos);
        if (d2 <= best) { best = d2; who = j; }
    }
    return who;
}

// CMUnited's hold_ball (behave.C), reconstructed: the ball is kicked to the spot at the optimal control
// distance from where the holder will be next cycle, straight away from the opponent (kept on the pitch);
// kick_skill takes it round the body where the straight way runs through it. The optimal control distance
// is player_size + ball_size + 0.7 kickable_margin: 1.585 m in rcss-1998, where CMUnited's CP_opt_ctrl_dist
// for the 4.06 server was 1.6.
tp_command Players::hold_ball(int i, int opponent) {
    Brain &b = brain[i];
    const WorldModel &w = b.wm;
    const Vec2 S1 = w.self_pos + w.self_vel, O = w.player[opponent].pos;
    Vec2 away = S1 - O;
    const float l = away.len();
    away = l > 1e-3f ? away * (1.0f / l) : polar(1.0f, w.self_body + 180.0f);
    Vec2 q = S1 + away * (P.player_size + P.ball_size + 0.7f * P.kickable_margin);
    q.x = clampf(q.x, -pitch.half_len + 0.5f, pitch.half_len - 0.5f);
    q.y = clampf(q.y, -pitch.half_wid + 0.5f, pitch.half_wid - 0.5f);
    start_kick(i, q, dist(q, w.ball.pos));   // the ball there next cycle
    const tp_command c = kick_skill(i);
    b.kick_cycles = 1;
    b.one_kick = true;                       // one kick; the next cycle looks again
    return c;
}

tp_command Players::goalie_play(int i, bool fastest) {
    const int t = team_of(i);
    const WorldModel &w = brain[i].wm;
    Vec2 b = to_team(t, w.ball.pos);
    bool in_area = b.x <= -pitch.half_len + P.penalty_area_length && std::fabs(b.y) <= P.penalty_area_width / 2;
    if (fastest && in_area) {
        int k;
        return intercept(i, k);
    }
    // Stand on the line from the goal centre to the ball, a little out of the goal.
    Vec2 g(-pitch.half_len, 0);
    Vec2 gb = b - g;
    float l = gb.len();
    float out = clampf(l * 0.15f, 1.0f, P.goal_area_length);
    Vec2 p = l > 1e-3f ? g + gb * (out / l) : Vec2(-pitch.half_len + 1.0f, 0);
    p.y = clampf(p.y, -P.goal_width / 2, P.goal_width / 2);
    return go_to(i, to_field(t, p), 0.8f, positioning_power(i), true);
}

float Players::neck_toward(int i, tp_command c) {
    const WorldModel &w = brain[i].wm;
    // Without a neck to turn (rcss-1998: neck_min = neck_max = 0) every wish is clamped to the one angle:
    // where the ball is need not be worked out (the turn below is then the same, or less than 0.5: none).
    float desired = P.neck_min;
    if (P.neck_min < P.neck_max) {
        float body_after = w.self_body;
        if (c.kind == TP_CMD_TURN) body_after += c.a / (1.0f + P.inertia_moment * w.self_vel.len());
        if (w.ball.seen >= 0 && now.cycle - w.ball.seen <= kActAge) {
            desired = norm_deg(angle_deg(w.ball.pos - w.self_pos) - body_after);
        } else {
            desired = float((now.cycle / 2) % 3 - 1) * P.neck_max;  // sweep left, ahead, right
        }
        desired = clampf(desired, P.neck_min, P.neck_max);
    }
    float m = clampf(desired - w.self_neck, P.neck_moment_min, P.neck_moment_max);
    return std::fabs(m) < 0.5f ? 0.0f : m;
}


}  // namespace tp
