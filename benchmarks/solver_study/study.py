"""Preconditioners for the stiff contact network: iterations of SGS-PCG on
assembled engine systems, by ordering and with two-level coarse corrections.

The systems come from dump_system.cpp (one frictional configuration each).
Everything here is NumPy/SciPy, written for the study: the symmetric block
Gauss-Seidel of the engine (6x6 diagonal blocks, solver.hpp) in several body
orderings, and the symmetric multiplicative two-level preconditioner

    y = (D+L)^-1 r;  y += P Ac^-1 P^T (r - A y);  y += (D+L^T)^-1 (r - A y),
    Ac = P^T A P (exact, dense),

whose coarse space P holds, per aggregate, its rigid motions (translation, or
translation and rotation about the aggregate's centroid).  Aggregates: the
whole box, cubic cells of the box, or the clusters of strongly coupled bodies
(||A_ij|| > theta sqrt(||A_ii|| ||A_jj||), the stiff contact springs).  The
iteration counts (relative residual to 1e-4, the contact set's trial
tolerance, and 1e-5, the engine's tolerance) start from the warm start that
the engine extrapolates and from zero.  docs/benchmarks.md, "Preconditioners
for the stiff contact network".

    g++ -std=c++17 -O2 -march=native -Iinclude -Isrc benchmarks/solver_study/dump_system.cpp -o /tmp/dump_system
    /tmp/dump_system 200 0.52 1 1e8 0.3 1 /tmp/system_1e8.bin
    .venv/bin/python benchmarks/solver_study/study.py /tmp/system_1e8.bin [--spectrum] [--blocks]
"""
from __future__ import annotations

import argparse
import sys

import numpy as np
import scipy.linalg as sl
import scipy.sparse as sp
import scipy.sparse.csgraph as csg
import scipy.sparse.linalg as spl


def load(path):
    with open(path, "rb") as f:
        m = int(np.frombuffer(f.read(8), dtype=np.int64)[0])
        A = np.frombuffer(f.read(8 * m * m)).reshape(m, m).T.copy()  # written by columns
        b, x, guess = (np.frombuffer(f.read(8 * m)).copy() for _ in range(3))
    pos = np.fromfile(path + ".pos")
    n = m // 6
    X = pos[:4 * n].reshape(n, 4)
    return A, b, x, guess, X[:, :3], pos[4 * n:4 * n + 3], pos[4 * n + 3]


def pcg(A, b, M, x0, tol, maxit=5000):
    x = x0.copy()
    r = b - A @ x
    z = M(r)
    p = z.copy()
    rz = r @ z
    bn = np.linalg.norm(b)
    for k in range(maxit):
        if np.linalg.norm(r) < tol * bn:
            return k
        q = A @ p
        al = rz / (p @ q)
        x += al * p
        r -= al * q
        z = M(r)
        rzn = r @ z
        p = z + (rzn / rz) * p
        rz = rzn
    return maxit


class GaussSeidel:
    """(D+L)^-1 and (D+L^T)^-1 with 6x6 diagonal blocks, in the matrix's order; or, with `block` (one id per
    unknown, non-decreasing), with the diagonal blocks of those groups of unknowns (a block smoother)."""

    def __init__(self, A, block=None):
        S = sp.csr_matrix(A)
        r, c = S.nonzero()
        v = np.asarray(S[r, c]).ravel()
        blk = np.arange(S.shape[0]) // 6 if block is None else np.asarray(block)
        keep = blk[r] >= blk[c]
        DL = sp.csc_matrix((v[keep], (r[keep], c[keep])), shape=S.shape)
        dg = blk[r] == blk[c]
        self.D = sp.csr_matrix((v[dg], (r[dg], c[dg])), shape=S.shape)
        self.lo, self.up = spl.splu(DL), spl.splu(DL.T.tocsc())

    def forward(self, v):
        return self.lo.solve(v)

    def backward(self, v):
        return self.up.solve(v)

    def sgs(self, v):
        return self.backward(self.D @ self.forward(v))


def permuted(A, vecs, order):
    idx = (6 * order[:, None] + np.arange(6)).ravel()
    return A[np.ix_(idx, idx)], [v[idx] for v in vecs]


def morton_order(x, L, bits=10):
    q = np.floor(x / L * (1 << bits)).astype(np.int64) % (1 << bits)
    key = np.zeros(len(x), dtype=np.int64)
    for bit in range(bits):
        for d in range(3):
            key |= ((q[:, d] >> bit) & 1) << (3 * bit + d)
    return np.argsort(key, kind="stable")


def coupled(A, n):
    return np.abs(A).reshape(n, 6, n, 6).sum(axis=(1, 3)) > 0


def greedy_colours(neighbours, order):
    """Greedy colouring: each vertex in `order` takes the smallest colour none of its neighbours has yet."""
    col = -np.ones(len(neighbours), dtype=int)
    for i in order:
        used = {col[q] for q in neighbours[i]}
        q = 0
        while q in used:
            q += 1
        col[i] = q
    return col


def ranks(spatial):
    rank = np.empty(len(spatial), dtype=int)
    rank[spatial] = np.arange(len(spatial))
    return rank


def greedy_colour_order(A, n, spatial):
    """The engine's numbering (solver.hpp, number): greedy colours in spatial order, sorted by (colour, rank)."""
    nb = coupled(A, n)
    col = greedy_colours([np.flatnonzero(nb[i]) for i in range(n)], spatial)
    return np.lexsort((ranks(spatial), col)), int(col.max()) + 1


def cell_colour_order(x, L, g, spatial):
    """Cubic cells g^3 in 8 colours by parity, spatial order within a cell."""
    c = np.floor(x / L * g).astype(int) % g
    parity = (c[:, 0] % 2) * 4 + (c[:, 1] % 2) * 2 + c[:, 2] % 2
    return np.lexsort((ranks(spatial), (c[:, 0] * g + c[:, 1]) * g + c[:, 2], parity))


def skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def rigid_basis(groups, rel, m, rotation):
    """Columns: per group its translations (and rotations about its centroid; rel: positions within the group)."""
    cols = []
    for g in groups:
        c = rel[g].mean(axis=0)
        P = np.zeros((m, 6 if rotation else 3))
        for i in g:
            P[6 * i:6 * i + 3, :3] = np.eye(3)
            if rotation:
                P[6 * i:6 * i + 3, 3:] = -skew(rel[i] - c)  # u = Omega x (x_i - c)
                P[6 * i + 3:6 * i + 6, 3:] = np.eye(3)
        cols.append(P)
    return np.hstack(cols)


def cell_groups(x, L, g):
    c = np.floor(x / L * g).astype(int) % g
    cid = (c[:, 0] * g + c[:, 1]) * g + c[:, 2]
    return [np.flatnonzero(cid == k) for k in np.unique(cid)]


def strong_clusters(A, x, L, strain, theta):
    """Connected components (two bodies or more) of the strong couplings, with unwrapped positions."""
    n = len(x)
    B = np.sqrt((A.reshape(n, 6, n, 6) ** 2).sum(axis=(1, 3)))
    d = np.diag(B)
    strong = (B > theta * np.sqrt(np.outer(d, d))) & ~np.eye(n, dtype=bool)
    off = (strain * L[1]) % L[0]
    rel = x.copy()
    seen = np.zeros(n, dtype=bool)
    groups = []
    for s in range(n):
        if seen[s]:
            continue
        comp, stack = [s], [s]
        seen[s] = True
        while stack:
            i = stack.pop()
            for j in np.flatnonzero(strong[i]):
                if seen[j]:
                    continue
                dv = x[j] - x[i]
                k = np.rint(dv[1] / L[1])
                dv[1] -= k * L[1]
                dv[0] -= k * off
                dv[0] -= np.rint(dv[0] / L[0]) * L[0]
                dv[2] -= np.rint(dv[2] / L[2]) * L[2]
                rel[j] = rel[i] + dv
                seen[j] = True
                comp.append(j)
                stack.append(j)
        if len(comp) > 1:
            groups.append(np.array(comp))
    return groups, rel


def capped_aggregates(A, n, cap, theta):
    """Aggregates of at most `cap` bodies, merged greedily along the strongest couplings first
    (||A_ij|| / sqrt(||A_ii|| ||A_jj||) >= theta): the blocks of a block smoother.  One id per body."""
    B = np.sqrt((A.reshape(n, 6, n, 6) ** 2).sum(axis=(1, 3)))
    d = np.diag(B).copy()
    W = B / np.sqrt(np.outer(d, d))
    iu = np.triu_indices(n, 1)
    w = W[iu]
    parent, size = np.arange(n), np.ones(n, dtype=int)

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for k in np.argsort(-w):
        if w[k] < theta:
            break
        i, j = find(iu[0][k]), find(iu[1][k])
        if i != j and size[i] + size[j] <= cap:
            parent[j] = i
            size[i] += size[j]
    return np.array([find(i) for i in range(n)])


def aggregate_colour_order(A, n, roots, spatial):
    """The engine's numbering with aggregates for bodies: aggregates coloured greedily in the spatial order of
    their first body, sorted by (colour, aggregate, rank); returns the order and the aggregate of each body."""
    ids = {r: k for k, r in enumerate(dict.fromkeys(roots[spatial]))}
    g = np.array([ids[r] for r in roots])
    nbr = [set() for _ in ids]
    for i, j in zip(*np.nonzero(coupled(A, n))):
        if g[i] != g[j]:
            nbr[g[i]].add(g[j])
    col = greedy_colours(nbr, range(len(ids)))  # the aggregates are numbered in spatial order already
    return np.lexsort((ranks(spatial), g, col[g])), g


def two_level(A, gs, P):
    cf = sl.cho_factor(P.T @ A @ P)

    def apply(r):
        y = gs.forward(r)
        y = y + P @ sl.cho_solve(cf, P.T @ (r - A @ y))
        return y + gs.backward(r - A @ y)

    return apply


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("system", help="a file written by dump_system.cpp")
    ap.add_argument("--theta", type=float, default=0.1, help="strong-coupling threshold of the clusters")
    ap.add_argument("--spectrum", action="store_true", help="also the spectrum of the SGS-preconditioned matrix")
    ap.add_argument("--blocks", action="store_true",
                    help="also block smoothers: SGS whose diagonal blocks are aggregates of up to 2-16 bodies")
    a = ap.parse_args(argv)
    try:
        A, b, x, guess, pos, L, strain = load(a.system)
    except (OSError, ValueError) as e:
        print(f"study.py: system: cannot read {a.system}: {e}", file=sys.stderr)
        return 2
    A = 0.5 * (A + A.T)
    m = len(b)
    n = m // 6
    print(f"{a.system}: N = {n}; warm start's relative error "
          f"{np.linalg.norm(guess - x) / np.linalg.norm(x):.2e}")
    spatial = morton_order(pos, L)
    eng, ncol = greedy_colour_order(A, n, spatial)
    print("| preconditioner | coarse dimension | warm, 1e-4 | warm, 1e-5 | cold, 1e-5 |")
    print("|---|---|---|---|---|")
    for name, order in [(f"SGS, engine order ({ncol} colours)", eng), ("SGS, Morton order", spatial),
                        ("SGS, reverse Cuthill-McKee", csg.reverse_cuthill_mckee(sp.csr_matrix(coupled(A, n).astype(float)), symmetric_mode=True)),
                        ("SGS, cells 4^3 in 8 colours", cell_colour_order(pos, L, 4, spatial))]:
        Ap, (bp, gp) = permuted(A, [b, guess], np.asarray(order))
        gs = GaussSeidel(Ap)
        z = np.zeros(m)
        print(f"| {name} | 0 | {pcg(Ap, bp, gs.sgs, gp, 1e-4)} | {pcg(Ap, bp, gs.sgs, gp, 1e-5)} | {pcg(Ap, bp, gs.sgs, z, 1e-5)} |")
    Ap, (bp, gp) = permuted(A, [b, guess], eng)
    pp = pos[eng]
    gs = GaussSeidel(Ap)
    clusters, rel = strong_clusters(Ap, pp, L, strain, a.theta)
    sizes = sorted((len(g) for g in clusters), reverse=True)
    cases = [("whole box, translation", [np.arange(n)], pp, False)]
    for g in (2, 3, 4, 5):
        for rot in (False, True):
            cases.append((f"cells {g}^3, {'rigid' if rot else 'translation'}", cell_groups(pp, L, g), pp, rot))
    cases.append((f"strong clusters (theta {a.theta}; {len(clusters)}, largest {sizes[:3]}), rigid", clusters, rel, True))
    z = np.zeros(m)
    for name, groups, where, rot in cases:
        if not groups:
            continue
        P = rigid_basis(groups, where, m, rot)
        M = two_level(Ap, gs, P)
        print(f"| SGS + {name} | {P.shape[1]} | {pcg(Ap, bp, M, gp, 1e-4)} | {pcg(Ap, bp, M, gp, 1e-5)} | {pcg(Ap, bp, M, z, 1e-5)} |")
    if a.blocks:
        for cap in (2, 4, 8, 16):
            roots = capped_aggregates(A, n, cap, a.theta)
            order, g = aggregate_colour_order(A, n, roots, spatial)
            Ap, (bp, gp) = permuted(A, [b, guess], order)
            gsb = GaussSeidel(Ap, np.repeat(g[order], 6))
            sizes = np.bincount(g)
            print(f"| block SGS, aggregates of up to {cap} bodies (theta {a.theta}; {len(sizes)} blocks, "
                  f"{int((sizes > 1).sum())} of two bodies or more) | 0 | {pcg(Ap, bp, gsb.sgs, gp, 1e-4)} | "
                  f"{pcg(Ap, bp, gsb.sgs, gp, 1e-5)} | {pcg(Ap, bp, gsb.sgs, z, 1e-5)} |")
    if a.spectrum:
        body = np.arange(m) // 6
        Lo = np.where(body[:, None] >= body[None, :], Ap, 0.0)  # D + L, 6x6 blocks
        Db = np.where(body[:, None] == body[None, :], Ap, 0.0)
        w = sl.eigh(Ap, Lo @ np.linalg.solve(Db, Lo.T), eigvals_only=True)  # M_SGS = (D+L) D^-1 (D+L)^T
        print(f"spectrum of M_SGS^-1 A: condition {w[-1] / w[0]:.0f}; below 0.01: {(w < 0.01).sum()}, "
              f"below 0.05: {(w < 0.05).sum()}, below 0.1: {(w < 0.1).sum()} of {m}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
