// A lubrication form added for the tests only, in the way a new form is added:
// its kernel and one row of the registry (doubled_form.hpp; POLYLUB_EXTRA_FORMS
// instead of a row in include/polylub/forms.hpp), and this test.  It then runs in the
// pair API's batched loop (src/batch.hpp), in the engine's lubrication term
// (from its pair matrix, kernels::doubled_matrix: a form without the structure
// (P1) exports its own), and the engine's options know its name
// (src/engine/options.hpp).  The plugin runs it too
// (tests/test_lammps_plugin_forms.py).
#include "doubled_form.hpp"  // its kernel and registration

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "batch.hpp"
#include "engine/lubrication.hpp"
#include "engine/options.hpp"

using namespace polylub;

namespace {
Vec3 rnd(std::mt19937_64& g) {
  std::normal_distribution<double> N;
  return {N(g), N(g), N(g)};
}
}  // namespace

TEST(FormRegistry, TheNewFormHasItsEnumNameAndOption) {
  EXPECT_EQ(kForms, 6);  // the five of forms.hpp and this test's
  EXPECT_EQ(std::string(kFormNames[static_cast<int>(Form::doubled)]), "doubled");
  const engine::EngineOption& o = engine::engine_option("form");
  EXPECT_EQ(engine::choice_index(o, "doubled"), static_cast<int>(Form::doubled));
}

TEST(FormRegistry, PairApiAndBatchedLoopRunIt) {
  std::mt19937_64 g(3);
  const std::size_t M = 37;  // SIMD packs and a scalar tail
  std::vector<double> x1(3 * M), x2(3 * M), a(M), b(M), U1(3 * M), U2(3 * M), w1(3 * M), w2(3 * M), mu(M, 1.3);
  for (std::size_t i = 0; i < M; ++i) {
    a[i] = 1.0;
    b[i] = 1.4;
    Vec3 n = rnd(g);
    n = (1.0 / norm(n)) * n;
    const Vec3 p1 = rnd(g), p2 = p1 + (a[i] + b[i]) * (1.0 + 0.5 * std::pow(10.0, -3.0 + 2.5 * i / M)) * n;
    const Vec3 v[6] = {p1, p2, rnd(g), rnd(g), rnd(g), rnd(g)};
    std::vector<double>* dst[6] = {&x1, &x2, &U1, &U2, &w1, &w2};
    for (int k = 0; k < 6; ++k) { (*dst[k])[3 * i] = v[k].x; (*dst[k])[3 * i + 1] = v[k].y; (*dst[k])[3 * i + 2] = v[k].z; }
  }
  const BatchInput in{M, x1.data(), x2.data(), a.data(), b.data(), U1.data(), U2.data(), w1.data(), w2.data(),
                      nullptr, nullptr, mu.data()};
  PairOptions opt;
  opt.h_min = 1e-3;
  std::vector<double> out[2][6];
  for (auto& o : out)
    for (int k = 0; k < 6; ++k) o[k].assign(k < 4 ? 3 * M : 9 * M, 0.0);
  const Form forms[2] = {Form::simplified, Form::doubled};
  for (int f = 0; f < 2; ++f)
    run_batch(forms[f], in, opt,
              {out[f][0].data(), out[f][1].data(), out[f][2].data(), out[f][3].data(), out[f][4].data(),
               out[f][5].data()},
              1);
  for (int k = 0; k < 6; ++k)
    for (std::size_t t = 0; t < out[0][k].size(); ++t) EXPECT_EQ(out[1][k][t], 2.0 * out[0][k][t]) << k << " " << t;
  // one pair through pair_lubrication
  PairInput p;
  p.x1 = {0, 0, 0};
  p.x2 = {2.45, 0.1, -0.2};
  p.a = 1.0;
  p.b = 1.4;
  p.U1 = rnd(g); p.U2 = rnd(g); p.w1 = rnd(g); p.w2 = rnd(g);
  const PairOutput s = pair_lubrication(Form::simplified, p, opt), d = pair_lubrication(Form::doubled, p, opt);
  EXPECT_EQ(d.F1.x, 2.0 * s.F1.x);
  EXPECT_EQ(d.T2.z, 2.0 * s.T2.z);
  EXPECT_EQ(d.S1.xy, 2.0 * s.S1.xy);
}

TEST(FormRegistry, TheEngineAssemblesItsPairMatrix) {
  std::mt19937_64 g(5);
  const double ai = 1.0, aj = 1.6, rate = 0.7;
  Vec3 n = rnd(g);
  n = (1.0 / norm(n)) * n;
  const Vec3 d = ((ai + aj) * 1.01) * n;
  const double r = norm(d);
  const std::vector<engine::NearPair> near = {engine::NearPair{0, 1, 0, r, r - ai - aj, d}};
  const double a[2] = {ai, aj};
  const std::vector<Vec3> U = {rnd(g), rnd(g)}, w = {rnd(g), rnd(g)};
  std::vector<Vec3> F[2], T[2];
  const Form forms[2] = {Form::simplified, Form::doubled};
  for (int f = 0; f < 2; ++f) {
    engine::LubricationParams lp;
    lp.form = forms[f];
    engine::LubricationTerm lub(lp);
    EXPECT_EQ(lub.closed_form(), f == 0);  // the new form: its kernel's pair matrix
    lub.prepare(near, a, engine::LeesEdwardsBox::flow(1.0), 1);
    lub.forces(near, U, w, rate, F[f], T[f]);
  }
  for (int k = 0; k < 2; ++k) {
    EXPECT_LT(norm(F[1][k] - 2.0 * F[0][k]), 1e-11 * norm(F[0][k]));
    EXPECT_LT(norm(T[1][k] - 2.0 * T[0][k]), 1e-11 * norm(T[0][k]) + 1e-14);
  }
}
