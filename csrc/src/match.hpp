// match.hpp -- the match: Box2D world, soccer server rules, and the players' brains.
//
// One cycle (Match::cycle) follows rcssserver's order: the players' commands of this cycle are applied
// (turns, dashes, kicks, catches), every object moves (velocity += acceleration, limits, noise, Box2D
// step with collisions, decay), the referee judges the new positions, stamina is updated, the clock
// advances, and players whose sight is due perceive the new state. Brains then think on what they
// perceived and produce the commands of the next cycle.
#pragma once

#include <box2d/box2d.h>

#include <vector>

#include "common.hpp"
#include "params.hpp"

namespace tp {

// Box2D works in units of kBox2dScale m, so that its fixed 2-unit-per-step translation cap is 4 m per
// cycle; faster balls get sub-steps (Match::physics_step).
constexpr float kBox2dScale = 0.5f;
constexpr int kVelocityIterations = 8;
constexpr int kPositionIterations = 3;
constexpr int kMaxSubsteps = 64;
constexpr int kMaxPredict = 80;         // cycles of ball prediction for interceptions
constexpr int kConfTable = 4096;

inline bool is_restart(int mode) {
    return mode == TP_MODE_KICK_OFF || mode == TP_MODE_KICK_IN || mode == TP_MODE_CORNER_KICK ||
           mode == TP_MODE_GOAL_KICK || mode == TP_MODE_FREE_KICK;
}
inline int team_of(int player) { return player / TP_TEAM_SIZE; }

// What one player believes about one object.
struct Estimate {
    Vec2 pos, vel;
    int32_t seen = -1;  // clock of the last sight, -1 never (or invalidated)
};

struct WorldModel {
    Vec2 self_pos, self_vel;
    float self_body = 0, self_neck = 0;
    Estimate ball;
    Estimate player[TP_NUM_PLAYERS];
    int32_t sights = 0;
};

// An open action-outcome record (see tp_outcome).
struct OpenRecord {
    bool open = false;
    bool left = false;  // the ball has left the player's kickable area since the action
    tp_outcome rec{};
    double x_sum = 0;
    int32_t next_sample = 0;
};

// A ball's predicted path under decay: the position after k cycles, in closed form.
struct BallPath {
    Vec2 p0, v0;
    const float *geom = nullptr;   // geom[k] = (1 - decay^k) / (1 - decay)
    Vec2 at(int k) const { return p0 + v0 * geom[k]; }
};

struct Brain {
    WorldModel wm;
    float next_sight_ms = 0;
    // The kick being carried out after a decision.
    bool kicking = false;
    int kick_cycles = 0;
    Vec2 kick_target;        // field frame
    float kick_speed = 0;    // m/cycle wanted right after the kick
    // Decision protocol with the caller (TP_TEAM_EXTERNAL).
    bool pending = false;
    int answer = -1, answer_feature = 0;
    OpenRecord record;
    int search_sign = 0;     // sense of rotation while searching for the ball, 0 = not searching
};

struct TeamRuntime {
    tp_team_def def{};
    int goalie_player = -1;                    // player index or -1
    std::vector<tp_pass_model_node> pass_model;
    int line[TP_TEAM_SIZE] = {};               // 0 goalie, 1 defence, 2 midfield, 3 attack (by formation x)
    int last_kicker = -1;                      // the teammate who said "I passed" (its pass is left to others)
    int last_kick_cycle = -1000;
    int said_kicker = -1, said_kick_cycle = -1000;  // said this cycle, heard from the next
};

class Match {
public:
    Match() = default;
    ~Match();
    Match(const Match &) = delete;
    Match &operator=(const Match &) = delete;

    // Builds the world; false with err on a bad def.
    bool init(const tp_match_def &def, char *err, size_t n);

    // ---- API entry points (validated) ----
    bool step(const tp_command *cmds, int n_cycles);
    bool run(int max_cycles, tp_run_info *info);
    bool decide(int n, const int32_t *actions, const int32_t *features);
    bool set_pass_model(int team, const tp_pass_model_node *nodes, int n);
    bool trainer_ball(float x, float y, float vx, float vy);
    bool trainer_player(int i, float x, float y, float vx, float vy, float body);
    bool trainer_mode(int mode, int team);
    void refresh_after_trainer(bool ball_moved);
    uint64_t hash() const;
    void world_model_copy(int player, tp_world_model *out) const;
    bool pass_attrs(int k, float *out, int capacity);

    char err[TP_ERROR_LEN] = {0};
    template <class... A> bool fail(const char *f, A... a) { fmt(err, sizeof err, f, a...); return false; }

    // ---- state ----
    tp_match_def def{};
    tp_params P{};
    tp_state st{};
    TeamRuntime team[2];
    Brain brain[TP_NUM_PLAYERS];
    std::vector<tp_event> events;
    size_t events_head = 0;
    std::vector<tp_outcome> outcomes;
    size_t outcomes_head = 0;
    std::vector<tp_frame> recording;
    tp_decision decisions[TP_NUM_PLAYERS];
    int n_pending = 0;
    int resume_players[TP_NUM_PLAYERS] = {};  // answered decisions whose players still have to think
    int n_resume = 0;
    tp_command cmd[TP_NUM_PLAYERS];

    // Random streams.
    Rng rng_motion, rng_percept, rng_team[2];

    // Referee memory.
    Vec2 prev_ball;
    int kick_off_team_first = 0;
    int ball_holder = -1;           // goalie holding the ball after a catch, or -1
    int catch_ban = 0;              // cycles until catches are allowed again
    bool offside_mark[TP_NUM_PLAYERS] = {};
    float time_ms = 0;
    bool mode_fresh = false;        // the play mode was set during the current cycle

    // Derived constants.
    float half_len = 0, half_wid = 0, kickable_area = 0;
    float reach[kMaxPredict + 1] = {};     // distance a player covers from rest in k cycles of full dashes
    float geom[kMaxPredict + 1] = {};      // (1 - ball_decay^k) / (1 - ball_decay): a ball's travel per unit speed
    float conf_table[kConfTable] = {};
    float sight_interval[3] = {}, view_half_angle[3] = {};
    std::vector<float> dq_bound2, dq_value;   // distance quantisation table (perception.cpp)
    int dq_k_lo = 0;
    float dq_inv_step = 10.0f;

    // Box2D.
    b2World *world = nullptr;
    b2Body *body_player[TP_NUM_PLAYERS] = {};
    b2Body *body_ball = nullptr;
    Vec2 accel_player[TP_NUM_PLAYERS], accel_ball;

    // ---- physics and referee (physics.cpp, referee.cpp) ----
    void build_world();
    void cycle();                        // one cycle with the commands in cmd[]
    void apply_command(int i, const tp_command &c);
    void physics_step();
    void update_stamina();
    void referee();
    void advance_clock();
    void set_mode(int mode, int team);
    void award_restart(int mode, int team, Vec2 ball_pos, Vec2 out_pos, bool out_of_bounds);
    void kick_off(int team);
    void clear_opponents();
    void place_player(int i, Vec2 pos, float body_deg);
    void place_ball(Vec2 pos, Vec2 vel);
    void touch(int player);
    void event(int kind, int team, int player, int mode, Vec2 at);
    bool kickable(int i) const;
    bool may_kick(int team) const;
    Vec2 to_field(int team, Vec2 v) const { return v * float(st.attack_sign[team]); }
    Vec2 to_team(int team, Vec2 v) const { return v * float(st.attack_sign[team]); }
    bool in_own_penalty_area(int team, Vec2 field_pos) const;
    Vec2 ppos(int i) const { return {st.player_pos[i][0], st.player_pos[i][1]}; }
    Vec2 pvel(int i) const { return {st.player_vel[i][0], st.player_vel[i][1]}; }
    Vec2 bpos() const { return {st.ball_pos[0], st.ball_pos[1]}; }
    Vec2 bvel() const { return {st.ball_vel[0], st.ball_vel[1]}; }
    bool brain_team(int t) const { return team[t].def.kind != TP_TEAM_COMMANDS && team[t].def.kind != TP_TEAM_IDLE; }
    bool perceives(int t) const { return team[t].def.kind != TP_TEAM_COMMANDS; }  // idle players still look
    void record_frame();

    // ---- perception (perception.cpp) ----
    void build_distance_table();
    float quantized_distance(float d2) const;
    void perceive();                     // sights due this cycle, world-model prediction
    void sight(int i);
    void perfect_sight(int i);
    void predict_world_model(int i);
    float conf(int32_t seen) const {
        if (seen < 0) return 0.0f;
        int age = st.cycle - seen;
        return age < 0 ? 1.0f : (age >= kConfTable ? 0.0f : conf_table[age]);
    }

    // ---- brains (brain.cpp) ----
    bool think();                        // false: decisions are pending
    void deliver_messages();
    void think_player(int i);
    void choose_native(int i, int &action, Vec2 &target, float &speed, bool &dribble);
    void start_kick(int i, Vec2 target_field, float speed);
    tp_command kick_skill(int i);
    tp_command go_to(int i, Vec2 target, float tolerance, float power, bool face_ball);
    tp_command intercept(int i, int &k_out);
    int own_intercept(int i, BallPath &path) const;
    Vec2 home_position(int i) const;     // field frame
    Vec2 formation_point(int t, int f) const;                    // team frame
    int kick_off_spots(int t, int kicking_team, Vec2 *spots) const; // team frame
    tp_command goalie_play(int i, bool fastest);
    float neck_toward(int i, const tp_command &body_cmd);
    bool wm_kickable(int i) const;
    void fill_decision(int i, tp_decision &d);
    float kick_speed_for(float distance) const;   // to stop at a point
    float pass_speed_for(float distance) const;   // to reach a teammate with pass_end_speed left
    float capped_kick_speed(float v) const;
    void open_record(int i, int action, int feature);
    void close_record(int i, int outcome_case, int restart_mode, int restart_ours, Vec2 out_pos);
    void update_records();
    void close_all_records(int outcome_case, int restart_mode, int restart_team, Vec2 out_pos);

    // ---- features (features.cpp) ----
    float heur_index(int i, Vec2 from_team, Vec2 to_team) const;
    void pass_attributes(int i, Vec2 target_team, float *out) const;
    float pass_model_eval(int t, const float *attrs) const;
};

// The server's distance quantisation, looked up in the table of build_distance_table.
inline float Match::quantized_distance(float d2) const {
    // A cheap log2 from the float's bits guesses the bin; the exact bounds then settle it.
    uint32_t bits;
    std::memcpy(&bits, &d2, 4);
    float m;
    uint32_t mb = (bits & 0x007FFFFFu) | 0x3F800000u;
    std::memcpy(&m, &mb, 4);
    float log2_d2 = float(int((bits >> 23) & 0xFF) - 127) + (-0.34484843f * m + 2.02466578f) * m - 1.67487759f;
    int k = int(round_f(0.5f * 0.69314718f * log2_d2 * dq_inv_step)) - dq_k_lo;
    const int n = int(dq_value.size());
    k = clampi(k, 0, n - 1);
    while (k > 0 && d2 <= dq_bound2[k - 1]) --k;
    while (k < n - 1 && d2 > dq_bound2[k]) ++k;
    return dq_value[k];
}

void mark_offside(Match &m, int kicker);
void default_team(tp_team_def &t, const tp_params &p);
bool validate_team(const tp_team_def &t, int k, const tp_params &p, char *err, size_t n);


}  // namespace tp
