// trainer.cpp -- the trainer's hands on the server (rcssserver's offline trainer: place the players and
// the ball, set the play mode, take a player off), and what the server tells about itself: the state of
// play every player hears, and a player's sense of its own body. Arguments are validated by the caller
// (Match, csrc/src/control.cpp).
#include "server.hpp"

namespace tp {

void Server::place_player(int i, Vec2 pos, float body_deg) {
    sync_bodies();
    body_player[i]->SetTransform(b2Vec2(pos.x * kBox2dScale, pos.y * kBox2dScale), 0);
    body_player[i]->SetLinearVelocity(b2Vec2(0, 0));
    st.player_pos[i][0] = pos.x;
    st.player_pos[i][1] = pos.y;
    st.player_vel[i][0] = st.player_vel[i][1] = 0;
    st.player_body[i] = norm_deg(body_deg);
    st.player_neck[i] = 0;
}

void Server::place_ball(Vec2 pos, Vec2 vel) {
    sync_bodies();
    body_ball->SetTransform(b2Vec2(pos.x * kBox2dScale, pos.y * kBox2dScale), 0);
    body_ball->SetLinearVelocity(b2Vec2(vel.x * kBox2dScale, vel.y * kBox2dScale));
    st.ball_pos[0] = pos.x;
    st.ball_pos[1] = pos.y;
    st.ball_vel[0] = vel.x;
    st.ball_vel[1] = vel.y;
    prev_ball = pos;
    accel_ball = Vec2();
}

// Removed players wait far outside the pitch, out of every collision.
void Server::remove_player(int i) {
    sync_bodies();
    st.player_active[i] = 0;
    body_player[i]->SetEnabled(false);
    place_player(i, {0, pitch.half_wid + P.pitch_margin + 10.0f + float(i)}, 0);
}

void Server::trainer_ball(Vec2 pos, Vec2 vel) {
    place_ball(pos, vel);
    ball_holder = -1;
}

void Server::trainer_player(int i, Vec2 pos, Vec2 vel, float body_deg) {
    place_player(i, pos, body_deg);   // synchronises the bodies
    body_player[i]->SetLinearVelocity(b2Vec2(vel.x * kBox2dScale, vel.y * kBox2dScale));
    st.player_vel[i][0] = vel.x;
    st.player_vel[i][1] = vel.y;
}

void Server::trainer_mode(int mode, int t) {
    if (mode == TP_MODE_KICK_OFF) { kick_off(t); return; }
    set_mode(mode, t);
    clear_opponents();
}

unsigned Server::on_pitch_mask(int t) const {
    unsigned m = 0;
    for (int f = 0; f < TP_TEAM_SIZE; ++f)
        if (st.player_active[t * TP_TEAM_SIZE + f]) m |= 1u << f;
    return m;
}

Referee Server::referee_state() const {
    Referee r;
    r.cycle = st.cycle;
    r.half = st.half;
    r.play_mode = st.play_mode;
    r.mode_team = st.mode_team;
    r.attack_sign[0] = st.attack_sign[0];
    r.attack_sign[1] = st.attack_sign[1];
    return r;
}

}  // namespace tp
