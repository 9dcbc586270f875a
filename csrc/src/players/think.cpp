// brain.cpp -- the players: formation, skills, team policies, decision points, action outcomes.
//
// Everything here reads the player's own world model (Brain::wm), never the true state.
#include <algorithm>

#include "features.hpp"
#include "match.hpp"

namespace tp {

namespace {
constexpr int kChaseCooldown = 10;   // cycles a passer leaves its own pass alone
constexpr int kActAge = 30;          // an estimate older than this many cycles is not acted upon
constexpr int kMaxKickCycles = 6;    // a kick sequence gives up after this many kicks
}  // namespace

// Stamina management. Below recover_dec_thr of its stamina a player's recovery falls for the rest of
// the half, below effort_dec_thr its dashes weaken until the stamina is back above effort_inc_thr: a
// dash that would take the stamina under a floor shrinks to what the player recovers per cycle. Chasing
// the ball stays clear of both thresholds; positioning keeps a reserve halfway up to effort_inc_thr.
static float sustainable_power(const Match &m, int i, float want, bool chasing) {
    const tp_params &P = m.P;
    float low = std::max(P.recover_dec_thr, P.effort_dec_thr);
    float thr = chasing ? low : 0.5f * (low + std::max(low, P.effort_inc_thr));
    float floor = thr * P.stamina_max + P.power_max;
    float s = m.st.player_stamina[i];
    if (s - want >= floor) return want;
    return std::min(want, m.st.player_recovery[i] * P.stamina_inc_max);
}

static float positioning_power(const Match &m, int i) { return sustainable_power(m, i, m.P.power_max, false); }
static float chase_power(const Match &m, int i) { return sustainable_power(m, i, m.P.power_max, true); }

// How fast this player can run now, relative to a fresh one: its effort times the share of a full dash
// its stamina management allows.
static float own_pace(const Match &m, int i) {
    return m.st.player_effort[i] / std::max(1e-3f, m.P.effort_max) * chase_power(m, i) / m.P.power_max;
}

// The ball's predicted path from this player's estimate under ball decay, path.at(k) = p0 + v0 G_k with
// the geometric sums G_k = (1 - decay^k) / (1 - decay) tabulated at init. own_intercept returns the first
// k at which the ball is within 0.8 of the kickable area of where the player can be by then, or
// kMaxPredict + 1. Since the ball covers at most |v0| G_k and the player reach_k, cycles that fail
// dist(player, p0) <= |v0| G_k + reach_k pace + r cannot be it: a binary search skips them.
int Match::own_intercept(int i, BallPath &path) const {
    const WorldModel &w = brain[i].wm;
    const float r = kickable_area * 0.8f, pace = own_pace(*this, i);
    path = BallPath{w.ball.pos, w.ball.vel, geom};
    const float d0 = dist(w.self_pos, w.ball.pos), speed = w.ball.vel.len();
    int lo = 0, hi = kMaxPredict + 1;   // the first k that passes the necessary condition
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        if (d0 <= speed * geom[mid] + reach[mid] * pace + r) hi = mid; else lo = mid + 1;
    }
    for (int k = lo; k <= kMaxPredict; ++k) {
        float lim = reach[k] * pace + r;
        if (dist2(w.self_pos, path.at(k)) <= lim * lim) return k;
    }
    return kMaxPredict + 1;
}

bool Match::wm_kickable(int i) const {
    const WorldModel &w = brain[i].wm;
    if (w.ball.seen < 0 || st.cycle - w.ball.seen > 3) return false;
    float r = kickable_area - 0.05f;
    return dist2(w.self_pos, w.ball.pos) <= r * r;
}

// The speed a kick needs for the ball to stop d metres away under ball decay (d = v0 / (1 - decay)),
// within what one kick can give.
float Match::kick_speed_for(float d) const { return capped_kick_speed(d * (1.0f - P.ball_decay)); }

// A pass to a teammate arrives with pass_end_speed left: v0 = v_end + d (1 - decay).
float Match::pass_speed_for(float d) const {
    return capped_kick_speed(P.pass_end_speed + d * (1.0f - P.ball_decay));
}

float Match::capped_kick_speed(float v) const {
    float vmax = P.power_max * P.kick_power_rate;
    if (P.ball_speed_max > 0) vmax = std::min(vmax, P.ball_speed_max);
    return std::min(v, vmax);
}

// A formation position in the team frame; the switching team squeezes the whole formation's width into
// one half of the pitch, and changes that half every switch interval (default: each half).
Vec2 Match::formation_point(int t, int f) const {
    const TeamRuntime &T = team[t];
    Vec2 base(T.def.formation[f][0], T.def.formation[f][1]);
    if (T.def.kind == TP_TEAM_SWITCHING && f != T.def.goalie) {
        int interval = T.def.switch_interval_cycles > 0 ? T.def.switch_interval_cycles : P.half_cycles;
        float side = (st.cycle / interval) % 2 == 0 ? 1.0f : -1.0f;
        base.y = side * (2.0f + (base.y + half_wid) * (half_wid - 4.0f) / (2.0f * half_wid));
    }
    return base;
}

Vec2 Match::home_position(int i) const {
    const int t = team_of(i), f = i % TP_TEAM_SIZE;
    const TeamRuntime &T = team[t];
    const WorldModel &w = brain[i].wm;
    if (i == T.goalie_player) return to_field(t, Vec2(-half_len + 1.5f, 0));
    Vec2 base = formation_point(t, f);
    const bool sw = T.def.kind == TP_TEAM_SWITCHING;
    Vec2 b = w.ball.seen >= 0 ? to_team(t, w.ball.pos) : Vec2();
    Vec2 h(base.x + P.formation_shift_x * b.x, base.y + (sw ? 0.0f : P.formation_shift_y * b.y));
    // Outfield players do not retreat into their own goal area, nor wait on the opponents' goal line.
    h.x = clampf(h.x, -half_len + P.penalty_area_length * 0.6f, half_len - P.penalty_area_length * 0.5f);
    h.y = clampf(h.y, -half_wid + 1.0f, half_wid - 1.0f);
    return to_field(t, h);
}

tp_command Match::go_to(int i, Vec2 target, float tol, float power, bool face_ball) {
    const WorldModel &w = brain[i].wm;
    tp_command c{};
    Vec2 d = target - w.self_pos;
    float dd = d.len();
    float speed = w.self_vel.len();
    if (dd <= tol) {
        if (face_ball && w.ball.seen >= 0) {
            float ang = norm_deg(angle_deg(w.ball.pos - w.self_pos) - w.self_body);
            if (std::fabs(ang) > 30.0f) {
                c.kind = TP_CMD_TURN;
                c.a = clampf(ang * (1.0f + P.inertia_moment * speed), P.moment_min, P.moment_max);
            }
        }
        return c;
    }
    float ang = norm_deg(angle_deg(d) - w.self_body);
    float tol_ang = std::max(12.0f, fast_atan2_deg(tol, dd));
    if (std::fabs(ang) > tol_ang) {
        c.kind = TP_CMD_TURN;
        c.a = clampf(ang * (1.0f + P.inertia_moment * speed), P.moment_min, P.moment_max);
        return c;
    }
    // Dash no harder than needed to arrive: the acceleration that covers the rest in one cycle.
    float need = (dd - 0.5f * tol) / std::max(1e-4f, P.dash_power_rate * st.player_effort[i]);
    c.kind = TP_CMD_DASH;
    c.a = clampf(std::min(power, need), 0.0f, P.power_max);
    return c;
}


tp_command Match::intercept(int i, int &k_out) {
    BallPath path;
    int k = own_intercept(i, path);
    k_out = k;
    Vec2 target = path.at(std::min(k, kMaxPredict));
    return go_to(i, target, kickable_area * 0.5f, chase_power(*this, i), true);
}

void Match::start_kick(int i, Vec2 target, float speed) {
    Brain &b = brain[i];
    b.kicking = true;
    b.kick_cycles = 0;
    b.kick_target = target;
    b.kick_speed = speed;
}

// Kick the ball toward kick_target so that it leaves with kick_speed. When the straight path runs
// through the kicker's own body, the ball is first kicked around the body; when one kick cannot reach
// the wanted velocity, the sideways error is cancelled first and the rest goes along the line, and the
// next cycle kicks again while the ball is still kickable.
tp_command Match::kick_skill(int i) {
    Brain &b = brain[i];
    WorldModel &w = b.wm;
    tp_command c{};
    const Vec2 S = w.self_pos, B = w.ball.pos, Vb = w.ball.vel;
    const float body = w.self_body;
    Vec2 to = b.kick_target - B;
    float tl = to.len();
    Vec2 u = tl > 1e-4f ? to * (1.0f / tl) : polar(1.0f, body);
    Vec2 v_des = u * b.kick_speed;
    // Does the line from the ball run through the body?
    Vec2 sb = S - B;
    float along = sb.dot(u);
    float body_r = P.player_size + P.ball_size + 0.05f;
    if (along > 0 && (sb - u * along).len2() < body_r * body_r) {
        float phi_b = angle_deg(B - S), phi_t = angle_deg(u);
        float phi_q = phi_b + clampf(norm_deg(phi_t - phi_b), -90.0f, 90.0f);
        Vec2 Q = S + polar(P.player_size + P.ball_size + 0.5f * P.kickable_margin, phi_q);
        v_des = Q - B;
    }
    Vec2 rel = B - S;
    float d = rel.len();
    float gap = std::max(0.0f, d - P.player_size - P.ball_size);
    float dir_diff = d > 0 ? std::fabs(norm_deg(angle_deg(rel) - body)) : 0.0f;
    float factor = std::max(0.0f, 1.0f - 0.25f * dir_diff / 180.0f - 0.25f * gap / P.kickable_margin);
    float eff_max = P.power_max * P.kick_power_rate * factor;
    if (eff_max <= 1e-6f) return c;
    Vec2 a = v_des - Vb;
    float al = a.len();
    if (al > eff_max) {
        Vec2 ud = v_des.len2() > 1e-8f ? v_des * (1.0f / v_des.len()) : u;
        Vec2 perp = Vb - ud * Vb.dot(ud);
        float pl = perp.len();
        if (pl >= eff_max) a = -perp * (eff_max / pl);
        else a = -perp + ud * std::sqrt(eff_max * eff_max - pl * pl);
        al = eff_max;
    }
    c.kind = TP_CMD_KICK;
    c.a = clampf(al / (P.kick_power_rate * factor), 0.0f, P.power_max);
    c.b = norm_deg(angle_deg(a) - body);
    w.ball.vel = Vb + a;  // what the kicker expects the ball to do
    return c;
}

tp_command Match::goalie_play(int i, bool fastest) {
    const int t = team_of(i);
    const WorldModel &w = brain[i].wm;
    Vec2 b = to_team(t, w.ball.pos);
    bool in_area = b.x <= -half_len + P.penalty_area_length && std::fabs(b.y) <= P.penalty_area_width / 2;
    if (fastest && in_area) {
        int k;
        return intercept(i, k);
    }
    // Stand on the line from the goal centre to the ball, a little out of the goal.
    Vec2 g(-half_len, 0);
    Vec2 gb = b - g;
    float l = gb.len();
    float out = clampf(l * 0.15f, 1.0f, P.goal_area_length);
    Vec2 p = l > 1e-3f ? g + gb * (out / l) : Vec2(-half_len + 1.0f, 0);
    p.y = clampf(p.y, -P.goal_width / 2, P.goal_width / 2);
    return go_to(i, to_field(t, p), 0.8f, positioning_power(*this, i), true);
}

float Match::neck_toward(int i, const tp_command &c) {
    const WorldModel &w = brain[i].wm;
    float body_after = w.self_body;
    if (c.kind == TP_CMD_TURN) body_after += c.a / (1.0f + P.inertia_moment * w.self_vel.len());
    float desired;
    if (w.ball.seen >= 0 && st.cycle - w.ball.seen <= kActAge) {
        desired = norm_deg(angle_deg(w.ball.pos - w.self_pos) - body_after);
    } else {
        desired = float((st.cycle / 2) % 3 - 1) * P.neck_max;  // sweep left, ahead, right
    }
    desired = clampf(desired, P.neck_min, P.neck_max);
    float m = clampf(desired - w.self_neck, P.neck_moment_min, P.neck_moment_max);
    return std::fabs(m) < 0.5f ? 0.0f : m;
}

void Match::choose_native(int i, int &action, Vec2 &target, float &speed, bool &dribble) {
    const int t = team_of(i), f = i % TP_TEAM_SIZE;
    const TeamRuntime &T = team[t];
    const WorldModel &w = brain[i].wm;
    const Vec2 S = to_team(t, w.self_pos), B = to_team(t, w.ball.pos);
    action = -1;
    switch (T.def.kind) {
    case TP_TEAM_RANDOM:
        action = rng_team[t].below(T.def.n_targets);
        break;
    case TP_TEAM_FORWARD: {
        float best_x = -1e9f, best_h = -1.0f;
        int best_any = 0;
        for (int a = 0; a < T.def.n_targets; ++a) {
            Vec2 q(T.def.targets[a][0], T.def.targets[a][1]);
            float h = heur_index(i, B, q);
            if (h >= 0.5f && q.x > best_x) { best_x = q.x; action = a; }
            if (h > best_h) { best_h = h; best_any = a; }
        }
        if (action < 0) action = best_any;
        break;
    }
    case TP_TEAM_SWITCHING: {
        int interval = T.def.switch_interval_cycles > 0 ? T.def.switch_interval_cycles : P.half_cycles;
        float side = (st.cycle / interval) % 2 == 0 ? 1.0f : -1.0f;
        const Vec2 goal(half_len, 0);
        const int line = T.line[f];
        if (dist(S, goal) <= P.shoot_range) {
            target = goal;
            speed = P.power_max * P.kick_power_rate;
            return;
        }
        if (line == 3) {  // a forward out of range dribbles up its side
            target = Vec2(std::min(S.x + 8.0f, half_len - 2.0f),
                          side * clampf(std::fabs(S.y), 4.0f, half_wid - 4.0f));
            speed = kick_speed_for(4.0f);
            dribble = true;  // the kicker chases its own ball
            return;
        }
        // Pass up the side: the most advanced teammate ahead whose pass line is clear.
        int best = -1;
        float best_x = -1e9f;
        bool best_clear = false;
        for (int k = 0; k < TP_TEAM_SIZE; ++k) {
            int j = t * TP_TEAM_SIZE + k;
            if (j == i || j == T.goalie_player) continue;
            const Estimate &e = w.player[j];
            if (conf(e.seen) < P.wm_min_conf) continue;
            Vec2 q = to_team(t, e.pos);
            float dq = dist(q, S);
            if (q.x < S.x + 4.0f || dq > 40.0f) continue;
            bool clear = heur_index(i, B, q) >= 0.5f;
            if ((clear && !best_clear) || (clear == best_clear && q.x > best_x)) {
                best = j; best_x = q.x; best_clear = clear;
            }
        }
        if (best >= 0) {
            Vec2 q = to_team(t, w.player[best].pos) + Vec2(1.5f, 0);
            target = q;
            speed = pass_speed_for(dist(q, B));
        } else {
            target = Vec2(std::min(S.x + 25.0f, half_len - 10.0f), side * std::min(20.0f, half_wid - 4.0f));
            speed = kick_speed_for(dist(target, B));
        }
        return;
    }
    default:
        action = 0;
        break;
    }
    target = Vec2(T.def.targets[action][0], T.def.targets[action][1]);
    speed = kick_speed_for(dist(target, B));
}

void Match::fill_decision(int i, tp_decision &d) {
    const int t = team_of(i);
    const TeamRuntime &T = team[t];
    const WorldModel &w = brain[i].wm;
    std::memset(&d, 0, sizeof d);
    d.player = i;
    d.team = t;
    d.position = i % TP_TEAM_SIZE;
    d.cycle = st.cycle;
    d.mode = st.play_mode;
    d.n_targets = T.def.n_targets;
    Vec2 s = to_team(t, w.self_pos), b = to_team(t, w.ball.pos), bv = to_team(t, w.ball.vel);
    d.self_pos[0] = s.x; d.self_pos[1] = s.y;
    d.self_body = norm_deg(w.self_body + (st.attack_sign[t] > 0 ? 0.0f : 180.0f));
    d.self_stamina = st.player_stamina[i];
    d.ball_pos[0] = b.x; d.ball_pos[1] = b.y;
    d.ball_vel[0] = bv.x; d.ball_vel[1] = bv.y;
    d.ball_conf = conf(w.ball.seen);
    for (int k = 0; k < TP_TEAM_SIZE; ++k) {
        const Estimate &m = w.player[t * TP_TEAM_SIZE + k], &o = w.player[(1 - t) * TP_TEAM_SIZE + k];
        Vec2 mp = to_team(t, m.pos), op = to_team(t, o.pos);
        d.mate_pos[k][0] = mp.x; d.mate_pos[k][1] = mp.y; d.mate_conf[k] = conf(m.seen);
        d.opp_pos[k][0] = op.x; d.opp_pos[k][1] = op.y; d.opp_conf[k] = conf(o.seen);
    }
    float attrs[TP_NUM_PASS_ATTRS];
    for (int a = 0; a < T.def.n_targets; ++a) {
        Vec2 q(T.def.targets[a][0], T.def.targets[a][1]);
        d.target_pos[a][0] = q.x; d.target_pos[a][1] = q.y;
        d.heur[a] = heur_index(i, b, q);
        if (!T.pass_model.empty()) {
            pass_attributes(i, q, attrs);
            d.dt_success[a] = pass_model_eval(t, attrs);
        } else {
            d.dt_success[a] = -1.0f;
        }
    }
}

void Match::open_record(int i, int action, int feature) {
    Brain &b = brain[i];
    const int t = team_of(i);
    if (b.record.open) close_record(i, TP_OUTCOME_RETURN, -1, -1, Vec2());
    OpenRecord &r = b.record;
    std::memset(&r.rec, 0, sizeof r.rec);
    r.open = true;
    r.left = false;
    r.x_sum = 0;
    r.next_sample = st.cycle + team[t].def.sample_cycles;
    r.rec.player = i;
    r.rec.team = t;
    r.rec.position = i % TP_TEAM_SIZE;
    r.rec.action = action;
    r.rec.feature_value = feature;
    r.rec.t = st.cycle;
    r.rec.restart_mode = -1;
    r.rec.restart_ours = -1;
    r.rec.x_t = to_team(t, b.wm.ball.pos).x;
}

void Match::close_record(int i, int outcome_case, int restart_mode, int restart_ours, Vec2 out_field) {
    OpenRecord &r = brain[i].record;
    if (!r.open) return;
    const int t = team_of(i);
    r.rec.outcome_case = outcome_case;
    r.rec.duration = st.cycle - r.rec.t;
    r.rec.x_avg = r.rec.n_samples > 0 ? float(r.x_sum / r.rec.n_samples) : r.rec.x_t;
    r.rec.restart_mode = restart_mode;
    r.rec.restart_ours = restart_ours;
    Vec2 o = outcome_case == TP_OUTCOME_OUT ? to_team(t, out_field) : Vec2();
    r.rec.out_x = o.x;
    r.rec.out_y = o.y;
    outcomes.push_back(r.rec);
    r.open = false;
}

void Match::close_all_records(int outcome_case, int restart_mode, int restart_team, Vec2 out_field) {
    for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
        if (!brain[i].record.open) continue;
        int ours = outcome_case == TP_OUTCOME_OUT ? int(restart_team == team_of(i)) : -1;
        close_record(i, outcome_case, restart_mode, ours, out_field);
    }
}

// After every cycle's perception: sample the ball's x for open records, and close those whose ball came
// back to the player (case 2) or whose window t_lim has passed (case 3).
void Match::update_records() {
    for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
        OpenRecord &r = brain[i].record;
        if (!r.open) continue;
        const WorldModel &w = brain[i].wm;
        if (st.cycle >= r.next_sample) {
            if (conf(w.ball.seen) >= P.wm_known_conf) {
                r.x_sum += to_team(team_of(i), w.ball.pos).x;
                r.rec.n_samples += 1;
            }
            r.next_sample += team[team_of(i)].def.sample_cycles;
        }
        bool has_ball = wm_kickable(i);
        if (!r.left) {
            if (!has_ball) r.left = true;
        } else if (has_ball) {
            close_record(i, TP_OUTCOME_RETURN, -1, -1, Vec2());
            continue;
        }
        if (st.cycle - r.rec.t >= team[team_of(i)].def.t_lim_cycles) close_record(i, TP_OUTCOME_TLIM, -1, -1, Vec2());
    }
}

void Match::think_player(int i) {
    Brain &b = brain[i];
    WorldModel &w = b.wm;
    const int t = team_of(i);
    TeamRuntime &T = team[t];
    const int mode = st.play_mode;
    tp_command c{};
    cmd[i] = c;
    if (mode == TP_MODE_TIME_OVER) return;
    const bool goalie = i == T.goalie_player;
    const bool ball_fresh = w.ball.seen >= 0 && st.cycle - w.ball.seen <= kActAge;
    const bool kick_now = may_kick(t) && wm_kickable(i);
    if (ball_fresh) b.search_sign = 0;

    if (b.kicking) {
        if (kick_now && b.kick_cycles < kMaxKickCycles) {
            c = kick_skill(i);
            b.kick_cycles += 1;
            c.neck = neck_toward(i, c);
            cmd[i] = c;
            return;
        }
        b.kicking = false;
    }
    // A goalie catches what it can inside its penalty area (not its own kick), before playing it.
    if (goalie && mode == TP_MODE_PLAY_ON && catch_ban == 0 && w.ball.seen >= 0 && st.cycle - w.ball.seen <= 2 &&
        !(T.last_kicker == i && st.cycle - T.last_kick_cycle < kChaseCooldown) &&
        in_own_penalty_area(t, w.self_pos) && dist(w.ball.pos, w.self_pos) <= 0.9f * P.catchable_area_l) {
        c.kind = TP_CMD_CATCH;
        c.b = norm_deg(angle_deg(w.ball.pos - w.self_pos) - w.self_body);
        cmd[i] = c;
        return;
    }
    if (kick_now) {
        // Possession starts: a decision point.
        int action = -1, feature = 0;
        Vec2 target;
        float speed = 0;
        bool dribble = false;
        if (T.def.kind == TP_TEAM_EXTERNAL) {
            if (b.answer < 0) {
                if (!b.pending) {
                    fill_decision(i, decisions[n_pending++]);
                    b.pending = true;
                }
                return;
            }
            action = b.answer;
            feature = b.answer_feature;
            b.answer = -1;
            b.pending = false;
            target = Vec2(T.def.targets[action][0], T.def.targets[action][1]);
            speed = kick_speed_for(dist(target, to_team(t, w.ball.pos)));
        } else {
            choose_native(i, action, target, speed, dribble);
        }
        // A kick at the opponents' goal is a shot (plan_kick: full power, at the side away from their goalie).
        const KickPlan plan = plan_kick(*this, i, target);
        if (plan.shot) {
            target = plan.aim;
            speed = plan.speed;
        }
        if (T.def.record_outcomes) open_record(i, action, feature);
        event(TP_EV_DECISION, t, i, action, bpos());
        start_kick(i, to_field(t, target), speed);
        c = kick_skill(i);
        b.kick_cycles = 1;
        if (!dribble) {  // "I passed": teammates hear it from the next cycle on, whatever their order
            T.said_kicker = i;
            T.said_kick_cycle = st.cycle;
        }
        c.neck = neck_toward(i, c);
        cmd[i] = c;
        return;
    }

    if (mode == TP_MODE_GOAL || mode == TP_MODE_BEFORE_KICK_OFF || mode == TP_MODE_KICK_OFF) {
        bool taker = mode == TP_MODE_KICK_OFF && st.mode_team == t && ball_fresh &&
                     dist(w.self_pos, w.ball.pos) < 5.0f;
        if (taker) c = go_to(i, w.ball.pos, kickable_area - 0.5f, chase_power(*this, i), true);
        else {
            int kicking = mode == TP_MODE_KICK_OFF ? st.mode_team
                        : mode == TP_MODE_GOAL ? 1 - st.mode_team : (st.half - 1) % 2;
            Vec2 spots[TP_TEAM_SIZE];
            kick_off_spots(t, kicking, spots);
            c = go_to(i, to_field(t, spots[i % TP_TEAM_SIZE]), 1.0f, positioning_power(*this, i), true);
        }
    } else if (!ball_fresh) {
        // Search: turn a view's width at a time, starting toward where the ball was last believed to be
        // and keeping that sense of rotation until it is found.
        if (b.search_sign == 0)
            b.search_sign = norm_deg(angle_deg(w.ball.pos - w.self_pos) - w.self_body) >= 0 ? 1 : -1;
        c.kind = TP_CMD_TURN;
        float width = 2.0f * view_half_angle[T.def.view_mode];
        c.a = clampf(float(b.search_sign) * width * (1.0f + P.inertia_moment * w.self_vel.len()),
                     P.moment_min, P.moment_max);
        cmd[i] = c;  // the neck stays where it is: the body sweeps
        return;
    } else if (is_restart(mode) && st.mode_team != t) {
        c = goalie ? goalie_play(i, false) : go_to(i, home_position(i), P.home_tolerance, positioning_power(*this, i), true);
    } else if (is_restart(mode)) {
        // Our restart: the teammate nearest the ball (by this player's world model) takes it.
        int taker = -1;
        float best = 1e18f;
        Vec2 bt = to_team(t, w.ball.pos);
        bool keeper_ball = mode == TP_MODE_GOAL_KICK || (mode == TP_MODE_FREE_KICK && bt.x < -half_len + P.penalty_area_length);
        for (int k = 0; k < TP_TEAM_SIZE; ++k) {
            int j = t * TP_TEAM_SIZE + k;
            if (j == T.goalie_player && !keeper_ball) continue;
            const Estimate &e = w.player[j];
            if (e.seen < 0 || (j != i && conf(e.seen) < P.wm_min_conf)) continue;
            float d2 = dist2(e.pos, w.ball.pos);
            if (d2 < best) { best = d2; taker = j; }
        }
        if (taker == i) c = go_to(i, w.ball.pos, kickable_area - 0.5f, chase_power(*this, i), true);
        else if (goalie) c = goalie_play(i, false);
        else c = go_to(i, home_position(i), P.home_tolerance, positioning_power(*this, i), true);
    } else {
        // Play on: go for the ball if no teammate gets there sooner, else hold the position.
        // Teammates are judged as fresh players (their stamina is not seen), at a few cycles before k_self.
        BallPath path;
        const int k_self = own_intercept(i, path), kmax = std::min(k_self, kMaxPredict);
        bool chasing_own_pass = T.last_kicker == i && st.cycle - T.last_kick_cycle < kChaseCooldown;
        bool fastest = !chasing_own_pass;
        const float r = kickable_area * 0.8f;
        auto reaches = [&](Vec2 p, int k) { float lim = reach[k] + r; return dist2(p, path.at(k)) <= lim * lim; };
        const int step = std::max(1, kmax / 6);
        for (int k = 0; k < TP_TEAM_SIZE && fastest; ++k) {
            int j = t * TP_TEAM_SIZE + k;
            if (j == i) continue;
            if (j == T.last_kicker && st.cycle - T.last_kick_cycle < kChaseCooldown) continue;
            const Estimate &e = w.player[j];
            if (conf(e.seen) < P.wm_min_conf) continue;
            if (!reaches(e.pos, kmax)) continue;  // cannot even make it by then
            if (j == T.goalie_player) {
                Vec2 q = to_team(t, path.at(kmax));
                if (q.x > -half_len + P.penalty_area_length || std::fabs(q.y) > P.penalty_area_width / 2) continue;
            }
            // Only a teammate that is there sooner holds this player back: on a tie both go, since two
            // players on the ball are better than two who each leave it to the other.
            for (int kk = 0; kk < kmax; kk += step)
                if (reaches(e.pos, kk)) { fastest = false; break; }
        }
        if (goalie) c = goalie_play(i, fastest);
        else if (fastest) c = go_to(i, path.at(std::min(k_self, kMaxPredict)), kickable_area * 0.5f, chase_power(*this, i), true);
        else c = go_to(i, home_position(i), P.home_tolerance, positioning_power(*this, i), true);
    }
    c.neck = neck_toward(i, c);
    cmd[i] = c;
}

// Messages said while thinking are heard once every player has thought.
void Match::deliver_messages() {
    for (TeamRuntime &T : team) {
        if (T.said_kicker < 0) continue;
        T.last_kicker = T.said_kicker;
        T.last_kick_cycle = T.said_kick_cycle;
        T.said_kicker = -1;
    }
}

bool Match::think() {
    if (n_resume > 0) {
        for (int k = 0; k < n_resume; ++k) think_player(resume_players[k]);
        n_resume = 0;
        deliver_messages();
        return true;
    }
    n_pending = 0;
    for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
        if (!st.player_active[i]) continue;
        int kind = team[team_of(i)].def.kind;
        if (kind == TP_TEAM_COMMANDS) continue;
        if (kind == TP_TEAM_IDLE) { cmd[i] = tp_command{}; continue; }
        think_player(i);
    }
    deliver_messages();
    return n_pending == 0;
}

}  // namespace tp
