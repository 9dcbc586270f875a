// features.hpp -- what features.cpp shares with the drills (drills.cpp): the kick a player makes.
#pragma once

#include "match.hpp"

namespace tp {

// The kick a player makes toward a target (team frame), as the brain carries it out.
struct KickPlan {
    Vec2 aim;       // m, team frame: where the ball is sent
    float speed;    // m/cycle right after the kick
    bool shot;      // a kick at the opponent goal
};

// A kick at the opponent goal is a shot at full power at the far post from their goalie (think_player and
// the drills both use it); any other kick stops the ball at the target (kick_speed_for).
KickPlan plan_kick(const Match &m, int i, Vec2 target_team);

}  // namespace tp
