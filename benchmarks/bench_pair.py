"""Pair-kernel benchmark: ns per pair for the batched C++ kernel.

Prints, for 10^6 random pairs (beta in [0.1, 10], xi in [1e-4, 0.5]):
simplified F+T, simplified with stresslets, and the full contraction, each on
1 thread and on all threads, and the speed-up against the independent NumPy
reference (tests/reference) measured in the same run on a subset; then the
public pair_lubrication (checks included) at 2·10⁴ and 10⁶ pairs with fresh
outputs and with out=.

    make bench            # or: .venv/bin/python benchmarks/bench_pair.py [--pairs N]
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

from polylub import _core

ROOT = Path(__file__).resolve().parents[1]
FORM = {"full": 0, "simplified": 1}
ORDER = {"leading": 0, "log": 1, "full": 2}


def random_pairs(M: int, seed: int = 1):
    rng = np.random.default_rng(seed)
    a = np.exp(rng.uniform(np.log(0.3), np.log(3.0), M))
    b = a * np.exp(rng.uniform(np.log(0.1), np.log(10.0), M))
    n = rng.normal(size=(M, 3))
    n /= np.linalg.norm(n, axis=1)[:, None]
    xi = np.exp(rng.uniform(np.log(1e-4), np.log(0.5), M))
    x1 = rng.normal(size=(M, 3))
    x2 = x1 + ((a + b) * (1 + xi / 2))[:, None] * n
    vel = [rng.normal(size=(M, 3)) for _ in range(4)]
    E = rng.normal(size=(M, 3, 3))
    E = 0.5 * (E + E.transpose(0, 2, 1))
    E -= np.trace(E, axis1=1, axis2=2)[:, None, None] * np.eye(3) / 3
    Om = rng.normal(size=(M, 3))
    return dict(x1=x1, x2=x2, a=a, b=b, U1=vel[0], U2=vel[1], w1=vel[2], w2=vel[3],
                E=E.reshape(M, 9).copy(), Omega=Om, mu=np.ones(M))


def time_core(p, form, order, stresslet, threads, repeat=5):
    """Best of `repeat` calls into preallocated outputs (no page faults timed)."""
    M = len(p["a"])
    outs = [np.empty((M, 3)) for _ in range(4)]
    S = [np.empty((M, 3, 3)), np.empty((M, 3, 3))] if stresslet else [None, None]
    args = (FORM[form], ORDER[order], p["x1"], p["x2"], p["a"], p["b"], p["U1"], p["U2"],
            p["w1"], p["w2"], p["E"], p["Omega"], p["mu"], False, 0.0, False, *outs, *S, threads)
    _core.pair_batch_into(*args)
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        _core.pair_batch_into(*args)
        best = min(best, time.perf_counter() - t0)
    return 1e9 * best / len(p["a"])


def time_reference(p, form, order, M=2000):
    sys.path.insert(0, str(ROOT / "tests"))
    from reference import ref_kernels, ref_resistance  # noqa: E402
    names = list(_core.near_field_names)

    def table(name, lam):  # order "full": the reference contracts the core's table values
        return tuple(_core.near_field_terms(np.array([lam]))[0, names.index(name)])

    extra = {"near_field": table} if order == "full" else {}
    t0 = time.perf_counter()
    for i in range(M):
        xi = 2 * (np.linalg.norm(p["x2"][i] - p["x1"][i]) - p["a"][i] - p["b"][i]) / (p["a"][i] + p["b"][i])
        sc = ref_resistance.resistance(p["a"][i], p["b"][i], xi, order, **extra)
        ref_kernels.pair(form, p["x1"][i], p["x2"][i], p["a"][i], p["b"][i], p["U1"][i], p["U2"][i],
                         p["w1"][i], p["w2"][i], p["E"][i].reshape(3, 3), p["Omega"][i], 1.0, sc)
    return 1e9 * (time.perf_counter() - t0) / M


def time_api(M: int, repeat: int = 7):
    """ns per pair of the public polylub.pair_lubrication (simplified F+T+S, all threads, the checks included)
    with fresh outputs and with out= (issue 14): best of `repeat` calls after one warm-up."""
    import polylub
    p = random_pairs(M, seed=2)
    kw = dict(x1=p["x1"], x2=p["x2"], a=p["a"], b=p["b"], U1=p["U1"], U2=p["U2"], w1=p["w1"], w2=p["w2"],
              E=p["E"].reshape(M, 3, 3), Omega=p["Omega"])
    out = polylub.PairResult(*(np.empty((M, 3)) for _ in range(4)), np.empty((M, 3, 3)), np.empty((M, 3, 3)))
    res = {}
    for name, extra in (("fresh", {}), ("out=", {"out": out})):
        polylub.pair_lubrication(**kw, **extra)
        best = np.inf
        for _ in range(repeat):
            t0 = time.perf_counter()
            polylub.pair_lubrication(**kw, **extra)
            best = min(best, time.perf_counter() - t0)
        res[name] = 1e9 * best / M
    return res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--pairs", type=int, default=1_000_000)
    ap.add_argument("--no-reference", action="store_true", help="skip the NumPy reference timing")
    args = ap.parse_args()
    p = random_pairs(args.pairs)
    nall = _core.max_threads()
    print(f"polylub pair-kernel benchmark: {args.pairs} pairs, {platform.processor() or platform.machine()}, "
          f"{os.cpu_count()} CPUs, OpenMP threads available: {nall}")
    cases = [("simplified F+T", "simplified", "log", False), ("simplified F+T+S", "simplified", "log", True),
             ("full F+T+S (log)", "full", "log", True), ("full F+T+S (order full)", "full", "full", True)]
    print(f"{'kernel':26s} {'1 thread ns/pair':>17s} {f'{nall} threads ns/pair':>19s} {'NumPy ref ns/pair':>18s} {'speed-up (1 thr)':>17s}")
    for label, form, order, sl in cases:
        t1 = time_core(p, form, order, sl, 1)
        tn = time_core(p, form, order, sl, nall)
        if args.no_reference:
            print(f"{label:26s} {t1:17.1f} {tn:19.1f}")
            continue
        tr = time_reference(p, form, order)
        print(f"{label:26s} {t1:17.1f} {tn:19.1f} {tr:18.0f} {tr / t1:16.0f}x")
    print(f"\npolylub.pair_lubrication, simplified F+T+S, {nall} threads, ns per pair (fresh outputs / out=):")
    for M in (20_000, args.pairs):
        r = time_api(M)
        print(f"  {M:>9d} pairs: {r['fresh']:7.1f} / {r['out=']:7.1f}")


if __name__ == "__main__":
    main()
