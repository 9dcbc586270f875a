// server_params.cpp -- a preset's parameters (params.inc, the one source) as rcssserver's configuration,
// and the check of what the server reports against them. One table: each row names the core's
// parameter, the server's, and how the value is written. What rcssserver cannot express at all (its
// fixed pitch, its goal posts, the change of ends...) is listed in docs/fidelity.md, "The real server".
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "rcss.hpp"

namespace tp {
namespace rcss {

namespace {

enum Conv { kSame, kUnlimited, kSeconds, kSimStep };
constexpr double kUnlimitedValue = 1000.0;   // a limit no ball or player reaches (core: 0 = unlimited)

struct Row {
    const char *core, *server;
    int file;        // 0 server.conf (server::), 1 player.conf (player::)
    Conv conv;
    double (*get)(const tp_params &);
};

#define TP_GET(name) [](const tp_params &p) { return double(p.name); }
const Row kRows[] = {
    {"goal_width", "goal_width", 0, kSame, TP_GET(goal_width)},
    {"corner_kick_margin", "ckick_margin", 0, kSame, TP_GET(corner_kick_margin)},
    {"ball_size", "ball_size", 0, kSame, TP_GET(ball_size)},
    {"ball_decay", "ball_decay", 0, kSame, TP_GET(ball_decay)},
    {"ball_rand", "ball_rand", 0, kSame, TP_GET(ball_rand)},
    {"ball_speed_max", "ball_speed_max", 0, kUnlimited, TP_GET(ball_speed_max)},
    {"ball_accel_max", "ball_accel_max", 0, kUnlimited, TP_GET(ball_accel_max)},
    {"ball_mass", "ball_weight", 0, kSame, TP_GET(ball_mass)},
    {"player_size", "player_size", 0, kSame, TP_GET(player_size)},
    {"player_decay", "player_decay", 0, kSame, TP_GET(player_decay)},
    {"player_rand", "player_rand", 0, kSame, TP_GET(player_rand)},
    {"player_speed_max", "player_speed_max", 0, kUnlimited, TP_GET(player_speed_max)},
    {"player_accel_max", "player_accel_max", 0, kUnlimited, TP_GET(player_accel_max)},
    {"player_mass", "player_weight", 0, kSame, TP_GET(player_mass)},
    {"dash_power_rate", "dash_power_rate", 0, kSame, TP_GET(dash_power_rate)},
    {"kick_power_rate", "kick_power_rate", 0, kSame, TP_GET(kick_power_rate)},
    {"kickable_margin", "kickable_margin", 0, kSame, TP_GET(kickable_margin)},
    {"kick_rand", "kick_rand", 0, kSame, TP_GET(kick_rand)},
    {"power_min", "minpower", 0, kSame, TP_GET(power_min)},
    {"power_min", "min_dash_power", 0, kSame, TP_GET(power_min)},
    {"power_max", "maxpower", 0, kSame, TP_GET(power_max)},
    {"power_max", "max_dash_power", 0, kSame, TP_GET(power_max)},
    {"moment_min", "minmoment", 0, kSame, TP_GET(moment_min)},
    {"moment_max", "maxmoment", 0, kSame, TP_GET(moment_max)},
    {"neck_moment_min", "minneckmoment", 0, kSame, TP_GET(neck_moment_min)},
    {"neck_moment_max", "maxneckmoment", 0, kSame, TP_GET(neck_moment_max)},
    {"neck_min", "minneckang", 0, kSame, TP_GET(neck_min)},
    {"neck_max", "maxneckang", 0, kSame, TP_GET(neck_max)},
    {"inertia_moment", "inertia_moment", 0, kSame, TP_GET(inertia_moment)},
    {"stamina_max", "stamina_max", 0, kSame, TP_GET(stamina_max)},
    {"stamina_inc_max", "stamina_inc_max", 0, kSame, TP_GET(stamina_inc_max)},
    {"recover_dec_thr", "recover_dec_thr", 0, kSame, TP_GET(recover_dec_thr)},
    {"recover_dec", "recover_dec", 0, kSame, TP_GET(recover_dec)},
    {"recover_min", "recover_min", 0, kSame, TP_GET(recover_min)},
    {"effort_dec_thr", "effort_dec_thr", 0, kSame, TP_GET(effort_dec_thr)},
    {"effort_dec", "effort_dec", 0, kSame, TP_GET(effort_dec)},
    {"effort_min", "effort_min", 0, kSame, TP_GET(effort_min)},
    {"effort_inc_thr", "effort_inc_thr", 0, kSame, TP_GET(effort_inc_thr)},
    {"effort_inc", "effort_inc", 0, kSame, TP_GET(effort_inc)},
    {"effort_max", "effort_init", 0, kSame, TP_GET(effort_max)},
    {"catchable_area_l", "catchable_area_l", 0, kSame, TP_GET(catchable_area_l)},
    {"catchable_area_w", "catchable_area_w", 0, kSame, TP_GET(catchable_area_w)},
    {"catch_ban_cycles", "catch_ban_cycle", 0, kSame, TP_GET(catch_ban_cycles)},
    {"catch_probability", "catch_probability", 0, kSame, TP_GET(catch_probability)},
    {"half_cycles", "half_time", 0, kSeconds, TP_GET(half_cycles)},
    {"halves", "nr_normal_halfs", 0, kSame, TP_GET(halves)},
    {"drop_ball_cycles", "drop_ball_time", 0, kSame, TP_GET(drop_ball_cycles)},
    {"offside", "use_offside", 0, kSame, TP_GET(offside)},
    {"cycle_ms", "simulator_step", 0, kSimStep, TP_GET(cycle_ms)},
    {"sight_interval_ms", "send_step", 0, kSimStep, TP_GET(sight_interval_ms)},
    {"visible_angle", "visible_angle", 0, kSame, TP_GET(visible_angle)},
    {"visible_distance", "visible_distance", 0, kSame, TP_GET(visible_distance)},
    {"quantize_step", "quantize_step", 0, kSame, TP_GET(quantize_step)},
};
#undef TP_GET

// The core's parameters that rcssserver fixes (its pitch and areas): a league that changes one cannot
// play on it.
struct Fixed {
    const char *core;
    double (*get)(const tp_params &);
    double value;
};
#define TP_GET(name) [](const tp_params &p) { return double(p.name); }
const Fixed kFixed[] = {
    {"pitch_length", TP_GET(pitch_length), 105.0},
    {"pitch_width", TP_GET(pitch_width), 68.0},
    {"penalty_area_length", TP_GET(penalty_area_length), 16.5},
    {"penalty_area_width", TP_GET(penalty_area_width), 40.32},
    {"goal_area_length", TP_GET(goal_area_length), 5.5},
    {"goal_area_width", TP_GET(goal_area_width), 18.32},
    {"pitch_margin", TP_GET(pitch_margin), 5.0},
    {"clear_distance", TP_GET(clear_distance), 9.15},
    {"after_goal_cycles", TP_GET(after_goal_cycles), 50.0},
};
#undef TP_GET

bool server_value(const tp_params &P, const Row &r, double &v, char *why, size_t n) {
    const double x = r.get(P);
    switch (r.conv) {
    case kSame: v = x; return true;
    case kUnlimited: v = x > 0 ? x : kUnlimitedValue; return true;
    case kSimStep:
        v = x;
        if (x != std::floor(x)) { fmt(why, n, "%s = %g ms: rcssserver's %s is whole milliseconds", r.core, x, r.server); return false; }
        return true;
    case kSeconds: {
        const double s = x * double(P.cycle_ms) / 1000.0;
        if (std::fabs(s - std::round(s)) > 1e-9) {
            fmt(why, n, "%s = %g cycles: rcssserver's half_time is whole seconds (%g ms a cycle)", r.core, x, double(P.cycle_ms));
            return false;
        }
        v = std::round(s);
        return true;
    }
    }
    return false;
}

bool same(double a, double b) { return std::fabs(a - b) <= 1e-5 * std::max(1.0, std::fabs(a)); }

}  // namespace

bool conf_text(const tp_params &P, int which, std::string &out, char *why, size_t n) {
    out.clear();
    for (const Fixed &f : kFixed)
        if (!same(f.get(P), f.value)) {
            fmt(why, n, "%s = %g: rcssserver fixes it at %g", f.core, f.get(P), f.value);
            return false;
        }
    char line[160];
    if (which == 1) {
        // One player type, the default one, built from the server's parameters: homogeneous teams.
        out += "player::player_types = 1\nplayer::pt_max = 1\nplayer::subs_max = 0\n";
        return true;
    }
    for (const Row &r : kRows) {
        double v;
        if (!server_value(P, r, v, why, n)) return false;
        std::snprintf(line, sizeof line, "server::%s = %.7g\n", r.server, v);
        out += line;
    }
    // What the core does not have: no stamina capacity, no extra stamina, backward dashes at full rate
    // (the core's dash is the same in every direction), no wind, no tackles' fouls and cards, and neither
    // the free-kick-fault rule (a restart's taker touching the ball again) nor the back-pass rule.
    out += "server::stamina_capacity = -1\nserver::extra_stamina = 0\nserver::back_dash_rate = 1\n"
           "server::wind_none = true\nserver::wind_force = 0\nserver::wind_rand = 0\n"
           "server::foul_detect_probability = 0\nserver::red_card_probability = 0\n"
           "server::free_kick_faults = false\nserver::back_passes = false\n";
    return true;
}

bool check_params(const tp_params &P, const ParamList &server, const ParamList &player, char *why, size_t n) {
    for (const Row &r : kRows) {
        const ParamList &list = r.file == 0 ? server : player;
        const std::string *got = list.find(r.server);
        double want;
        if (!server_value(P, r, want, why, n)) return false;
        if (!got) {
            fmt(why, n, "the server did not report %s (the preset's %s = %g)", r.server, r.core, want);
            return false;
        }
        char *e = nullptr;
        const double v = std::strtod(got->c_str(), &e);
        if (e == got->c_str() || !same(v, want)) {
            fmt(why, n, "parameter %s: the server has %s = %s, the preset %s = %.7g", r.core, r.server, got->c_str(),
                r.core, want);
            return false;
        }
    }
    const std::string *types = player.find("player_types");
    if (!types || std::strtod(types->c_str(), nullptr) != 1.0) {
        fmt(why, n, "the server has player_types = %s, the bridge needs 1 (homogeneous players)", types ? types->c_str() : "?");
        return false;
    }
    return true;
}

}  // namespace rcss
}  // namespace tp
