// polylub._core, engine part: thin nanobind layer over src/engine/.
// Registered from bindings.cpp (one module, several translation units).
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/array.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

#include "engine/options.hpp"
#include "engine/packing.hpp"
#include "engine/records.hpp"
#include "engine/simulation.hpp"

namespace nb = nanobind;
using namespace polylub;

namespace {

using Out = nb::ndarray<nb::numpy, double>;

Out to_numpy(std::vector<double>&& v, std::initializer_list<size_t> shape) {
  auto* data = new std::vector<double>(std::move(v));
  nb::capsule owner(data, [](void* p) noexcept { delete static_cast<std::vector<double>*>(p); });
  return Out(data->data(), shape.size(), shape.begin(), owner);
}

// Returns (positions (n,3), radii (n,), box (3,), min_gap); spatial: renumbered along a Morton curve
// (engine::sort_spatially), otherwise in the order of the radii given.
nb::tuple random_packing(std::vector<double> radii, double phi, std::array<double, 3> aspect,
                         std::uint64_t seed, bool spatial) {
  engine::PackingResult r;
  {
    nb::gil_scoped_release release;
    r = engine::generate_packing(std::move(radii), phi, aspect, seed);
    if (spatial) engine::sort_spatially(r);
  }
  const size_t n = r.radii.size();
  std::vector<double> pos(3 * n);
  for (size_t i = 0; i < n; ++i) {
    pos[3 * i] = r.positions[i].x; pos[3 * i + 1] = r.positions[i].y; pos[3 * i + 2] = r.positions[i].z;
  }
  std::vector<double> box(r.box.begin(), r.box.end());
  return nb::make_tuple(to_numpy(std::move(pos), {n, 3}), to_numpy(std::move(r.radii), {n}),
                        to_numpy(std::move(box), {3}), r.min_gap);
}


// ---------------------------------------------------------------------------
// The simulation engine (src/engine/simulation.hpp).  Arguments arrive
// checked by python/polylub/simulation.py; the C++ side checks them again
// (std::invalid_argument → ValueError, naming the argument).
// ---------------------------------------------------------------------------
using In2 = nb::ndarray<const double, nb::c_contig, nb::device::cpu>;

std::vector<Vec3> to_vec3(const In2& a, const char* name) {
  if (a.ndim() != 2 || a.shape(1) != 3) throw std::invalid_argument(std::string(name) + ": expected shape (n, 3)");
  std::vector<Vec3> v(a.shape(0));
  const double* p = a.data();
  for (size_t i = 0; i < v.size(); ++i) v[i] = {p[3 * i], p[3 * i + 1], p[3 * i + 2]};
  return v;
}
Out from_vec3(const std::vector<Vec3>& v) {
  std::vector<double> d(3 * v.size());
  for (size_t i = 0; i < v.size(); ++i) { d[3 * i] = v[i].x; d[3 * i + 1] = v[i].y; d[3 * i + 2] = v[i].z; }
  return to_numpy(std::move(d), {v.size(), 3});
}
Out from_sym(const Sym3& s) {
  return to_numpy(std::vector<double>{s.xx, s.xy, s.xz, s.xy, s.yy, s.yz, s.xz, s.yz, s.zz}, {3, 3});
}

// The options of a run (engine/options.hpp): every key is optional and
// defaults to the engine's own default; choices travel by name.
engine::SimulationParams parse_params(const nb::dict& o) {
  using K = engine::EngineOption::Kind;
  engine::SimulationParams p;
  for (auto item : o) {
    const engine::EngineOption& opt = engine::engine_option(nb::cast<std::string>(item.first));
    const nb::handle v = item.second;
    double x = 0.0;
    switch (opt.kind) {
      case K::choice:
        if (!nb::isinstance<nb::str>(v)) throw std::invalid_argument(std::string(opt.name) + ": expected a name");
        x = engine::choice_index(opt, nb::cast<std::string>(v));
        break;
      case K::flag: x = nb::cast<bool>(v) ? 1.0 : 0.0; break;
      case K::integer:  // checked before the cast to the int field, which would wrap
        x = static_cast<double>(nb::cast<long long>(v));
        engine::check_value(opt, x);
        break;
      case K::number: x = nb::cast<double>(v); break;
    }
    opt.set(p, x);
  }
  return p;
}

// [{name, kind, default, choices, lo, hi, lo_open, hi_open}] of engine/options.hpp, the defaults read
// off a default-constructed SimulationParams.
nb::list engine_option_table() {
  using K = engine::EngineOption::Kind;
  const engine::SimulationParams d;
  nb::list out;
  for (const engine::EngineOption& o : engine::engine_options()) {
    nb::dict r;
    r["name"] = o.name;
    const double v = o.get(d);
    nb::list ch;
    for (const char* c : o.choices) ch.append(c);
    switch (o.kind) {
      case K::choice: r["kind"] = "choice"; r["default"] = o.choices[static_cast<std::size_t>(v)]; break;
      case K::flag: r["kind"] = "bool"; r["default"] = v != 0.0; break;
      case K::integer: r["kind"] = "int"; r["default"] = static_cast<long long>(v); break;
      case K::number: r["kind"] = "float"; r["default"] = v; break;
    }
    r["choices"] = ch;
    const engine::Bound& b = o.bound;  // None where unbounded
    r["lo"] = std::isfinite(b.lo) ? nb::cast(b.lo) : nb::none();
    r["hi"] = std::isfinite(b.hi) ? nb::cast(b.hi) : nb::none();
    r["lo_open"] = b.lo_open;
    r["hi_open"] = b.hi_open;
    out.append(r);
  }
  return out;
}

class Engine {
 public:
  Engine(In2 positions, nb::ndarray<const double, nb::c_contig, nb::device::cpu> radii, std::array<double, 3> box,
         double strain, nb::dict options) {
    std::vector<double> a(radii.data(), radii.data() + radii.size());
    engine::State s = engine::make_state(to_vec3(positions, "positions"), a, Vec3{box[0], box[1], box[2]}, strain);
    sim_ = std::make_unique<engine::Simulation>(std::move(s), parse_params(options));
  }
  engine::Simulation& sim() { return *sim_; }

  void evaluate() {
    nb::gil_scoped_release r;
    sim_->current();
  }
  void step(std::int64_t count) {
    nb::gil_scoped_release r;
    for (std::int64_t k = 0; k < count; ++k) sim_->step();
  }
  std::int64_t run_to(double strain, std::int64_t max_steps) {
    nb::gil_scoped_release r;
    return sim_->run_to(strain, max_steps);
  }

  double run_accumulated(double amount, std::int64_t max_steps) {
    nb::gil_scoped_release r;
    return sim_->run_accumulated(amount, max_steps);
  }

  nb::dict state() const {
    const engine::State& s = sim_->state();
    nb::dict d;
    d["positions"] = from_vec3(s.x);
    d["radii"] = to_numpy(std::vector<double>(s.a), {s.a.size()});
    std::vector<Vec3> U(s.size()), w(s.size());
    for (size_t i = 0; i < s.size(); ++i) { U[i] = s.lab_velocity(i); w[i] = s.lab_omega(i); }
    d["velocities"] = from_vec3(U);
    d["omega"] = from_vec3(w);
    d["velocity_fluctuations"] = from_vec3(s.U);
    d["omega_fluctuations"] = from_vec3(s.w);
    d["angles"] = from_vec3(s.angle);
    const Vec3 L = s.box.lengths();
    d["box"] = to_numpy(std::vector<double>{L.x, L.y, L.z}, {3});
    d["strain"] = s.strain();
    d["time"] = s.time;
    d["step"] = s.step;
    d["shear_rate"] = s.shear_rate;
    return d;
  }
  double strain() const { return sim_->state().strain(); }
  double time() const { return sim_->state().time; }
  std::int64_t steps() const { return sim_->state().step; }
  double shear_rate() const { return sim_->state().shear_rate; }

  // The solve at the current configuration: stress parts (dimensional) and diagnostics.
  nb::dict current() {
    const engine::Evaluation* ev;
    {
      nb::gil_scoped_release r;
      ev = &sim_->current();
    }
    nb::dict d;
    for (const engine::StressPartField& p : engine::stress_parts()) d[p.name] = from_sym(ev->stress[p.index]);
    d["shear_rate"] = ev->rate;
    d["rate_unit"] = sim_->rate_unit(ev->rate);
    d["residual"] = ev->residual;
    d["iterations"] = ev->iterations;
    d["pairs"] = ev->near.size();
    d["contacts"] = ev->contacts.contacts;
    d["frictional"] = ev->contacts.frictional;
    d["sliding"] = ev->contacts.sliding;
    d["bodies_in_contact"] = ev->contacts.bodies_in_contact;
    d["max_overlap"] = ev->contacts.max_overlap;
    d["overlap_max"] = ev->contacts.max_overlap_a;
    d["overlap_p99"] = ev->contacts.p99_overlap_a;
    d["passes"] = ev->contacts.passes;
    d["kn"] = sim_->balance().contacts().params().kn;
    d["kt"] = sim_->balance().contacts().params().kt;
    d["dt_next"] = sim_->next_dt();
    return d;
  }

  // The records by the names of engine/records.hpp: scalars (n,), stress parts (n, 6) as xx yy zz xy xz yz.
  nb::dict history() const {
    const auto& h = sim_->history();
    const size_t n = h.size();
    nb::dict d;
    for (const engine::RecordField& f : engine::record_fields()) {
      std::vector<double> v(n);
      for (size_t k = 0; k < n; ++k) v[k] = f.get(h[k]);
      d[f.name] = to_numpy(std::move(v), {n});
    }
    for (const engine::StressPartField& f : engine::stress_parts()) {
      std::vector<double> v(6 * n);
      for (size_t k = 0; k < n; ++k) {
        const Sym3& s = f.get(h[k]);
        const double c[6] = {s.xx, s.yy, s.zz, s.xy, s.xz, s.yz};
        for (int t = 0; t < 6; ++t) v[6 * k + t] = c[t];
      }
      d[f.name] = to_numpy(std::move(v), {n, 6});
    }
    return d;
  }

  nb::dict forces() {
    std::vector<engine::Simulation::ForcePart> f;
    {
      nb::gil_scoped_release r;
      f = sim_->forces();
    }
    nb::dict d;  // F_<part>, T_<part> for each force part of the registered terms (engine/terms.hpp)
    for (const auto& p : f) {
      d[("F_" + std::string(p.name)).c_str()] = from_vec3(p.F);
      d[("T_" + std::string(p.name)).c_str()] = from_vec3(p.T);
    }
    return d;
  }

  nb::tuple lubrication_forces(In2 U, In2 w, double rate) {
    std::vector<Vec3> F, T;
    const std::vector<Vec3> u = to_vec3(U, "U"), o = to_vec3(w, "omega");
    sim_->lubrication_forces(u, o, rate, F, T);
    return nb::make_tuple(from_vec3(F), from_vec3(T));
  }

  double balance_residual() {
    nb::gil_scoped_release r;
    return sim_->balance_residual();
  }

  nb::dict pairs() {
    const engine::Evaluation& ev = sim_->current();
    const size_t m = ev.near.size();
    std::vector<double> i(m), j(m), ky(m), h(m), xi(m), d(3 * m);
    for (size_t k = 0; k < m; ++k) {
      const auto& q = ev.near[k];
      i[k] = q.i; j[k] = q.j; ky[k] = q.ky; h[k] = q.h;
      xi[k] = sim_->balance().lubrication().pair_gap(k);
      d[3 * k] = q.d.x; d[3 * k + 1] = q.d.y; d[3 * k + 2] = q.d.z;
    }
    nb::dict out;
    out["i"] = to_numpy(std::move(i), {m});
    out["j"] = to_numpy(std::move(j), {m});
    out["ky"] = to_numpy(std::move(ky), {m});
    out["h"] = to_numpy(std::move(h), {m});
    out["xi_lubrication"] = to_numpy(std::move(xi), {m});
    out["d"] = to_numpy(std::move(d), {m, 3});
    return out;
  }

  nb::dict contacts() {
    sim_->current();
    const engine::Evaluation& ev = sim_->current();
    std::vector<double> i, j, h, Fn, fric, slid;
    std::vector<Vec3> n, F1, T1, T2;
    const auto& ct = sim_->balance().contacts();
    const engine::LinearFlow flow = sim_->state().box.flow(ev.rate);
    for (size_t k = 0; k < ct.records().size(); ++k) {
      const auto& r = ct.records()[k];
      if (!r.in_contact) continue;
      Vec3 f, t1, t2;
      ct.pair_force(k, ev.near, ev.U, ev.w, flow, true, f, t1, t2);
      i.push_back(r.i); j.push_back(r.j); h.push_back(r.h); Fn.push_back(r.Fn);
      n.push_back(r.n); F1.push_back(f); T1.push_back(t1); T2.push_back(t2);
      fric.push_back(r.frictional); slid.push_back(r.sliding);
    }
    const size_t m = i.size();
    nb::dict out;
    out["i"] = to_numpy(std::move(i), {m});
    out["j"] = to_numpy(std::move(j), {m});
    out["h"] = to_numpy(std::move(h), {m});
    out["Fn"] = to_numpy(std::move(Fn), {m});
    out["n"] = from_vec3(n);
    out["F1"] = from_vec3(F1);  // contact force on i at the end of the step (springs, friction and dashpots)
    out["T1"] = from_vec3(T1);
    out["T2"] = from_vec3(T2);
    out["frictional"] = to_numpy(std::move(fric), {m});
    out["sliding"] = to_numpy(std::move(slid), {m});
    return out;
  }

  // Checkpoint support (Simulation::synchronize/restore): the committed contact
  // histories as pair indices and a (m, 10) array xi_t, xi_r, n, sliding.
  nb::dict histories() const {
    const engine::HistoryList& h = sim_->committed_histories();
    const size_t m = h.size();
    std::vector<double> i(m), j(m), data(10 * m);
    for (size_t k = 0; k < m; ++k) {
      i[k] = static_cast<double>(h[k].key >> 32);
      j[k] = static_cast<double>(h[k].key & 0xffffffffu);
      const contact::ContactHistory& c = h[k].hist;
      const double v[10] = {c.xi_t.x, c.xi_t.y, c.xi_t.z, c.xi_r.x, c.xi_r.y, c.xi_r.z, c.n.x, c.n.y, c.n.z,
                            c.sliding ? 1.0 : 0.0};
      std::copy(v, v + 10, data.begin() + 10 * k);
    }
    nb::dict d;
    d["i"] = to_numpy(std::move(i), {m});
    d["j"] = to_numpy(std::move(j), {m});
    d["data"] = to_numpy(std::move(data), {m, 10});
    return d;
  }
  static engine::Control control_of(const std::string& control) {
    if (control == "rate") return engine::Control::rate;
    if (control == "stress") return engine::Control::stress;
    throw std::invalid_argument("control: unknown value '" + control + "'; expected one of rate, stress");
  }
  void set_flow(const std::string& control, double rate, double stress) {
    const engine::Control c = control_of(control);
    nb::gil_scoped_release r;
    sim_->set_flow(c, rate, stress);
  }
  // An oscillatory flow (flow.hpp): control "rate" (strain amplitude γ0) or "stress" (σ0).
  void set_oscillation(const std::string& control, double amplitude, double omega, double t0, double strain0,
                       double max_dt, bool resolve) {
    const engine::Control c = control_of(control);
    engine::Oscillation o{amplitude, omega, t0, strain0, max_dt};
    nb::gil_scoped_release r;
    sim_->set_oscillation(c, o, resolve);
  }
  double run_until(double time, std::int64_t max_steps) {
    nb::gil_scoped_release r;
    return sim_->run_until(time, max_steps);
  }
  void synchronize() {
    nb::gil_scoped_release r;
    sim_->synchronize();
  }
  void restore(double time, std::int64_t step, In2 angles, nb::ndarray<const double, nb::c_contig, nb::device::cpu> i,
               nb::ndarray<const double, nb::c_contig, nb::device::cpu> j,
               nb::ndarray<const double, nb::c_contig, nb::device::cpu> data, double dt_next,
               nb::ndarray<const double, nb::c_contig, nb::device::cpu> stiffness) {
    const size_t m = i.size();
    if (j.size() != m || data.size() != 10 * m)
      throw std::invalid_argument("histories: i, j and data (m, 10) must agree");
    engine::HistoryList h(m);
    const size_t n = sim_->state().size();
    for (size_t k = 0; k < m; ++k) {
      const double a = i.data()[k], b = j.data()[k];
      if (!(a >= 0 && b >= 0 && a < n && b < n && a == std::floor(a) && b == std::floor(b)))
        throw std::invalid_argument("histories: pair indices must be integers in [0, n)");
      h[k].key = engine::pair_key(static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b));
      const double* v = data.data() + 10 * k;
      for (int c = 0; c < 10; ++c)
        if (!std::isfinite(v[c])) throw std::invalid_argument("histories: data must be finite");
      h[k].hist.xi_t = Vec3{v[0], v[1], v[2]};
      h[k].hist.xi_r = Vec3{v[3], v[4], v[5]};
      h[k].hist.n = Vec3{v[6], v[7], v[8]};
      h[k].hist.sliding = v[9] != 0.0;
    }
    if (!(dt_next >= 0.0) || !std::isfinite(dt_next)) throw std::invalid_argument("dt_next: must be finite and >= 0");
    if (stiffness.size() == 0) {
      sim_->restore(time, step, to_vec3(angles, "angles"), std::move(h), dt_next);
      return;
    }
    constexpr size_t kState = engine::StiffnessState::kFields;
    if (stiffness.size() != 4 + kState)
      throw std::invalid_argument("stiffness: expected kn, kt, kr in force, the controller's state (" +
                                  std::to_string(kState) + " numbers, stiffness.hpp) and the step factor");
    const double* v = stiffness.data();
    const engine::StiffnessState st = engine::StiffnessState::from_array(v + 3);
    sim_->restore(time, step, to_vec3(angles, "angles"), std::move(h), dt_next, &st, v, v[3 + kState]);
  }
  // The run's state beyond positions and histories: (dt_next, kn, kt, kr in
  // force, the stiffness controller's state (StiffnessState::to_array), the
  // contact set's step factor).
  std::vector<double> run_state() const {
    const auto& c = sim_->balance().contacts().params();
    std::vector<double> v = {sim_->next_dt(), c.kn, c.kt, c.kr};
    v.resize(4 + engine::StiffnessState::kFields);
    sim_->stiffness().state().to_array(v.data() + 4);
    v.push_back(sim_->step_factor());
    return v;
  }
  void clear_history() { sim_->clear_history(); }
  std::uint64_t predictor_repeats() const { return sim_->predictor_repeats(); }
  // Per-particle stresslets (Simulation::particle_stress), (n, 6) each: xx yy zz xy xz yz.
  nb::dict particle_stress() {
    engine::Simulation::ParticleStress ps;
    {
      nb::gil_scoped_release r;
      ps = sim_->particle_stress();
    }
    nb::dict d;  // the stress parts with a per-body form, by name (engine/terms.hpp)
    for (const auto& p : ps) {
      if (p.per_body.empty()) continue;
      const size_t n = p.per_body.size();
      std::vector<double> out(6 * n);
      for (size_t i = 0; i < n; ++i) {
        const Sym3& t = p.per_body[i];
        const double c[6] = {t.xx, t.yy, t.zz, t.xy, t.xz, t.yz};
        std::copy(c, c + 6, out.begin() + 6 * i);
      }
      d[p.name] = to_numpy(std::move(out), {n, 6});
    }
    return d;
  }

  int threads() const { return sim_->threads(); }
  void set_threads(int t) { sim_->set_threads(t); }
  nb::dict neighbor_stats() const {
    const auto& s = sim_->neighbors().stats();
    nb::dict d;
    d["builds"] = s.builds;
    d["checks"] = s.checks;
    d["pairs"] = s.pairs;
    return d;
  }

 private:
  std::unique_ptr<engine::Simulation> sim_;
};

}  // namespace

void bind_engine(nb::module_& m) {
  nb::exception<engine::PackingError>(m, "PackingError", PyExc_ValueError);
  m.def("bidisperse_radii", &engine::bidisperse_radii, nb::arg("n"), nb::arg("size_ratio"),
        nb::arg("large_fraction"), "Radii 1 and size_ratio; large_fraction is by volume.");
  m.def("lognormal_radii", &engine::lognormal_radii, nb::arg("n"), nb::arg("sigma"), nb::arg("seed"),
        nb::arg("truncate") = 3.0, "Lognormal radii with mean 1, cut at ±truncate·sigma.");
  m.def("random_packing", &random_packing, nb::arg("radii"), nb::arg("phi"), nb::arg("aspect"),
        nb::arg("seed"), nb::arg("spatial") = false,
        "Random non-overlapping periodic packing at volume fraction phi (spatial: in Morton order).");

  m.def("initial_kn", &engine::initial_kn, nb::arg("overlap"), nb::arg("a_min"), nb::arg("viscosity"),
        nb::arg("shear_rate"), nb::arg("stress_control"), nb::arg("stress"),
        "The kn an overlap-controlled run starts from (stiffness.hpp).");

  nb::exception<engine::ConvergenceError>(m, "ConvergenceError", PyExc_RuntimeError);
  m.def("record_fields", []() {
          nb::list out;
          for (const engine::RecordField& f : engine::record_fields())
            out.append(nb::make_tuple(f.name, f.integer, f.clock));
          return out;
        }, "The per-step record's scalar fields: [(name, integer, clock)] (src/engine/records.hpp).");
  m.def("stress_parts", []() {
          nb::list out;
          for (const engine::StressPartField& f : engine::stress_parts()) out.append(f.name);
          return out;
        }, "The names of the stress contributions, in the record's order (src/engine/records.hpp).");
  m.def("stress_groups", []() {
          nb::dict out;
          for (const engine::StressPartField& f : engine::stress_parts()) out[f.name] = f.group;
          return out;
        }, "The group of each stress contribution in the rheology's split (hydrodynamic, contact, repulsion).");
  m.def("engine_terms", []() {
          nb::list out;
          for (const engine::TermInfo& t : engine::term_registry()) {
            nb::list st, fo;
            for (size_t q = 0; q < t.stress_count; ++q) st.append(t.stress[q].name);
            for (size_t q = 0; q < t.force_count; ++q) fo.append(t.force[q]);
            out.append(nb::make_tuple(t.name, st, fo));
          }
          return out;
        }, "The registered engine terms: [(name, stress parts, force parts)] (src/engine/terms.hpp).");
  m.def("engine_options", &engine_option_table,
        "The engine's options: [{name, kind, default, choices}] (src/engine/options.hpp).");
  m.def("_par_threshold", []() { return engine::par_threshold(); },
        "Loops up to this size run serially (tests lower it to exercise the parallel paths).");
  m.def("_set_par_threshold", [](std::size_t n) { engine::par_threshold() = n; }, nb::arg("n"));
  nb::class_<Engine>(m, "Engine", "The sheared-suspension engine (src/engine/simulation.hpp).")
      .def(nb::init<In2, nb::ndarray<const double, nb::c_contig, nb::device::cpu>, std::array<double, 3>, double,
                    nb::dict>(),
           nb::arg("positions"), nb::arg("radii"), nb::arg("box"), nb::arg("strain"), nb::arg("options"))
      .def("evaluate", &Engine::evaluate, "Solve the current configuration (once).")
      .def("step", &Engine::step, nb::arg("count") = 1)
      .def("run_to", &Engine::run_to, nb::arg("strain"), nb::arg("max_steps") = -1)
      .def("state", &Engine::state)
      .def("current", &Engine::current)
      .def("history", &Engine::history)
      .def("forces", &Engine::forces)
      .def("lubrication_forces", &Engine::lubrication_forces, nb::arg("U"), nb::arg("omega"), nb::arg("rate"))
      .def("balance_residual", &Engine::balance_residual)
      .def("pairs", &Engine::pairs)
      .def("contacts", &Engine::contacts)
      .def("neighbor_stats", &Engine::neighbor_stats)
      .def("histories", &Engine::histories, "Committed contact histories (checkpoints).")
      .def("run_accumulated", &Engine::run_accumulated, nb::arg("amount"), nb::arg("max_steps") = -1,
           "Step until the accumulated strain |dgamma| reaches amount; returns it (protocols).")
      .def("set_flow", &Engine::set_flow, nb::arg("control"), nb::arg("shear_rate"), nb::arg("stress"),
           "Change the control and the rate or target stress; re-solves cold and records (protocols).")
      .def("set_oscillation", &Engine::set_oscillation, nb::arg("control"), nb::arg("amplitude"), nb::arg("omega"),
           nb::arg("t0"), nb::arg("strain0"), nb::arg("max_dt"), nb::arg("resolve") = true,
           "An oscillatory strain (rate control) or stress from now on (flow.hpp).")
      .def("run_until", &Engine::run_until, nb::arg("time"), nb::arg("max_steps") = -1,
           "Steps until the time lands on `time`; returns the accumulated strain.")
      .def("synchronize", &Engine::synchronize, "Cold re-solve with a fresh neighbour list (checkpoints).")
      .def("restore", &Engine::restore, nb::arg("time"), nb::arg("step"), nb::arg("angles"), nb::arg("i"),
           nb::arg("j"), nb::arg("data"), nb::arg("dt_next"), nb::arg("stiffness"))
      .def("run_state", &Engine::run_state, "(dt_next, kn, kt, kr in force, the stiffness controller's state, step factor): checkpoints.")
      .def("clear_history", &Engine::clear_history)
      .def("predictor_repeats", &Engine::predictor_repeats,
           "Predictor–corrector: the predictors solved again at a shorter step after their contact set froze.")
      .def("particle_stress", &Engine::particle_stress, "Per-particle stresslets (n, 6) by contribution.")
      .def_prop_ro("strain", &Engine::strain)
      .def_prop_ro("time", &Engine::time)
      .def_prop_ro("steps", &Engine::steps)
      .def_prop_ro("shear_rate", &Engine::shear_rate)
      .def_prop_rw("threads", &Engine::threads, &Engine::set_threads);
}
