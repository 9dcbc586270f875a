// perception.cpp -- what each player senses: the server's true state turned into see messages.
//
// A sight arrives every sight_interval (75/150/300 ms for the narrow/normal/wide view). It shows the
// objects inside the view cone around the face direction (body + neck), and, in every direction, objects
// within visible_distance as the server sends them: distance and direction only, no team, number or
// velocity (rcssserver visualsenderplayer.cpp). Distances are quantised as the server does,
// d' = quantize(exp(quantize(ln d, quantize_step)), 0.1), directions are rounded to dir_quantize degrees,
// velocities carry noise that grows with distance, and far players are not always identified by team or
// number. What a player makes of it (its world model) is the players' business (players/world_model.cpp).
#include <algorithm>
#include <iterator>
#include <limits>

#include "senses.hpp"

namespace tp {

namespace {
constexpr struct PlayerBits {
    uint32_t bit[TP_NUM_PLAYERS];
    constexpr PlayerBits() : bit() {
        for (int j = 0; j < TP_NUM_PLAYERS; ++j) bit[j] = 1u << j;
    }
} kPlayerBits;
}  // namespace


// The server's distance quantisation, d' = quantize(exp(quantize(ln d, q)), 0.1), tabulated: ln d rounds
// to k*q exactly when d lies between exp((k - 0.5) q) and exp((k + 0.5) q).
void Senses::build_distance_table(const tp_params &P) {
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

void Senses::init(const Server &s, uint64_t seed) {
    view.init(s.P);
    build_distance_table(s.P);
    rng.seed(seed, 2);
    std::fill(std::begin(face_deg), std::end(face_deg), std::numeric_limits<float>::quiet_NaN());
    // Sights are staggered: clients connect at different times.
    for (int i = 0; i < TP_NUM_PLAYERS; ++i)
        next_sight_ms[i] = std::fmod(float(i) * 37.0f, view.interval_ms[s.team[team_of(i)].def.view_mode]);
}

void Senses::tell(const Server &s, int i, Sensation &out) {
    out.body = s.body_sense(i);
    out.sees = false;
    if (perfect(s, i)) {
        perfect_sight(s, out.see);
        out.sees = true;
        return;
    }
    if (s.time_ms + 1e-3f >= next_sight_ms[i]) {
        sight(s, i, out.see);
        out.sees = true;
        const float interval = view.interval_ms[s.team[team_of(i)].def.view_mode];
        next_sight_ms[i] += interval;
        if (next_sight_ms[i] <= s.time_ms) next_sight_ms[i] = s.time_ms + interval;
    }
}

void Senses::look(const Server &s, int i, See &out) {
    if (perfect(s, i)) perfect_sight(s, out);
    else sight(s, i, out);
}

void Senses::perfect_sight(const Server &s, See &out) const {
    out.ball = true;
    out.ball_seen = Seen{-1, -1, true, s.bpos(), s.bvel()};
    out.n_players = 0;
    out.n_near = 0;
    for (int j = 0; j < TP_NUM_PLAYERS; ++j)
        if (s.st.player_active[j]) out.players[out.n_players++] = Seen{int8_t(team_of(j)), int8_t(j), true, s.ppos(j), s.pvel(j)};
}

void Senses::sight(const Server &s, int i, See &out) {
    const tp_state &st = s.st;
    const tp_params &P = s.P;
    const int vm = s.team[team_of(i)].def.view_mode;
    const float half = view.half_angle[vm];
    const float face = st.player_body[i] + st.player_neck[i];
    // The face direction's cosine and sine, kept from this player's last sight while its face has not
    // turned (most cycles it dashes or waits): the very numbers polar() would give again.
    if (!(face == face_deg[i])) {
        face_deg[i] = face;
        face_dir[i] = polar(1.0f, face);
    }
    const Vec2 fdir = face_dir[i], self = s.ppos(i);
    const float c = view.cos_half[vm], c2 = c * c;
    const float near2 = P.visible_distance * P.visible_distance;
    const float dq = P.dir_quantize, inv_dq = dq > 0 ? 1.0f / dq : 0.0f;
    const bool wide_cone = half > 90.0f, all_round = half >= 180.0f;
    // The noise stream as a local, put back at the end: the compiler keeps it in registers (through
    // this->rng, every draw would load and store it, since out might alias it).
    Rng noise = rng;
    const DistanceTable quantized_distance = distance_table();

    // Pass 1, branch-free over all objects (the compiler vectorises it): which ones does this sight show?
    // Index 22 is the ball.
    float rx[TP_NUM_PLAYERS + 1], ry[TP_NUM_PLAYERS + 1], rd2[TP_NUM_PLAYERS + 1];
    int32_t visible[TP_NUM_PLAYERS + 1], cone[TP_NUM_PLAYERS + 1];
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
            cone[j] = round_all | int32_t(dot >= 0.0f) | int32_t(dot * dot <= d2 * c2);
            visible[j] = cone[j] | int32_t(d2 <= near2);
        }
    } else {
        for (int j = 0; j <= TP_NUM_PLAYERS; ++j) {
            float dot = rx[j] * fx + ry[j] * fy, d2 = rd2[j];
            cone[j] = int32_t(dot > 0.0f) & int32_t(dot * dot >= d2 * c2);
            visible[j] = cone[j] | int32_t(d2 <= near2);
        }
    }
    visible[i] = 0;
    // The players this sight shows, a bit each, visited in index order: a test of each player's visibility
    // would be a jump the processor guesses wrong about a third of the time.
    // (Ands and ors with a table of the bits, which the compiler vectorises; shifts by j it does not.)
    uint32_t shown = 0;
    for (int j = 0; j < TP_NUM_PLAYERS; ++j)
        shown |= uint32_t(-(visible[j] & int32_t(st.player_active[j] != 0))) & kPlayerBits.bit[j];
    // The server's view of object j, at distance d from the player: quantised distance and direction.
    auto observe = [&](int j, float d) {
        Vec2 rel(rx[j], ry[j]);
        float d2 = rd2[j];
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
        return Vec2(v.x + noise.uniform(-r, r), v.y + noise.uniform(-r, r));
    };

    // The ball; its velocity only in the cone and near enough (outside the cone, within visible_distance,
    // the server sends its distance and direction only: sendHighBall, closeName).
    out.ball = visible[TP_NUM_PLAYERS] != 0;
    if (out.ball) {
        const float d = std::sqrt(rd2[TP_NUM_PLAYERS]);
        Seen &b = out.ball_seen;
        b.pos = observe(TP_NUM_PLAYERS, d);
        b.near_only = !cone[TP_NUM_PLAYERS];
        b.has_vel = !b.near_only && d <= P.team_far_length;
        if (b.has_vel) b.vel = noisy_vel(s.bvel(), d);
    }
    // Players: the team is seen up to team_far_length (and by chance up to team_too_far_length), the
    // number up to unum_far_length (and by chance up to unum_too_far_length).
    out.n_players = 0;
    out.n_near = 0;
    for (; shown; shown &= shown - 1) {
        const int j = __builtin_ctz(shown);
        float d = std::sqrt(rd2[j]);
        if (!cone[j]) {
            // Outside the cone, within visible_distance: a player of no known team or number, distance and
            // direction only (visualsenderplayer.cpp sendHighPlayer: closeName).
            Seen &e = out.near[out.n_near++];
            e.near_only = true;
            e.pos = observe(j, d);
            continue;
        }
        bool team_known = d <= P.team_far_length ||
                          (d < P.team_too_far_length &&
                           noise.uniform() * (P.team_too_far_length - P.team_far_length) <
                               P.team_too_far_length - d);
        if (!team_known) continue;  // an unidentified shape: not told
        Vec2 pos = observe(j, d);
        bool unum_known = d <= P.unum_far_length ||
                          (d < P.unum_too_far_length &&
                           noise.uniform() * (P.unum_too_far_length - P.unum_far_length) <
                               P.unum_too_far_length - d);
        Seen &e = out.players[out.n_players++];
        e.team = int8_t(team_of(j));
        e.player = int8_t(unum_known ? j : -1);
        e.pos = pos;
        e.has_vel = d <= P.unum_far_length;
        e.vel = e.has_vel ? noisy_vel(s.pvel(j), d) : Vec2();   // zero when not seen
    }
    rng = noise;
}

}  // namespace tp
