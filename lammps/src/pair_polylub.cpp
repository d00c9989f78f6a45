/* polylub: pair_style polylub and polylub/omp for LAMMPS.

   Written from the equations (docs/physics.md) and the documented LAMMPS
   Pair interface; the physics is the header-only core in include/polylub/.

   Conventions (docs/lammps_plugin.md §4):
   - For every pair within range, n points from sphere 1 to sphere 2 and the
     simplified kernel of the core, kernels::simplified(PairInput,
     PairOptions), gives F1 = −F2, T1, T2, S1, S2 exerted by the fluid, from
     lab-frame velocities.  Sphere 1 is the neighbour-list atom at leading and
     log order (where the kernel is symmetric under 1 <-> 2) and the lower
     atom ID at order full (where it is not), so that a pair evaluated from
     both sides or on two processors is the same pair.
   - ξ = 2h/(a_i+a_j) is floored at h_min in every scalar; pairs with
     ξ ≥ h_max do not interact.
   - Ghost velocities under fix deform remap v carry the image shift, so the
     lab-frame ΔU across a periodic boundary is the true one.
   - Virial: W_i = −S_i per atom (LAMMPS's pressure tensor is minus the
     stress), so compute stress/atom reports +S_i and compute pressure reports
     −(1/V) Σ S.
*/

#include "pair_polylub.h"

#include <algorithm>
#include <cmath>
#include <cstring>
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
#include "polylub/single.hpp"
#include "polylub/simd.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace LAMMPS_NS;

namespace {


// Pairs per SIMD pack (POLYLUB_LANES): 8 was the fastest on AVX-512 and
// AVX2 machines (two 256-bit registers per component).
#ifndef POLYLUB_LANES
#define POLYLUB_LANES 8
#endif
constexpr int kLanes = POLYLUB_LANES;

// Runs fn(begin, end, thread) on nthreads contiguous shares of [0, count).
// The shares depend only on (count, nthreads); with one thread no OpenMP
// region is opened.
template <class Fn>
void for_shares(int nthreads, long count, Fn &&fn) {
  if (nthreads <= 1 || count < 2) {
    fn(0L, count, 0);
    return;
  }
#if defined(_OPENMP)
#pragma omp parallel num_threads(nthreads)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    const long begin = count * t / nt, end = count * (t + 1) / nt;
    fn(begin, end, t);
  }
#else
  fn(0L, count, 0);
#endif
}

}  // namespace

/* ----------------------------------------------------------------------
   the neighbour list trimmed to the pairs that can come within range before
   the next rebuild: R < (a_i + a_j)(1 + h_max/2) + skin.  LAMMPS's list
   (perpetual, half) holds all pairs within the type-pair cutoff of the
   largest radii plus the skin, and within pair hybrid one cutoff for all
   type pairs; trimming by the actual radii makes polydisperse systems (one
   type, many sizes) and hybrid runs cost what their pairs cost.  Redone after
   every neighbour-list build (LAMMPS rebuilds before any atom moved more
   than skin/2, box changes included).
------------------------------------------------------------------------- */

void PairPolylub::trim_list()
{
  if (trim_builds_ == neighbor->ncalls && trim_list_ == list && trim_inum_ == list->inum) return;
  trim_builds_ = neighbor->ncalls;
  trim_list_ = list;
  trim_inum_ = list->inum;
  const double *const xb = atom->x[0];
  const double *const radius = atom->radius;
  const int inum = list->inum;
  const int *const ilist = list->ilist;
  const int *const numneigh = list->numneigh;
  int **const firstneigh = list->firstneigh;
  const double cf = polylub::range_factor(h_max_), skin = neighbor->skin;
  tfirst_.resize(inum + 1);
  long total = 0;
  for (int ii = 0; ii < inum; ii++) total += numneigh[ilist[ii]];
  if ((long) tj_.size() < total) tj_.resize(total);
  int *tj = tj_.data();
  long at = 0;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const double xi = xb[3 * i], yi = xb[3 * i + 1], zi = xb[3 * i + 2], ri = radius[i];
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    tfirst_[ii] = at;
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double dx = xb[3 * j] - xi, dy = xb[3 * j + 1] - yi, dz = xb[3 * j + 2] - zi;
      const double rc = cf * (ri + radius[j]) + skin;
      tj[at] = j;  // branch-free compaction
      at += (dx * dx + dy * dy + dz * dz < rc * rc) ? 1 : 0;
    }
  }
  tfirst_[inum] = at;
}

/* ----------------------------------------------------------------------
   one piece of the neighbour list (atoms ilist[ii_begin..ii_end)): the pairs
   within range, in list order, in blocks of kBlock pairs: the atoms of
   spheres 1 and 2 (their velocities are gathered by the kernel step), and
   kIn rows d = x2 − x1, a, b, w1, w2 (the
   weights are 1 if that sphere's stresslet belongs to this processor's
   virial, 0 otherwise and in padded lanes)
------------------------------------------------------------------------- */

void PairPolylub::collect_share(Share &sh, long ii_begin, long ii_end)
{
  // Orientation of a pair: at leading and log order the simplified kernel is
  // symmetric under the exchange 1 <-> 2, so the list atom i is sphere 1.  At
  // order "full" it is not (physics.md §3), so sphere 1 is the lower atom ID:
  // the pair is then the same whichever processor or list side evaluates it.
  if (order_ == 2) collect_share_t<true>(sh, ii_begin, ii_end);
  else collect_share_t<false>(sh, ii_begin, ii_end);
}

template <bool Canonical>
void PairPolylub::collect_share_t(Share &sh, long ii_begin, long ii_end)
{
  const double *const xb = atom->x[0];
  const double *const radius = atom->radius;
  const tagint *const tag = atom->tag;
  const bool have_tags = atom->tag_enable != 0;
  const int nlocal = atom->nlocal;
  const bool newton = force->newton_pair != 0;
  const int *const ilist = list->ilist;
  const long *const tfirst = tfirst_.data();
  const int *const tj = tj_.data();
  const double cf = polylub::range_factor(h_max_);
  const double cf2 = cf * cf;
  const bool lfdem = form_ == static_cast<int>(polylub::Form::lfdem);

  long m = 0;
  long cap = (long) std::min(sh.idx.size() / 2, sh.rec.size() / kIn);  // a multiple of kBlock
  int *idx = sh.idx.data();
  int *sid = sh.sid.data();
  double *rec = sh.rec.data();
  for (long ii = ii_begin; ii < ii_end; ii++) {
    const int i = ilist[ii];
    const double xi = xb[3 * i], yi = xb[3 * i + 1], zi = xb[3 * i + 2], ri = radius[i];
    const int *jlist = tj + tfirst[ii];
    const int jnum = (int) (tfirst[ii + 1] - tfirst[ii]);
    if (m + jnum + kLanes > cap) {  // room for every neighbour of i and a padded pack
      const long want = std::max(2 * cap, m + jnum + kLanes + 4 * kBlock);
      const long ncap = (want + kBlock - 1) / kBlock * kBlock;
      sh.idx.resize(2 * ncap);
      sh.sid.resize(2 * ncap);
      sh.rec.resize(kIn * ncap);  // whole blocks: existing blocks keep their place
      idx = sh.idx.data();
      sid = sh.sid.data();
      rec = sh.rec.data();
      cap = ncap;
    }
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj];
      const double dx = xb[3 * j] - xi, dy = xb[3 * j + 1] - yi, dz = xb[3 * j + 2] - zi;
      const double rj = radius[j], rs = ri + rj;
      const double r2 = dx * dx + dy * dy + dz * dz;
      if (!(r2 < cf2 * rs * rs)) continue;
      if (lfdem) {  // the form's own range rule (lubrication.hpp range_gap; LF_DEM's for ratios >= 2)
        const double c = rs * polylub::range_factor(polylub::range_gap(polylub::Form::lfdem, ri, rj, h_max_));
        if (!(r2 < c * c)) continue;
      }
      if (!polylub::carries_lubrication(r2 <= rs * rs, static_cast<polylub::ContactLubrication>(in_contact_)))
        continue;  // the in-contact rule (pair.hpp)
      // sw = −1 when j is sphere 1, else 0 (branch-free: the orientation is a
      // coin toss for the branch predictor)
      const int sw = Canonical ? -(int) (have_tags ? tag[j] < tag[i] : j < i) : 0;
      const int s1 = i ^ ((i ^ j) & sw), s2 = j ^ ((i ^ j) & sw);
      const double swf = (double) (sw & 1), sg = 1.0 - 2.0 * swf;
      const double wj = (newton || j < nlocal) ? 1.0 : 0.0;  // i is always owned
      idx[2 * m] = i;
      idx[2 * m + 1] = j ^ sw;  // ~j (negative) marks a swapped pair
      const long blk = m / kBlock, q = m % kBlock;
      int *si = sid + blk * 2 * kBlock + q;
      si[0] = s1;
      si[kBlock] = s2;
      double *r = rec + blk * (long) (kIn * kBlock) + q;
      r[0] = sg * dx; r[kBlock] = sg * dy; r[2 * kBlock] = sg * dz;
      r[3 * kBlock] = sw ? rj : ri; r[4 * kBlock] = sw ? ri : rj;
      r[5 * kBlock] = 1.0 - swf * (1.0 - wj); r[6 * kBlock] = wj + swf * (1.0 - wj);
      m++;
    }
  }
  // pad the last pack with copies of the last pair, with zero weights
  for (long k = m; m > 0 && k % kLanes != 0; k++) {
    const long sb = (m - 1) / kBlock, sq = (m - 1) % kBlock, db = k / kBlock, dq = k % kBlock;
    const double *src = rec + sb * (long) (kIn * kBlock) + sq;
    double *dst = rec + db * (long) (kIn * kBlock) + dq;
    for (int c = 0; c < kIn; c++) dst[c * kBlock] = src[c * kBlock];
    dst[5 * kBlock] = dst[6 * kBlock] = 0.0;
    sid[db * 2 * kBlock + dq] = sid[sb * 2 * kBlock + sq];
    sid[db * 2 * kBlock + kBlock + dq] = sid[sb * 2 * kBlock + kBlock + sq];
  }
  sh.m = m;
}

/* ----------------------------------------------------------------------
   the core kernel on one piece, pack by pack (the last pack padded, so that
   every pair runs through the same instructions): F1, T1, T2 (and S1, S2
   when the per-atom virial is wanted) into blocks of kBlock pairs, kOut rows
   each; the piece's share of the global virial, −Σ (w1 S1 + w2 S2), summed
   lane-wise over the packs in order and then over the lanes in order
------------------------------------------------------------------------- */

// The core's options for this style's settings (pair terms only: the one-body
// part is `drag`'s job).
polylub::PairOptions PairPolylub::pair_options(bool strain_correction, bool stresslet) const
{
  polylub::PairOptions opt;
  opt.order = static_cast<polylub::Order>(order_);
  opt.strain_correction = strain_correction;
  opt.h_min = h_min_;
  opt.regularization = static_cast<polylub::Regularization>(regularization_);
  opt.in_contact = static_cast<polylub::ContactLubrication>(in_contact_);
  opt.pair_only = true;
  opt.stresslet = stresslet;
  return opt;
}

template <int W, bool Stresslet, bool Strain, bool StoreS>
void PairPolylub::evaluate_share_simd(Share &sh, const Flow &flow)
{
  using P = polylub::simd::Pack<W>;
  static_assert(kBlock % W == 0, "block size must be a multiple of the lanes");
  const polylub::PairOptions opt = pair_options(Strain, Stresslet);

  auto load = [](const double *p) {
    P r;
    for (int l = 0; l < W; l++) r.v[l] = p[l];
    return r;
  };
  auto store = [](double *p, const P &r) {
    for (int l = 0; l < W; l++) p[l] = r.v[l];
  };
  // component c of a per-atom vector for the atoms s[0..W) (a SIMD gather)
  auto gather = [](const double *base, const int *sidx, int c) {
    P r;
    for (int l = 0; l < W; l++) r.v[l] = base[3 * sidx[l] + c];
    return r;
  };
  const double *const vb = atom->v[0];
  const double *const obv = atom->omega[0];

  P vir[6];
  for (int c = 0; c < 6; c++) vir[c] = P(0.0);
  const long m = sh.m;
  for (long b0 = 0, blk = 0; b0 < m; b0 += kBlock, blk++) {
    const int nb = (int) std::min<long>(kBlock, m - b0);
    const int nbp = (nb + W - 1) / W * W;  // the collect step padded the last pack
    const double *const g = sh.rec.data() + blk * (long) (kIn * kBlock);
    const int *const sg = sh.sid.data() + blk * 2 * kBlock;
    double *const ob = sh.out.data() + blk * (long) (kOut * kBlock);
    for (int q = 0; q < nbp; q += W) {
      const double *gq = g + q;
      const int *s1 = sg + q, *s2 = sg + kBlock + q;
      polylub::PairInputT<P> in;
      in.x1 = {P(0.0), P(0.0), P(0.0)};
      in.x2 = {load(gq), load(gq + kBlock), load(gq + 2 * kBlock)};
      in.a = load(gq + 3 * kBlock);
      in.b = load(gq + 4 * kBlock);
      in.U1 = {gather(vb, s1, 0), gather(vb, s1, 1), gather(vb, s1, 2)};
      in.U2 = {gather(vb, s2, 0), gather(vb, s2, 1), gather(vb, s2, 2)};
      in.w1 = {gather(obv, s1, 0), gather(obv, s1, 1), gather(obv, s1, 2)};
      in.w2 = {gather(obv, s2, 0), gather(obv, s2, 1), gather(obv, s2, 2)};
      if constexpr (Strain)
        in.E = {P(flow.E[0]), P(flow.E[1]), P(flow.E[2]), P(flow.E[3]), P(flow.E[4]), P(flow.E[5])};
      in.Omega = {P(0.0), P(0.0), P(0.0)};
      in.mu = P(mu_);
      const polylub::PairOutputT<P> r = polylub::kernels::simplified(in, opt);
      double *o = ob + q;
      store(o + 0 * kBlock, r.F1.x); store(o + 1 * kBlock, r.F1.y); store(o + 2 * kBlock, r.F1.z);
      store(o + 3 * kBlock, r.T1.x); store(o + 4 * kBlock, r.T1.y); store(o + 5 * kBlock, r.T1.z);
      store(o + 6 * kBlock, r.T2.x); store(o + 7 * kBlock, r.T2.y); store(o + 8 * kBlock, r.T2.z);
      if constexpr (Stresslet) {
        const P w1 = load(gq + 5 * kBlock), w2 = load(gq + 6 * kBlock);
        vir[0] = vir[0] - (w1 * r.S1.xx + w2 * r.S2.xx);
        vir[1] = vir[1] - (w1 * r.S1.yy + w2 * r.S2.yy);
        vir[2] = vir[2] - (w1 * r.S1.zz + w2 * r.S2.zz);
        vir[3] = vir[3] - (w1 * r.S1.xy + w2 * r.S2.xy);
        vir[4] = vir[4] - (w1 * r.S1.xz + w2 * r.S2.xz);
        vir[5] = vir[5] - (w1 * r.S1.yz + w2 * r.S2.yz);
      }
      if constexpr (StoreS) {
        store(o + 9 * kBlock, r.S1.xx); store(o + 10 * kBlock, r.S1.yy); store(o + 11 * kBlock, r.S1.zz);
        store(o + 12 * kBlock, r.S1.xy); store(o + 13 * kBlock, r.S1.xz); store(o + 14 * kBlock, r.S1.yz);
        store(o + 15 * kBlock, r.S2.xx); store(o + 16 * kBlock, r.S2.yy); store(o + 17 * kBlock, r.S2.zz);
        store(o + 18 * kBlock, r.S2.xy); store(o + 19 * kBlock, r.S2.xz); store(o + 20 * kBlock, r.S2.yz);
      }
    }
  }
  for (int c = 0; c < 6; c++) {
    double t = 0.0;
    for (int l = 0; l < W; l++) t += vir[c].v[l];
    sh.vir[c] = t;
  }
}

// Order "full" (tabulated O(1) constants, double only) and every form but the
// simplified one (forms.hpp, through pair_lubrication): one pair at a time.
template <bool Stresslet>
void PairPolylub::evaluate_share_scalar(Share &sh, const Flow &flow)
{
  const polylub::PairOptions opt = pair_options(strain_correction_, Stresslet);
  for (int c = 0; c < 6; c++) sh.vir[c] = 0.0;
  for (long k = 0; k < sh.m; k++) {
    const long blk = k / kBlock, q = k % kBlock;
    const double *gk = sh.rec.data() + blk * (long) (kIn * kBlock) + q;
    double g[kIn];
    for (int c = 0; c < kIn; c++) g[c] = gk[c * kBlock];
    const int s1 = sh.sid[blk * 2 * kBlock + q], s2 = sh.sid[blk * 2 * kBlock + kBlock + q];
    const double *v1 = atom->v[s1], *v2 = atom->v[s2], *o1 = atom->omega[s1], *o2 = atom->omega[s2];
    polylub::PairInput in;
    in.x1 = {0.0, 0.0, 0.0};
    in.x2 = {g[0], g[1], g[2]};
    in.a = g[3];
    in.b = g[4];
    in.U1 = {v1[0], v1[1], v1[2]};
    in.U2 = {v2[0], v2[1], v2[2]};
    in.w1 = {o1[0], o1[1], o1[2]};
    in.w2 = {o2[0], o2[1], o2[2]};
    in.E = {flow.E[0], flow.E[1], flow.E[2], flow.E[3], flow.E[4], flow.E[5]};
    in.Omega = {flow.Om[0], flow.Om[1], flow.Om[2]};
    in.mu = mu_;
    const polylub::PairOutput r = polylub::pair_lubrication(static_cast<polylub::Form>(form_), in, opt);
    const double vals[kOut] = {r.F1.x,  r.F1.y,  r.F1.z,  r.T1.x,  r.T1.y,  r.T1.z,  r.T2.x,
                               r.T2.y,  r.T2.z,  r.S1.xx, r.S1.yy, r.S1.zz, r.S1.xy, r.S1.xz,
                               r.S1.yz, r.S2.xx, r.S2.yy, r.S2.zz, r.S2.xy, r.S2.xz, r.S2.yz};
    double *o = sh.out.data() + (k / kBlock) * (long) (kOut * kBlock) + k % kBlock;
    for (int c = 0; c < (Stresslet ? kOut : 9); c++) o[c * kBlock] = vals[c];
    if (Stresslet)
      for (int c = 0; c < 6; c++) sh.vir[c] -= g[5] * vals[9 + c] + g[6] * vals[15 + c];
  }
}

void PairPolylub::evaluate_share(Share &sh, bool stresslet, const Flow &flow)
{
  const long nblocks = (sh.m + kBlock - 1) / kBlock;
  if ((long) sh.out.size() < nblocks * kOut * kBlock) sh.out.resize(nblocks * kOut * kBlock);
  for (int c = 0; c < 6; c++) sh.vir[c] = 0.0;
  if (sh.m == 0) return;
  constexpr int W = kLanes;
  const bool sc = strain_correction_;
  const bool va = stresslet && vflag_atom;
  if (order_ == 2 || form_ != static_cast<int>(polylub::Form::simplified)) {  // any form, pair by pair
    if (stresslet) evaluate_share_scalar<true>(sh, flow);
    else evaluate_share_scalar<false>(sh, flow);
  } else if (va) {
    if (sc) evaluate_share_simd<W, true, true, true>(sh, flow);
    else evaluate_share_simd<W, true, false, true>(sh, flow);
  } else if (stresslet) {
    if (sc) evaluate_share_simd<W, true, true, false>(sh, flow);
    else evaluate_share_simd<W, true, false, false>(sh, flow);
  } else {
    if (sc) evaluate_share_simd<W, false, true, false>(sh, flow);
    else evaluate_share_simd<W, false, false, false>(sh, flow);
  }
}

/* ----------------------------------------------------------------------
   sum one piece's pair results into f, torque and the per-atom virial, in
   list order; its share of the global virial is added to vir
------------------------------------------------------------------------- */

void PairPolylub::scatter(const Share &sh, bool stresslet, double *vir)
{
  double *const fb = atom->f[0];
  double *const tb = atom->torque[0];
  const int nlocal = atom->nlocal;
  const bool newton = force->newton_pair != 0;
  const bool va = stresslet && vflag_atom;
  const int *const idx = sh.idx.data();
  // atom i (the list atom, always owned) is summed in registers over its
  // consecutive pairs; atom j directly (if owned, or always with newton on)
  int cur = -1;
  double fi[3] = {0.0, 0.0, 0.0}, ti[3] = {0.0, 0.0, 0.0};
  auto flush = [&]() {
    if (cur < 0) return;
    double *f = fb + 3 * cur, *t = tb + 3 * cur;
    f[0] += fi[0]; f[1] += fi[1]; f[2] += fi[2];
    t[0] += ti[0]; t[1] += ti[1]; t[2] += ti[2];
  };
  for (long k = 0; k < sh.m; k++) {
    const int i = idx[2 * k], jc = idx[2 * k + 1];
    const bool swap = jc < 0;
    const int j = swap ? -1 - jc : jc;
    const double *o = sh.out.data() + (k / kBlock) * (long) (kOut * kBlock) + k % kBlock;
    if (i != cur) {
      flush();
      cur = i;
      fi[0] = fi[1] = fi[2] = ti[0] = ti[1] = ti[2] = 0.0;
    }
    // F on i is F1 (i is sphere 1) or F2 = −F1 (swapped)
    const double sg = swap ? -1.0 : 1.0;
    const double F[3] = {sg * o[0], sg * o[kBlock], sg * o[2 * kBlock]};
    const double *Ti = o + (swap ? 6 : 3) * kBlock, *Tj = o + (swap ? 3 : 6) * kBlock;
    fi[0] += F[0]; fi[1] += F[1]; fi[2] += F[2];
    ti[0] += Ti[0]; ti[1] += Ti[kBlock]; ti[2] += Ti[2 * kBlock];
    const bool ownj = newton || j < nlocal;
    if (ownj) {
      double *f2 = fb + 3 * j, *t2 = tb + 3 * j;
      f2[0] -= F[0]; f2[1] -= F[1]; f2[2] -= F[2];
      t2[0] += Tj[0]; t2[1] += Tj[kBlock]; t2[2] += Tj[2 * kBlock];
    }
    if (va) {
      const double *Si = o + (swap ? 15 : 9) * kBlock, *Sj = o + (swap ? 9 : 15) * kBlock;
      for (int c = 0; c < 6; c++) vatom[i][c] -= Si[c * kBlock];
      if (ownj)
        for (int c = 0; c < 6; c++) vatom[j][c] -= Sj[c * kBlock];
    }
  }
  flush();
  if (stresslet)
    for (int c = 0; c < 6; c++) vir[c] += sh.vir[c];
}

/* ----------------------------------------------------------------------
   one-body Stokes drag and Einstein stresslet, relative to the imposed flow
     F = −6πμa (v − v∞(x)),  T = −8πμa³ (ω − Ω),  S = (20/3)πμa³ E
------------------------------------------------------------------------- */

void PairPolylub::one_body(int nthreads, bool stresslet, const Flow &fl)
{
  const double *const *const x = atom->x;
  const double *const *const v = atom->v;
  const double *const *const om = atom->omega;
  const double *const radius = atom->radius;
  double **const f = atom->f;
  double **const torque = atom->torque;
  const int nlocal = atom->nlocal;
  // single.hpp (S1), (S2) per unit radius power: 6πμ, 8πμ, (20/3)πμ
  const double ct = polylub::single::translational_drag(mu_, 1.0), cr = polylub::single::rotational_drag(mu_, 1.0),
               cs = polylub::single::einstein_stresslet(mu_, 1.0);
  const bool va = stresslet && vflag_atom;
  for_shares(nthreads, nlocal, [&](long begin, long end, int) {
    for (long i = begin; i < end; i++) {
      const double a = radius[i], a3 = a * a * a;
      const double d[3] = {x[i][0] - fl.lo[0], x[i][1] - fl.lo[1], x[i][2] - fl.lo[2]};
      for (int r = 0; r < 3; r++) {
        const double vinf = fl.L[r][0] * d[0] + fl.L[r][1] * d[1] + fl.L[r][2] * d[2] + fl.vlo[r];
        f[i][r] -= ct * a * (v[i][r] - vinf);
        torque[i][r] -= cr * a3 * (om[i][r] - fl.Om[r]);
      }
      if (va)
        for (int c = 0; c < 6; c++) vatom[i][c] -= cs * a3 * fl.E[c];
    }
  });
  if (stresslet && vflag_global) {
    double sum_a3 = 0.0;
    for (int i = 0; i < nlocal; i++) sum_a3 += radius[i] * radius[i] * radius[i];
    for (int c = 0; c < 6; c++) virial[c] -= cs * sum_a3 * fl.E[c];
  }
}

/* ---------------------------------------------------------------------- */

void PairPolylub::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  const int nthreads = std::max(1, threads());
  const bool stresslet = vflag_either != 0;
  const Flow flow = imposed_flow();
  if ((int) shares_.size() < nthreads) shares_.resize(nthreads);
  for (auto &v : shares_)
    if (v.empty()) v.resize(1);
  const long inum = list->inum;
  trim_list();
  double vir[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};

  // The list is cut into pieces of kChunk atoms.  Each piece is collected and
  // evaluated and then summed into f, torque and the virial, in piece order.
  // With threads, each thread works on runs of consecutive pieces (its own
  // work space per piece) in parallel with the others, and sums them in an
  // ordered section.  The pairs are thus summed in neighbour-list order and
  // the virial piece by piece, whatever the number of threads: polylub/omp
  // gives the serial result bit for bit.
  constexpr long kChunk = 64;  // atoms per piece: its pairs stay in cache
  const long npieces = (inum + kChunk - 1) / kChunk;
  bool threaded = false;
#if defined(_OPENMP)
  threaded = nthreads > 1 && npieces >= 2;
#endif
  if (!threaded) {
    Share &sh = shares_[0][0];
    for (long c = 0; c < npieces; c++) {
      collect_share(sh, c * kChunk, std::min(inum, (c + 1) * kChunk));
      evaluate_share(sh, stresslet, flow);
      scatter(sh, stresslet, vir);
    }
  } else {
#if defined(_OPENMP)
    // runs of a few pieces per hand-over: few synchronisations per step
    const long run = std::max(1L, std::min(16L, npieces / (4L * nthreads)));
    const long nruns = (npieces + run - 1) / run;
    for (int t = 0; t < nthreads; t++)
      if ((long) shares_[t].size() < run) shares_[t].resize(run);
#pragma omp parallel num_threads(nthreads)
    {
      std::vector<Share> &mine = shares_[omp_get_thread_num()];
#pragma omp for ordered schedule(static, 1)
      for (long u = 0; u < nruns; u++) {
        const long c0 = u * run, c1 = std::min(npieces, c0 + run);
        for (long c = c0; c < c1; c++) {
          collect_share(mine[c - c0], c * kChunk, std::min(inum, (c + 1) * kChunk));
          evaluate_share(mine[c - c0], stresslet, flow);
        }
#pragma omp ordered
        for (long c = c0; c < c1; c++) scatter(mine[c - c0], stresslet, vir);
      }
    }
#endif
  }
  if (stresslet && vflag_global)
    for (int c = 0; c < 6; c++) virial[c] += vir[c];
  if (drag_) one_body(nthreads, stresslet, flow);
}


/* ---------------------------------------------------------------------- */

PairPolylubOMP::PairPolylubOMP(LAMMPS *lmp) : PairPolylub(lmp) {}

int PairPolylubOMP::threads() const
{
#if defined(_OPENMP)
  return std::max(1, comm->nthreads);
#else
  return 1;
#endif
}
