// polylub engine: the preconditioner-agnostic Krylov methods of the solver (solver.hpp), on any operator given
// as its product, preconditioner and (deterministic) dot product:
//  * preconditioned conjugate gradients, for a symmetric positive definite A (`Preconditioner::jacobi`, and the
//    reference beside the SGS-CG of solver.hpp);
//  * BiCGSTAB (van der Vorst 1992), for a non-symmetric A (the "lammps_poly" form).
// Both stop at half the tolerance (the caller checks the true residual afterwards) and leave the recurrence
// residual in r.
#pragma once

#include <cmath>
#include <cstddef>
#include <functional>
#include <vector>

#include "engine/parallel.hpp"

namespace polylub::engine {

struct KrylovOps {
  std::function<void(const double*, double*)> multiply;                                // y = A x
  std::function<void(const std::vector<double>&, std::vector<double>&)> precondition;  // z = M⁻¹ r
  std::function<double(const std::vector<double>&, const std::vector<double>&)> dot;   // deterministic u·v
};

// Preconditioned CG on A x = b from x; r, z, p, q: work vectors (r ends as the recurrence residual).
inline void krylov_cg(const std::vector<double>& b, std::vector<double>& x, double bnorm, double tol, int max_iter,
                      int threads, const KrylovOps& op, std::vector<double>& r, std::vector<double>& z,
                      std::vector<double>& p, std::vector<double>& q, int& iterations, bool& indefinite) {
  const std::size_t m = b.size();
  z.resize(m); p.resize(m); q.resize(m); r.resize(m);
  op.multiply(x.data(), q.data());
  for (std::size_t k = 0; k < m; ++k) r[k] = b[k] - q[k];
  double rr = op.dot(r, r);
  if (std::sqrt(rr) <= tol * bnorm) return;
  op.precondition(r, z);
  p = z;
  double rz = op.dot(r, z);
  const double stop = 0.5 * tol * bnorm;  // margin: the true residual is checked afterwards
  while (iterations < max_iter) {
    op.multiply(p.data(), q.data());
    const double pq = op.dot(p, q);
    if (!(pq > 0.0)) {
      indefinite = pq <= 0.0 || !std::isfinite(pq);
      break;
    }
    const double alpha = rz / pq;
    par_for(m / 6, threads, [&](std::size_t i) {
      for (std::size_t k = 6 * i; k < 6 * i + 6; ++k) { x[k] += alpha * p[k]; r[k] -= alpha * q[k]; }
    });
    ++iterations;
    rr = op.dot(r, r);
    if (std::sqrt(rr) <= stop) break;
    op.precondition(r, z);
    const double rz_new = op.dot(r, z);
    const double beta = rz_new / rz;
    rz = rz_new;
    par_for(m / 6, threads, [&](std::size_t i) {
      for (std::size_t k = 6 * i; k < 6 * i + 6; ++k) p[k] = z[k] + beta * p[k];
    });
  }
}

// Right-preconditioned BiCGSTAB on A x = b from x; r, p, q: work vectors (r ends as the recurrence residual).
inline void krylov_bicgstab(const std::vector<double>& b, std::vector<double>& x, double bnorm, double tol,
                            int max_iter, const KrylovOps& op, std::vector<double>& r, std::vector<double>& p,
                            std::vector<double>& q, int& iterations) {
  const std::size_t m = b.size();
  std::vector<double> rhat(m), v(m, 0.0), s(m), t(m), phat(m), shat(m);
  p.assign(m, 0.0); q.resize(m); r.resize(m);
  op.multiply(x.data(), q.data());
  for (std::size_t k = 0; k < m; ++k) r[k] = b[k] - q[k];
  rhat = r;
  double rho = 1.0, alpha = 1.0, omega = 1.0;
  const double stop = 0.5 * tol * bnorm;
  if (std::sqrt(op.dot(r, r)) <= stop) return;
  while (iterations < max_iter) {
    const double rho_new = op.dot(rhat, r);
    if (rho_new == 0.0) break;
    const double beta = (rho_new / rho) * (alpha / omega);
    rho = rho_new;
    for (std::size_t k = 0; k < m; ++k) p[k] = r[k] + beta * (p[k] - omega * v[k]);
    op.precondition(p, phat);
    op.multiply(phat.data(), v.data());
    const double rv = op.dot(rhat, v);
    if (rv == 0.0) break;
    alpha = rho / rv;
    for (std::size_t k = 0; k < m; ++k) s[k] = r[k] - alpha * v[k];
    ++iterations;
    if (std::sqrt(op.dot(s, s)) <= stop) {
      for (std::size_t k = 0; k < m; ++k) x[k] += alpha * phat[k];
      break;
    }
    op.precondition(s, shat);
    op.multiply(shat.data(), t.data());
    const double tt = op.dot(t, t);
    omega = tt > 0.0 ? op.dot(t, s) / tt : 0.0;
    for (std::size_t k = 0; k < m; ++k) {
      x[k] += alpha * phat[k] + omega * shat[k];
      r[k] = s[k] - omega * t[k];
    }
    if (std::sqrt(op.dot(r, r)) <= stop || omega == 0.0) break;
  }
}

}  // namespace polylub::engine
