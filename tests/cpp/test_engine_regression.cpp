// The engine against its own past: a contact-free run (φ = 0.25, N = 200,
// lubrication and drag only, every parameter given explicitly) gives the stress
// history that the engine gave before the restructuring of issue 12 (one
// physics written once: the pair operator, the option table, the term
// registry), to 1e-9 of the largest stress.  The reference
// (tests/data/contact_free_phi025_history.txt) was written by that engine.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/packing.hpp"
#include "engine/simulation.hpp"

using namespace polylub;
using namespace polylub::engine;

TEST(EngineRegression, ContactFreeHistoryIsThePreRegistryOne) {
  std::ifstream in(std::string(POLYLUB_TEST_DATA) + "/contact_free_phi025_history.txt");
  ASSERT_TRUE(in) << "missing tests/data/contact_free_phi025_history.txt";
  std::vector<std::vector<double>> ref;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::vector<double> r(9);
    for (double& v : r) s >> v;
    ref.push_back(r);
  }
  ASSERT_EQ(ref.size(), 51u);

  PackingResult p = random_bidisperse_packing(200, 0.25, 1.4, 0.5, 3);
  SimulationParams sp;
  sp.dynamics.control = Control::rate;
  sp.dynamics.shear_rate = 1.0;
  sp.dynamics.einstein = true;
  sp.dynamics.solver.tol = 1e-10;
  sp.dynamics.solver.max_iter = 5000;
  sp.dynamics.solver.preconditioner = Preconditioner::sgs;
  sp.dynamics.threads = 1;
  sp.lubrication.enabled = true;
  sp.lubrication.form = Form::simplified;
  sp.lubrication.order = Order::log;
  sp.lubrication.regularization = Regularization::floor;
  sp.lubrication.in_contact = ContactLubrication::frozen;
  sp.lubrication.h_min = 1e-3;
  sp.lubrication.h_max = 0.5;
  sp.lubrication.strain_correction = false;
  sp.lubrication.mu = 1.0;
  sp.contact.kn = 1e4;
  sp.contact.kt = 0.0;
  sp.contact.kr = 0.0;
  sp.contact.mu_s = 0.0;
  sp.contact.gamma_n = 0.0;
  sp.contact.F_R = 0.0;
  sp.contact_solve.scheme = ContactScheme::implicit;
  sp.integrator.scheme = Scheme::euler;
  sp.integrator.dt = 0.0;
  sp.integrator.max_displacement = 1.0;
  sp.integrator.max_strain_step = 1e-2;
  sp.integrator.step_length = 1e-3;  // then the adaptive step's scale was h_min
  sp.skin = 0.2;
  Simulation sim(make_state(p.positions, p.radii, Vec3{p.box[0], p.box[1], p.box[2]}), sp);
  for (int k = 0; k < 250; ++k) sim.step();

  const auto& h = sim.history();
  ASSERT_EQ(h.size(), 251u);
  double scale = 0.0;
  for (const auto& r : ref)
    for (int c = 2; c < 8; ++c) scale = std::max(scale, std::fabs(r[c]));
  for (const auto& r : ref) {
    const StepRecord& e = h[static_cast<std::size_t>(r[0])];
    ASSERT_EQ(e.step, static_cast<std::int64_t>(r[0]));
    EXPECT_EQ(e.contacts.contacts, 0u);
    EXPECT_NEAR(e.strain, r[1], 1e-9 * std::fabs(r[1]) + 1e-15);
    const Sym3 t = e.stress.total();
    const double got[6] = {t.xx, t.yy, t.zz, t.xy, t.xz, t.yz};
    for (int c = 0; c < 6; ++c) EXPECT_NEAR(got[c], r[2 + c], 1e-9 * scale) << "step " << r[0] << " component " << c;
  }
}
