// outcomes.cpp -- the action-outcome records behind the reward (tp_outcome): opened at a decision,
// sampled and closed from what the acting player itself observes, or closed by what the referee calls.
#include "players.hpp"

namespace tp {

void Players::open_record(int i, int action, int feature) {
    Brain &b = brain[i];
    const int t = team_of(i);
    if (b.record.open) close_record(i, TP_OUTCOME_RETURN, -1, -1, Vec2(), now.cycle);
    OpenRecord &r = b.record;
    std::memset(&r.rec, 0, sizeof r.rec);
    r.open = true;
    r.left = false;
    r.x_sum = 0;
    r.next_sample = now.cycle + team[t].sheet.def.sample_cycles;
    r.rec.player = i;
    r.rec.team = t;
    r.rec.position = i % TP_TEAM_SIZE;
    r.rec.action = action;
    r.rec.feature_value = feature;
    r.rec.t = now.cycle;
    r.rec.restart_mode = -1;
    r.rec.restart_ours = -1;
    r.rec.x_t = to_team(t, b.wm.ball.pos).x;
}

// Closes player i's record at `cycle`; out_team: where the ball left the pitch (case 1), team frame.
void Players::close_record(int i, int outcome_case, int restart_mode, int restart_ours, Vec2 out_team, int cycle) {
    OpenRecord &r = brain[i].record;
    if (!r.open) return;
    r.rec.outcome_case = outcome_case;
    r.rec.duration = cycle - r.rec.t;
    r.rec.x_avg = r.rec.n_samples > 0 ? float(r.x_sum / r.rec.n_samples) : r.rec.x_t;
    r.rec.restart_mode = restart_mode;
    r.rec.restart_ours = restart_ours;
    Vec2 o = outcome_case == TP_OUTCOME_OUT ? out_team : Vec2();
    r.rec.out_x = o.x;
    r.rec.out_y = o.y;
    outcomes.push_back(r.rec);
    r.open = false;
}

// A referee's call closes every open record: the ball went out (case 1) or the half ended (cut).
void Players::close_all_records(const RefereeCall &call, int outcome_case) {
    for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
        if (!brain[i].record.open) continue;
        const int t = team_of(i);
        int ours = outcome_case == TP_OUTCOME_OUT ? int(call.team == t) : -1;
        close_record(i, outcome_case, call.mode, ours, call.at * float(call.attack_sign[t]), call.cycle);
    }
}

// After every cycle's perception: sample the ball's x for open records, and close those whose ball came
// back to the player (case 2) or whose window t_lim has passed (case 3).
void Players::update_records() {
    for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
        OpenRecord &r = brain[i].record;
        if (!r.open) continue;
        const WorldModel &w = brain[i].wm;
        if (now.cycle >= r.next_sample) {
            if (conf(w.ball.seen) >= P.wm_known_conf) {
                r.x_sum += to_team(team_of(i), w.ball.pos).x;
                r.rec.n_samples += 1;
            }
            r.next_sample += team[team_of(i)].sheet.def.sample_cycles;
        }
        bool has_ball = wm_kickable(i);
        if (!r.left) {
            if (!has_ball) r.left = true;
        } else if (has_ball) {
            close_record(i, TP_OUTCOME_RETURN, -1, -1, Vec2(), now.cycle);
            continue;
        }
        if (now.cycle - r.rec.t >= team[team_of(i)].sheet.def.t_lim_cycles) close_record(i, TP_OUTCOME_TLIM, -1, -1, Vec2(), now.cycle);
    }
}


}  // namespace tp
