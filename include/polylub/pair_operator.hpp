// polylub core: the pair resistance operator in compact form.
//
// The simplified form's pair resistance (physics.md §3; note Eqs. 12, 18, 22)
// and the implicit contact springs (contact_implicit.hpp, C5) share one block
// structure.  With A = X_A nn + Y_A P, P = I − nn, and [n]× the matrix of n×·,
// rows (F1, T1, F2, T2), columns (U1, ω1, U2, ω2), (F1, T1, F2, T2) = −R·V:
//
//   R_F1U1 = −R_F1U2 = A,            R_F1ω1 = Y_B^11 [n]×,   R_F1ω2 = Y_B^21 [n]×,   R_F2· = −R_F1·,
//   R_T1U1 = −R_T1U2 = −Y_B^11 [n]×, R_T1ω1 = Y_C^11 P,      R_T1ω2 = Y_C^12 P,
//   R_T2U1 = −R_T2U2 = −Y_B^21 [n]×, R_T2ω1 = Y_C^21 P,      R_T2ω2 = Y_C^22 P.      (P1)
//
// So a pair is n and eight scalars; its 6×6 blocks (sphere 1 = rows/columns
// 0–5, sphere 2 = 6–11) are
//   D_11 = [[A, B11], [−B11, Y_C^11 P]],  D_22 = [[A, −B21], [B21, Y_C^22 P]],
//   R_12 = [[−A, B21], [B11, Y_C^12 P]],  R_21 = [[−A, −B11], [−B21, Y_C^21 P]],
// Bk = Y_B^k1 [n]×.  This header is the one place that writes them: the
// kernels' closed-form matrix (kernels/pair_matrix.hpp), the engine's
// assembly and storage (src/engine/resistance_matrix.hpp, lubrication.hpp,
// contact_term.hpp) use it, and so do the engine's SIMD row kernels
// (src/engine/block_kernels.hpp, through coupling_row_madd).
#pragma once

#include <array>

#include "vec.hpp"

namespace polylub {

using Block6 = std::array<double, 36>;  // row-major 6×6

// The coupling part of a pair (its off-diagonal blocks R_12, R_21 and the
// translational block A): n and six scalars; the rotational diagonal
// scalars Y_C^11, Y_C^22 travel beside it (they enter the bodies' blocks only).
struct CompactPair {
  Vec3 n;
  double XA = 0, YA = 0, YB11 = 0, YB21 = 0, YC12 = 0, YC21 = 0;
};

// The sum of D_11 or D_22 of (P1) over a body's pairs, kept in the structure's
// 17 numbers and written into the body's 6×6 block once:
//     D_uu = Σ Y_A I + Σ (X_A − Y_A) nn,       D_ωω = Σ Y_C I − Σ Y_C nn,
//     D_uω = [b]×,  D_ωu = −[b]×,  b = Σ y n,  y = Y_B^11 (first) or −Y_B^21,
// the one home of these blocks (add_diagonal_block below is one pair of it).
struct DiagonalSum {
  double ya = 0, yc = 0;    // Σ Y_A, Σ Y_C
  double A[6] = {};         // Σ (X_A − Y_A) nn: xx, yy, zz, xy, xz, yz
  double C[6] = {};         // Σ Y_C nn, the same order
  double bx = 0, by = 0, bz = 0;

  void add(const CompactPair& c, double YC11, double YC22, bool first) noexcept {
    const Vec3& n = c.n;
    const double x = c.XA - c.YA, yc_ = first ? YC11 : YC22, y = first ? c.YB11 : -c.YB21;
    ya += c.YA;
    yc += yc_;
    const double nn[6] = {n.x * n.x, n.y * n.y, n.z * n.z, n.x * n.y, n.x * n.z, n.y * n.z};
    for (int t = 0; t < 6; ++t) {
      A[t] += x * nn[t];
      C[t] += yc_ * nn[t];
    }
    bx += y * n.x; by += y * n.y; bz += y * n.z;
  }
  // D += the sum (symmetric bit for bit).
  void add_to(Block6& D) const noexcept {
    const int ix[3][3] = {{0, 3, 4}, {3, 1, 5}, {4, 5, 2}};
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) {
        const double id = r == k ? 1.0 : 0.0;
        D[6 * r + k] += A[ix[r][k]] + id * ya;
        D[6 * (r + 3) + k + 3] += id * yc - C[ix[r][k]];
      }
    // D_uω += [b]×, whose rows are (0, −b_z, b_y), (b_z, 0, −b_x), (−b_y, b_x, 0); D_ωu −= [b]×
    D[4] -= bz;  D[5] += by;  D[9] += bz;  D[11] -= bx; D[15] -= by; D[16] += bx;
    D[19] += bz; D[20] -= by; D[24] -= bz; D[26] += bx; D[30] += by; D[31] -= bx;
  }
};

// D_11 (first) or D_22 of (P1), added to a body's block: DiagonalSum of one pair.
inline void add_diagonal_block(Block6& D, const CompactPair& c, double YC11, double YC22, bool first) noexcept {
  DiagonalSum sum;
  sum.add(c, YC11, YC22, first);
  sum.add_to(D);
}

// A coupling block of (P1) as one sphere's row sees it: R_12 (the row of
// sphere 1, the columns of 2) or, lower, R_21, each of the form
//     [[−A, b1 [n]×], [b2 [n]×, c P]],   A = X_A nn + Y_A P,
// with R_12: b1 = Y_B^21, b2 = Y_B^11, c = Y_C^12 and R_21: b1 = −Y_B^11,
// b2 = −Y_B^21, c = Y_C^21.  T = double, or a lane type (the engine's SIMD
// row kernels, src/engine/block_kernels.hpp, four entries in the lanes).
template <class T>
struct CouplingRowT {
  T nx, ny, nz, xa, ya, b1, b2, c;  // n, X_A − Y_A, Y_A, b1, b2, c
};
using CouplingRow = CouplingRowT<double>;
inline CouplingRow coupling_row(const CompactPair& c, bool lower) noexcept {
  return {c.n.x, c.n.y, c.n.z, c.XA - c.YA, c.YA, lower ? -c.YB11 : c.YB21, lower ? -c.YB21 : c.YB11,
          lower ? c.YC21 : c.YC12};
}

// acc += R x for the block R of a row entry q (above), x = (u, ω) of the partner:
//     acc_u += −(X_A − Y_A)(n·u) n − Y_A u + b1 n × ω,
//     acc_ω += b2 n × u + c (ω − (n·ω) n).                                  (P1)
template <class T>
inline void coupling_row_madd(const CouplingRowT<T>& q, const T* x, T* acc) noexcept {
  const T ux = x[0], uy = x[1], uz = x[2], wx = x[3], wy = x[4], wz = x[5];
  const T nu = q.nx * ux + q.ny * uy + q.nz * uz, nw = q.nx * wx + q.ny * wy + q.nz * wz;
  const T s = q.xa * nu;
  acc[0] = acc[0] - s * q.nx - q.ya * ux + q.b1 * (q.ny * wz - q.nz * wy);
  acc[1] = acc[1] - s * q.ny - q.ya * uy + q.b1 * (q.nz * wx - q.nx * wz);
  acc[2] = acc[2] - s * q.nz - q.ya * uz + q.b1 * (q.nx * wy - q.ny * wx);
  acc[3] = acc[3] + q.b2 * (q.ny * uz - q.nz * uy) + q.c * (wx - nw * q.nx);
  acc[4] = acc[4] + q.b2 * (q.nz * ux - q.nx * uz) + q.c * (wy - nw * q.ny);
  acc[5] = acc[5] + q.b2 * (q.nx * uy - q.ny * ux) + q.c * (wz - nw * q.nz);
}

// R_12 (rows of sphere 1, columns of 2) or, lower, R_21 of (P1), as a dense block.
inline Block6 coupling_block(const CompactPair& c, bool lower) noexcept {
  Block6 B{};
  const CouplingRow q = coupling_row(c, lower);
  const double v[3] = {q.nx, q.ny, q.nz};
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) {
      const double nn = v[r] * v[k], id = r == k ? 1.0 : 0.0;
      B[6 * r + k] = -(q.xa * nn + q.ya * id);
      B[6 * (r + 3) + k + 3] = q.c * (id - nn);
    }
  auto skew = [&](int r0, int c0, double y) {
    B[6 * (r0 + 0) + c0 + 1] = -y * v[2]; B[6 * (r0 + 0) + c0 + 2] = y * v[1];
    B[6 * (r0 + 1) + c0 + 0] = y * v[2];  B[6 * (r0 + 1) + c0 + 2] = -y * v[0];
    B[6 * (r0 + 2) + c0 + 0] = -y * v[1]; B[6 * (r0 + 2) + c0 + 1] = y * v[0];
  };
  skew(0, 3, q.b1);
  skew(3, 0, q.b2);
  return B;
}

// (F1, T1, F2, T2) = −R·(U1, ω1, U2, ω2) of (P1); F2 = −F1.
struct PairForces {
  Vec3 F1, T1, F2, T2;
};
inline PairForces apply(const CompactPair& c, double YC11, double YC22, const Vec3& U1, const Vec3& w1,
                        const Vec3& U2, const Vec3& w2) noexcept {
  const Vec3 n = c.n, dU = U2 - U1;
  const Vec3 AdU = c.XA * dot(n, dU) * n + c.YA * tangential(n, dU);  // A (U2 − U1)
  PairForces f;
  f.F1 = AdU - cross(n, c.YB11 * w1 + c.YB21 * w2);
  f.T1 = -(YC11 * tangential(n, w1) + c.YC12 * tangential(n, w2)) - c.YB11 * cross(n, dU);
  f.T2 = -(c.YC21 * tangential(n, w1) + YC22 * tangential(n, w2)) - c.YB21 * cross(n, dU);
  f.F2 = -f.F1;
  return f;
}

}  // namespace polylub
