// polylub: umbrella header.  One pair, one call: pick a form, get F, T, S.
// The forms are registered in forms.hpp; this header derives from the
// registry the Form enum, its names and the dispatch.
#pragma once

#include "forms.hpp"
#include "pair.hpp"
#include "resistance.hpp"

namespace polylub {

enum class Form : int {
#define POLYLUB_FORM_ENUM(name, kernel, simd, flow) name,
  POLYLUB_FORMS(POLYLUB_FORM_ENUM)
#undef POLYLUB_FORM_ENUM
};
// The forms' names, index = the enum's value.
inline constexpr const char* kFormNames[] = {
#define POLYLUB_FORM_NAME(name, kernel, simd, flow) #name,
    POLYLUB_FORMS(POLYLUB_FORM_NAME)
#undef POLYLUB_FORM_NAME
};
inline constexpr int kForms = static_cast<int>(sizeof(kFormNames) / sizeof(kFormNames[0]));

// The registry's row of form F: its kernel and properties.
template <Form F>
struct FormTraits;
#define POLYLUB_FORM_TRAITS(name, kernel, simd_, flow_)                                            \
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

POLYLUB_INLINE PairOutput pair_lubrication(Form form, const PairInput& in, const PairOptions& opt) noexcept {
  switch (form) {
#define POLYLUB_FORM_CALL(name, kernel, simd, flow) \
  case Form::name: return FormTraits<Form::name>::eval(in, opt);
    POLYLUB_FORMS(POLYLUB_FORM_CALL)
#undef POLYLUB_FORM_CALL
  }
  return FormTraits<Form::simplified>::eval(in, opt);
}

}  // namespace polylub
