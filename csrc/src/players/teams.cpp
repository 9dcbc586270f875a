// teams.cpp -- the scripted teams' policies: what a player of each kind does with the ball, one function
// per kind, in one table. A new scripted team is a line in tp_team_kind (tpot.h), a function here and
// its row in kPolicies; everything else (formation, skills, interception, the goalie, the Python side)
// is shared. docs/core.md "Extending" works one through (tests/test_extending.py applies it).
//
// Each function chooses, from the kicker's own world model in its team frame, a kick target and speed
// (think_player then carries the kick out; a kick at the opponent goal becomes a shot, plan_kick).
#include <algorithm>

#include "players.hpp"

namespace tp {

namespace {

// m from the goal line: where a switching forward dribbles to, inside the distance from which shots score
// (the instrument's conversion by distance; CMUnited's CP_good_shot_distance 20 m).
constexpr float kSwitchingDribbleTo = 12.0f;

// The kick toward team target `action`, stopping the ball there.
KickChoice kick_to_target(const Players &p, int i, int action) {
    const int t = team_of(i);
    const tp_team_def &def = p.team[t].sheet.def;
    KickChoice k;
    k.action = action;
    k.target = Vec2(def.targets[action][0], def.targets[action][1]);
    k.speed = p.kick_speed_for(dist(k.target, p.to_team(t, p.brain[i].wm.ball.pos)));
    return k;
}

// random: a uniformly random kick target.
KickChoice random_kick(Players &p, int i) {
    const int t = team_of(i);
    return kick_to_target(p, i, p.rng_team[t].below(p.team[t].sheet.def.n_targets));
}

// forward: the target nearest the opponent goal whose kick line is clear (heur >= heur_threshold); if none
// is, the clearest.
KickChoice forward_kick(Players &p, int i) {
    const int t = team_of(i);
    const tp_team_def &def = p.team[t].sheet.def;
    const Vec2 B = p.to_team(t, p.brain[i].wm.ball.pos);
    int action = -1;
    float best_x = -1e9f, best_h = -1.0f;
    int best_any = 0;
    for (int a = 0; a < def.n_targets; ++a) {
        Vec2 q(def.targets[a][0], def.targets[a][1]);
        float h = p.heur_index(i, B, q);
        if (h >= def.heur_threshold && q.x > best_x) { best_x = q.x; action = a; }
        if (h > best_h) { best_h = h; best_any = a; }
    }
    if (action < 0) action = best_any;
    return kick_to_target(p, i, action);
}

// switching (the paper, section 5: "all of its players on the same side of the field", they "pass the
// ball up the side of the field to the forwards who then shoot on goal", and the team "periodically
// switches from one side of the field to the other"): within shoot_range of the goal, shoot; a forward
// out of range dribbles in from its side toward the goal, to where shots score (kSwitchingDribbleTo);
// anyone else passes up the side to the most advanced teammate ahead whose pass line is clear, or, with
// none, kicks the ball far up the side. Its kicks go to points of its own, not to the team's targets.
KickChoice switching_kick(Players &p, int i) {
    const int t = team_of(i), f = i % TP_TEAM_SIZE;
    const TeamRuntime &T = p.team[t];
    const tp_team_def &def = T.sheet.def;
    const tp_params &P = p.P;
    const WorldModel &w = p.brain[i].wm;
    const Vec2 S = p.to_team(t, w.self_pos), B = p.to_team(t, w.ball.pos);
    const float half_len = p.pitch.half_len, half_wid = p.pitch.half_wid;
    int interval = def.switch_interval_cycles > 0 ? def.switch_interval_cycles : P.half_cycles;
    float side = (p.now.cycle / interval) % 2 == 0 ? 1.0f : -1.0f;
    const Vec2 goal(half_len, 0);
    KickChoice k;
    if (dist(S, goal) <= def.shoot_range) {
        k.target = goal;
        k.speed = p.hard_kick_speed();
        return k;
    }
    if (T.line[f] == 3) {  // a forward out of range dribbles in from its side toward the goal
        const Vec2 to = Vec2(half_len - kSwitchingDribbleTo, side * std::min(std::fabs(S.y), 6.0f)) - B;
        const float l = to.len();
        k.target = B + (l > 1e-3f ? to * (8.0f / l) : Vec2(8.0f, 0));
        k.speed = p.kick_speed_for(4.0f);
        k.dribble = true;  // the kicker chases its own ball
        return k;
    }
    // Pass up the side: the most advanced teammate ahead whose pass is good -- its kick line clear
    // (pass_choice 0), or rated a likely success by the team's pass model (pass_choice 1: CMUnited's
    // PC_DT_Thresh, its players choosing receivers with their pass tree). With no good one, the most
    // advanced teammate ahead (pass_choice 0) or none (1: the kick far up the side).
    int cand[TP_TEAM_SIZE], n_cand = 0;
    Vec2 cand_at[TP_TEAM_SIZE];
    for (int m = 0; m < TP_TEAM_SIZE; ++m) {
        int j = t * TP_TEAM_SIZE + m;
        if (j == i || j == T.sheet.goalie_player) continue;
        const Estimate &e = w.player[j];
        if (p.conf(e.seen) < P.wm_min_conf) continue;
        Vec2 q = p.to_team(t, e.pos);
        float dq = dist(q, S);
        if (q.x < S.x + 4.0f || dq > 40.0f) continue;
        cand[n_cand] = j;
        cand_at[n_cand++] = q;
    }
    bool good[TP_TEAM_SIZE];
    const bool by_model = def.pass_choice == 1 && !T.pass_model.empty();
    if (by_model && n_cand > 0) {
        Vec2 to[TP_TEAM_SIZE];
        float attrs[TP_TEAM_SIZE][TP_NUM_PASS_ATTRS];
        for (int c = 0; c < n_cand; ++c) to[c] = cand_at[c] + Vec2(1.5f, 0);
        p.pass_attributes_all(i, to, n_cand, attrs[0]);
        for (int c = 0; c < n_cand; ++c) good[c] = p.pass_model_eval(t, attrs[c]) >= 0.5f;
    } else {
        for (int c = 0; c < n_cand; ++c) good[c] = p.heur_index(i, B, cand_at[c]) >= def.heur_threshold;
    }
    int best = -1;
    float best_x = -1e9f;
    bool best_clear = false;
    for (int c = 0; c < n_cand; ++c) {
        if (by_model && !good[c]) continue;
        if ((good[c] && !best_clear) || (good[c] == best_clear && cand_at[c].x > best_x)) {
            best = cand[c]; best_x = cand_at[c].x; best_clear = good[c];
        }
    }
    if (best >= 0) {
        k.target = p.to_team(t, w.player[best].pos) + Vec2(1.5f, 0);
        k.speed = p.pass_speed_for(dist(k.target, B));
    } else {
        k.target = Vec2(std::min(S.x + 25.0f, half_len - 10.0f), side * std::min(20.0f, half_wid - 4.0f));
        k.speed = p.kick_speed_for(dist(k.target, B));
    }
    return k;
}

// By tp_team_kind. Null: the kind chooses no kicks of its own (commands: driven by command buffers;
// idle: stands still and never gets the ball to a decision; external: the caller decides).
const TeamPolicy kPolicies[] = {
    nullptr,         // TP_TEAM_COMMANDS
    nullptr,         // TP_TEAM_IDLE
    random_kick,     // TP_TEAM_RANDOM
    switching_kick,  // TP_TEAM_SWITCHING
    forward_kick,    // TP_TEAM_FORWARD
    nullptr,         // TP_TEAM_EXTERNAL
};
static_assert(sizeof kPolicies / sizeof kPolicies[0] == TP_TEAM_KIND_COUNT, "one row per tp_team_kind");

}  // namespace

TeamPolicy team_policy(int kind) {
    return kind >= 0 && kind < TP_TEAM_KIND_COUNT ? kPolicies[kind] : nullptr;
}

}  // namespace tp
