// match.hpp -- a match: the server, the senses and the players, and the cycle that joins them. It is the
// referee's and the trainer's side, which may see everything: the C ABI's entry points (validated here,
// called from api.cpp) and the trainer's C++ API that the drills use (drills.cpp).
//
// One cycle: server.step(commands) (commands applied, motion, referee, stamina, clock); each player that
// perceives is told its sensations (senses.tell); the players hear the referee (its calls, the state of
// play) and update their world models (players.perceive); open outcome records are updated; then,
// before the next cycle, the players think and write the next commands (Match::think). The server's
// PhaseClock charges each of these phases its time (tp_match_timers).
#pragma once

#include "players.hpp"
#include "senses.hpp"
#include "server.hpp"

namespace tp {

class Match {
public:
    // Builds the world; false with err on a bad def.
    bool init(const tp_match_def &def, char *err, size_t n);

    // ---- API entry points (validated; control.cpp) ----
    bool step(const tp_command *cmds, int n_cycles);
    bool run(int max_cycles, tp_run_info *info);
    bool decide(int n, const int32_t *actions, const int32_t *features);
    bool set_pass_model(int team, const tp_pass_model_node *nodes, int n);
    bool pass_attrs(int k, float *out, int capacity);
    bool trainer_ball(float x, float y, float vx, float vy);
    bool trainer_player(int i, float x, float y, float vx, float vy, float body);
    bool trainer_mode(int mode, int team);
    uint64_t hash() const;
    void world_model_copy(int player, tp_world_model *out) const { players.world_model_copy(player, out); }

    // ---- the trainer's C++ API (drills.cpp; arguments are the caller's to get right) ----
    void trainer_remove(int i);                        // takes player i off the pitch
    void trainer_forget(int i) { players.forget_all(i); }   // blanks player i's memory
    void trainer_cycle(const tp_command *cmds);        // one cycle with these commands; nobody thinks
    KickPlan trainer_kick(int i, Vec2 target_team) { return players.order_kick(i, target_team); }
    const tp_state &state() const { return server.st; }

    char err[TP_ERROR_LEN] = {0};
    template <class... A> bool fail(const char *f, A... a) { fmt(err, sizeof err, f, a...); return false; }

    Server server;
    Senses senses;
    Players players;
    tp_command cmd[TP_NUM_PLAYERS];   // this cycle's commands
    std::vector<tp_command> sent;     // with def.record: each cycle's cmd[], [frames - 1][TP_NUM_PLAYERS]

private:
    Sensation sense_[TP_NUM_PLAYERS]; // scratch: each player's sensations of this cycle

    bool think();                     // false: decisions are pending
    void cycle();                     // one cycle with the commands in cmd[]
    bool perceiving(int i) const;     // on the pitch, in a team that perceives
    void sense();                     // the senses tell every perceiving player its sensations
    void perceive();                  // ... and the players update their world models
    void tell_referee();              // the players hear the referee's calls and the state of play
    void refresh_after_trainer(bool ball_moved);
};

}  // namespace tp
