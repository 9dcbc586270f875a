// abi_tables.cpp -- the ABI describes itself: its enum items, its structs and their fields.
//
// The enum items come from the X-macro lists of tpot.h. A struct's fields are listed here once each,
// with their units; the compiler supplies every field's offset, size, element type and shape, and a
// static_assert per struct checks that the listed fields fill it exactly (no struct that crosses the
// ABI has implicit padding), so a field added to a struct without its line here does not build.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "tpot/tpot.h"

namespace {

// ---- enums --------------------------------------------------------------------------------------

struct EnumItem {
    const char *constant, *name;
    int32_t value;
};
struct EnumGroup {
    const char *type;
    const EnumItem *items;
    int32_t n;
};

#define TP_ITEM_(constant, value, text) {#constant, text, int32_t(value)},
#define TP_ENUM_(type, LIST) const EnumItem k_##type[] = {LIST(TP_ITEM_)};
TP_ENUM_LIST(TP_ENUM_)
#undef TP_ENUM_
#undef TP_ITEM_

const EnumGroup kEnums[] = {
#define TP_ENUM_(type, LIST) {#type, k_##type, int32_t(sizeof k_##type / sizeof k_##type[0])},
    TP_ENUM_LIST(TP_ENUM_)
#undef TP_ENUM_
};

constexpr int32_t enum_item_count() {
    int32_t n = 0;
#define TP_ENUM_(type, LIST) n += int32_t(sizeof k_##type / sizeof k_##type[0]);
    TP_ENUM_LIST(TP_ENUM_)
#undef TP_ENUM_
    return n;
}

// ---- structs and fields -------------------------------------------------------------------------

template <class T> struct TypeName;
#define TP_TYPE_(T, text) template <> struct TypeName<T> { static constexpr const char *value = text; };
TP_TYPE_(float, "f32")
TP_TYPE_(double, "f64")
TP_TYPE_(int16_t, "i16")
TP_TYPE_(int32_t, "i32")
TP_TYPE_(uint64_t, "u64")
TP_TYPE_(const char *, "str")
TP_TYPE_(tp_params, "tp_params")
TP_TYPE_(tp_team_def, "tp_team_def")
#undef TP_TYPE_

template <class S, class M>
constexpr const char *type_of(M S::*) {
    return TypeName<std::remove_all_extents_t<M>>::value;
}
template <class S, class M>
constexpr int32_t extent_of(M S::*, int dim) {
    return dim == 0 ? int32_t(std::extent_v<M, 0>) : int32_t(std::extent_v<M, 1>);
}

// The fields of each struct in declaration order, F(struct, field, unit); tp_params' are params.inc.
#define TP_FIELDS_tp_team_def(F)                                                                           \
    F(tp_team_def, kind, "") F(tp_team_def, goalie, "") F(tp_team_def, n_targets, "")                      \
    F(tp_team_def, view_mode, "") F(tp_team_def, switch_interval_cycles, "cycles")                         \
    F(tp_team_def, record_outcomes, "") F(tp_team_def, perfect_vision, "") F(tp_team_def, active, "")      \
    F(tp_team_def, t_lim_cycles, "cycles") F(tp_team_def, sample_cycles, "cycles")                         \
    F(tp_team_def, formation, "m") F(tp_team_def, targets, "m") F(tp_team_def, shoot_range, "m")             \
    F(tp_team_def, heur_threshold, "") F(tp_team_def, pass_choice, "")

#define TP_FIELDS_tp_match_def(F)                                                                          \
    F(tp_match_def, params, "") F(tp_match_def, team, "") F(tp_match_def, seed, "")                        \
    F(tp_match_def, record, "") F(tp_match_def, start_before_kick_off, "")

#define TP_FIELDS_tp_state(F)                                                                              \
    F(tp_state, player_pos, "m") F(tp_state, player_vel, "m/cycle") F(tp_state, player_body, "deg")        \
    F(tp_state, player_neck, "deg") F(tp_state, player_stamina, "") F(tp_state, player_effort, "")         \
    F(tp_state, player_recovery, "") F(tp_state, ball_pos, "m") F(tp_state, ball_vel, "m/cycle")           \
    F(tp_state, player_active, "") F(tp_state, player_kicked, "") F(tp_state, cycle, "cycles")             \
    F(tp_state, half, "") F(tp_state, play_mode, "") F(tp_state, mode_team, "")                            \
    F(tp_state, mode_cycles, "cycles") F(tp_state, score, "goals") F(tp_state, attack_sign, "")            \
    F(tp_state, last_touch, "") F(tp_state, game_over, "") F(tp_state, substeps, "")

#define TP_FIELDS_tp_command(F)                                                                            \
    F(tp_command, kind, "") F(tp_command, a, "") F(tp_command, b, "") F(tp_command, neck, "deg")

#define TP_FIELDS_tp_event(F)                                                                              \
    F(tp_event, cycle, "cycles") F(tp_event, kind, "") F(tp_event, team, "") F(tp_event, player, "")       \
    F(tp_event, mode, "") F(tp_event, x, "m") F(tp_event, y, "m") F(tp_event, a, "") F(tp_event, b, "")   \
    F(tp_event, speed, "m/cycle") F(tp_event, info, "")

#define TP_FIELDS_tp_counters(F)                                                                           \
    F(tp_counters, cycles_by_mode, "cycles") F(tp_counters, player_speed, "player-cycles")                 \
    F(tp_counters, nearest_cycles, "cycles") F(tp_counters, nearest_dash, "cycles")                        \
    F(tp_counters, nearest_reduced_dash, "cycles") F(tp_counters, catch_commands, "")                      \
    F(tp_counters, box2d_cycles, "cycles")

#define TP_FIELDS_tp_timers(F) F(tp_timers, seconds, "s")

#define TP_FIELDS_tp_run_info(F)                                                                           \
    F(tp_run_info, reason, "") F(tp_run_info, cycles_run, "cycles") F(tp_run_info, n_decisions, "")        \
    F(tp_run_info, n_outcomes, "")

#define TP_FIELDS_tp_decision(F)                                                                           \
    F(tp_decision, player, "") F(tp_decision, team, "") F(tp_decision, position, "")                       \
    F(tp_decision, cycle, "cycles") F(tp_decision, mode, "") F(tp_decision, n_targets, "")                 \
    F(tp_decision, self_pos, "m") F(tp_decision, self_body, "deg") F(tp_decision, self_stamina, "")        \
    F(tp_decision, ball_pos, "m") F(tp_decision, ball_vel, "m/cycle") F(tp_decision, ball_conf, "")        \
    F(tp_decision, mate_pos, "m") F(tp_decision, mate_conf, "") F(tp_decision, opp_pos, "m")               \
    F(tp_decision, opp_conf, "") F(tp_decision, target_pos, "m") F(tp_decision, heur, "")                  \
    F(tp_decision, dt_success, "")

#define TP_FIELDS_tp_outcome(F)                                                                            \
    F(tp_outcome, player, "") F(tp_outcome, team, "") F(tp_outcome, position, "") F(tp_outcome, action, "") \
    F(tp_outcome, feature_value, "") F(tp_outcome, outcome_case, "") F(tp_outcome, t, "cycles")            \
    F(tp_outcome, duration, "cycles") F(tp_outcome, restart_mode, "") F(tp_outcome, restart_ours, "")      \
    F(tp_outcome, n_samples, "") F(tp_outcome, x_t, "m") F(tp_outcome, x_avg, "m") F(tp_outcome, out_x, "m") \
    F(tp_outcome, out_y, "m")

#define TP_FIELDS_tp_frame(F)                                                                              \
    F(tp_frame, cycle, "cycles") F(tp_frame, play_mode, "") F(tp_frame, mode_team, "")                     \
    F(tp_frame, score, "goals") F(tp_frame, ball, "cm") F(tp_frame, pos, "cm") F(tp_frame, body, "deg")    \
    F(tp_frame, neck, "deg") F(tp_frame, stamina, "") F(tp_frame, flags, "") F(tp_frame, reserved, "")

#define TP_FIELDS_tp_world_model(F)                                                                        \
    F(tp_world_model, self_pos, "m") F(tp_world_model, self_body, "deg") F(tp_world_model, self_neck, "deg") \
    F(tp_world_model, ball_pos, "m") F(tp_world_model, ball_vel, "m/cycle") F(tp_world_model, ball_conf, "") \
    F(tp_world_model, ball_seen_cycle, "cycles") F(tp_world_model, player_pos, "m")                        \
    F(tp_world_model, player_conf, "") F(tp_world_model, player_seen_cycle, "cycles")                      \
    F(tp_world_model, sights, "")

#define TP_FIELDS_tp_drill_def(F)                                                                          \
    F(tp_drill_def, params, "") F(tp_drill_def, seed, "") F(tp_drill_def, n_mates_min, "")                 \
    F(tp_drill_def, n_mates_max, "") F(tp_drill_def, n_opps_min, "") F(tp_drill_def, n_opps_max, "")       \
    F(tp_drill_def, region_min, "m") F(tp_drill_def, region_max, "m") F(tp_drill_def, radius, "m")         \
    F(tp_drill_def, n_targets, "") F(tp_drill_def, targets, "m") F(tp_drill_def, target_mode, "")          \
    F(tp_drill_def, warmup_cycles, "cycles") F(tp_drill_def, reach_radius_x100, "cm")                      \
    F(tp_drill_def, pressure_percent, "%") F(tp_drill_def, max_cycles, "cycles") F(tp_drill_def, goal_label, "")

#define TP_FIELDS_tp_pass_model_node(F)                                                                    \
    F(tp_pass_model_node, feature, "") F(tp_pass_model_node, left, "") F(tp_pass_model_node, right, "")    \
    F(tp_pass_model_node, threshold, "") F(tp_pass_model_node, p_success, "")

#define TP_FIELDS_tp_param_info(F)                                                                         \
    F(tp_param_info, name, "") F(tp_param_info, unit, "") F(tp_param_info, doc, "")                        \
    F(tp_param_info, type, "") F(tp_param_info, offset, "bytes") F(tp_param_info, min, "")                 \
    F(tp_param_info, max, "") F(tp_param_info, preset_default, "")

#define TP_FIELDS_tp_enum_item(F)                                                                          \
    F(tp_enum_item, type, "") F(tp_enum_item, constant, "") F(tp_enum_item, name, "")                      \
    F(tp_enum_item, value, "") F(tp_enum_item, reserved, "")

#define TP_FIELDS_tp_struct_info(F)                                                                        \
    F(tp_struct_info, name, "") F(tp_struct_info, size, "bytes") F(tp_struct_info, align, "bytes")         \
    F(tp_struct_info, first_field, "") F(tp_struct_info, n_fields, "")

#define TP_FIELDS_tp_field_info(F)                                                                         \
    F(tp_field_info, owner, "") F(tp_field_info, name, "") F(tp_field_info, type, "")                      \
    F(tp_field_info, unit, "") F(tp_field_info, offset, "bytes") F(tp_field_info, size, "bytes")           \
    F(tp_field_info, shape, "")

#define TP_FIELD_(S, f, unit)                                                                              \
    {#S, #f, type_of(&S::f), unit, int32_t(offsetof(S, f)), int32_t(sizeof(S::f)),                       \
     {extent_of(&S::f, 0), extent_of(&S::f, 1)}},

const tp_field_info kFields[] = {
#define TP_PARAM(type, name, d98, d19, lo, hi, unit, doc) TP_FIELD_(tp_params, name, unit)
#include "tpot/params.inc"
#undef TP_PARAM
#define TP_STRUCT_(kind, value, S) TP_STRUCT_FIELDS_(S)
#define TP_STRUCT_FIELDS_(S) TP_FIELDS_##S(TP_FIELD_)
#define TP_FIELDS_tp_params(F)
    TP_STRUCT_LIST(TP_STRUCT_)
#undef TP_FIELDS_tp_params
#undef TP_STRUCT_FIELDS_
#undef TP_STRUCT_
};

// The listed fields of each struct fill it: each starts where the one before ends (rounded up to its
// alignment), and the last ends where the struct does (rounded up to the struct's alignment).
struct Span {
    size_t offset, size, align;  // size 0: the end of the list
};
constexpr size_t align_up(size_t n, size_t a) { return (n + a - 1) / a * a; }
constexpr bool tiles(const Span *f, size_t size, size_t align) {
    size_t end = 0;
    for (; f->size; ++f) {
        if (f->offset != align_up(end, f->align)) return false;
        end = f->offset + f->size;
    }
    return align_up(end, align) == size;
}
#define TP_SPAN_(S, f, unit) Span{offsetof(S, f), sizeof(S::f), alignof(std::remove_all_extents_t<decltype(S::f)>)},
constexpr Span kParamSpans[] = {
#define TP_PARAM(type, name, d98, d19, lo, hi, unit, doc) TP_SPAN_(tp_params, name, unit)
#include "tpot/params.inc"
#undef TP_PARAM
    Span{0, 0, 0}};
static_assert(tiles(kParamSpans, sizeof(tp_params), alignof(tp_params)), "tp_params and params.inc disagree");
#define TP_FIELDS_tp_params(F)
#define TP_CHECK_(kind, value, S)                                                                          \
    constexpr Span kSpans_##S[] = {TP_FIELDS_##S(TP_SPAN_) Span{0, 0, 0}};                                 \
    static_assert(std::is_same_v<S, tp_params> || tiles(kSpans_##S, sizeof(S), alignof(S)),                \
                  #S " has a field that abi_tables.cpp does not list");
TP_STRUCT_LIST(TP_CHECK_)
#undef TP_CHECK_
#undef TP_FIELDS_tp_params
#undef TP_SPAN_

constexpr int32_t kFieldCount = int32_t(sizeof kFields / sizeof kFields[0]);

struct StructRow {
    const char *name;
    int32_t size, align;
};
const StructRow kStructs[] = {
#define TP_STRUCT_(kind, value, S) {#S, int32_t(sizeof(S)), int32_t(alignof(S))},
    TP_STRUCT_LIST(TP_STRUCT_)
#undef TP_STRUCT_
};
constexpr int32_t kStructCount = int32_t(sizeof kStructs / sizeof kStructs[0]);

}  // namespace

extern "C" {

TP_API const char *tp_status_name(tp_status s) {
    switch (s) {
#define TP_X_(name, value, summary) case name: return #name;
        TP_STATUS_LIST(TP_X_)
#undef TP_X_
    }
    return "TP_UNKNOWN";
}

TP_API const char *tp_status_message(tp_status s) {
    switch (s) {
#define TP_X_(name, value, summary) case name: return summary;
        TP_STATUS_LIST(TP_X_)
#undef TP_X_
    }
    return "unknown status";
}

TP_API const char *tp_mode_name(int32_t mode) {
    switch (mode) {
#define TP_X_(name, value, text) case value: return text;
        TP_MODE_LIST(TP_X_)
#undef TP_X_
    }
    return "unknown";
}

TP_API size_t tp_sizeof(int32_t which) {
    return which >= 0 && which < kStructCount ? size_t(kStructs[which].size) : 0;
}

TP_API int32_t tp_enum_item_count(void) { return enum_item_count(); }

TP_API tp_status tp_enum_item_get(int32_t index, tp_enum_item *out) {
    if (!out) return TP_ERR_NULL;
    if (index < 0) return TP_ERR_RANGE;
    for (const EnumGroup &g : kEnums) {
        if (index < g.n) {
            *out = tp_enum_item{g.type, g.items[index].constant, g.items[index].name, g.items[index].value, 0};
            return TP_OK;
        }
        index -= g.n;
    }
    return TP_ERR_RANGE;
}

TP_API int32_t tp_struct_count(void) { return kStructCount; }

TP_API tp_status tp_struct_info_get(int32_t index, tp_struct_info *out) {
    if (!out) return TP_ERR_NULL;
    if (index < 0 || index >= kStructCount) return TP_ERR_RANGE;
    const StructRow &s = kStructs[index];
    int32_t first = -1, n = 0;
    for (int32_t k = 0; k < kFieldCount; ++k) {
        if (std::strcmp(kFields[k].owner, s.name) == 0) {
            if (first < 0) first = k;
            ++n;
        }
    }
    *out = tp_struct_info{s.name, s.size, s.align, first, n};
    return TP_OK;
}

TP_API int32_t tp_field_count(void) { return kFieldCount; }

TP_API tp_status tp_field_info_get(int32_t index, tp_field_info *out) {
    if (!out) return TP_ERR_NULL;
    if (index < 0 || index >= kFieldCount) return TP_ERR_RANGE;
    *out = kFields[index];
    return TP_OK;
}

}  // extern "C"
