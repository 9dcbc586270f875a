// drills.cpp -- passing drills: the training data of the pass model (the layer below TPOT-RL).
//
// A drill: the passer (team 0) stands with the ball at its feet somewhere in the region; teammates and
// opponents are placed uniformly within `radius` of it (none on the ball or on another player), facing the
// ball give or take 90 degrees; in pressure_percent of the drills one opponent instead presses the passer
// from 1.5..4.5 m. Memories start blank. Everyone holds still for warmup_cycles while perceiving: the
// passer looks around (left, ahead, right, behind; with its body where there is no neck), the others follow
// the ball with their necks (with their bodies where there is no neck), so that the passer's world model is
// partial and noisy as in a game. Then the passer kicks toward the drill's target as in a game (plan_kick:
// a kick that stops the ball at the target, or a shot at the far post), and every player plays on with the
// game's skills. The label is the paper's (section 4: "likely success (ball reaches its destination or a
// teammate gets it) or likely failure (opponent intercepts the ball)"), decided by the first of these:
// success: a teammate gets the ball (within its kickable area), the ball comes within reach_radius of the
// target (of a shot's aim point on the goal line, where goal_label says a shot is judged as a pass to it),
// the passer's team scores, or the ball goes out and the passer's team restarts; failure: an
// opponent gets it, the opponents restart (out, their goalie's catch, offside) or score. Neither: a miss --
// the passer gets it back and nobody else had it (a kick beyond its range that stopped short), or nothing
// of the above within drill_max_cycles. The end (tp_drill_end) says which; docs/pass-dt.md gives the reasons.
//
// A drill is a client of the match's trainer API (match.hpp): it places the players and the ball, sets
// the play mode, blanks memories, runs cycles, orders the passer's kick, and judges from the true state.
#include <algorithm>
#include <memory>

#include "match.hpp"

namespace tp {

void drill_def_default(tp_drill_def &d, int preset) {
    std::memset(&d, 0, sizeof d);
    params_default(d.params, preset);
    tp_team_def t;
    default_team(t, d.params);
    d.seed = 0;
    d.n_mates_min = 1; d.n_mates_max = 5;
    d.n_opps_min = 1; d.n_opps_max = 6;
    float hl = d.params.pitch_length / 2, hw = d.params.pitch_width / 2;
    d.region_min[0] = -hl + 10; d.region_min[1] = -hw + 4;
    d.region_max[0] = hl - 10; d.region_max[1] = hw - 4;
    d.radius = 25.0f;
    d.n_targets = t.n_targets;
    std::memcpy(d.targets, t.targets, sizeof t.targets);
    d.target_mode = 0;
    d.warmup_cycles = 10;
    d.reach_radius_x100 = 300;
    d.pressure_percent = 20;
    d.max_cycles = 120;
}

static bool validate_drill(const tp_drill_def &d, char *err, size_t n) {
    if (!params_validate(d.params, err, n)) return false;
    if (d.n_mates_min < 0 || d.n_mates_max > TP_TEAM_SIZE - 1 || d.n_mates_min > d.n_mates_max) {
        fmt(err, n, "teammates %d..%d must lie within 0..10 with min <= max", d.n_mates_min, d.n_mates_max); return false;
    }
    if (d.n_opps_min < 0 || d.n_opps_max > TP_TEAM_SIZE || d.n_opps_min > d.n_opps_max) {
        fmt(err, n, "opponents %d..%d must lie within 0..11 with min <= max", d.n_opps_min, d.n_opps_max); return false;
    }
    float hl = d.params.pitch_length / 2, hw = d.params.pitch_width / 2;
    for (int k = 0; k < 2; ++k) {
        float lim = k == 0 ? hl : hw;
        if (!finite(d.region_min[k]) || !finite(d.region_max[k]) || d.region_min[k] > d.region_max[k] ||
            std::fabs(d.region_min[k]) > lim || std::fabs(d.region_max[k]) > lim) {
            fmt(err, n, "region %s range [%g, %g] must be ordered and on the pitch", k == 0 ? "x" : "y",
                double(d.region_min[k]), double(d.region_max[k]));
            return false;
        }
    }
    if (!finite(d.radius) || d.radius <= 0 || d.radius > 200) { fmt(err, n, "radius %g outside (0, 200] m", double(d.radius)); return false; }
    if (d.n_targets < 1 || d.n_targets > TP_MAX_TARGETS) { fmt(err, n, "n_targets %d outside 1..%d", d.n_targets, TP_MAX_TARGETS); return false; }
    for (int a = 0; a < d.n_targets; ++a)
        if (!finite(d.targets[a][0]) || !finite(d.targets[a][1]) || std::fabs(d.targets[a][0]) > hl + 1e-3f ||
            std::fabs(d.targets[a][1]) > hw + 1e-3f) {
            fmt(err, n, "targets[%d] is not on the pitch", a); return false;
        }
    if (d.target_mode < 0 || d.target_mode > 1) { fmt(err, n, "target_mode %d outside 0..1", d.target_mode); return false; }
    if (d.warmup_cycles < 0 || d.warmup_cycles > 100) { fmt(err, n, "warmup_cycles %d outside 0..100", d.warmup_cycles); return false; }
    if (d.reach_radius_x100 < 10 || d.reach_radius_x100 > 2000) { fmt(err, n, "reach_radius_x100 %d outside 10..2000 cm", d.reach_radius_x100); return false; }
    if (d.pressure_percent < 0 || d.pressure_percent > 100) { fmt(err, n, "pressure_percent %d outside 0..100", d.pressure_percent); return false; }
    if (d.max_cycles < 10 || d.max_cycles > 10000) { fmt(err, n, "max_cycles %d outside 10..10000", d.max_cycles); return false; }
    if (d.goal_label & ~1) { fmt(err, n, "goal_label %d must be 0 (a shot) or 1 (a pass to its aim)", d.goal_label); return false; }
    return true;
}

// One drill; returns its end (tp_drill_end) and fills attrs (team frame of the passer = field frame: team 0, half 1).
static int run_drill(const tp_drill_def &d, int64_t index, float *attrs, float *heur, int *cycles_out) {
    Rng r;
    r.seed(d.seed, 0x1000 + uint64_t(index));
    const float hl = d.params.pitch_length / 2, hw = d.params.pitch_width / 2;
    // Who takes part: the passer is formation position 1..10 of team 0; mates and opponents random.
    int n_mates = d.n_mates_min + r.below(d.n_mates_max - d.n_mates_min + 1);
    int n_opps = d.n_opps_min + r.below(d.n_opps_max - d.n_opps_min + 1);
    int order0[TP_TEAM_SIZE - 1], order1[TP_TEAM_SIZE];
    for (int k = 0; k < TP_TEAM_SIZE - 1; ++k) order0[k] = k + 1;
    for (int k = 0; k < TP_TEAM_SIZE; ++k) order1[k] = k;
    for (int k = TP_TEAM_SIZE - 2; k > 0; --k) std::swap(order0[k], order0[r.below(k + 1)]);
    for (int k = TP_TEAM_SIZE - 1; k > 0; --k) std::swap(order1[k], order1[r.below(k + 1)]);
    const int passer_f = order0[0];
    int mask0 = 1 << passer_f, mask1 = 0;
    for (int k = 0; k < n_mates; ++k) mask0 |= 1 << order0[1 + k];
    for (int k = 0; k < n_opps; ++k) mask1 |= 1 << order1[k];

    tp_match_def md;
    std::memset(&md, 0, sizeof md);
    md.params = d.params;
    md.params.drop_ball_cycles = 0;
    for (int t = 0; t < 2; ++t) {
        default_team(md.team[t], md.params);
        md.team[t].kind = TP_TEAM_RANDOM;
        md.team[t].n_targets = d.n_targets;
        std::memcpy(md.team[t].targets, d.targets, sizeof d.targets);
    }
    md.team[0].goalie = -1;
    md.team[0].active = mask0;
    md.team[1].goalie = 0;  // an opponent goalie takes part when position 0 was drawn
    // A team def's active mask 0 means "all 11": a drill without opponents builds one and removes it.
    md.team[1].active = mask1 != 0 ? mask1 : 1 << 1;
    md.seed = r.next();
    auto match = std::make_unique<Match>();
    Match &m = *match;
    char err[TP_ERROR_LEN];
    if (!m.init(md, err, sizeof err)) return -1;
    if (mask1 == 0) m.trainer_remove(TP_TEAM_SIZE + 1);
    m.trainer_mode(TP_MODE_PLAY_ON, -1);
    const tp_state &st = m.state();
    const tp_params &P = d.params;
    const float kickable_area = m.server.pitch.kickable_area;
    auto ppos = [&](int i) { return Vec2(st.player_pos[i][0], st.player_pos[i][1]); };

    // The layout: the passer with the ball at its feet, the others around it (not on the ball, not on top
    // of one another), facing the ball give or take 90 degrees as players who follow the play do.
    const int passer = passer_f;
    const Vec2 ps(r.uniform(d.region_min[0], d.region_max[0]), r.uniform(d.region_min[1], d.region_max[1]));
    const float pbody = r.uniform(-180, 180);
    m.trainer_player(passer, ps.x, ps.y, 0, 0, pbody);
    const Vec2 bp = ps + polar(P.player_size + P.ball_size + 0.4f * P.kickable_margin, pbody + r.uniform(-60, 60));
    m.trainer_ball(bp.x, bp.y, 0, 0);
    Vec2 placed[TP_NUM_PLAYERS];
    int n_placed = 0;
    placed[n_placed++] = ps;
    const float clear_ball = P.player_size + P.ball_size + 0.5f, clear_player = 2.0f * P.player_size + 0.2f;
    // Possession in a game often starts under pressure: sometimes one opponent stands right at the passer.
    const bool pressed = r.below(100) < d.pressure_percent;
    bool presser_placed = false;
    const int goalie1 = m.server.team[1].goalie_player;
    for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
        if (i == passer || !st.player_active[i]) continue;
        Vec2 p;
        if (i == goalie1) {
            p = Vec2(hl - 1.5f, clampf(ps.y * 0.1f, -3, 3));
        } else if (pressed && !presser_placed && team_of(i) == 1) {
            presser_placed = true;
            for (int attempt = 0; attempt < 8; ++attempt) {
                p = ps + polar(r.uniform(1.5f, 4.5f), r.uniform(-180, 180));
                p = Vec2(clampf(p.x, -hl + 1, hl - 1), clampf(p.y, -hw + 1, hw - 1));
                if (dist(p, bp) >= clear_ball) break;
            }
        } else {
            for (int attempt = 0; attempt < 8; ++attempt) {  // the last draw stands if all are crowded
                float rad = std::max(2.0f, d.radius * std::sqrt(r.uniform())), ang = r.uniform(-180, 180);
                p = ps + polar(rad, ang);
                p = Vec2(clampf(p.x, -hl + 1, hl - 1), clampf(p.y, -hw + 1, hw - 1));
                bool ok = dist(p, bp) >= clear_ball;
                for (int k = 0; k < n_placed && ok; ++k) ok = dist(p, placed[k]) >= clear_player;
                if (ok) break;
            }
        }
        placed[n_placed++] = p;
        m.trainer_player(i, p.x, p.y, 0, 0, norm_deg(angle_deg(bp - p) + r.uniform(-90, 90)));
    }
    // Memories start blank (the match's first look was at the kick-off positions): what anyone knows
    // comes from the warm-up's sights.
    for (int i = 0; i < TP_NUM_PLAYERS; ++i) m.trainer_forget(i);
    // Warm-up: everyone holds still and looks. The passer looks around, one direction per sight: left,
    // ahead and right with its neck, then behind (a half turn of the body), then turns back to face the
    // ball as before and keeps sweeping its neck; the last cycle turns back if it is not facing forward
    // yet. The others turn their necks toward the ball, as players who have been following it would.
    // Without a neck the body does all of it (below).
    tp_world_model wm;
    m.world_model_copy(passer, &wm);
    const int first_sight = wm.sights;
    const float passer_body = st.player_body[passer];
    const bool neckless = P.neck_max - P.neck_min < 1.0f;
    bool turned = false;
    tp_command cmd[TP_NUM_PLAYERS];
    for (int c = 0; c < d.warmup_cycles; ++c) {
        std::memset(cmd, 0, sizeof cmd);
        for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
            if (!st.player_active[i] || i == passer) continue;
            float face = norm_deg(angle_deg(bp - ppos(i)) - st.player_body[i]);
            float want = clampf(face, P.neck_min, P.neck_max);
            cmd[i].neck = clampf(want - st.player_neck[i], P.neck_moment_min, P.neck_moment_max);
            // Without a neck (rcss-1998) a player that has been following the ball faces it with its body.
            if (neckless && std::fabs(face) > 1.0f) {
                cmd[i].kind = TP_CMD_TURN;
                cmd[i].a = face;
            }
        }
        m.world_model_copy(passer, &wm);
        const int seen = wm.sights - first_sight;
        const bool last = c == d.warmup_cycles - 1;
        float neck = float(seen % 3 - 1) * P.neck_max;
        tp_command &pc = cmd[passer];
        if (neckless) {
            // No neck (rcss-1998): the body turns to look right, ahead, left and behind, then back.
            float look = last ? 0.0f : (seen < 3 ? float(seen - 1) * 90.0f : (seen == 3 ? 180.0f : 0.0f));
            float turn = norm_deg(passer_body + look - st.player_body[passer]);
            if (std::fabs(turn) > 1.0f) {
                pc.kind = TP_CMD_TURN;
                pc.a = turn;
            }
        } else if ((seen == 3 && !turned && !last) || (turned && (seen >= 4 || last))) {
            pc.kind = TP_CMD_TURN;   // at rest a turn is exact: moment = angle
            pc.a = turned ? -180.0f : 180.0f;
            turned = !turned;
            neck = 0;
        }
        pc.neck = clampf(neck - st.player_neck[passer], P.neck_moment_min, P.neck_moment_max);
        m.trainer_cycle(cmd);
    }
    // The target: a kick target, or (target_mode 1, half the time) a teammate.
    Vec2 target;
    int mates[TP_TEAM_SIZE], nm = 0;
    for (int k = 0; k < TP_TEAM_SIZE; ++k)
        if (k != passer && st.player_active[k]) mates[nm++] = k;
    if (d.target_mode == 1 && nm > 0 && r.uniform() < 0.5f) target = ppos(mates[r.below(nm)]);
    else {
        int a = r.below(d.n_targets);
        target = Vec2(d.targets[a][0], d.targets[a][1]);
    }
    // What the passer's features say of this kick (its own world model; team frame = field frame here).
    m.world_model_copy(passer, &wm);
    const Vec2 ball_wm(wm.ball_pos[0], wm.ball_pos[1]);
    m.players.pass_attributes(passer, target, attrs);
    if (heur) *heur = m.players.heur_index(passer, ball_wm, target);
    // The kick, as a game's kick toward this target (a shot when it is the opponent goal).
    const KickPlan kick = m.trainer_kick(passer, target);

    const float reach2 = (d.reach_radius_x100 / 100.0f) * (d.reach_radius_x100 / 100.0f);
    const float ka2 = kickable_area * kickable_area;
    int end = TP_DRILL_END_NOBODY, c = 0;
    bool left_passer = false;   // the ball has been out of the passer's kickable area since the kick
    tp_run_info info;
    for (c = 1; c <= d.max_cycles; ++c) {
        m.run(1, &info);
        // A kick by anyone else reached the ball (in the first cycle, a player who had it within reach at the
        // kick, as the passer did): that player got it, whatever the ball did next.
        int kicker = -1;
        for (int i = 0; i < TP_NUM_PLAYERS && kicker < 0; ++i)
            if (i != passer && st.player_active[i] && st.player_kicked[i]) kicker = i;
        if (kicker >= 0) { end = team_of(kicker) == 0 ? TP_DRILL_END_TEAMMATE : TP_DRILL_END_OPPONENT; break; }
        if (st.play_mode == TP_MODE_GOAL) {
            end = st.mode_team == 0 ? TP_DRILL_END_GOAL : TP_DRILL_END_OWN_GOAL;
            break;
        }
        // Out of bounds, a catch or offside: the team that restarts is the team that gets the ball.
        if (is_restart(st.play_mode) && st.play_mode != TP_MODE_KICK_OFF && st.mode_team >= 0) {
            end = st.mode_team == 0 ? TP_DRILL_END_RESTART_OURS : TP_DRILL_END_RESTART_THEIRS;
            break;
        }
        if (st.play_mode != TP_MODE_PLAY_ON) break;   // play stopped for another reason (a half's end)
        const Vec2 b(st.ball_pos[0], st.ball_pos[1]);
        // A point target is reached when the ball comes within reach_radius of it. A shot's destination is
        // the point of the goal line it is aimed at: as a pass (goal_label 1) the shot succeeds when the ball
        // gets there, as a shot (0) only when it scores.
        if ((!kick.shot || d.goal_label == 1) && dist2(b, kick.shot ? kick.aim : target) <= reach2) {
            end = TP_DRILL_END_TARGET;
            break;
        }
        // Who gets the ball first: a teammate, an opponent, or the passer once the ball has left it (nobody
        // else took it and it did not reach the target).
        const bool passer_has = dist2(ppos(passer), b) <= ka2;
        if (!passer_has) left_passer = true;
        float best = 1e18f;
        int who = -1;
        for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
            if ((i == passer && !left_passer) || !st.player_active[i]) continue;
            float d2 = dist2(ppos(i), b);
            if (d2 <= ka2 && d2 < best) { best = d2; who = i; }
        }
        if (who == passer) { end = TP_DRILL_END_PASSER; break; }
        if (who >= 0) { end = team_of(who) == 0 ? TP_DRILL_END_TEAMMATE : TP_DRILL_END_OPPONENT; break; }
    }
    if (cycles_out) *cycles_out = std::min(c, int(d.max_cycles));
    return end;
}

// The label of each end (the header's end list).
static int drill_label(int end) {
    switch (end) {
    case TP_DRILL_END_TEAMMATE: case TP_DRILL_END_TARGET: case TP_DRILL_END_GOAL: case TP_DRILL_END_RESTART_OURS:
        return TP_DRILL_SUCCESS;
    case TP_DRILL_END_OPPONENT: case TP_DRILL_END_RESTART_THEIRS: case TP_DRILL_END_OWN_GOAL:
        return TP_DRILL_FAILURE;
    default:
        return TP_DRILL_MISS;
    }
}

bool drills_run(const tp_drill_def &d, int64_t first, int n, float *attrs, int32_t *labels, float *heur,
                int32_t *cycles, int32_t *ends, char *err, size_t en) {
    if (!validate_drill(d, err, en)) return false;
    if (n < 0) { fmt(err, en, "n %d is negative", n); return false; }
    if (first < 0) { fmt(err, en, "first %lld is negative", (long long)first); return false; }
    if (n > 0 && (!attrs || !labels)) { fmt(err, en, "attrs and labels must not be null"); return false; }
    for (int k = 0; k < n; ++k) {
        int cyc = 0;
        float h = 0;
        int end = run_drill(d, first + k, attrs + size_t(k) * TP_NUM_PASS_ATTRS, &h, &cyc);
        if (end < 0) { fmt(err, en, "drill %lld could not be set up", (long long)(first + k)); return false; }
        labels[k] = drill_label(end);
        if (heur) heur[k] = h;
        if (cycles) cycles[k] = cyc;
        if (ends) ends[k] = end;
    }
    return true;
}

}  // namespace tp
