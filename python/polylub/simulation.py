"""Inertialess simple-shear simulation of a suspension (the C++ engine, src/engine/).

Units (docs/engine.md §1): lengths in the units of the radii, the solvent
viscosity ``viscosity`` (mu, default 1), times in the units in which
``shear_rate`` is given.  Forces are then in units of mu*a^2/time and the
contact stiffnesses ``kn``, ``kt`` in mu*a/time; the dimensionless stiffness
that matters is kn / (6 pi mu a gamma_dot).  Stresses reported by
``compute_stress``, ``stress_history`` and ``rheology`` are in units of
mu*gamma_dot; under stress control ``stress`` (the target sigma_xy) is in
the engine's units, mu/time.
"""

from __future__ import annotations

import math

import numpy as np

from . import _core
from ._checks import as_float_array
from .params import DEFAULT_OVERLAP, PARAMS, check, check_kw, choices, cross_check, kw_default, row
from .params import default as _P
from .rheology import Rheology, Stress, StressHistory
from .suspension import Suspension

__all__ = ["Simulation", "ConvergenceError", "REGULARIZATIONS", "CONTROLS", "INTEGRATORS"]

ConvergenceError = _core.ConvergenceError

REGULARIZATIONS = choices("regularization")
CONTROLS = choices("control")
INTEGRATORS = choices("integrator")
CHECKPOINT_FORMAT = 3  # bump when the checkpoint contents change
DEFAULT_TOL = kw_default("tol")  # the engine's (src/engine/solver.hpp), converged: docs/validation.md §2.8


def initial_kn(overlap, a_min, viscosity, shear_rate, stress=None) -> float:
    """The stiffness an overlap-controlled run starts from (the engine's, src/engine/stiffness.hpp): the load
    of 100 Stokes forces 6 pi mu a^2 gamma_dot (stress control: 10 sigma 6 pi a^2) at the target overlap; the
    control then adapts it within a few tenths of a strain."""
    return _core.initial_kn(overlap, a_min, viscosity, shear_rate, stress is not None,
                            0.0 if stress is None else stress)


def _number(value, name, *, positive=False, nonneg=False, nonzero=False) -> float:
    arr = as_float_array(value, name)
    if arr.ndim != 0:
        raise ValueError(f"{name}: expected a number, got shape {arr.shape}")
    v = float(arr)
    if positive and not v > 0:
        raise ValueError(f"{name}: must be > 0, got {v:g}")
    if nonneg and not v >= 0:
        raise ValueError(f"{name}: must be >= 0, got {v:g}")
    if nonzero and v == 0:
        raise ValueError(f"{name}: must be non-zero")
    return v


def _max_dt(osc) -> float:
    """An oscillation's longest step: its period over steps_per_cycle."""
    return 2.0 * math.pi / (osc["omega"] * osc["steps_per_cycle"])


_D = kw_default  # every keyword default is the registry's (params.py)
_RUN_STATE = 17  # dt_next, kn, kt, kr in force, the stiffness controller's 12 numbers, the step factor
_KEYWORDS = {p.kw for p in PARAMS if p.kw}
_ENGINE_OF = {p.kw: p.engine for p in PARAMS if p.kw and p.engine}


class Simulation:
    """A rate- or stress-controlled simple-shear run of ``suspension``.

    Physics (docs/engine.md): one-body Stokes drag + pair lubrication of the
    core kernel (``form``, ``order``; gap regularisation ``regularization``
    at ``h_min``, cut-off ``h_max``, both dimensionless gaps xi = 2h/(a+b))
    + Hookean contacts ``kn`` with Coulomb friction ``friction`` (mu_s) on a
    Cundall-Strack spring ``kt``, optional normal dashpot, rolling friction,
    critical load and repulsion; inertialess force balance solved to ``tol``
    each step; Lees-Edwards boundaries with sliding images.

    Parameters beyond the required API: ``viscosity``; ``dashpot`` (gamma_n);
    ``rolling`` (mu_r) with ``kr`` (default kt); ``critical_load`` (F_CL)
    and ``critical_load_shifted``; ``repulsion`` (F_R) with ``debye_length``
    (lambda) and ``repulsion_derjaguin``; ``lubrication`` (False: drag and
    contacts only); ``lubrication_in_contact`` ("frozen": scalars at
    xi = h_min for overlapping pairs, "off": none); ``strain_correction``;
    ``integrator`` ("euler" or "predictor_corrector"); ``dt`` (fixed step,
    None: adaptive) with ``max_displacement`` (largest non-affine
    displacement per step, in units of ``step_length`` * a_min) and
    ``max_strain_step``; ``tol`` and ``max_iter`` of the solver;
    ``threads`` (0: by problem size, one per 2,000 spheres up to all cores;
    results do not depend on it); ``skin`` of the
    Verlet list (units of a_min); ``perturbation``: displaces every sphere
    by a random vector of length ``perturbation * step_length * a_min`` drawn
    from ``seed`` (replicas of one configuration; 0, the default, leaves
    the configuration as it is and the run does not depend on ``seed``).
    """

    def __init__(self, suspension, shear_rate=_D("shear_rate"), friction=_D("friction"), kn=None, kt=None,
                 h_min=_D("h_min"), h_max=_D("h_max"), form=_D("form"), order=_D("order"),
                 regularization=_D("regularization"), einstein=_D("einstein"), control=_D("control"), stress=None,
                 seed=_D("seed"), *, viscosity=_D("viscosity"), dashpot=_D("dashpot"), rolling=_D("rolling"),
                 kr=None, critical_load=_D("critical_load"), critical_load_shifted=_D("critical_load_shifted"),
                 repulsion=_D("repulsion"), debye_length=_D("debye_length"),
                 repulsion_derjaguin=_D("repulsion_derjaguin"), mean_radius_springs=_D("mean_radius_springs"),
                 lubrication_dashpot=_D("lubrication_dashpot"), lubrication=_D("lubrication"),
                 lubrication_in_contact=_D("lubrication_in_contact"), strain_correction=_D("strain_correction"),
                 integrator=_D("integrator"), dt=None, max_displacement=_D("max_displacement"),
                 step_length=_D("step_length"),
                 max_strain_step=_D("max_strain_step"), tol=_D("tol"), max_iter=_D("max_iter"),
                 threads=_D("threads"), skin=_D("skin"), perturbation=_D("perturbation"), strain=0.0, overlap=None,
                 kt_ratio=_D("kt_ratio"), contact_scheme=_D("contact_scheme"),
                 tangential_dashpot=_D("tangential_dashpot"), overlap_memory=_D("overlap_memory"),
                 overlap_relax=_D("overlap_relax"), set_tol=_D("set_tol"), max_passes=_D("max_passes"),
                 stiffness_law=_D("stiffness_law"), tangential_target=_D("tangential_target"),
                 stiffness_interval=_D("stiffness_interval"), stiffness_start=_D("stiffness_start"),
                 kn_min=_D("kn_min"), kn_max=_D("kn_max"), kt_min=_D("kt_min"), kt_max=_D("kt_max")):
        if not isinstance(suspension, Suspension):
            raise ValueError(f"suspension: expected a polylub.Suspension, got {type(suspension).__name__}")
        # every keyword against its registry row, then their relations (params.py: the checks of the TOML too)
        given = {k: val for k, val in locals().items() if k in _KEYWORDS}
        for sentinel in ("stress", "dt"):  # None: not given (required under stress control / adaptive)
            if given[sentinel] is None:
                given.pop(sentinel)
        v = check_kw(given)
        v.setdefault("stress", None)
        v.setdefault("dt", None)
        cross_check(v)
        if v["overlap"] is None and v["kn"] is None:
            v["overlap"] = DEFAULT_OVERLAP
        overlap, control, seed = v["overlap"], v["control"], v["seed"]
        shear_rate, viscosity = v["shear_rate"], v["viscosity"]
        target = v["stress"] if control == "stress" else 0.0
        if overlap is not None and v["stiffness_law"] == "overlap":
            kn_now = initial_kn(overlap, float(np.min(suspension.radii)), viscosity, shear_rate,
                                target if control == "stress" else None)
            if not (math.isfinite(kn_now) and kn_now > 0.0):  # the starting stiffness of the overlap target
                scale = "stress" if control == "stress" else "shear_rate"
                raise ValueError(f"overlap: the starting stiffness from overlap = {overlap:g}, viscosity and "
                                 f"{scale} is {kn_now:g}; give them within range, or a fixed kn")
        else:
            kn_now = v["kn"]
        kt_now = v["kt_ratio"] * kn_now if v["kt"] is None else v["kt"]
        kr_now = kt_now if v["kr"] is None else v["kr"]
        dt_v = v["dt"] or 0.0
        perturbation, step_length = v["perturbation"], v["step_length"]

        pos = np.array(suspension.positions, dtype=float)
        if perturbation > 0:
            rng = np.random.default_rng(seed)
            dv = rng.normal(size=pos.shape)
            dv /= np.linalg.norm(dv, axis=1)[:, None]
            pos = pos + perturbation * step_length * float(suspension.radii.min()) * dv

        self._control = control
        self._stress_target = target
        self._viscosity = viscosity
        self._seed = seed
        self._params = dict(v, dt=v["dt"] or None)
        p = self._params
        options = {e: p[kw] for kw, e in _ENGINE_OF.items()}  # the registry's engine option of each keyword
        options.update(stress=target, kn=kn_now, kt=kt_now, kr=kr_now, dt=dt_v,
                       overlap=0.0 if overlap is None else overlap)
        strain = _number(strain, "strain")
        try:
            self._engine = _core.Engine(np.ascontiguousarray(pos), np.ascontiguousarray(suspension.radii),
                                        [float(v) for v in suspension.box], strain, options)
        except ValueError as e:
            msg = str(e)
            if msg.startswith("NeighborList::build: box too small"):
                raise ValueError("box: " + msg) from None
            raise
        except TypeError as e:  # nanobind: an option of the wrong type
            raise ValueError(f"options: {e}") from None

    # -- live views ---------------------------------------------------------
    @property
    def strain(self) -> float:
        return float(self._engine.strain)

    @property
    def step(self) -> int:
        return int(self._engine.steps)

    @property
    def time(self) -> float:
        return float(self._engine.time)

    @property
    def shear_rate(self) -> float:
        """gamma_dot of the current configuration (solved under stress control)."""
        self._engine.evaluate()
        return float(self._engine.shear_rate)

    @property
    def suspension(self) -> Suspension:
        """The current configuration (positions wrapped into the box)."""
        s = self._engine.state()
        return Suspension(s["positions"], s["radii"], s["box"])

    @property
    def params(self) -> dict:
        """The keywords that rebuild this run (Simulation(suspension, **params)); the oscillation in force is
        :attr:`oscillation`."""
        return {k: v for k, v in self._params.items() if k != "oscillation"}

    @property
    def threads(self) -> int:
        return int(self._engine.threads)

    @threads.setter
    def threads(self, value: int):
        self._engine.threads = check(row("run.threads"), value)  # the registry's rule, as at construction

    def state(self) -> dict:
        """Positions, radii, lab-frame velocities and angular velocities, their
        fluctuations about the imposed flow, integrated angles, box, strain, time, step."""
        self._engine.evaluate()
        return self._engine.state()

    # -- running ------------------------------------------------------------
    def run(self, strain=_P("run.strain"), callback=None, every=0.1, max_steps=None) -> "Simulation":
        """Advance by ``strain`` strain units.  Under rate control the run stops
        exactly there.  ``callback(sim)`` is called every ``every`` strain units
        and at the end; returning False stops the run."""
        strain = _number(strain, "strain", nonneg=True)
        every = _number(every, "every", positive=True)
        if max_steps is not None and (isinstance(max_steps, bool) or not isinstance(max_steps, (int, np.integer))
                                      or max_steps < 1):
            raise ValueError(f"max_steps: expected an integer >= 1, got {max_steps!r}")
        if callback is not None and not callable(callback):
            raise ValueError("callback: must be callable")
        self._no_oscillation("run")
        self._engine.evaluate()
        direction = math.copysign(1.0, self._engine.shear_rate if self._control == "rate" else self._stress_target)
        start = self.strain
        end = start + direction * strain
        budget = -1 if max_steps is None else int(max_steps)
        done = 0.0
        while direction * (end - self.strain) > 1e-12 * max(1.0, abs(end)):
            done = min(strain, abs(self.strain - start) + every)
            taken = self._engine.run_to(start + direction * done, budget)
            if budget >= 0:
                budget -= taken
            if callback is not None and callback(self) is False:
                break
            if budget == 0:
                break
        return self

    def run_to(self, strain) -> "Simulation":
        """Advance until the accumulated strain reaches ``strain`` (rate
        control: exactly; stress control: the first step at or past it)."""
        self._no_oscillation("run_to")
        self._engine.run_to(_number(strain, "strain"), -1)
        return self

    def run_accumulated(self, strain) -> float:
        """Advance until the accumulated strain ∫|dγ| reaches ``strain`` (rate control: exactly; stress
        control: the first step at or past it, the strain possibly going back on the way, as in the recoil
        after a step down in stress).  Returns the accumulated strain."""
        return float(self._engine.run_accumulated(_number(strain, "strain", nonneg=True), -1))

    def step_once(self, count: int = 1) -> "Simulation":
        """Advance by ``count`` time steps."""
        if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 1:
            raise ValueError(f"count: expected an integer >= 1, got {count!r}")
        self._engine.step(int(count))
        return self

    # -- checkpoints --------------------------------------------------------
    def checkpoint(self) -> dict:
        """The exact state of the run as plain arrays and numbers (for ``np.savez``).

        Also re-solves the current configuration from a cold start with a fresh
        neighbour list (``synchronize``), so that this run and one restored with
        :meth:`from_checkpoint` take bit-identical steps from here on: a run that
        checkpoints at strains g1, g2, ... is reproduced exactly by one resumed
        from any of them."""
        self._engine.synchronize()
        s = self._engine.state()
        h = self._engine.histories()
        return dict(checkpoint_format=CHECKPOINT_FORMAT, positions=s["positions"], radii=s["radii"], box=s["box"],
                    strain=float(s["strain"]), time=float(s["time"]), step=int(s["step"]), angles=s["angles"],
                    history_i=h["i"], history_j=h["j"], history_data=h["data"],
                    run_state=np.asarray(self._engine.run_state(), float), params=dict(self._params))

    @classmethod
    def from_checkpoint(cls, data) -> "Simulation":
        """A run restored from :meth:`checkpoint`'s dictionary (or a loaded ``.npz``)."""
        try:
            fmt = int(np.asarray(data["checkpoint_format"]))
        except (KeyError, TypeError, ValueError):
            raise ValueError("checkpoint: not a polylub checkpoint (no checkpoint_format)") from None
        if fmt != CHECKPOINT_FORMAT:
            raise ValueError(f"checkpoint: format {fmt} is not supported by this version "
                             f"(expected {CHECKPOINT_FORMAT})")
        params = dict(data["params"])
        perturbation = params.pop("perturbation", 0.0)
        osc = params.pop("oscillation", None)
        run_state = np.asarray(data["run_state"], float).reshape(-1)
        if run_state.shape == (10,):  # written before the lfdem stiffness law: its sums are zero
            run_state = np.concatenate([run_state[:9], np.zeros(7), run_state[9:]])
        if run_state.shape != (_RUN_STATE,) or not np.all(np.isfinite(run_state)):
            raise ValueError(f"checkpoint: run_state must hold {_RUN_STATE} finite numbers")
        susp = Suspension(np.asarray(data["positions"], float), np.asarray(data["radii"], float),
                          np.asarray(data["box"], float))
        sim = cls(susp, **params, strain=float(np.asarray(data["strain"])))
        sim._params["perturbation"] = perturbation
        if osc is not None:  # set before restore: the first solve is at the restored time's flow
            sim._engine.set_oscillation(osc["control"], osc["amplitude"], osc["omega"], osc["t0"], osc["strain0"],
                                        _max_dt(osc), False)
            sim._params["oscillation"] = dict(osc)
        sim._engine.restore(float(np.asarray(data["time"])), int(np.asarray(data["step"])),
                            np.ascontiguousarray(data["angles"], dtype=float),
                            np.ascontiguousarray(data["history_i"], dtype=float),
                            np.ascontiguousarray(data["history_j"], dtype=float),
                            np.ascontiguousarray(np.asarray(data["history_data"], float).reshape(-1, 10)),
                            float(run_state[0]), np.ascontiguousarray(run_state[1:]))
        return sim

    def set_flow(self, shear_rate=None, stress=None) -> "Simulation":
        """Change the imposed flow between steps (protocols: reversal, rate or stress steps, ramps): give
        ``shear_rate`` (rate control from now on) or ``stress`` (stress control, the target sigma_xy in the
        engine's units mu/time).  The configuration is re-solved at once from a cold start (as
        :meth:`synchronize`) and recorded, and checkpoints carry the new flow."""
        if (shear_rate is None) == (stress is None):
            raise ValueError("set_flow: give shear_rate or stress, not both")
        if shear_rate is not None:
            rate = _number(shear_rate, "shear_rate", nonzero=True)
            control, target = "rate", 0.0
        else:
            target = _number(stress, "stress", nonzero=True)
            control, rate = "stress", self._params["shear_rate"]
        self._engine.set_flow(control, rate, target)
        self._control, self._stress_target = control, target
        self._params.update(control=control, shear_rate=rate, stress=target if control == "stress" else None)
        self._params.pop("oscillation", None)
        return self

    def set_oscillation(self, strain_amplitude=None, stress_amplitude=None, omega=1.0, steps_per_cycle=500):
        """An oscillatory flow from now on (protocols, protocol.py): the strain γ_c + γ0 sin ω(t − t0) under
        rate control (``strain_amplitude`` γ0, γ_c and t0 the current strain and time), or the shear stress
        σ0 sin ω(t − t0) under stress control (``stress_amplitude`` σ0, in μ/time); at least
        ``steps_per_cycle`` steps per period.  Re-solved and recorded at once, as :meth:`set_flow`; the
        recorded stresses are then in units of μγ0ω (or σ0), the ``rate_unit`` of the records."""
        if (strain_amplitude is None) == (stress_amplitude is None):
            raise ValueError("set_oscillation: give one of strain_amplitude and stress_amplitude"
                             + (", not both" if strain_amplitude is not None else ""))
        control = "rate" if strain_amplitude is not None else "stress"
        amp = _number(strain_amplitude if control == "rate" else stress_amplitude,
                      "strain_amplitude" if control == "rate" else "stress_amplitude", positive=True)
        omega = _number(omega, "omega", positive=True)
        if isinstance(steps_per_cycle, bool) or not isinstance(steps_per_cycle, (int, np.integer)) \
                or steps_per_cycle < 8:
            raise ValueError(f"steps_per_cycle: expected an integer >= 8, got {steps_per_cycle!r}")
        osc = dict(control=control, amplitude=amp, omega=omega, t0=self.time, strain0=self.strain,
                   steps_per_cycle=int(steps_per_cycle))
        if not (_max_dt(osc) > 0.0 and math.isfinite(amp * omega)):
            raise ValueError(f"omega: {omega:g} is too large (the step T/steps_per_cycle underflows)")
        self._engine.set_oscillation(control, amp, omega, osc["t0"], osc["strain0"], _max_dt(osc), True)
        self._control = control
        self._stress_target = amp if control == "stress" else 0.0
        # a checkpoint rebuilds the run from its params: a valid steady flow of the same control, then this
        self._params.update(control=control, shear_rate=amp * omega if control == "rate" else self._params["shear_rate"],
                            stress=amp if control == "stress" else None, oscillation=osc)
        return self

    def _no_oscillation(self, name):
        if "oscillation" in self._params:  # the strain stays within gamma_c ± gamma_0: a strain target may never come
            raise ValueError(f"{name}: the flow oscillates (set_oscillation); advance it with run_until(time) or "
                             "run_accumulated(strain), or end it with set_flow")

    @property
    def oscillation(self):
        """The oscillation in force (set_oscillation's parameters, with t0 and strain0), or None."""
        osc = self._params.get("oscillation")
        return None if osc is None else dict(osc)

    def run_until(self, time) -> float:
        """Advance until the time reaches ``time`` exactly (the last step shortened); returns the
        accumulated strain ∫|dγ| of the steps."""
        return float(self._engine.run_until(_number(time, "time"), -1))

    def synchronize(self) -> "Simulation":
        """Re-solve the current configuration from a cold start with a fresh
        neighbour list (what :meth:`checkpoint` does first): after it, the run
        takes the same steps as one restored from a checkpoint taken here."""
        self._engine.synchronize()
        return self

    def clear_history(self) -> None:
        """Forget the recorded stress history (drivers of long runs that write it out)."""
        self._engine.clear_history()

    # -- results ------------------------------------------------------------
    def compute_stress(self) -> Stress:
        """Solve the velocities of the current configuration (without moving it)
        and return its instantaneous stress, in units of mu*gamma_dot (in an oscillation, of the fixed
        mu*gamma_u: rate_unit, docs/cli.md §5)."""
        c = self._engine.current()
        return Stress.from_parts(c, c["shear_rate"], self._viscosity, c["residual"], c["contacts"], c["rate_unit"])

    def stress_history(self) -> StressHistory:
        """Arrays by record (one per committed step): strain, time, stresses."""
        self._engine.evaluate()
        return StressHistory.from_engine(self._engine.history(), len(self._engine.state()["radii"]),
                                         self._viscosity)

    def rheology(self, skip_strain=_P("run.skip_strain")) -> Rheology:
        """Steady averages after the first ``skip_strain`` strain units of the
        history, with standard errors from the autocorrelation time (steady.py)."""
        return Rheology.from_history(self.stress_history(), _number(skip_strain, "skip_strain", nonneg=True),
                                     self._control, self._stress_target)

    def particle_stress(self) -> dict:
        """Per-particle stresslets in units of mu*|gamma_dot| (times a volume: the
        sum over particles divided by the box volume, plus the solvent's 2E, is
        ``compute_stress().sigma``) for each stress part of the engine's terms
        that has a per-body form (``polylub.rheology.PARTS`` but the solvent's:
        "einstein", "lubrication", "contact", "repulsion" today), each (n, 6)
        as xx, yy, zz, xy, xz, yz.  Pair terms are shared equally between the
        two spheres of the pair."""
        ps = self._engine.particle_stress()
        unit = self._viscosity * abs(float(self._engine.shear_rate))
        return {k: np.asarray(v) / unit for k, v in ps.items()}

    def forces(self) -> dict:
        """Force and torque on every sphere, ``F_<part>`` and ``T_<part>`` (n, 3), for
        each force part of the engine's terms (``polylub._core.engine_terms()``:
        drag, lubrication, contact, repulsion today) at the current solved
        velocities; their sum vanishes to the solver tolerance."""
        return self._engine.forces()

    def balance_residual(self) -> float:
        """Relative residual of the force-torque balance at the current configuration."""
        return float(self._engine.balance_residual())

    def pairs(self) -> dict:
        """The interacting pairs: i, j, y-image index ky, gap h, separation d
        (minimum image, from i to j) and the lubrication gap (-1: none)."""
        return self._engine.pairs()

    def contacts(self) -> dict:
        """The contacts: i, j, gap h, normal n, elastic load Fn (implicit
        scheme: at the end of the step), contact force on i at the end of the
        step (F1: springs, friction and dashpots), torques T1, T2, frictional,
        sliding."""
        return self._engine.contacts()

    def lubrication_forces(self, velocities, omega, shear_rate=None):
        """Lubrication force and torque on every sphere for prescribed lab-frame
        velocities and angular velocities at the current configuration (the
        image of j across the Lees-Edwards boundary moves with
        U_j + ky gamma_dot Ly e_x)."""
        s = self._engine.state()
        rate = s["shear_rate"] if shear_rate is None else _number(shear_rate, "shear_rate")
        U = as_float_array(velocities, "velocities")
        w = as_float_array(omega, "omega")
        n = s["positions"].shape[0]
        if U.shape != (n, 3) or w.shape != (n, 3):
            raise ValueError(f"velocities, omega: expected shape ({n}, 3)")
        Uf = U.copy()
        Uf[:, 0] -= rate * s["positions"][:, 1]
        wf = w.copy()
        wf[:, 2] += 0.5 * rate
        return self._engine.lubrication_forces(np.ascontiguousarray(Uf), np.ascontiguousarray(wf), rate)

    def __repr__(self) -> str:
        return (f"Simulation(n={len(self._engine.state()['radii'])}, control={self._control!r}, "
                f"strain={self.strain:.4g}, step={self.step})")
