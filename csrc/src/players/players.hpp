// players.hpp -- the 22 players: world models, skills, team policies, decision points and the
// action-outcome records that feed the reward, and the features of a kick.
//
// Everything here is built from what the server tells the players (senses/sensation.hpp) and from the
// rules everyone knows (common/rules.hpp): this folder is compiled without the server's headers on the
// include path (CMakeLists.txt; tests/test_structure.py checks it), so no player can read the true state.
// The players answer with commands.
#pragma once

#include <limits>
#include <vector>

#include "sensation.hpp"

namespace tp {

constexpr int kMaxPredict = 80;         // cycles of ball prediction for interceptions
constexpr int kConfTable = 4096;
constexpr int kActAge = 30;             // an estimate older than this many cycles is not acted upon
constexpr float kTiredBuffer = 10.0f;   // stamina: CMUnited's CP_tired_buffer above the effort threshold
constexpr float kShotSpeed = 2.0f;      // m/cycle: CMUnited's shot speed (CP_shot_speed), reached with more than one kick
constexpr int kMaxHardKicks = 3;        // kicks of one hard kick at most (preparation kicks and the final one)
constexpr float kHardKickOpponentRoom = 1.5f;  // m beyond the kickable area: an opponent nearer the ball forbids a preparation kick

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
    // Bit j: player[j] moves when predicted (seen, its velocity not zero). Most estimates are at rest (a
    // player seen without its velocity, or still for a few cycles): the prediction visits only these.
    uint32_t moving = 0;
    void note_moving(int j) { moving = (moving & ~(1u << j)) | (uint32_t(moves(player[j])) << j); }
    static bool moves(const Estimate &e) { return (e.seen >= 0) & nonzero(e.vel); }
    static bool nonzero(Vec2 v) {
        // A velocity is not zero where a component's bits, less the sign, are not all zero (as !(v == 0):
        // a NaN is not zero either); fewer instructions than two float compares of unordered results.
        uint32_t vx, vy;
        std::memcpy(&vx, &v.x, sizeof vx);
        std::memcpy(&vy, &v.y, sizeof vy);
        return ((vx | vy) << 1) != 0;
    }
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
    BodySense body;          // the last sense_body
    bool on_pitch = false;
    // The kick being carried out after a decision.
    bool kicking = false;
    int kick_cycles = 0;
    Vec2 kick_target;        // field frame
    float kick_speed = 0;    // m/cycle wanted right after the kick
    int kick_info = 0;       // TP_KICK_SHOT / TP_KICK_DRIBBLE of the kick being carried out (its events)
    bool one_kick = false;   // the kick ends after its first cycle (hold_ball's)
    // Decision protocol with the caller (TP_TEAM_EXTERNAL).
    bool pending = false;
    int answer = -1, answer_feature = 0;
    OpenRecord record;
    int hold_cycles = 0;     // cycles this possession has been held away from an opponent (hold_contested)
    int search_sign = 0;     // sense of rotation while searching for the ball, 0 = not searching
    // The face (body + neck, deg) at the last sight that missed the ball, and polar(1, face_deg): the
    // same numbers again while the face has not turned (NaN: none yet).
    float face_deg = __builtin_nanf("");
    Vec2 face_dir;
    // The same for the body's direction, polar(1, body_deg), as go_to last needed it.
    float body_deg = __builtin_nanf("");
    Vec2 body_dir;
};

struct TeamRuntime {
    TeamSheet sheet;
    std::vector<tp_pass_model_node> pass_model;
    int line[TP_TEAM_SIZE] = {};               // 0 goalie, 1 defence, 2 midfield, 3 attack (by formation x)
    int last_kicker = -1;                      // the teammate who said "I passed" (its pass is left to others)
    int last_kick_cycle = -1000;
    int said_kicker = -1, said_kick_cycle = -1000;  // said this cycle, heard from the next
    // The kick-off spots as last computed (TeamSheet::kick_off_spots), for the inputs beside them: every
    // player of the team asks for the same ones in a cycle.
    int spots_cycle = -1;
    bool spots_kicking = false;
    unsigned spots_on_pitch = 0;
    Vec2 spots[TP_TEAM_SIZE];
    // The formation points (TeamSheet::formation_point, team frame) of either half of the switching
    // team's squeeze, made at init; formation_half is this cycle's, set by think(). Other kinds' two are
    // the same. home_lo/home_hi: the box Players::home_position keeps an outfield player in.
    Vec2 formation[2][TP_TEAM_SIZE];
    int formation_half = 0;
    Vec2 home_lo, home_hi;
};

// The kick a player makes toward a target (team frame), as the brain carries it out.
struct KickPlan {
    Vec2 aim;       // m, team frame: where the ball is sent
    float speed;    // m/cycle right after the kick
    bool shot;      // a kick at the opponent goal
};

// A scripted team's choice in possession (players/teams.cpp): a kick target (team frame) and speed, and
// whether the kicker then chases its own ball (a dribble). action is the kick target's index, or -1
// when the target is not one of the team's.
struct KickChoice {
    int action = -1;
    Vec2 target;
    float speed = 0;
    bool dribble = false;
};

// Stamina management. Below recover_dec_thr of its stamina a player's recovery falls for the rest of
// the half, below effort_dec_thr its dashes weaken until the stamina is back above effort_inc_thr. The
// ball's chaser dashes at full power while that keeps its stamina above effort_dec_thr plus
// CP_tired_buffer = 10, and below that with the stamina it has above it (CMUnited's
// CorrectDashPowerForStamina), never less than what it recovers per cycle; everyone else, moving to a
// position, spends only the stamina above effort_inc_thr, so that the player who next chases the ball
// starts with its reserve whole.
inline float sustainable_power(const tp_params &P, const BodySense &body, float want, bool chasing) {
    float low = std::max(P.recover_dec_thr, P.effort_dec_thr);
    float thr = chasing ? low : std::max(low, P.effort_inc_thr);
    float floor = thr * P.stamina_max + kTiredBuffer + want;
    float s = body.stamina;
    if (s >= floor) return want;
    return std::min(want, std::max(body.recovery * P.stamina_inc_max, s - (floor - want)));
}

struct Players;
using TeamPolicy = KickChoice (*)(Players &p, int i);
// The team policy of a kind (players/teams.cpp); null for the kinds that choose no kicks themselves
// (commands, idle, external).
TeamPolicy team_policy(int kind);

// A decision made while thinking (logged as TP_EV_DECISION by the match).
struct Decided {
    int player, action;
};

// How far from the ball a player may start to be within radius (the kickable area) of it after k cycles,
// and an index into that table by distance (the pass attributes' interception searches, features.cpp).
constexpr int kReachBuckets = 64;
struct ReachTable {
    float reach[kMaxPredict + 1] = {};   // Players::reach, copied (so that a copy of Players is whole)
    float radius = 0;                // m
    float lim[kMaxPredict + 4] = {};     // reach[k] + radius (never decreases), then 3 more of +inf: the end of
                                         // first_within's walk, and reads past kMaxPredict (features.cpp)
    float per_bucket = 0;            // buckets per m: lim[kMaxPredict] / kReachBuckets m each (~1.3 m)
    uint8_t first[kReachBuckets + 1] = {};   // the first k with lim[k] >= (bucket b's lower end, less 1e-5 of
                                             // it), kMaxPredict + 1 if none
    void init(const float *reach_k, float radius_m) {
        radius = radius_m;
        for (int k = 0; k <= kMaxPredict; ++k) {
            reach[k] = reach_k[k];
            lim[k] = reach[k] + radius;
        }
        for (int k = kMaxPredict + 1; k < kMaxPredict + 4; ++k) lim[k] = std::numeric_limits<float>::infinity();
        const float bucket = std::max(lim[kMaxPredict], 1e-3f) / kReachBuckets;
        per_bucket = 1.0f / bucket;
        // The lower end is lowered by far more than the rounding of h * per_bucket below can move a
        // distance across it, so that every h of bucket b has lim[k] < h for all k < first[b].
        int k = 0;
        for (int b = 0; b <= kReachBuckets; ++b) {
            const float lower = float(b) * bucket * (1.0f - 1e-5f);
            while (k <= kMaxPredict && lim[k] < lower) ++k;
            first[b] = uint8_t(k);
        }
    }
    // The first k with lim[k] >= h, kMaxPredict + 1 if none: a step or two up from its bucket's first
    // (any start at or below it gives the same k, the table only shortens the walk).
    int first_within(float h) const {
        int k = first[int(std::min(std::max(h, 0.0f) * per_bucket, float(kReachBuckets)))];
        while (lim[k] < h) ++k;
        return k;
    }
};

struct Players {
    // ---- set-up and sensations (world_model.cpp) ----
    void init(const tp_match_def &def);
    void hear(const Referee &now);                          // the state of play
    void hear(const RefereeCall &call);                     // a referee's call
    void perceive(int i, const Sensation &s);               // predict, then the body and any sight
    void first_look(int i, const BodySense &b, const See &see);  // before the kick-off
    void moved(int i, const BodySense &b);                  // the trainer moved this player
    void forget_ball(int i);                                // the trainer moved the ball out of sight
    void forget_all(int i);                                 // blank memories (drills)
    void remove(int i) { brain[i].on_pitch = false; }       // taken off the pitch
    void world_model_copy(int player, tp_world_model *out) const;
    bool perceives(int t) const { return team[t].sheet.def.kind != TP_TEAM_COMMANDS; }

    // ---- thinking (think.cpp) ----
    bool think(tp_command *cmd);        // cmd[TP_NUM_PLAYERS]; false: decisions are pending
    void decide(int n, const int32_t *actions, const int32_t *features);
    // The caller's answers to the n pending decisions, checked, then decide(); false with a message in err.
    bool answer(int n, const int32_t *actions, const int32_t *features, char *err, size_t err_len);
    // Team t's pass-evaluation tree, checked (tp_match_set_pass_model); false with a message in err.
    bool set_pass_model(int t, const tp_pass_model_node *nodes, int n, char *err, size_t err_len);
    KickPlan order_kick(int i, Vec2 target_team);   // the trainer's drill: kick toward target as in a game

    // ---- outcome records (outcomes.cpp) ----
    void update_records();

    // ---- features (features.cpp) ----
    // The obstruction-free indices of n kick lines (n <= TP_MAX_TARGETS) from from_team to to_team[0..n).
    void heur_index_all(int i, Vec2 from_team, const Vec2 *to_team, int n, float *out) const;
    float heur_index(int i, Vec2 from_team, Vec2 to_team) const {
        float h;
        heur_index_all(i, from_team, &to_team, 1, &h);
        return h;
    }
    // The pass attributes of n kicks (n <= TP_MAX_TARGETS) toward targets_team[0..n): out[n][TP_NUM_PASS_ATTRS].
    void pass_attributes_all(int i, const Vec2 *targets_team, int n, float *out) const;
    void pass_attributes(int i, Vec2 target_team, float *out) const { pass_attributes_all(i, &target_team, 1, out); }
    float pass_model_eval(int t, const float *attrs) const;
    KickPlan plan_kick(int i, Vec2 target_team) const;

    tp_params P{};
    Pitch pitch;
    ViewModes view;
    Referee now;
    TeamRuntime team[2];
    Brain brain[TP_NUM_PLAYERS];
    Rng rng_team[2];
    std::vector<tp_outcome> outcomes;
    size_t outcomes_head = 0;
    tp_decision decisions[TP_NUM_PLAYERS];
    int n_pending = 0;
    int resume_players[TP_NUM_PLAYERS] = {};  // answered decisions whose players still have to think
    int n_resume = 0;
    Decided decided[TP_NUM_PLAYERS];          // decisions made by the last think
    int n_decided = 0;
    uint64_t decision_ns = 0;                 // time in fill_decision, for the match's phase timers to take

    // Derived constants.
    float reach[kMaxPredict + 1] = {};     // distance a player covers from rest in k cycles of full dashes
    ReachTable reach_table;                // reach + the kickable area, indexed by distance (features.cpp)
    float geom[kMaxPredict + 1] = {};      // (1 - ball_decay^k) / (1 - ball_decay): a ball's travel per unit speed
    // geom and reach at k = 7, 15, ..., 79, the last cycles of own_intercept's blocks of 8, side by side
    // (two lanes of padding: copies of the last).
    float geom_blk[12] = {}, reach_blk[12] = {};
    float conf_table[kConfTable] = {};

    float conf(int32_t seen) const {
        if (seen < 0) return 0.0f;
        int age = now.cycle - seen;
        return age < 0 ? 1.0f : (age >= kConfTable ? 0.0f : conf_table[age]);
    }
    Vec2 to_field(int t, Vec2 v) const { return v * float(now.attack_sign[t]); }
    Vec2 to_team(int t, Vec2 v) const { return v * float(now.attack_sign[t]); }
    unsigned on_pitch_mask(int t) const;

    // ---- world model (world_model.cpp) ----
    void predict_world_model(int i);
    void apply_see(int i, const BodySense &b, const See &see);   // also a sight off the schedule

    // ---- skills (skills.cpp) ----
    void start_kick(int i, Vec2 target_field, float speed);
    tp_command kick_skill(int i);
    tp_command go_to(int i, Vec2 target, float tolerance, float power, bool face_ball);
    tp_command intercept(int i, int &k_out);
    int own_intercept(int i, BallPath &path) const;
    Vec2 home_position(int i) const;     // field frame
    tp_command goalie_play(int i, bool fastest);
    int contesting_opponent(int i) const;   // the nearest opponent who can reach i's ball within a cycle, or -1
    tp_command hold_ball(int i, int opponent);
    float neck_toward(int i, tp_command body_cmd);   // by value: the command stays in registers
    bool wm_kickable(int i) const {
        const WorldModel &w = brain[i].wm;
        if (w.ball.seen < 0 || now.cycle - w.ball.seen > 3) return false;
        float r = pitch.kickable_area - 0.05f;
        return dist2(w.self_pos, w.ball.pos) <= r * r;
    }
    float kick_speed_for(float distance) const;   // to stop at a point
    float pass_speed_for(float distance) const;   // to reach a teammate with pass_end_speed left
    float capped_kick_speed(float v) const;
    float hard_kick_speed() const;                // the fastest kick the skill aims for (shots, long kicks)
    bool hard_kick_plan(int i, Vec2 u, float want, float best_now, float eff_now, Vec2 &v1_out) const;
    float positioning_power(int i) const { return sustainable_power(P, brain[i].body, P.power_max, false); }
    float chase_power(int i) const { return sustainable_power(P, brain[i].body, P.power_max, true); }
    // How fast this player can run now, relative to a fresh one: its effort times the share of a full
    // dash its stamina management allows.
    float own_pace(int i) const {
        return brain[i].body.effort / std::max(1e-3f, P.effort_max) * chase_power(i) / P.power_max;
    }

    // ---- thinking (think.cpp) ----
    void deliver_messages();
    void think_player(int i, tp_command &cmd);
    void fill_decision(int i, tp_decision &d);

    // ---- outcome records (outcomes.cpp) ----
    void open_record(int i, int action, int feature);
    void close_record(int i, int outcome_case, int restart_mode, int restart_ours, Vec2 out_team, int cycle);
    void close_all_records(const RefereeCall &call, int outcome_case);
};

}  // namespace tp
