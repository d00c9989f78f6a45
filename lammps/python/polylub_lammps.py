"""Helpers for driving LAMMPS with the polylub plugin from Python.

Used by tests/test_lammps_plugin*.py, benchmarks/bench_lammps.py and the
examples.  Nothing here is physics: it finds the PyPI ``lammps`` wheel and the
plugin, builds the plugin if it is missing, writes data files and runs small
systems.

The wheel's ``liblammps.so`` needs ``libmpi.so.12`` from the ``mpich`` wheel,
which lives in ``<venv>/lib``; :func:`import_lammps` dlopen()s it with
RTLD_GLOBAL first, and :func:`subprocess_env` puts that directory on
``LD_LIBRARY_PATH`` for ``lmp`` and ``mpiexec`` child processes.
"""

from __future__ import annotations

import ctypes
import os
import shutil
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
LAMMPS_DIR = os.path.dirname(HERE)                 # <repo>/lammps
REPO = os.path.dirname(LAMMPS_DIR)
BUILD_DIR = os.path.join(LAMMPS_DIR, "build")
PLUGIN = os.path.join(BUILD_DIR, "polylubplugin.so")
BENCH_DIRS = (os.path.join(LAMMPS_DIR, "bench"),
              os.path.normpath(os.path.join(REPO, "..", "shared", "bench", "lammps")))

_lammps = None
_reason = None


def venv_prefix() -> str:
    return sys.prefix


def mpi_lib_dir() -> str | None:
    """Directory holding the mpich wheel's libmpi.so.12 (``<venv>/lib``)."""
    cands = [os.path.join(sys.prefix, "lib"), os.path.join(REPO, ".venv", "lib")]
    cands += [p for p in os.environ.get("LD_LIBRARY_PATH", "").split(":") if p]
    for d in cands:
        if os.path.exists(os.path.join(d, "libmpi.so.12")):
            return d
    return None


def import_lammps():
    """The ``lammps`` module, or None (see :func:`why_unavailable`)."""
    global _lammps, _reason
    if _lammps is not None or _reason is not None:
        return _lammps
    try:
        import lammps  # noqa: F401
    except Exception as exc:  # pragma: no cover - depends on the environment
        _reason = f"python module 'lammps' does not import: {exc!r}"
        return None
    d = mpi_lib_dir()
    if d is not None:
        try:
            ctypes.CDLL(os.path.join(d, "libmpi.so.12"), mode=ctypes.RTLD_GLOBAL)
        except OSError:
            pass
    try:
        lmp = lammps.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
        lmp.close()
    except Exception as exc:  # pragma: no cover
        _reason = (f"liblammps could not be loaded ({exc!r}); set LD_LIBRARY_PATH=<venv>/lib "
                   "so that libmpi.so.12 of the mpich wheel is found")
        return None
    _lammps = lammps
    return _lammps


def why_unavailable() -> str:
    import_lammps()
    return _reason or ""


def lmp_executable() -> str:
    lammps = import_lammps()
    if lammps is None:
        raise RuntimeError(why_unavailable())
    exe = os.path.join(os.path.dirname(lammps.__file__), "lmp")
    if not os.path.exists(exe):
        raise RuntimeError(f"the lammps wheel has no lmp executable at {exe}")
    return exe


def mpiexec() -> str:
    for d in (os.path.join(sys.prefix, "bin"), os.path.join(REPO, ".venv", "bin")):
        f = os.path.join(d, "mpiexec")
        if os.path.exists(f):
            return f
    f = shutil.which("mpiexec")
    if f is None:
        raise RuntimeError("no mpiexec (pip install mpich)")
    return f


def subprocess_env(omp_threads: int = 1, plugin_path: bool = False) -> dict:
    env = dict(os.environ)
    d = mpi_lib_dir()
    if d is not None:
        old = env.get("LD_LIBRARY_PATH", "")
        env["LD_LIBRARY_PATH"] = d + (":" + old if old else "")
    env["OMP_NUM_THREADS"] = str(omp_threads)
    if plugin_path:
        env["LAMMPS_PLUGIN_PATH"] = BUILD_DIR
    else:
        env.pop("LAMMPS_PLUGIN_PATH", None)
    return env


# --------------------------------------------------------------------------
# the plugin
# --------------------------------------------------------------------------

def _sources():
    out = [os.path.join(LAMMPS_DIR, "CMakeLists.txt")]
    for root in (os.path.join(LAMMPS_DIR, "src"), os.path.join(REPO, "include", "polylub")):
        for dp, _, fs in os.walk(root):
            out += [os.path.join(dp, f) for f in fs if f.endswith((".h", ".hpp", ".cpp"))]
    return out


def plugin_is_stale() -> bool:
    if not os.path.exists(PLUGIN):
        return True
    t = os.path.getmtime(PLUGIN)
    return any(os.path.getmtime(f) > t for f in _sources())


def build_plugin(quiet: bool = True, build_dir: str = BUILD_DIR, defines: dict | None = None) -> str:
    """Configure and build polylubplugin.so in `build_dir` (lammps/build: what
    ``make lammps`` does) with CMake, with the cache entries `defines`
    (for example POLYLUB_EXTRA_FORMS_HEADER); returns its path."""
    cmake = os.path.join(sys.prefix, "bin", "cmake")
    if not os.path.exists(cmake):
        cmake = shutil.which("cmake") or "cmake"
    gen = []
    ninja = os.path.join(sys.prefix, "bin", "ninja")
    if os.path.exists(ninja) and not os.path.exists(os.path.join(build_dir, "CMakeCache.txt")):
        gen = ["-G", "Ninja", f"-DCMAKE_MAKE_PROGRAM={ninja}"]
    kw = dict(check=True, capture_output=quiet, text=True)
    extra = [f"-D{k}={v}" for k, v in (defines or {}).items()]
    try:
        subprocess.run([cmake, "-S", LAMMPS_DIR, "-B", build_dir, *gen,
                        f"-DPython3_EXECUTABLE={sys.executable}", *extra], **kw)
        subprocess.run([cmake, "--build", build_dir], **kw)
    except subprocess.CalledProcessError as exc:
        raise RuntimeError(f"building the polylub LAMMPS plugin failed:\n{exc.stdout}\n{exc.stderr}") from exc
    return os.path.join(build_dir, "polylubplugin.so")


def ensure_plugin() -> str:
    if plugin_is_stale():
        build_plugin()
    return PLUGIN


def new_lammps(extra=()):
    """A LAMMPS instance (silent) with the plugin loaded: lammps/build's, or the
    one that the environment variable POLYLUB_LAMMPS_PLUGIN names (a test build;
    one plugin per process)."""
    lammps = import_lammps()
    if lammps is None:
        raise RuntimeError(why_unavailable())
    lmp = lammps.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite", *extra])
    lmp.command(f"plugin load {os.environ.get('POLYLUB_LAMMPS_PLUGIN') or ensure_plugin()}")
    return lmp


# --------------------------------------------------------------------------
# data files
# --------------------------------------------------------------------------

def bench_file(name: str) -> str:
    """A benchmark input (data.noov_N500, data.noov_N4000, in.shear_poly),
    from lammps/bench/ or ../shared/bench/lammps/."""
    for d in BENCH_DIRS:
        f = os.path.join(d, name)
        if os.path.exists(f):
            return f
    raise FileNotFoundError(
        f"benchmark input {name} not found in " + " or ".join(BENCH_DIRS) +
        " (the shared benchmark inputs are expected in ../shared/bench/lammps relative to the repository)")


def write_data(path, x, radii, box, types=None, density=1.0, title="polylub data file"):
    """Write a LAMMPS data file for ``atom_style sphere``.

    ``x`` (N, 3) positions, ``radii`` (N,), ``box`` either (Lx, Ly, Lz) for
    [0, L) or ((xlo, xhi), (ylo, yhi), (zlo, zhi)).  Atoms line:
    ``id type diameter density x y z`` (LAMMPS's sphere format)."""
    x = np.asarray(x, float)
    radii = np.asarray(radii, float)
    n = len(radii)
    if x.shape != (n, 3):
        raise ValueError(f"x: shape {x.shape}, expected ({n}, 3)")
    if np.any(radii <= 0):
        raise ValueError("radii: must be > 0")
    box = np.asarray(box, float)
    bounds = [(0.0, float(L)) for L in box] if box.ndim == 1 else [tuple(map(float, b)) for b in box]
    types = np.ones(n, int) if types is None else np.asarray(types, int)
    ntypes = int(types.max())
    with open(path, "w") as fh:
        fh.write(f"{title}\n\n{n} atoms\n{ntypes} atom types\n\n")
        for (lo, hi), ax in zip(bounds, "xyz"):
            fh.write(f"{lo!r} {hi!r} {ax}lo {ax}hi\n")
        fh.write("0.0 0.0 0.0 xy xz yz\n\nAtoms # sphere\n\n")
        for i in range(n):
            fh.write(f"{i + 1} {int(types[i])} {float(2.0 * radii[i])!r} {float(density)!r} "
                     f"{float(x[i, 0])!r} {float(x[i, 1])!r} {float(x[i, 2])!r}\n")
    return path


def lognormal_packing(n, sigma, phi, seed, aspect=(1.0, 1.0, 1.0)):
    """Positions, radii and box of a random non-overlapping lognormal
    polydisperse packing (polylub._core)."""
    from polylub import _core
    radii = np.asarray(_core.lognormal_radii(int(n), float(sigma), int(seed)))
    x, r, box, _ = _core.random_packing(list(radii), float(phi), list(aspect), int(seed))
    return np.asarray(x), np.asarray(r), np.asarray(box)


# --------------------------------------------------------------------------
# reading results
# --------------------------------------------------------------------------

def set_state(lmp, x=None, v=None, omega=None):
    """Overwrite positions / velocities / angular velocities of the local atoms
    from arrays indexed by atom ID − 1."""
    nlocal = lmp.extract_global("nlocal")
    ids = np.array(lmp.numpy.extract_atom("id")[:nlocal]) - 1
    for name, arr in (("x", x), ("v", v), ("omega", omega)):
        if arr is not None:
            view = lmp.numpy.extract_atom(name)
            view[:nlocal] = np.asarray(arr, float)[ids]


def gather(lmp, name, width=3):
    """A per-atom array of the local atoms ordered by atom ID (serial runs)."""
    nlocal = lmp.extract_global("nlocal")
    ids = np.array(lmp.numpy.extract_atom("id")[:nlocal])
    order = np.argsort(ids)
    arr = np.array(lmp.numpy.extract_atom(name)[:nlocal])
    return arr[order]


def read_dump(path):
    """A text dump written with ``dump_modify sort id``: dict column -> array."""
    with open(path) as fh:
        lines = fh.read().splitlines()
    k = max(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    cols = lines[k].split()[2:]
    data = np.array([[float(t) for t in l.split()] for l in lines[k + 1:] if l.strip()])
    return {c: data[:, j] for j, c in enumerate(cols)}


# --------------------------------------------------------------------------
# two bodies under any pair style (for side-by-side runs)
# --------------------------------------------------------------------------

def two_body(a, b, x1, x2, U1, U2, w1, w2, pair_cmds, shear_rate=None, box=10.0, newton="off",
             threads=None, steps=None):
    """Run two spheres (atom 1: radius a at x1, type 1; atom 2: radius b at x2,
    type 2) under the given pair_style/pair_coeff commands and return the
    forces and torques of one evaluation (``run 0`` without shear; one step
    without an integrator under ``fix deform xy erate shear_rate remap v``,
    because LAMMPS applies no flow in the setup of ``run 0``).  ``box`` is the
    half-width of the cube [-box, box]^3.  Returns dict F1 F2 T1 T2 and the
    positions LAMMPS used (x1, x2)."""
    extra = [] if threads is None else ["-pk", "omp", str(threads)]
    lmp = new_lammps(extra)
    try:
        f = lambda v: repr(float(v))  # noqa: E731
        shape = "prism" if shear_rate is not None else "block"
        tilt = " 0 0 0" if shear_rate is not None else ""
        cmds = ["units lj", "atom_style sphere", "atom_modify map array", f"newton {newton}",
                "comm_modify vel yes", "boundary p p p",
                f"region box {shape} {-box} {box} {-box} {box} {-box} {box}{tilt} units box",
                "create_box 2 box",
                f"create_atoms 1 single {f(x1[0])} {f(x1[1])} {f(x1[2])} units box",
                f"create_atoms 2 single {f(x2[0])} {f(x2[1])} {f(x2[2])} units box",
                f"set atom 1 diameter {f(2 * a)}", f"set atom 2 diameter {f(2 * b)}",
                "set type * density 1.0"] + list(pair_cmds) + ["neighbor 0.3 bin"]
        if shear_rate is not None:
            cmds += [f"fix d all deform 1 xy erate {f(shear_rate)} remap v", "timestep 1e-12"]
        for c in cmds:
            lmp.command(c)
        set_state(lmp, v=np.array([U1, U2], float), omega=np.array([w1, w2], float))
        if steps is None:
            steps = 0 if shear_rate is None else 1
        lmp.command(f"run {steps} post no")
        F = gather(lmp, "f"); T = gather(lmp, "torque"); X = gather(lmp, "x")
        return dict(F1=F[0], F2=F[1], T1=T[0], T2=T[1], x1=X[0], x2=X[1])
    finally:
        lmp.close()


def lubricate_poly_cmds(a, b, R, mu=1.0, flaglog=1, inner=1.0 + 1e-9, mixed=False):
    """pair_style lubricate/poly for a two-type (a, b) system with the inner
    cutoff at inner*(a_i+a_j) and the outer at max(R, inner) + (a+b)/2; with
    ``mixed`` only the 1-1 and 2-2 cutoffs are given (LAMMPS mixes 1-2
    geometrically, as its documentation example does)."""
    f = lambda v: repr(float(v))  # noqa: E731
    cut = max(R, inner * (a + b)) + 0.5 * (a + b)
    cmds = [f"pair_style lubricate/poly {f(mu)} {int(flaglog)} 0 {f(inner * (a + b))} {f(cut)}"]
    cmds += [f"pair_coeff 1 1 {f(2 * a * inner)} {f(max(cut, 3 * a))}",
             f"pair_coeff 2 2 {f(2 * b * inner)} {f(max(cut, 3 * b))}"]
    if not mixed:
        cmds.append(f"pair_coeff 1 2 {f(inner * (a + b))} {f(cut)}")
    return cmds


def polylub_cmds(mu=1.0, h_min=1e-3, h_max=1.0, order="log", drag="no"):
    return [f"pair_style polylub {mu!r} {h_min!r} {h_max!r} order {order} drag {drag}", "pair_coeff * *"]
