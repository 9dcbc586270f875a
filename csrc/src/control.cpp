// control.cpp -- driving a match: command buffers, runs with decision points, the trainer, the hash.
#include <algorithm>

#include "match.hpp"

namespace tp {

namespace {
const char *kind_name(int k) {
    switch (k) {
#define TP_X_(name, value, text) case value: return text;
        TP_TEAM_KIND_LIST(TP_X_)
#undef TP_X_
    }
    return "?";
}
bool in_range(float v, float lo, float hi) { return v >= lo && v <= hi; }
}  // namespace

bool Match::step(const tp_command *cmds, int n_cycles) {
    if (n_cycles < 0) return fail("n_cycles %d is negative", n_cycles);
    if (n_pending > 0 || n_resume > 0)
        return fail("%d decisions are pending: answer them with tp_match_decide and continue with tp_match_run",
                    n_pending > 0 ? n_pending : n_resume);
    bool any_commands = false;
    for (int t = 0; t < 2; ++t) {
        if (team[t].def.kind == TP_TEAM_EXTERNAL)
            return fail("team %d is of kind external: its decisions need tp_match_run", t);
        any_commands |= team[t].def.kind == TP_TEAM_COMMANDS;
    }
    if (st.game_over) return fail("the game is over (cycle %d)", st.cycle);
    if (n_cycles == 0) return true;
    if (!cmds && any_commands) return fail("commands is null but a team is of kind commands");
    if (cmds) {
        const bool move_ok = st.play_mode == TP_MODE_BEFORE_KICK_OFF || st.play_mode == TP_MODE_GOAL;
        const float xl = half_len + P.pitch_margin, yl = half_wid + P.pitch_margin;
        for (int c = 0; c < n_cycles; ++c) {
            for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
                const tp_command &q = cmds[size_t(c) * TP_NUM_PLAYERS + i];
                const int t = team_of(i);
                if (q.kind < TP_CMD_NONE || q.kind > TP_CMD_MOVE)
                    return fail("cycle %d, player %d: command kind %d is not a tp_command_kind (0..5)", c, i, q.kind);
                if (!finite(q.a) || !finite(q.b) || !finite(q.neck))
                    return fail("cycle %d, player %d: an argument is not a finite number", c, i);
                if (team[t].def.kind != TP_TEAM_COMMANDS || !st.player_active[i]) {
                    if (q.kind != TP_CMD_NONE || q.neck != 0)
                        return fail("cycle %d, player %d: the player is %s, so its command must be TP_CMD_NONE with "
                                    "neck 0", c, i, !st.player_active[i] ? "not on the pitch" : kind_name(team[t].def.kind));
                    continue;
                }
                switch (q.kind) {
                case TP_CMD_DASH:
                    if (!in_range(q.a, P.power_min, P.power_max))
                        return fail("cycle %d, player %d: dash power %g outside [%g, %g]", c, i, double(q.a),
                                    double(P.power_min), double(P.power_max));
                    break;
                case TP_CMD_TURN:
                    if (!in_range(q.a, P.moment_min, P.moment_max))
                        return fail("cycle %d, player %d: turn moment %g outside [%g, %g] deg", c, i, double(q.a),
                                    double(P.moment_min), double(P.moment_max));
                    break;
                case TP_CMD_KICK:
                    if (!in_range(q.a, 0, P.power_max))
                        return fail("cycle %d, player %d: kick power %g outside [0, %g]", c, i, double(q.a),
                                    double(P.power_max));
                    if (!in_range(q.b, -180, 180))
                        return fail("cycle %d, player %d: kick direction %g outside [-180, 180] deg", c, i, double(q.b));
                    break;
                case TP_CMD_CATCH:
                    if (i != team[t].goalie_player)
                        return fail("cycle %d, player %d: only the goalie (player %d) may catch", c, i,
                                    team[t].goalie_player);
                    if (!in_range(q.b, -180, 180))
                        return fail("cycle %d, player %d: catch direction %g outside [-180, 180] deg", c, i, double(q.b));
                    break;
                case TP_CMD_MOVE:
                    if (!move_ok)
                        return fail("cycle %d, player %d: move is allowed only before kick-off or after a goal "
                                    "(play mode is %s)", c, i, tp_mode_name(st.play_mode));
                    if (std::fabs(q.a) > xl || std::fabs(q.b) > yl)
                        return fail("cycle %d, player %d: move target (%g, %g) is off the pitch (|x| <= %g, |y| <= %g m)",
                                    c, i, double(q.a), double(q.b), double(xl), double(yl));
                    break;
                default:
                    break;
                }
                if (q.neck != 0 && !in_range(q.neck, P.neck_moment_min, P.neck_moment_max))
                    return fail("cycle %d, player %d: neck moment %g outside [%g, %g] deg", c, i, double(q.neck),
                                double(P.neck_moment_min), double(P.neck_moment_max));
            }
        }
    }
    for (int c = 0; c < n_cycles && !st.game_over; ++c) {
        if (cmds) {
            for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
                if (team[team_of(i)].def.kind != TP_TEAM_COMMANDS) continue;
                cmd[i] = cmds[size_t(c) * TP_NUM_PLAYERS + i];
                // A move whose moment has passed (the mode changed during the buffer) is ignored.
                if (cmd[i].kind == TP_CMD_MOVE && st.play_mode != TP_MODE_BEFORE_KICK_OFF &&
                    st.play_mode != TP_MODE_GOAL)
                    cmd[i].kind = TP_CMD_NONE;
            }
        }
        think();
        cycle();
    }
    return true;
}

bool Match::run(int max_cycles, tp_run_info *info) {
    if (!info) return fail("info is null");
    if (max_cycles < 0) return fail("max_cycles %d is negative", max_cycles);
    for (int t = 0; t < 2; ++t)
        if (team[t].def.kind == TP_TEAM_COMMANDS)
            return fail("team %d is of kind commands: drive it with tp_match_step", t);
    if (n_pending > 0)
        return fail("%d decisions are pending: answer them with tp_match_decide first", n_pending);
    std::memset(info, 0, sizeof *info);
    int ran = 0;
    info->reason = TP_RUN_CYCLES;
    while (!st.game_over && ran < max_cycles) {
        if (!think()) {
            info->reason = TP_RUN_DECISION;
            break;
        }
        cycle();
        ++ran;
    }
    if (st.game_over && info->reason != TP_RUN_DECISION) info->reason = TP_RUN_GAME_OVER;
    info->cycles_run = ran;
    info->n_decisions = n_pending;
    info->n_outcomes = int32_t(outcomes.size() - outcomes_head);
    return true;
}

bool Match::decide(int n, const int32_t *actions, const int32_t *features) {
    if (n != n_pending) return fail("%d decisions are pending, but %d answers were given", n_pending, n);
    if (n == 0) return true;
    if (!actions) return fail("actions is null");
    for (int k = 0; k < n; ++k) {
        const tp_decision &d = decisions[k];
        if (actions[k] < 0 || actions[k] >= d.n_targets)
            return fail("decision %d (player %d): action %d outside 0..%d", k, d.player, actions[k], d.n_targets - 1);
    }
    for (int k = 0; k < n; ++k) {
        Brain &b = brain[decisions[k].player];
        b.answer = actions[k];
        b.answer_feature = features ? features[k] : 0;
        resume_players[k] = decisions[k].player;
    }
    n_resume = n;
    n_pending = 0;
    return true;
}

bool Match::trainer_ball(float x, float y, float vx, float vy) {
    if (!finite(x) || !finite(y) || !finite(vx) || !finite(vy)) return fail("ball position and velocity must be finite");
    float xl = half_len + P.pitch_margin, yl = half_wid + P.pitch_margin;
    if (std::fabs(x) > xl || std::fabs(y) > yl)
        return fail("ball position (%g, %g) is off the pitch (|x| <= %g, |y| <= %g m)", double(x), double(y),
                    double(xl), double(yl));
    if (vx * vx + vy * vy > 100.0f * 100.0f) return fail("ball speed %g exceeds 100 m/cycle", double(std::sqrt(vx * vx + vy * vy)));
    place_ball(Vec2(x, y), Vec2(vx, vy));
    ball_holder = -1;
    refresh_after_trainer(true);
    return true;
}

// After the trainer moved something, players with perfect vision see it at once; the others' estimate
// of the ball is void until their next sight (it jumped).
void Match::refresh_after_trainer(bool ball_moved) {
    for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
        if (!st.player_active[i] || !perceives(team_of(i))) continue;
        if (team[team_of(i)].def.perfect_vision) perfect_sight(i);
        else if (ball_moved) brain[i].wm.ball.seen = -1;
    }
}

bool Match::trainer_player(int i, float x, float y, float vx, float vy, float body) {
    if (i < 0 || i >= TP_NUM_PLAYERS) return fail("player index %d out of range 0..%d", i, TP_NUM_PLAYERS - 1);
    if (!st.player_active[i]) return fail("player %d is not on the pitch", i);
    if (!finite(x) || !finite(y) || !finite(vx) || !finite(vy) || !finite(body))
        return fail("player %d: position, velocity and body must be finite", i);
    float xl = half_len + P.pitch_margin, yl = half_wid + P.pitch_margin;
    if (std::fabs(x) > xl || std::fabs(y) > yl)
        return fail("player %d: position (%g, %g) is off the pitch (|x| <= %g, |y| <= %g m)", i, double(x), double(y),
                    double(xl), double(yl));
    if (vx * vx + vy * vy > 100.0f * 100.0f) return fail("player %d: speed exceeds 100 m/cycle", i);
    place_player(i, Vec2(x, y), body);
    body_player[i]->SetLinearVelocity(b2Vec2(vx * kBox2dScale, vy * kBox2dScale));
    st.player_vel[i][0] = vx;
    st.player_vel[i][1] = vy;
    brain[i].wm.self_pos = Vec2(x, y);
    brain[i].wm.self_vel = Vec2(vx, vy);
    brain[i].wm.self_body = st.player_body[i];
    brain[i].wm.self_neck = 0;
    brain[i].wm.player[i].pos = Vec2(x, y);
    refresh_after_trainer(false);
    return true;
}

bool Match::trainer_mode(int mode, int t) {
    if (mode < 0 || mode >= TP_MODE_COUNT) return fail("play mode %d is not a tp_mode (0..%d)", mode, TP_MODE_COUNT - 1);
    if (mode == TP_MODE_TIME_OVER) return fail("the trainer cannot end the game");
    bool needs_team = is_restart(mode) || mode == TP_MODE_GOAL;
    if (needs_team && (t < 0 || t > 1)) return fail("play mode %s needs a team 0 or 1, got %d", tp_mode_name(mode), t);
    if (!needs_team && t != -1) return fail("play mode %s takes team -1, got %d", tp_mode_name(mode), t);
    if (st.game_over) return fail("the game is over");
    if (mode == TP_MODE_KICK_OFF) { kick_off(t); return true; }
    set_mode(mode, t);
    clear_opponents();
    return true;
}

uint64_t Match::hash() const {
    Fnv h;
    h.add(&st, sizeof st);
    for (const Rng *r : {&rng_motion, &rng_percept, &rng_team[0], &rng_team[1]}) h.add(r->s);
    h.add(prev_ball);
    h.add(ball_holder);
    h.add(catch_ban);
    for (const Brain &b : brain) {
        h.add(b.wm.ball.pos);
        h.add(b.wm.ball.seen);
        h.add(b.kicking);
    }
    return h.h;
}

}  // namespace tp
