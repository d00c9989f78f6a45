// polylub: the pair resistance matrix of every form, for implicit
// (force-balance) solvers: (F1, T1, F2, T2) = −R·(U1, ω1, U2, ω2) + f0
// (matrix_blocks.hpp).  No form is probed:
//   * a form with the structure (P1) (forms.hpp, `scalars` true or matrix):
//     R from its scalars and the core's pair operator (pair_operator.hpp);
//   * the others: the kernel's own kernels::<kernel>_matrix (full.hpp,
//     lammps_poly.hpp);
// f0 is the kernel at rest in the imposed flow (one evaluation).  The tests
// compare every form against probing its kernel (tests/cpp/probe_matrix.hpp).
#pragma once

#include "../lubrication.hpp"
#include "matrix_blocks.hpp"

namespace polylub::kernels {

// R of a form with the structure (P1), from its scalars (×μ) at the regularised gap, and f0.
inline PairMatrix structured_matrix(Form form, const PairInput& in, const PairOptions& opt) noexcept {
  const PairFrameT<double> f = make_frame(in, opt);
  PairMatrix m = pair_operator_matrix(f.n, form_scalars(form, in.a, in.b, f.xi, opt), in.mu);
  PairOptions o = opt;
  o.stresslet = false;
  const PairOutput z = pair_lubrication(form, at_rest(in), o);
  matrix_blocks::put_f0(m, z.F1, z.T1, z.F2, z.T2);
  return m;
}

// The pair matrix of any form (forms.hpp dispatches).
inline PairMatrix pair_matrix(Form form, const PairInput& in, const PairOptions& opt) noexcept {
  if (kFormMatrixScalars[static_cast<int>(form)]) return structured_matrix(form, in, opt);
  switch (form) {
#define POLYLUB_FORM_MATRIX(name, kernel, simd, flow, full, scalars) \
  POLYLUB_UNLESS_##scalars(case Form::name: return kernels::kernel##_matrix(in, opt);)
    POLYLUB_FORMS(POLYLUB_FORM_MATRIX)
#undef POLYLUB_FORM_MATRIX
    default: return structured_matrix(form, in, opt);
  }
}

}  // namespace polylub::kernels
