// think.cpp -- a player's thinking each cycle: the kick in progress, the goalie's catch, the decision
// point in possession (the team policy, or the caller for an external team), restarts, and play on
// (chase the ball or hold the position); and the decisions handed to the caller.
//
// Everything here reads the player's own world model and body sense, and what the referee said.
#include <algorithm>
#include <cstring>

#include "lanes.hpp"
#include "players.hpp"

namespace tp {

namespace {
constexpr int kChaseCooldown = 10;   // cycles a passer leaves its own pass alone
constexpr int kMaxKickCycles = 6;    // a kick sequence gives up after this many kicks

// The play-on check tries a teammate at the cycles 0, step, 2 step, ... below kmax, step = max(1, kmax / 6):
// the last of them by kmax, tabulated (the division it takes was 5% of think_player's samples).
struct LastTried {
    uint8_t k[kMaxPredict + 1] = {};
    constexpr LastTried() {
        for (int kmax = 1; kmax <= kMaxPredict; ++kmax) {
            const int step = kmax / 6 > 1 ? kmax / 6 : 1;
            k[kmax] = uint8_t((kmax - 1) / step * step);
        }
    }
};
constexpr LastTried kLastTried;

// Bit k set where the estimate e[k] of a team (k < TP_TEAM_SIZE) lies within lim2 of p in squared
// distance, dist2(e[k].pos, p) <= lim2, 4 estimates at a time (lane by lane the same operations): each
// position loaded whole, four of them split into x and y lanes; the twelfth lane repeats the last one.
unsigned within(const Estimate *e, Vec2 p, float lim2) {
    static_assert(TP_TEAM_SIZE <= 12, "three vectors of 4 lanes hold a team");
    const F4 px = {p.x, p.x, p.x, p.x}, py = {p.y, p.y, p.y, p.y}, l2 = {lim2, lim2, lim2, lim2};
    unsigned bits = 0;
    for (int v = 0; v < 3; ++v) {
        F2 pos[4];
        for (int l = 0; l < 4; ++l) std::memcpy(&pos[l], &e[std::min(4 * v + l, TP_TEAM_SIZE - 1)].pos, sizeof pos[l]);
        const F4 p01 = __builtin_shufflevector(pos[0], pos[1], 0, 1, 2, 3);
        const F4 p23 = __builtin_shufflevector(pos[2], pos[3], 0, 1, 2, 3);
        const F4 dx = __builtin_shufflevector(p01, p23, 0, 2, 4, 6) - px;
        const F4 dy = __builtin_shufflevector(p01, p23, 1, 3, 5, 7) - py;
        bits |= lane_bits(dx * dx + dy * dy <= l2) << (4 * v);
    }
    return bits & ((1u << TP_TEAM_SIZE) - 1);
}
}  // namespace

void Players::fill_decision(int i, tp_decision &d) {
    const int t = team_of(i);
    const TeamRuntime &T = team[t];
    const WorldModel &w = brain[i].wm;
    std::memset(&d, 0, sizeof d);
    d.player = i;
    d.team = t;
    d.position = i % TP_TEAM_SIZE;
    d.cycle = now.cycle;
    d.mode = now.play_mode;
    d.n_targets = T.sheet.def.n_targets;
    Vec2 s = to_team(t, w.self_pos), b = to_team(t, w.ball.pos), bv = to_team(t, w.ball.vel);
    d.self_pos[0] = s.x; d.self_pos[1] = s.y;
    d.self_body = norm_deg(w.self_body + (now.attack_sign[t] > 0 ? 0.0f : 180.0f));
    d.self_stamina = brain[i].body.stamina;
    d.ball_pos[0] = b.x; d.ball_pos[1] = b.y;
    d.ball_vel[0] = bv.x; d.ball_vel[1] = bv.y;
    d.ball_conf = conf(w.ball.seen);
    for (int k = 0; k < TP_TEAM_SIZE; ++k) {
        const Estimate &m = w.player[t * TP_TEAM_SIZE + k], &o = w.player[(1 - t) * TP_TEAM_SIZE + k];
        Vec2 mp = to_team(t, m.pos), op = to_team(t, o.pos);
        d.mate_pos[k][0] = mp.x; d.mate_pos[k][1] = mp.y; d.mate_conf[k] = conf(m.seen);
        d.opp_pos[k][0] = op.x; d.opp_pos[k][1] = op.y; d.opp_conf[k] = conf(o.seen);
    }
    const int n = T.sheet.def.n_targets;
    Vec2 q[TP_MAX_TARGETS];
    for (int a = 0; a < n; ++a) {
        q[a] = Vec2(T.sheet.def.targets[a][0], T.sheet.def.targets[a][1]);
        d.target_pos[a][0] = q[a].x; d.target_pos[a][1] = q[a].y;
        d.dt_success[a] = -1.0f;
    }
    heur_index_all(i, b, q, n, d.heur);
    if (!T.pass_model.empty()) {
        float attrs[TP_MAX_TARGETS][TP_NUM_PASS_ATTRS];
        pass_attributes_all(i, q, n, attrs[0]);
        for (int a = 0; a < n; ++a) d.dt_success[a] = pass_model_eval(t, attrs[a]);
    }
}

void Players::think_player(int i, tp_command &cmd) {
    Brain &b = brain[i];
    WorldModel &w = b.wm;
    const int t = team_of(i);
    TeamRuntime &T = team[t];
    const int mode = now.play_mode;
    tp_command c{};
    cmd = c;
    if (mode == TP_MODE_TIME_OVER) return;
    const bool goalie = i == T.sheet.goalie_player;
    const bool ball_fresh = w.ball.seen >= 0 && now.cycle - w.ball.seen <= kActAge;
    const bool kick_now = may_kick(now.play_mode, now.mode_team, t) && wm_kickable(i);
    if (ball_fresh) b.search_sign = 0;

    if (b.kicking) {
        if (kick_now && !b.one_kick && b.kick_cycles < kMaxKickCycles) {
            c = kick_skill(i);
            b.kick_cycles += 1;
            cmd = c;
            cmd.neck = neck_toward(i, c);
            return;
        }
        b.kicking = false;
    }
    // A goalie catches what it can inside its penalty area (not its own kick), before playing it.
    if (goalie && mode == TP_MODE_PLAY_ON && b.body.catch_ban == 0 && w.ball.seen >= 0 && now.cycle - w.ball.seen <= 2 &&
        !(T.last_kicker == i && now.cycle - T.last_kick_cycle < kChaseCooldown) &&
        pitch.in_own_penalty_area(P, to_team(t, w.self_pos)) && dist(w.ball.pos, w.self_pos) <= 0.9f * P.catchable_area_l) {
        c.kind = TP_CMD_CATCH;
        c.b = norm_deg(angle_deg(w.ball.pos - w.self_pos) - w.self_body);
        cmd = c;
        return;
    }
    if (!kick_now) b.hold_cycles = 0;
    // A contested ball (an opponent can reach it within a cycle) is first turned away from that opponent,
    // for up to hold_contested cycles; the decision comes once the player has room (or time is up). A
    // decision already handed to the caller is carried out as it would have been in the core.
    if (kick_now && mode == TP_MODE_PLAY_ON && !b.pending && b.hold_cycles < P.hold_contested) {
        const int o = contesting_opponent(i);
        if (o >= 0) {
            b.hold_cycles += 1;
            c = hold_ball(i, o);
            cmd = c;
            cmd.neck = neck_toward(i, c);
            return;
        }
    }
    if (kick_now) {
        // Possession starts: a decision point.
        int action = -1, feature = 0;
        Vec2 target;
        float speed = 0;
        bool dribble = false;
        if (T.sheet.def.kind == TP_TEAM_EXTERNAL) {
            if (b.answer < 0) {
                if (!b.pending) {
                    const uint64_t t0 = clock_ns();
                    fill_decision(i, decisions[n_pending++]);
                    decision_ns += clock_ns() - t0;
                    b.pending = true;
                }
                return;
            }
            action = b.answer;
            feature = b.answer_feature;
            b.answer = -1;
            b.pending = false;
            target = Vec2(T.sheet.def.targets[action][0], T.sheet.def.targets[action][1]);
            speed = kick_speed_for(dist(target, to_team(t, w.ball.pos)));
        } else {
            const KickChoice k = team_policy(T.sheet.def.kind)(*this, i);
            action = k.action;
            target = k.target;
            speed = k.speed;
            dribble = k.dribble;
        }
        // A kick at the opponents' goal is a shot (plan_kick: full power, at the side away from their goalie).
        const KickPlan plan = plan_kick(i, target);
        if (plan.shot) {
            target = plan.aim;
            speed = plan.speed;
        }
        b.hold_cycles = 0;
        if (T.sheet.def.record_outcomes) open_record(i, action, feature);
        decided[n_decided++] = Decided{i, action};
        start_kick(i, to_field(t, target), speed);
        b.kick_info = (plan.shot ? TP_KICK_SHOT : 0) | (dribble ? TP_KICK_DRIBBLE : 0);
        c = kick_skill(i);
        b.kick_cycles = 1;
        if (!dribble) {  // "I passed": teammates hear it from the next cycle on, whatever their order
            T.said_kicker = i;
            T.said_kick_cycle = now.cycle;
        }
        cmd = c;
        cmd.neck = neck_toward(i, c);
        return;
    }

    if (mode == TP_MODE_GOAL || mode == TP_MODE_BEFORE_KICK_OFF || mode == TP_MODE_KICK_OFF) {
        bool taker = mode == TP_MODE_KICK_OFF && now.mode_team == t && ball_fresh &&
                     dist(w.self_pos, w.ball.pos) < 5.0f;
        if (taker) c = go_to(i, w.ball.pos, pitch.kickable_area - 0.5f, chase_power(i), true);
        else {
            int kicking = mode == TP_MODE_KICK_OFF ? now.mode_team
                        : mode == TP_MODE_GOAL ? 1 - now.mode_team : (now.half - 1) % 2;
            const unsigned on_pitch = on_pitch_mask(t);
            if (T.spots_cycle != now.cycle || T.spots_kicking != (t == kicking) || T.spots_on_pitch != on_pitch) {
                T.sheet.kick_off_spots(t == kicking, on_pitch, now.cycle, P, T.spots);
                T.spots_cycle = now.cycle;
                T.spots_kicking = t == kicking;
                T.spots_on_pitch = on_pitch;
            }
            c = go_to(i, to_field(t, T.spots[i % TP_TEAM_SIZE]), 1.0f, positioning_power(i), true);
        }
    } else if (!ball_fresh) {
        // Search: turn a view's width at a time, starting toward where the ball was last believed to be
        // and keeping that sense of rotation until it is found.
        if (b.search_sign == 0)
            b.search_sign = norm_deg(angle_deg(w.ball.pos - w.self_pos) - w.self_body) >= 0 ? 1 : -1;
        c.kind = TP_CMD_TURN;
        float width = 2.0f * view.half_angle[T.sheet.def.view_mode];
        c.a = clampf(float(b.search_sign) * width * (1.0f + P.inertia_moment * w.self_vel.len()),
                     P.moment_min, P.moment_max);
        cmd = c;  // the neck stays where it is: the body sweeps
        return;
    } else if (is_restart(mode) && now.mode_team != t) {
        c = goalie ? goalie_play(i, false) : go_to(i, home_position(i), P.home_tolerance, positioning_power(i), true);
    } else if (is_restart(mode)) {
        // Our restart: the teammate nearest the ball (by this player's world model) takes it.
        int taker = -1;
        float best = 1e18f;
        Vec2 bt = to_team(t, w.ball.pos);
        bool keeper_ball = mode == TP_MODE_GOAL_KICK || (mode == TP_MODE_FREE_KICK && bt.x < -pitch.half_len + P.penalty_area_length);
        for (int k = 0; k < TP_TEAM_SIZE; ++k) {
            int j = t * TP_TEAM_SIZE + k;
            if (j == T.sheet.goalie_player && !keeper_ball) continue;
            const Estimate &e = w.player[j];
            if (e.seen < 0 || (j != i && conf(e.seen) < P.wm_min_conf)) continue;
            float d2 = dist2(e.pos, w.ball.pos);
            if (d2 < best) { best = d2; taker = j; }
        }
        if (taker == i) c = go_to(i, w.ball.pos, pitch.kickable_area - 0.5f, chase_power(i), true);
        else if (goalie) c = goalie_play(i, false);
        else c = go_to(i, home_position(i), P.home_tolerance, positioning_power(i), true);
    } else {
        // Play on: go for the ball if no teammate gets there sooner, else hold the position.
        // Teammates are judged as fresh players (their stamina is not seen), at a few cycles before k_self.
        BallPath path;
        const int k_self = own_intercept(i, path), kmax = std::min(k_self, kMaxPredict);
        bool chasing_own_pass = T.last_kicker == i && now.cycle - T.last_kick_cycle < kChaseCooldown;
        bool fastest = !chasing_own_pass;
        const float r = pitch.kickable_area * 0.8f;
        auto reaches = [&](Vec2 p, int k) { float lim = reach[k] + r; return dist2(p, path.at(k)) <= lim * lim; };
        if (fastest && kmax > 0) {   // (at kmax = 0 no cycle comes before it)
            // First the teammates who can make it by kmax at all, without a jump (most cannot: a jump on
            // each was a coin toss to the branch predictor) and 4 at a time, then what else counts for
            // those who can.
            const Vec2 bk = path.at(kmax);
            const float lk = reach[kmax] + r;
            unsigned can = within(&w.player[t * TP_TEAM_SIZE], bk, lk * lk);
            can &= ~(1u << (i - t * TP_TEAM_SIZE));
            const int kicker = T.last_kicker - t * TP_TEAM_SIZE;   // its own pass is left to others
            if (now.cycle - T.last_kick_cycle < kChaseCooldown && kicker >= 0 && kicker < TP_TEAM_SIZE)
                can &= ~(1u << kicker);
            const int step = std::max(1, kmax / 6), last = kLastTried.k[kmax];
            for (; can && fastest; can &= can - 1) {
                const int j = t * TP_TEAM_SIZE + __builtin_ctz(can);
                const Estimate &e = w.player[j];
                if (conf(e.seen) < P.wm_min_conf) continue;
                if (j == T.sheet.goalie_player) {
                    Vec2 q = to_team(t, bk);
                    if (q.x > -pitch.half_len + P.penalty_area_length || std::fabs(q.y) > P.penalty_area_width / 2) continue;
                }
                // Only a teammate that is there sooner (by one of the cycles 0, step, 2 step, ... below
                // kmax) holds this player back: on a tie both go, since two players on the ball are better
                // than two who each leave it to the other. The latest of those cycles first: a teammate
                // who makes it by one of them mostly makes it by the latest (tried from 0 up, a success
                // took 5.4 tries on average); the answer is the same in any order.
                for (int kk = last; kk >= 0; kk -= step)
                    if (reaches(e.pos, kk)) { fastest = false; break; }
            }
        }
        if (goalie) c = goalie_play(i, fastest);
        else if (fastest) c = go_to(i, path.at(std::min(k_self, kMaxPredict)), pitch.kickable_area * 0.5f, chase_power(i), true);
        else c = go_to(i, home_position(i), P.home_tolerance, positioning_power(i), true);
    }
    // Without a neck (rcss-1998: rcssserver 4.x had none, ChangeLog 5.00) a player cannot run one way and
    // watch the ball another: once its ball estimate is no longer known (wm_known_conf) and the ball is
    // outside its view cone, it turns to look instead of dashing on or standing.
    if (P.neck_max - P.neck_min < 1.0f && (c.kind == TP_CMD_DASH || c.kind == TP_CMD_NONE) && w.ball.seen >= 0 &&
        conf(w.ball.seen) < P.wm_known_conf) {
        float ang = norm_deg(angle_deg(w.ball.pos - w.self_pos) - w.self_body);
        if (std::fabs(ang) > view.half_angle[T.sheet.def.view_mode]) {
            c = tp_command{};
            c.kind = TP_CMD_TURN;
            c.a = clampf(ang * (1.0f + P.inertia_moment * w.self_vel.len()), P.moment_min, P.moment_max);
        }
    }
    // The neck straight into cmd, and c to neck_toward by value: written into c in memory, it made the
    // copy of c that followed wait for it (a 16-byte load cannot take narrower stores still on their
    // way; perf: 6% of think_player).
    cmd = c;
    cmd.neck = neck_toward(i, c);
}

// Messages said while thinking are heard once every player has thought.
void Players::deliver_messages() {
    for (TeamRuntime &T : team) {
        if (T.said_kicker < 0) continue;
        T.last_kicker = T.said_kicker;
        T.last_kick_cycle = T.said_kick_cycle;
        T.said_kicker = -1;
    }
}

bool Players::think(tp_command *cmd) {
    n_decided = 0;
    if (n_resume > 0) {
        for (int k = 0; k < n_resume; ++k) think_player(resume_players[k], cmd[resume_players[k]]);
        n_resume = 0;
        deliver_messages();
        return true;
    }
    n_pending = 0;
    // This cycle's half of the switching team's formation (TeamSheet::formation_point): home_position's.
    for (TeamRuntime &T : team) {
        const int interval = T.sheet.def.switch_interval_cycles > 0 ? T.sheet.def.switch_interval_cycles : P.half_cycles;
        T.formation_half = T.sheet.def.kind == TP_TEAM_SWITCHING && (now.cycle / interval) % 2 != 0;
    }
    for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
        if (!brain[i].on_pitch) continue;
        int kind = team[team_of(i)].sheet.def.kind;
        if (kind == TP_TEAM_COMMANDS) continue;
        if (kind == TP_TEAM_IDLE) { cmd[i] = tp_command{}; continue; }
        think_player(i, cmd[i]);
    }
    deliver_messages();
    return n_pending == 0;
}

bool Players::answer(int n, const int32_t *actions, const int32_t *features, char *err, size_t err_len) {
    auto fail = [&](auto... a) { fmt(err, err_len, a...); return false; };
    if (n != n_pending) return fail("%d decisions are pending, but %d answers were given", n_pending, n);
    if (n == 0) return true;
    if (!actions) return fail("actions is null");
    for (int k = 0; k < n; ++k) {
        const tp_decision &d = decisions[k];
        if (actions[k] < 0 || actions[k] >= d.n_targets)
            return fail("decision %d (player %d): action %d outside 0..%d", k, d.player, actions[k], d.n_targets - 1);
    }
    decide(n, actions, features);
    return true;
}

void Players::decide(int n, const int32_t *actions, const int32_t *features) {
    for (int k = 0; k < n; ++k) {
        Brain &b = brain[decisions[k].player];
        b.answer = actions[k];
        b.answer_feature = features ? features[k] : 0;
        resume_players[k] = decisions[k].player;
    }
    n_resume = n;
    n_pending = 0;
}

// The drills' kick: player i kicks toward a team-frame target as it would in a game (a shot at the
// opponent goal), and has told its teammates "I passed".
KickPlan Players::order_kick(int i, Vec2 target) {
    const int t = team_of(i);
    const KickPlan kick = plan_kick(i, target);
    start_kick(i, kick.aim, kick.speed);
    brain[i].kick_info = kick.shot ? TP_KICK_SHOT : 0;
    team[t].last_kicker = i;
    team[t].last_kick_cycle = now.cycle;
    return kick;
}

}  // namespace tp
