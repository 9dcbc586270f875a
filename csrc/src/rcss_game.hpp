// rcss_game.hpp -- a game on the real rcssserver: the players of players/ (unchanged) as its clients, one
// UDP socket each, in synch mode. The same decision protocol as a core match (run until decisions are
// pending, decide, run on), with the cycle driven by the server's (think): each cycle the messages of
// every client are read (sense_body, see, hear), the players localise themselves and perceive, the open
// outcome records are updated, the players think, and every think is answered with the commands and
// (done). Built, like players/, without the core's server on its include path.
#pragma once

#include <string>

#include "players.hpp"
#include "rcss/rcss.hpp"

namespace tp {

class RcssGame {
public:
    ~RcssGame();
    // Connects the clients of the teams in `sides` (bit t: team t, 0 left, 1 right) to host:port, checks
    // the server's parameters against def.params; false with err.
    bool init(const tp_match_def &def, const char *host, int port, int sides, const char *name_left,
              const char *name_right, int timeout_ms, const char *netns = nullptr);
    bool run(int max_cycles, tp_run_info *info);
    bool decide(int n, const int32_t *actions, const int32_t *features);
    bool pass_attrs(int k, float *out, int capacity);
    bool set_pass_model(int team, const tp_pass_model_node *nodes, int n);
    void close_all();   // (bye) from every client, sockets closed

    char err[TP_ERROR_LEN] = {0};
    template <class... A> bool bad(const char *f, A... a) {   // a bad argument (TP_ERR_ARG)
        fmt(err, sizeof err, f, a...);
        return false;
    }
    template <class... A> bool fail(const char *f, A... a) {   // the game failed (TP_ERR_STATE from then on)
        fmt(err, sizeof err, f, a...);
        failed = true;
        return false;
    }

    Players players;
    int32_t score[2] = {0, 0};   // as the referee called the goals
    int32_t cycle = 0;           // the server's clock
    int32_t play_mode = TP_MODE_BEFORE_KICK_OFF;
    bool game_over = false, failed = false;
    int32_t cycles_run = 0;      // server cycles seen since the start
    int32_t malformed = 0;       // messages refused by the parser (each fails the game)

private:
    struct Client {
        int fd = -1;
        bool connected = false, ours = false;
        unsigned char addr[32] = {};   // the server's address for this client (sockaddr_in)
        unsigned addr_len = 0;
        rcss::SelfModel self;
        rcss::SenseBodyMsg sb;
        bool got_sb = false, got_see = false, got_think = false, need_move = false;
        float last_turn = 0;
        rcss::SeeMsg see;
        Sensation sense;
    };
    Client client_[TP_NUM_PLAYERS];
    tp_match_def def_{};
    tp_params view_params_{};   // the players' view of the server: synch_see's cones and intervals
    std::string name_[2];
    int sides_ = 0, timeout_ms_ = 5000;
    int64_t last_rx_ms_ = 0;     // when the last datagram came
    bool any_side_ = false;      // TP_RCSS_ANY_SIDE: one team, on the side the server gives it
    int seat_side_ = -1;         // ... which the first init reply told
    bool trivial_ = false;       // TP_RCSS_TRIVIAL: clients that only answer each think (the bench's floor)
    bool params_checked_ = false, pending_send_ = false;
    int lead_ = -1;              // the client whose hear messages are the referee's voice
    tp_command cmd_[TP_NUM_PLAYERS] = {};
    rcss::ParamList server_params_, player_params_;

    bool connect_one(int i, const char *host, int port);
    bool make_sockets(const char *netns);         // every client's socket, in the server's namespace if given
    bool pump(int wait_ms, bool connecting);      // reads what has come; false on a failure
    bool handle(int i, const char *msg, size_t len, bool connecting);
    bool send_text(int i, const char *text);
    bool collect();                                // until every client has its (think)
    void referee(const rcss::HearMsg &h);
    void perceive();
    void send_commands();
    Vec2 ball_guess() const;
};

}  // namespace tp
