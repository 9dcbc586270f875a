// floor.cpp -- the benchmark floor: a bare Box2D loop with the match's bodies and step settings.
//
// 22 player circles, the ball and the goal posts, in the same units (kBox2dScale), with the same
// iterations and one step per cycle. Each cycle every player gets a random dash-like velocity change,
// is pulled back when it leaves the pitch, and decays; the ball gets a random kick now and then. No
// rules, no perception, no skills: what any soccer server on Box2D must at least pay.
#include <chrono>

#include "server.hpp"

namespace tp {

double clock_seconds() {
    using namespace std::chrono;
    return duration<double>(steady_clock::now().time_since_epoch()).count();
}

bool bench_floor(const tp_params &P, int cycles, uint64_t seed, double *seconds, uint64_t *hash) {
    b2World world(b2Vec2(0, 0));
    world.SetAllowSleeping(false);
    world.SetContinuousPhysics(false);
    const float S = kBox2dScale, hl = P.pitch_length / 2, hw = P.pitch_width / 2;
    auto circle = [&](b2BodyType type, float x, float y, float radius, float mass) {
        return make_circle(&world, type, Vec2(x, y), radius, mass, 0);
    };
    Rng rng;
    rng.seed(seed, 7);
    b2Body *players[TP_NUM_PLAYERS];
    for (int i = 0; i < TP_NUM_PLAYERS; ++i)
        players[i] = circle(b2_dynamicBody, rng.uniform(-hl, hl) * 0.8f, rng.uniform(-hw, hw) * 0.8f,
                            P.player_size, P.player_mass);
    b2Body *ball = circle(b2_dynamicBody, 0, 0, P.ball_size, P.ball_mass);
    if (P.goal_post_radius > 0)
        for (int sx = -1; sx <= 1; sx += 2)
            for (int sy = -1; sy <= 1; sy += 2)
                circle(b2_staticBody, sx * hl, sy * (P.goal_width / 2 + P.goal_post_radius), P.goal_post_radius, 0);
    Vec2 vel[TP_NUM_PLAYERS], bvel;
    const float dash = P.power_max * P.dash_power_rate;
    double t0 = clock_seconds();
    for (int c = 0; c < cycles; ++c) {
        for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
            b2Vec2 p = players[i]->GetPosition();
            Vec2 a = polar(dash * rng.uniform(), rng.uniform(-180, 180));
            if (std::fabs(p.x / S) > hl || std::fabs(p.y / S) > hw) a = Vec2(-p.x, -p.y) * (dash / std::sqrt(p.x * p.x + p.y * p.y));
            vel[i] += a;
            players[i]->SetLinearVelocity(b2Vec2(vel[i].x * S, vel[i].y * S));
        }
        if (c % 20 == 0) bvel = polar(1.5f * rng.uniform(), rng.uniform(-180, 180));
        ball->SetLinearVelocity(b2Vec2(bvel.x * S, bvel.y * S));
        world.Step(1.0f, kVelocityIterations, kPositionIterations);
        for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
            b2Vec2 v = players[i]->GetLinearVelocity();
            vel[i] = Vec2(v.x / S, v.y / S) * P.player_decay;
        }
        b2Vec2 bv = ball->GetLinearVelocity(), bp = ball->GetPosition();
        bvel = Vec2(bv.x / S, bv.y / S) * P.ball_decay;
        if (std::fabs(bp.x / S) > hl || std::fabs(bp.y / S) > hw) {
            ball->SetTransform(b2Vec2(0, 0), 0);
            bvel = Vec2();
        }
    }
    double t1 = clock_seconds();
    Fnv h;
    for (auto *b : players) h.add(b->GetPosition());
    h.add(ball->GetPosition());
    if (seconds) *seconds = t1 - t0;
    if (hash) *hash = h.h;
    return true;
}

}  // namespace tp
