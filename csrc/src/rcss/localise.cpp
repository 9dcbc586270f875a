// localise.cpp -- where a player is, from what it sees (the server sends no position): the body direction
// from a line (its seen direction is the angle between the line of sight and the line), the position from
// the flags, then each ball and player it sees placed in the field frame. As CMUnited's and librcsc's
// clients do it, in the simplest form that holds to centimetres near the flags: one line (or, off the
// pitch where two lines are seen, the pair of flags farthest apart), every flag weighted by 1 / distance^2.
#include <cstdlib>
#include <cstring>

#include "rcss.hpp"

namespace tp {
namespace rcss {

namespace {
constexpr float kHalfLen = 52.5f, kHalfWid = 34.0f;   // rcssserver's pitch (fixed: serverparam.h)
constexpr float kGoalHalf = 7.01f;                    // the goal posts' flags (goal_width 14.02 / 2)
constexpr float kPenLen = 16.5f, kPenHalfWid = 20.16f;
constexpr float kOut = 5.0f;                          // the flags beyond the lines
}  // namespace

bool landmark_place(const char *const *w, int n, Vec2 &out) {
    auto is = [&](int k, const char *s) { return k < n && std::strcmp(w[k], s) == 0; };
    auto side = [&](int k) { return is(k, "l") ? -1.0f : (is(k, "r") ? 1.0f : 0.0f); };
    auto tb = [&](int k) { return is(k, "t") ? -1.0f : (is(k, "b") ? 1.0f : 0.0f); };
    auto num = [&](int k, float &v) {
        if (k >= n) return false;
        char *e = nullptr;
        long x = std::strtol(w[k], &e, 10);
        if (*e != 0 || (x != 0 && x != 10 && x != 20 && x != 30 && x != 40 && x != 50)) return false;
        v = float(x);
        return true;
    };
    float v = 0;
    if (is(0, "g")) {                                  // g l, g r: the goals' centres
        if (n != 2 || side(1) == 0) return false;
        out = Vec2(side(1) * kHalfLen, 0);
        return true;
    }
    if (!is(0, "f")) return false;
    if (n == 2 && is(1, "c")) { out = Vec2(0, 0); return true; }
    if (n == 3 && is(1, "c") && tb(2) != 0) { out = Vec2(0, tb(2) * kHalfWid); return true; }
    if (n == 3 && side(1) != 0 && tb(2) != 0) { out = Vec2(side(1) * kHalfLen, tb(2) * kHalfWid); return true; }
    if (n == 4 && is(1, "g") && side(2) != 0 && tb(3) != 0) { out = Vec2(side(2) * kHalfLen, tb(3) * kGoalHalf); return true; }
    if (n == 4 && is(1, "p") && side(2) != 0) {
        const float y = is(3, "c") ? 0.0f : tb(3) * kPenHalfWid;
        if (!is(3, "c") && tb(3) == 0) return false;
        out = Vec2(side(2) * (kHalfLen - kPenLen), y);
        return true;
    }
    // f t 0, f t l 10, f b r 30: beyond the touch lines; f l 0, f l t 10, f r b 20: beyond the goal lines
    if (n == 3 && tb(1) != 0 && num(2, v) && v == 0) { out = Vec2(0, tb(1) * (kHalfWid + kOut)); return true; }
    if (n == 4 && tb(1) != 0 && side(2) != 0 && num(3, v) && v > 0) { out = Vec2(side(2) * v, tb(1) * (kHalfWid + kOut)); return true; }
    if (n == 3 && side(1) != 0 && num(2, v) && v == 0) { out = Vec2(side(1) * (kHalfLen + kOut), 0); return true; }
    if (n == 4 && side(1) != 0 && tb(2) != 0 && num(3, v) && v > 0 && v <= 30) { out = Vec2(side(1) * (kHalfLen + kOut), tb(2) * v); return true; }
    return false;
}

void on_sense_body(const tp_params &P, SelfModel &s, const SenseBodyMsg &sb, float turn_moment) {
    // The turn the server applied to the body: moment / (1 + inertia_moment * speed), at the speed of the
    // cycle before it (the velocity believed till now).
    if (turn_moment != 0) s.body = norm_deg(s.body + turn_moment / (1.0f + P.inertia_moment * s.vel.len()));
    s.neck = sb.head_angle;
    s.speed = sb.speed;
    s.speed_dir = sb.speed_dir;
    s.vel = polar(sb.speed, s.body + s.neck + sb.speed_dir);
    if (P.player_decay > 0) s.pos += s.vel * (1.0f / P.player_decay);
    // The server lowers recovery by recover_dec each cycle the stamina is below recover_dec_thr of its
    // maximum, down to recover_min (Player::updateStamina).
    if (sb.stamina <= P.recover_dec_thr * P.stamina_max) s.recovery = std::max(P.recover_min, s.recovery - P.recover_dec);
    if (s.catch_ban > 0) --s.catch_ban;
}

bool localise(const tp_params &P, SelfModel &s, const SeeMsg &see, const char *own_team, int side, See &out) {
    out = See();
    // The face: a line ahead, at the angle dir between the line of sight and the line. Inside the pitch
    // exactly one line is seen and the player is on its pitch side; its normal (from the player toward the
    // line) then points out of the pitch, and the server sends dir = (normal - face) -/+ 90
    // (VisualSenderPlayerV1::sendLine, calcLineDir).
    int lines = 0;
    const SeenObject *line = nullptr;
    for (int k = 0; k < see.n; ++k)
        if (see.obj[k].kind == SeenObject::kLine) { ++lines; line = &see.obj[k]; }
    float face = 0;
    bool have_face = false;
    if (lines == 1 && line->dir != 0) {
        static const float normal[4] = {180.0f, 0.0f, -90.0f, 90.0f};   // l r t b, y toward the bottom
        const float s2l = line->dir < 0 ? line->dir + 90.0f : line->dir - 90.0f;
        face = norm_deg(normal[int(line->line)] - s2l);
        have_face = true;
    } else {
        // Two flags farthest apart: the face turns their seen bearing into their true bearing.
        const SeenObject *a = nullptr, *b = nullptr;
        float best = 0;
        for (int i = 0; i < see.n; ++i) {
            const SeenObject &oi = see.obj[i];
            if ((oi.kind != SeenObject::kFlag && oi.kind != SeenObject::kGoal) || oi.close || oi.n < 2) continue;
            for (int j = i + 1; j < see.n; ++j) {
                const SeenObject &oj = see.obj[j];
                if ((oj.kind != SeenObject::kFlag && oj.kind != SeenObject::kGoal) || oj.close || oj.n < 2) continue;
                const float d = dist2(oi.landmark, oj.landmark);
                if (d > best) { best = d; a = &oi; b = &oj; }
            }
        }
        if (a && best > 1.0f) {
            const Vec2 ra = polar(a->dist, a->dir), rb = polar(b->dist, b->dir);
            face = norm_deg(angle_deg(b->landmark - a->landmark) - angle_deg(rb - ra));
            have_face = true;
        }
    }
    if (!have_face) return false;
    // The position: each flag's place less its seen offset, weighted by 1 / distance^2.
    Vec2 sum;
    float wsum = 0;
    for (int k = 0; k < see.n; ++k) {
        const SeenObject &o = see.obj[k];
        if ((o.kind != SeenObject::kFlag && o.kind != SeenObject::kGoal) || o.close || o.n < 2) continue;
        const float w = 1.0f / std::max(o.dist * o.dist, 0.01f);
        sum += (o.landmark - polar(o.dist, face + o.dir)) * w;
        wsum += w;
    }
    if (wsum <= 0) return false;
    s.pos = sum * (1.0f / wsum);
    s.body = norm_deg(face - s.neck);
    s.vel = polar(s.speed, face + s.speed_dir);   // the velocity is reported relative to the face
    s.known = true;
    // The ball and the players, in the field frame; their velocity from the changes of distance and
    // direction (relative to this player's own), where the server sent them.
    auto place = [&](const SeenObject &o, Seen &e) {
        const float a = face + o.dir;
        const Vec2 u = polar(1.0f, a);
        e.pos = s.pos + u * o.dist;
        e.has_vel = o.n >= 4;
        if (e.has_vel) {
            const Vec2 perp(-u.y, u.x);
            e.vel = s.vel + u * o.dist_chg + perp * (o.dir_chg * kDeg * o.dist);
        }
        e.near_only = o.close;
    };
    for (int k = 0; k < see.n; ++k) {
        const SeenObject &o = see.obj[k];
        if (o.kind == SeenObject::kBall && o.n >= 2 && !out.ball) {
            out.ball = true;
            place(o, out.ball_seen);
            out.ball_seen.team = -1;
        } else if (o.kind == SeenObject::kPlayer && o.n >= 2) {
            if (o.close || o.team[0] == 0) {
                if (!o.close || out.n_near == TP_NUM_PLAYERS) continue;   // in the cone without a team: not listed
                Seen &e = out.near[out.n_near++];
                place(o, e);
                e.has_vel = false;
                e.vel = Vec2();
                continue;
            }
            if (out.n_players == TP_NUM_PLAYERS) continue;
            Seen &e = out.players[out.n_players];
            place(o, e);
            e.near_only = false;
            const int t = std::strcmp(o.team, own_team) == 0 ? side : 1 - side;
            e.team = int8_t(t);
            e.player = o.unum > 0 ? int8_t(t * TP_TEAM_SIZE + o.unum - 1) : int8_t(-1);
            if (!e.has_vel) e.vel = Vec2();
            // Never this player itself (the server does not show a player itself).
            ++out.n_players;
        }
    }
    return true;
}

}  // namespace rcss
}  // namespace tp
