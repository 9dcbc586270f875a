// match.cpp -- building a match from its def, and the cycle that joins the server, the senses and the
// players.
#include "match.hpp"

namespace tp {

bool Match::init(const tp_match_def &d, char *e, size_t n) {
    if (!params_validate(d.params, e, n)) return false;
    for (int k = 0; k < 2; ++k)
        if (!validate_team(d.team[k], k, d.params, e, n)) return false;
    if (d.record & ~1) { fmt(e, n, "record must be 0 or 1"); return false; }
    if (d.start_before_kick_off & ~1) { fmt(e, n, "start_before_kick_off must be 0 or 1"); return false; }

    server.clock.start();
    server.init(d);
    players.init(d);
    senses.init(server, d.seed);
    std::memset(cmd, 0, sizeof cmd);
    tell_referee();
    // Before the kick-off every player has had a look at the pitch.
    for (int i = 0; i < TP_NUM_PLAYERS; ++i)
        if (perceiving(i)) {
            senses.look(server, i, sense_[i].see);
            players.first_look(i, server.body_sense(i), sense_[i].see);
        }
    sense();
    perceive();
    if (server.record) server.record_frame();
    server.clock.lap(TP_PHASE_OTHER);
    return true;
}

void Match::tell_referee() {
    for (const RefereeCall &c : server.calls) players.hear(c);
    server.calls.clear();
    players.hear(server.referee_state());
}

// The senses tell every player its sensations (sense), then the players update their world models
// (perceive): two passes, since the senses read only the server and the players only their sensations,
// so that the phase timers tell them apart with one clock read between.
bool Match::perceiving(int i) const { return server.st.player_active[i] && server.perceives(team_of(i)); }

void Match::sense() {
    for (int i = 0; i < TP_NUM_PLAYERS; ++i)
        if (perceiving(i)) senses.tell(server, i, sense_[i]);
}

void Match::perceive() {
    for (int i = 0; i < TP_NUM_PLAYERS; ++i)
        if (perceiving(i)) players.perceive(i, sense_[i]);
}

void Match::cycle() {
    // Beside each kick command, what the player meant by it (the kick events of tpot.stats).
    for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
        const Brain &b = players.brain[i];
        KickNote &note = server.kick_note[i];
        note.given = cmd[i].kind == TP_CMD_KICK && b.kicking;
        if (!note.given) continue;
        note.aim = b.kick_target;
        note.info = std::min(b.kick_cycles, int(TP_KICK_SEQ_MASK)) | b.kick_info;
    }
    server.step(cmd);
    server.clock.lap(TP_PHASE_PHYSICS);
    sense();
    server.clock.lap(TP_PHASE_PERCEPTION);
    tell_referee();
    perceive();
    server.clock.lap(TP_PHASE_WORLD_MODEL);
    players.update_records();
    if (server.record) {       // the frame after the step, and the commands that led to it
        server.record_frame();
        sent.insert(sent.end(), cmd, cmd + TP_NUM_PLAYERS);
    }
    server.clock.lap(TP_PHASE_RECORDS);
}

bool Match::think() {
    const bool done = players.think(cmd);
    for (int k = 0; k < players.n_decided; ++k) {
        const Decided &d = players.decided[k];
        server.event(TP_EV_DECISION, team_of(d.player), d.player, d.action, server.bpos());
    }
    server.clock.lap(TP_PHASE_SKILLS);
    // fill_decision ran inside the players' thinking: its time moves from skills to decisions.
    server.clock.ns[TP_PHASE_SKILLS] -= players.decision_ns;
    server.clock.ns[TP_PHASE_DECISIONS] += players.decision_ns;
    players.decision_ns = 0;
    return done;
}

// After the trainer moved something, players with perfect vision see it at once; the others' estimate
// of the ball is void until their next sight (it jumped).
void Match::refresh_after_trainer(bool ball_moved) {
    for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
        if (!perceiving(i)) continue;
        if (senses.perfect(server, i)) {
            senses.look(server, i, sense_[i].see);
            players.apply_see(i, server.body_sense(i), sense_[i].see);
        } else if (ball_moved) {
            players.forget_ball(i);
        }
    }
}

void Match::trainer_remove(int i) {
    server.remove_player(i);
    players.remove(i);
}

void Match::trainer_cycle(const tp_command *cmds) {
    server.clock.start();
    std::memcpy(cmd, cmds, sizeof cmd);
    cycle();
}

bool Match::set_pass_model(int t, const tp_pass_model_node *nodes, int n) {
    return players.set_pass_model(t, nodes, n, err, sizeof err);
}

bool Match::pass_attrs(int k, float *out, int capacity) {
    const int n_pending = players.n_pending;
    if (n_pending <= 0 || k < 0 || k >= n_pending)
        return fail("decision %d is not pending (%d pending)", k, n_pending);
    const tp_decision &d = players.decisions[k];
    if (!out) return fail("out is null");
    if (capacity < d.n_targets * TP_NUM_PASS_ATTRS)
        return fail("capacity %d is less than n_targets * TP_NUM_PASS_ATTRS = %d", capacity,
                    d.n_targets * TP_NUM_PASS_ATTRS);
    const tp_team_def &td = players.team[d.team].sheet.def;
    Vec2 targets[TP_MAX_TARGETS];
    for (int a = 0; a < d.n_targets; ++a) targets[a] = Vec2(td.targets[a][0], td.targets[a][1]);
    players.pass_attributes_all(d.player, targets, d.n_targets, out);
    return true;
}

}  // namespace tp
