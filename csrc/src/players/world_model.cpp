// world_model.cpp -- the players' set-up, and what they make of their sensations: each player's world
// model, predicted forward under decay between sights, its confidence decaying by wm_conf_decay per cycle;
// and what they do on hearing the referee.
#include <algorithm>
#include <cstring>

#include "lanes.hpp"
#include "players.hpp"

namespace tp {

void Players::init(const tp_match_def &d) {
    P = d.params;
    pitch.init(P);
    view.init(P);
    for (int k = 0; k < 2; ++k) {
        TeamRuntime &T = team[k];
        T.sheet.init(d.team[k], k);
        const int g = T.sheet.def.goalie;
        for (int f = 0; f < TP_TEAM_SIZE; ++f) {
            float x = T.sheet.def.formation[f][0] / (pitch.half_len / 52.5f);
            T.line[f] = (f == g) ? 0 : (x < -22 ? 1 : (x < 5 ? 2 : 3));
        }
        // The formation of either half of the switching team's squeeze (cycle 0 and one interval on).
        const int interval = T.sheet.def.switch_interval_cycles > 0 ? T.sheet.def.switch_interval_cycles : P.half_cycles;
        for (int f = 0; f < TP_TEAM_SIZE; ++f)
            for (int h = 0; h < 2; ++h) T.formation[h][f] = T.sheet.formation_point(f, h * interval, P);
        T.home_lo = Vec2(-pitch.half_len + P.penalty_area_length * 0.6f, -pitch.half_wid + 1.0f);
        T.home_hi = Vec2(pitch.half_len - P.penalty_area_length * 0.5f, pitch.half_wid - 1.0f);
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
    reach_table.init(reach, pitch.kickable_area);
    {
        float g = 0, dk = 1;
        for (int k = 0; k <= kMaxPredict; ++k) {
            geom[k] = g;
            g += dk;
            dk *= P.ball_decay;
        }
    }
    for (int q = 0; q < 12; ++q) {
        geom_blk[q] = geom[8 * std::min(q, 9) + 7];
        reach_blk[q] = reach[8 * std::min(q, 9) + 7];
    }
    conf_table[0] = 1.0f;
    for (int a = 1; a < kConfTable; ++a) conf_table[a] = conf_table[a - 1] * P.wm_conf_decay;
    rng_team[0].seed(d.seed, 3);
    rng_team[1].seed(d.seed, 4);
    std::memset(decisions, 0, sizeof decisions);
    for (int i = 0; i < TP_NUM_PLAYERS; ++i)
        brain[i].on_pitch = (team[team_of(i)].sheet.def.active >> (i % TP_TEAM_SIZE)) & 1;
}

void Players::hear(const Referee &r) { now = r; }

void Players::hear(const RefereeCall &call) {
    switch (call.kind) {
    case kCallOut: close_all_records(call, TP_OUTCOME_OUT); break;
    case kCallHalfEnd: close_all_records(call, TP_OUTCOME_CUT); break;
    case kCallHalfTime:  // after the break nobody knows where the ball is
        for (Brain &b : brain) b.wm.ball.seen = -1;
        break;
    case kCallKickOff:   // a kick in progress ends with the placement
        for (Brain &b : brain)
            if (b.on_pitch) b.kicking = false;
        break;
    default: break;
    }
}

void Players::predict_world_model(int i) {
    WorldModel &w = brain[i].wm;
    if (w.ball.seen >= 0) {
        w.ball.pos += w.ball.vel;
        w.ball.vel *= P.ball_decay;
    }
    // Only the estimates that move (WorldModel::moving); one that comes to rest leaves the set. Coming to
    // rest is a coin toss to the branch predictor: its velocity is zeroed by a mask of its bits.
    const float decay = P.player_decay;
    uint32_t moving = w.moving;
    for (uint32_t m = moving; m; m &= m - 1) {
        const int j = __builtin_ctz(m);
        Estimate &e = w.player[j];
        const float vx = e.vel.x * decay, vy = e.vel.y * decay;
        e.pos.x = e.pos.x + e.vel.x;
        e.pos.y = e.pos.y + e.vel.y;
        const uint32_t rest = vx * vx + vy * vy < 1e-4f;   // below 1 cm per cycle: at rest
        const uint32_t keep = rest - 1u;                   // all bits while moving, none at rest
        uint32_t bx, by;
        std::memcpy(&bx, &vx, sizeof bx);
        std::memcpy(&by, &vy, sizeof by);
        bx &= keep;
        by &= keep;
        std::memcpy(&e.vel.x, &bx, sizeof bx);
        std::memcpy(&e.vel.y, &by, sizeof by);
        moving &= ~(rest << j);
    }
    w.moving = moving;
}

void Players::perceive(int i, const Sensation &s) {
    Brain &b = brain[i];
    WorldModel &w = b.wm;
    b.body = s.body;
    predict_world_model(i);
    w.self_pos = s.body.pos;
    w.self_vel = s.body.vel;
    w.self_body = s.body.body;
    w.self_neck = s.body.neck;
    w.player[i].pos = w.self_pos;
    w.player[i].vel = w.self_vel;
    w.player[i].seen = now.cycle;
    w.note_moving(i);
    if (s.sees) apply_see(i, s.body, s.see);
}

void Players::first_look(int i, const BodySense &body, const See &see) {
    WorldModel &w = brain[i].wm;
    w.self_pos = body.pos;
    w.self_body = body.body;
    apply_see(i, body, see);
}

void Players::moved(int i, const BodySense &body) {
    WorldModel &w = brain[i].wm;
    w.self_pos = body.pos;
    w.self_vel = body.vel;
    w.self_body = body.body;
    w.self_neck = body.neck;
    w.player[i].pos = body.pos;
}

void Players::forget_ball(int i) { brain[i].wm.ball.seen = -1; }

void Players::forget_all(int i) {
    WorldModel &w = brain[i].wm;
    w.ball = Estimate();
    for (Estimate &e : w.player) e = Estimate();
    w.moving = 0;
    w.sights = 0;
}

// The matching of a player seen without its number, in SIMD lanes (GCC's and Clang's vector extension,
// as in features.cpp: each operator works lane by lane, IEEE float as in scalar code). Lane m of a team's
// keys is its player m, the twelfth lane padding. A key is where that estimate is, or, never seen, a point
// far away along x, farther in index order (1e6 + 1e3 m, 0): the never-seen come last, in index order.
namespace {

constexpr int kKeyLanes = 4, kKeyVecs = 3;   // 12 lanes, at least TP_TEAM_SIZE
constexpr int kKeys = kKeyLanes * kKeyVecs;
static_assert(kKeys > TP_TEAM_SIZE && kKeys <= 32, "a team's keys fill their lanes, a bit each");
static_assert(kKeyLanes == 4, "a key vector is lanes.hpp's four lanes");
typedef F4 KeyF;
typedef I4 KeyI;
typedef F2 KeyXY;

struct TeamKeys {
    KeyF x[kKeyVecs], y[kKeyVecs];
};

KeyF splat(float a) { return KeyF{a, a, a, a}; }
KeyI splat(int32_t a) { return KeyI{a, a, a, a}; }
KeyI lane_bits(int v) {   // bit m in lane m of the v-th vector
    KeyI b;
    for (int l = 0; l < kKeyLanes; ++l) b[l] = int32_t(1u << (v * kKeyLanes + l));
    return b;
}
KeyF min_lanes(KeyF a, KeyF b) { return a < b ? a : b; }   // b where a is NaN
constexpr float never_x(int m) { return 1e6f + 1e3f * float(m); }

// A team's estimates e[0..TP_TEAM_SIZE) as keys (the padding lane repeats the last one). Each position is
// loaded whole (x and y side by side, as an Estimate holds them), four of them split into x and y lanes.
void team_keys(const Estimate *e, TeamKeys &k) {
    for (int v = 0; v < kKeyVecs; ++v) {
        KeyXY pos[kKeyLanes];
        int32_t seen[kKeyLanes];
        KeyF far;
        for (int l = 0; l < kKeyLanes; ++l) {
            const int m = v * kKeyLanes + l;
            const Estimate &q = e[std::min(m, TP_TEAM_SIZE - 1)];
            std::memcpy(&pos[l], &q.pos, sizeof pos[l]);
            seen[l] = q.seen;
            far[l] = never_x(m);
        }
        const KeyF p01 = __builtin_shufflevector(pos[0], pos[1], 0, 1, 2, 3);
        const KeyF p23 = __builtin_shufflevector(pos[2], pos[3], 0, 1, 2, 3);
        const KeyF x = __builtin_shufflevector(p01, p23, 0, 2, 4, 6);
        const KeyF y = __builtin_shufflevector(p01, p23, 1, 3, 5, 7);
        const KeyI never = KeyI{seen[0], seen[1], seen[2], seen[3]} < 0;
        k.x[v] = never ? far : x;
        k.y[v] = never ? KeyF{} : y;
    }
}

// The lane of the key nearest p, of the lanes not taken (bit m of `taken`: lane m; the padding is never
// taken), the first on a tie; -1 if none is nearer than 1e30 in squared distance. It is what a pass in
// lane order with best = 1e30 and `e2 < best` picks: the smallest of the squared distances below 1e30, at
// the first lane that holds it. A taken lane's squared distance is made NaN (all bits set), never below
// anything, never equal to anything.
int nearest_key(const TeamKeys &k, Vec2 p, uint32_t taken) {
    const KeyF px = splat(p.x), py = splat(p.y);
    const KeyI tk = splat(int32_t(taken | ~((1u << TP_TEAM_SIZE) - 1)));
    KeyF e2[kKeyVecs], lo = splat(1e30f);
    for (int v = 0; v < kKeyVecs; ++v) {
        const KeyI bit = lane_bits(v);
        const KeyF dx = k.x[v] - px, dy = k.y[v] - py;
        const KeyF d2 = dx * dx + dy * dy;
        e2[v] = (KeyF)((KeyI)d2 | ((tk & bit) == bit));
        lo = min_lanes(e2[v], lo);
    }
    // The smallest of the four lanes in every lane (two swaps), then a bit for each lane that holds it.
    lo = min_lanes(lo, __builtin_shufflevector(lo, lo, 2, 3, 0, 1));
    lo = min_lanes(lo, __builtin_shufflevector(lo, lo, 1, 0, 3, 2));
    if (!(lo[0] < 1e30f)) return -1;
    KeyI hits = KeyI{};
    for (int v = 0; v < kKeyVecs; ++v) {
        const KeyI bit = lane_bits(v);
        hits |= (e2[v] == lo) & bit;
    }
    hits |= __builtin_shufflevector(hits, hits, 2, 3, 0, 1);
    hits |= __builtin_shufflevector(hits, hits, 1, 0, 3, 2);
    return __builtin_ctz(uint32_t(hits[0]));
}

}  // namespace

// A see message into the world model. The ball: where it should have been seen and was not, the estimate
// is wrong: forgotten; seen only by its nearness, it keeps its own velocity estimate (none if it had no
// estimate). A player seen without its number: the nearest estimate of its team not yet updated by this
// sight (never-seen estimates come last, in index order); a player seen only by its nearness (no team):
// after those, the nearest estimate of either team not yet updated, of the players on the pitch.
void Players::apply_see(int i, const BodySense &body, const See &see) {
    Brain &br = brain[i];
    WorldModel &w = br.wm;
    if (see.ball) {
        w.ball.pos = see.ball_seen.pos;
        if (see.ball_seen.has_vel) w.ball.vel = see.ball_seen.vel;
        else if (see.ball_seen.near_only && w.ball.seen < 0) w.ball.vel = Vec2();
        w.ball.seen = now.cycle;
    } else if (w.ball.seen >= 0) {
        const int vm = team[team_of(i)].sheet.def.view_mode;
        const float half = view.half_angle[vm];
        const float face = body.body + body.neck;
        if (!(face == br.face_deg)) {   // turned since (most sights come while it dashes or waits)
            br.face_deg = face;
            br.face_dir = polar(1.0f, face);
        }
        const Vec2 fdir = br.face_dir;
        const float c = view.cos_half[vm], c2 = c * c;
        const float near2 = P.visible_distance * P.visible_distance;
        const bool wide_cone = half > 90.0f, all_round = half >= 180.0f;
        Vec2 prel = w.ball.pos - body.pos;
        float p2 = prel.len2(), dot = prel.dot(fdir);
        bool cone = all_round || (wide_cone ? (dot >= 0.0f || dot * dot <= p2 * c2) : (dot > 0.0f && dot * dot >= p2 * c2));
        if (p2 > near2 && cone) w.ball.seen = -1;
    }
    // Which estimates this sight has updated already, a bit per player.
    uint32_t updated = 1u << i;
    // A team's keys, made at its first player seen without a number (bit t of `keyed`). Made then, they
    // hold what every estimate not yet updated holds: an updated one is never taken, whatever it holds.
    TeamKeys keys[2];
    uint32_t keyed = 0;
    const int32_t cycle = now.cycle;
    uint32_t moving = w.moving;   // WorldModel::note_moving, kept here till the loop ends
    for (int k = 0; k < see.n_players; ++k) {
        const Seen &s = see.players[k];
        int entry = s.player;
        if (entry < 0) {
            const int tj = s.team, base = tj * TP_TEAM_SIZE;
            if (!((keyed >> tj) & 1)) {
                team_keys(&w.player[base], keys[tj]);
                keyed |= 1u << tj;
            }
            const int m = nearest_key(keys[tj], s.pos, updated >> base);
            if (m < 0) continue;
            entry = base + m;
        }
        updated |= 1u << entry;
        Estimate &e = w.player[entry];
        e.pos = s.pos;
        e.vel = s.vel;   // zero when not seen
        e.seen = cycle;
        // WorldModel::moves(e), from the sight's own numbers (not read back from the estimate just written).
        moving = (moving & ~(1u << entry)) | (uint32_t((cycle >= 0) & WorldModel::nonzero(s.vel)) << entry);
    }
    w.moving = moving;
    for (int k = 0; k < see.n_near; ++k) {
        const Vec2 pos = see.near[k].pos;
        int entry = -1;
        float best = 1e30f;
        // Selects, not jumps, as above; an estimate this sight updated, or of a player off the pitch
        // (who is on the pitch is known to all), is never taken.
        for (int j = 0; j < TP_NUM_PLAYERS; ++j) {
            const Estimate &e = w.player[j];
            float e2 = e.seen < 0 ? 1e12f : dist2(e.pos, pos);   // never seen: last, the first in index order
            bool ok = !((updated >> j) & 1) & brain[j].on_pitch & (e2 < best);
            best = ok ? e2 : best;
            entry = ok ? j : entry;
        }
        if (entry < 0) continue;
        updated |= 1u << entry;
        w.player[entry].pos = pos;
        w.player[entry].vel = Vec2();
        w.player[entry].seen = now.cycle;
        w.moving &= ~(1u << entry);
    }
    w.sights += 1;
}

void Players::world_model_copy(int i, tp_world_model *out) const {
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
