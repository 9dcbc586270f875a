// lanes.hpp -- four lanes of float or int32 in GCC's and Clang's vector extension, for the loops that test
// or compute four players, pairs or cycles at once. Each operator works lane by lane, IEEE float as in
// scalar code (the same operations, value by value, as a loop would do); a comparison gives -1 (true) or 0
// in each lane.
#pragma once

#include <cstdint>
#include <cstring>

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

}  // namespace tp
