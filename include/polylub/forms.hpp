// polylub: the registry of the lubrication forms.
//
// A form is one kernel header in kernels/ and one row here:
//   X(name, kernel, simd, flow, full)
//     name    its enum value and its name (the engine's option, the pair API,
//             Python's FORMS and the TOML choices take it from here);
//     kernel  the function kernels::<kernel>(PairInputT<T>, PairOptions);
//     simd    whether the kernel runs on SIMD packs at the closed-form orders
//             (leading, log; order "full" reads a table and runs pair by pair);
//     flow    whether it reads the ambient E and Ω beyond the strain correction
//             (the batched loop skips those loads otherwise);
//     full    whether it has order "full" (the others: "leading" and "log").
// Everything else (the Form enum, the names, pair_lubrication, the batched
// dispatch of src/batch.hpp, the engine, which probes any form) follows.
#pragma once

#include "kernels/ball_melrose.hpp"
#include "kernels/full.hpp"
#include "kernels/lammps_poly.hpp"
#include "kernels/simplified.hpp"

// A translation unit may append rows (a test's form) by defining
// POLYLUB_EXTRA_FORMS(X) before including any polylub header.
#ifndef POLYLUB_EXTRA_FORMS
#define POLYLUB_EXTRA_FORMS(X)
#endif

#define POLYLUB_FORMS(X)                           \
  X(full, full, true, true, true)                  \
  X(simplified, simplified, true, false, true)     \
  X(ball_melrose, ball_melrose, true, false, true) \
  X(lammps_poly, lammps_poly, false, true, false)  \
  POLYLUB_EXTRA_FORMS(X)
