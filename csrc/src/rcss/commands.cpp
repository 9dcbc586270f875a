// commands.cpp -- the players' commands as rcssserver's text: one body command and a turn_neck, in one
// message (the server takes both in a cycle).
#include <cstdio>

#include "rcss.hpp"

namespace tp {
namespace rcss {

size_t command_text(const tp_command &c, char *buf, size_t n) {
    if (n == 0) return 0;
    int k = 0;
    switch (c.kind) {
    case TP_CMD_DASH: k = std::snprintf(buf, n, "(dash %.6g)", double(c.a)); break;
    case TP_CMD_TURN: k = std::snprintf(buf, n, "(turn %.6g)", double(c.a)); break;
    case TP_CMD_KICK: k = std::snprintf(buf, n, "(kick %.6g %.6g)", double(c.a), double(c.b)); break;
    case TP_CMD_CATCH: k = std::snprintf(buf, n, "(catch %.6g)", double(c.b)); break;
    case TP_CMD_MOVE: k = std::snprintf(buf, n, "(move %.6g %.6g)", double(c.a), double(c.b)); break;
    default: buf[0] = 0; break;
    }
    if (k < 0 || size_t(k) >= n) { buf[0] = 0; return 0; }
    if (c.neck != 0) {
        int m = std::snprintf(buf + k, n - size_t(k), "(turn_neck %.6g)", double(c.neck));
        if (m < 0 || size_t(k + m) >= n) { buf[k] = 0; return size_t(k); }
        k += m;
    }
    return size_t(k);
}

}  // namespace rcss
}  // namespace tp
