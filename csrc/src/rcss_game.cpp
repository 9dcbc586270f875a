// rcss_game.cpp -- the clients of a game on rcssserver: connection, the synch loop, the referee's voice,
// the players' perception and thinking, and their commands as text.
#include "rcss_game.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>

namespace tp {

namespace {
constexpr size_t kMaxDatagram = 8192;   // rcssserver's messages are at most 8 KiB

int64_t now_ms() {
    using namespace std::chrono;
    return duration_cast<milliseconds>(steady_clock::now().time_since_epoch()).count();
}
const char *view_word(int v) { return v == TP_VIEW_NARROW ? "narrow" : (v == TP_VIEW_WIDE ? "wide" : "normal"); }
}  // namespace

RcssGame::~RcssGame() { close_all(); }

void RcssGame::close_all() {
    for (Client &c : client_) {
        if (c.fd < 0) continue;
        if (c.connected) send_text(int(&c - client_), "(bye)");
        ::close(c.fd);
        c.fd = -1;
        c.connected = false;
    }
}

bool RcssGame::send_text(int i, const char *text) {
    Client &c = client_[i];
    const size_t n = std::strlen(text) + 1;   // rcssserver's clients send the NUL too
    const ssize_t k = ::sendto(c.fd, text, n, 0, reinterpret_cast<const sockaddr *>(c.addr), socklen_t(c.addr_len));
    if (k != ssize_t(n)) return fail("player %d: could not send to the server: %s", i, std::strerror(errno));
    return true;
}

bool RcssGame::init(const tp_match_def &d, const char *host, int port, int sides, const char *name_left,
                    const char *name_right, int timeout_ms, const char *netns) {
    if (!params_validate(d.params, err, sizeof err)) return false;
    for (int k = 0; k < 2; ++k)
        if (!validate_team(d.team[k], k, d.params, err, sizeof err)) return false;
    if (!host || !name_left || !name_right) return bad("host and team names must not be null");
    if (port < 1 || port > 65535) return bad("port %d outside 1..65535", port);
    in_addr probe{};
    if (::inet_pton(AF_INET, host, &probe) != 1) return bad("host '%s' is not an IPv4 address", host);
    trivial_ = (sides & TP_RCSS_TRIVIAL) != 0;
    sides &= ~TP_RCSS_TRIVIAL;
    any_side_ = sides == TP_RCSS_ANY_SIDE;
    if ((sides < 1 || sides > 3) && !any_side_)
        return bad("sides %d must be 1 (left), 2 (right), 3 (both) or TP_RCSS_ANY_SIDE, with TP_RCSS_TRIVIAL or not", sides);
    if (timeout_ms < 100 || timeout_ms > 600000) return bad("timeout_ms %d outside 100..600000", timeout_ms);
    const char *names[2] = {name_left, name_right};
    for (int t = 0; t < 2; ++t) {
        const size_t n = std::strlen(names[t]);
        if (n == 0 || n > 15) return bad("team %d: name '%s' must have 1..15 characters", t, names[t]);
        for (size_t k = 0; k < n; ++k) {
            const char ch = names[t][k];
            if (!((ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' || ch == '-'))
                return bad("team %d: name '%s' may hold only letters, digits, '_' and '-' (rcssserver's rule)", t, names[t]);
        }
        name_[t] = names[t];
    }
    if ((sides & 3) == 3 && name_[0] == name_[1]) return bad("the two teams need different names ('%s')", names[0]);
    for (int t = 0; t < 2; ++t)
        if ((sides >> t & 1) && d.team[t].kind == TP_TEAM_COMMANDS)
            return bad("team %d is of kind commands: a game on rcssserver is played by the players' brains", t);
    def_ = d;
    sides_ = sides;
    timeout_ms_ = timeout_ms;
    if (!make_sockets(netns)) return false;
    if (any_side_) {
        // One team (def.team[0]), on the side the server gives it: its first player learns which.
        client_[0].ours = true;
        lead_ = 0;
        if (!connect_one(0, host, port)) return false;
        if (seat_side_ == 1) {
            def_.team[1] = def_.team[0];
            def_.team[0].kind = TP_TEAM_IDLE;
            name_[1] = name_[0];
            ::close(client_[TP_TEAM_SIZE].fd);
            client_[TP_TEAM_SIZE] = client_[0];
            client_[0] = Client();
            sides_ = 2;
        } else {
            sides_ = 1;
        }
        lead_ = -1;
    }
    // The players' idea of their view is what rcssserver gives in synch_see mode: the normal cone is
    // 4/3 of visible_angle, a sight every second cycle (Player::synch_see); narrow is the core's.
    tp_match_def pd = def_;
    pd.params.visible_angle = def_.params.visible_angle * 4.0f / 3.0f;
    pd.params.sight_interval_ms = 2.0f * def_.params.cycle_ms;
    for (int t = 0; t < 2; ++t)
        if (!(sides_ >> t & 1)) pd.team[t].kind = TP_TEAM_IDLE;   // another process's team: not thought for here
    view_params_ = pd.params;
    players.init(pd);
    for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
        client_[i].ours = (sides_ >> team_of(i) & 1) && players.brain[i].on_pitch;
        client_[i].need_move = client_[i].ours;   // to the kick-off spots at the first think
        if (client_[i].ours && lead_ < 0) lead_ = i;
    }
    if (lead_ < 0) return fail("no player of the teams played here is on the pitch");
    for (int i = 0; i < TP_NUM_PLAYERS; ++i)
        if (client_[i].ours && !client_[i].connected && !connect_one(i, host, port)) return false;
    // Everyone waits for the parameters (they come right after the lead's init).
    const int64_t t0 = now_ms();
    while (!params_checked_) {
        if (now_ms() - t0 > timeout_ms_) return fail("the server sent no server_param and player_param within %.1f s", timeout_ms_ / 1000.0);
        if (!pump(50, true)) return false;
    }
    // Thinks of the round the last player joined in are answered at once; the game's first round starts
    // in the quiet after it (before the kick-off the server sleeps 50 ms between rounds: Stadium::doSendThink),
    // so that every player of the first round the players think in has its think from that round.
    while (now_ms() - last_rx_ms_ < 20) {
        if (now_ms() - t0 > timeout_ms_) return fail("the server never paused between its thinks before the kick-off");
        if (!pump(5, true)) return false;
    }
    return true;
}

// The sockets of every player that may play here, made at once: in the server's network namespace when
// it runs in one (a socket stays in the namespace it was made in), this thread back in its own after.
bool RcssGame::make_sockets(const char *netns) {
    int own = -1, target = -1;
    if (netns && *netns) {
        own = ::open("/proc/thread-self/ns/net", O_RDONLY | O_CLOEXEC);
        target = ::open(netns, O_RDONLY | O_CLOEXEC);
        if (own < 0 || target < 0 || ::setns(target, CLONE_NEWNET) != 0) {
            const int e = errno;
            if (own >= 0) ::close(own);
            if (target >= 0) ::close(target);
            return fail("cannot enter the server's network namespace %s: %s", netns, std::strerror(e));
        }
    }
    bool ok = true;
    for (int i = 0; i < TP_NUM_PLAYERS && ok; ++i) {
        client_[i].fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
        if (client_[i].fd < 0) ok = fail("player %d: no socket: %s", i, std::strerror(errno));
    }
    if (own >= 0) {
        if (::setns(own, CLONE_NEWNET) != 0) ok = fail("cannot return to this process's network namespace: %s", std::strerror(errno));
        ::close(own);
        ::close(target);
    }
    return ok;
}

bool RcssGame::connect_one(int i, const char *host, int port) {
    Client &c = client_[i];
    if (c.fd < 0) return fail("player %d: no socket", i);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(uint16_t(port));
    if (::inet_pton(AF_INET, host, &a.sin_addr) != 1) return fail("host '%s' is not an IPv4 address", host);
    std::memcpy(c.addr, &a, sizeof a);
    c.addr_len = sizeof a;
    const int t = team_of(i);
    char msg[96];
    std::snprintf(msg, sizeof msg, "(init %s (version 15)%s)", name_[t].c_str(),
                  i % TP_TEAM_SIZE == def_.team[t].goalie ? " (goalie)" : "");
    if (!send_text(i, msg)) return false;
    const int64_t t0 = now_ms();
    while (!c.connected) {
        if (now_ms() - t0 > timeout_ms_)
            return fail("player %d: the server at %s:%d did not answer its init within %.1f s", i, host, port, timeout_ms_ / 1000.0);
        if (!pump(50, true)) return false;
    }
    std::snprintf(msg, sizeof msg, "(synch_see)");
    if (!send_text(i, msg)) return false;
    const int vm = def_.team[t].view_mode;
    if (vm != TP_VIEW_NORMAL) {
        std::snprintf(msg, sizeof msg, "(change_view %s high)", view_word(vm));
        if (!send_text(i, msg)) return false;
    }
    return true;
}

// Reads every datagram that has come within wait_ms (at least one poll).
bool RcssGame::pump(int wait_ms, bool connecting) {
    pollfd fds[TP_NUM_PLAYERS];
    int who[TP_NUM_PLAYERS], n = 0;
    for (int i = 0; i < TP_NUM_PLAYERS; ++i)
        if (client_[i].fd >= 0) { fds[n] = pollfd{client_[i].fd, POLLIN, 0}; who[n++] = i; }
    const int r = ::poll(fds, nfds_t(n), wait_ms);
    if (r < 0) return errno == EINTR ? true : fail("poll failed: %s", std::strerror(errno));
    char buf[kMaxDatagram + 1];
    for (int k = 0; k < n; ++k) {
        if (!(fds[k].revents & POLLIN)) continue;
        const int i = who[k];
        for (;;) {
            sockaddr_in from{};
            socklen_t flen = sizeof from;
            const ssize_t got = ::recvfrom(client_[i].fd, buf, kMaxDatagram, 0, reinterpret_cast<sockaddr *>(&from), &flen);
            if (got < 0) {
                if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) break;
                if (errno == ECONNREFUSED) return fail("player %d: the server is gone (connection refused)", i);
                return fail("player %d: receive failed: %s", i, std::strerror(errno));
            }
            buf[got] = 0;
            sockaddr_in server{};
            std::memcpy(&server, client_[i].addr, sizeof server);
            if (from.sin_addr.s_addr != server.sin_addr.s_addr) continue;   // not the server's host: ignored
            if (!client_[i].connected) {   // the server answers an init from the client's own port
                std::memcpy(client_[i].addr, &from, sizeof from);
                client_[i].addr_len = flen;
            } else if (from.sin_port != server.sin_port) {
                continue;                  // another port of the server's host: not this client's server
            }
            if (!handle(i, buf, size_t(got), connecting)) return false;
        }
    }
    return true;
}

bool RcssGame::handle(int i, const char *msg, size_t len, bool connecting) {
    Client &c = client_[i];
    char why[160] = {0};
    last_rx_ms_ = now_ms();
    const rcss::MsgKind kind = rcss::message_kind(msg, len);
    auto refused = [&](const char *what) {
        ++malformed;
        char head[48];
        std::snprintf(head, sizeof head, "%.40s", msg);
        for (char *p = head; *p; ++p) if (*p == '\n') *p = ' ';
        return fail("player %d: a malformed %s message from the server at cycle %d (%s): '%s...'", i, what, cycle, why, head);
    };
    switch (kind) {
    case rcss::kMsgInit: {
        rcss::InitMsg im;
        if (!rcss::parse_init(msg, len, im, why, sizeof why)) return refused("init");
        const int t = team_of(i);
        if (any_side_ && seat_side_ < 0) seat_side_ = im.side;
        else if (im.side != t)
            return fail("player %d: the server put team '%s' on the %s side, not the %s (another team connected first?)", i,
                        name_[t].c_str(), im.side ? "right" : "left", t ? "right" : "left");
        if (im.unum != i % TP_TEAM_SIZE + 1)
            return fail("player %d: the server gave it uniform number %d, not %d", i, im.unum, i % TP_TEAM_SIZE + 1);
        c.connected = true;
        rcss::ModeWord mw;
        if (rcss::mode_word(im.mode, mw) && mw.mode >= 0) play_mode = mw.mode;
        return true;
    }
    case rcss::kMsgServerParam:
        if (i != lead_) return true;
        if (!rcss::parse_params(msg, len, server_params_, why, sizeof why)) return refused("server_param");
        return true;
    case rcss::kMsgPlayerParam:
        if (i != lead_) return true;
        if (!rcss::parse_params(msg, len, player_params_, why, sizeof why)) return refused("player_param");
        if (!rcss::check_params(def_.params, server_params_, player_params_, why, sizeof why))
            return fail("rcssserver's parameters differ from the preset: %s", why);
        params_checked_ = true;
        return true;
    case rcss::kMsgSenseBody:
        if (trivial_) return true;
        if (!rcss::parse_sense_body(msg, len, c.sb, why, sizeof why)) return refused("sense_body");
        c.got_sb = true;
        return true;
    case rcss::kMsgSee:
        if (trivial_) return true;
        if (!rcss::parse_see(msg, len, c.see, why, sizeof why)) return refused("see");
        c.got_see = true;
        return true;
    case rcss::kMsgHear: {
        rcss::HearMsg h;
        if (!rcss::parse_hear(msg, len, h, why, sizeof why)) return refused("hear");
        if (i == lead_ && h.referee) referee(h);
        return true;
    }
    case rcss::kMsgThink:
        if (trivial_) return send_text(i, connecting ? "(done)" : "(turn 1)(done)");
        if (connecting || !params_checked_) return send_text(i, "(done)");   // nobody thinks before all are in
        c.got_think = true;
        return true;
    case rcss::kMsgError: {
        char what[80];
        std::snprintf(what, sizeof what, "%.70s", msg);
        return fail("player %d: the server answered %s (cycle %d)", i, what, cycle);
    }
    default:
        return true;   // ok, warning, player_type, change_player_type: nothing to do
    }
}

// The referee's voice, as every player hears it: the play mode, the calls the players' outcome records
// close on, and the score.
void RcssGame::referee(const rcss::HearMsg &h) {
    rcss::ModeWord m;
    if (!rcss::mode_word(h.word, m)) return;   // a word that names no play mode (human_judge...)
    const int prev = play_mode;
    auto call = [&](int kind, int mode, int team, Vec2 at) {
        RefereeCall rc;
        rc.kind = kind;
        rc.cycle = h.time;
        rc.mode = mode;
        rc.team = team;
        rc.at = at;
        players.hear(rc);
    };
    const Vec2 ball = ball_guess();
    if (m.goal) {
        score[m.team] = m.goals;
        call(kCallOut, TP_MODE_GOAL, m.team, Vec2(m.team == 0 ? 52.5f : -52.5f, clampf(ball.y, -7.0f, 7.0f)));
    } else if (m.mode == TP_MODE_KICK_IN || m.mode == TP_MODE_CORNER_KICK || m.mode == TP_MODE_GOAL_KICK) {
        const Vec2 at(clampf(ball.x, -52.5f, 52.5f), clampf(ball.y, -34.0f, 34.0f));
        call(kCallOut, m.mode, m.team, at);
    } else if (m.half_time || m.time_over) {
        call(kCallHalfEnd, -1, -1, Vec2());
        if (m.half_time) {
            call(kCallHalfTime, -1, -1, Vec2());
            for (Client &c : client_) c.self.recovery = 1;   // the break restores every player
        }
    }
    play_mode = m.mode;
    if (m.time_over) game_over = true;
    if ((m.mode == TP_MODE_BEFORE_KICK_OFF || m.mode == TP_MODE_GOAL) && prev != m.mode) {
        for (Client &c : client_) c.need_move = c.ours;
        call(kCallKickOff, -1, -1, Vec2());
    }
    Referee r = players.now;
    r.play_mode = m.mode;
    r.mode_team = m.mode == TP_MODE_GOAL || is_restart(m.mode) ? m.team : -1;
    if (m.mode == TP_MODE_KICK_OFF && m.team < 0) r.mode_team = -1;
    players.hear(r);
}

// Where the ball left the pitch, as well as the players know: the freshest estimate among them.
Vec2 RcssGame::ball_guess() const {
    int best = -1;
    int32_t seen = -1;
    for (int i = 0; i < TP_NUM_PLAYERS; ++i)
        if (client_[i].ours && players.brain[i].wm.ball.seen > seen) { seen = players.brain[i].wm.ball.seen; best = i; }
    if (best < 0) return Vec2();
    const Estimate &b = players.brain[best].wm.ball;
    return b.pos + b.vel;
}

bool RcssGame::collect() {
    const int64_t t0 = now_ms();
    for (;;) {
        if (game_over) return true;   // time_over: the server ends without another think
        bool all = true;
        for (const Client &c : client_)
            if (c.ours && !c.got_think) all = false;
        if (all) return true;
        if (now_ms() - t0 > timeout_ms_)
            return fail("no (think) from the server for %.1f s (cycle %d): it hangs or is gone", timeout_ms_ / 1000.0, cycle);
        if (!pump(20, false)) return false;
    }
}

void RcssGame::perceive() {
    Referee r = players.now;
    r.cycle = cycle;
    r.half = cycle >= def_.params.half_cycles ? 2 : 1;
    r.attack_sign[0] = 1;
    r.attack_sign[1] = -1;
    players.hear(r);
    for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
        Client &c = client_[i];
        if (!c.ours) continue;
        if (c.got_sb) rcss::on_sense_body(view_params_, c.self, c.sb, c.last_turn);
        c.last_turn = 0;
        Sensation &s = c.sense;
        s.sees = c.got_see && rcss::localise(view_params_, c.self, c.see, name_[team_of(i)].c_str(), team_of(i), s.see);
        s.body.pos = c.self.pos;
        s.body.vel = c.self.vel;
        s.body.body = c.self.body;
        s.body.neck = c.self.neck;
        s.body.stamina = c.sb.stamina;
        s.body.effort = c.sb.effort;
        s.body.recovery = c.self.recovery;
        s.body.catch_ban = c.self.catch_ban;
        players.perceive(i, s);
        c.got_sb = c.got_see = false;
    }
    players.update_records();
}

void RcssGame::send_commands() {
    char text[160];
    for (int i = 0; i < TP_NUM_PLAYERS; ++i) {
        Client &c = client_[i];
        if (!c.ours) continue;
        tp_command q = cmd_[i];
        const int t = team_of(i);
        if (c.need_move && (play_mode == TP_MODE_BEFORE_KICK_OFF || play_mode == TP_MODE_GOAL)) {
            // rcssserver places nobody for a kick-off: the clients move there (as librcsc's do), to the
            // spots the core's referee would use.
            const int kicking = play_mode == TP_MODE_GOAL ? 1 - players.now.mode_team : (players.now.half - 1) % 2;
            Vec2 spots[TP_TEAM_SIZE];
            players.team[t].sheet.kick_off_spots(t == kicking, players.on_pitch_mask(t), cycle, def_.params, spots);
            const Vec2 at = spots[i % TP_TEAM_SIZE];
            q = tp_command{};
            q.kind = TP_CMD_MOVE;
            q.a = at.x;
            q.b = at.y;
            c.self.pos = players.to_field(t, at);
            c.self.vel = Vec2();
            c.need_move = false;
        }
        if (q.kind == TP_CMD_TURN) c.last_turn = q.a;
        if (q.kind == TP_CMD_CATCH) c.self.catch_ban = def_.params.catch_ban_cycles;
        rcss::command_text(q, text, sizeof text - 8);
        std::strcat(text, "(done)");
        if (!send_text(i, text)) return;
        c.got_think = false;
    }
}

bool RcssGame::run(int max_cycles, tp_run_info *info) {
    if (!info) return fail("info is null");
    if (max_cycles < 0) return fail("max_cycles %d is negative", max_cycles);
    if (failed) return false;
    if (players.n_pending > 0)
        return fail("%d decisions are pending: answer them with tp_rcss_decide first", players.n_pending);
    std::memset(info, 0, sizeof *info);
    info->reason = TP_RUN_CYCLES;
    int ran = 0;
    if (trivial_) {   // the floor: the server's clock runs on; nothing is perceived or thought here
        last_rx_ms_ = now_ms();
        while (!game_over) {
            if (!pump(20, false)) return false;
            if (now_ms() - last_rx_ms_ > timeout_ms_)
                return fail("no message from the server for %.1f s: it hangs or is gone", timeout_ms_ / 1000.0);
        }
        info->reason = TP_RUN_GAME_OVER;
        close_all();
        return true;
    }
    if (pending_send_) {   // the decisions of this cycle were answered: the rest of the team thinks on
        players.think(cmd_);
        send_commands();
        pending_send_ = false;
        if (failed) return false;
    }
    while (!game_over && ran < max_cycles) {
        if (!collect()) return false;
        if (game_over) break;
        for (const Client &c : client_)
            if (c.ours && c.got_sb) { cycle = c.sb.time; break; }
        perceive();
        ++ran;
        ++cycles_run;
        if (game_over) break;
        if (!players.think(cmd_)) {
            info->reason = TP_RUN_DECISION;
            pending_send_ = true;
            break;
        }
        send_commands();
        if (failed) return false;
    }
    if (game_over && info->reason != TP_RUN_DECISION) {
        info->reason = TP_RUN_GAME_OVER;
        close_all();
    }
    info->cycles_run = ran;
    info->n_decisions = players.n_pending;
    info->n_outcomes = int32_t(players.outcomes.size() - players.outcomes_head);
    return true;
}

bool RcssGame::decide(int n, const int32_t *actions, const int32_t *features) {
    return players.answer(n, actions, features, err, sizeof err);
}

bool RcssGame::pass_attrs(int k, float *out, int capacity) {
    const int n_pending = players.n_pending;
    if (n_pending <= 0 || k < 0 || k >= n_pending) return fail("decision %d is not pending (%d pending)", k, n_pending);
    const tp_decision &d = players.decisions[k];
    if (!out) return fail("out is null");
    if (capacity < d.n_targets * TP_NUM_PASS_ATTRS)
        return fail("capacity %d is less than n_targets * TP_NUM_PASS_ATTRS = %d", capacity, d.n_targets * TP_NUM_PASS_ATTRS);
    const tp_team_def &td = players.team[d.team].sheet.def;
    Vec2 targets[TP_MAX_TARGETS];
    for (int a = 0; a < d.n_targets; ++a) targets[a] = Vec2(td.targets[a][0], td.targets[a][1]);
    players.pass_attributes_all(d.player, targets, d.n_targets, out);
    return true;
}

// A team's pass-evaluation tree (e = dt), checked as tp_match_set_pass_model checks it.
bool RcssGame::set_pass_model(int t, const tp_pass_model_node *nodes, int n) {
    return players.set_pass_model(t, nodes, n, err, sizeof err);
}

}  // namespace tp
