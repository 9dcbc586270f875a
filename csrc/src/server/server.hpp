// server.hpp -- the soccer server: the true state, Box2D, the referee and the trainer's hands. Only the
// server, the senses (which read it to tell each player what it perceives), the match that drives them
// and the trainer's clients include this header; the players' code cannot (CMakeLists.txt).
//
// One cycle (Server::step) follows rcssserver's order: the players' commands of this cycle are applied
// (turns, dashes, kicks, catches), every object moves (velocity += acceleration, limits, noise, Box2D
// step with collisions, decay), the referee judges the new positions, stamina is updated and the clock
// advances. What the referee calls on the way is queued for the players to hear (calls).
#pragma once

#include <box2d/box2d.h>

#include <vector>

#include "rules.hpp"
#include "sensation.hpp"

namespace tp {

// Box2D works in units of kBox2dScale m, so that its fixed 2-unit-per-step translation cap is 4 m per
// cycle; faster balls get sub-steps (Server::physics_step).
constexpr float kBox2dScale = 0.5f;
constexpr int kVelocityIterations = 8;
constexpr int kPositionIterations = 3;
constexpr int kMaxSubsteps = 64;

// The one body factory: a frictionless, non-bouncing, non-rotating circle of the given mass (m, kg) at
// pos (m); tag goes into the body's user data (0 none, 1..22 player index + 1, kBallTag the ball).
constexpr uintptr_t kBallTag = 100;
b2Body *make_circle(b2World *w, b2BodyType type, Vec2 pos, float radius, float mass, uintptr_t tag);

// What a player's kick command is meant to do, as the player says beside it (tp_event of the kick):
// its aim (m, field frame) and TP_KICK_* bits; none (given false) for a command team's kick.
struct KickNote {
    bool given = false;
    Vec2 aim;
    int32_t info = 0;
};

// The match's phase timers (tp_match_timers): ns per tp_phase. Each lap charges the time since the last
// clock read to one phase; start() reads the clock where a call into the core begins.
struct PhaseClock {
    uint64_t ns[TP_PHASE_COUNT] = {};
    uint64_t mark = 0;
    void start() { mark = clock_ns(); }
    void lap(int phase) {
        const uint64_t t = clock_ns();
        ns[phase] += t - mark;
        mark = t;
    }
};

struct Server {
    Server() = default;
    ~Server();
    Server(const Server &) = delete;
    Server &operator=(const Server &) = delete;

    // Builds the world at the first kick-off (def already validated).
    void init(const tp_match_def &def);

    tp_params P{};
    Pitch pitch;
    TeamSheet team[2];
    tp_state st{};
    Rng rng_motion;
    bool record = false;

    std::vector<tp_event> events;
    size_t events_head = 0;
    std::vector<tp_frame> recording;
    std::vector<RefereeCall> calls;   // made since the players last heard them

    // Game statistics (tp_match_counters), and what they need of this cycle's commands: the dash's
    // |power| after the stamina limit (0 = no dash) and what each kick was meant to do (the kicking
    // player's note beside its command, for the kick events only; it does not change the kick).
    tp_counters counters{};
    PhaseClock clock;
    float dash_power[TP_NUM_PLAYERS] = {};
    KickNote kick_note[TP_NUM_PLAYERS];

    // Referee memory.
    Vec2 prev_ball;
    int ball_holder = -1;           // goalie holding the ball after a catch, or -1
    int catch_ban[2] = {};          // by team: cycles until its goalie may catch again (player.cpp M_goalie_catch_ban)
    bool offside_mark[TP_NUM_PLAYERS] = {};
    float time_ms = 0;
    bool mode_fresh = false;        // the play mode was set during the current cycle

    // Box2D.
    b2World *world = nullptr;
    b2Body *body_player[TP_NUM_PLAYERS] = {};
    b2Body *body_ball = nullptr;
    Vec2 accel_player[TP_NUM_PLAYERS], accel_ball;
    // A cycle in which no two bodies touch is integrated without Box2D's step (physics.cpp: the same
    // floats as its island solver). The bodies' positions then live here, in Box2D units, and Box2D's
    // own bodies lag behind until sync_bodies hands the positions back, before Box2D steps again or
    // anything moves a body.
    bool bodies_stale = false;
    b2Vec2 body_pos[TP_NUM_PLAYERS + 1];   // [22 players, the ball], Box2D units; valid while bodies_stale
    bool quiet() const;
    void sync_bodies();

    // ---- one cycle (physics.cpp, referee.cpp) ----
    void build_world();
    void step(const tp_command *cmd);    // cmd[TP_NUM_PLAYERS]: this cycle's commands
    void apply_command(int i, const tp_command &c);
    void physics_step();
    void update_stamina();
    void referee();
    void advance_clock();
    void set_mode(int mode, int team);
    void award_restart(int mode, int team, Vec2 ball_pos, Vec2 out_pos, bool out_of_bounds);
    void kick_off(int team);
    void clear_opponents();
    void touch(int player);
    void mark_offside(int kicker);
    void event(int kind, int team, int player, int mode, Vec2 at);
    void call(int kind, int mode, int team, Vec2 at);
    void record_frame();
    void tally(const tp_command *cmd);   // this cycle's counters, after the commands

    // ---- the trainer's hands (trainer.cpp; arguments validated by the caller) ----
    void place_player(int i, Vec2 pos, float body_deg);
    void place_ball(Vec2 pos, Vec2 vel);
    void remove_player(int i);           // off the pitch: disabled, far outside it
    void trainer_ball(Vec2 pos, Vec2 vel);
    void trainer_player(int i, Vec2 pos, Vec2 vel, float body_deg);
    void trainer_mode(int mode, int team);

    bool kickable(int i) const;
    bool may_kick(int t) const { return tp::may_kick(st.play_mode, st.mode_team, t); }
    bool in_own_penalty_area(int t, Vec2 field_pos) const { return pitch.in_own_penalty_area(P, to_team(t, field_pos)); }
    unsigned on_pitch_mask(int t) const;
    bool perceives(int t) const { return team[t].def.kind != TP_TEAM_COMMANDS; }  // idle players still look
    Vec2 to_field(int t, Vec2 v) const { return v * float(st.attack_sign[t]); }
    Vec2 to_team(int t, Vec2 v) const { return v * float(st.attack_sign[t]); }
    Vec2 ppos(int i) const { return {st.player_pos[i][0], st.player_pos[i][1]}; }
    Vec2 pvel(int i) const { return {st.player_vel[i][0], st.player_vel[i][1]}; }
    Vec2 bpos() const { return {st.ball_pos[0], st.ball_pos[1]}; }
    Vec2 bvel() const { return {st.ball_vel[0], st.ball_vel[1]}; }
    Referee referee_state() const;
    BodySense body_sense(int i) const {
        BodySense b;
        b.pos = ppos(i);
        b.vel = pvel(i);
        b.body = st.player_body[i];
        b.neck = st.player_neck[i];
        b.stamina = st.player_stamina[i];
        b.effort = st.player_effort[i];
        b.recovery = st.player_recovery[i];
        b.catch_ban = catch_ban[team_of(i)];
        return b;
    }
};

}  // namespace tp
