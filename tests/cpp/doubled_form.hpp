// A lubrication form added for the tests only, in the way a new form is added:
// its kernel and one row of the registry (here through POLYLUB_EXTRA_FORMS
// instead of a row in include/polylub/forms.hpp).  Included first by
// tests/cpp/test_form_registry.cpp (the pair API, the engine), and compiled
// into a test build of the LAMMPS plugin with
// -DPOLYLUB_EXTRA_FORMS_HEADER=<this file> (tests/test_lammps_plugin_forms.py).
#pragma once

#include "polylub/kernels/matrix_blocks.hpp"
#include "polylub/kernels/simplified.hpp"

namespace polylub::kernels {
// Twice the simplified form: a kernel whose answer is known.
template <class T>
POLYLUB_INLINE PairOutputT<T> doubled(const PairInputT<T>& in, const PairOptions& opt) noexcept {
  PairOutputT<T> o = simplified(in, opt);
  const T two = T(2.0);
  o.F1 = two * o.F1; o.F2 = two * o.F2; o.T1 = two * o.T1; o.T2 = two * o.T2;
  if (opt.stresslet) { o.S1 = two * o.S1; o.S2 = two * o.S2; }
  return o;
}
// Its pair matrix: twice the simplified form's blocks (pair_operator.hpp, P1); at rest it exerts nothing
// (no strain correction here).
inline PairMatrix doubled_matrix(const PairInput& in, const PairOptions& opt) noexcept {
  const PairFrameT<double> f = make_frame(in, opt);
  return pair_operator_matrix(f.n, simplified_scalars(in.a, in.b, f.xi, opt), 2.0 * in.mu);
}
}  // namespace polylub::kernels
#define POLYLUB_EXTRA_FORMS(X) X(doubled, doubled, true, false, true, false)
