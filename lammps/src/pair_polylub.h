/* polylub: pair_style polylub and polylub/omp for LAMMPS.

   Near-field lubrication between unequal spheres (polylub's simplified
   kernel, docs/physics.md §3), optional one-body Stokes drag and Einstein
   stresslet relative to the imposed flow, and the stresslets as the per-atom
   virial.  The physics comes from the header-only core in include/polylub/;
   this file only maps LAMMPS's atoms, neighbour lists and box deformation
   onto it.  See docs/lammps_plugin.md.

   Built as a plugin (lammps/CMakeLists.txt) or compiled into a LAMMPS source
   tree (lammps/install_into_lammps.sh), where PAIR_CLASS registers the styles.
*/

#ifdef PAIR_CLASS
// clang-format off
PairStyle(polylub,PairPolylub);
PairStyle(polylub/omp,PairPolylubOMP);
// clang-format on
#else

#ifndef POLYLUB_LMP_PAIR_POLYLUB_H
#define POLYLUB_LMP_PAIR_POLYLUB_H

#include <vector>

#include "pair.h"
#include "polylub/pair.hpp"

namespace LAMMPS_NS {

class PairPolylub : public Pair {
 public:
  explicit PairPolylub(class LAMMPS *);
  ~PairPolylub() override;

  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  void setup() override;
  double init_one(int, int) override;
  double memory_usage() override;
  void *extract(const char *, int &) override;

  // The imposed linear flow v∞(x) = L·(x − lo) + v_lo that fix deform (remap v)
  // creates: L = Ḣ·H⁻¹ from the box rates; E = dev sym L, Ω = ½ curl v∞.
  struct Flow {
    double L[3][3];
    double lo[3], vlo[3];
    double E[6];  // xx yy zz xy xz yz (traceless part of sym L)
    double Om[3];
  };

 protected:
  // settings
  // (mu, h_min and h_max are pair_style's required arguments; the options' defaults are the core's PairOptions)
  double mu_ = 1.0, h_min_ = 0.0, h_max_ = 0.0;
  int order_ = static_cast<int>(polylub::PairOptions{}.order);  // polylub::Order: 0 leading, 1 log, 2 full
  // polylub::ContactLubrication: 0 frozen, 1 off (pair.hpp, carries_lubrication)
  int in_contact_ = static_cast<int>(polylub::PairOptions{}.in_contact);
  // polylub::Regularization: 0 floor, 1 shift (pair.hpp, regularized_gap)
  int regularization_ = static_cast<int>(polylub::PairOptions{}.regularization);
  int form_ = 1;            // polylub::Form (forms.hpp); 1 = simplified, the SIMD path
  bool drag_ = false, strain_correction_ = polylub::PairOptions{}.strain_correction;

  // per-type largest radius (index 1..ntypes), set in init_style()
  std::vector<double> maxrad_;

  // work space per piece of the neighbour list (64 atoms): the interacting
  // pairs (list atom i, and j, as ~j when j is sphere 1), the atoms of
  // spheres 1 and 2, the other inputs (blocks of kBlock pairs, kIn rows:
  // d = x2 − x1, a, b, w1, w2), the results (kOut rows: F1, T1, T2, S1, S2)
  // and the piece's share of the global virial; shares_[thread][piece]
  static constexpr int kIn = 7, kOut = 21, kBlock = 64;
  struct Share {
    std::vector<int> idx, sid;
    std::vector<double> rec, out;
    double vir[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    long m = 0;
  };
  std::vector<std::vector<Share>> shares_;

  // the neighbour list trimmed by the actual radii (trim_list())
  std::vector<long> tfirst_;
  std::vector<int> tj_;
  bigint trim_builds_ = -1;
  class NeighList *trim_list_ = nullptr;
  int trim_inum_ = -1;
  void trim_list();

  virtual int threads() const { return 1; }
  void allocate();
  Flow imposed_flow() const;
  void collect_share(Share &, long ii_begin, long ii_end);
  template <bool Canonical>
  void collect_share_t(Share &, long ii_begin, long ii_end);
  void evaluate_share(Share &, bool stresslet, const Flow &);
  polylub::PairOptions pair_options(bool strain_correction, bool stresslet) const;
  template <int W, bool Stresslet, bool Strain, bool StoreS>
  void evaluate_share_simd(Share &, const Flow &);
  template <bool Stresslet>
  void evaluate_share_scalar(Share &, const Flow &);
  void scatter(const Share &, bool stresslet, double *vir);
  void one_body(int nthreads, bool stresslet, const Flow &flow);
};

// Same physics, OpenMP threads (comm->nthreads, set by `package omp N`).
// Pairs are evaluated in parallel into private slots and summed into the
// force arrays in one fixed order, so results do not depend on the number
// of threads (bit for bit) and there are no races.
class PairPolylubOMP : public PairPolylub {
 public:
  explicit PairPolylubOMP(class LAMMPS *);

 protected:
  int threads() const override;
};

}  // namespace LAMMPS_NS

#endif
#endif
