/*
 * tpot.h -- the TPOT-RL soccer core: an 11-vs-11 RoboCup-style soccer server on Box2D, with players that
 * perceive, keep world models and act in the core, behind a plain C ABI.
 *
 * Grammar: tp_<object>_<verb>. One opaque handle (tp_match); players and the ball are indices.
 * Fallible calls return tp_status and write results through out-parameters; on failure the handle's
 * last error (tp_match_last_error) says what was wrong. Nothing aborts the process: arguments are
 * validated before they reach Box2D, whose asserts would.
 *
 * Frames and units. Lengths in metres, time in cycles (one cycle = cycle_ms, 100 ms), angles in degrees
 * counter-clockwise, (-180, 180]. The field frame has its origin at the centre spot and x along the
 * length; team 0 attacks +x in the first half. A team frame is the field frame turned by 180 degrees for
 * the team that attacks -x, so that in its own frame every team attacks +x (x_og = +pitch_length/2).
 * Players 0..10 are team 0, 11..21 team 1; a player's formation position is its index modulo 11.
 */
#ifndef TPOT_TPOT_H
#define TPOT_TPOT_H

#include <stddef.h>
#include <stdint.h>

#if defined(_WIN32)
#define TP_API __declspec(dllexport)
#else
#define TP_API __attribute__((visibility("default")))
#endif

#ifdef __cplusplus
extern "C" {
#endif

#define TP_ABI_VERSION 8        /* bumped whenever a struct layout or a signature changes */
#define TP_TEAM_SIZE 11         /* players per team; also m, the number of formation positions */
#define TP_NUM_PLAYERS 22       /* players in a match */
#define TP_MAX_TARGETS 16       /* most kick targets (actions) a team may have */
#define TP_NUM_PASS_ATTRS 200   /* attributes of one pass evaluation (see tp_match_pass_attrs) */
#define TP_SPEED_BINS 300       /* bins of tp_counters.player_speed: 0.01 m/cycle each; the last holds all faster */
#define TP_ERROR_LEN 256        /* bytes of a last-error message, terminator included */
/* The numbers above, for the enum table (as enum "tp_limit"): X(constant, value, name). */
#define TP_LIMIT_LIST(X)                               \
    X(TP_ABI_VERSION, TP_ABI_VERSION, "abi_version")   \
    X(TP_TEAM_SIZE, TP_TEAM_SIZE, "team_size")         \
    X(TP_NUM_PLAYERS, TP_NUM_PLAYERS, "num_players")   \
    X(TP_MAX_TARGETS, TP_MAX_TARGETS, "max_targets")   \
    X(TP_NUM_PASS_ATTRS, TP_NUM_PASS_ATTRS, "num_pass_attrs") \
    X(TP_ERROR_LEN, TP_ERROR_LEN, "error_len")         \
    X(TP_SPEED_BINS, TP_SPEED_BINS, "speed_bins")

/* ------------------------------------------------------------------------------------------------ */
/* Status codes: X(name, value, summary). */
#define TP_STATUS_LIST(X)                                   \
    X(TP_OK, 0, "ok")                                       \
    X(TP_ERR_NULL, 1, "a required pointer is null")         \
    X(TP_ERR_ARG, 2, "invalid argument")                    \
    X(TP_ERR_RANGE, 3, "value out of range")                \
    X(TP_ERR_STATE, 4, "call not allowed in this state")    \
    X(TP_ERR_MEMORY, 5, "out of memory")                    \
    X(TP_ERR_INTERNAL, 6, "internal error")

typedef enum tp_status {
#define TP_X_(name, value, summary) name = value,
    TP_STATUS_LIST(TP_X_)
#undef TP_X_
} tp_status;

TP_API int32_t tp_abi_version(void);                    /* TP_ABI_VERSION the library was built with */
TP_API const char *tp_version_string(void);             /* e.g. "0.1.0" */
TP_API const char *tp_status_name(tp_status status);    /* "TP_ERR_RANGE"; "TP_UNKNOWN" for other values */
TP_API const char *tp_status_message(tp_status status); /* "value out of range"; "unknown status" otherwise */
TP_API size_t tp_sizeof(int32_t which);                 /* size of a public struct (tp_sizeof_kind); 0 if unknown */

/* The structs that cross the ABI, for tp_sizeof and the field tables: X(kind, value, struct name). */
#define TP_STRUCT_LIST(X)                                        \
    X(TP_SIZEOF_PARAMS, 0, tp_params)                            \
    X(TP_SIZEOF_TEAM_DEF, 1, tp_team_def)                        \
    X(TP_SIZEOF_MATCH_DEF, 2, tp_match_def)                      \
    X(TP_SIZEOF_STATE, 3, tp_state)                              \
    X(TP_SIZEOF_COMMAND, 4, tp_command)                          \
    X(TP_SIZEOF_EVENT, 5, tp_event)                              \
    X(TP_SIZEOF_RUN_INFO, 6, tp_run_info)                        \
    X(TP_SIZEOF_DECISION, 7, tp_decision)                        \
    X(TP_SIZEOF_OUTCOME, 8, tp_outcome)                          \
    X(TP_SIZEOF_FRAME, 9, tp_frame)                              \
    X(TP_SIZEOF_WORLD_MODEL, 10, tp_world_model)                 \
    X(TP_SIZEOF_DRILL_DEF, 11, tp_drill_def)                     \
    X(TP_SIZEOF_PASS_MODEL_NODE, 12, tp_pass_model_node)         \
    X(TP_SIZEOF_PARAM_INFO, 13, tp_param_info)                   \
    X(TP_SIZEOF_ENUM_ITEM, 14, tp_enum_item)                     \
    X(TP_SIZEOF_FIELD_INFO, 15, tp_field_info)                   \
    X(TP_SIZEOF_STRUCT_INFO, 16, tp_struct_info)                 \
    X(TP_SIZEOF_COUNTERS, 17, tp_counters)                       \
    X(TP_SIZEOF_TIMERS, 18, tp_timers)

typedef enum tp_sizeof_kind {
#define TP_X_(name, value, type) name = value,
    TP_STRUCT_LIST(TP_X_)
#undef TP_X_
} tp_sizeof_kind;

/* ------------------------------------------------------------------------------------------------ */
/* The ABI describes itself: every enum below is one X-macro list (X(constant, value, name)), and the
 * library exports each item, each struct and each struct field, so that a binding lays out its
 * structures and names its constants from the library it loaded and cannot disagree with it. */
typedef struct tp_enum_item {
    const char *type;      /* the enum: "tp_mode" */
    const char *constant;  /* the C constant: "TP_MODE_KICK_IN" */
    const char *name;      /* its name in Python and YAML: "kick_in" (tp_status: the message) */
    int32_t value;
    int32_t reserved;      /* 0 */
} tp_enum_item;
TP_API int32_t tp_enum_item_count(void);
TP_API tp_status tp_enum_item_get(int32_t index, tp_enum_item *out); /* TP_ERR_RANGE past the end */

typedef struct tp_struct_info {
    const char *name;      /* "tp_state" */
    int32_t size;          /* bytes (= tp_sizeof) */
    int32_t align;         /* bytes */
    int32_t first_field;   /* index of its first field in the field table */
    int32_t n_fields;      /* its fields are first_field .. first_field + n_fields - 1, in declaration order */
} tp_struct_info;
TP_API int32_t tp_struct_count(void);
TP_API tp_status tp_struct_info_get(int32_t index, tp_struct_info *out);

typedef struct tp_field_info {
    const char *owner;     /* the struct: "tp_state" */
    const char *name;      /* "player_pos" */
    const char *type;      /* element type: "f32", "f64", "i16", "i32", "u64", "str" or a struct ("tp_params") */
    const char *unit;      /* "m", "m/cycle", "deg", "cycles", ... or "" */
    int32_t offset;        /* bytes from the start of the struct */
    int32_t size;          /* bytes, the whole array */
    int32_t shape[2];      /* array extents: [22][2] -> {22, 2}, [16] -> {16, 0}, a scalar -> {0, 0} */
} tp_field_info;
TP_API int32_t tp_field_count(void);
TP_API tp_status tp_field_info_get(int32_t index, tp_field_info *out);

/* ------------------------------------------------------------------------------------------------ */
/* Parameters: the soccer server's and the players'. The list, with units and ranges, is params.inc. */
#define TP_PARAM_TYPE_F float
#define TP_PARAM_TYPE_I int32_t
typedef struct tp_params {
#define TP_PARAM(type, name, d98, d19, lo, hi, unit, doc) TP_PARAM_TYPE_##type name;
#include "tpot/params.inc"
#undef TP_PARAM
} tp_params;

#define TP_PRESET_LIST(X)                                                                          \
    X(TP_PRESET_RCSS1998, 0, "rcss-1998") /* the server of the paper's era (4.x defaults as CMUnited encoded them) */ \
    X(TP_PRESET_RCSS19, 1, "rcss-19")     /* rcssserver 19.0.0 defaults */

typedef enum tp_preset {
#define TP_X_(name, value, text) name = value,
    TP_PRESET_LIST(TP_X_)
#undef TP_X_
} tp_preset;

typedef struct tp_param_info {
    const char *name;   /* field name in tp_params */
    const char *unit;   /* "m", "cycles", "" ... */
    const char *doc;    /* one line */
    int32_t type;       /* 'f' float, 'i' int32 */
    int32_t offset;     /* byte offset in tp_params */
    double min, max;    /* accepted range, inclusive */
    double preset_default[2]; /* by tp_preset */
} tp_param_info;

TP_API int32_t tp_param_count(void);
TP_API tp_status tp_param_info_get(int32_t index, tp_param_info *out);
TP_API tp_status tp_params_default(tp_params *out, int32_t preset);
/* Checks every value against its range and the cross-parameter rules; writes the first problem to
 * err (may be null) and returns TP_ERR_RANGE or TP_ERR_ARG. */
TP_API tp_status tp_params_validate(const tp_params *params, char *err, size_t err_len);

/* ------------------------------------------------------------------------------------------------ */
/* Teams and matches. */
/* Team kinds. Every kind but commands and external is scripted: played wholly by the core, and offered
 * to leagues under its name. */
#define TP_TEAM_KIND_LIST(X)                                                                                \
    X(TP_TEAM_COMMANDS, 0, "commands")   /* every player is driven by the command buffer of tp_match_step */ \
    X(TP_TEAM_IDLE, 1, "idle")           /* players do nothing at all (tests) */                             \
    X(TP_TEAM_RANDOM, 2, "random")       /* full skills; in possession it kicks to a uniformly random kick target */ \
    X(TP_TEAM_SWITCHING, 3, "switching") /* all home positions on one side; passes up that side; forwards shoot */ \
    X(TP_TEAM_FORWARD, 4, "forward")     /* full skills; kicks to the target nearest the opponent goal whose heur passes */ \
    X(TP_TEAM_EXTERNAL, 5, "external")   /* full skills; each decision (which kick target) comes from the caller */

typedef enum tp_team_kind {
#define TP_X_(name, value, text) name = value,
    TP_TEAM_KIND_LIST(TP_X_)
#undef TP_X_
    TP_TEAM_KIND_COUNT
} tp_team_kind;

#define TP_VIEW_MODE_LIST(X)           \
    X(TP_VIEW_NARROW, 0, "narrow")     \
    X(TP_VIEW_NORMAL, 1, "normal")     \
    X(TP_VIEW_WIDE, 2, "wide")

typedef enum tp_view_mode {
#define TP_X_(name, value, text) name = value,
    TP_VIEW_MODE_LIST(TP_X_)
#undef TP_X_
} tp_view_mode;

typedef struct tp_team_def {
    int32_t kind;                   /* tp_team_kind */
    int32_t goalie;                 /* formation index of the goalie, 0..10, or -1 for none */
    int32_t n_targets;              /* kick targets (the actions), 1..TP_MAX_TARGETS */
    int32_t view_mode;              /* tp_view_mode */
    int32_t switch_interval_cycles; /* switching team: cycles between changes of side; 0 = each half */
    int32_t record_outcomes;        /* 1: keep an action-outcome record for each decision (tp_match_outcomes) */
    int32_t perfect_vision;         /* 1: world models are the true state (tests and ablations) */
    int32_t active;                 /* bit i set: formation position i is on the pitch; 0 = all 11 */
    int32_t t_lim_cycles;           /* t_lim: an outcome record closes at the latest this long after the action; 0 = 300 */
    int32_t sample_cycles;          /* the acting player samples the ball's x this often for x_avg; 0 = 10 */
    float formation[TP_TEAM_SIZE][2];   /* m, team frame: home positions before the shift with the ball */
    float targets[TP_MAX_TARGETS][2];   /* m, team frame: kick targets (action a_i kicks toward targets[i]) */
    float shoot_range;              /* m: the switching team's forwards shoot from this distance to the goal or
                                       closer, [0, 150] (default 28) */
    float heur_threshold;           /* a kick line counts as clear when its heur index is at least this: the
                                       forward and switching teams' passes, [0, 1] (default 0.5) */
    int32_t pass_choice;            /* switching team, how it picks a receiver up its side: 0 = the most advanced
                                       teammate ahead whose kick line is clear (heur_threshold); 1 = the most
                                       advanced one the team's pass model rates a likely success (CMUnited's
                                       PC_DT_Thresh; needs tp_match_set_pass_model) */
} tp_team_def;

typedef struct tp_match_def {
    tp_params params;     /* server and player parameters (tp_params_default) */
    tp_team_def team[2];  /* team 0 attacks +x in the first half */
    uint64_t seed;        /* all randomness of the match derives from this */
    int32_t record;       /* 1: keep one tp_frame per cycle for replays (tp_match_recording) */
    int32_t start_before_kick_off; /* 1: start in before_kick_off (players may move); 0: kick-off at once */
} tp_match_def;

/* Fills def with the preset's parameters, two teams of kind TP_TEAM_RANDOM in the default 4-3-3 with
 * goalie 0, the 8 default kick targets, shoot_range 28 m, heur_threshold 0.5, and seed 0. */
TP_API tp_status tp_match_def_default(tp_match_def *def, int32_t preset);

typedef struct tp_match tp_match;

/* Creates a match at its first kick-off. On failure *out is null and err (may be null) gets the reason. */
TP_API tp_status tp_match_create(const tp_match_def *def, tp_match **out, char *err, size_t err_len);
TP_API void tp_match_destroy(tp_match *match);               /* null is fine */
TP_API const char *tp_match_last_error(const tp_match *match); /* "" after success */

/* ------------------------------------------------------------------------------------------------ */
/* Play modes. The mode's team is the team that takes the restart (or scored, for TP_MODE_GOAL). */
#define TP_MODE_LIST(X)                \
    X(TP_MODE_BEFORE_KICK_OFF, 0, "before_kick_off") \
    X(TP_MODE_PLAY_ON, 1, "play_on")   \
    X(TP_MODE_KICK_OFF, 2, "kick_off") \
    X(TP_MODE_KICK_IN, 3, "kick_in")   \
    X(TP_MODE_CORNER_KICK, 4, "corner_kick") \
    X(TP_MODE_GOAL_KICK, 5, "goal_kick") \
    X(TP_MODE_FREE_KICK, 6, "free_kick") \
    X(TP_MODE_GOAL, 7, "goal")         \
    X(TP_MODE_TIME_OVER, 8, "time_over")

typedef enum tp_mode {
#define TP_X_(name, value, text) name = value,
    TP_MODE_LIST(TP_X_)
#undef TP_X_
    TP_MODE_COUNT
} tp_mode;
TP_API const char *tp_mode_name(int32_t mode); /* "kick_in"; "unknown" otherwise */

/* The state: a struct of arrays owned by the match and rewritten in place every cycle. */
typedef struct tp_state {
    float player_pos[TP_NUM_PLAYERS][2];  /* m, field frame */
    float player_vel[TP_NUM_PLAYERS][2];  /* m/cycle, field frame, after this cycle's decay */
    float player_body[TP_NUM_PLAYERS];    /* deg, field frame */
    float player_neck[TP_NUM_PLAYERS];    /* deg, relative to the body, [neck_min, neck_max] */
    float player_stamina[TP_NUM_PLAYERS]; /* [0, stamina_max] */
    float player_effort[TP_NUM_PLAYERS];  /* [effort_min, effort_max] */
    float player_recovery[TP_NUM_PLAYERS];/* [recover_min, 1] */
    float ball_pos[2];                    /* m, field frame */
    float ball_vel[2];                    /* m/cycle, field frame, after this cycle's decay */
    int32_t player_active[TP_NUM_PLAYERS];/* 1 on the pitch, 0 removed (drills, small-sided tests) */
    int32_t player_kicked[TP_NUM_PLAYERS];/* 1 if the player's kick reached the ball this cycle */
    int32_t cycle;         /* the clock: cycles since the first kick-off; 2 * half_cycles at time over */
    int32_t half;          /* 1, 2, ... */
    int32_t play_mode;     /* tp_mode */
    int32_t mode_team;     /* team of the mode (restart taker, scorer), or -1 */
    int32_t mode_cycles;   /* cycles spent in the current play mode */
    int32_t score[2];      /* goals of team 0 and team 1 */
    int32_t attack_sign[2];/* +1: the team attacks +x now; -1: it attacks -x */
    int32_t last_touch;    /* player who touched the ball last, or -1 */
    int32_t game_over;     /* 1 once the last half has ended */
    int32_t substeps;      /* Box2D steps used for the last cycle (more when the ball is very fast) */
} tp_state;

TP_API const tp_state *tp_match_state(const tp_match *match); /* valid until tp_match_destroy */
/* FNV-1a over the state, the referee's memory and the random streams: equal hashes, equal futures. */
TP_API uint64_t tp_match_hash(const tp_match *match);

/* ------------------------------------------------------------------------------------------------ */
/* Commands: one per player per cycle, as the soccer server takes them (one body command, plus a neck turn). */
#define TP_COMMAND_KIND_LIST(X)                                                                          \
    X(TP_CMD_NONE, 0, "none")   /* nothing (neck may still turn) */                                         \
    X(TP_CMD_DASH, 1, "dash")   /* a = power in [power_min, power_max] */                                   \
    X(TP_CMD_TURN, 2, "turn")   /* a = moment in [moment_min, moment_max] deg */                            \
    X(TP_CMD_KICK, 3, "kick")   /* a = power in [0, power_max], b = direction relative to the body in [-180, 180] deg */ \
    X(TP_CMD_CATCH, 4, "catch") /* goalie only: b = direction relative to the body in [-180, 180] deg */    \
    X(TP_CMD_MOVE, 5, "move")   /* before kick-off and after a goal only: a, b = target x, y in the team frame, m */

typedef enum tp_command_kind {
#define TP_X_(name, value, text) name = value,
    TP_COMMAND_KIND_LIST(TP_X_)
#undef TP_X_
} tp_command_kind;

typedef struct tp_command {
    int32_t kind;   /* tp_command_kind */
    float a, b;     /* arguments, as above */
    float neck;     /* turn_neck moment in [neck_moment_min, neck_moment_max] deg; 0 = none */
} tp_command;

/* Runs n_cycles cycles. commands holds n_cycles * TP_NUM_PLAYERS entries (cycle-major); entries of
 * players not on a TP_TEAM_COMMANDS team must be TP_CMD_NONE with neck 0. commands may be null when no
 * team is TP_TEAM_COMMANDS. The whole buffer is validated before the first cycle runs: on an error
 * nothing has changed. Not allowed while decisions are pending. */
TP_API tp_status tp_match_step(tp_match *match, const tp_command *commands, int32_t n_cycles);

/* ------------------------------------------------------------------------------------------------ */
/* Events, queued as they happen and taken with tp_match_events. */
#define TP_EVENT_KIND_LIST(X)                                                                            \
    X(TP_EV_MODE, 0, "mode")         /* play mode changed: mode, team; x, y = ball */                       \
    X(TP_EV_GOAL, 1, "goal")         /* team scored; player = last touch; x, y = where the ball crossed the line */ \
    X(TP_EV_RESTART, 2, "restart")   /* a restart was awarded: mode = its kind, team = taker; x, y = ball placement */ \
    X(TP_EV_TOUCH, 3, "touch")       /* the last touch changed: player, team */                             \
    X(TP_EV_CATCH, 4, "catch")       /* a goalie caught the ball: player, team */                           \
    X(TP_EV_OFFSIDE, 5, "offside")   /* player (of team) was offside; the free kick goes to the other team */ \
    X(TP_EV_HALF, 6, "half")         /* a half ended: mode = the half that ended */                         \
    X(TP_EV_KICK, 7, "kick")         /* a kick reached the ball: player, team */                            \
    X(TP_EV_DECISION, 8, "decision") /* a decision was made: player, team; mode = the action */    \
    X(TP_EV_DROP_BALL, 9, "drop_ball") /* a restart not taken within drop_ball_cycles: the ball is dropped; mode = that restart */ \
    X(TP_EV_CONTACT, 10, "contact")  /* the ball met a player's body (Box2D contact) in a cycle the player did not kick */

typedef enum tp_event_kind {
#define TP_X_(name, value, text) name = value,
    TP_EVENT_KIND_LIST(TP_X_)
#undef TP_X_
} tp_event_kind;

/* Kick events: bits of tp_event.info (as enum "tp_kick_bits"). */
#define TP_KICK_BITS_LIST(X)                                                                             \
    X(TP_KICK_SEQ_MASK, 255, "seq_mask")  /* the kick's number in its kick sequence (1 = first); 0: a command team's kick */ \
    X(TP_KICK_SHOT, 256, "shot")          /* the sequence is a shot: aimed at the opponents' goal */          \
    X(TP_KICK_DRIBBLE, 512, "dribble")    /* the kicker plays the ball ahead of itself to chase it (a dribble) */
typedef enum tp_kick_bits {
#define TP_X_(name, value, text) name = value,
    TP_KICK_BITS_LIST(TP_X_)
#undef TP_X_
} tp_kick_bits;

typedef struct tp_event {
    int32_t cycle, kind, team, player, mode;
    float x, y;   /* m, field frame */
    float a, b;   /* kick: the kicker's aim, m, field frame (a command team's kick: 1 m along the kick);
                     contact: the ball's speed before and after the contact, m/cycle (before decay) */
    float speed;  /* kick: the ball's speed right after the kick, m/cycle (before noise and decay);
                     contact: the player's speed, m/cycle (before decay) */
    int32_t info; /* kick: TP_KICK_* bits; contact: the angle between the ball's velocities before and after, deg */
} tp_event;

/* Moves up to capacity of the oldest queued events into buf; *n_out gets the number moved. */
TP_API tp_status tp_match_events(tp_match *match, tp_event *buf, int32_t capacity, int32_t *n_out);

/* Counters of what a game looked like, kept by the match from its creation (tp_match_counters). */
typedef struct tp_counters {
    int32_t cycles_by_mode[TP_MODE_COUNT];    /* cycles simulated in each play mode (after-goal pauses included) */
    int32_t player_speed[TP_SPEED_BINS];      /* play_on player-cycles by speed |v| before decay, 0.01 m/cycle bins */
    int32_t nearest_cycles;        /* play_on cycles, counted for the player nearest the ball */
    int32_t nearest_dash;          /* ... in which that player dashed */
    int32_t nearest_reduced_dash;  /* ... in which its dash had |power| below power_max (its choice or its stamina) */
    int32_t catch_commands;        /* catch commands of goalies in play_on */
    int32_t box2d_cycles;          /* cycles Box2D stepped; in the others no bodies touched, and the core moved
                                      them as Box2D's step would (box2d_every_cycle; docs/core.md) */
} tp_counters;

/* Copies the match's counters into out. */
TP_API tp_status tp_match_counters(const tp_match *match, tp_counters *out);

/* Where a match's time goes: the wall time of each phase of its cycles, summed from its creation. The
 * phases tile the time spent inside tp_match_create, tp_match_step, tp_match_run and tp_match_decide
 * (and the drills' cycles); the time of the caller between those calls (its decision loop, the other
 * calls' copies) is its own. Seven clock reads a cycle (and two per decision record): they change no
 * result and cost about 1 to 2 % of a cycle (tools/bench_ab.py). Unlike tp_counters, they differ from
 * run to run. */
#define TP_PHASE_LIST(X)                                                                                 \
    X(TP_PHASE_PHYSICS, 0, "physics")         /* commands applied, motion, the Box2D step, stamina, the clock */ \
    X(TP_PHASE_REFEREE, 1, "referee")         /* the referee's judgement of the new positions (Server::referee) */ \
    X(TP_PHASE_PERCEPTION, 2, "perception")   /* the senses: every player's sense_body and see messages */      \
    X(TP_PHASE_WORLD_MODEL, 3, "world_model") /* the players hear the referee and update their world models */  \
    X(TP_PHASE_SKILLS, 4, "skills")           /* the players think: skills, native team policies, the commands */ \
    X(TP_PHASE_DECISIONS, 5, "decisions")     /* an external team's decision records: heur, pass attributes, tree */ \
    X(TP_PHASE_RECORDS, 6, "records")         /* open action-outcome records updated; the recording's frames */ \
    X(TP_PHASE_OTHER, 7, "other")             /* the rest: building the match, validation, the run loop */
typedef enum tp_phase {
#define TP_X_(name, value, text) name = value,
    TP_PHASE_LIST(TP_X_)
#undef TP_X_
    TP_PHASE_COUNT
} tp_phase;

typedef struct tp_timers {
    double seconds[TP_PHASE_COUNT];   /* s, wall time of each tp_phase since the match was created */
} tp_timers;

/* Copies the match's phase timers into out. */
TP_API tp_status tp_match_timers(const tp_match *match, tp_timers *out);

/* ------------------------------------------------------------------------------------------------ */
/* Running with players' brains, decision points and action outcomes. */
#define TP_RUN_REASON_LIST(X)                                                                \
    X(TP_RUN_CYCLES, 0, "cycles")       /* max_cycles cycles ran */                             \
    X(TP_RUN_DECISION, 1, "decision")   /* decisions are pending: answer them with tp_match_decide */ \
    X(TP_RUN_GAME_OVER, 2, "game_over") /* the last half has ended */

typedef enum tp_run_reason {
#define TP_X_(name, value, text) name = value,
    TP_RUN_REASON_LIST(TP_X_)
#undef TP_X_
} tp_run_reason;

typedef struct tp_run_info {
    int32_t reason;      /* tp_run_reason */
    int32_t cycles_run;  /* cycles simulated by this call */
    int32_t n_decisions; /* pending decisions (tp_match_decisions) */
    int32_t n_outcomes;  /* closed outcome records waiting in tp_match_outcomes */
} tp_run_info;

/* What a player knows when it has the ball and must choose an action. Everything is the player's own
 * world model, in its team frame. */
typedef struct tp_decision {
    int32_t player;        /* 0..21 */
    int32_t team;          /* 0 or 1 */
    int32_t position;      /* P(s): formation index 0..10 */
    int32_t cycle;         /* clock at the decision */
    int32_t mode;          /* play mode (play_on or one of the team's restarts) */
    int32_t n_targets;     /* actions available */
    float self_pos[2];     /* m */
    float self_body;       /* deg */
    float self_stamina;
    float ball_pos[2];     /* m */
    float ball_vel[2];     /* m/cycle */
    float ball_conf;       /* [0,1] */
    float mate_pos[TP_TEAM_SIZE][2]; /* m, by formation index (own entry = self) */
    float mate_conf[TP_TEAM_SIZE];   /* [0,1]; 0 = never seen */
    float opp_pos[TP_TEAM_SIZE][2];  /* m, by formation index of the opponent */
    float opp_conf[TP_TEAM_SIZE];
    float target_pos[TP_MAX_TARGETS][2]; /* m */
    float heur[TP_MAX_TARGETS];          /* obstruction-free index of the kick line, [0,1] */
    float dt_success[TP_MAX_TARGETS];    /* pass model's P(success), or -1 when the team has no model */
} tp_decision;

/* Runs cycles with every team's brain until a decision of a TP_TEAM_EXTERNAL team is pending, max_cycles
 * have run, or the game is over. No team may be TP_TEAM_COMMANDS. If decisions are pending, answer
 * them first. */
TP_API tp_status tp_match_run(tp_match *match, int32_t max_cycles, tp_run_info *info);
TP_API const tp_decision *tp_match_decisions(const tp_match *match); /* [n_decisions] pending ones */
/* Answers the n pending decisions in order: actions[i] in [0, n_targets), feature_values[i] the
 * learner's e(s, a) of the chosen action (kept in the outcome record; any int32). */
TP_API tp_status tp_match_decide(tp_match *match, int32_t n, const int32_t *actions,
                                 const int32_t *feature_values);
/* The pass attributes of pending decision k for each of its targets: out[n_targets][TP_NUM_PASS_ATTRS]. */
TP_API tp_status tp_match_pass_attrs(tp_match *match, int32_t k, float *out, int32_t capacity);

#define TP_OUTCOME_CASE_LIST(X)                                                                         \
    X(TP_OUTCOME_OUT, 1, "out")       /* case 1: ball out of bounds (a goal included) at t + t_o */         \
    X(TP_OUTCOME_RETURN, 2, "return") /* case 2: the ball came back to the player at t + t_r */             \
    X(TP_OUTCOME_TLIM, 3, "t_lim")    /* case 3: still in play at t + t_lim */                              \
    X(TP_OUTCOME_CUT, 4, "cut")       /* the half or the game ended first (treat as case 3 over the shorter window) */

typedef enum tp_outcome_case {
#define TP_X_(name, value, text) name = value,
    TP_OUTCOME_CASE_LIST(TP_X_)
#undef TP_X_
} tp_outcome_case;

/* One action and what the acting player observed after it, in its team frame at the time of the action. */
typedef struct tp_outcome {
    int32_t player, team, position, action, feature_value;
    int32_t outcome_case;  /* tp_outcome_case */
    int32_t t;             /* clock at the action */
    int32_t duration;      /* t_o, t_r, t_lim, or the cut window, cycles */
    int32_t restart_mode;  /* case 1: TP_MODE_GOAL, KICK_IN, CORNER_KICK or GOAL_KICK; else -1 */
    int32_t restart_ours;  /* case 1: 1 if the player's team scored or takes the restart, 0 if the opponents do; else -1 */
    int32_t n_samples;     /* samples of the ball's x in x_avg */
    float x_t;             /* ball x at the action, m */
    float x_avg;           /* mean of the sampled ball x (x_t when n_samples = 0), m */
    float out_x, out_y;    /* case 1: where the ball left the pitch, m */
} tp_outcome;

/* Moves up to capacity closed records into buf, oldest first. */
TP_API tp_status tp_match_outcomes(tp_match *match, tp_outcome *buf, int32_t capacity, int32_t *n_out);

/* ------------------------------------------------------------------------------------------------ */
/* The pass model (e = dt): a binary decision tree, evaluated in the core at each decision for every
 * kick target. Node i tests attrs[feature] <= threshold -> left, else right; leaves have left = -1 and
 * p_success = their class probability of "success". */
typedef struct tp_pass_model_node {
    int32_t feature;   /* attribute index 0..TP_NUM_PASS_ATTRS-1, -1 at leaves */
    int32_t left, right;
    float threshold;
    float p_success;
} tp_pass_model_node;

/* Copies the tree into the match for team; n_nodes = 0 removes it. Nodes are checked (indices, no
 * cycles: children must come after their parent). */
TP_API tp_status tp_match_set_pass_model(tp_match *match, int32_t team, const tp_pass_model_node *nodes,
                                         int32_t n_nodes);

/* ------------------------------------------------------------------------------------------------ */
/* The offline trainer, as in rcssserver: place objects and set play modes for constructed scenarios. */
TP_API tp_status tp_match_trainer_ball(tp_match *match, float x, float y, float vx, float vy);
TP_API tp_status tp_match_trainer_player(tp_match *match, int32_t player, float x, float y, float vx,
                                         float vy, float body_deg);
TP_API tp_status tp_match_trainer_mode(tp_match *match, int32_t mode, int32_t team);

/* A copy of one player's world model, field frame. */
typedef struct tp_world_model {
    float self_pos[2];
    float self_body, self_neck;
    float ball_pos[2], ball_vel[2];
    float ball_conf;
    int32_t ball_seen_cycle;       /* clock of the last sight of the ball, -1 never */
    float player_pos[TP_NUM_PLAYERS][2];  /* by player index 0..21 */
    float player_conf[TP_NUM_PLAYERS];
    int32_t player_seen_cycle[TP_NUM_PLAYERS];
    int32_t sights;                /* sights received so far */
} tp_world_model;
TP_API tp_status tp_match_world_model(const tp_match *match, int32_t player, tp_world_model *out);
/* The world models of n players at once: out[k] for players[k]. */
TP_API tp_status tp_match_world_models(const tp_match *match, const int32_t *players, int32_t n, tp_world_model *out);

/* ------------------------------------------------------------------------------------------------ */
/* Replays: one frame per cycle when tp_match_def.record is 1. */
typedef struct tp_frame {
    int32_t cycle;
    int16_t play_mode, mode_team;
    int16_t score[2];
    int16_t ball[2];                     /* cm, field frame */
    int16_t pos[TP_NUM_PLAYERS][2];      /* cm, field frame */
    int16_t body[TP_NUM_PLAYERS];        /* deg */
    int16_t neck[TP_NUM_PLAYERS];        /* deg, relative to the body */
    int16_t stamina[TP_NUM_PLAYERS];     /* rounded */
    int16_t flags;                       /* bit 0: a player kicked in this cycle */
    int16_t reserved;
} tp_frame;

/* Copies frames [first, first + capacity) of the recording into buf; *n_out gets the number copied and
 * *total (may be null) the frames recorded so far. */
TP_API tp_status tp_match_recording(const tp_match *match, int32_t first, tp_frame *buf, int32_t capacity,
                                    int32_t *n_out, int32_t *total);

/* The commands the players gave, beside the recording (kept when tp_match_def.record is 1): row k holds
 * TP_NUM_PLAYERS tp_commands, what each player gave at frame k's cycle and the server executed in the step
 * to frame k + 1 (TP_CMD_NONE with neck 0 for a player who gave none). There is one row fewer than frames.
 * Copies rows [first, first + capacity) into buf (capacity * TP_NUM_PLAYERS commands); *n_out gets the rows
 * copied and *total (may be null) the rows kept so far. tpot.replay.write_rcl writes them as rcssserver's
 * command log (.rcl). */
TP_API tp_status tp_match_recorded_commands(const tp_match *match, int32_t first, tp_command *buf, int32_t capacity,
                                            int32_t *n_out, int32_t *total);

/* ------------------------------------------------------------------------------------------------ */
/* Passing drills (the training data of the pass model): a passer with the ball, teammates and opponents
 * placed at random around it, everyone on the game skills; the passer looks around, kicks toward a target
 * as in a game, and the drill watches who gets the ball (csrc/src/drills.cpp, docs/pass-dt.md). */
typedef struct tp_drill_def {
    tp_params params;
    uint64_t seed;
    int32_t n_mates_min, n_mates_max;   /* teammates besides the passer, 0..10 (default 1..5) */
    int32_t n_opps_min, n_opps_max;     /* opponents, 0..11, one of them may be a goalie (default 1..6) */
    float region_min[2], region_max[2]; /* m, team frame: the passer is placed uniformly in this box */
    float radius;                       /* m: others are placed within this distance of the passer (25) */
    int32_t n_targets;                  /* kick targets to choose from, 1..TP_MAX_TARGETS */
    float targets[TP_MAX_TARGETS][2];   /* m, team frame */
    int32_t target_mode;                /* 0: a random kick target; 1: a random teammate 50%, a kick target 50% */
    int32_t warmup_cycles;              /* cycles of looking before the kick, 0..100 (10: the passer looks
                                           left, ahead, right and behind; memories start blank) */
    int32_t reach_radius_x100;          /* success when the ball gets this close to a point target, cm */
    int32_t pressure_percent;           /* in this share of drills one opponent presses the passer: it stands
                                           1.5..4.5 m away, facing it, as possession starts in a game (20) */
    int32_t max_cycles;                 /* a drill gives up this many cycles after the kick, 10..10000 (120) */
    int32_t goal_label;                 /* the kick at the opponent goal, as the label sees it: 0 = a shot
                                           (success: a goal, a teammate's ball or our restart); 1 = a pass
                                           to the goal's centre (kicked to stop there; success also when
                                           the ball comes within reach_radius of it) */
} tp_drill_def;

/* The paper's labels (section 4): success, the ball reaches its destination or a teammate gets it; failure,
 * an opponent gets it. A drill in which neither happens is a miss (training leaves misses out). Which of
 * these a drill's end (tp_drill_end) gives is in the end list's comments and docs/pass-dt.md. */
#define TP_DRILL_LABEL_LIST(X)             \
    X(TP_DRILL_FAILURE, 0, "failure")      \
    X(TP_DRILL_SUCCESS, 1, "success")      \
    X(TP_DRILL_MISS, 2, "miss")

typedef enum tp_drill_label {
#define TP_X_(name, value, text) name = value,
    TP_DRILL_LABEL_LIST(TP_X_)
#undef TP_X_
} tp_drill_label;

/* How a drill ended: the first of these after the kick (drills.cpp run_drill). X(name, value, text). */
#define TP_DRILL_END_LIST(X)                                                                            \
    X(TP_DRILL_END_TEAMMATE, 0, "teammate")   /* success: a teammate (not the passer) got it */         \
    X(TP_DRILL_END_TARGET, 1, "target")       /* success: it came within reach_radius of the target */  \
    X(TP_DRILL_END_GOAL, 2, "goal")           /* success: the passer's team scored */                    \
    X(TP_DRILL_END_RESTART_OURS, 3, "restart_ours")     /* success: out, the passer's team restarts */  \
    X(TP_DRILL_END_OPPONENT, 4, "opponent")   /* failure: an opponent got it */                          \
    X(TP_DRILL_END_RESTART_THEIRS, 5, "restart_theirs") /* failure: out, a catch or offside: theirs */   \
    X(TP_DRILL_END_OWN_GOAL, 6, "own_goal")   /* failure: the opponents scored */                        \
    X(TP_DRILL_END_PASSER, 7, "passer")       /* miss: the passer got it back, nobody else had it */    \
    X(TP_DRILL_END_NOBODY, 8, "nobody")       /* miss: none of these within max_cycles */

typedef enum tp_drill_end {
#define TP_X_(name, value, text) name = value,
    TP_DRILL_END_LIST(TP_X_)
#undef TP_X_
} tp_drill_end;

/* Every enum of the ABI, for the enum table: X(enum type, its list). tp_sizeof_kind is the struct table's
 * order (tp_struct_info_get(TP_SIZEOF_STATE) describes tp_state). */
#define TP_ENUM_LIST(X)                        \
    X(tp_limit, TP_LIMIT_LIST)                 \
    X(tp_status, TP_STATUS_LIST)               \
    X(tp_preset, TP_PRESET_LIST)               \
    X(tp_team_kind, TP_TEAM_KIND_LIST)         \
    X(tp_view_mode, TP_VIEW_MODE_LIST)         \
    X(tp_mode, TP_MODE_LIST)                   \
    X(tp_command_kind, TP_COMMAND_KIND_LIST)   \
    X(tp_event_kind, TP_EVENT_KIND_LIST)       \
    X(tp_kick_bits, TP_KICK_BITS_LIST)         \
    X(tp_run_reason, TP_RUN_REASON_LIST)       \
    X(tp_outcome_case, TP_OUTCOME_CASE_LIST)   \
    X(tp_drill_label, TP_DRILL_LABEL_LIST)     \
    X(tp_drill_end, TP_DRILL_END_LIST)         \
    X(tp_phase, TP_PHASE_LIST)

TP_API tp_status tp_drill_def_default(tp_drill_def *def, int32_t preset);
/* Runs n drills numbered first..first+n-1 (drill k's randomness depends only on seed and k).
 * attrs: [n][TP_NUM_PASS_ATTRS]; labels: [n] tp_drill_label; heur: [n]; cycles: [n] cycles from the kick
 * to the end; ends: [n] tp_drill_end; any of heur, cycles and ends may be null. err gets the reason on
 * failure. */
TP_API tp_status tp_drills_run(const tp_drill_def *def, int64_t first, int32_t n, float *attrs,
                               int32_t *labels, float *heur, int32_t *cycles, int32_t *ends,
                               char *err, size_t err_len);

/* ------------------------------------------------------------------------------------------------ */
/* The benchmark floors: Box2D loops with the match's bodies, units and step settings, one step a
 * cycle, no rules. Each returns its wall time and a hash of the final positions.
 * tp_bench_floor: 22 players, the ball and the four goal posts; every player dashes at random each cycle
 * (a random draw, pulled back at the pitch's edge, decayed), the ball is kicked at random every 20 cycles
 * and put back on the centre spot when it leaves the pitch.
 * tp_bench_floor_bare: 22 players and the ball only; each cycle every body's velocity is written (each
 * body circles its start point, no random draws), Box2D steps, and every position is read back: the
 * least any soccer server on Box2D pays for these bodies. */
TP_API tp_status tp_bench_floor(const tp_params *params, int32_t cycles, uint64_t seed, double *seconds,
                                uint64_t *hash);
TP_API tp_status tp_bench_floor_bare(const tp_params *params, int32_t cycles, uint64_t seed, double *seconds,
                                     uint64_t *hash);
/* Box2D's own profiling timers (b2Timer, the figures of b2World::GetProfile, which the core never reads),
 * for the whole process: off (0, the default) or on (1; TP_ERR_RANGE otherwise). The core's definitions
 * of b2Timer replace Box2D's where the dynamic linker lets a loading library's symbols stand in for a
 * shared library's own (ELF interposition: Linux); off, they read no clock. *interposed (may be NULL) is
 * set to 1 when Box2D's calls reach them, 0 when Box2D keeps its own timers (then the switch changes
 * nothing). Games are the same either way; only their speed differs. */
TP_API tp_status tp_box2d_timers(int32_t on, int32_t *interposed);
/* Seconds of a monotonic clock, for benchmarks. */
TP_API double tp_clock_seconds(void);

/* ------------------------------------------------------------------------------------------------ */
/* A game on the real RoboCup soccer server (rcssserver 19, protocol version 15, synch mode): the same
 * players as the core's, as the server's clients (one UDP socket each, in this process), self-localised
 * from the flags and lines they see. The same decision protocol as tp_match_run / tp_match_decide; the
 * cycle is the server's. The server itself is another process (tpot/rcss.py starts it). A failure of the
 * server (gone, hanging, a malformed message, parameters that differ from the preset) leaves the game
 * failed: every later call returns TP_ERR_STATE with the reason in tp_rcss_last_error. */
typedef struct tp_rcss tp_rcss;
#define TP_RCSS_ANY_SIDE 4  /* sides: one team (def->team[0], name_left) on the side the server gives it (an external process's team) */
#define TP_RCSS_TRIVIAL 8   /* or'ed into sides: clients that only answer every think with (turn 1) (tools/bench.py rcss) */

/* Connects the players of the teams in sides (1 left = team 0, 2 right = team 1, 3 both) to host:port
 * (IPv4) under the team names (1..15 letters, digits, '_', '-'), and checks the server's parameters
 * against def->params. timeout_ms: how long a silent server is waited for (100..600000). netns: null, or
 * the network namespace the server runs in (/proc/PID/ns/net): the clients' sockets are made there. */
TP_API tp_status tp_rcss_create(const tp_match_def *def, const char *host, int32_t port, int32_t sides,
                                const char *name_left, const char *name_right, int32_t timeout_ms,
                                const char *netns, tp_rcss **out, char *err, size_t err_len);
TP_API void tp_rcss_destroy(tp_rcss *game);                     /* (bye) from every client; null is fine */
TP_API const char *tp_rcss_last_error(const tp_rcss *game);     /* "" after success */
TP_API tp_status tp_rcss_run(tp_rcss *game, int32_t max_cycles, tp_run_info *info);
TP_API const tp_decision *tp_rcss_decisions(const tp_rcss *game); /* [n_decisions] pending ones */
TP_API tp_status tp_rcss_decide(tp_rcss *game, int32_t n, const int32_t *actions, const int32_t *feature_values);
TP_API tp_status tp_rcss_pass_attrs(tp_rcss *game, int32_t k, float *out, int32_t capacity);
TP_API tp_status tp_rcss_set_pass_model(tp_rcss *game, int32_t team, const tp_pass_model_node *nodes, int32_t n_nodes);
TP_API tp_status tp_rcss_outcomes(tp_rcss *game, tp_outcome *buf, int32_t capacity, int32_t *n_out);
/* A copy of one player's world model (field frame: rcssserver's, y toward the bottom touch line). */
TP_API tp_status tp_rcss_world_model(const tp_rcss *game, int32_t player, tp_world_model *out);
/* The score as the referee called it, and the server's clock. */
TP_API tp_status tp_rcss_score(const tp_rcss *game, int32_t *left, int32_t *right, int32_t *cycle);
/* The preset's parameters as rcssserver's configuration: which 0 = server.conf, 1 = player.conf. Writes
 * up to len bytes (NUL included) and the bytes needed in *needed; TP_ERR_ARG (message in err) where
 * rcssserver cannot express a parameter. */
TP_API tp_status tp_rcss_conf(const tp_params *params, int32_t which, char *buf, size_t len, size_t *needed,
                              char *err, size_t err_len);
/* Parses one message as the bridge would (for tests and fuzzing): its kind (0 unknown, 1 init, 2
 * sense_body, 3 see, 4 hear, 5 think, 6 server_param, 7 player_param, ...) in *kind; TP_ERR_ARG with the
 * reason in err for a malformed one. */
TP_API tp_status tp_rcss_parse(const char *msg, size_t len, int32_t *kind, char *err, size_t err_len);

#ifdef __cplusplus
}
#endif
#endif /* TPOT_TPOT_H */
