// parse.cpp -- rcssserver's messages to a player (protocol version 15), read with bounds checked at
// every byte: a truncated, damaged or hostile message is refused with a reason, never read past its end.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "rcss.hpp"

namespace tp {
namespace rcss {

namespace {

struct Cursor {
    const char *p, *end;
    Cursor(const char *msg, size_t len) : p(msg), end(msg + len) {
        const void *nul = std::memchr(msg, 0, len);
        if (nul) end = static_cast<const char *>(nul);
    }
    bool at_end() const { return p >= end; }
    void ws() { while (p < end && (*p == ' ' || *p == '\n' || *p == '\t' || *p == '\r')) ++p; }
    bool peek(char c) { ws(); return p < end && *p == c; }
    bool eat(char c) {
        if (!peek(c)) return false;
        ++p;
        return true;
    }
    // A bare word (up to a space or a parenthesis) or a "quoted" one, copied into out (cut to n - 1).
    bool word(char *out, size_t n) {
        ws();
        if (p >= end) return false;
        size_t k = 0;
        if (*p == '"') {
            ++p;
            while (p < end && *p != '"') {
                if (k + 1 < n) out[k++] = *p;
                ++p;
            }
            if (p >= end) return false;
            ++p;
        } else {
            while (p < end && *p != ' ' && *p != '(' && *p != ')' && *p != '\n' && *p != '\t' && *p != '\r') {
                if (k + 1 < n) out[k++] = *p;
                ++p;
            }
            if (k == 0) return false;
        }
        if (n) out[k] = 0;
        return true;
    }
    bool number(float &v) {
        char buf[48];
        const char *save = p;
        if (!word(buf, sizeof buf) || buf[0] == '"') { p = save; return false; }
        char *e = nullptr;
        double d = std::strtod(buf, &e);
        if (e == buf || *e != 0 || !std::isfinite(d) || std::fabs(d) > 1e9) { p = save; return false; }
        v = float(d);
        return true;
    }
    bool integer(int32_t &v) {
        float f;
        if (!number(f) || f != std::floor(f) || std::fabs(f) > 2e9f) return false;
        v = int32_t(f);
        return true;
    }
    // Skips one balanced (...) group, or one word.
    bool skip() {
        ws();
        if (p >= end) return false;
        if (*p != '(') { char tmp[64]; return word(tmp, sizeof tmp); }
        int depth = 0;
        while (p < end) {
            if (*p == '(') ++depth;
            else if (*p == ')' && --depth == 0) { ++p; return true; }
            ++p;
        }
        return false;
    }
};

bool bad(char *why, size_t n, const char *what) {
    fmt(why, n, "%s", what);
    return false;
}

// "(head T" : the opening and the time.
bool head(Cursor &c, const char *word, int32_t &time, char *why, size_t n) {
    char w[32];
    if (!c.eat('(') || !c.word(w, sizeof w) || std::strcmp(w, word) != 0) return bad(why, n, "not the message expected");
    if (!c.integer(time) || time < 0) return bad(why, n, "no time");
    return true;
}

}  // namespace

const std::string *ParamList::find(const char *name) const {
    for (const auto &kv : items)
        if (kv.first == name) return &kv.second;
    return nullptr;
}

MsgKind message_kind(const char *msg, size_t len) {
    Cursor c(msg, len);
    char w[32];
    if (!c.eat('(') || !c.word(w, sizeof w)) return kMsgUnknown;
    struct { const char *w; MsgKind k; } table[] = {
        {"init", kMsgInit}, {"sense_body", kMsgSenseBody}, {"see", kMsgSee}, {"hear", kMsgHear},
        {"think", kMsgThink}, {"server_param", kMsgServerParam}, {"player_param", kMsgPlayerParam},
        {"player_type", kMsgPlayerType}, {"ok", kMsgOk}, {"error", kMsgError}, {"warning", kMsgWarning},
        {"change_player_type", kMsgChangePlayerType},
    };
    for (const auto &e : table)
        if (std::strcmp(w, e.w) == 0) return e.k;
    return kMsgUnknown;
}

bool parse_init(const char *msg, size_t len, InitMsg &out, char *why, size_t n) {
    Cursor c(msg, len);
    char w[40];
    if (!c.eat('(') || !c.word(w, sizeof w) || std::strcmp(w, "init") != 0) return bad(why, n, "not an init message");
    if (!c.word(w, sizeof w) || (std::strcmp(w, "l") != 0 && std::strcmp(w, "r") != 0))
        return bad(why, n, "init: no side l or r");
    out.side = w[0] == 'r';
    int32_t unum;
    if (!c.integer(unum) || unum < 1 || unum > TP_TEAM_SIZE) return bad(why, n, "init: uniform number outside 1..11");
    out.unum = unum;
    if (!c.word(out.mode, sizeof out.mode) || !c.eat(')')) return bad(why, n, "init: no play mode");
    return true;
}

bool parse_sense_body(const char *msg, size_t len, SenseBodyMsg &out, char *why, size_t n) {
    Cursor c(msg, len);
    out = SenseBodyMsg();
    if (!head(c, "sense_body", out.time, why, n)) return false;
    bool got_stamina = false, got_speed = false, got_head = false;
    while (!c.peek(')')) {
        char w[32];
        if (!c.eat('(') || !c.word(w, sizeof w)) return bad(why, n, "sense_body: malformed item");
        static const char *counts[8] = {"kick", "dash", "turn", "say", "turn_neck", "catch", "move", "change_view"};
        bool done = false;
        if (std::strcmp(w, "stamina") == 0) {
            if (!c.number(out.stamina) || !c.number(out.effort)) return bad(why, n, "sense_body: malformed stamina");
            float cap;
            if (c.number(cap)) out.capacity = cap;
            got_stamina = true;
        } else if (std::strcmp(w, "speed") == 0) {
            if (!c.number(out.speed) || !c.number(out.speed_dir)) return bad(why, n, "sense_body: malformed speed");
            got_speed = true;
        } else if (std::strcmp(w, "head_angle") == 0) {
            if (!c.number(out.head_angle)) return bad(why, n, "sense_body: malformed head_angle");
            got_head = true;
        } else {
            for (int k = 0; k < 8 && !done; ++k)
                if (std::strcmp(w, counts[k]) == 0) {
                    if (!c.integer(out.counts[k])) return bad(why, n, "sense_body: malformed count");
                    done = true;
                }
        }
        while (!c.peek(')'))
            if (!c.skip()) return bad(why, n, "sense_body: truncated");
        c.eat(')');
    }
    c.eat(')');
    if (!got_stamina || !got_speed || !got_head) return bad(why, n, "sense_body: stamina, speed or head_angle missing");
    return true;
}

bool parse_see(const char *msg, size_t len, SeeMsg &out, char *why, size_t n) {
    Cursor c(msg, len);
    out.n = 0;
    if (!head(c, "see", out.time, why, n)) return false;
    while (!c.peek(')')) {
        if (!c.eat('(') || !c.eat('(')) return bad(why, n, "see: malformed object");
        char words[6][24];
        int nw = 0;
        while (!c.peek(')')) {
            if (nw == 6 || !c.word(words[nw], sizeof words[nw])) return bad(why, n, "see: malformed object name");
            ++nw;
        }
        c.eat(')');
        if (nw == 0) return bad(why, n, "see: empty object name");
        float v[7];
        int nv = 0;
        while (nv < 7 && c.number(v[nv])) ++nv;
        while (!c.peek(')'))   // t (tackling), k (kicking), f (foul charged), y / r (cards)
            if (!c.skip()) return bad(why, n, "see: truncated object");
        c.eat(')');
        if (out.n == kMaxObjects) continue;
        SeenObject &o = out.obj[out.n];
        o = SeenObject();
        const char k0 = words[0][0];
        if (words[0][1] != 0) return bad(why, n, "see: unknown object");
        o.close = k0 == 'B' || k0 == 'F' || k0 == 'G' || k0 == 'P';
        if (nv != 1 && nv != 2 && nv != 4 && nv != 6 && nv != 7) return bad(why, n, "see: wrong count of numbers");
        if (nv == 1) { o.dir = v[0]; }
        else { o.dist = v[0]; o.dir = v[1]; }
        if (nv >= 4) { o.dist_chg = v[2]; o.dir_chg = v[3]; }
        if (nv >= 6) { o.body_dir = v[4]; o.head_dir = v[5]; }
        o.n = int8_t(nv);
        if (o.dist < 0 || std::fabs(o.dir) > 180.0f) return bad(why, n, "see: distance or direction out of range");
        switch (k0) {
        case 'f': case 'g': {
            const char *ws[6];
            for (int k = 0; k < nw; ++k) ws[k] = words[k];
            if (!landmark_place(ws, nw, o.landmark)) return bad(why, n, "see: unknown flag");
            o.kind = k0 == 'g' ? SeenObject::kGoal : SeenObject::kFlag;
            break;
        }
        case 'F': case 'G':
            o.kind = SeenObject::kFlag;   // a flag behind: no name, no place (not used)
            o.line = -2;
            break;
        case 'l': {
            static const char lines[4] = {'l', 'r', 't', 'b'};
            o.kind = SeenObject::kLine;
            if (nw != 2) return bad(why, n, "see: unknown line");
            for (int k = 0; k < 4; ++k)
                if (words[1][0] == lines[k] && words[1][1] == 0) o.line = int8_t(k);
            if (o.line < 0) return bad(why, n, "see: unknown line");
            break;
        }
        case 'b': case 'B':
            o.kind = SeenObject::kBall;
            break;
        case 'p': case 'P':
            o.kind = SeenObject::kPlayer;
            if (nw >= 2) {   // (a team name has at most 15 characters: longer is cut)
                size_t k = 0;
                for (; k + 1 < sizeof o.team && words[1][k]; ++k) o.team[k] = words[1][k];
                o.team[k] = 0;
            }
            if (nw >= 3) {
                char *e = nullptr;
                long u = std::strtol(words[2], &e, 10);
                if (*e != 0 || u < 1 || u > TP_TEAM_SIZE) return bad(why, n, "see: uniform number outside 1..11");
                o.unum = int8_t(u);
            }
            o.goalie = nw >= 4 && std::strcmp(words[3], "goalie") == 0;
            break;
        default:
            return bad(why, n, "see: unknown object");
        }
        if (o.kind != SeenObject::kLine && nv < 2 && !o.close && o.line != -2) {
            // a far object seen by its direction only: no place
            if (o.kind == SeenObject::kBall || o.kind == SeenObject::kPlayer) continue;
        }
        ++out.n;
    }
    c.eat(')');
    return true;
}

bool parse_hear(const char *msg, size_t len, HearMsg &out, char *why, size_t n) {
    Cursor c(msg, len);
    out = HearMsg();
    if (!head(c, "hear", out.time, why, n)) return false;
    char sender[40];
    if (!c.word(sender, sizeof sender)) return bad(why, n, "hear: no sender");
    out.referee = std::strcmp(sender, "referee") == 0;
    if (out.referee && !c.word(out.word, sizeof out.word)) return bad(why, n, "hear: no referee message");
    return true;
}

bool parse_params(const char *msg, size_t len, ParamList &out, char *why, size_t n) {
    Cursor c(msg, len);
    char w[32];
    out.items.clear();
    if (!c.eat('(') || !c.word(w, sizeof w)) return bad(why, n, "not a parameter message");
    while (!c.peek(')')) {
        char name[64], value[256];
        if (!c.eat('(') || !c.word(name, sizeof name) || !c.word(value, sizeof value) || !c.eat(')'))
            return bad(why, n, "parameters: malformed item");
        out.items.emplace_back(name, value);
    }
    if (!c.eat(')')) return bad(why, n, "parameters: truncated");
    return true;
}

bool mode_word(const char *w, ModeWord &m) {
    m = ModeWord();
    size_t len = std::strlen(w);
    auto side_of = [&](const char *base, int &team) {
        size_t b = std::strlen(base);
        if (len != b + 2 || std::strncmp(w, base, b) != 0 || w[b] != '_') return false;
        if (w[b + 1] == 'l') team = 0;
        else if (w[b + 1] == 'r') team = 1;
        else return false;
        return true;
    };
    int t = -1;
    if (std::strcmp(w, "before_kick_off") == 0) { m.mode = TP_MODE_BEFORE_KICK_OFF; return true; }
    if (std::strcmp(w, "play_on") == 0 || std::strcmp(w, "drop_ball") == 0) { m.mode = TP_MODE_PLAY_ON; return true; }
    if (std::strcmp(w, "half_time") == 0) { m.mode = TP_MODE_BEFORE_KICK_OFF; m.half_time = true; return true; }
    if (std::strcmp(w, "time_over") == 0) { m.mode = TP_MODE_TIME_OVER; m.time_over = true; return true; }
    struct { const char *base; int mode; bool foul_of_side; } restarts[] = {
        {"kick_off", TP_MODE_KICK_OFF, false}, {"kick_in", TP_MODE_KICK_IN, false},
        {"corner_kick", TP_MODE_CORNER_KICK, false}, {"goal_kick", TP_MODE_GOAL_KICK, false},
        {"free_kick", TP_MODE_FREE_KICK, false}, {"indirect_free_kick", TP_MODE_FREE_KICK, false},
        {"goalie_catch_ball", TP_MODE_FREE_KICK, false},
        // offences of the side named: the other side's free kick
        {"offside", TP_MODE_FREE_KICK, true}, {"back_pass", TP_MODE_FREE_KICK, true},
        {"free_kick_fault", TP_MODE_FREE_KICK, true}, {"catch_fault", TP_MODE_FREE_KICK, true},
        {"foul_charge", TP_MODE_FREE_KICK, true}, {"foul_push", TP_MODE_FREE_KICK, true},
        {"foul_multiple_attack", TP_MODE_FREE_KICK, true}, {"foul_ballout", TP_MODE_FREE_KICK, true},
        {"illegal_defense", TP_MODE_FREE_KICK, true},
    };
    for (const auto &r : restarts)
        if (side_of(r.base, t)) {
            m.mode = r.mode;
            m.team = r.foul_of_side ? 1 - t : t;
            m.foul = r.foul_of_side;
            return true;
        }
    // goal_l_3: the left team's third goal
    if (len >= 8 && std::strncmp(w, "goal_", 5) == 0 && (w[5] == 'l' || w[5] == 'r') && w[6] == '_') {
        char *e = nullptr;
        long g = std::strtol(w + 7, &e, 10);
        if (*e != 0 || g < 1 || g > 1000) return false;
        m.mode = TP_MODE_GOAL;
        m.team = w[5] == 'r';
        m.goal = true;
        m.goals = int(g);
        return true;
    }
    return false;
}

}  // namespace rcss
}  // namespace tp
