// The solver's kernels and the SGS-CG solve (src/engine/block_kernels.hpp,
// src/engine/solver.hpp): the four-lane compact kernel against the scalar
// one, the block inverse, the solve of an engine matrix against a dense
// reference solve, SGS against block Jacobi, thread-count independence, and
// the neighbour list's fast minimum image against LeesEdwardsBox::min_image.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "engine/drag.hpp"
#include "engine/packing.hpp"
#include "engine/solver.hpp"
#include "engine/contact_term.hpp"
#include "engine/lubrication.hpp"
#include "polylub/contact_implicit.hpp"

using namespace polylub;
using namespace polylub::engine;

namespace {
// The resistance matrix and right-hand side of a dense random packing
// (φ = 0.5, slightly swollen so that some pairs overlap), compact storage.
struct EngineSystem {
  BlockMatrix A;
  std::vector<double> b;
  std::vector<std::uint64_t> key;
};
// sliding: every third pair also carries the operator of a sliding contact
// (contact_implicit.hpp, C6): its isotropic part in the pair scalars and its
// rank-one part beside them (compact) or in the blocks (dense).
void engine_system(std::size_t n, std::uint64_t seed, EngineSystem& s, bool compact = true, bool sliding = false) {
  PackingResult pk = random_bidisperse_packing(n, 0.5, 1.4, 0.5, seed);
  for (double& a : pk.radii) a *= 1.002;
  const LeesEdwardsBox box(pk.box[0], pk.box[1], pk.box[2]);
  NeighborList nl(NeighborParams{0.5, 0.2, 0.0});
  nl.build(box, pk.positions, pk.radii);
  const std::vector<NearPair> near = nl.interacting(box, pk.positions, pk.radii);
  LubricationTerm lub{LubricationParams{}};
  lub.prepare(near, pk.radii.data(), LeesEdwardsBox::flow(1.0), 1);
  contact::ContactParams cp;
  cp.kn = 1e4;
  cp.gamma_n = 5.0;
  ContactTerm ct(cp, {ContactScheme::explicit_springs});
  ct.prepare(near, pk.radii.data(), HistoryList{}, nullptr, 0.0, LeesEdwardsBox::flow(1.0), 1);
  s.A.reset(n, near.size(), true, compact);
  for (std::size_t k = 0; k < near.size(); ++k) {
    s.A.set_pair(k, near[k].i, near[k].j);
    if (compact) s.A.compact_pair(k).n = (1.0 / near[k].r) * near[k].d;
  }
  s.A.finalize();
  std::vector<double> b0(6 * n, 0.0);
  s.b.assign(6 * n, 0.0);
  DragTerm{1.0, true}.add_to(s.A, pk.radii.data(), 1);
  lub.add_to(s.A, s.b.data(), 1);
  ct.add_to(s.A, b0.data(), s.b.data(), 1);
  for (std::size_t k = 0; k < b0.size(); ++k) s.b[k] += b0[k];
  if (!sliding) return;
  std::mt19937_64 g(seed);
  std::normal_distribution<double> N01;
  cp.kt = 5e3;
  cp.mu_s = 0.5;
  for (std::size_t k = 0; k < near.size(); k += 3) {
    const Vec3 nk = (1.0 / near[k].r) * near[k].d;
    const contact::PairGeometry geo = contact::pair_geometry(pk.radii[near[k].i], pk.radii[near[k].j], nk, -1e-3);
    contact::ActiveState st;
    st.frictional = true;
    st.stick = false;
    st.cs = 200.0;
    st.s = tangential(nk, Vec3{N01(g), N01(g), N01(g)});
    st.s = (1.0 / norm(st.s)) * st.s;
    const contact::ContactCoefficients c = contact::implicit_coefficients(cp, geo, st, 0.0);
    CompactPair cpk;
    cpk.n = nk;
    cpk.XA = c.XA; cpk.YA = c.YA; cpk.YB11 = c.YB11; cpk.YB21 = c.YB21; cpk.YC12 = c.YC12; cpk.YC21 = c.YC21;
    add_diagonal_block(s.A.diag(near[k].i), cpk, c.YC11, c.YC22, true);
    add_diagonal_block(s.A.diag(near[k].j), cpk, c.YC11, c.YC22, false);
    if (compact) {
      CompactPair& t = s.A.compact_pair(k);
      t.XA += c.XA; t.YA += c.YA; t.YB11 += c.YB11; t.YB21 += c.YB21; t.YC12 += c.YC12; t.YC21 += c.YC21;
    } else {
      const Block6 E = BlockMatrix::expand(cpk, false);
      for (int q = 0; q < 36; ++q) s.A.upper(k)[q] += E[q];
    }
    contact::RankOne ro[2];
    ASSERT_EQ(contact::sliding_rank_one(cp, geo, st, ro), 1);
    s.A.add_rank_one(k, ro[0].c, ro[0].w, ro[0].w + 6);
  }
  s.key.resize(n);
  for (std::size_t i = 0; i < n; ++i) s.key[i] = (i * 2654435761u) % 1000003;  // any spatial order will do
}

// Dense Gaussian elimination with partial pivoting (the reference solve).
std::vector<double> dense_solve(std::vector<double> M, std::vector<double> x) {
  const std::size_t m = x.size();
  for (std::size_t c = 0; c < m; ++c) {
    std::size_t piv = c;
    for (std::size_t r = c + 1; r < m; ++r)
      if (std::fabs(M[r * m + c]) > std::fabs(M[piv * m + c])) piv = r;
    if (piv != c) {
      for (std::size_t t = 0; t < m; ++t) std::swap(M[c * m + t], M[piv * m + t]);
      std::swap(x[c], x[piv]);
    }
    for (std::size_t r = c + 1; r < m; ++r) {
      const double f = M[r * m + c] / M[c * m + c];
      if (f == 0.0) continue;
      for (std::size_t t = c; t < m; ++t) M[r * m + t] -= f * M[c * m + t];
      x[r] -= f * x[c];
    }
  }
  for (std::size_t r = m; r-- > 0;) {
    double s = x[r];
    for (std::size_t t = r + 1; t < m; ++t) s -= M[r * m + t] * x[t];
    x[r] = s / M[r * m + r];
  }
  return x;
}
// The dense matrix of A (row-major), column by column from its products with the unit vectors.
std::vector<double> dense_of(const BlockMatrix& A) {
  const std::size_t m = 6 * A.bodies();
  std::vector<double> M(m * m, 0.0), e(m, 0.0), col(m);
  for (std::size_t c = 0; c < m; ++c) {
    e[c] = 1.0;
    A.multiply(e.data(), col.data(), 1);
    for (std::size_t r = 0; r < m; ++r) M[r * m + c] = col[r];
    e[c] = 0.0;
  }
  return M;
}
}  // namespace

TEST(BlockKernels, FourLaneCompactKernelMatchesTheScalarOne) {
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int entries : {1, 3, 4, 5, 9}) {
    const std::size_t groups = (entries + 3) / 4;
    std::vector<CompactGroup> grp(groups);
    std::vector<std::uint32_t> col(4 * groups);
    std::vector<double> x(6 * 20);
    for (double& v : x) v = U(g);
    double ref[6] = {0.5, -1, 2, 0, 1, 3}, init[6] = {0.5, -1, 2, 0, 1, 3};
    for (std::size_t k = 0; k < 4 * groups; ++k) {
      RowCompact e{0, 0, 0, 0, 0, 0, 0, 0};
      col[k] = 7;  // padding: a zero entry pointing anywhere
      if (static_cast<int>(k) < entries) {
        Vec3 n{U(g), U(g), U(g)};
        n = (1.0 / norm(n)) * n;
        e = {n.x, n.y, n.z, 50 * U(g), U(g), U(g), U(g), 3 * U(g)};
        col[k] = static_cast<std::uint32_t>(1 + (k * 5) % 19);
        compact_madd(e, x.data() + 6 * col[k], ref);
      }
      grp[k / 4].set(static_cast<int>(k % 4), e);
    }
    const R6 got = compact_groups_madd(grp.data(), 0, groups, col.data(), x.data(), load6(init));
    for (int t = 0; t < 6; ++t) EXPECT_NEAR(got[t], ref[t], 1e-13 * (1 + std::fabs(ref[t]))) << entries << " " << t;
  }
}

TEST(BlockKernels, CholeskyInverseIsSymmetricAndInverts) {
  std::mt19937_64 g(9);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int rep = 0; rep < 20; ++rep) {
    Block6 M{}, D{};
    for (double& v : M) v = U(g);
    for (int r = 0; r < 6; ++r)  // D = M Mᵀ + 0.1 I, condition up to ~1e3
      for (int c = 0; c < 6; ++c) {
        double s = r == c ? 0.1 : 0.0;
        for (int k = 0; k < 6; ++k) s += M[6 * r + k] * M[6 * c + k];
        D[6 * r + c] = s;
      }
    BlockFactor f;
    ASSERT_TRUE(f.factor(D, true));
    EXPECT_FALSE(f.lu);
    Block6 inv{};
    f.inverse(inv);
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) {
        EXPECT_EQ(inv[6 * c + r], inv[6 * r + c]);  // symmetric bit for bit
        double s = 0.0;
        for (int k = 0; k < 6; ++k) s += D[6 * r + k] * inv[6 * c + k];  // (D · inv)_rc, inv column-major
        EXPECT_NEAR(s, r == c ? 1.0 : 0.0, 1e-10);
      }
  }
}

TEST(EngineSolver, SgsSolveOfAnEngineMatrixMatchesADenseReferenceSolve) {
  EngineSystem s;
  engine_system(80, 3, s);
  ASSERT_TRUE(s.A.compact());
  const std::size_t m = s.b.size();
  std::vector<double> col(m);
  const std::vector<double> ref = dense_solve(dense_of(s.A), s.b);
  Solver sv(SolverParams{1e-10});  // the balance checked to 1e-10
  ASSERT_EQ(sv.set_matrix(s.A, 1, &s.key), s.A.bodies());
  EXPECT_GT(sv.colors(), 1);
  std::vector<double> x(m, 0.0);
  const SolveReport r = sv.solve(s.b, x);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.residual, 1e-10);
  // the reported residual is the true one
  s.A.multiply(x.data(), col.data(), 1);
  double rr = 0.0, bb = 0.0, diff = 0.0, scale = 0.0;
  for (std::size_t k = 0; k < m; ++k) {
    rr += (s.b[k] - col[k]) * (s.b[k] - col[k]);
    bb += s.b[k] * s.b[k];
    diff = std::max(diff, std::fabs(x[k] - ref[k]));
    scale = std::max(scale, std::fabs(ref[k]));
  }
  EXPECT_LE(std::sqrt(rr / bb), 1.5e-10);
  EXPECT_LT(diff, 1e-6 * scale);
}

// A later pass of the contact set changes a few diagonal blocks (update_matrix), the rank-one list and a few
// rows of b, and starts from the last solution: the solve recomputes only those rows of the residual the last
// solve kept (here also a row whose couplings changed order, whose body update_matrix is not told of), and
// returns what a solver given the changed matrix afresh returns, to the bit, on one and on two threads.
TEST(EngineSolver, LaterPassStartsFromTheKeptResidualBitForBit) {
  for (int threads : {1, 2}) {
    EngineSystem s;
    engine_system(80, 3, s, true, true);  // compact, with the rank-one couplings of sliding contacts
    ASSERT_FALSE(s.A.rank_ones().empty());
    const std::size_t m = s.b.size(), n = s.A.bodies();
    Solver sv(SolverParams{1e-6});
    ASSERT_EQ(sv.set_matrix(s.A, threads, &s.key), n);
    std::vector<double> x(m, 0.0);
    ASSERT_TRUE(sv.solve(s.b, x).converged);
    EXPECT_EQ(sv.start_rows(), n);  // a new matrix: the full product
    const std::vector<std::size_t> bodies{5, 17};
    for (std::size_t b : bodies)
      for (int c = 0; c < 6; ++c) s.A.diag(b)[7 * c] *= 1.5;  // stiffer, still positive definite
    // two rank-one couplings of one body swapped in the list: the same matrix, whose row of that body sums them
    // in the other order (to the rounding); update_matrix is not told of that body
    std::vector<std::size_t> pos(n);
    for (std::size_t p = 0; p < n; ++p) pos[sv.sweep_order()[p]] = p;
    std::vector<PairRankOne> r1 = s.A.rank_ones();
    auto other = [&](const PairRankOne& e, std::size_t q) {
      const std::size_t i = s.A.pair_i(e.k), j = s.A.pair_j(e.k);
      return i == q ? j : j == q ? i : n;
    };
    std::size_t e1 = r1.size(), e2 = r1.size();
    for (std::size_t a = 0; a < r1.size() && e2 == r1.size(); ++a)
      for (std::size_t c = a + 1; c < r1.size() && e2 == r1.size(); ++c)
        for (std::size_t q : {static_cast<std::size_t>(s.A.pair_i(r1[a].k)), static_cast<std::size_t>(s.A.pair_j(r1[a].k))}) {
          const std::size_t u = other(r1[a], q), v = other(r1[c], q);
          if (v == n || q == 5 || q == 17 || q == 40) continue;
          if ((pos[u] < pos[q]) == (pos[v] < pos[q])) { e1 = a; e2 = c; break; }  // the same half of row q
        }
    ASSERT_LT(e2, r1.size());
    std::swap(r1[e1], r1[e2]);
    s.A.clear_rank_ones();
    for (const PairRankOne& e : r1) s.A.push_rank_one(e.k, e.c, e.wi, e.wj);
    std::vector<double> b2 = s.b;
    for (int c = 0; c < 6; ++c) { b2[6 * 5 + c] += 0.3; b2[6 * 40 + c] -= 0.2; }
    bool done = false;
    ASSERT_EQ(sv.update_matrix(s.A, bodies, done), n);
    ASSERT_TRUE(done);
    std::vector<double> xa = x;
    const SolveReport ra = sv.solve(b2, xa);
    EXPECT_TRUE(ra.converged);
    EXPECT_GE(sv.start_rows(), 4u);  // bodies 5, 17 and 40, and the rows whose couplings changed order
    EXPECT_LT(sv.start_rows(), n / 4);
    Solver fresh(SolverParams{1e-6});
    ASSERT_EQ(fresh.set_matrix(s.A, threads, &s.key), n);
    std::vector<double> xb = x;
    const SolveReport rb = fresh.solve(b2, xb);
    EXPECT_EQ(fresh.start_rows(), n);
    EXPECT_GT(rb.iterations, 0);
    EXPECT_EQ(ra.iterations, rb.iterations);
    EXPECT_EQ(ra.residual, rb.residual);
    EXPECT_EQ(ra.worst_body, rb.worst_body);
    std::size_t differ = 0;
    for (std::size_t k = 0; k < m; ++k) differ += xa[k] != xb[k];
    EXPECT_EQ(differ, 0u);
    // a matrix set afresh in between is not the kept solve's: the full product
    ASSERT_EQ(sv.set_matrix(s.A, threads, &s.key, true), n);
    std::vector<double> xc = xa;
    EXPECT_TRUE(sv.solve(b2, xc).converged);
    EXPECT_EQ(sv.start_rows(), n);
    // nor is a different start, on the same matrix
    xc[0] += 1e-3;
    EXPECT_TRUE(sv.solve(b2, xc).converged);
    EXPECT_EQ(sv.start_rows(), n);
    // the same start and b on the same matrix: nothing to recompute, and nothing to iterate
    std::vector<double> xd = xc;
    const SolveReport rd = sv.solve(b2, xd);
    EXPECT_EQ(sv.start_rows(), 0u);
    EXPECT_EQ(rd.iterations, 0);
    for (std::size_t k = 0; k < m; ++k) ASSERT_EQ(xd[k], xc[k]);
  }
}

TEST(EngineSolver, SlidingContactsRankOneCouplingsSolveExactly) {
  // compact storage with the rank-one list = dense storage with the same
  // couplings in its blocks; the SGS solve of the compact one matches a dense
  // reference solve, for 1 and 2 threads bit for bit
  EngineSystem c, d;
  engine_system(60, 7, c, true, true);
  engine_system(60, 7, d, false, true);
  ASSERT_FALSE(c.A.rank_ones().empty());
  ASSERT_TRUE(d.A.rank_ones().empty());
  const std::size_t m = c.b.size();
  std::mt19937_64 g(1);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<double> x(m), yc(m), yd(m);
  for (double& v : x) v = U(g);
  c.A.multiply(x.data(), yc.data(), 1);
  d.A.multiply(x.data(), yd.data(), 1);
  double scale = 0.0;
  for (std::size_t k = 0; k < m; ++k) scale = std::max(scale, std::fabs(yd[k]));
  for (std::size_t k = 0; k < m; ++k) EXPECT_NEAR(yc[k], yd[k], 1e-12 * scale);
  const std::vector<double> ref = dense_solve(dense_of(d.A), c.b);
  std::vector<double> sol[2];
  for (int threads : {1, 2}) {
    Solver sv(SolverParams{1e-10});  // the balance checked to 1e-10
    ASSERT_EQ(sv.set_matrix(c.A, threads, &c.key), c.A.bodies());
    sol[threads - 1].assign(m, 0.0);
    const SolveReport r = sv.solve(c.b, sol[threads - 1]);
    EXPECT_TRUE(r.converged) << r.residual;
  }
  double diff = 0.0, sc = 0.0;
  for (std::size_t k = 0; k < m; ++k) {
    diff = std::max(diff, std::fabs(sol[0][k] - ref[k]));
    sc = std::max(sc, std::fabs(ref[k]));
    EXPECT_EQ(sol[0][k], sol[1][k]);
  }
  EXPECT_LT(diff, 1e-6 * sc);
}

TEST(EngineSolver, SgsNeedsFewerIterationsThanJacobiAndIsThreadIndependent) {
  EngineSystem s;
  engine_system(150, 4, s);
  const std::size_t saved = par_threshold();
  int its[2] = {0, 0};
  std::vector<double> sol[3];
  int k = 0;
  for (Preconditioner pc : {Preconditioner::sgs, Preconditioner::jacobi}) {
    SolverParams sp;
    sp.tol = 1e-10;
    sp.preconditioner = pc;
    for (int threads : {1, 2}) {
      if (pc == Preconditioner::jacobi && threads == 2) continue;
      par_threshold() = threads == 2 ? 0 : saved;  // every loop parallel, the sweeps' blocks included
      Solver sv(sp);
      ASSERT_EQ(sv.set_matrix(s.A, threads, &s.key), s.A.bodies());
      std::vector<double> x(s.b.size(), 0.0);
      const SolveReport r = sv.solve(s.b, x);
      EXPECT_TRUE(r.converged) << r.residual;
      EXPECT_LE(r.residual, 1e-10);
      its[pc == Preconditioner::sgs ? 0 : 1] = r.iterations;
      sol[k++] = x;
    }
  }
  par_threshold() = saved;
  EXPECT_EQ(sol[0], sol[1]);  // bit-identical for 1 and 2 threads
  EXPECT_LT(its[0], its[1]);
  EXPECT_GT(its[0], 0);
}

TEST(EngineSolver, ChunkedSweepOrderHasUncoupledSegmentsAndSolvesThreadIndependently) {
  // Chunks of 16 bodies (the engine's are 4096) in a system of 150 with sliding contacts' rank-one couplings:
  // the segments of the sweep order follow the chunks, each lies in one chunk (16 consecutive bodies in the
  // key's order), in the key's order, and holds no two coupled bodies; chunks of one body are the key's order;
  // one chunk (of n or more) is one order; every solve matches the dense reference, the chunked one
  // bit-identically for 1 and 2 threads.
  EngineSystem s;
  engine_system(150, 4, s, true, true);
  const std::size_t n = s.A.bodies(), saved = par_threshold();
  std::vector<std::size_t> rank(n);
  {
    std::vector<std::pair<std::uint64_t, std::size_t>> kb(n);
    for (std::size_t b = 0; b < n; ++b) kb[b] = {s.key[b], b};
    std::sort(kb.begin(), kb.end());
    for (std::size_t k = 0; k < n; ++k) rank[kb[k].second] = k;
  }
  const std::vector<double> ref = dense_solve(dense_of(s.A), s.b);
  std::vector<double> sol[4];
  std::vector<std::size_t> global_order;
  int k = 0;
  for (std::size_t chunk : {std::size_t{16}, std::size_t{1} << 20, n, std::size_t{1}})
    for (int threads : {1, 2}) {
      if (chunk != 16 && threads == 2) continue;
      SolverParams sp;
      sp.tol = 1e-10;
      sp.chunk = chunk;
      par_threshold() = threads == 2 ? 0 : saved;  // every loop parallel, the sweeps' blocks included
      Solver sv(sp);
      ASSERT_EQ(sv.set_matrix(s.A, threads, &s.key), n);
      const std::vector<std::size_t>& order = sv.sweep_order();
      const std::vector<std::size_t>& start = sv.segment_starts();
      ASSERT_EQ(start.back(), n);
      std::vector<std::size_t> seg(n);
      for (std::size_t q = 0; q + 1 < start.size(); ++q) {
        if (q > 0) {
          EXPECT_LE(rank[order[start[q - 1]]] / chunk, rank[order[start[q]]] / chunk);  // chunk by chunk
        }
        for (std::size_t p = start[q]; p < start[q + 1]; ++p) {
          seg[order[p]] = q;
          EXPECT_EQ(rank[order[p]] / chunk, rank[order[start[q]]] / chunk);  // one chunk per segment
          if (p > start[q]) {
            EXPECT_LT(rank[order[p - 1]], rank[order[p]]);  // in the key's order within it
          }
        }
      }
      if (chunk == 1) {  // chunks of one body: a sequential Gauss–Seidel in the key's order
        EXPECT_EQ(sv.segments(), n);
        for (std::size_t p = 0; p < n; ++p) EXPECT_EQ(rank[order[p]], p);
      }
      if (chunk >= n) {  // one chunk: the global multicolour order, whatever the chunk size beyond n
        if (global_order.empty()) global_order = order;
        EXPECT_EQ(order, global_order);
      }
      for (std::size_t b = 0; b < n; ++b)
        for (std::size_t e = s.A.entries_begin(b); e < s.A.entries_end(b); ++e) {
          std::size_t kp, c;
          bool lower;
          s.A.entry_pair(e, kp, lower, c);
          EXPECT_NE(seg[b], seg[c]) << "bodies " << b << " and " << c << " coupled within a segment";
        }
      if (chunk == 16) {
        EXPECT_GT(sv.segments(), static_cast<std::size_t>(sv.colors()) * 5);
      } else if (chunk >= n) {
        EXPECT_EQ(sv.segments(), static_cast<std::size_t>(sv.colors()));
      }
      std::vector<double> x(s.b.size(), 0.0);
      const SolveReport r = sv.solve(s.b, x);
      EXPECT_TRUE(r.converged) << r.residual;
      if (chunk == n) {
        EXPECT_EQ(x, sol[2]);  // the same order, the same solve
      } else {
        sol[k++] = x;
      }
    }
  par_threshold() = saved;
  EXPECT_EQ(sol[0], sol[1]);  // bit-identical for 1 and 2 threads
  double d_chunk = 0.0, d_global = 0.0, d_seq = 0.0, sc = 0.0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    d_chunk = std::max(d_chunk, std::fabs(sol[0][i] - ref[i]));
    d_global = std::max(d_global, std::fabs(sol[2][i] - ref[i]));
    d_seq = std::max(d_seq, std::fabs(sol[3][i] - ref[i]));
    sc = std::max(sc, std::fabs(ref[i]));
  }
  EXPECT_LT(d_chunk, 1e-6 * sc);
  EXPECT_LT(d_global, 1e-6 * sc);
  EXPECT_LT(d_seq, 1e-6 * sc);
  EXPECT_NE(sol[0], sol[2]);  // the orders differ, so do the iterates
}

TEST(EngineSolver, ResumedSolveContinuesTheTrialCgToTheTighterTolerance) {
  // The contact set's refined pass (dynamics.hpp): a solve to a trial tolerance keeps its CG in a slot, and a
  // solve of the same system to a tighter tolerance continues it.  The continued solve meets the tighter
  // tolerance on the true residual, agrees with the dense reference, and needs fewer iterations than a
  // restart from the same trial solution; after the matrix is set again the slot is not continued (the solve
  // is then the restart, bit for bit).
  EngineSystem s;
  engine_system(80, 3, s);
  const std::size_t m = s.b.size();
  std::vector<double> col(m);
  const std::vector<double> ref = dense_solve(dense_of(s.A), s.b);
  const auto true_residual = [&](const std::vector<double>& x) {
    s.A.multiply(x.data(), col.data(), 1);
    double rr = 0.0, bb = 0.0;
    for (std::size_t k = 0; k < m; ++k) {
      rr += (s.b[k] - col[k]) * (s.b[k] - col[k]);
      bb += s.b[k] * s.b[k];
    }
    return std::sqrt(rr / bb);
  };
  Solver sv(SolverParams{1e-9});
  ASSERT_EQ(sv.set_matrix(s.A, 1, &s.key), s.A.bodies());
  std::vector<double> trial(m, 0.0);
  const SolveReport rt = sv.solve(s.b, trial, 1e-3, 0);
  ASSERT_TRUE(rt.converged);
  EXPECT_LE(true_residual(trial), 1e-3);
  EXPECT_GT(true_residual(trial), 1e-6);  // a trial solve, far from the tighter tolerance
  std::vector<double> cont = trial, restart = trial;
  const SolveReport rc = sv.solve(s.b, cont, 0.0, 0, true);
  const SolveReport rr = sv.solve(s.b, restart, 0.0, 1);
  ASSERT_TRUE(rc.converged);
  ASSERT_TRUE(rr.converged);
  EXPECT_LE(rc.residual, 1e-9);
  EXPECT_LE(true_residual(cont), 1.2e-9);  // the reported residual is the true one
  EXPECT_LT(rc.iterations, rr.iterations) << rc.iterations;  // the Krylov space is kept, not rebuilt
  double diff = 0.0, scale = 0.0;
  for (std::size_t k = 0; k < m; ++k) {
    diff = std::max(diff, std::fabs(cont[k] - ref[k]));
    scale = std::max(scale, std::fabs(ref[k]));
  }
  EXPECT_LT(diff, 1e-5 * scale);
  // a new matrix (here the same one, set again): the slot is stale and the solve restarts
  std::vector<double> again(m, 0.0);
  sv.solve(s.b, again, 1e-3, 0);
  ASSERT_EQ(again, trial);
  ASSERT_EQ(sv.set_matrix(s.A, 1, &s.key), s.A.bodies());
  std::vector<double> stale = trial, fresh = trial;
  const SolveReport rs = sv.solve(s.b, stale, 0.0, 0, true);
  const SolveReport rf = sv.solve(s.b, fresh, 0.0, -1);
  EXPECT_EQ(stale, fresh);
  EXPECT_EQ(rs.iterations, rf.iterations);
  EXPECT_EQ(rf.iterations, rr.iterations);
}

TEST(EngineNeighbors, InteractingPairsUseTheMinimumImageBitForBit) {
  PackingResult pk = random_bidisperse_packing(300, 0.45, 1.4, 0.5, 6);
  LeesEdwardsBox box(pk.box[0], pk.box[1], pk.box[2]);
  box.set_strain(0.37);  // sliding images across y
  NeighborList nl(NeighborParams{0.5, 0.3, 0.0});
  nl.build(box, pk.positions, pk.radii);
  const std::vector<NearPair> near = nl.interacting(box, pk.positions, pk.radii);
  ASSERT_GT(near.size(), 300u);
  int across = 0;
  for (const NearPair& q : near) {
    const LeesEdwardsBox::Image im = box.min_image(pk.positions[q.j] - pk.positions[q.i]);
    EXPECT_EQ(im.d.x, q.d.x);
    EXPECT_EQ(im.d.y, q.d.y);
    EXPECT_EQ(im.d.z, q.d.z);
    EXPECT_EQ(im.ky, q.ky);
    across += q.ky != 0;
  }
  EXPECT_GT(across, 0);  // the slow path was taken too
}

// Filtered in chunks on two threads: the same list, in the same order.
TEST(EngineNeighbors, InteractingPairsInChunksAreTheSerialList) {
  PackingResult pk = random_bidisperse_packing(1200, 0.5, 1.4, 0.5, 6);
  LeesEdwardsBox box(pk.box[0], pk.box[1], pk.box[2]);
  box.set_strain(0.37);
  NeighborList nl(NeighborParams{0.5, 0.3, 0.0});
  nl.build(box, pk.positions, pk.radii);
  const std::vector<NearPair> near = nl.interacting(box, pk.positions, pk.radii);
  const std::size_t saved = par_threshold();
  par_threshold() = 0;
  std::vector<NearPair> two;
  nl.interacting(box, pk.positions.data(), pk.radii.data(), pk.positions.size(), two, 2);
  par_threshold() = saved;
  ASSERT_GT(nl.stats().pairs, kChunk);  // several chunks
  ASSERT_EQ(two.size(), near.size());
  for (std::size_t k = 0; k < near.size(); ++k) {
    EXPECT_EQ(two[k].i, near[k].i);
    EXPECT_EQ(two[k].j, near[k].j);
    EXPECT_EQ(two[k].d.x, near[k].d.x);
    EXPECT_EQ(two[k].h, near[k].h);
  }
}
