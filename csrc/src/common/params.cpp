// params.cpp -- the parameter table of params.inc: defaults per preset, ranges, validation.
#include "params.hpp"

#include <cstddef>

namespace tp {
namespace {

struct Entry {
    const char *name, *unit, *doc;
    int32_t type;
    int32_t offset;
    double lo, hi, d98, d19;
};

#define TP_PARAM_CODE_F 'f'
#define TP_PARAM_CODE_I 'i'
const Entry kTable[] = {
#define TP_PARAM(type, name, d98, d19, lo, hi, unit, doc) \
    {#name, unit, doc, TP_PARAM_CODE_##type, int32_t(offsetof(tp_params, name)), double(lo), double(hi), double(d98), double(d19)},
#include "tpot/params.inc"
#undef TP_PARAM
};
constexpr int kCount = int(sizeof kTable / sizeof kTable[0]);

double get(const tp_params &p, const Entry &e) {
    auto base = reinterpret_cast<const char *>(&p) + e.offset;
    if (e.type == 'f') { float v; std::memcpy(&v, base, 4); return v; }
    int32_t v; std::memcpy(&v, base, 4); return v;
}

void set(tp_params &p, const Entry &e, double v) {
    auto base = reinterpret_cast<char *>(&p) + e.offset;
    if (e.type == 'f') { float f = float(v); std::memcpy(base, &f, 4); }
    else { int32_t i = int32_t(v); std::memcpy(base, &i, 4); }
}

}  // namespace

int param_count() { return kCount; }

bool param_info(int i, tp_param_info *out) {
    if (i < 0 || i >= kCount || !out) return false;
    const Entry &e = kTable[i];
    *out = tp_param_info{e.name, e.unit, e.doc, e.type, e.offset, e.lo, e.hi, {e.d98, e.d19}};
    return true;
}

void params_default(tp_params &p, int preset) {
    std::memset(&p, 0, sizeof p);
    for (const Entry &e : kTable) set(p, e, preset == TP_PRESET_RCSS19 ? e.d19 : e.d98);
}

bool params_validate(const tp_params &p, char *err, size_t n) {
    for (const Entry &e : kTable) {
        double v = get(p, e);
        if (!std::isfinite(v)) {
            fmt(err, n, "parameter %s is not a finite number", e.name);
            return false;
        }
        if (v < e.lo || v > e.hi) {
            fmt(err, n, "parameter %s = %g is outside [%g, %g]%s%s", e.name, v, e.lo, e.hi,
                e.unit[0] ? " " : "", e.unit);
            return false;
        }
    }
    struct Rule { bool ok; const char *what; };
    const Rule rules[] = {
        {p.goal_width < p.pitch_width, "goal_width must be smaller than pitch_width"},
        {p.penalty_area_width <= p.pitch_width, "penalty_area_width must not exceed pitch_width"},
        {p.penalty_area_length * 2 < p.pitch_length, "the penalty areas must not overlap (penalty_area_length)"},
        {p.goal_area_width <= p.penalty_area_width, "goal_area_width must not exceed penalty_area_width"},
        {p.goal_area_length <= p.penalty_area_length, "goal_area_length must not exceed penalty_area_length"},
        {p.power_min < p.power_max, "power_min must be smaller than power_max"},
        {p.neck_min <= p.neck_max, "neck_min must not exceed neck_max"},
        {p.unum_far_length <= p.unum_too_far_length, "unum_far_length must not exceed unum_too_far_length"},
        {p.team_far_length <= p.team_too_far_length, "team_far_length must not exceed team_too_far_length"},
        {p.effort_min <= p.effort_max, "effort_min must not exceed effort_max"},
        {p.corner_kick_margin * 2 < p.pitch_width, "corner_kick_margin is too large for the pitch"},
        {p.sight_interval_ms >= p.cycle_ms * 0.25f, "sight_interval_ms must be at least a quarter of cycle_ms"},
    };
    for (const Rule &r : rules) {
        if (!r.ok) { fmt(err, n, "%s", r.what); return false; }
    }
    return true;
}

}  // namespace tp
