// physics.cpp -- the soccer server's command and motion model on Box2D.
#include <algorithm>
#include <limits>

#include "lanes.hpp"
#include "server.hpp"

namespace tp {

namespace {

// Collects ball-player contacts during a Box2D step; the touches are judged after the step.
struct TouchListener : b2ContactListener {
    int touched[TP_NUM_PLAYERS];
    int n = 0;
    void BeginContact(b2Contact *c) override {
        uintptr_t a = c->GetFixtureA()->GetBody()->GetUserData().pointer;
        uintptr_t b = c->GetFixtureB()->GetBody()->GetUserData().pointer;
        if (a == kBallTag && b >= 1 && b <= TP_NUM_PLAYERS && n < TP_NUM_PLAYERS) touched[n++] = int(b - 1);
        else if (b == kBallTag && a >= 1 && a <= TP_NUM_PLAYERS && n < TP_NUM_PLAYERS) touched[n++] = int(a - 1);
    }
};

// Adds the server's motion noise to v: uniform per axis (old servers) or a random polar vector.
inline Vec2 noisy(Vec2 v, float rand, bool polar_noise, Rng &rng) {
    if (rand <= 0) return v;
    float r = rand * v.len();
    if (r <= 0) return v;
    if (polar_noise) return v + polar(rng.uniform(0, r), rng.uniform(-180, 180));
    return {v.x + rng.uniform(-r, r), v.y + rng.uniform(-r, r)};
}

inline Vec2 clip_len(Vec2 v, float max) {
    if (max <= 0) return v;
    float l2 = v.len2();
    if (l2 > max * max) return v * (max / std::sqrt(l2));
    return v;
}

}  // namespace

b2Body *make_circle(b2World *w, b2BodyType type, Vec2 pos, float radius, float mass, uintptr_t tag) {
    b2BodyDef bd;
    bd.type = type;
    bd.position.Set(pos.x * kBox2dScale, pos.y * kBox2dScale);
    bd.fixedRotation = true;
    bd.allowSleep = false;
    bd.userData.pointer = tag;
    b2Body *b = w->CreateBody(&bd);
    b2CircleShape shape;
    shape.m_radius = radius * kBox2dScale;
    b2FixtureDef fd;
    fd.shape = &shape;
    fd.friction = 0.0f;
    fd.restitution = 0.0f;
    float area = kPi * shape.m_radius * shape.m_radius;
    fd.density = type == b2_staticBody ? 0.0f : mass / area;
    b->CreateFixture(&fd);
    return b;
}

Server::~Server() { delete world; }

void Server::init(const tp_match_def &d) {
    P = d.params;
    pitch.init(P);
    record = d.record != 0;
    for (int k = 0; k < 2; ++k) team[k].init(d.team[k], k);
    rng_motion.seed(d.seed, 1);
    std::memset(&st, 0, sizeof st);
    st.attack_sign[0] = 1;
    st.attack_sign[1] = -1;
    st.half = 1;
    st.last_touch = -1;
    st.mode_team = -1;
    for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
        int t = team_of(i), f = i % TP_TEAM_SIZE;
        st.player_active[i] = (team[t].def.active >> f) & 1;
        st.player_stamina[i] = P.stamina_max;
        st.player_effort[i] = P.effort_max;
        st.player_recovery[i] = 1.0f;
    }
    build_world();
    kick_off(0);
    if (d.start_before_kick_off) set_mode(TP_MODE_BEFORE_KICK_OFF, -1);
    prev_ball = bpos();
}

void Server::build_world() {
    world = new b2World(b2Vec2(0, 0));
    world->SetAllowSleeping(false);
    world->SetContinuousPhysics(false);
    for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
        body_player[i] = make_circle(world, b2_dynamicBody, {0, 0}, P.player_size, P.player_mass, uintptr_t(i + 1));
        if (!st.player_active[i]) remove_player(i);
    }
    body_ball = make_circle(world, b2_dynamicBody, {0, 0}, P.ball_size, P.ball_mass, kBallTag);
    if (P.goal_post_radius > 0) {
        for (int sx = -1; sx <= 1; sx += 2)
            for (int sy = -1; sy <= 1; sy += 2)
                make_circle(world, b2_staticBody, {sx * pitch.half_len, sy * (P.goal_width / 2 + P.goal_post_radius)},
                            P.goal_post_radius, 0, 0);
    }
}

bool Server::kickable(int i) const {
    return dist2(ppos(i), bpos()) <= pitch.kickable_area * pitch.kickable_area;
}

void Server::apply_command(int i, const tp_command &c) {
    const int t = team_of(i);
    Vec2 pos = ppos(i);
    float body = st.player_body[i];
    switch (c.kind) {
    case TP_CMD_DASH: {
        float power = c.a;
        float &stamina = st.player_stamina[i];
        // Stamina pays for the dash: |power| forwards, back_dash_cost |power| backwards (rcssserver ChangeLog
        // 4.14 and 5.00; player.cpp Player::applyDashEffect); a tired player dashes weaker.
        float cost = power >= 0 ? power : -P.back_dash_cost * power;
        if (cost > stamina) {
            power = power >= 0 ? stamina : -stamina / std::max(P.back_dash_cost, 1e-6f);
            cost = stamina;
        }
        stamina -= cost;
        dash_power[i] = std::fabs(power);
        float a = st.player_effort[i] * power * P.dash_power_rate;
        accel_player[i] += polar(a, body);
        break;
    }
    case TP_CMD_TURN: {
        // rcssserver player.cpp Player::turn: the moment times 1 + uniform(-player_rand, player_rand).
        float speed = pvel(i).len();
        float noise = P.player_rand > 0 ? 1.0f + rng_motion.uniform(-P.player_rand, P.player_rand) : 1.0f;
        st.player_body[i] = norm_deg(body + noise * c.a / (1.0f + P.inertia_moment * speed));
        break;
    }
    case TP_CMD_KICK: {
        if (!may_kick(t) || !kickable(i)) break;
        float eff = c.a * P.kick_power_rate * kick_power_factor(P, bpos() - pos, body);
        Vec2 acc = polar(eff, body + c.b);
        if (P.kick_rand > 0 && c.a > 0) {
            // rcssserver player.cpp Player::kick: a random polar vector of length up to kick_rand
            // (power / power_max) (pos_rate + speed_rate), where pos_rate = 0.5 + 0.25 (dir_diff / 180 +
            // gap / kickable_margin) and speed_rate = 0.5 + 0.5 |ball vel| / (ball_speed_max ball_decay).
            const KickPlace k = kick_place(P, bpos() - pos, body);
            float pos_rate = 0.5f + 0.25f * (k.dir_diff / 180.0f + k.gap / P.kickable_margin);
            float speed_rate = P.ball_speed_max > 0
                                   ? 0.5f + 0.5f * bvel().len() / (P.ball_speed_max * P.ball_decay) : 0.5f;
            float r = P.kick_rand * (c.a / P.power_max) * (pos_rate + speed_rate);
            acc += polar(rng_motion.uniform(0, r), rng_motion.uniform(-180, 180));
        }
        const int mode_before = st.play_mode;
        touch(i);
        if (st.play_mode != mode_before) break;  // the touch was offside: the kick does not count
        accel_ball += acc;
        st.player_kicked[i] = 1;
        ball_holder = -1;
        event(TP_EV_KICK, t, i, st.play_mode, bpos());
        {
            // What the kick was meant to do: the kicker's note (aim, place in its kick sequence).
            tp_event &e = events.back();
            const KickNote &note = kick_note[i];
            const Vec2 aim = note.given ? note.aim : bpos() + polar(1.0f, body + c.b);
            e.a = aim.x;
            e.b = aim.y;
            e.speed = clip_len(bvel() + clip_len(accel_ball, P.ball_accel_max), P.ball_speed_max).len();
            e.info = note.info;
        }
        if (is_restart(st.play_mode)) set_mode(TP_MODE_PLAY_ON, -1);
        if (P.offside) mark_offside(i);
        break;
    }
    case TP_CMD_CATCH: {
        if (i == team[t].goalie_player && st.play_mode == TP_MODE_PLAY_ON) counters.catch_commands += 1;
        if (i != team[t].goalie_player || st.play_mode != TP_MODE_PLAY_ON || catch_ban[t] > 0) break;
        // rcssserver player.cpp Player::goalieCatch: every catch that gets this far bans the goalie's next
        // ones for catch_ban_cycles, whether it succeeds or not (ChangeLog 4.00: "after it uses a catch command").
        catch_ban[t] = P.catch_ban_cycles;
        if (!in_own_penalty_area(t, pos)) break;
        // The catchable area: a rectangle catchable_area_l long and _w wide in the catch direction.
        Vec2 rel = (bpos() - pos).rotated(-(body + c.b));
        if (rel.x < 0 || rel.x > P.catchable_area_l + P.ball_size ||
            std::fabs(rel.y) > P.catchable_area_w / 2 + P.ball_size)
            break;
        if (P.catch_probability < 1 && rng_motion.uniform() >= P.catch_probability) break;
        touch(i);
        ball_holder = i;
        event(TP_EV_CATCH, t, i, st.play_mode, bpos());
        set_mode(TP_MODE_FREE_KICK, t);
        break;
    }
    case TP_CMD_MOVE: {
        Vec2 target = to_field(t, Vec2(c.a, c.b));
        place_player(i, target, st.attack_sign[t] > 0 ? 0.0f : 180.0f);
        break;
    }
    default:
        break;
    }
    if (c.neck != 0) st.player_neck[i] = clampf(st.player_neck[i] + c.neck, P.neck_min, P.neck_max);
}

// Whether this cycle's Box2D step would be a plain integration: no two bodies (goal posts included)
// touch now, and Box2D holds no contact still marked touching from an earlier step. Box2D judges
// contacts at the start of a step, from the positions the last one left (b2World::Step: Collide, then
// Solve), so then nothing in the step pushes, and no contact begins or ends in it.
bool Server::quiet() const {
    if (P.box2d_every_cycle) return false;
    // The bodies' positions and radii, then four lanes of padding: NaN compares false, so a lane past the
    // last body never counts as touching.
    constexpr int kBodies = TP_NUM_PLAYERS + 1;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    float x[kBodies + 4], y[kBodies + 4], r[kBodies + 4];
    int n = 0;
    for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
        if (!st.player_active[i]) continue;
        x[n] = st.player_pos[i][0], y[n] = st.player_pos[i][1], r[n++] = P.player_size;
    }
    x[n] = st.ball_pos[0], y[n] = st.ball_pos[1], r[n++] = P.ball_size;
    for (int k = n; k < n + 4; ++k) x[k] = nan, y[k] = nan, r[k] = 0;
    // A centimetre to spare: the test reads metres, Box2D works in its own units.
    constexpr float kSpare = 0.01f;
    // Every pair a < b, four b at a time (the same operations, pair by pair, as one at a time); most cycles
    // no pair touches, so each row's lanes are or-ed and tested once.
    for (int a = 0; a + 1 < n; ++a) {
        const F4 xa = splat4(x[a]), ya = splat4(y[a]), ra = splat4(r[a]), spare = splat4(kSpare);
        I4 hit = {};
        for (int b = a + 1; b < n; b += 4) {
            const F4 dx = xa - load4(x + b), dy = ya - load4(y + b), l = ra + load4(r + b) + spare;
            hit |= dx * dx + dy * dy <= l * l;
        }
        if ((hit[0] | hit[1]) | (hit[2] | hit[3])) return false;
    }
    int touching = 0;
    if (P.goal_post_radius > 0) {
        const float px = pitch.half_len, py = P.goal_width / 2 + P.goal_post_radius;
        for (int a = 0; a < n; ++a) {
            const float dx = std::fabs(x[a]) - px, dy = std::fabs(y[a]) - py, l = r[a] + P.goal_post_radius + kSpare;
            touching |= int(dx * dx + dy * dy <= l * l);
        }
    }
    if (touching) return false;
    for (const b2Contact *c = world->GetContactList(); c; c = c->GetNext())
        if (c->IsTouching()) return false;
    return true;
}

void Server::sync_bodies() {
    if (!bodies_stale) return;
    for (int i = 0; i < TP_NUM_PLAYERS; ++i)
        if (st.player_active[i]) body_player[i]->SetTransform(body_pos[i], 0);
    body_ball->SetTransform(body_pos[TP_NUM_PLAYERS], 0);
    bodies_stale = false;
}

void Server::physics_step() {
    const bool polar_noise = P.motion_noise_polar != 0;
    float vmax = 0;
    // The velocities handed to Box2D, in its units: [22 players, the ball].
    b2Vec2 vel[TP_NUM_PLAYERS + 1];
    Vec2 vb = clip_len(bvel() + clip_len(accel_ball, P.ball_accel_max), P.ball_speed_max);
    vb = noisy(vb, P.ball_rand, polar_noise, rng_motion);
    // Beyond any server's reach, but keeps Box2D's inputs finite whatever the parameters.
    vb = clip_len(vb, 200.0f);
    vmax = vb.len();
    vel[TP_NUM_PLAYERS] = b2Vec2(vb.x * kBox2dScale, vb.y * kBox2dScale);
    for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
        if (!st.player_active[i]) continue;
        Vec2 v = clip_len(pvel(i) + clip_len(accel_player[i], P.player_accel_max), P.player_speed_max);
        v = clip_len(noisy(v, P.player_rand, polar_noise, rng_motion), 200.0f);
        vmax = std::max(vmax, v.len());
        vel[i] = b2Vec2(v.x * kBox2dScale, v.y * kBox2dScale);
        accel_player[i] = Vec2();
    }
    accel_ball = Vec2();
    // Box2D moves a body at most b2_maxTranslation units per step: split fast cycles.
    const float per_step = 0.95f * b2_maxTranslation / kBox2dScale;
    int n = vmax <= per_step ? 1 : std::min(kMaxSubsteps, int(std::ceil(vmax / per_step)));
    const Vec2 ball_before = vb;
    TouchListener listener;
    b2Vec2 pos_after[TP_NUM_PLAYERS + 1], vel_after[TP_NUM_PLAYERS + 1];
    if (n == 1 && quiet()) {
        // What b2Island::Solve does to a body alone in its island with no gravity, force or damping,
        // operation by operation (h = 1): v += h * invMass * (0, 0); v *= 1 / (1 + h * 0); c += h * v;
        // its transform is then c (a circle centred on its body, no rotation).
        if (!bodies_stale) {
            for (int i = 0; i < TP_NUM_PLAYERS; ++i)
                if (st.player_active[i]) body_pos[i] = body_player[i]->GetPosition();
            body_pos[TP_NUM_PLAYERS] = body_ball->GetPosition();
            bodies_stale = true;
        }
        for (int k = 0; k <= TP_NUM_PLAYERS; ++k) {
            if (k < TP_NUM_PLAYERS && !st.player_active[k]) continue;
            const b2Vec2 v(vel[k].x + 0.0f, vel[k].y + 0.0f);
            body_pos[k] = b2Vec2(body_pos[k].x + 1.0f * v.x, body_pos[k].y + 1.0f * v.y);
            pos_after[k] = body_pos[k];
            vel_after[k] = v;
        }
    } else {
        sync_bodies();
        body_ball->SetLinearVelocity(vel[TP_NUM_PLAYERS]);
        for (int i = 0; i < TP_NUM_PLAYERS; ++i)
            if (st.player_active[i]) body_player[i]->SetLinearVelocity(vel[i]);
        world->SetContactListener(&listener);
        for (int s = 0; s < n; ++s) world->Step(1.0f / float(n), kVelocityIterations, kPositionIterations);
        world->SetContactListener(nullptr);
        for (int i = 0; i < TP_NUM_PLAYERS; ++i)
            if (st.player_active[i])
                pos_after[i] = body_player[i]->GetPosition(), vel_after[i] = body_player[i]->GetLinearVelocity();
        pos_after[TP_NUM_PLAYERS] = body_ball->GetPosition();
        vel_after[TP_NUM_PLAYERS] = body_ball->GetLinearVelocity();
        counters.box2d_cycles += 1;
    }
    st.substeps = n;

    const float inv = 1.0f / kBox2dScale;
    for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
        if (!st.player_active[i]) continue;
        const b2Vec2 p = pos_after[i], v = vel_after[i];
        float x = p.x * inv, y = p.y * inv;
        if (!pitch.in_area(x, y)) {
            const Vec2 q = pitch.clamp_to_area(Vec2(x, y));
            x = q.x;
            y = q.y;
            const b2Vec2 at(x * kBox2dScale, y * kBox2dScale);
            if (bodies_stale) body_pos[i] = at;
            else body_player[i]->SetTransform(at, 0);
        }
        st.player_pos[i][0] = x;
        st.player_pos[i][1] = y;
        st.player_vel[i][0] = v.x * inv * P.player_decay;
        st.player_vel[i][1] = v.y * inv * P.player_decay;
    }
    prev_ball = bpos();
    const b2Vec2 p = pos_after[TP_NUM_PLAYERS], v = vel_after[TP_NUM_PLAYERS];
    st.ball_pos[0] = p.x * inv;
    st.ball_pos[1] = p.y * inv;
    st.ball_vel[0] = v.x * inv * P.ball_decay;
    st.ball_vel[1] = v.y * inv * P.ball_decay;
    for (int k = 0; k < listener.n; ++k) {
        const int j = listener.touched[k];
        if (st.player_kicked[j]) continue;
        // A body met the ball: how it changed the ball's velocity (game statistics, docs/fidelity.md).
        Vec2 after(v.x * inv, v.y * inv);
        float before_len = ball_before.len(), after_len = after.len();
        float turn = before_len > 1e-4f && after_len > 1e-4f
                         ? std::fabs(norm_deg(angle_deg(after) - angle_deg(ball_before))) : 0.0f;
        event(TP_EV_CONTACT, team_of(j), j, st.play_mode, bpos());
        tp_event &e = events.back();
        e.a = before_len;
        e.b = after_len;
        e.speed = P.player_decay > 0 ? pvel(j).len() / P.player_decay : 0.0f;
        e.info = int32_t(std::lround(turn));
    }
    for (int k = 0; k < listener.n; ++k) touch(listener.touched[k]);
}

void Server::update_stamina() {
    const float smax = P.stamina_max;
    for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
        if (!st.player_active[i]) continue;
        float &s = st.player_stamina[i], &e = st.player_effort[i], &r = st.player_recovery[i];
        if (s <= P.recover_dec_thr * smax) r = std::max(P.recover_min, r - P.recover_dec);
        if (s <= P.effort_dec_thr * smax) e = std::max(P.effort_min, e - P.effort_dec);
        if (s >= P.effort_inc_thr * smax) e = std::min(P.effort_max, e + P.effort_inc);
        s = std::min(smax, s + r * P.stamina_inc_max);
    }
}

void Server::step(const tp_command *cmd) {
    for (int i = 0; i < TP_NUM_PLAYERS; ++i) st.player_kicked[i] = 0, dash_power[i] = 0;
    for (int i = 0; i < TP_NUM_PLAYERS; ++i)
        if (st.player_active[i]) apply_command(i, cmd[i]);
    tally(cmd);
    if (st.play_mode == TP_MODE_BEFORE_KICK_OFF || st.play_mode == TP_MODE_TIME_OVER) {
        // The ball and the clock stand still; players may still turn and move.
        accel_ball = Vec2();
        body_ball->SetLinearVelocity(b2Vec2(0, 0));
    }
    physics_step();
    clock.lap(TP_PHASE_PHYSICS);
    referee();
    clock.lap(TP_PHASE_REFEREE);
    update_stamina();
    time_ms += P.cycle_ms;
    advance_clock();
}

// Before the objects move: the speeds the players moved with in the last cycle, and what the player
// nearest the ball commanded in this one.
void Server::tally(const tp_command *cmd) {
    if (st.play_mode != TP_MODE_PLAY_ON) return;
    const Vec2 b = bpos();
    int nearest = -1;
    float best = 1e30f;
    for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
        if (!st.player_active[i]) continue;
        float v = P.player_decay > 0 ? pvel(i).len() / P.player_decay : 0.0f;
        counters.player_speed[clampi(int(v * 100.0f), 0, TP_SPEED_BINS - 1)] += 1;
        float d2 = dist2(ppos(i), b);
        if (d2 < best) { best = d2; nearest = i; }
    }
    if (nearest < 0) return;
    counters.nearest_cycles += 1;
    if (cmd[nearest].kind == TP_CMD_DASH) {
        counters.nearest_dash += 1;
        if (dash_power[nearest] < P.power_max) counters.nearest_reduced_dash += 1;
    }
}

void Server::record_frame() {
    tp_frame f;
    std::memset(&f, 0, sizeof f);
    auto cm = [](float v) { return int16_t(clampf(std::round(v * 100.0f), -32767.0f, 32767.0f)); };
    f.cycle = st.cycle;
    f.play_mode = int16_t(st.play_mode);
    f.mode_team = int16_t(st.mode_team);
    f.score[0] = int16_t(std::min(st.score[0], 32767));
    f.score[1] = int16_t(std::min(st.score[1], 32767));
    f.ball[0] = cm(st.ball_pos[0]);
    f.ball[1] = cm(st.ball_pos[1]);
    int kicked = 0;
    for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
        f.pos[i][0] = cm(st.player_pos[i][0]);
        f.pos[i][1] = cm(st.player_pos[i][1]);
        f.body[i] = int16_t(std::lround(st.player_body[i]));
        f.neck[i] = int16_t(std::lround(st.player_neck[i]));
        f.stamina[i] = int16_t(clampf(std::round(st.player_stamina[i]), 0.0f, 32767.0f));
        kicked |= st.player_kicked[i];
    }
    f.flags = int16_t(kicked);
    recording.push_back(f);
}

}  // namespace tp
