// control.cpp -- driving a match through the C ABI: command buffers, runs with decision points, the
// trainer, the hash. Every argument is validated here, before anything changes.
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
    server.clock.start();
    if (n_cycles < 0) return fail("n_cycles %d is negative", n_cycles);
    if (players.n_pending > 0 || players.n_resume > 0)
        return fail("%d decisions are pending: answer them with tp_match_decide and continue with tp_match_run",
                    players.n_pending > 0 ? players.n_pending : players.n_resume);
    bool any_commands = false;
    for (int t = 0; t < 2; ++t) {
        if (server.team[t].def.kind == TP_TEAM_EXTERNAL)
            return fail("team %d is of kind external: its decisions need tp_match_run", t);
        any_commands |= server.team[t].def.kind == TP_TEAM_COMMANDS;
    }
    if (server.st.game_over) return fail("the game is over (cycle %d)", server.st.cycle);
    if (n_cycles == 0) return true;
    if (!cmds && any_commands) return fail("commands is null but a team is of kind commands");
    if (cmds) {
        const bool move_ok = server.st.play_mode == TP_MODE_BEFORE_KICK_OFF || server.st.play_mode == TP_MODE_GOAL;
        const Pitch &pitch = server.pitch;
        for (int c = 0; c < n_cycles; ++c) {
            for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
                const tp_command &q = cmds[size_t(c) * TP_NUM_PLAYERS + i];
                const int t = team_of(i);
                if (q.kind < TP_CMD_NONE || q.kind > TP_CMD_MOVE)
                    return fail("cycle %d, player %d: command kind %d is not a tp_command_kind (0..5)", c, i, q.kind);
                if (!finite(q.a) || !finite(q.b) || !finite(q.neck))
                    return fail("cycle %d, player %d: an argument is not a finite number", c, i);
                if (server.team[t].def.kind != TP_TEAM_COMMANDS || !server.st.player_active[i]) {
                    if (q.kind != TP_CMD_NONE || q.neck != 0)
                        return fail("cycle %d, player %d: the player is %s, so its command must be TP_CMD_NONE with "
                                    "neck 0", c, i, !server.st.player_active[i] ? "not on the pitch" : kind_name(server.team[t].def.kind));
                    continue;
                }
                switch (q.kind) {
                case TP_CMD_DASH:
                    if (!in_range(q.a, server.P.power_min, server.P.power_max))
                        return fail("cycle %d, player %d: dash power %g outside [%g, %g]", c, i, double(q.a),
                                    double(server.P.power_min), double(server.P.power_max));
                    break;
                case TP_CMD_TURN:
                    if (!in_range(q.a, server.P.moment_min, server.P.moment_max))
                        return fail("cycle %d, player %d: turn moment %g outside [%g, %g] deg", c, i, double(q.a),
                                    double(server.P.moment_min), double(server.P.moment_max));
                    break;
                case TP_CMD_KICK:
                    if (!in_range(q.a, 0, server.P.power_max))
                        return fail("cycle %d, player %d: kick power %g outside [0, %g]", c, i, double(q.a),
                                    double(server.P.power_max));
                    if (!in_range(q.b, -180, 180))
                        return fail("cycle %d, player %d: kick direction %g outside [-180, 180] deg", c, i, double(q.b));
                    break;
                case TP_CMD_CATCH:
                    if (i != server.team[t].goalie_player)
                        return fail("cycle %d, player %d: only the goalie (player %d) may catch", c, i,
                                    server.team[t].goalie_player);
                    if (!in_range(q.b, -180, 180))
                        return fail("cycle %d, player %d: catch direction %g outside [-180, 180] deg", c, i, double(q.b));
                    break;
                case TP_CMD_MOVE:
                    if (!move_ok)
                        return fail("cycle %d, player %d: move is allowed only before kick-off or after a goal "
                                    "(play mode is %s)", c, i, tp_mode_name(server.st.play_mode));
                    if (!pitch.in_area(q.a, q.b))
                        return fail("cycle %d, player %d: move target (%g, %g) is off the pitch (|x| <= %g, |y| <= %g m)",
                                    c, i, double(q.a), double(q.b), double(pitch.area_x), double(pitch.area_y));
                    break;
                default:
                    break;
                }
                if (q.neck != 0 && !in_range(q.neck, server.P.neck_moment_min, server.P.neck_moment_max))
                    return fail("cycle %d, player %d: neck moment %g outside [%g, %g] deg", c, i, double(q.neck),
                                double(server.P.neck_moment_min), double(server.P.neck_moment_max));
            }
        }
    }
    for (int c = 0; c < n_cycles && !server.st.game_over; ++c) {
        if (cmds) {
            for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
                if (server.team[team_of(i)].def.kind != TP_TEAM_COMMANDS) continue;
                cmd[i] = cmds[size_t(c) * TP_NUM_PLAYERS + i];
                // A move whose moment has passed (the mode changed during the buffer) is ignored.
                if (cmd[i].kind == TP_CMD_MOVE && server.st.play_mode != TP_MODE_BEFORE_KICK_OFF &&
                    server.st.play_mode != TP_MODE_GOAL)
                    cmd[i].kind = TP_CMD_NONE;
            }
        }
        think();
        cycle();
    }
    server.clock.lap(TP_PHASE_OTHER);
    return true;
}

bool Match::run(int max_cycles, tp_run_info *info) {
    server.clock.start();
    if (!info) return fail("info is null");
    if (max_cycles < 0) return fail("max_cycles %d is negative", max_cycles);
    for (int t = 0; t < 2; ++t)
        if (server.team[t].def.kind == TP_TEAM_COMMANDS)
            return fail("team %d is of kind commands: drive it with tp_match_step", t);
    if (players.n_pending > 0)
        return fail("%d decisions are pending: answer them with tp_match_decide first", players.n_pending);
    std::memset(info, 0, sizeof *info);
    int ran = 0;
    info->reason = TP_RUN_CYCLES;
    while (!server.st.game_over && ran < max_cycles) {
        if (!think()) {
            info->reason = TP_RUN_DECISION;
            break;
        }
        cycle();
        ++ran;
    }
    if (server.st.game_over && info->reason != TP_RUN_DECISION) info->reason = TP_RUN_GAME_OVER;
    info->cycles_run = ran;
    info->n_decisions = players.n_pending;
    info->n_outcomes = int32_t(players.outcomes.size() - players.outcomes_head);
    server.clock.lap(TP_PHASE_OTHER);
    return true;
}

bool Match::decide(int n, const int32_t *actions, const int32_t *features) {
    server.clock.start();
    if (!players.answer(n, actions, features, err, sizeof err)) return false;
    server.clock.lap(TP_PHASE_OTHER);
    return true;
}

bool Match::trainer_ball(float x, float y, float vx, float vy) {
    if (!finite(x) || !finite(y) || !finite(vx) || !finite(vy)) return fail("ball position and velocity must be finite");
    const Pitch &pitch = server.pitch;
    if (!pitch.in_area(x, y))
        return fail("ball position (%g, %g) is off the pitch (|x| <= %g, |y| <= %g m)", double(x), double(y),
                    double(pitch.area_x), double(pitch.area_y));
    if (vx * vx + vy * vy > 100.0f * 100.0f) return fail("ball speed %g exceeds 100 m/cycle", double(std::sqrt(vx * vx + vy * vy)));
    server.trainer_ball(Vec2(x, y), Vec2(vx, vy));
    refresh_after_trainer(true);
    return true;
}

bool Match::trainer_player(int i, float x, float y, float vx, float vy, float body) {
    if (i < 0 || i >= TP_NUM_PLAYERS) return fail("player index %d out of range 0..%d", i, TP_NUM_PLAYERS - 1);
    if (!server.st.player_active[i]) return fail("player %d is not on the pitch", i);
    if (!finite(x) || !finite(y) || !finite(vx) || !finite(vy) || !finite(body))
        return fail("player %d: position, velocity and body must be finite", i);
    const Pitch &pitch = server.pitch;
    if (!pitch.in_area(x, y))
        return fail("player %d: position (%g, %g) is off the pitch (|x| <= %g, |y| <= %g m)", i, double(x), double(y),
                    double(pitch.area_x), double(pitch.area_y));
    if (vx * vx + vy * vy > 100.0f * 100.0f) return fail("player %d: speed exceeds 100 m/cycle", i);
    server.trainer_player(i, Vec2(x, y), Vec2(vx, vy), body);
    players.moved(i, server.body_sense(i));
    refresh_after_trainer(false);
    return true;
}

bool Match::trainer_mode(int mode, int t) {
    if (mode < 0 || mode >= TP_MODE_COUNT) return fail("play mode %d is not a tp_mode (0..%d)", mode, TP_MODE_COUNT - 1);
    if (mode == TP_MODE_TIME_OVER) return fail("the trainer cannot end the game");
    bool needs_team = is_restart(mode) || mode == TP_MODE_GOAL;
    if (needs_team && (t < 0 || t > 1)) return fail("play mode %s needs a team 0 or 1, got %d", tp_mode_name(mode), t);
    if (!needs_team && t != -1) return fail("play mode %s takes team -1, got %d", tp_mode_name(mode), t);
    if (server.st.game_over) return fail("the game is over");
    server.trainer_mode(mode, t);
    tell_referee();
    return true;
}

uint64_t Match::hash() const {
    Fnv h;
    h.add(&server.st, sizeof server.st);
    for (const Rng *r : {&server.rng_motion, &senses.rng, &players.rng_team[0], &players.rng_team[1]}) h.add(r->s);
    h.add(server.prev_ball);
    h.add(server.ball_holder);
    h.add(server.catch_ban);
    for (const Brain &b : players.brain) {
        h.add(b.wm.ball.pos);
        h.add(b.wm.ball.seen);
        h.add(b.kicking);
    }
    return h.h;
}

}  // namespace tp
