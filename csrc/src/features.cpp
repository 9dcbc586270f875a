// features.cpp -- action-dependent features of a kick: the heuristic obstruction index (e = heur), the
// ~200 pass attributes the learned pass model reads (e = dt), and the evaluation of that tree.
//
// All of it is computed from the kicker's own world model, in its team frame.
#include <algorithm>

#include "match.hpp"

namespace tp {

namespace {
constexpr float kMinConf = 0.2f;   // estimates below this confidence are treated as unknown
}

// CMUnited's obstruction-free index of the kick line from `from` to `to`: it starts at 1, and every
// opponent within heur_base_width + heur_width_slope * s of the line (s = its distance along the line
// from the kicker, over the first heur_max_length m) multiplies it by (its distance to the line) /
// (that width), a factor that grows as the opponent is farther from the line and shrinks as it is
// farther along it. 1 = clear, near 0 = blocked.
float Match::heur_index(int i, Vec2 from, Vec2 to) const {
    const int t = team_of(i), o = 1 - t;
    const WorldModel &w = brain[i].wm;
    Vec2 d = to - from;
    float l = d.len();
    if (l < 1e-3f) return 1.0f;
    Vec2 u = d * (1.0f / l);
    float lmax = std::min(l, P.heur_max_length);
    float index = 1.0f;
    for (int k = 0; k < TP_TEAM_SIZE; ++k) {
        const Estimate &e = w.player[o * TP_TEAM_SIZE + k];
        if (conf(e.seen) < kMinConf) continue;
        Vec2 r = to_team(t, e.pos) - from;
        float s = r.dot(u);
        if (s < 0 || s > lmax) continue;
        float off = std::fabs(r.cross(u));
        float width = P.heur_base_width + P.heur_width_slope * s;
        if (off < width) index *= off / width;
    }
    return index;
}

// The pass attributes (TP_NUM_PASS_ATTRS = 200) of a kick from the kicker's ball toward target T:
//   [0, 16)    the kick: kicker x, y; target x, y; length; direction; |angle to the body|; target to
//              the opponent goal, to our goal; kicker to the opponent goal; ball confidence; stamina
//              fraction; opponents known; teammates known; target to the touch line; to the end line
//   [16, 104)  the 11 opponents, nearest the kicker first, 8 each (below)
//   [104, 184) the 10 teammates, nearest the kicker first, 8 each
//   [184, 200) counts and extremes: opponents / teammates inside cones of 10, 20, 30 deg around the
//              line (within its length + 5 m); opponents / teammates within 5 and 10 m of the target;
//              the nearest opponent to the line segment; the best opponent and teammate interception
//              margins; the nearest opponent and teammate to the target; the nearest opponent to the kicker
// A player's 8: distance to the kicker; |angle| off the line at the kicker (deg); distance to the target;
// |angle| off the line at the target (deg); distance to the segment; position along the line (m);
// interception margin = its time to the line - the ball's time to the same point (cycles; negative: it
// gets there first); confidence. Unknown players get the sentinels 150, 180, 150, 180, 150, -100, 100, 0.
void Match::pass_attributes(int i, Vec2 T, float *out) const {
    const int t = team_of(i);
    const WorldModel &w = brain[i].wm;
    const Vec2 S = to_team(t, w.self_pos), B = to_team(t, w.ball.pos);
    const Vec2 goal_o(half_len, 0), goal_l(-half_len, 0);
    Vec2 d = T - B;
    float L = d.len();
    Vec2 u = L > 1e-3f ? d * (1.0f / L) : Vec2(1, 0);
    float body_team = w.self_body + (st.attack_sign[t] > 0 ? 0.0f : 180.0f);
    const float v0 = kick_speed_for(L);
    const float decay = P.ball_decay;
    const float top_speed = std::max(0.1f, reach[kMaxPredict] - reach[kMaxPredict - 1]);

    auto ball_time = [&](float s) {  // cycles for the kicked ball to travel s metres
        if (s <= 0) return 0.0f;
        if (decay >= 1.0f) return s / std::max(1e-3f, v0);
        float x = 1.0f - s * (1.0f - decay) / std::max(1e-3f, v0);
        if (x <= 1e-4f) return 200.0f;
        return std::min(200.0f, std::log(x) / std::log(decay));
    };

    struct Other { float key; Vec2 p; float c; };
    Other opps[TP_NUM_PLAYERS], mates[TP_NUM_PLAYERS];
    int no = 0, nm = 0;
    for (int k = 0; k < TP_NUM_PLAYERS; ++k) {
        if (k == i) continue;
        const Estimate &e = w.player[k];
        float c = conf(e.seen);
        if (c < kMinConf) continue;
        Vec2 p = to_team(t, e.pos);
        Other oth{dist2(p, S), p, c};
        if (team_of(k) == t) mates[nm++] = oth; else opps[no++] = oth;
    }
    auto by_key = [](const Other &a, const Other &b) { return a.key < b.key; };
    std::sort(opps, opps + no, by_key);
    std::sort(mates, mates + nm, by_key);

    float *g = out;
    g[0] = S.x; g[1] = S.y; g[2] = T.x; g[3] = T.y; g[4] = L;
    g[5] = angle_deg(u);
    g[6] = std::fabs(norm_deg(angle_deg(u) - body_team));
    g[7] = dist(T, goal_o); g[8] = dist(T, goal_l); g[9] = dist(S, goal_o);
    g[10] = conf(w.ball.seen);
    g[11] = st.player_stamina[i] / P.stamina_max;
    g[12] = float(no); g[13] = float(nm);
    g[14] = half_wid - std::fabs(T.y); g[15] = half_len - std::fabs(T.x);

    float cone[2][3] = {{0, 0, 0}, {0, 0, 0}}, near_t[2][2] = {{0, 0}, {0, 0}};
    float min_seg_opp = 150.0f, best_margin[2] = {100.0f, 100.0f}, nearest_t[2] = {150.0f, 150.0f};
    float nearest_kicker_opp = 150.0f;
    const float tan_cone[3] = {std::tan(10 * kDeg), std::tan(20 * kDeg), std::tan(30 * kDeg)};

    auto block = [&](float *b, const Other *o, int side) {
        if (!o) {
            const float sentinel[8] = {150, 180, 150, 180, 150, -100, 100, 0};
            std::memcpy(b, sentinel, sizeof sentinel);
            return;
        }
        Vec2 r = o->p - B;
        float dk = r.len(), s = r.dot(u), off = std::fabs(r.cross(u));
        Vec2 rt = o->p - T;
        float dt = rt.len();
        float ang_k = dk > 1e-3f ? std::fabs(norm_deg(angle_deg(r) - angle_deg(u))) : 0.0f;
        float ang_t = dt > 1e-3f ? std::fabs(norm_deg(angle_deg(rt) - angle_deg(-u))) : 0.0f;
        float seg = s < 0 ? dk : (s > L ? dt : off);
        float proj = clampf(s, 0.0f, L);
        float margin = std::max(0.0f, off - kickable_area) / top_speed - ball_time(proj);
        b[0] = dk; b[1] = ang_k; b[2] = dt; b[3] = ang_t; b[4] = seg; b[5] = s; b[6] = margin; b[7] = o->c;
        if (s > 0 && s < L + 5.0f)
            for (int c = 0; c < 3; ++c)
                if (off <= s * tan_cone[c]) cone[side][c] += 1;
        if (dt <= 5.0f) near_t[side][0] += 1;
        if (dt <= 10.0f) near_t[side][1] += 1;
        if (side == 0) { min_seg_opp = std::min(min_seg_opp, seg); nearest_kicker_opp = std::min(nearest_kicker_opp, dk); }
        if (s >= 0 && s <= L) best_margin[side] = std::min(best_margin[side], margin);
        nearest_t[side] = std::min(nearest_t[side], dt);
    };
    for (int k = 0; k < TP_TEAM_SIZE; ++k) block(out + 16 + 8 * k, k < no ? &opps[k] : nullptr, 0);
    for (int k = 0; k < TP_TEAM_SIZE - 1; ++k) block(out + 104 + 8 * k, k < nm ? &mates[k] : nullptr, 1);
    float *c = out + 184;
    for (int s = 0; s < 2; ++s)
        for (int k = 0; k < 3; ++k) *c++ = cone[s][k];
    for (int s = 0; s < 2; ++s)
        for (int k = 0; k < 2; ++k) *c++ = near_t[s][k];
    *c++ = min_seg_opp;
    *c++ = best_margin[0];
    *c++ = best_margin[1];
    *c++ = nearest_t[0];
    *c++ = nearest_t[1];
    *c++ = nearest_kicker_opp;
}

float Match::pass_model_eval(int t, const float *attrs) const {
    const std::vector<tp_pass_model_node> &nodes = team[t].pass_model;
    int k = 0;
    // Children always come after their parent (checked on upload), so this ends within n steps.
    while (nodes[k].left >= 0) k = attrs[nodes[k].feature] <= nodes[k].threshold ? nodes[k].left : nodes[k].right;
    return nodes[k].p_success;
}

bool Match::set_pass_model(int t, const tp_pass_model_node *nodes, int n) {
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

bool Match::pass_attrs(int k, float *out, int capacity) {
    if (n_pending <= 0 || k < 0 || k >= n_pending)
        return fail("decision %d is not pending (%d pending)", k, n_pending);
    const tp_decision &d = decisions[k];
    if (!out) return fail("out is null");
    if (capacity < d.n_targets * TP_NUM_PASS_ATTRS)
        return fail("capacity %d is less than n_targets * TP_NUM_PASS_ATTRS = %d", capacity,
                    d.n_targets * TP_NUM_PASS_ATTRS);
    const tp_team_def &td = team[d.team].def;
    for (int a = 0; a < d.n_targets; ++a)
        pass_attributes(d.player, Vec2(td.targets[a][0], td.targets[a][1]), out + a * TP_NUM_PASS_ATTRS);
    return true;
}

}  // namespace tp
