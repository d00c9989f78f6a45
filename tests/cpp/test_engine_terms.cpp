// Engine terms (src/engine/): lubrication assembly (closed form and the kernels' pair matrices)
// against the core kernels, gap regularisation, contact kinematics of a rigid
// motion, the solver against a dense solve, and thread-count independence.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "engine/contact_term.hpp"
#include "engine/drag.hpp"
#include "engine/lubrication.hpp"
#include "engine/solver.hpp"

#include "random_vec.hpp"

using namespace polylub;
using polylub::test::rnd;
using namespace polylub::engine;

namespace {

// Two spheres i = 0, j = 1 at separation d, as the neighbour list reports them.
std::vector<NearPair> one_pair(const Vec3& d, double ai, double aj) {
  const double r = norm(d);
  return {NearPair{0, 1, 0, r, r - ai - aj, d}};
}

// Lubrication force/torque from the kernel with lab-frame velocities (x1 = 0, x2 = d).
void kernel_forces(Form form, const LubricationParams& p, const Vec3& d, double ai, double aj, const Vec3& U1,
                   const Vec3& w1, const Vec3& U2, const Vec3& w2, double rate, Vec3 out[4],
                   const LinearFlow& shape = LeesEdwardsBox::flow(1.0)) {
  const LinearFlow f = shape.at(rate);
  PairInput in;
  in.x1 = Vec3{};
  in.x2 = d;
  in.a = ai;
  in.b = aj;
  in.U1 = U1;
  in.U2 = U2;
  in.w1 = w1;
  in.w2 = w2;
  in.E = f.strain_rate();
  in.Omega = f.omega();
  in.mu = p.mu;
  PairOptions o;
  o.order = p.order;
  o.pair_only = true;
  o.h_min = p.h_min;
  const PairOutput r = pair_lubrication(form, in, o);
  out[0] = r.F1; out[1] = r.T1; out[2] = r.F2; out[3] = r.T2;
}

}  // namespace

TEST(EngineLubrication, EffectiveGap) {
  LubricationParams p;
  p.h_min = 1e-3;
  p.h_max = 0.5;
  EXPECT_EQ(effective_gap(0.1, 1.0, 1.4, p), 0.1);
  EXPECT_EQ(effective_gap(1e-4, 1.0, 1.4, p), 1e-3);   // floor
  EXPECT_EQ(effective_gap(-0.2, 1.0, 1.4, p), 1e-3);   // frozen in contact
  EXPECT_LT(effective_gap(0.5, 1.0, 1.4, p), 0.0);     // cut off at h_max
  p.regularization = Regularization::shift;
  EXPECT_DOUBLE_EQ(effective_gap(0.1, 1.0, 1.4, p), 0.101);
  EXPECT_DOUBLE_EQ(effective_gap(1e-4, 1.0, 1.4, p), 1.1e-3);
  EXPECT_EQ(effective_gap(-0.2, 1.0, 1.4, p), 1e-3);   // the shifted value at contact
  p.in_contact = ContactLubrication::off;
  EXPECT_LT(effective_gap(-0.2, 1.0, 1.4, p), 0.0);
  EXPECT_GT(effective_gap(1e-4, 1.0, 1.4, p), 0.0);
  p.enabled = false;
  EXPECT_LT(effective_gap(0.1, 1.0, 1.4, p), 0.0);
}

// Form lfdem's range rule (spec §3.2): xi < h_max while 1/2 < a/b < 2, h < h_max a_min beyond (ratio 2
// included); every other form: xi < h_max at any ratio.
TEST(EngineLubrication, LfdemRangeRule) {
  LubricationParams p;
  p.h_min = 1e-3;
  p.h_max = 0.5;
  p.form = Form::lfdem;
  p.regularization = Regularization::shift;
  EXPECT_GT(effective_gap(0.49, 1.0, 1.99, p), 0.0);  // ratio < 2: xi < h_max
  // ratio 2 and 3: h < 0.5 a_min, xi < 2*0.5*1/(1+b)
  EXPECT_GT(effective_gap(0.3333, 1.0, 2.0, p), 0.0);
  EXPECT_LT(effective_gap(0.3334, 1.0, 2.0, p), 0.0);
  EXPECT_LT(effective_gap(0.3334, 2.0, 1.0, p), 0.0);  // the same swapped
  EXPECT_GT(effective_gap(0.2499, 3.0, 1.0, p), 0.0);
  EXPECT_LT(effective_gap(0.2501, 3.0, 1.0, p), 0.0);
  EXPECT_DOUBLE_EQ(range_gap(Form::lfdem, 1.0, 3.0, 0.5), 0.25);
  p.form = Form::simplified;
  EXPECT_GT(effective_gap(0.49, 1.0, 3.0, p), 0.0);
  EXPECT_DOUBLE_EQ(range_gap(Form::simplified, 1.0, 3.0, 0.5), 0.5);
}

// The assembled pair forces (−R V + γ̇ s, fluctuation velocities) equal the
// kernel with lab velocities, for the closed forms and for the forms that export their pair matrix.
TEST(EngineLubrication, AssembledForcesEqualKernel) {
  std::mt19937_64 g(3);
  // ball_melrose: compact, equal spheres; lfdem: its matrix compact from its scalars, its source its kernel's
  for (Form form : {Form::simplified, Form::full, Form::ball_melrose, Form::lfdem}) {
    for (Order order : {Order::leading, Order::log, Order::full}) {
      if (!form_order_error(form, order).empty()) continue;
      for (double xi : {-0.01, 3e-4, 0.02, 0.3}) {
        LubricationParams p;
        p.form = form;
        p.order = order;
        p.mu = 1.3;
        const double ai = 1.0, aj = form == Form::ball_melrose ? 1.0 : 1.7, rate = 0.8;
        Vec3 n = rnd(g);
        n = (1.0 / norm(n)) * n;
        const Vec3 d = ((ai + aj) * (1.0 + 0.5 * xi)) * n;
        LubricationTerm lub(p);
        EXPECT_EQ(lub.structured_matrix(), form != Form::full);
        const std::vector<NearPair> near = one_pair(d, ai, aj);
        const double a[2] = {ai, aj};
        lub.prepare(near, a, LeesEdwardsBox::flow(1.0), 1);
        const std::vector<Vec3> U = {rnd(g), rnd(g)}, w = {rnd(g), rnd(g)};
        std::vector<Vec3> F, T;
        lub.forces(near, U, w, rate, F, T);
        const LinearFlow f = LeesEdwardsBox::flow(rate);
        Vec3 ref[4];
        kernel_forces(form, p, d, ai, aj, U[0], w[0] + f.omega(), U[1] + f.relative_velocity(d), w[1] + f.omega(),
                      rate, ref);
        double scale = 0;
        for (const Vec3& v : ref) scale = std::max(scale, norm(v));
        const Vec3 got[4] = {F[0], T[0], F[1], T[1]};
        for (int k = 0; k < 4; ++k) EXPECT_LT(norm(got[k] - ref[k]), 1e-11 * scale) << int(form) << int(order) << xi << k;
      }
    }
  }
}

// The terms take the flow as given (flow.hpp): in a planar extension with a
// rotation (not the box's shear) the assembled forces are still the kernel's.
TEST(EngineLubrication, AnyLinearFlowIsTheKernels) {
  std::mt19937_64 g(9);
  const LinearFlow shape{Sym3{1.0, -0.7, -0.3, 0.2, -0.1, 0.4}, Vec3{0.3, -0.2, 0.5}, 1.0};
  for (Form form : {Form::simplified, Form::full, Form::lfdem}) {
    LubricationParams p;
    p.form = form;
    p.mu = 0.9;
    const double ai = 1.0, aj = 1.3, rate = 1.7;
    Vec3 n = rnd(g);
    n = (1.0 / norm(n)) * n;
    const Vec3 d = ((ai + aj) * (1.0 + 0.5 * 0.01)) * n;
    LubricationTerm lub(p);
    const std::vector<NearPair> near = one_pair(d, ai, aj);
    const double a[2] = {ai, aj};
    lub.prepare(near, a, shape, 1);
    const std::vector<Vec3> U = {rnd(g), rnd(g)}, w = {rnd(g), rnd(g)};
    std::vector<Vec3> F, T;
    lub.forces(near, U, w, rate, F, T);
    const LinearFlow f = shape.at(rate);
    Vec3 ref[4];
    kernel_forces(form, p, d, ai, aj, U[0], w[0] + f.omega(), U[1] + f.relative_velocity(d), w[1] + f.omega(), rate,
                  ref, shape);
    double scale = 0;
    for (const Vec3& v : ref) scale = std::max(scale, norm(v));
    const Vec3 got[4] = {F[0], T[0], F[1], T[1]};
    for (int k = 0; k < 4; ++k) EXPECT_LT(norm(got[k] - ref[k]), 1e-11 * scale) << int(form) << k;
  }
}

// "shift": the scalars at ξ + h_min, i.e. the kernel at the moved centre.
TEST(EngineLubrication, ShiftEvaluatesTheScalarsAtTheShiftedGap) {
  std::mt19937_64 g(5);
  LubricationParams p;
  p.regularization = Regularization::shift;
  p.h_min = 0.01;
  const double ai = 1.2, aj = 0.9, xi = 0.05;
  Vec3 n = rnd(g);
  n = (1.0 / norm(n)) * n;
  const Vec3 d = ((ai + aj) * (1.0 + 0.5 * xi)) * n;
  const Vec3 d_shift = ((ai + aj) * (1.0 + 0.5 * (xi + p.h_min))) * n;
  const std::vector<NearPair> near = one_pair(d, ai, aj);
  const double a[2] = {ai, aj};
  const std::vector<Vec3> U = {rnd(g), rnd(g)}, w = {rnd(g), rnd(g)};
  for (Form form : {Form::simplified, Form::full}) {
    p.form = form;
    LubricationTerm lub(p);
    lub.prepare(near, a, LeesEdwardsBox::flow(1.0), 1);
    std::vector<Vec3> F, T;
    lub.forces(near, U, w, 0.0, F, T);  // quiescent fluid: only the relative motion matters
    Vec3 ref[4];
    LubricationParams q = p;
    q.h_min = 1e-12;
    kernel_forces(form, q, d_shift, ai, aj, U[0], w[0], U[1], w[1], 0.0, ref);
    EXPECT_LT(norm(F[0] - ref[0]), 1e-11 * norm(ref[0]));
    EXPECT_LT(norm(T[1] - ref[3]), 1e-11 * norm(ref[3]));
  }
}

TEST(EngineContact, RigidMotionHasNoSlipNoApproach) {
  std::mt19937_64 g(9);
  contact::ContactParams cp;
  cp.kn = 100;
  cp.kt = 50;
  cp.mu_s = 0.5;
  cp.gamma_n = 3.0;
  ContactTerm ct(cp, {ContactScheme::explicit_springs});
  const double ai = 1.0, aj = 1.4;
  Vec3 n = rnd(g);
  n = (1.0 / norm(n)) * n;
  const Vec3 d = (ai + aj - 0.01) * n;  // overlapping
  const std::vector<NearPair> near = one_pair(d, ai, aj);
  const double a[2] = {ai, aj};
  ct.prepare(near, a, HistoryList{}, nullptr, 0.0, LeesEdwardsBox::flow(1.0), 1);
  // rigid motion in a quiescent fluid: U = V + W×x, ω = W, x1 = 0, x2 = d
  const Vec3 V = rnd(g), W = rnd(g);
  const std::vector<Vec3> U = {V, V + cross(W, d)}, w = {W, W};
  const KinematicsList k = ct.kinematics(near, U, w, 0.0);
  EXPECT_LT(norm(k[0].kin.v_slip), 1e-14);
  EXPECT_LT(std::fabs(k[0].kin.v_n), 1e-14);
  std::vector<Vec3> F, T;
  ct.forces(near, U, w, 0.0, F, T, true, false);
  const double Fn = cp.kn * 0.01;
  EXPECT_NEAR(dot(F[1], n), Fn, 1e-12 * Fn);  // the spring only; the dashpot sees no approach
  EXPECT_LT(norm(tangential(n, F[1])), 1e-14);
  // a compressed contact has a positive pressure: tr(virial) < 0
  const Sym3 W2 = ct.contact_virial(near, U, w, 0.0, true, 1);
  EXPECT_LT(W2.trace(), 0.0);
  EXPECT_NEAR(W2.trace(), -norm(d) * Fn, 1e-12 * norm(d) * Fn);
}

namespace {
// A random SPD block matrix on a random pair graph (drag + PSD pair blocks).
void random_system(std::mt19937_64& g, std::size_t n, BlockMatrix& A, std::vector<double>& b) {
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::size_t k = 0; k < 3 * n; ++k) {
    std::size_t i = pick(g), j = pick(g);
    if (i == j) continue;
    if (i > j) std::swap(i, j);
    bool seen = false;
    for (auto& p : pairs) seen = seen || (p.first == i && p.second == j);
    if (!seen) pairs.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)});
  }
  A.reset(n, pairs.size(), true);
  for (std::size_t k = 0; k < pairs.size(); ++k) A.set_pair(k, pairs[k].first, pairs[k].second);
  A.finalize();
  std::vector<double> a(n, 1.0);
  DragTerm{1.0, true}.add_to(A, a.data(), 1);
  std::lognormal_distribution<double> stiff(2.0, 1.0);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    // pair block B Bᵀ-like: K (e_i − e_j)(e_i − e_j)ᵀ ⊗ v vᵀ with a random 6-vector v
    double v[6];
    for (double& t : v) t = rnd(g).x;
    const double K = stiff(g);
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) {
        const double m = K * v[r] * v[c];
        A.diag(pairs[k].first)[6 * r + c] += m;
        A.diag(pairs[k].second)[6 * r + c] += m;
        A.upper(k)[6 * r + c] -= m;
      }
  }
  b.resize(6 * n);
  for (double& t : b) t = rnd(g).y;
}
}  // namespace

TEST(EngineSolver, SgsAndJacobiConvergeToTheSameSolutionForAnyThreadCount) {
  std::mt19937_64 g(17);
  BlockMatrix A;
  std::vector<double> b;
  random_system(g, 300, A, b);
  std::vector<std::vector<double>> sols;
  const std::size_t saved = par_threshold();
  for (Preconditioner pc : {Preconditioner::sgs, Preconditioner::jacobi}) {
    for (int threads : {1, 2}) {
      // with 2 threads every loop runs parallel (the sweeps within a colour included)
      par_threshold() = threads == 2 ? 0 : saved;
      SolverParams sp;
      sp.preconditioner = pc;
      sp.tol = 1e-11;
      Solver s(sp);
      ASSERT_EQ(s.set_matrix(A, threads), A.bodies());
      if (pc == Preconditioner::sgs) {
        EXPECT_GT(s.colors(), 1);
      }
      std::vector<double> x(b.size(), 0.0);
      const SolveReport r = s.solve(b, x);
      EXPECT_TRUE(r.converged) << r.residual;
      EXPECT_LE(r.residual, 1e-11);
      sols.push_back(x);
    }
  }
  par_threshold() = saved;
  EXPECT_EQ(sols[0], sols[1]);  // bit-identical for 1 and 2 threads
  EXPECT_EQ(sols[2], sols[3]);
  double diff = 0, scale = 0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    diff = std::max(diff, std::fabs(sols[0][k] - sols[2][k]));
    scale = std::max(scale, std::fabs(sols[0][k]));
  }
  EXPECT_LT(diff, 1e-8 * scale);
}

TEST(EngineSolver, IndefiniteMatrixIsReported) {
  BlockMatrix A;
  A.reset(2, 1, true);
  A.set_pair(0, 0, 1);
  A.finalize();
  for (int k = 0; k < 6; ++k) {
    A.diag(0)[7 * k] = 1.0;
    A.diag(1)[7 * k] = 1.0;
    A.upper(0)[7 * k] = 2.0;  // [[1, 2], [2, 1]]: eigenvalues 3 and −1
  }
  Solver s;
  ASSERT_EQ(s.set_matrix(A, 1), 2u);
  std::vector<double> b(12, 0.0), x(12, 0.0);
  b[0] = 1.0;
  b[6] = -1.0;  // along the negative eigenvector
  const SolveReport r = s.solve(b, x);
  EXPECT_TRUE(!r.converged || r.residual <= 1e-10);
  if (!r.converged) {
    EXPECT_TRUE(r.indefinite);
  }
}

// The compact storage of the simplified form's pair blocks gives the same
// matrix as the dense blocks: same products, same solution.
TEST(EngineSolver, CompactAndDenseStorageAgree) {
  std::mt19937_64 g(23);
  std::uniform_real_distribution<double> U(0.0, 12.0);
  const std::size_t n = 400;
  std::vector<Vec3> x(n);
  std::vector<double> a(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = {U(g), U(g), U(g)};
    a[i] = i % 2 ? 0.45 : 0.63;
  }
  // pairs within the cut-off (a toy list: all pairs closer than the cut-off, no images)
  LubricationParams lp;
  std::vector<NearPair> near;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec3 d = x[j] - x[i];
      const double r = norm(d), h = r - a[i] - a[j];
      if (2 * h / (a[i] + a[j]) < lp.h_max)
        near.push_back({static_cast<int>(i), static_cast<int>(j), 0, r, h, d});
    }
  ASSERT_GT(near.size(), n);
  LubricationTerm lub(lp);
  lub.prepare(near, a.data(), LeesEdwardsBox::flow(1.0), 1);
  contact::ContactParams cp;
  cp.kn = 1e3;
  cp.gamma_n = 7.0;
  ContactTerm ct(cp, {ContactScheme::explicit_springs});
  ct.prepare(near, a.data(), HistoryList{}, nullptr, 0.0, LeesEdwardsBox::flow(1.0), 1);
  std::vector<double> sol[2];
  for (int compact = 0; compact < 2; ++compact) {
    BlockMatrix A;
    A.reset(n, near.size(), true, compact == 1);
    for (std::size_t k = 0; k < near.size(); ++k) {
      A.set_pair(k, near[k].i, near[k].j);
      if (A.compact()) A.compact_pair(k).n = (1.0 / near[k].r) * near[k].d;
    }
    A.finalize();
    std::vector<double> b0(6 * n, 0.0), b1(6 * n, 0.0);
    DragTerm{1.0, true}.add_to(A, a.data(), 1);
    lub.add_to(A, b1.data(), 1);
    ct.add_to(A, b0.data(), b1.data(), 1);
    for (std::size_t k = 0; k < b0.size(); ++k) b1[k] += b0[k];
    Solver s;
    ASSERT_EQ(s.set_matrix(A, 1), n);
    sol[compact].assign(6 * n, 0.0);
    const SolveReport r = s.solve(b1, sol[compact]);
    EXPECT_TRUE(r.converged) << r.residual;
  }
  double diff = 0, scale = 0;
  for (std::size_t k = 0; k < sol[0].size(); ++k) {
    diff = std::max(diff, std::fabs(sol[0][k] - sol[1][k]));
    scale = std::max(scale, std::fabs(sol[0][k]));
  }
  EXPECT_LT(diff, 1e-8 * scale);
}
