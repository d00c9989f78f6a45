// polylub: the registry of the lubrication forms.
//
// A form is one kernel header in kernels/ and one row here:
//   X(name, kernel, simd, flow, full, scalars)
//     name    its enum value and its name (the engine's option, the pair API,
//             Python's FORMS and the TOML choices take it from here);
//     kernel  the function kernels::<kernel>(PairInputT<T>, PairOptions);
//     simd    whether the kernel runs on SIMD packs at the closed-form orders
//             (leading, log; order "full" reads a table and runs pair by pair);
//     flow    whether it reads the ambient E and Ω beyond the strain correction
//             (the batched loop skips those loads otherwise);
//     full    whether it has order "full" (the others: "leading" and "log");
//     scalars whether the form has the structure (P1) of pair_operator.hpp:
//             true: kernels::<kernel>_scalars(a, b, ξ, PairOptions) returns
//             its scalars (a ResistanceT, the fields simplified.hpp's
//             `structured` reads) and the engine assembles it in compact
//             form; matrix: its pair matrix has the structure (the
//             scalars function returns X_A, Y_A, Y_B, Y_C of the velocity
//             blocks) but its source and stresslets are its kernel's (the
//             engine assembles the matrix in compact form and calls the
//             kernel once per pair for the source); false: its kernel
//             header exports kernels::<kernel>_matrix(PairInput, PairOptions),
//             its 12×12 pair matrix (kernels/matrix_blocks.hpp), which the
//             engine assembles in block form (no form is probed).
// Everything else (the Form enum, the names, pair_lubrication, the batched
// dispatch of src/batch.hpp, the engine's assembly) follows.
#pragma once

#include "kernels/ball_melrose.hpp"
#include "kernels/full.hpp"
#include "kernels/lammps_poly.hpp"
#include "kernels/lfdem.hpp"
#include "kernels/simplified.hpp"

// A translation unit may append rows (a test's form) by defining
// POLYLUB_EXTRA_FORMS(X) before including any polylub header.
#ifndef POLYLUB_EXTRA_FORMS
#define POLYLUB_EXTRA_FORMS(X)
#endif

#define POLYLUB_FORMS(X)                                 \
  X(full, full, true, true, true, false)                 \
  X(simplified, simplified, true, false, true, true)     \
  X(ball_melrose, ball_melrose, true, false, true, true) \
  X(lammps_poly, lammps_poly, false, true, false, false) \
  X(lfdem, lfdem, false, true, false, matrix)            \
  POLYLUB_EXTRA_FORMS(X)

// POLYLUB_IF_<flag>(text): the text where a row's flag is true (or, for `scalars`, matrix).
#define POLYLUB_IF_true(...) __VA_ARGS__
#define POLYLUB_IF_false(...)
#define POLYLUB_IF_matrix(...) __VA_ARGS__
// POLYLUB_UNLESS_<scalars>(text): the text where a row has no structure (P1) (scalars false).
#define POLYLUB_UNLESS_true(...)
#define POLYLUB_UNLESS_false(...) __VA_ARGS__
#define POLYLUB_UNLESS_matrix(...)
// The `scalars` column as two flags: the closed form (true) and the structured matrix (true or matrix).
#define POLYLUB_CLOSED_true true
#define POLYLUB_CLOSED_false false
#define POLYLUB_CLOSED_matrix false
#define POLYLUB_MATRIX_true true
#define POLYLUB_MATRIX_false false
#define POLYLUB_MATRIX_matrix true
