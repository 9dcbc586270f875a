// rcss.hpp -- the real RoboCup soccer server (rcssserver, protocol version 15) as a second source of the
// players' sensations: its messages parsed (init, sense_body, see, hear, server_param, player_param), a
// player's own position and body direction found from the flags and lines it sees (the server sends no
// position), the players' commands written as text, and the parameters of a preset written as the
// server's configuration and compared with what the server reports.
//
// Like players/, this folder is compiled without the core's server on its include path: everything here
// is built from the messages and from the rules everyone knows (CMakeLists.txt, tests/test_structure.py).
//
// Frames: the field frame of a game on rcssserver is the server's own (x toward the right goal, y toward
// the bottom touch line, angles in degrees growing from +x toward +y, as the server's turn moments do);
// team 0 is the left team, which attacks +x in both halves (rcssserver never changes ends).
#pragma once

#include <string>
#include <vector>

#include "sensation.hpp"

namespace tp {
namespace rcss {

constexpr int kMaxObjects = 64;   // objects of one see message kept (a see lists at most 55 flags, 4 lines, ball, 22 players)

// One object of a see message, as sent: its name's words and its numbers.
struct SeenObject {
    enum Kind : int8_t { kFlag, kGoal, kLine, kBall, kPlayer };
    Kind kind = kFlag;
    bool close = false;          // the capitalised name (B, F, G, P): seen only by its nearness
    Vec2 landmark;               // flags, goals: its place in the field frame (m)
    int8_t line = -1;            // lines: 0 l, 1 r, 2 t, 3 b
    char team[16] = {};          // players: the team name seen ("" if not)
    int8_t unum = 0;             // players: 1..11, 0 when not seen
    bool goalie = false;
    int8_t n = 0;                // numbers after the name: 1 (direction), 2 (distance, direction), 4, 6, 7
    float dist = 0, dir = 0, dist_chg = 0, dir_chg = 0, body_dir = 0, head_dir = 0;
};

struct SeeMsg {
    int32_t time = 0;
    int n = 0;
    SeenObject obj[kMaxObjects];
};

struct SenseBodyMsg {
    int32_t time = 0;
    float stamina = 0, effort = 0, capacity = 0;
    float speed = 0, speed_dir = 0;   // m/cycle; deg relative to the face
    float head_angle = 0;             // deg, the neck relative to the body
    int32_t counts[8] = {};           // kick dash turn say turn_neck catch move change_view
};

// A referee's message: (hear T referee MODE), MODE one of the server's play mode words.
struct HearMsg {
    int32_t time = 0;
    bool referee = false;
    char word[40] = {};
};

struct InitMsg {
    int side = 0;      // 0 left, 1 right
    int unum = 0;
    char mode[40] = {};
};

enum MsgKind : int32_t {
    kMsgUnknown = 0, kMsgInit, kMsgSenseBody, kMsgSee, kMsgHear, kMsgThink, kMsgServerParam,
    kMsgPlayerParam, kMsgPlayerType, kMsgOk, kMsgError, kMsgWarning, kMsgChangePlayerType
};

// Parameters sent by name: (server_param (name value)...), (player_param ...).
struct ParamList {
    std::vector<std::pair<std::string, std::string>> items;
    const std::string *find(const char *name) const;
};

// The kind of a message from its first word, kMsgUnknown for anything else.
MsgKind message_kind(const char *msg, size_t len);
// Each parser reads one whole message; false (with why) for a malformed or truncated one. They read at
// most len bytes and never past a NUL.
bool parse_init(const char *msg, size_t len, InitMsg &out, char *why, size_t n);
bool parse_sense_body(const char *msg, size_t len, SenseBodyMsg &out, char *why, size_t n);
bool parse_see(const char *msg, size_t len, SeeMsg &out, char *why, size_t n);
bool parse_hear(const char *msg, size_t len, HearMsg &out, char *why, size_t n);
bool parse_params(const char *msg, size_t len, ParamList &out, char *why, size_t n);

// A referee's word as the core's play mode and its team (0 left, 1 right, -1 none); false for a word
// that names no play mode (a goal: TP_MODE_GOAL and the scorer).
struct ModeWord {
    int mode = -1, team = -1;
    bool goal = false;        // goal_l_N / goal_r_N
    int goals = 0;            // N
    bool half_time = false, time_over = false;
    bool foul = false;        // an offence (offside, back pass, catch fault...): a free kick follows
};
bool mode_word(const char *word, ModeWord &out);

// ---- self-localisation (localise.cpp) ----
// A flag's or a goal's place from its name words ("f p l t", "g r"); false for a name with none.
bool landmark_place(const char *const *words, int n_words, Vec2 &out);

// What one player of the bridge believes of its own body between sights, and its sights made into a
// Sensation (sensation.hpp: positions in the field frame).
struct SelfModel {
    bool known = false;    // localised at least once
    Vec2 pos, vel;         // m, m/cycle
    float body = 0, neck = 0;   // deg (body in the field frame, neck relative to it)
    float recovery = 1;    // rcssserver sends no recovery: followed from the stamina (recover_dec_thr)
    int32_t catch_ban = 0; // cycles
    float speed = 0, speed_dir = 0;   // the last sense_body's (m/cycle; deg relative to the face)
};

// From a sense_body: the velocity and the neck, and dead reckoning of the position (pos += vel / decay:
// the velocity reported is the decayed one) and of the body (the turn sent last cycle, as the server
// applies it). turn_moment: the last turn sent (deg, 0 if none).
void on_sense_body(const tp_params &P, SelfModel &self, const SenseBodyMsg &sb, float turn_moment);
// A see into the player's sensation: the body direction from a line (or from two flags), the position
// from the flags (each flag's estimate weighted by 1 / distance^2), then every ball and player in it,
// in the field frame. own_team: this player's team name; side: its team index (0 left, 1 right).
// Returns false when the sight holds too little to place the player (it is then not used).
bool localise(const tp_params &P, SelfModel &self, const SeeMsg &see, const char *own_team, int side,
              See &out);

// ---- commands (commands.cpp) ----
// A player's command as rcssserver text (a body command and a turn_neck in one message); writes at most
// n bytes with the NUL. MOVE's target is in the team frame (rcssserver mirrors it for the right team).
size_t command_text(const tp_command &c, char *buf, size_t n);

// ---- parameters (server_params.cpp) ----
// The preset's parameters as rcssserver's server.conf (which = 0) or player.conf (which = 1) text, each
// line "server::name = value"; false with why for parameters rcssserver cannot express.
bool conf_text(const tp_params &P, int which, std::string &out, char *why, size_t n);
// The parameters the server reported (server_param, player_param) against the preset: false with one line
// naming the first that differs, and both values.
bool check_params(const tp_params &P, const ParamList &server, const ParamList &player, char *why, size_t n);

}  // namespace rcss
}  // namespace tp
