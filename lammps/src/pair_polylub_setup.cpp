/* polylub: pair_style polylub for LAMMPS, set-up half: construction, the
   pair_style/pair_coeff syntax, init_style checks and the imposed flow.
   The evaluation is in pair_polylub.cpp; conventions are documented there
   and in docs/lammps_plugin.md. */

#include "pair_polylub.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <string>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "utils.h"

#include "polylub/kernels/simplified.hpp"
#include "polylub/lubrication.hpp"
#include "polylub/simd.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace LAMMPS_NS;

namespace {

bool parse_yes_no(const char *file, int line, const char *word, const char *value, LAMMPS *lmp) {
  const std::string v(value);
  if (v == "yes") return true;
  if (v == "no") return false;
  lmp->error->all(file, line, "Illegal pair_style polylub keyword {} value '{}': expected yes or no", word, v);
  return false;
}

// The index of `value` among the core's names of an option (kFormNames, kRegularizationNames, ...).
template <std::size_t N>
int parse_name(const char *file, int line, const char *word, const char *value, const char *const (&names)[N],
               LAMMPS *lmp) {
  const std::string v(value);
  std::string all;
  for (std::size_t i = 0; i < N; i++) {
    if (v == names[i]) return static_cast<int>(i);
    all += (i ? ", " : "") + std::string(names[i]);
  }
  lmp->error->all(file, line, "Illegal pair_style polylub {} '{}': expected one of {}", word, v, all);
  return -1;
}

}  // namespace


/* ---------------------------------------------------------------------- */

PairPolylub::PairPolylub(LAMMPS *lmp) : Pair(lmp)
{
  single_enable = 0;
  restartinfo = 0;
  one_coeff = 1;
  // the virial is the stresslet sum, not Σ x·f: it is tallied explicitly
  no_virial_fdotr_compute = 1;
  writedata = 0;
}

PairPolylub::~PairPolylub()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
  }
}

void PairPolylub::allocate()
{
  allocated = 1;
  const int n = atom->ntypes + 1;
  memory->create(setflag, n, n, "pair:setflag");
  memory->create(cutsq, n, n, "pair:cutsq");
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) setflag[i][j] = 0;
}

/* ----------------------------------------------------------------------
   pair_style polylub mu h_min h_max [order leading|log|full] [drag yes|no]
                      [strain_correction yes|no] [regularization floor|shift]
                      [in_contact frozen|off] [form simplified|full|ball_melrose|lammps_poly|...]
------------------------------------------------------------------------- */

void PairPolylub::settings(int narg, char **arg)
{
  if (narg < 3)
    error->all(FLERR,
               "Illegal pair_style polylub command: expected mu h_min h_max [order log|full] "
               "[drag yes|no] [strain_correction yes|no] [regularization floor|shift] [in_contact frozen|off] "
               "[form NAME]");
  mu_ = utils::numeric(FLERR, arg[0], false, lmp);
  h_min_ = utils::numeric(FLERR, arg[1], false, lmp);
  h_max_ = utils::numeric(FLERR, arg[2], false, lmp);
  const polylub::PairOptions defaults{};  // the core's defaults of the keywords not given
  order_ = static_cast<int>(defaults.order);
  drag_ = false;
  strain_correction_ = defaults.strain_correction;
  regularization_ = static_cast<int>(defaults.regularization);
  in_contact_ = static_cast<int>(defaults.in_contact);
  form_ = static_cast<int>(polylub::Form::simplified);

  for (int iarg = 3; iarg < narg; iarg += 2) {
    const std::string key(arg[iarg]);
    if (iarg + 1 >= narg)
      error->all(FLERR, "Illegal pair_style polylub command: keyword {} needs a value", key);
    const char *val = arg[iarg + 1];
    if (key == "order") {
      order_ = parse_name(FLERR, "order", val, polylub::kOrderNames, lmp);
    } else if (key == "drag") {
      drag_ = parse_yes_no(FLERR, "drag", val, lmp);
    } else if (key == "strain_correction") {
      strain_correction_ = parse_yes_no(FLERR, "strain_correction", val, lmp);
    } else if (key == "form") {
      form_ = parse_name(FLERR, "form", val, polylub::kFormNames, lmp);
    } else if (key == "regularization") {
      regularization_ = parse_name(FLERR, "regularization", val, polylub::kRegularizationNames, lmp);
    } else if (key == "in_contact") {
      in_contact_ = parse_name(FLERR, "in_contact", val, polylub::kContactLubricationNames, lmp);
    } else {
      error->all(FLERR,
                 "Illegal pair_style polylub keyword '{}': expected order, drag, strain_correction, "
                 "regularization, in_contact or form",
                 key);
    }
  }

  if (const std::string e = polylub::form_order_error(static_cast<polylub::Form>(form_),
                                                       static_cast<polylub::Order>(order_));
      !e.empty())
    error->all(FLERR, "Illegal pair_style polylub {}", e);
  if (!(mu_ > 0.0) || !std::isfinite(mu_))
    error->all(FLERR, "Illegal pair_style polylub mu = {}: the viscosity must be finite and > 0", mu_);
  if (!(h_min_ > 0.0) || !std::isfinite(h_min_))
    error->all(FLERR,
               "Illegal pair_style polylub h_min = {}: the floor on the dimensionless gap "
               "xi = 2h/(a_i+a_j) must be finite and > 0",
               h_min_);
  if (!(h_max_ > h_min_) || !std::isfinite(h_max_))
    error->all(FLERR, "Illegal pair_style polylub h_max = {}: must be finite and > h_min = {}", h_max_,
               h_min_);
  if (order_ != 0 && h_max_ > 1.0)
    error->all(FLERR,
               "Illegal pair_style polylub h_max = {}: must be <= 1 with order log or full "
               "(ln(1/xi) changes sign at xi = 1)",
               h_max_);
}

/* ----------------------------------------------------------------------
   pair_coeff * *   (no parameters: everything scales with the radii)
------------------------------------------------------------------------- */

void PairPolylub::coeff(int narg, char **arg)
{
  if (narg != 2)
    error->all(FLERR,
               "Incorrect args for pair coefficients: pair_style polylub takes no per-type "
               "parameters, use pair_coeff * *");
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = std::max(jlo, i); j <= jhi; j++) {
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients");
}

/* ---------------------------------------------------------------------- */

void PairPolylub::init_style()
{
  if (!atom->radius_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR,
               "Pair style polylub requires per-atom radius, omega and torque (atom_style sphere)");
  if (comm->ghost_velocity == 0)
    error->all(FLERR,
               "Pair style polylub requires ghost atoms to carry velocities and angular "
               "velocities: add 'comm_modify vel yes' before the run");
  if (!allocated) error->all(FLERR, "Pair style polylub: pair_coeff * * is missing");

  // largest radius per type, for the neighbour cutoffs
  const int ntypes = atom->ntypes;
  std::vector<double> local(ntypes + 1, 0.0);
  const double *radius = atom->radius;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  int bad = 0;
  for (int i = 0; i < nlocal; i++) {
    if (!(radius[i] > 0.0)) bad = 1;
    local[type[i]] = std::max(local[type[i]], radius[i]);
  }
  int anybad = 0;
  MPI_Allreduce(&bad, &anybad, 1, MPI_INT, MPI_MAX, world);
  if (anybad) error->all(FLERR, "Pair style polylub requires every atom to have a radius > 0");
  maxrad_.assign(ntypes + 1, 0.0);
  MPI_Allreduce(local.data(), maxrad_.data(), ntypes + 1, MPI_DOUBLE, MPI_MAX, world);
  double rmax = 0.0;
  for (int t = 1; t <= ntypes; t++) rmax = std::max(rmax, maxrad_[t]);
  if (!(rmax > 0.0)) rmax = 1.0;  // no atoms yet: any positive value
  for (int t = 1; t <= ntypes; t++)
    if (!(maxrad_[t] > 0.0)) maxrad_[t] = rmax;  // types without atoms (yet)

  trim_builds_ = -1;            // radii may have changed: trim again
  neighbor->add_request(this);  // half list; newton on or off
}

// Domain knows about fix deform only after the pair style was initialised:
// check here, before every run.
void PairPolylub::setup()
{
  if (domain->deform_flag && !domain->deform_vremap)
    error->all(FLERR,
               "Pair style polylub with fix deform requires 'remap v': the pair forces use "
               "lab-frame velocities, and only remap v gives ghost images the streaming "
               "velocity of their position");
}

double PairPolylub::init_one(int i, int j)
{
  if (setflag[i][j] == 0 && setflag[std::min(i, j)][std::max(i, j)] == 0)
    error->all(FLERR, "Pair style polylub: all pair coeffs are not set, use pair_coeff * *");
  // ξ < h_max  ⇔  R < (a_i + a_j)(1 + h_max/2)
  return polylub::interaction_distance(maxrad_[i], maxrad_[j], h_max_);
}

/* ----------------------------------------------------------------------
   imposed flow from the box deformation rates (zero without fix deform)
------------------------------------------------------------------------- */

PairPolylub::Flow PairPolylub::imposed_flow() const
{
  Flow fl{};
  // only fix deform with remap v defines a streaming flow (other fixes that
  // change the box, e.g. a barostat, do not move the fluid)
  if (!(domain->deform_flag && domain->deform_vremap)) {
    for (int k = 0; k < 3; k++) fl.lo[k] = domain->boxlo[k];
    return fl;
  }
  const double *hi = domain->h_inv;
  const double *hr = domain->h_rate, *hrl = domain->h_ratelo;
  // H = [[h0 h5 h4] [0 h1 h3] [0 0 h2]] (Voigt order of domain->h; columns:
  // the box edge vectors); the streaming velocity is Ḣ·λ + v_lo with
  // λ = H⁻¹(x − lo), so its gradient is L = Ḣ·H⁻¹
  const double Hdot[3][3] = {{hr[0], hr[5], hr[4]}, {0.0, hr[1], hr[3]}, {0.0, 0.0, hr[2]}};
  const double Hinv[3][3] = {{hi[0], hi[5], hi[4]}, {0.0, hi[1], hi[3]}, {0.0, 0.0, hi[2]}};
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++) {
      double s = 0.0;
      for (int k = 0; k < 3; k++) s += Hdot[r][k] * Hinv[k][c];
      fl.L[r][c] = s;
    }
  for (int k = 0; k < 3; k++) {
    fl.lo[k] = domain->boxlo[k];
    fl.vlo[k] = hrl[k];
  }
  const double tr3 = (fl.L[0][0] + fl.L[1][1] + fl.L[2][2]) / 3.0;
  fl.E[0] = fl.L[0][0] - tr3;
  fl.E[1] = fl.L[1][1] - tr3;
  fl.E[2] = fl.L[2][2] - tr3;
  fl.E[3] = 0.5 * (fl.L[0][1] + fl.L[1][0]);
  fl.E[4] = 0.5 * (fl.L[0][2] + fl.L[2][0]);
  fl.E[5] = 0.5 * (fl.L[1][2] + fl.L[2][1]);
  // Ω = ½ ∇×v∞: (∇×v)_x = ∂v_z/∂y − ∂v_y/∂z = L_zy − L_yz, ...
  fl.Om[0] = 0.5 * (fl.L[2][1] - fl.L[1][2]);
  fl.Om[1] = 0.5 * (fl.L[0][2] - fl.L[2][0]);
  fl.Om[2] = 0.5 * (fl.L[1][0] - fl.L[0][1]);
  return fl;
}

double PairPolylub::memory_usage()
{
  double bytes = Pair::memory_usage();
  bytes += (double) tfirst_.capacity() * sizeof(long) + (double) tj_.capacity() * sizeof(int);
  for (const auto &v : shares_)
    for (const auto &sh : v)
      bytes += (double) sh.idx.capacity() * sizeof(int) +
          (double) (sh.rec.capacity() + sh.out.capacity()) * sizeof(double);
  return bytes;
}

void *PairPolylub::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, "mu") == 0) return (void *) &mu_;
  if (strcmp(name, "h_min") == 0) return (void *) &h_min_;
  if (strcmp(name, "h_max") == 0) return (void *) &h_max_;
  return nullptr;
}
