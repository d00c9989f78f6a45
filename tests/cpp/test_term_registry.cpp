// The engine-term registry (src/engine/terms.hpp): a term added for the tests
// in one header and one registration (bond_term.hpp) runs in the force
// balance, under rate and stress control, and its stress and force parts
// reach the records, the per-body stresslets and the forces by name.
#include "bond_term.hpp"  // its evaluator and registration (before the engine)

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "engine/packing.hpp"
#include "engine/records.hpp"
#include "engine/simulation.hpp"

using namespace polylub;
using namespace polylub::engine;

namespace {
constexpr double kPiT = 3.14159265358979323846;

struct BondStiffness {  // sets the test term's stiffness for one scope
  explicit BondStiffness(double k) { bond_stiffness() = k; }
  ~BondStiffness() { bond_stiffness() = 0.0; }
};

double rel(const Sym3& a, const Sym3& b) {
  const Sym3 d = a - b;
  const double n = std::sqrt(b.xx * b.xx + b.yy * b.yy + b.zz * b.zz + 2 * (b.xy * b.xy + b.xz * b.xz + b.yz * b.yz));
  return std::sqrt(d.xx * d.xx + d.yy * d.yy + d.zz * d.zz + 2 * (d.xy * d.xy + d.xz * d.xz + d.yz * d.yz)) / n;
}
}  // namespace

TEST(TermRegistry, TheTermsAndTheirPartsAreInRegistryOrder) {
  std::vector<std::string> terms, stress, force;
  for (const TermInfo& t : term_registry()) terms.push_back(t.name);
  for (const StressPartField& f : stress_parts()) stress.push_back(f.name);
  for (const char* f : part_table().force) force.push_back(f);
  EXPECT_EQ(terms, (std::vector<std::string>{"solvent", "drag", "lubrication", "contact", "bond"}));
  EXPECT_EQ(stress, (std::vector<std::string>{"solvent", "einstein", "lubrication", "contact", "repulsion", "bond"}));
  EXPECT_EQ(force, (std::vector<std::string>{"drag", "lubrication", "contact", "repulsion", "bond"}));
  EXPECT_EQ(std::string(stress_parts()[1].group), "hydrodynamic");
  EXPECT_EQ(std::string(stress_parts()[5].group), "bond");
  EXPECT_EQ(stress_part_index("bond"), 5u);
  EXPECT_THROW(stress_part_index("gravity"), std::out_of_range);
}

// Two spheres out of lubrication range of each other's influence (lubrication
// off), bonded at gap 0.3: each moves under its bond force against its Stokes
// drag alone, U'_1 = −F2/(6πμa1), U'_2 = F2/(6πμa2), and the bond's stress is
// −(1/V) sym(d ⊗ F2), written here from the definition.
TEST(TermRegistry, TwoBondedSpheresMoveAgainstTheirDrag) {
  const BondStiffness k(2.0);
  const double a1 = 1.0, a2 = 1.4, gap = 0.3, L = 12.0;
  State s = make_state({Vec3{5, 5, 5}, Vec3{5 + a1 + a2 + gap, 5, 5}}, {a1, a2}, Vec3{L, L, L});
  SimulationParams p;
  p.lubrication.enabled = false;
  p.contact.kn = 1e4;
  p.dynamics.threads = 1;
  p.dynamics.solver.tol = 1e-12;
  Simulation sim(std::move(s), p);
  const Evaluation& ev = sim.current();
  ASSERT_EQ(ev.near.size(), 1u);
  const double F2x = -2.0 * gap;  // attractive: towards sphere 1
  EXPECT_NEAR(ev.U[0].x, -F2x / (6 * kPiT * a1), 1e-12);
  EXPECT_NEAR(ev.U[1].x, F2x / (6 * kPiT * a2), 1e-12);
  EXPECT_NEAR(ev.U[0].y, 0.0, 1e-14);
  const double V = L * L * L, dx = a1 + a2 + gap;
  const Sym3& bond = ev.stress[stress_part_index("bond")];
  EXPECT_NEAR(bond.xx, -dx * F2x / V, 1e-15);
  EXPECT_NEAR(bond.xy, 0.0, 1e-16);
  EXPECT_NEAR(bond.yy, 0.0, 1e-16);

  // Its forces by name, and the per-body halves of its stress.
  const auto forces = sim.forces();
  ASSERT_EQ(forces.back().name, std::string("bond"));
  EXPECT_NEAR(forces.back().F[0].x, -F2x, 1e-15);
  EXPECT_NEAR(forces.back().F[1].x, F2x, 1e-15);
  const auto ps = sim.particle_stress();
  ASSERT_EQ(ps.back().name, std::string("bond"));
  EXPECT_NEAR(ps.back().per_body[0].xx, -0.5 * dx * F2x, 1e-14);
  EXPECT_NEAR(ps.back().per_body[1].xx, -0.5 * dx * F2x, 1e-14);
}

// A dense frictional suspension with the bond on every interacting pair:
// every body is force-free over all the terms' force parts (Newton's third
// law makes the bonds' sum vanish), the per-body stresslets add up to the
// bulk stress, and stress control lands on its target with the bond's virial
// in the stress.
TEST(TermRegistry, BondedSuspensionBalancesUnderRateAndStressControl) {
  const BondStiffness k(50.0);
  PackingResult pk = random_bidisperse_packing(60, 0.5, 1.4, 0.5, 7);
  for (double& a : pk.radii) a *= 1.002;
  SimulationParams p;
  p.contact.kn = 1e4;
  p.contact.kt = 5e3;
  p.contact.mu_s = 1.0;
  p.dynamics.threads = 1;
  p.dynamics.solver.tol = 1e-10;
  for (const Control c : {Control::rate, Control::stress}) {
    SimulationParams q = p;
    q.dynamics.control = c;
    q.dynamics.stress = 40.0;
    Simulation sim(make_state(pk.positions, pk.radii, Vec3{pk.box[0], pk.box[1], pk.box[2]}), q);
    for (int t = 0; t < 5; ++t) sim.step();
    const Evaluation& ev = sim.current();
    const Sym3& bond = ev.stress[stress_part_index("bond")];
    ASSERT_GT(std::fabs(bond.xx), 0.0);
    if (c == Control::stress) {
      EXPECT_NEAR(ev.stress.total().xy, 40.0, 1e-8 * 40.0);
    }
    const auto forces = sim.forces();
    double scale = 0.0, worst = 0.0;
    Vec3 bond_sum{};
    for (std::size_t i = 0; i < ev.U.size(); ++i) {
      Vec3 F{}, T{};
      for (const auto& f : forces) {
        F += f.F[i];
        T += f.T[i];
        scale = std::max(scale, norm(f.F[i]));
      }
      worst = std::max({worst, norm(F), norm(T)});
      bond_sum += forces.back().F[i];
    }
    EXPECT_LT(worst, 1e-7 * scale) << "control " << static_cast<int>(c);
    EXPECT_LT(norm(bond_sum), 1e-12 * scale);
    // Σ_bodies (per-body parts)/V + the solvent's 2μE = the bulk stress.
    const auto ps = sim.particle_stress();
    Sym3 sum = ev.stress[stress_part_index("solvent")];
    const double V = sim.state().box.volume();
    for (const auto& part : ps)
      for (const Sym3& t : part.per_body) sum += (1.0 / V) * t;
    EXPECT_LT(rel(sum, ev.stress.total()), 1e-12);
    // A record carries the bond's part by name.
    EXPECT_EQ(stress_parts().back().get(sim.history().back()).xx, bond.xx);
  }
}
