"""Published reference numbers for dense non-Brownian suspension rheology.

This module gathers literature laws and data for comparison with polylub flow curves
(bidisperse spheres, radii a and 1.4a, equal volume fractions, lubrication plus frictional
contacts, as in LF_DEM). See ``LITERATURE.md`` next to this file for the discussion.

Every entry carries a ``status``:

``"verified"``
    read in the cited source (page, file or repository) during the literature search.
``"corroborated"``
    not read in the primary paper, but confirmed by a secondary source or by refitting
    digitised data (the evidence is named in ``evidence``).
``"from memory, not verified in a source"``
    recalled, not read anywhere during the search. Do NOT use as a pass/fail reference.
    Check it against the paper first.

Every data set carries a ``source`` string that says where it was read.

Conventions: ``phi`` is the solid volume fraction. ``J = eta_f * gammadot / P_p`` is the
viscous number (Boyer et al. 2011). ``eta_r = sigma_xy / (eta_f * gammadot)`` is the
total relative shear viscosity (solvent included). ``eta_n = P_p / (eta_f * gammadot)`` is
the relative "normal viscosity" (particle pressure over viscous stress scale).

The module needs numpy only. It is not a package: import it with
``sys.path.insert(0, "<repo>/validation")``.
"""

from __future__ import annotations

import numpy as np

STATUS_VERIFIED = "verified"
STATUS_CORROBORATED = "corroborated"
STATUS_MEMORY = "from memory, not verified in a source"
ALLOWED_STATUS = (STATUS_VERIFIED, STATUS_CORROBORATED, STATUS_MEMORY)


# ---------------------------------------------------------------------------
# 1. Boyer, Guazzelli & Pouliquen, PRL 107, 188301 (2011)
# ---------------------------------------------------------------------------

BOYER2011_CITATION = (
    "F. Boyer, E. Guazzelli, O. Pouliquen, 'Unifying suspension and granular rheology', "
    "Phys. Rev. Lett. 107, 188301 (2011); HAL hal-01432411"
)

BOYER2011 = {
    "citation": BOYER2011_CITATION,
    "citation_status": STATUS_VERIFIED,
    "citation_source": (
        "reference list at https://hal-ifp.archives-ouvertes.fr/hal-01858827v1/html_references "
        "(journal, volume, article number, year, HAL id)"
    ),
    "system": (
        "experiment: pressure-imposed annular shear cell, neutrally buoyant non-Brownian "
        "spheres (PS and PMMA beads, from memory) in viscous fluid"
    ),
    "system_status": STATUS_MEMORY,
    # mu(J) functional form
    "mu_form": "mu(J) = mu1 + (mu2 - mu1)/(1 + J0/J) + J + (5/2) * phi_m * sqrt(J)",
    "mu_form_status": STATUS_CORROBORATED,
    "mu_form_evidence": (
        "form used verbatim (with phi_m = 0.585) as the fit function 'rheology_fit' in "
        "github.com/psu-efd/Computing-in-CEE, chapter_3_interpolation_curve_fitting/"
        "rheology_BoyerEtAl2011/rheology_example.ipynb (commit 6de13860acd2b9ffd7872e3bf6b3d2d1f7dc2457), "
        "a teaching notebook built on the PRL (the PDF is stored beside it, but the index "
        "holds no text for it)"
    ),
    # phi(J) functional form
    "phi_form": "phi(J) = phi_m / (1 + sqrt(J))",
    "phi_form_status": STATUS_MEMORY,
    # fitted constants
    "constants": {
        "mu1": {
            "value": 0.32,
            "status": STATUS_CORROBORATED,
            "evidence": (
                "comment '//0.32, 0.7, (?), (?), (?), 0.585' above mu_1, mu_2, ..., phi_m in "
                "slurry_mu_iv.cpp (MPM code, 2017, code-search id 5712344441); refit of the "
                "digitised data below with phi_m fixed: 0.317 +/- 0.007"
            ),
        },
        "mu2": {
            "value": 0.7,
            "status": STATUS_CORROBORATED,
            "evidence": "same comment in slurry_mu_iv.cpp; refit: 0.701 +/- 0.011",
        },
        "J0": {
            "value": 0.005,
            "status": STATUS_MEMORY,
            "evidence": (
                "the value is recalled. A refit of the digitised data with phi_m = 0.585 and "
                "mu1, mu2 free gives J0 = 0.0073 +/- 0.0009 (1-sigma from the covariance), "
                "so the order of magnitude holds but the exact value is unconfirmed"
            ),
        },
        "phi_m": {
            "value": 0.585,
            "status": STATUS_CORROBORATED,
            "evidence": (
                "hard-coded 0.585 in the psu-efd notebook fit function and in the "
                "slurry_mu_iv.cpp comment; the PRL text itself was not read"
            ),
        },
    },
    "viscosities": {
        "eta_s": "eta_s = tau/(eta_f gammadot) = mu(J)/J  (total relative shear viscosity)",
        "eta_n": "eta_n = P_p/(eta_f gammadot) = 1/J",
        "status": STATUS_CORROBORATED,
        "evidence": (
            "follows from the definitions mu = tau/P_p and J = eta_f gammadot/P_p. Tapia, "
            "Pouliquen & Guazzelli (arXiv:1904.12633, ar5iv copy, Introduction) state that this "
            "frictional formulation is equivalent to shear and normal relative viscosities "
            "built from mu(J) and the inverse of phi(J); the equations are stripped in the "
            "stored copy"
        ),
    },
}


def boyer2011_mu(J, mu1=0.32, mu2=0.7, J0=0.005, phi_m=0.585):
    """Macroscopic friction coefficient mu(J) = tau/P_p of Boyer et al. (2011).

    ``mu1 + (mu2-mu1)/(1+J0/J) + J + 2.5*phi_m*sqrt(J)``. The last two terms are the
    hydrodynamic (solvent and Einstein-like) part. See BOYER2011['constants'] for the
    status of the default constants (J0 is from memory).
    """
    J = np.asarray(J, dtype=float)
    if np.any(J <= 0):
        raise ValueError("J must be > 0")
    return mu1 + (mu2 - mu1) / (1.0 + J0 / J) + J + 2.5 * phi_m * np.sqrt(J)


def boyer2011_phi(J, phi_m=0.585):
    """Volume fraction phi(J) = phi_m/(1+sqrt(J)). The form is from memory, see BOYER2011."""
    J = np.asarray(J, dtype=float)
    if np.any(J < 0):
        raise ValueError("J must be >= 0")
    return phi_m / (1.0 + np.sqrt(J))


def boyer2011_J_of_phi(phi, phi_m=0.585):
    """Inverse of boyer2011_phi: J = (phi_m/phi - 1)**2, for 0 < phi < phi_m."""
    phi = np.asarray(phi, dtype=float)
    if np.any((phi <= 0) | (phi >= phi_m)):
        raise ValueError("need 0 < phi < phi_m")
    return (phi_m / phi - 1.0) ** 2


def boyer2011_eta_r(phi, phi_m=0.585, mu1=0.32, mu2=0.7, J0=0.005):
    """Total relative shear viscosity eta_s(phi) = mu(J(phi))/J(phi) (Boyer et al. 2011).

    Limits: eta_s -> 1 + 2.5*phi + O(phi^2) as phi -> 0 (Einstein), and
    eta_s ~ mu1 * phi**2 / (phi_m - phi)**2 as phi -> phi_m.
    """
    J = boyer2011_J_of_phi(phi, phi_m)
    return boyer2011_mu(J, mu1=mu1, mu2=mu2, J0=J0, phi_m=phi_m) / J


def boyer2011_eta_n(phi, phi_m=0.585):
    """Relative normal viscosity eta_n = P_p/(eta_f gammadot) = 1/J(phi)."""
    return 1.0 / boyer2011_J_of_phi(phi, phi_m)


# Digitised mu(J) points from a figure of Boyer et al. (2011), as stored in the repository
# below. Columns: J (viscous number), mu (= tau/P_p). Points are in file order (not sorted).
# The scatter is the experimental scatter plus digitisation error.
BOYER2011_MU_J_DIGITISED = {
    "source": (
        "github.com/psu-efd/Computing-in-CEE, chapter_3_interpolation_curve_fitting/"
        "rheology_BoyerEtAl2011/figure_data.csv (commit 6de13860acd2b9ffd7872e3bf6b3d2d1f7dc2457), "
        "digitised by Xiaofeng Liu (Penn State) with Engauge Digitizer (figure_data.dig in the "
        "same folder) from Boyer, Guazzelli & Pouliquen, PRL 107, 188301 (2011)"
    ),
    "figure": (
        "the repository does not say which figure. From memory this is the mu-vs-J panel on a "
        "log J axis (probably Fig. 3); not verified"
    ),
    "status": STATUS_VERIFIED,  # verified that these are the stored digitised numbers
    "caveat": (
        "third-party digitisation of a log-scale plot (typical error a few % in mu, ~5-10 % "
        "in J). The figure holds several particle types/fluids pooled together"
    ),
    "data": np.array([
        [1.6024e-06, 0.33485], [2.5678e-06, 0.31093], [5.86e-06, 0.31093],
        [9.615e-06, 0.32802], [1.3694e-05, 0.32118], [5.008e-05, 0.32118],
        [6.339e-05, 0.3246], [8.216e-05, 0.34852], [9.691e-05, 0.35194],
        [0.00014813, 0.33144], [0.00018752, 0.35535], [0.00020126, 0.35194],
        [0.00030048, 0.35194], [0.0005168, 0.3656], [0.0006389, 0.3861],
        [0.0008088, 0.40661], [0.0007536, 0.3861], [0.0010239, 0.39977],
        [0.0011794, 0.42369], [0.0011519, 0.44419], [0.0014242, 0.44761],
        [0.0018459, 0.44419], [0.0021264, 0.45786], [0.002629, 0.47153],
        [0.0034074, 0.54328], [0.0036571, 0.56378], [0.0039252, 0.5262],
        [0.004416, 0.56378], [0.00629, 0.6082], [0.005087, 0.58428],
        [0.00586, 0.63212], [0.008749, 0.57745], [0.007777, 0.65262],
        [0.008749, 0.69021], [0.009615, 0.71412], [0.01134, 0.72096],
        [0.013063, 0.71412], [0.017334, 0.75513], [0.017334, 0.84738],
        [0.016151, 0.84396], [0.039561, 0.92255], [0.040505, 0.99089],
        [0.03686, 0.9738], [0.07303, 1.10706], [0.07133, 1.1549],
        [0.08412, 1.18565], [0.10401, 1.20957], [0.09029, 1.20615],
        [0.10649, 1.26424], [0.11163, 1.32574], [0.16666, 1.42141],
    ]),
    "columns": ("J", "mu"),
    # Our own least-squares refit of the data above (phi_m fixed at 0.585), as a check.
    "refit_phi_m_fixed": {
        "mu1": (0.317, 0.007), "mu2": (0.701, 0.011), "J0": (0.0073, 0.0009),
        "rms_residual": 0.026, "rms_residual_published_constants": 0.035,
        "status": STATUS_VERIFIED,
        "note": "computed here with scipy.optimize.curve_fit; (value, 1-sigma)",
    },
}


# ---------------------------------------------------------------------------
# 2. Mari, Seto, Morris & Denn, J. Rheol. 58, 1693 (2014) and companion papers
# ---------------------------------------------------------------------------

MARI2014 = {
    "citation": (
        "R. Mari, R. Seto, J. F. Morris, M. M. Denn, 'Shear thickening, frictionless and "
        "frictional rheologies in non-Brownian suspensions', J. Rheol. 58(6), 1693 (2014); "
        "arXiv:1403.6793"
    ),
    "citation_status": STATUS_VERIFIED,
    "source": (
        "https://pubs.aip.org/sor/jor/article/58/6/1693/661041 and "
        "https://ar5iv.labs.arxiv.org/html/1403.6793 (title, authors, abstract, start of the "
        "introduction; no sections with numbers could be retrieved)"
    ),
    "verified_statements": [
        "friction lowers the jamming packing fraction (abstract)",
        "shear thickening is a transition from a mostly frictionless to a mostly frictional "
        "rheology as contacts form with increasing shear rate (abstract)",
        "minimal model: viscous lubrication + frictional contact forces (abstract)",
    ],
    "settings": {
        "N": {"value": 500, "status": STATUS_MEMORY},
        "size_ratio": {"value": 1.4, "status": STATUS_MEMORY,
                       "note": "radii a and 1.4a, equal volume fractions of the two species"},
        "lubrication_regularisation_delta": {
            "value": 1e-3, "status": STATUS_MEMORY,
            "note": "1/h -> 1/(h + delta) in units of the mean radius; the same number is the "
                    "LF_DEM code default below",
        },
        "friction_coefficients": {"value": (0.0, 1.0), "status": STATUS_MEMORY,
                                  "note": "frictionless vs mu = 1 compared; other mu values too"},
        "rate_dependence_models": {
            "value": "critical-load (CL) friction model and short-range repulsive force model",
            "status": STATUS_MEMORY,
        },
    },
    "jamming_fractions": {
        "phi_J_mu0": {"value": 0.66, "status": STATUS_MEMORY,
                      "note": "value given in the request brief (0.66?); not seen in any source"},
        "phi_J_mu1": {"value": 0.58, "status": STATUS_MEMORY,
                      "note": "value given in the request brief (0.58?); not seen in any source"},
        "fit_form": {
            "value": "eta_r = A * (1 - phi/phi_J)**(-2)  (exponent 2, as in the brief)",
            "status": STATUS_MEMORY,
        },
    },
    "eta_r_table": None,  # no tabulated or digitised eta_r(phi) found (see LITERATURE.md)
    "N1_N2_Pi": None,     # not found
}

# LF_DEM code defaults (the code behind Mari et al. and Singh et al.). These are the defaults
# of a 2015+ version of the code, NOT checked to be the settings of the 2014 paper.
LF_DEM_DEFAULTS = {
    "source": (
        "github.com/ryseto/LF_DEM, LF_DEM/ParameterSet.h (commit "
        "015614e4010611549c3d1a2b794db8897fa5bb8d), defaults in [brackets] in the doc comments"
    ),
    "status": STATUS_VERIFIED,
    "lub_reduce_parameter": 1e-3,   # "Lubrication regularization length ('roughness length')"
    "lub_max_gap": 0.5,             # lubrication range in interparticle gap
    "lubrication_model": "tangential",  # 1/xi squeeze + log(1/xi) shear and pump modes
    "friction_model": 1,            # Coulomb
    "mu_static": 1.0,
    "mu_rolling": 0.0,
    "repulsive_length": 0.05,       # 'Debye' screening length of the repulsive force
    "contact_relaxation_time": 1e-3,  # in input units; sets the normal dashpot
    "sd_coeff": 1.0,                # full Stokes drag
    "disp_max": 2e-3,               # max displacement per step (adaptive dt)
    "overlap_target": 0.05,         # when auto-determining kn
    "note": (
        "the regularised lubrication reads 1/(reduced_gap + lub_reduce_parameter) with "
        "reduced_gap = 2r/(a0+a1) - 2 (comment in ParameterSet.h)"
    ),
}

SETO2013 = {
    "citation": (
        "R. Seto, R. Mari, J. F. Morris, M. M. Denn, 'Discontinuous shear thickening of "
        "frictional hard-sphere suspensions', Phys. Rev. Lett. 111, 218301 (2013)"
    ),
    "citation_status": STATUS_VERIFIED,
    "source": "PubMed 24313532 abstract page (www.ncbi.nlm.nih.gov/pubmed ... 24313532)",
    "verified_statements": [
        "contact friction is essential for DST (abstract)",
        "above a critical volume fraction: a low-viscosity contactless (frictionless) state "
        "and a high-viscosity frictional shear-jammed state, separated by a critical shear "
        "stress (abstract)",
        "CST is a lower-volume-fraction vestige of the jamming transition (abstract)",
    ],
    "numbers": None,
}

SINGH2018 = {
    "citation": (
        "A. Singh, R. Mari, M. M. Denn, J. F. Morris, 'A constitutive model for simple shear "
        "of dense frictional suspensions', J. Rheol. 62(2), 457 (2018); arXiv:1708.05749"
    ),
    "citation_status": STATUS_VERIFIED,
    "source": (
        "https://pubs.aip.org/sor/jor/article/62/2/457/241458 and "
        "https://ar5iv.labs.arxiv.org/html/1708.05749 (abstract)"
    ),
    "verified_statements": [
        "Wyart-Cates model populated with simulation data: two divergences, phi_J^0 = phi_rcp "
        "(low-stress lubricated state) and phi_J^mu < phi_J^0 for any nonzero mu (abstract)",
        "the model is generalised to normal stresses (full stress tensor) (abstract)",
        "DST appears for phi below but approaching phi_J^mu; above phi_J^mu, DST to shear "
        "jamming (abstract)",
        "stress scale: dimensionless stress = sigma/(F0/a^2), F0 the repulsive force at "
        "contact (abstract, ar5iv copy with the math stripped)",
    ],
    "phi_J_table": None,  # phi_J^mu(mu) table not retrieved
}

WYART_CATES_FORM = {
    "citation": "M. Wyart, M. E. Cates, Phys. Rev. Lett. 112, 098302 (2014)",
    "citation_status": STATUS_VERIFIED,  # cited with this reference in the Singh 2018 abstract
    "form": "eta_r = A (1 - phi/phi_J(f))^-2,  phi_J(f) = f phi_mu + (1 - f) phi_0,  "
            "f(sigma) = exp(-sigma*/sigma)",
    "form_status": STATUS_MEMORY,
}


# ---------------------------------------------------------------------------
# 3. Other classic correlations (functional forms)
# ---------------------------------------------------------------------------

KRIEGER_DOUGHERTY = {
    "citation": (
        "I. M. Krieger, T. J. Dougherty, 'A mechanism for non-Newtonian flow in suspensions "
        "of rigid spheres', Trans. Soc. Rheol. 3, 137-152 (1959)"
    ),
    "citation_status": STATUS_VERIFIED,
    "citation_source": "reference list at hal-ifp.archives-ouvertes.fr/hal-01858827v1/html_references",
    "form": "eta_r = (1 - phi/phi_m)^(-[eta] phi_m), [eta] = 2.5 for spheres",
    "form_status": STATUS_CORROBORATED,
    "form_evidence": "github.com/nsuser2025/zkanics-biotechnol COLLOID/kd_viscosity.md",
}

MARON_PIERCE = {
    "form": "eta_r = (1 - phi/phi_m)^-2",
    "form_status": STATUS_MEMORY,
    "citation": "S. H. Maron, P. E. Pierce, J. Colloid Sci. 11, 80 (1956)",
    "citation_status": STATUS_MEMORY,
}

ZARRAGA2000 = {
    "citation": "I. E. Zarraga, D. A. Hill, D. T. Leighton, J. Rheol. 44, 185 (2000)",
    "citation_status": STATUS_MEMORY,
    "eta_r_form": "eta_r = exp(-2.34 phi) / (1 - phi/phi_m)^3, phi_m = 0.62",
    "status": STATUS_MEMORY,
    "N1_N2": None,  # normal stress fits not found
}

MORRIS_BOULAY1999 = {
    "citation": "J. F. Morris, F. Boulay, J. Rheol. 43, 1213-1237 (1999)",
    "citation_status": STATUS_VERIFIED,
    "citation_source": "reference list at hal-ifp.archives-ouvertes.fr/hal-01858827v1/html_references",
    "eta_s_form": "eta_s = 1 + 2.5 phi (1 - phi/phi_m)^-1 + K_s (phi/phi_m)^2 (1 - phi/phi_m)^-2",
    "eta_n_form": "eta_n = K_n (phi/phi_m)^2 (1 - phi/phi_m)^-2",
    "constants": {"phi_m": 0.68, "K_s": 0.1, "K_n": 0.75},
    "status": STATUS_MEMORY,
}

DBOUK2013 = {
    "citation": (
        "T. Dbouk, L. Lobry, E. Lemaire, 'Normal stresses in concentrated non-Brownian "
        "suspensions', J. Fluid Mech. 715, 239-272 (2013); HAL hal-00778723"
    ),
    "citation_status": STATUS_VERIFIED,
    "citation_source": "reference list at hal-ifp.archives-ouvertes.fr/hal-01858827v1/html_references",
    "numbers": None,  # N1, N2, Pi values not retrieved
}

TAPIA2019 = {
    "citation": (
        "F. Tapia, O. Pouliquen, E. Guazzelli, 'The influence of surface roughness on the "
        "rheology of immersed and dry frictional spheres', arXiv:1904.12633 (2019)"
    ),
    "citation_status": STATUS_VERIFIED,
    "source": "https://ar5iv.labs.arxiv.org/html/1904.12633 (abstract, introduction)",
    "verified_statements": [
        "quasi-static friction coefficient not significantly affected by roughness",
        "critical (jamming) volume fraction decreases with increasing roughness",
        "values similar in immersed and dry conditions",
    ],
    "numbers": None,
}

NOT_FOUND = {
    "Mari et al. PNAS 2015 (Brownian DST)": "not searched to the end; no numbers",
    "Gallier, Lemaire, Peters, Lobry, JFM 2014 (rough frictional particles)": "no page found",
    "Ness & Sun": "no numbers found",
    "Chevremont": "no numbers found",
    "Mari 2014 eta_r(phi), N1, N2, Pi tables/figures": "body of the paper not retrievable",
}


def krieger_dougherty_eta_r(phi, phi_m, intrinsic=2.5):
    """Krieger-Dougherty relative viscosity (1 - phi/phi_m)**(-intrinsic*phi_m)."""
    phi = np.asarray(phi, dtype=float)
    if np.any((phi < 0) | (phi >= phi_m)):
        raise ValueError("need 0 <= phi < phi_m")
    return (1.0 - phi / phi_m) ** (-intrinsic * phi_m)


def divergence_fit_eta_r(phi, phi_J, A=1.0, exponent=2.0):
    """Generic jamming-divergence form eta_r = A*(1 - phi/phi_J)**(-exponent).

    This is the form named in the brief for Mari et al. (2014) (status: from memory).
    No published A is included, because none was found.
    """
    phi = np.asarray(phi, dtype=float)
    if np.any((phi < 0) | (phi >= phi_J)):
        raise ValueError("need 0 <= phi < phi_J")
    return A * (1.0 - phi / phi_J) ** (-exponent)


def zarraga2000_eta_r(phi, phi_m=0.62):
    """Zarraga et al. (2000) viscosity correlation. Status: from memory, not verified."""
    phi = np.asarray(phi, dtype=float)
    if np.any((phi < 0) | (phi >= phi_m)):
        raise ValueError("need 0 <= phi < phi_m")
    return np.exp(-2.34 * phi) / (1.0 - phi / phi_m) ** 3


def morris_boulay1999_eta_s(phi, phi_m=0.68, K_s=0.1):
    """Morris & Boulay (1999) shear viscosity. Status of the form/constants: from memory."""
    phi = np.asarray(phi, dtype=float)
    if np.any((phi < 0) | (phi >= phi_m)):
        raise ValueError("need 0 <= phi < phi_m")
    x = phi / phi_m
    return 1.0 + 2.5 * phi / (1.0 - x) + K_s * x**2 / (1.0 - x) ** 2


def morris_boulay1999_eta_n(phi, phi_m=0.68, K_n=0.75):
    """Morris & Boulay (1999) normal viscosity. Status of the form/constants: from memory."""
    phi = np.asarray(phi, dtype=float)
    if np.any((phi < 0) | (phi >= phi_m)):
        raise ValueError("need 0 <= phi < phi_m")
    x = phi / phi_m
    return K_n * x**2 / (1.0 - x) ** 2


# All documented entries, for consistency checks.
ALL_ENTRIES = {
    "BOYER2011": BOYER2011,
    "BOYER2011_MU_J_DIGITISED": BOYER2011_MU_J_DIGITISED,
    "MARI2014": MARI2014,
    "LF_DEM_DEFAULTS": LF_DEM_DEFAULTS,
    "SETO2013": SETO2013,
    "SINGH2018": SINGH2018,
    "WYART_CATES_FORM": WYART_CATES_FORM,
    "KRIEGER_DOUGHERTY": KRIEGER_DOUGHERTY,
    "MARON_PIERCE": MARON_PIERCE,
    "ZARRAGA2000": ZARRAGA2000,
    "MORRIS_BOULAY1999": MORRIS_BOULAY1999,
    "DBOUK2013": DBOUK2013,
    "TAPIA2019": TAPIA2019,
}


def iter_status_fields(obj, path=""):
    """Yield (path, value) for every key ending in 'status' inside nested dicts."""
    if isinstance(obj, dict):
        for k, v in obj.items():
            p = f"{path}.{k}" if path else str(k)
            if isinstance(k, str) and k.endswith("status"):
                yield p, v
            yield from iter_status_fields(v, p)
