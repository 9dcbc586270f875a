// sensation.hpp -- what the server tells a player, and all a player is ever told: the players' code is
// built from this header (and the shared rules), never from the server's state.
//
// As rcssserver's client messages: sense_body (the player's own body), see (the objects in view, with the
// distance and direction quantised and the identity the rules allow), and hear (the referee: the clock,
// the play mode, the calls). Positions are in the field frame: a see entry is the server's quantised
// (distance, direction) from the player, added to the player's own position, which it knows exactly (the
// server's landmark quantisation is 0.01: self-localisation errors are centimetres).
#pragma once

#include "rules.hpp"

namespace tp {

// sense_body, every cycle.
struct BodySense {
    Vec2 pos, vel;             // m, m/cycle, field frame: the player's own (exact)
    float body = 0, neck = 0;  // deg: body in the field frame, neck relative to the body
    float stamina = 0, effort = 0, recovery = 0;
    int32_t catch_ban = 0;     // cycles until the referee allows this goalie a catch (each catch command starts it)
};

// One object in a see message.
struct Seen {
    int8_t team = -1;      // 0 or 1 for a player whose team is seen; -1 for the ball and near-only players
    int8_t player = -1;    // player index 0..21 when its number is seen, -1 when only its team is
    bool has_vel = false;  // inside the view cone and near enough for its velocity to be seen
    Vec2 pos, vel;         // m, m/cycle, field frame (vel: with the server's distance-dependent noise;
                           // a player's is zero when not seen)
    bool near_only = false;  // outside the view cone, within visible_distance: distance and direction only
                             // (rcssserver visualsenderplayer.cpp sendHighBall/sendHighPlayer: closeName)
};

// A see message: the ball if it is in view (or near), then every player in the view cone whose team is
// seen, in index order, then the players outside the cone within visible_distance, in index order, with
// neither team nor number nor velocity. Players in the cone farther than team_too_far_length (or unlucky
// beyond team_far_length) are shapes without a team and are not listed. With perfect vision (tests,
// ablations) it lists the true state of everything.
struct See {
    bool ball = false;
    Seen ball_seen;
    int32_t n_players = 0;
    Seen players[TP_NUM_PLAYERS];
    int32_t n_near = 0;
    Seen near[TP_NUM_PLAYERS];   // near-only players: pos only
};

// A player's sensations of one cycle.
struct Sensation {
    BodySense body;
    bool sees = false;  // a see message came this cycle (every sight_interval; every cycle with perfect vision)
    See see;
};

// hear, from the referee: the state of play, which every player knows at every moment.
struct Referee {
    int32_t cycle = 0;        // the clock
    int32_t half = 1;
    int32_t play_mode = 0;    // tp_mode
    int32_t mode_team = -1;   // team of the mode, or -1
    int32_t attack_sign[2] = {1, -1};  // +1: the team attacks +x now
};

// hear, from the referee: a call, heard by everyone, in the order they were made.
enum RefereeCallKind : int32_t {
    kCallOut = 0,       // the ball left the pitch (a goal included): mode = the restart, team = its taker (scorer)
    kCallHalfEnd = 1,   // a half ended
    kCallHalfTime = 2,  // the half-time break: stamina restored, everyone lost sight of the ball
    kCallKickOff = 3,   // the players were placed for a kick-off
};

struct RefereeCall {
    int32_t kind = 0;          // RefereeCallKind
    int32_t cycle = 0;         // the clock when it was made
    int32_t mode = -1, team = -1;
    Vec2 at;                   // m, field frame: where the ball left the pitch (kCallOut)
    int32_t attack_sign[2] = {1, -1};  // the sides when it was made
};

}  // namespace tp
