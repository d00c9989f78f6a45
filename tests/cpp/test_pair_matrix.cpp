// Every form's pair matrix (kernels/pair_matrix.hpp: the (P1) forms from their
// scalars, full and lammps_poly from their own _matrix) against probing its
// kernel, and the simplified form's symmetry and positive semi-definiteness
// (the lubrication dissipates).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "polylub/kernels/pair_matrix.hpp"
#include "probe_matrix.hpp"

using namespace polylub;

namespace {
PairInput draw(std::mt19937_64& g, double xi) {
  std::normal_distribution<double> N;
  std::uniform_real_distribution<double> lb(std::log(0.1), std::log(10.0));
  PairInput in;
  in.a = std::exp(0.3 * N(g));
  in.b = in.a * std::exp(lb(g));
  Vec3 n{N(g), N(g), N(g)};
  n = (1.0 / norm(n)) * n;
  in.x1 = {N(g), N(g), N(g)};
  in.x2 = in.x1 + (in.a + in.b) * (1 + 0.5 * xi) * n;
  in.E = {0.2, -0.5, 0.3, 0.4, -0.1, 0.25};
  in.Omega = {0.1, 0.3, -0.5};
  in.mu = 1.7;
  return in;
}
}  // namespace

TEST(PairMatrix, ClosedFormEqualsProbe) {
  std::mt19937_64 g(7);
  for (bool sc : {false, true}) {
    for (int k = 0; k < 100; ++k) {
      const PairInput in = draw(g, std::pow(10.0, -4 + 3.5 * (k % 10) / 10.0));
      PairOptions opt;
      opt.strain_correction = sc;
      const kernels::PairMatrix c = kernels::structured_matrix(Form::simplified, in, opt);
      const kernels::PairMatrix p = reference::probe_matrix(Form::simplified, in, opt);
      double scale = 0;
      for (auto& row : p.R) for (double v : row) scale = std::max(scale, std::abs(v));
      for (int i = 0; i < 12; ++i) {
        for (int j = 0; j < 12; ++j) EXPECT_NEAR(c.R[i][j], p.R[i][j], 1e-12 * scale) << i << "," << j;
        EXPECT_NEAR(c.f0[i], p.f0[i], 1e-12 * (scale + std::abs(p.f0[i])));
      }
    }
  }
}

// Every form, every order it has, both regularisations, with and without the
// strain correction, in a general linear flow: pair_matrix = the probe.
TEST(PairMatrix, EveryFormEqualsItsProbe) {
  std::mt19937_64 g(17);
  int checked = 0;
  for (int fi = 0; fi < kForms; ++fi) {
    const Form form = static_cast<Form>(fi);
    for (Order order : {Order::leading, Order::log, Order::full}) {
      if (!form_order_error(form, order).empty()) continue;
      for (Regularization reg : {Regularization::floor, Regularization::shift}) {
        for (int k = 0; k < 30; ++k) {
          const PairInput in = draw(g, std::pow(10.0, -4 + 3.5 * (k % 10) / 10.0));
          PairOptions opt;
          opt.order = order;
          opt.regularization = reg;
          opt.h_min = 1e-3;
          opt.pair_only = true;
          opt.strain_correction = (k % 2) == 1;
          const kernels::PairMatrix c = kernels::pair_matrix(form, in, opt);
          const kernels::PairMatrix p = reference::probe_matrix(form, in, opt);
          double scale = 0;
          for (auto& row : p.R) for (double v : row) scale = std::max(scale, std::abs(v));
          for (double v : p.f0) scale = std::max(scale, std::abs(v));
          ASSERT_GT(scale, 0.0) << kFormNames[fi];
          for (int i = 0; i < 12; ++i) {
            for (int j = 0; j < 12; ++j)
              ASSERT_NEAR(c.R[i][j], p.R[i][j], 1e-11 * scale) << kFormNames[fi] << " R " << i << "," << j;
            ASSERT_NEAR(c.f0[i], p.f0[i], 1e-11 * scale) << kFormNames[fi] << " f0 " << i;
          }
          ++checked;
        }
      }
    }
  }
  EXPECT_GE(checked, 5 * 2 * 2 * 30);  // five forms, at least two orders each
}

TEST(PairMatrix, SymmetricAndPositiveSemidefinite) {
  std::mt19937_64 g(11);
  std::normal_distribution<double> N;
  for (int k = 0; k < 200; ++k) {
    const PairInput in = draw(g, std::pow(10.0, -4 + 3.5 * (k % 10) / 10.0));
    const kernels::PairMatrix m = kernels::structured_matrix(Form::simplified, in, PairOptions{});
    double scale = 0;
    for (auto& row : m.R) for (double v : row) scale = std::max(scale, std::abs(v));
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < i; ++j) EXPECT_NEAR(m.R[i][j], m.R[j][i], 1e-12 * scale);
    for (int t = 0; t < 20; ++t) {
      double v[12], q = 0;
      for (double& x : v) x = N(g);
      for (int i = 0; i < 12; ++i)
        for (int j = 0; j < 12; ++j) q += v[i] * m.R[i][j] * v[j];
      EXPECT_GE(q, -1e-12 * scale);
    }
  }
}

// The core's pair operator (pair_operator.hpp): apply() is the product of its
// blocks, F2 = −F1, and for the simplified scalars it is the kernel itself
// (zero ambient flow, no strain correction); the row form of its coupling
// blocks (coupling_row_madd) is their product.
TEST(PairOperator, ApplyIsTheBlocksAndTheKernel) {
  std::mt19937_64 g(13);
  std::normal_distribution<double> N;
  for (int k = 0; k < 100; ++k) {
    PairInput in = draw(g, std::pow(10.0, -4 + 3.5 * (k % 10) / 10.0));
    in.E = Sym3{};
    in.Omega = Vec3{};
    in.U1 = {N(g), N(g), N(g)}; in.U2 = {N(g), N(g), N(g)};
    in.w1 = {N(g), N(g), N(g)}; in.w2 = {N(g), N(g), N(g)};
    const PairOptions opt;
    const PairFrameT<double> f = make_frame(in, opt);
    const Resistance r = resistance(in.a, in.b, f.xi, opt.order, opt.pair_only, kGroupABC);
    CompactPair c;
    c.n = f.n;
    c.XA = in.mu * r.XA11; c.YA = in.mu * r.YA11; c.YB11 = in.mu * r.YB11; c.YB21 = in.mu * r.YB21;
    c.YC12 = in.mu * r.YC12; c.YC21 = in.mu * r.YC21;
    const double YC11 = in.mu * r.YC11, YC22 = in.mu * r.YC22;
    const PairForces a = apply(c, YC11, YC22, in.U1, in.w1, in.U2, in.w2);
    // the blocks' product
    Block6 D1{}, D2{};
    add_diagonal_block(D1, c, YC11, YC22, true);
    add_diagonal_block(D2, c, YC11, YC22, false);
    const Block6 R12 = coupling_block(c, false), R21 = coupling_block(c, true);
    const double V1[6] = {in.U1.x, in.U1.y, in.U1.z, in.w1.x, in.w1.y, in.w1.z};
    const double V2[6] = {in.U2.x, in.U2.y, in.U2.z, in.w2.x, in.w2.y, in.w2.z};
    double y1[6] = {0, 0, 0, 0, 0, 0}, y2[6] = {0, 0, 0, 0, 0, 0};
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) {
        y1[i] -= D1[6 * i + j] * V1[j] + R12[6 * i + j] * V2[j];
        y2[i] -= R21[6 * i + j] * V1[j] + D2[6 * i + j] * V2[j];
      }
    // the row form (coupling_row_madd, the engine's row kernels): the coupling blocks' products
    double r12[6] = {0, 0, 0, 0, 0, 0}, r21[6] = {0, 0, 0, 0, 0, 0}, b12[6] = {0, 0, 0, 0, 0, 0},
           b21[6] = {0, 0, 0, 0, 0, 0};
    coupling_row_madd(coupling_row(c, false), V2, r12);
    coupling_row_madd(coupling_row(c, true), V1, r21);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) {
        b12[i] += R12[6 * i + j] * V2[j];
        b21[i] += R21[6 * i + j] * V1[j];
      }
    double big = 0;
    for (int i = 0; i < 6; ++i) big = std::max({big, std::abs(b12[i]), std::abs(b21[i])});
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(r12[i], b12[i], 1e-13 * big) << i;
      EXPECT_NEAR(r21[i], b21[i], 1e-13 * big) << i;
    }
    const Vec3 got[4] = {a.F1, a.T1, a.F2, a.T2};
    const double* want[4] = {y1, y1 + 3, y2, y2 + 3};
    const PairOutput o = kernels::simplified(in, opt);
    const Vec3 kern[4] = {o.F1, o.T1, o.F2, o.T2};
    double scale = 0;
    for (const Vec3& v : kern) scale = std::max(scale, norm(v));
    for (int q = 0; q < 4; ++q) {
      EXPECT_NEAR(got[q].x, want[q][0], 1e-12 * scale) << q;
      EXPECT_NEAR(got[q].y, want[q][1], 1e-12 * scale) << q;
      EXPECT_NEAR(got[q].z, want[q][2], 1e-12 * scale) << q;
      EXPECT_NEAR(norm(got[q] - kern[q]), 0.0, 1e-12 * scale) << q;
    }
    EXPECT_EQ(a.F2.x, -a.F1.x);
  }
}

// DiagonalSum (pair_operator.hpp), the engine's per-body accumulation of D_11 and D_22 in the structure's 17
// numbers: for a body with seven pairs, in either role, its block equals the sum of the dense blocks of (P1)
// written here entry by entry, and its product with the body's velocity is minus the force and torque that
// apply() gives with every partner at rest (the kernel's operator, checked against the kernel above).
TEST(PairOperator, DiagonalSumIsTheSumOfTheBodysBlocks) {
  std::mt19937_64 g(29);
  std::normal_distribution<double> N;
  for (int trial = 0; trial < 20; ++trial) {
    Block6 ref{}, got{};
    for (int i = 0; i < 6; ++i)  // the body's block before (drag, other terms): symmetric
      for (int j = 0; j <= i; ++j) ref[6 * i + j] = ref[6 * j + i] = got[6 * i + j] = got[6 * j + i] = N(g);
    DiagonalSum sum;
    const Vec3 U{N(g), N(g), N(g)}, w{N(g), N(g), N(g)}, zero{};
    double F[6] = {0, 0, 0, 0, 0, 0};
    for (int k = 0; k < 7; ++k) {
      const PairInput in = draw(g, std::pow(10.0, -4 + 0.5 * k));
      const PairOptions opt;
      const PairFrameT<double> f = make_frame(in, opt);
      const Resistance r = resistance(in.a, in.b, f.xi, opt.order, opt.pair_only, kGroupABC);
      CompactPair c;
      c.n = f.n;
      c.XA = r.XA11; c.YA = r.YA11; c.YB11 = r.YB11; c.YB21 = r.YB21; c.YC12 = r.YC12; c.YC21 = r.YC21;
      const bool first = (k + trial) % 2 == 0;
      {  // the dense D_11 / D_22 of (P1): [[X_A nn + Y_A P, y [n]×], [−y [n]×, Y_C P]], P = I − nn
        const double v[3] = {c.n.x, c.n.y, c.n.z}, y = first ? c.YB11 : -c.YB21, yc = first ? r.YC11 : r.YC22;
        const double S[3][3] = {{0, -y * v[2], y * v[1]}, {y * v[2], 0, -y * v[0]}, {-y * v[1], y * v[0], 0}};
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) {
            const double nn = v[i] * v[j], P = (i == j ? 1.0 : 0.0) - nn;
            ref[6 * i + j] += c.XA * nn + c.YA * P;
            ref[6 * (i + 3) + j + 3] += yc * P;
            ref[6 * i + j + 3] += S[i][j];
            ref[6 * (i + 3) + j] -= S[i][j];
          }
      }
      sum.add(c, r.YC11, r.YC22, first);
      const PairForces p = first ? apply(c, r.YC11, r.YC22, U, w, zero, zero) : apply(c, r.YC11, r.YC22, zero, zero, U, w);
      const Vec3 Fb = first ? p.F1 : p.F2, Tb = first ? p.T1 : p.T2;
      const double v[6] = {Fb.x, Fb.y, Fb.z, Tb.x, Tb.y, Tb.z};
      for (int i = 0; i < 6; ++i) F[i] += v[i];
    }
    const Block6 before = got;
    sum.add_to(got);
    double big = 0;
    for (double x : ref) big = std::max(big, std::abs(x));
    for (int t = 0; t < 36; ++t) EXPECT_NEAR(got[t], ref[t], 1e-14 * big) << t;
    for (int i = 0; i < 6; ++i)
      for (int j = i + 1; j < 6; ++j) EXPECT_EQ(got[6 * i + j], got[6 * j + i]);  // symmetric bit for bit
    const double V[6] = {U.x, U.y, U.z, w.x, w.y, w.z};
    double fbig = 0;
    for (double x : F) fbig = std::max(fbig, std::abs(x));
    for (int i = 0; i < 6; ++i) {
      double y = 0;
      for (int j = 0; j < 6; ++j) y += (got[6 * i + j] - before[6 * i + j]) * V[j];
      EXPECT_NEAR(-y, F[i], 1e-11 * fbig) << i;
    }
  }
}
