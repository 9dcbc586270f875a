// features.cpp -- action-dependent features of a kick: the heuristic obstruction index (e = heur), the
// ~200 pass attributes the learned pass model reads (e = dt), and the evaluation of that tree.
//
// All of it is computed from the kicker's own world model, in its team frame.
#include <algorithm>
#include <limits>
#if defined(__SSE__)
#include <xmmintrin.h>
#endif

#include "lanes.hpp"
#include "players.hpp"

namespace tp {

// CMUnited's obstruction-free index of the kick line from `from` to `to`: it starts at 1, and every
// opponent within heur_base_width + heur_width_slope * s of the line (s = its distance along the line
// from the kicker, over the first heur_max_length m) multiplies it by (its distance to the line) /
// (that width), a factor that grows as the opponent is farther from the line and shrinks as it is
// farther along it. 1 = clear, near 0 = blocked. The opponents the kicker knows about are found once for
// all n lines from `from` (n <= TP_MAX_TARGETS).
void Players::heur_index_all(int i, Vec2 from, const Vec2 *to, int n, float *out) const {
    const int t = team_of(i), o = 1 - t;
    const WorldModel &w = brain[i].wm;
    Vec2 rel[TP_TEAM_SIZE];   // the known opponents, relative to `from`
    int no = 0;
    for (int k = 0; k < TP_TEAM_SIZE; ++k) {
        const Estimate &e = w.player[o * TP_TEAM_SIZE + k];
        if (conf(e.seen) < P.wm_min_conf) continue;
        rel[no++] = to_team(t, e.pos) - from;
    }
    for (int a = 0; a < n; ++a) {
        Vec2 d = to[a] - from;
        float l = d.len();
        if (l < 1e-3f) {
            out[a] = 1.0f;
            continue;
        }
        Vec2 u = d * (1.0f / l);
        float lmax = std::min(l, P.heur_max_length);
        float index = 1.0f;
        for (int k = 0; k < no; ++k) {
            const Vec2 r = rel[k];
            float s = r.dot(u);
            if (s < 0 || s > lmax) continue;
            float off = std::fabs(r.cross(u));
            float width = P.heur_base_width + P.heur_width_slope * s;
            if (off < width) index *= off / width;
        }
        out[a] = index;
    }
}

// A kick at the opponent goal is a shot as hard as the kick skill kicks (hard_kick_speed) at the far
// post from their goalie (whose shirt tells it apart); any other kick stops the ball at the target
// (kick_speed_for). think_player and the drills both use it.
KickPlan Players::plan_kick(int i, Vec2 T) const {
    const int t = team_of(i);
    const WorldModel &w = brain[i].wm;
    const Vec2 B = to_team(t, w.ball.pos);
    KickPlan k;
    if (T.x >= pitch.half_len - 0.01f && std::fabs(T.y) < P.goal_width / 2) {
        const int og = team[1 - t].sheet.goalie_player;
        float gy = og >= 0 && w.player[og].seen >= 0 ? to_team(t, w.player[og].pos).y : -to_team(t, w.self_pos).y;
        k.aim = Vec2(pitch.half_len, (gy > 0 ? -1.0f : 1.0f) * std::max(0.0f, P.goal_width / 2 - 0.7f));
        k.speed = hard_kick_speed();
        k.shot = true;
    } else {
        k.aim = T;
        k.speed = kick_speed_for(dist(T, B));
        k.shot = false;
    }
    return k;
}

namespace {

constexpr float kNever = 100.0f;   // cycles: "cannot get there" (beyond the kMaxPredict-cycle horizon)

// One kick of a decision: where it goes, and the ball's line.
struct KickLine {
    Vec2 T;           // m, team frame: the target
    KickPlan kick;    // what the kick skill will do (plan_kick)
    float L, dir;     // m, deg: length and direction of B -> T
    Vec2 u, ua;       // unit vectors of B -> T and of the ball's actual line (differs for a shot)
    float La;         // m: length of the ball's actual line
};

// The kicked balls of kLanes kicks side by side, cycle by cycle: one cycle of all of them is one SIMD
// operation (the numbers are those of one run at a time, in the same order).
// (lanes.hpp: each operator works lane by lane, IEEE float as in scalar code.)
constexpr int kLanes = 4;
typedef F4 Lanes;
struct BallLanes {
    float s[kMaxPredict + kLanes][kLanes];   // m: distance along the line after k cycles, k = 0..kMaxPredict
                                             // (kick in the first cycle); the rows past kMaxPredict go on
                                             // with the run, for searches kLanes cycles at a time
    float gap_min[kMaxPredict + 1][kLanes];  // min over j <= k of s[j] - reach[j]: how far behind the ball a
                                             // chasing player has fallen, at best
    float s_run[kLanes][kMaxPredict + kLanes];   // s, run by run (lane by lane), for the scans that read
                                                 // kLanes cycles of one run at once; NaN for the kLanes - 1
                                                 // cycles after the ball leaves the pitch (no test passes)
};

// One kicked ball's run (a lane of a BallLanes), and what an interception search reads of it.
struct BallRun {
    const float *s_lane, *gap_lane;   // &s[0][lane], &gap_min[0][lane] of its BallLanes (cycle k: kLanes k floats on)
    const float *s_run;               // s_run[lane] of its BallLanes (cycle k: k floats on)
    float margin;     // m: more than the rounding of an interception test can move it, besides 1e-4 of |a|
    int k_end;        // last cycle the ball is still on the pitch (<= kMaxPredict)
    float t_out;      // cycles until it leaves the pitch, kNever if it stays on within the horizon
    float t_target;   // cycles until it has travelled the distance to the target, kNever if it stops short
    float s(int k) const { return s_lane[k * kLanes]; }
    float gap_min(int k) const { return gap_lane[k * kLanes]; }
};

// The first k in [lo, hi) where pred(k) holds, hi if none, for a pred that is false up to some k and
// true from there on (which the searches below rely on): a binary search. GCC turns its selects into
// jumps; a search of fixed halvings that adds half by a mask (no jumps) made decision_eval_us ~3 us
// slower: each of its steps waits for the last one's load, where a predicted jump does not. (The length
// is unsigned, so that halving it is one shift.)
template <class Pred>
int first_true(int lo, int hi, Pred pred) {
    unsigned len = unsigned(std::max(hi - lo, 0));
    while (len > 0) {
        const unsigned half = len / 2;
        const bool right = !pred(lo + int(half));
        lo = right ? lo + int(half) + 1 : lo;
        len = right ? len - half - 1 : half;
    }
    return lo;
}

// The runs of groups g0 .. g0 + G - 1 of a decision's kicks (lanes past n kick at speed 0).
template <int G>
void run_lanes(const KickLine *ln, int n, int g0, const float *reach, float d, BallLanes *lanes) {
    Lanes s[G], v[G], gap[G];
    for (int g = 0; g < G; ++g) {
        s[g] = Lanes{};
        for (int l = 0; l < kLanes; ++l) {
            const int a = (g0 + g) * kLanes + l;
            v[g][l] = a < n ? ln[a].kick.speed : 0.0f;
            gap[g][l] = 1e30f;
        }
    }
    for (int k = 0; k <= kMaxPredict; ++k) {
        for (int g = 0; g < G; ++g) {
            const Lanes x = s[g] - reach[k];
            gap[g] = x < gap[g] ? x : gap[g];            // std::min(gap, x), lane by lane
            std::memcpy(lanes[g0 + g].s[k], &s[g], sizeof s[g]);
            std::memcpy(lanes[g0 + g].gap_min[k], &gap[g], sizeof gap[g]);
            s[g] += v[g];
            v[g] *= d;
        }
    }
    for (int k = kMaxPredict + 1; k < kMaxPredict + kLanes; ++k) {
        for (int g = 0; g < G; ++g) {
            std::memcpy(lanes[g0 + g].s[k], &s[g], sizeof s[g]);
            s[g] += v[g];
            v[g] *= d;
        }
    }
}

// The runs of a decision's n kicks, all together: each run's sums (and its running minimum of s - reach)
// are a chain of dependent operations, computed kLanes runs at a time (lanes past n kick at speed 0).
// s[] never decreases (kick speeds and the decay are >= 0), so the cycles at which it passes a distance
// are binary searches.
void run_balls(const Players &m, Vec2 B, const KickLine *ln, int n, const ReachTable &rt, BallLanes *lanes,
               BallRun *r) {
    const float hl = m.pitch.half_len, hw = m.pitch.half_wid, d = m.P.ball_decay;
    const float *reach = rt.reach;
    // Two groups at a time step cycle by cycle together, so that their chains overlap.
    for (int g = 0; g * kLanes < n; g += 2) {
        if ((g + 1) * kLanes < n)
            run_lanes<2>(ln, n, g, reach, d, lanes);
        else
            run_lanes<1>(ln, n, g, reach, d, lanes);
    }
    // The runs one by one: 4 x 4 transposes of the lanes.
    for (int g = 0; g * kLanes < n; ++g) {
        BallLanes &q = lanes[g];
        for (int k = 0; k < kMaxPredict + kLanes; k += kLanes) {
#if defined(__SSE__)
            static_assert(kLanes == 4, "a 4 x 4 transpose");
            __m128 r0 = _mm_loadu_ps(q.s[k]), r1 = _mm_loadu_ps(q.s[k + 1]);
            __m128 r2 = _mm_loadu_ps(q.s[k + 2]), r3 = _mm_loadu_ps(q.s[k + 3]);
            _MM_TRANSPOSE4_PS(r0, r1, r2, r3);
            _mm_storeu_ps(q.s_run[0] + k, r0);
            _mm_storeu_ps(q.s_run[1] + k, r1);
            _mm_storeu_ps(q.s_run[2] + k, r2);
            _mm_storeu_ps(q.s_run[3] + k, r3);
#else
            for (int j = k; j < k + kLanes; ++j)
                for (int l = 0; l < kLanes; ++l) q.s_run[l][j] = q.s[j][l];
#endif
        }
    }
    for (int a = 0; a < n; ++a) {
        // Where the line leaves the pitch, as a distance along it from B.
        const Vec2 u = ln[a].ua;
        float s_out = 1e30f;
        if (u.x > 1e-6f) s_out = std::min(s_out, (hl - B.x) / u.x);
        if (u.x < -1e-6f) s_out = std::min(s_out, (-hl - B.x) / u.x);
        if (u.y > 1e-6f) s_out = std::min(s_out, (hw - B.y) / u.y);
        if (u.y < -1e-6f) s_out = std::min(s_out, (-hw - B.y) / u.y);
        s_out = std::max(0.0f, s_out);
        BallRun &q = r[a];
        q.s_lane = &lanes[a / kLanes].s[0][a % kLanes];
        q.gap_lane = &lanes[a / kLanes].gap_min[0][a % kLanes];
        float *s_run = lanes[a / kLanes].s_run[a % kLanes];
        q.s_run = s_run;
        // The ball is out in the first cycle (after the kick's) it is past s_out.
        const int k_out = first_true(1, kMaxPredict + 1, [&](int k) { return q.s(k) > s_out; });
        q.k_end = k_out - 1;
        q.t_out = k_out <= kMaxPredict ? float(k_out) : kNever;
        // A target on a line is reached in the cycle the ball crosses it, the cycle it goes out included.
        const int last = std::min(k_out, kMaxPredict);
        const int k_target = first_true(0, last + 1, [&](int k) { return q.s(k) >= ln[a].La; });
        q.t_target = k_target <= last ? float(k_target) : kNever;
        for (int k = q.k_end + 1; k < q.k_end + kLanes; ++k) s_run[k] = std::numeric_limits<float>::quiet_NaN();
        // Float rounding moves a test by a few parts in 10^7 of the distances in it (s, reach + radius and
        // a, each at most its largest): 1e-4 of them is far more than that.
        q.margin = 1e-4f * (1.0f + q.s(q.k_end) + rt.lim[kMaxPredict]);
    }
}

// A comparison gives -1 (true) or 0 in each lane; lane_bits (lanes.hpp) makes a bit of each.
typedef I4 LaneInts;
static_assert(sizeof(ReachTable::lim) / sizeof(float) >= kMaxPredict + kLanes, "lim[] is read kLanes cycles at a time");

// A count held in lanes, as a float (a whole number: the same as the float sum of ones).
float lane_sum(LaneInts c) { return float(c[0] + c[1] + c[2] + c[3]); }

static_assert(kLanes == 4, "step and lane_sum below spell out 4 lanes");
const LaneInts step = {0, 1, 2, 3};   // lane l: l

// For n players at along-line positions a[p] and offsets h[p] from the line (from the ball), the first
// cycle at which a fresh player can be within radius of the running ball, kNever if not while it is on
// the pitch, into icpt[p]. reach[k] is the distance a player covers in k cycles (one lost to turning), the
// same table the brains use.
void intercept_cycles(const ReachTable &rt, const BallRun &r, const float *as, const float *hs, int n, float *icpt) {
    const float radius = rt.radius;
    for (int p = 0; p < n; ++p) {
        const float a = as[p], h = hs[p];
        // Two bounds on k cut the search short. Both reach[k] and s[k] + reach[k] grow with k, and a
        // player needs reach[k] + radius >= h (its offset) and s[k] + reach[k] + radius >= a (to meet a
        // ball that has not passed it yet): the first k that meets both (or k_end + 1) is where the search
        // starts. The first bound is the reach table's; the second, when the first does not already meet
        // it, a binary search from there.
        int lo = std::min(rt.first_within(h), r.k_end + 1);
        if (lo <= r.k_end && !(r.s(lo) + rt.reach[lo] + radius >= a))
            lo = first_true(lo + 1, r.k_end + 1, [&](int k) { return r.s(k) + rt.reach[k] + radius >= a; });
        // A player the ball has passed must catch up with it first: it needs s[k] - reach[k] <= a + radius
        // (give or take the rounding of the test below: the margin), and gap_min[], which never grows,
        // finds the first cycle that allows it. Nothing before it meets the ball.
        const float catch_up = a + radius + r.margin + 1e-4f * std::fabs(a);
        if (catch_up < 0) lo = first_true(lo, r.k_end + 1, [&](int k) { return r.gap_min(k) <= catch_up; });
        // The first cycle from lo at which it is there, kLanes cycles at a time (lane by lane the same
        // test, in the same order, as one cycle at a time; past k_end the run is NaN, and no test passes).
        const Lanes h2 = Lanes{} + h * h, av = Lanes{} + a;
        int k = lo;
        unsigned there = 0;
        for (; k <= r.k_end; k += kLanes) {
            Lanes sk, lim;
            std::memcpy(&sk, r.s_run + k, sizeof sk);
            std::memcpy(&lim, rt.lim + k, sizeof lim);
            const Lanes ds = sk - av;
            there = lane_bits(ds * ds + h2 <= lim * lim);
            if (there) break;
        }
        float c = kNever;
        if (there) {
            k += __builtin_ctz(there);
            // And a player behind the ball needs reach[j] - s[j] >= -a - radius at some j >= k to come:
            // the search gives up at the first cycle after which no j allows that. Such a j is nearly
            // always k itself (meeting the ball needs it but for rounding), so it is looked for only
            // here, from k on.
            const float behind = -a - radius;
            for (int j = k; j <= r.k_end; ++j)
                if (rt.reach[j] - r.s(j) >= behind) {
                    c = float(k);
                    break;
                }
        }
        icpt[p] = c;
    }
}

// fast_atan2_deg(y, x) lane by lane for y >= 0 (an offset from a line): the same arithmetic, bit for
// bit (its last step, the sign of y, has nothing to do), without branches. Dividing by max(mx, the least
// positive float) instead of returning early gives atan2(0, 0) = 0.
Lanes atan2_deg_lanes(Lanes ay, Lanes x) {
    const Lanes ax = Lanes(LaneInts(x) & 0x7fffffff);   // fabs
    const Lanes mx = ax < ay ? ay : ax, mn = ay < ax ? ay : ax;   // std::max, std::min
    const float tiny = std::numeric_limits<float>::denorm_min();
    const Lanes a = mn / (mx < tiny ? Lanes{} + tiny : mx), s = a * a;
    Lanes r = ((((-0.0117212f * s + 0.05265332f) * s - 0.11643287f) * s + 0.19354346f) * s - 0.33262347f) * s * a +
              0.99997726f * a;
    r = ay > ax ? 1.57079637f - r : r;
    r = x < 0 ? 3.14159274f - r : r;
    return r * (180.0f / kPi);
}

// Everyone the kicker knows about, relative to the ball (B) in its team frame: the opponents at
// [0, no), then the teammates at [no, no + nm), each in shirt order; one array a quantity, so that the
// geometry of a kick line is worked out for all of them in loops the compiler vectorizes.
// The arrays read kLanes players at a time (the counts, the records) are padded to whole lanes, the
// padding zeroed (what it gives is masked off or never read).
constexpr int kPlayerLanes = (TP_NUM_PLAYERS + kLanes - 1) / kLanes * kLanes;
struct Known {
    float rx[TP_NUM_PLAYERS], ry[TP_NUM_PLAYERS];   // m: position - B
    float dk[kPlayerLanes];                          // m: distance to B
    float c[kPlayerLanes];                           // confidence of the estimate
    int no = 0, nm = 0;
};

// The known players' geometry with respect to one kick line, indexed as in Known (m; the angles in deg).
struct Geometry {
    float s[kPlayerLanes], off[kPlayerLanes], to_t[kPlayerLanes], dt[kPlayerLanes];
    float ang_k[kPlayerLanes], ang_t[kPlayerLanes], seg[kPlayerLanes], icpt[kPlayerLanes];
};

// Known players k0..k1-1 nearest to the ball first (ties: shirt order), into by_dist[0, k1 - k0): an
// insertion sort of keys that hold the distance's bits (a float >= 0 orders as its bits do) above the
// index. Once a decision: the distances do not depend on the kick.
void order_by_distance(const Known &kn, int k0, int k1, int *by_dist) {
    uint64_t key[TP_NUM_PLAYERS];
    const int n = k1 - k0;
    for (int j = 0; j < n; ++j) {
        uint32_t bits;
        std::memcpy(&bits, &kn.dk[k0 + j], sizeof bits);
        key[j] = (uint64_t(bits) << 8) | uint64_t(k0 + j);
    }
    for (int j = 1; j < n; ++j) {
        const uint64_t x = key[j];
        int b = j;
        for (; b > 0 && x < key[b - 1]; --b) key[b] = key[b - 1];
        key[b] = x;
    }
    for (int j = 0; j < n; ++j) by_dist[j] = int(key[j] & 0xff);
}

// The n players of by_dist (nearest first) in the order of who gets to the ball first, ties to the
// nearer (then shirt order, as by_dist has them): an insertion sort of keys that hold the interception
// cycle (a whole number up to kNever) above the rank by distance. Taken nearest first, the players are
// mostly in order already.
void order_by_interception(const Geometry &g, const int *by_dist, int n, int *order) {
    uint32_t key[TP_NUM_PLAYERS];
    for (int j = 0; j < n; ++j) key[j] = (uint32_t(int32_t(g.icpt[by_dist[j]])) << 8) | uint32_t(j);
    for (int j = 1; j < n; ++j) {
        const uint32_t x = key[j];
        int b = j;
        for (; b > 0 && x < key[b - 1]; --b) key[b] = key[b - 1];
        key[b] = x;
    }
    for (int j = 0; j < n; ++j) order[j] = by_dist[key[j] & 0xff];
}

}  // namespace

// The pass attributes (TP_NUM_PASS_ATTRS = 200) of a kick from the kicker's ball B toward target T, all
// from the kicker's world model in its team frame (x toward the opponent goal). The kick is what
// plan_kick says the kick skill will do (for a shot: the aim point at the far post, full power).
//   [0, 16)    the kick: kicker x, y (m); target x, y (m); length |T - B| (m); direction (deg); |angle of the
//              kick off the kicker's body| (deg); target to the opponent goal, to our goal (m); kicker to the
//              opponent goal (m); ball confidence [0, 1]; stamina fraction [0, 1]; opponents known;
//              teammates known; target to the nearest touch line, to the nearest end line (m)
//   [16, 104)  the 11 opponents, 8 each (below), the one who can get to the ball first first
//   [104, 184) the 10 teammates, 8 each, in the same order
//   [184, 200) counts and summaries:
//              184-186 opponents inside cones of 10, 20, 30 deg around the kick line at B (up to L + 5 m);
//              187 teammates inside the 20 deg cone; 188, 189 opponents within 5, 10 m of T; 190, 191
//              teammates within 5, 10 m of T; 192 the nearest opponent to the kick segment (m); 193 the
//              kick speed (m/cycle); 194 kicks the skill needs (one more when the ball must first go round
//              the kicker's body); 195 cycles for the ball to travel |T - B| (100 if it stops short); 196
//              cycles until the ball leaves the pitch (100 if it stays on for 80 cycles); 197 the race
//              margin, first opponent's interception cycle - min(first teammate's, 195) (cycles; > 0 favours
//              success); 198 opponents who can get to the ball before it has travelled |T - B|; 199
//              teammates who can get to it before the first opponent
// A player's 8: distance to B (m); |angle| off the kick line at B (deg); distance to T (m); |angle| off the
// line at T (deg); distance to the kick segment (m); position along the line from B (m, < 0 behind);
// interception cycle: the first cycle at which it could be within kickable area of the running ball, if
// it ran at once at full speed (the brains' own reach table; 100: not while the ball is on the pitch);
// confidence of the estimate. Unknown players (confidence below wm_min_conf) get 150, 180, 150, 180, 150,
// -100, 100, 0. Ties of the interception cycle go to the nearer player.
//
// A decision's kicks share the kicker, the ball and everyone the kicker knows about: that part is worked
// out once for all n targets (n <= TP_MAX_TARGETS), the balls are run together, and what is left per
// target is the kick line's geometry, the interceptions and their order.
void Players::pass_attributes_all(int i, const Vec2 *targets, int n, float *out) const {
    const int t = team_of(i);
    const WorldModel &w = brain[i].wm;
    const Vec2 S = to_team(t, w.self_pos), B = to_team(t, w.ball.pos);
    const Vec2 goal_o(pitch.half_len, 0), goal_l(-pitch.half_len, 0);
    const float body_team = w.self_body + (now.attack_sign[t] > 0 ? 0.0f : 180.0f);

    // Everyone the kicker knows about: the opponents first, then the teammates.
    Known kn;
    for (int side = 0; side < 2; ++side) {
        const int team = side == 0 ? 1 - t : t;
        for (int k = team * TP_TEAM_SIZE; k < (team + 1) * TP_TEAM_SIZE; ++k) {
            if (k == i) continue;
            const Estimate &e = w.player[k];
            const float c = conf(e.seen);
            if (c < P.wm_min_conf) continue;
            const Vec2 r = to_team(t, e.pos) - B;
            const int j = kn.no + kn.nm;
            kn.rx[j] = r.x; kn.ry[j] = r.y; kn.dk[j] = r.len(); kn.c[j] = c;
            (side == 0 ? kn.no : kn.nm) += 1;
        }
    }
    const int no = kn.no, nm = kn.nm, nk = no + nm;
    for (int k = nk; k % kLanes != 0; ++k) kn.dk[k] = kn.c[k] = 0;
    int by_dist[TP_NUM_PLAYERS];
    order_by_distance(kn, 0, no, by_dist);
    order_by_distance(kn, no, nk, by_dist + no);
    // The kick skill's power factor of the ball's place relative to the body (the server's kick model).
    const float eff = P.power_max * P.kick_power_rate * kick_power_factor(P, B - S, body_team);

    KickLine ln[TP_MAX_TARGETS];
    for (int a = 0; a < n; ++a) {
        KickLine &q = ln[a];
        q.T = targets[a];
        q.kick = plan_kick(i, q.T);
        const Vec2 d = q.T - B;
        q.L = d.len();
        q.dir = q.L > 1e-3f ? angle_deg(d) : 0.0f;
        q.u = q.L > 1e-3f ? d * (1.0f / q.L) : Vec2(1, 0);
        const Vec2 da = q.kick.aim - B;
        q.La = da.len();
        q.ua = q.La > 1e-3f ? da * (1.0f / q.La) : q.u;
    }
    const ReachTable &rt = reach_table;   // made once, at Players::init
    BallLanes lanes[(TP_MAX_TARGETS + kLanes - 1) / kLanes];
    BallRun run[TP_MAX_TARGETS];
    run_balls(*this, B, ln, n, rt, lanes, run);

    const float tan_cone[3] = {0.17632698f, 0.36397022f, 0.57735026f};   // tan 10, 20, 30 deg
    for (int a = 0; a < n; ++a) {
        const KickLine &q = ln[a];
        const BallRun &rn = run[a];
        const Vec2 T = q.T, u = q.u, ua = q.ua;
        const float L = q.L;
        // The known players' geometry of this kick line.
        Geometry G;
        for (int k = 0; k < nk; ++k) {
            const float s = kn.rx[k] * u.x + kn.ry[k] * u.y, off = std::fabs(kn.rx[k] * u.y - kn.ry[k] * u.x);
            const float to_t = L - s;   // along the line, from the player's foot point on it to T
            const float dt = std::sqrt(off * off + to_t * to_t);
            G.s[k] = s; G.off[k] = off; G.to_t[k] = to_t; G.dt[k] = dt;
            G.seg[k] = s < 0 ? kn.dk[k] : (s > L ? dt : off);
        }
        for (int k = nk; k % kLanes != 0; ++k) G.s[k] = G.off[k] = G.to_t[k] = G.dt[k] = G.seg[k] = G.icpt[k] = 0;
        for (int k = 0; k < nk; k += kLanes) {
            Lanes off, s, to_t;
            std::memcpy(&off, G.off + k, sizeof off);
            std::memcpy(&s, G.s + k, sizeof s);
            std::memcpy(&to_t, G.to_t + k, sizeof to_t);
            const Lanes ang_k = atan2_deg_lanes(off, s);      // [0, 180]: the angle at B between the line and the player
            const Lanes ang_t = atan2_deg_lanes(off, to_t);   // the same at T, from the line's back toward B
            std::memcpy(G.ang_k + k, &ang_k, sizeof ang_k);
            std::memcpy(G.ang_t + k, &ang_t, sizeof ang_t);
        }
        if (q.kick.shot) {
            // A shot's ball runs along its own line (to the aim point), not toward T.
            float sa[TP_NUM_PLAYERS], ha[TP_NUM_PLAYERS];
            for (int k = 0; k < nk; ++k) {
                sa[k] = kn.rx[k] * ua.x + kn.ry[k] * ua.y;
                ha[k] = std::fabs(kn.rx[k] * ua.y - kn.ry[k] * ua.x);
            }
            intercept_cycles(rt, rn, sa, ha, nk, G.icpt);
        } else {
            intercept_cycles(rt, rn, G.s, G.off, nk, G.icpt);
        }
        int order[TP_NUM_PLAYERS];
        order_by_interception(G, by_dist, no, order);
        order_by_interception(G, by_dist + no, nm, order + no);

        float *g = out + a * TP_NUM_PASS_ATTRS;
        g[0] = S.x; g[1] = S.y; g[2] = T.x; g[3] = T.y; g[4] = L;
        g[5] = q.dir;
        g[6] = std::fabs(norm_deg(q.dir - body_team));
        g[7] = dist(T, goal_o); g[8] = dist(T, goal_l); g[9] = dist(S, goal_o);
        g[10] = conf(w.ball.seen);
        g[11] = brain[i].body.stamina / P.stamina_max;
        g[12] = float(no); g[13] = float(nm);
        g[14] = pitch.half_wid - std::fabs(T.y); g[15] = pitch.half_len - std::fabs(T.x);

        // Each known player's 8 as one record, then a block is a copy of it. The records are made 4 players
        // at a time by two 4 x 4 transposes of the quantities' lanes.
        float rec[kPlayerLanes][8];
        const float *quantity[8] = {kn.dk, G.ang_k, G.dt, G.ang_t, G.seg, G.s, G.icpt, kn.c};
        int j = 0;
#if defined(__SSE__)
        for (; j < nk; j += 4) {
            for (int half = 0; half < 2; ++half) {
                __m128 r0 = _mm_loadu_ps(quantity[4 * half] + j), r1 = _mm_loadu_ps(quantity[4 * half + 1] + j);
                __m128 r2 = _mm_loadu_ps(quantity[4 * half + 2] + j), r3 = _mm_loadu_ps(quantity[4 * half + 3] + j);
                _MM_TRANSPOSE4_PS(r0, r1, r2, r3);
                _mm_storeu_ps(rec[j] + 4 * half, r0);
                _mm_storeu_ps(rec[j + 1] + 4 * half, r1);
                _mm_storeu_ps(rec[j + 2] + 4 * half, r2);
                _mm_storeu_ps(rec[j + 3] + 4 * half, r3);
            }
        }
#endif
        for (; j < nk; ++j)
            for (int f = 0; f < 8; ++f) rec[j][f] = quantity[f][j];
        const float sentinel[8] = {150, 180, 150, 180, 150, -100, kNever, 0};
        for (int k = 0; k < no; ++k) std::memcpy(g + 16 + 8 * k, rec[order[k]], sizeof sentinel);
        for (int k = no; k < TP_TEAM_SIZE; ++k) std::memcpy(g + 16 + 8 * k, sentinel, sizeof sentinel);
        for (int k = 0; k < nm; ++k) std::memcpy(g + 104 + 8 * k, rec[order[no + k]], sizeof sentinel);
        for (int k = nm; k < TP_TEAM_SIZE - 1; ++k) std::memcpy(g + 104 + 8 * k, sentinel, sizeof sentinel);

        // Counts over the known players, in whole numbers (the same in any order), and the opponents'
        // nearest approach to the kick segment.
        // nearest approach to the kick segment. The counts take kLanes players at a time in SIMD lanes
        // (lane by lane the same float tests), each true test subtracting -1.
        LaneInts cone_opp[3] = {}, cone_mate = {}, near_t[2][2] = {};
        const float ahead_max = L + 5.0f;
        for (int k = 0; k < nk; k += kLanes) {
            Lanes s, off, dt;
            std::memcpy(&s, G.s + k, sizeof s);
            std::memcpy(&off, G.off + k, sizeof off);
            std::memcpy(&dt, G.dt + k, sizeof dt);
            const LaneInts index = step + k, known = index < nk, opp = index < no, mate = known & ~opp;
            const LaneInts ahead = (s > 0) & (s < ahead_max);
            for (int c = 0; c < 3; ++c) cone_opp[c] -= opp & ahead & (off <= s * tan_cone[c]);
            cone_mate -= mate & ahead & (off <= s * tan_cone[1]);
            near_t[0][0] -= opp & (dt <= 5.0f);
            near_t[0][1] -= opp & (dt <= 10.0f);
            near_t[1][0] -= mate & (dt <= 5.0f);
            near_t[1][1] -= mate & (dt <= 10.0f);
        }
        float min_seg_opp = 150.0f;
        for (int k = 0; k < no; ++k) min_seg_opp = std::min(min_seg_opp, G.seg[k]);

        // The kick skill's cost: the kicks at the power factor above, and one extra kick when the line from
        // the ball runs through the kicker.
        const bool through_body = path_through_body(P, S, B, ua);
        const float kicks = (eff > 1e-6f ? std::ceil(q.kick.speed / eff - 1e-4f) : 10.0f) + (through_body ? 1.0f : 0.0f);

        const float t_opp = no > 0 ? G.icpt[order[0]] : kNever, t_mate = nm > 0 ? G.icpt[order[no]] : kNever;
        LaneInts opp_before_target = {}, mates_before_opp = {};
        for (int k = 0; k < nk; k += kLanes) {
            Lanes icpt;
            std::memcpy(&icpt, G.icpt + k, sizeof icpt);
            const LaneInts index = step + k, opp = index < no, mate = (index < nk) & ~opp;
            opp_before_target -= opp & (icpt < rn.t_target);
            mates_before_opp -= mate & (icpt < t_opp);
        }

        float *c = g + 184;
        *c++ = lane_sum(cone_opp[0]); *c++ = lane_sum(cone_opp[1]); *c++ = lane_sum(cone_opp[2]);
        *c++ = lane_sum(cone_mate);
        *c++ = lane_sum(near_t[0][0]); *c++ = lane_sum(near_t[0][1]);
        *c++ = lane_sum(near_t[1][0]); *c++ = lane_sum(near_t[1][1]);
        *c++ = min_seg_opp;
        *c++ = q.kick.speed;
        *c++ = kicks;
        *c++ = rn.t_target;
        *c++ = rn.t_out;
        *c++ = t_opp - std::min(t_mate, rn.t_target);
        *c++ = lane_sum(opp_before_target);
        *c++ = lane_sum(mates_before_opp);
    }
}

bool Players::set_pass_model(int t, const tp_pass_model_node *nodes, int n, char *err, size_t err_len) {
    auto fail = [&](auto... a) { fmt(err, err_len, a...); return false; };
    if (t < 0 || t > 1) return fail("team %d outside 0..1", t);
    if (n < 0) return fail("n_nodes %d is negative", n);
    if (n > 0 && !nodes) return fail("nodes is null");
    for (int k = 0; k < n; ++k) {
        const tp_pass_model_node &q = nodes[k];
        if (q.left < 0) {
            if (q.left != -1 || q.right != -1)
                return fail("node %d: a leaf must have left = right = -1 (got %d, %d)", k, q.left, q.right);
            if (!finite(q.p_success) || q.p_success < 0 || q.p_success > 1)
                return fail("node %d: p_success %g outside [0, 1]", k, double(q.p_success));
        } else {
            if (q.feature < 0 || q.feature >= TP_NUM_PASS_ATTRS)
                return fail("node %d: feature %d outside 0..%d", k, q.feature, TP_NUM_PASS_ATTRS - 1);
            if (q.left <= k || q.left >= n || q.right <= k || q.right >= n)
                return fail("node %d: children %d, %d must lie in %d..%d", k, q.left, q.right, k + 1, n - 1);
            if (!finite(q.threshold)) return fail("node %d: threshold is not finite", k);
        }
    }
    team[t].pass_model.assign(nodes, nodes + n);
    return true;
}

float Players::pass_model_eval(int t, const float *attrs) const {
    const std::vector<tp_pass_model_node> &nodes = team[t].pass_model;
    int k = 0;
    // Children always come after their parent (checked on upload), so this ends within n steps.
    while (nodes[k].left >= 0) k = attrs[nodes[k].feature] <= nodes[k].threshold ? nodes[k].left : nodes[k].right;
    return nodes[k].p_success;
}

}  // namespace tp
