// polylub engine: one-body Stokes drag (the isolated-sphere resistance of
// include/polylub/single.hpp, (S1)), in the fluctuation unknowns:
//     F_i = −6πμ a_i U'_i,   T_i = −8πμ a_i³ ω'_i.
//
// In the fluctuation unknowns (state.hpp) it is a diagonal resistance with no
// source.  Its stresslet is the Einstein one, (20/3)πμ a_i³ E∞ (stress.hpp):
// the isolated sphere's G and H vanish, so it does not depend on U', ω'.
#pragma once

#include <cstddef>
#include <vector>

#include "engine/parallel.hpp"
#include "engine/resistance_matrix.hpp"
#include "polylub/single.hpp"
#include "polylub/vec.hpp"

namespace polylub::engine {

struct DragTerm {
  double mu = 1.0;

  double translational(double a) const noexcept { return single::translational_drag(mu, a); }
  double rotational(double a) const noexcept { return single::rotational_drag(mu, a); }

  void add_to(BlockMatrix& A, const double* a, int threads) const {
    par_for(A.bodies(), threads, [&](std::size_t b) {
      Block6& D = A.diag(b);
      const double t = translational(a[b]), r = rotational(a[b]);
      for (int k = 0; k < 3; ++k) {
        D[7 * k] += t;
        D[7 * (k + 3)] += r;
      }
    });
  }

  void forces(const double* a, const std::vector<Vec3>& U, const std::vector<Vec3>& w, std::vector<Vec3>& F,
              std::vector<Vec3>& T) const {
    F.resize(U.size());
    T.resize(U.size());
    for (std::size_t i = 0; i < U.size(); ++i) {
      F[i] = (-translational(a[i])) * U[i];
      T[i] = (-rotational(a[i])) * w[i];
    }
  }
};

}  // namespace polylub::engine
