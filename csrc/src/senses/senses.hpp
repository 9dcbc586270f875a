// senses.hpp -- perception: reads the server's true state and tells each player what it senses
// (sensation.hpp). It owns what only perception uses: the schedule of each player's sights, the
// distance quantisation table and the random stream of the perception noise.
#pragma once

#include <vector>

#include "sensation.hpp"
#include "server.hpp"

namespace tp {

// The distance quantisation table as plain pointers and numbers: a sight copies it into locals once, since
// through `this` every lookup would load the vectors' pointers again (the see message it writes might
// alias them).
struct DistanceTable {
    const float *bound2, *value;
    int n, k_lo;
    float inv_step;
    float operator()(float d2) const;
};

struct Senses {
    void init(const Server &s, uint64_t seed);
    // Player i's sensations of this cycle: the body always; a see message when its sight is due (or every
    // cycle with perfect vision).
    void tell(const Server &s, int i, Sensation &out);
    // A see message now, off the schedule (the first look before the kick-off; perfect vision after the
    // trainer moved something).
    void look(const Server &s, int i, See &out);
    bool perfect(const Server &s, int i) const { return s.team[team_of(i)].def.perfect_vision != 0; }

    Rng rng;
    ViewModes view;
    float next_sight_ms[TP_NUM_PLAYERS] = {};
    float face_deg[TP_NUM_PLAYERS];            // each player's face (body + neck) at its last sight (NaN: none)
    Vec2 face_dir[TP_NUM_PLAYERS];             // polar(1, face_deg)
    std::vector<float> dq_bound2, dq_value;   // distance quantisation table
    int dq_k_lo = 0;
    float dq_inv_step = 10.0f;

    void build_distance_table(const tp_params &P);
    DistanceTable distance_table() const;
    void sight(const Server &s, int i, See &out);
    void perfect_sight(const Server &s, See &out) const;
};

// The server's distance quantisation, looked up in the table of build_distance_table.
inline float DistanceTable::operator()(float d2) const {
    // A cheap log2 from the float's bits guesses the bin; the exact bounds then settle it.
    uint32_t bits;
    std::memcpy(&bits, &d2, 4);
    float m;
    uint32_t mb = (bits & 0x007FFFFFu) | 0x3F800000u;
    std::memcpy(&m, &mb, 4);
    float log2_d2 = float(int((bits >> 23) & 0xFF) - 127) + (-0.34484843f * m + 2.02466578f) * m - 1.67487759f;
    int k = int(round_f(0.5f * 0.69314718f * log2_d2 * inv_step)) - k_lo;
    k = clampi(k, 0, n - 1);
    while (k > 0 && d2 <= bound2[k - 1]) --k;
    while (k < n - 1 && d2 > bound2[k]) ++k;
    return value[k];
}

inline DistanceTable Senses::distance_table() const {
    return DistanceTable{dq_bound2.data(), dq_value.data(), int(dq_value.size()), dq_k_lo, dq_inv_step};
}

}  // namespace tp
