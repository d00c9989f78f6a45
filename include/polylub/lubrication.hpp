// polylub: umbrella header.  One pair, one call: pick a form, get F, T, S.
// The forms are registered in forms.hpp; this header derives from the
// registry the Form enum, its names and the dispatch.
#pragma once

#include <string>

#include "forms.hpp"
#include "pair.hpp"
#include "resistance.hpp"

namespace polylub {

enum class Form : int {
#define POLYLUB_FORM_ENUM(name, kernel, simd, flow, full, scalars) name,
  POLYLUB_FORMS(POLYLUB_FORM_ENUM)
#undef POLYLUB_FORM_ENUM
};
// The forms' names, index = the enum's value.
inline constexpr const char* kFormNames[] = {
#define POLYLUB_FORM_NAME(name, kernel, simd, flow, full, scalars) #name,
    POLYLUB_FORMS(POLYLUB_FORM_NAME)
#undef POLYLUB_FORM_NAME
};
inline constexpr int kForms = static_cast<int>(sizeof(kFormNames) / sizeof(kFormNames[0]));

// The registry's row of form F: its kernel and properties.
template <Form F>
struct FormTraits;
#define POLYLUB_FORM_TRAITS(name, kernel, simd_, flow_, full, scalars)                                            \
  template <>                                                                                      \
  struct FormTraits<Form::name> {                                                                  \
    static constexpr bool simd = simd_;                                                            \
    static constexpr bool flow = flow_;                                                            \
    template <class T>                                                                             \
    static POLYLUB_INLINE PairOutputT<T> eval(const PairInputT<T>& in, const PairOptions& opt) noexcept { \
      return kernels::kernel(in, opt);                                                             \
    }                                                                                              \
  };
POLYLUB_FORMS(POLYLUB_FORM_TRAITS)
#undef POLYLUB_FORM_TRAITS

// Whether each form has order "full", index = the enum's value.
inline constexpr bool kFormHasFullOrder[] = {
#define POLYLUB_FORM_FULL(name, kernel, simd, flow, full, scalars) full,
    POLYLUB_FORMS(POLYLUB_FORM_FULL)
#undef POLYLUB_FORM_FULL
};
// Whether each form has the structure (P1) and exports its scalars, index = the enum's value.
inline constexpr bool kFormHasScalars[] = {
#define POLYLUB_FORM_SCALARS(name, kernel, simd, flow, full, scalars) POLYLUB_CLOSED_##scalars,
    POLYLUB_FORMS(POLYLUB_FORM_SCALARS)
#undef POLYLUB_FORM_SCALARS
};
// Whether each form's pair matrix has the structure (P1), its scalars exported (closed forms included).
inline constexpr bool kFormMatrixScalars[] = {
#define POLYLUB_FORM_SCALARS(name, kernel, simd, flow, full, scalars) POLYLUB_MATRIX_##scalars,
    POLYLUB_FORMS(POLYLUB_FORM_SCALARS)
#undef POLYLUB_FORM_SCALARS
};
// The scalars of a form with the structure (P1) (kernels::<kernel>_scalars,
// kFormMatrixScalars: for a "matrix" form only those of the velocity blocks);
// zeros for the others, whose pair matrix is the kernel's (kernels::<kernel>_matrix).
POLYLUB_INLINE Resistance form_scalars(Form form, double a, double b, double xi, const PairOptions& opt) noexcept {
  switch (form) {
#define POLYLUB_FORM_SCALARS(name, kernel, simd, flow, full, scalars) \
  POLYLUB_IF_##scalars(case Form::name: return kernels::kernel##_scalars(a, b, xi, opt);)
    POLYLUB_FORMS(POLYLUB_FORM_SCALARS)
#undef POLYLUB_FORM_SCALARS
    default: return Resistance{};
  }
}

// The one check of a form's orders: the message naming `order`, or "" when the pair is valid.
inline std::string form_order_error(Form form, Order order) {
  if (order != Order::full || kFormHasFullOrder[static_cast<int>(form)]) return "";
  return std::string("order: form '") + kFormNames[static_cast<int>(form)] +
         "' has only the orders 'leading' and 'log'";
}

POLYLUB_INLINE PairOutput pair_lubrication(Form form, const PairInput& in, const PairOptions& opt) noexcept {
  switch (form) {
#define POLYLUB_FORM_CALL(name, kernel, simd, flow, full, scalars) \
  case Form::name: return FormTraits<Form::name>::eval(in, opt);
    POLYLUB_FORMS(POLYLUB_FORM_CALL)
#undef POLYLUB_FORM_CALL
  }
  return FormTraits<Form::simplified>::eval(in, opt);
}

// The range rule of a form: a pair of radii a, b carries lubrication while ξ = 2h/(a+b) < range_gap.  Every
// form but lfdem: h_max (pair.hpp, interaction_distance); lfdem: LF_DEM's rule for ratios ≥ 2
// (kernels/lfdem.hpp).  range_gap ≤ h_max always, so interaction_distance bounds every form's range.
inline double range_gap(Form form, double a, double b, double h_max) noexcept {
  return form == Form::lfdem ? kernels::lfdem_range_gap(a, b, h_max) : h_max;
}

}  // namespace polylub
