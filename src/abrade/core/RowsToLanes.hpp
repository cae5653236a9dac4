#pragma once
/// Rows of a few numbers (the records of 8 spheres, say) turned into lanes (a vector of 8 per
/// number), with GCC's vector extension: the compiler maps the vectors and their shuffles onto
/// the machine's vector instructions (AVX-512: a 256-bit load per row, then 12 shuffles for 32
/// numbers, where a vectorised loop reading the records through an index loads and inserts every
/// number on its own; docs/performance.md, session 32).

#include "abrade/core/Types.hpp"

#include <cstring>

namespace abrade {

using Row2 = Real __attribute__((vector_size(2 * sizeof(Real))));
using Row4 = Real __attribute__((vector_size(4 * sizeof(Real))));
using Lanes8 = Real __attribute__((vector_size(8 * sizeof(Real))));

/// The numbers p[0 .. size of row) into `row` (no alignment needed). An out parameter, not a
/// return value: a vector returned by value changes the calling convention between builds with
/// and without AVX, which compilers warn of (-Wpsabi) in the builds without.
template <class Row> inline void loadRow(const Real* p, Row& row) {
    std::memcpy(&row, p, sizeof row);
}

/// The 8 lanes stored at p[0 .. 8) (no alignment needed).
inline void storeLanes(const Lanes8& lanes, Real* p) {
    std::memcpy(p, &lanes, sizeof lanes);
}

/// Rows of 4 numbers as 4 vectors of 8 lanes: lanes[c][j] = rows[j][c], stored at out0..out3
/// (8 numbers each).
inline void rowsToLanes(const Row4 (&rows)[8], Real* out0, Real* out1, Real* out2, Real* out3) {
    // Rows j and j + 4 side by side: t_j = (a_j b_j c_j d_j a_j+4 b_j+4 c_j+4 d_j+4).
    const Lanes8 t0 = __builtin_shufflevector(rows[0], rows[4], 0, 1, 2, 3, 4, 5, 6, 7);
    const Lanes8 t1 = __builtin_shufflevector(rows[1], rows[5], 0, 1, 2, 3, 4, 5, 6, 7);
    const Lanes8 t2 = __builtin_shufflevector(rows[2], rows[6], 0, 1, 2, 3, 4, 5, 6, 7);
    const Lanes8 t3 = __builtin_shufflevector(rows[3], rows[7], 0, 1, 2, 3, 4, 5, 6, 7);
    // Interleaved in pairs: u0 = (a0 a1 c0 c1 a4 a5 c4 c5), u1 = (b0 b1 d0 d1 b4 b5 d4 d5), u2 and
    // u3 the same of rows 2, 3, 6, 7.
    const Lanes8 u0 = __builtin_shufflevector(t0, t1, 0, 8, 2, 10, 4, 12, 6, 14);
    const Lanes8 u1 = __builtin_shufflevector(t0, t1, 1, 9, 3, 11, 5, 13, 7, 15);
    const Lanes8 u2 = __builtin_shufflevector(t2, t3, 0, 8, 2, 10, 4, 12, 6, 14);
    const Lanes8 u3 = __builtin_shufflevector(t2, t3, 1, 9, 3, 11, 5, 13, 7, 15);
    const Lanes8 a = __builtin_shufflevector(u0, u2, 0, 1, 8, 9, 4, 5, 12, 13);
    const Lanes8 c = __builtin_shufflevector(u0, u2, 2, 3, 10, 11, 6, 7, 14, 15);
    const Lanes8 b = __builtin_shufflevector(u1, u3, 0, 1, 8, 9, 4, 5, 12, 13);
    const Lanes8 d = __builtin_shufflevector(u1, u3, 2, 3, 10, 11, 6, 7, 14, 15);
    storeLanes(a, out0);
    storeLanes(b, out1);
    storeLanes(c, out2);
    storeLanes(d, out3);
}

/// Rows of 2 numbers as 2 vectors of 8 lanes, stored at out0 and out1.
inline void rowsToLanes(const Row2 (&rows)[8], Real* out0, Real* out1) {
    const Row4 p0 = __builtin_shufflevector(rows[0], rows[1], 0, 1, 2, 3);
    const Row4 p1 = __builtin_shufflevector(rows[2], rows[3], 0, 1, 2, 3);
    const Row4 p2 = __builtin_shufflevector(rows[4], rows[5], 0, 1, 2, 3);
    const Row4 p3 = __builtin_shufflevector(rows[6], rows[7], 0, 1, 2, 3);
    // (a0 b0 a1 b1 a2 b2 a3 b3) and the same of rows 4–7.
    const Lanes8 q0 = __builtin_shufflevector(p0, p1, 0, 1, 2, 3, 4, 5, 6, 7);
    const Lanes8 q1 = __builtin_shufflevector(p2, p3, 0, 1, 2, 3, 4, 5, 6, 7);
    const Lanes8 a = __builtin_shufflevector(q0, q1, 0, 2, 4, 6, 8, 10, 12, 14);
    const Lanes8 b = __builtin_shufflevector(q0, q1, 1, 3, 5, 7, 9, 11, 13, 15);
    storeLanes(a, out0);
    storeLanes(b, out1);
}

} // namespace abrade
