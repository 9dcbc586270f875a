// perception.cpp -- each player's sight and world model.
//
// A sight arrives every sight_interval (75/150/300 ms for the narrow/normal/wide view). It shows the
// objects inside the view cone around the face direction (body + neck), and any object within
// visible_distance in every direction. Distances are quantised as the server does,
// d' = quantize(exp(quantize(ln d, quantize_step)), 0.1), directions are rounded to dir_quantize degrees,
// velocities carry noise that grows with distance, and far players are not always identified by team or
// number. Between sights every estimate is predicted forward under its decay, and its confidence decays
// by wm_conf_decay per cycle. Players know their own position, body and neck exactly (the server's
// landmark quantisation is 0.01: self-localisation errors are centimetres).
#include <algorithm>

#include "match.hpp"

namespace tp {


// The server's distance quantisation, d' = quantize(exp(quantize(ln d, q)), 0.1), tabulated: ln d rounds
// to k*q exactly when d lies between exp((k - 0.5) q) and exp((k + 0.5) q).
void Match::build_distance_table() {
    const double q = P.quantize_step;
    int k_lo = int(std::floor(std::log(1e-3) / q)) - 1, k_hi = int(std::ceil(std::log(2000.0) / q)) + 1;
    dq_bound2.clear();
    dq_value.clear();
    dq_k_lo = k_lo;
    dq_inv_step = float(1.0 / q);
    for (int k = k_lo; k <= k_hi; ++k) {
        double v = std::max(0.1, std::floor(std::exp(k * q) * 10.0 + 0.5) / 10.0);
        double b = std::exp((k + 0.5) * q);
        dq_value.push_back(float(v));
        dq_bound2.push_back(float(b * b));
    }
}

void Match::predict_world_model(int i) {
    WorldModel &w = brain[i].wm;
    if (w.ball.seen >= 0) {
        w.ball.pos += w.ball.vel;
        w.ball.vel *= P.ball_decay;
    }
    for (auto &e : w.player) {
        if (e.seen < 0 || (e.vel.x == 0.0f && e.vel.y == 0.0f)) continue;
        e.pos += e.vel;
        e.vel *= P.player_decay;
        if (e.vel.len2() < 1e-4f) e.vel = Vec2();  // below 1 cm per cycle: at rest
    }
}

void Match::perfect_sight(int i) {
    WorldModel &w = brain[i].wm;
    w.ball.pos = bpos();
    w.ball.vel = bvel();
    w.ball.seen = st.cycle;
    for (int j = 0; j < TP_NUM_PLAYERS; ++j) {
        if (!st.player_active[j]) continue;
        w.player[j].pos = ppos(j);
        w.player[j].vel = pvel(j);
        w.player[j].seen = st.cycle;
    }
    w.sights += 1;
}

void Match::sight(int i) {
    WorldModel &w = brain[i].wm;
    const int vm = team[team_of(i)].def.view_mode;
    const float half = view_half_angle[vm];
    const float face = st.player_body[i] + st.player_neck[i];
    const Vec2 fdir = polar(1.0f, face), self = ppos(i);
    const float c = std::cos(half * kDeg), c2 = c * c;
    const float near2 = P.visible_distance * P.visible_distance;
    const float dq = P.dir_quantize, inv_dq = dq > 0 ? 1.0f / dq : 0.0f;
    const bool wide_cone = half > 90.0f, all_round = half >= 180.0f;

    // Pass 1, branch-free over all objects (the compiler vectorises it): which ones does this sight show?
    // Index 22 is the ball.
    float rx[TP_NUM_PLAYERS + 1], ry[TP_NUM_PLAYERS + 1], rd2[TP_NUM_PLAYERS + 1];
    int32_t visible[TP_NUM_PLAYERS + 1];
    const float fx = fdir.x, fy = fdir.y, sx = self.x, sy = self.y;
    const int32_t round_all = all_round ? 1 : 0;
    for (int j = 0; j < TP_NUM_PLAYERS; ++j) {
        float x = st.player_pos[j][0] - sx, y = st.player_pos[j][1] - sy;
        rx[j] = x;
        ry[j] = y;
        rd2[j] = x * x + y * y;
    }
    rx[TP_NUM_PLAYERS] = st.ball_pos[0] - sx;
    ry[TP_NUM_PLAYERS] = st.ball_pos[1] - sy;
    rd2[TP_NUM_PLAYERS] = rx[TP_NUM_PLAYERS] * rx[TP_NUM_PLAYERS] + ry[TP_NUM_PLAYERS] * ry[TP_NUM_PLAYERS];
    if (wide_cone) {
        for (int j = 0; j <= TP_NUM_PLAYERS; ++j) {
            float dot = rx[j] * fx + ry[j] * fy, d2 = rd2[j];
            visible[j] = round_all | int32_t(dot >= 0.0f) | int32_t(dot * dot <= d2 * c2) | int32_t(d2 <= near2);
        }
    } else {
        for (int j = 0; j <= TP_NUM_PLAYERS; ++j) {
            float dot = rx[j] * fx + ry[j] * fy, d2 = rd2[j];
            visible[j] = (int32_t(dot > 0.0f) & int32_t(dot * dot >= d2 * c2)) | int32_t(d2 <= near2);
        }
    }
    visible[i] = 0;
    // The server's view of an object at rel from the player: quantised distance and direction.
    auto observe = [&](int j, float &d) {
        Vec2 rel(rx[j], ry[j]);
        float d2 = rd2[j];
        d = std::sqrt(d2);
        if (d < 1e-4f) return self + rel;
        Vec2 r = rel * (quantized_distance(d2) / d);
        if (dq > 0) {
            // The direction relative to the face: atan2 of rel in the face's own frame.
            float ang = fast_atan2_deg(rel.x * -fdir.y + rel.y * fdir.x, rel.x * fdir.x + rel.y * fdir.y);
            float delta = (round_f(ang * inv_dq) * dq - ang) * kDeg;  // at most dq/2: small-angle rotation
            float cs = 1.0f - 0.5f * delta * delta;
            r = Vec2(cs * r.x - delta * r.y, delta * r.x + cs * r.y);
        }
        return self + r;
    };
    auto noisy_vel = [&](Vec2 v, float d) {
        float r = P.vel_noise_rate * d;
        if (r <= 0) return v;
        return Vec2(v.x + rng_percept.uniform(-r, r), v.y + rng_percept.uniform(-r, r));
    };

    // Ball.
    if (visible[TP_NUM_PLAYERS]) {
        float d;
        w.ball.pos = observe(TP_NUM_PLAYERS, d);
        w.ball.vel = d <= P.team_far_length ? noisy_vel(bvel(), d) : w.ball.vel;
        w.ball.seen = st.cycle;
    } else if (w.ball.seen >= 0) {
        // Where the ball should have been seen and was not, the estimate is wrong: forget it.
        Vec2 prel = w.ball.pos - self;
        float p2 = prel.len2(), dot = prel.dot(fdir);
        bool cone = all_round || (wide_cone ? (dot >= 0.0f || dot * dot <= p2 * c2) : (dot > 0.0f && dot * dot >= p2 * c2));
        if (p2 > near2 && cone) w.ball.seen = -1;
    }
    // Players. For matching players whose number is not seen: each team's estimates as plain arrays, built
    // when first needed, and which of them this sight has updated already.
    float cand_x[2][TP_TEAM_SIZE], cand_y[2][TP_TEAM_SIZE];
    bool cand_built[2] = {false, false};
    bool updated[TP_NUM_PLAYERS] = {};
    updated[i] = true;
    for (int j = 0; j < TP_NUM_PLAYERS; ++j) {
        if (!visible[j] || !st.player_active[j]) continue;
        float d = std::sqrt(rd2[j]);
        bool team_known = d <= P.team_far_length ||
                          (d < P.team_too_far_length &&
                           rng_percept.uniform() * (P.team_too_far_length - P.team_far_length) <
                               P.team_too_far_length - d);
        if (!team_known) continue;  // an unidentified shape: not used
        Vec2 pos = observe(j, d);
        bool unum_known = d <= P.unum_far_length ||
                          (d < P.unum_too_far_length &&
                           rng_percept.uniform() * (P.unum_too_far_length - P.unum_far_length) <
                               P.unum_too_far_length - d);
        int entry = j;
        if (!unum_known) {
            // Known team, unknown number: the nearest estimate of that team not yet updated in this sight
            // (never-seen estimates come last, in index order).
            const int tj = team_of(j), base = tj * TP_TEAM_SIZE;
            if (!cand_built[tj]) {
                for (int k = 0; k < TP_TEAM_SIZE; ++k) {
                    const Estimate &e = w.player[base + k];
                    bool never = e.seen < 0;
                    cand_x[tj][k] = never ? 1e6f + 1e3f * float(k) : e.pos.x;  // far away, in index order
                    cand_y[tj][k] = never ? 0.0f : e.pos.y;
                }
                cand_built[tj] = true;
            }
            float best = 1e30f;
            entry = -1;
            for (int k = 0; k < TP_TEAM_SIZE; ++k) {
                float dx = cand_x[tj][k] - pos.x, dy = cand_y[tj][k] - pos.y, e2 = dx * dx + dy * dy;
                bool ok = !updated[base + k] & (e2 < best);
                best = ok ? e2 : best;
                entry = ok ? base + k : entry;
            }
            if (entry < 0) continue;
        }
        updated[entry] = true;
        Estimate &e = w.player[entry];
        e.pos = pos;
        e.vel = d <= P.unum_far_length ? noisy_vel(pvel(j), d) : Vec2();
        e.seen = st.cycle;
    }
    w.sights += 1;
}

void Match::perceive() {
    for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
        if (!st.player_active[i] || !perceives(team_of(i))) continue;
        Brain &b = brain[i];
        WorldModel &w = b.wm;
        predict_world_model(i);
        w.self_pos = ppos(i);
        w.self_vel = pvel(i);
        w.self_body = st.player_body[i];
        w.self_neck = st.player_neck[i];
        w.player[i].pos = w.self_pos;
        w.player[i].vel = w.self_vel;
        w.player[i].seen = st.cycle;
        const tp_team_def &td = team[team_of(i)].def;
        if (td.perfect_vision) { perfect_sight(i); continue; }
        if (time_ms + 1e-3f >= b.next_sight_ms) {
            sight(i);
            b.next_sight_ms += sight_interval[td.view_mode];
            if (b.next_sight_ms <= time_ms) b.next_sight_ms = time_ms + sight_interval[td.view_mode];
        }
    }
}

void Match::world_model_copy(int i, tp_world_model *out) const {
    const WorldModel &w = brain[i].wm;
    std::memset(out, 0, sizeof *out);
    out->self_pos[0] = w.self_pos.x;
    out->self_pos[1] = w.self_pos.y;
    out->self_body = w.self_body;
    out->self_neck = w.self_neck;
    out->ball_pos[0] = w.ball.pos.x;
    out->ball_pos[1] = w.ball.pos.y;
    out->ball_vel[0] = w.ball.vel.x;
    out->ball_vel[1] = w.ball.vel.y;
    out->ball_conf = conf(w.ball.seen);
    out->ball_seen_cycle = w.ball.seen;
    for (int j = 0; j < TP_NUM_PLAYERS; ++j) {
        out->player_pos[j][0] = w.player[j].pos.x;
        out->player_pos[j][1] = w.player[j].pos.y;
        out->player_conf[j] = conf(w.player[j].seen);
        out->player_seen_cycle[j] = w.player[j].seen;
    }
    out->sights = w.sights;
}

}  // namespace tp
