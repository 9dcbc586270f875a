// lanes.hpp -- four lanes of float or int32 in GCC's and Clang's vector extension, for the loops that test
// or compute four players, pairs or cycles at once. Each operator works lane by lane, IEEE float as in
// scalar code (the same operations, value by value, as a loop would do); a comparison gives -1 (true) or 0
// in each lane.
#pragma once

#include <cstdint>
#include <cstring>

#include "common.hpp"

namespace tp {

typedef float F4 __attribute__((vector_size(16)));
typedef int32_t I4 __attribute__((vector_size(16)));
typedef float F2 __attribute__((vector_size(8)));

inline F4 splat4(float x) { return F4{x, x, x, x}; }

inline F4 load4(const float *p) {
    F4 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

// Bit l set where lane l of a comparison is true.
inline unsigned lane_bits(I4 m) {
#if defined(__SSE__)
    return unsigned(__builtin_ia32_movmskps(F4(m)));
#else
    return unsigned((m[0] & 1) | (m[1] & 2) | (m[2] & 4) | (m[3] & 8));
#endif
}

// IEEE square roots, lane by lane (as std::sqrt).
inline F4 sqrt4(F4 v) {
#if defined(__SSE__)
    return __builtin_ia32_sqrtps(v);
#else
    return F4{std::sqrt(v[0]), std::sqrt(v[1]), std::sqrt(v[2]), std::sqrt(v[3])};
#endif
}

// common.hpp's round_f, four at a time and without its jump (which a sign that comes at random guesses
// wrong half the time): the same sum t, then its truncation, as round_f's for every finite v: below 2^23
// through 32-bit integers, and from 2^23 up t itself, which is then already whole.
inline F4 round4(F4 v) {
    const F4 t = v + (v >= 0.0f ? splat4(0.5f) : splat4(-0.5f));
    const I4 sign = {INT32_MAX, INT32_MAX, INT32_MAX, INT32_MAX};
    const F4 truncated = __builtin_convertvector(__builtin_convertvector(t, I4), F4);
    return F4(I4(t) & sign) < 8388608.0f ? truncated : t;
}

// common.hpp's fast_atan2_deg, four at a time: the same operations in the same order, each of its tests a
// choice between two lanes instead of a jump.
inline F4 fast_atan2_deg4(F4 y, F4 x) {
    const I4 sign = {INT32_MAX, INT32_MAX, INT32_MAX, INT32_MAX};
    const F4 ax = F4(I4(x) & sign), ay = F4(I4(y) & sign);
    const I4 x_larger = ax > ay;
    const F4 mx = x_larger ? ax : ay, mn = x_larger ? ay : ax;
    const F4 a = mn / mx, s = a * a;
    F4 r = ((((-0.0117212f * s + 0.05265332f) * s - 0.11643287f) * s + 0.19354346f) * s - 0.33262347f) * s * a +
           0.99997726f * a;
    r = ay > ax ? 1.57079637f - r : r;
    r = x < 0.0f ? 3.14159274f - r : r;
    r = y < 0.0f ? -r : r;
    return mx == 0.0f ? splat4(0.0f) : r * (180.0f / kPi);
}

}  // namespace tp
