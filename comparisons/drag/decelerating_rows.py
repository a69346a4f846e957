"""Checks across the decelerating cases (drag_decelerating): Tables 1 and 2 as means over
realisations, set 3's exponent of drag against rho_hot (arithmetic, and geometric: the paper's
untested F ~ rho^(2/3)), and the remoras and correlation shell of the x1 models. Printed reading
judged, alternative reading as info rows. Keyed on parameters (runs).
"""

import numpy as np

from reference import drag as drag_law
from reference import tittley2001 as paper

from ..common import checks
from . import runs
from . import stats
from .fixed_rows import REMORA_COUNT_FACTOR, REMORA_NONE_LIMIT, remora_count_row
from .run_checks import ALTERNATIVE, alternative

SHELL_POSITION_TOLERANCE = 0.25  # "just beyond 2 h_ij"; the paper's own figures put 2 h_ij at
# 70-137 kpc (reference tittley2001 SHELL_RADIUS)
SHELL_LOG_OVERABUNDANCE_TOLERANCE = 0.5  # "2 orders of magnitude": within a factor ~3 of 100
DENSITY_EXPONENT_TOLERANCE = 0.15  # the paper writes "~1/3"; 0.15 absolute separates 1/3 from 2/3
READINGS = (("R_eff", drag_law.A0_PRINTED, ""),
            (ALTERNATIVE + "R_eff", drag_law.A0_ALTERNATIVE, ALTERNATIVE))
TABLE_COLUMNS = (("R_eff [Mpc]", None), ("R_eff / h_clump", "h_clump"),
                 ("R_eff / h_hot", "h_hot"), ("R_eff / h_ij", "h_ij"))
# The paper's own reproducibility of each column (reference.tittley2001.table_reproducibility):
# the x1 rows of its two tables, one configuration, differ by up to 29 %.
PAPER_SCATTER = {name: paper.table_reproducibility("r_eff_mpc" if h is None
                                                   else f"r_eff_over_{h}")
                 for name, h in TABLE_COLUMNS}


def paper_models(models, params_class, axes):
    """The set-2/3 models at the paper's Mach numbers (any density factors), arithmetic."""
    return [m for m in models if runs.mach_label(m.params) is not None
            and m["symmetrisation"] == "arithmetic" and runs.defaults_except(
                m.params, params_class, ("velocity_kms", "temperature_k",
                                         "number_density_factor", "mass_density_factor"), axes)]


def table_rows_of(params):
    """The paper's Table rows for a model: Table 1 (number density), Table 2 (mass density);
    the x1 model is in both."""
    label = runs.mach_label(params)
    n, rho = params["number_density_factor"], params["mass_density_factor"]
    out = []
    if rho == 1 and n in paper.NUMBER_DENSITY_FACTORS:
        out.append(paper.table_row(1, label, n))
    if n == 1 and rho in paper.NUMBER_DENSITY_FACTORS:
        out.append(paper.table_row(2, label, rho))
    return out


def radius_scatter(models, check):
    """Pooled relative realisation scatter of a fitted R_eff and its degrees of freedom."""
    return stats.pooled_relative_scatter(m.values(check) for m in models)


def mean_radius(model, check, scatter):
    """(mean R_eff, error): the fit errors' mean, plus the pooled scatter over sqrt(n)."""
    r_eff = model.mean(check)
    r_err = float(np.mean(model.errors(check)))
    if np.isfinite(scatter):
        r_err = float(np.hypot(r_err, scatter * r_eff / np.sqrt(model.n)))
    return r_eff, r_err


def table_mean_rows(models):
    """Tables 1 and 2 for every model, judged here and only here (a run's own Table rows are
    info): the mean over its realisations, with the pooled realisation scatter in our error
    (over sqrt(n)); a model run once carries the pooled scatter of one run. The combined error
    adds the paper's printed error, ours, and the paper's own reproducibility (PAPER_SCATTER)
    in quadrature."""
    rows = []
    for check, _, prefix in READINGS:
        scatter, _ = radius_scatter(models, check)
        for m in models:
            r_eff, r_err = mean_radius(m, check, scatter)
            for row in table_rows_of(m.params):
                realisations = (f"mean of {m.n} realisations" if m.n > 1
                                else "one realisation")
                where = (f"Tittley+2001 Table {row.table}, Mach {row.mach_label}, "
                         f"x{row.factor}; {realisations}")
                for name, h in TABLE_COLUMNS:
                    scale = 1.0 if h is None else m.mean(h)
                    value, error = (row.r_eff_mpc_read if h is None
                                    else getattr(row, f"r_eff_over_{h}"))
                    note = f"; {row.r_eff_error_note}" if h is None else ""
                    full = (f"{name} vs Table {row.table}, Mach {row.mach_label}, "
                            f"x{row.factor}")
                    tolerance = float(np.sqrt(error ** 2 + (r_err / scale) ** 2
                                              + (PAPER_SCATTER[name] * value) ** 2))
                    if prefix:
                        rows.append(alternative(full, r_eff / scale, value, tolerance, "",
                                                where + note))
                    else:
                        rows.append(checks.absolute(full, r_eff / scale, value, tolerance, "",
                                                    where + "; printed a0; combined error "
                                                    "(the paper's, ours, and the paper's own "
                                                    f"reproducibility {PAPER_SCATTER[name]:.0%})"
                                                    + note))
    return rows


def density_exponent(radii_mpc, errors_mpc, factors, velocity_kms, temperature_k, a0):
    """Exponent of the drag F_D(R_eff, V) (eq. 1) against rho_hot = factor x 2e-28 g/cm^3: the
    least-squares slope of ln F against ln rho, its error from the R_eff errors propagated
    linearly (d ln F / d ln R by a centred difference)."""
    rho = paper.HOT_DENSITY.value * np.asarray(factors, dtype=float)
    radii = np.asarray(radii_mpc, dtype=float) * drag_law.MEGAPARSEC
    v = velocity_kms * 1e5

    def log_force(scale):
        return np.log([drag_law.drag_force(r * scale, v, d, temperature_k, particle_diameter=a0)
                       for r, d in zip(radii, rho)])

    derivative = (log_force(1.001) - log_force(1.0 / 1.001)) / (2.0 * np.log(1.001))
    relative = np.asarray(errors_mpc, dtype=float) / np.asarray(radii_mpc, dtype=float)
    return stats.linear_slope_with_error(np.log(rho), log_force(1.0), relative, derivative)


def density_exponent_rows(models, params_class, axes):
    """Set 3's exponent of drag against rho_hot (x1, x2, x5 at fixed particle mass) per Mach
    number and symmetrisation: arithmetic against the paper's "~1/3" and against what its own
    Table 2 gives by the same computation; geometric against the paper's predicted 2/3."""
    rows = []
    families = {}
    for m in models:
        label = runs.mach_label(m.params)
        if (label and m["number_density_factor"] == 1 and runs.defaults_except(
                m.params, params_class, ("velocity_kms", "temperature_k", "mass_density_factor",
                                         "symmetrisation"), axes)):
            families.setdefault((m["symmetrisation"], label), {})[m["mass_density_factor"]] = m
    for (symmetrisation, label), family in sorted(families.items()):
        factors = sorted(family)
        if len(factors) < 2:
            continue
        first = family[factors[0]]
        listed = ", ".join(f"x{f}" for f in factors)
        for check, a0, prefix in READINGS:
            scatter, _ = radius_scatter(list(family.values()), check)
            radii, errors = zip(*(mean_radius(family[f], check, scatter) for f in factors))
            ours, our_error = density_exponent(radii, errors, factors, first["velocity_kms"],
                                               first["temperature_k"], a0)
            name = (f"set 3 ({symmetrisation}): exponent of drag vs rho_hot, Mach {label} "
                    f"({listed})")
            judge = (checks.absolute if not prefix else
                     lambda n, *a: alternative(n, *a))
            if symmetrisation == "geometric":
                rows.append(judge(name + ", vs the paper's predicted 2/3", ours,
                                  paper.DRAG_DENSITY_EXPONENT_GEOMETRIC.value,
                                  DENSITY_EXPONENT_TOLERANCE if not prefix else our_error, "",
                                  f"Tittley+2001 {paper.DRAG_DENSITY_EXPONENT_GEOMETRIC.citation}"
                                  " (predicted, never run); open question"))
                continue
            if symmetrisation != "arithmetic":
                rows.append(checks.info(prefix + name, ours, "", "no paper value", our_error))
                continue
            rows.append(judge(name + ", vs the paper's ~1/3", ours,
                              paper.DRAG_DENSITY_EXPONENT_ARITHMETIC.value,
                              DENSITY_EXPONENT_TOLERANCE if not prefix else our_error, "",
                              f"Tittley+2001 {paper.DRAG_DENSITY_EXPONENT_ARITHMETIC.citation}"))
            table = [paper.table_row(2, label, f) for f in factors]
            theirs, their_error = density_exponent(
                [t.r_eff_mpc_read[0] for t in table], [t.r_eff_mpc_read[1] for t in table],
                factors, first["velocity_kms"], first["temperature_k"], a0)
            rows.append(judge(name + ", vs the paper's Table 2 by the same computation", ours,
                              theirs, float(np.hypot(our_error, their_error)), "",
                              "Tittley+2001 Table 2 R_eff through eq. 1, its R_eff errors read "
                              f"as +- {paper.TABLE2_R_EFF_ERROR_READ:g} Mpc; combined error"))
    return rows


def remora_and_shell_rows(models):
    """Sec. 5.2.1 and Fig. 6 for the x1 models (the runs Figs. 4-6 show), over their
    realisations: remoras against 44 at Mach 1/3 and none at Mach 1 and 2 (judged only when the
    criterion finds remoras at Mach 1/3, else it cannot tell the regimes apart), and at Mach 1/3
    the stacked correlation shell (its radius judged only when the shell is real)."""
    x1 = {runs.mach_label(m.params): m for m in models
          if m["number_density_factor"] == 1 and m["mass_density_factor"] == 1}
    rows = []
    third = x1.get("1/3")
    found = third is not None and third.mean("remoras") > REMORA_NONE_LIMIT
    for label, expected in (("1/3", paper.REMORAS_MACH_THIRD), ("1", paper.REMORAS_MACH_1),
                            ("2", paper.REMORAS_MACH_2)):
        m = x1.get(label)
        if m is None:
            continue
        where = f"Tittley+2001 {expected.citation}, Mach {label}"
        rows.append(checks.info(f"remoras at Mach {label}: instantaneous count (one sample)",
                                m.mean("hot particles captured at the last sample"),
                                "particles", f"{where}; mean of {m.n}"))
        if expected.value > 0:
            rows.append(remora_count_row(
                f"remoras at Mach {label}: log10 of the count (factor {REMORA_COUNT_FACTOR:g})",
                m, where))
        elif found:
            rows.append(checks.upper_bound(f"remoras at Mach {label} ('none')", m.mean("remoras"),
                                           REMORA_NONE_LIMIT, "particles",
                                           f"{where}; mean of {m.n}"))
        else:
            rows.append(checks.info(f"remoras at Mach {label} ('none')", m.mean("remoras"),
                                    "particles", f"{where}; mean of {m.n}; not judged: the "
                                    "criterion finds none at Mach 1/3 either"))
    if third is None:
        return rows
    where = f"stacked over each run's remora window; mean of {third.n}"
    peaks = third.values("correlation shell: 1 + xi at the peak")
    log_peak = float(np.mean(np.log10(peaks)))
    overabundance = checks.absolute(
        "correlation shell at Mach 1/3: log10 of the overabundance", log_peak,
        np.log10(paper.SHELL_OVERABUNDANCE.value), SHELL_LOG_OVERABUNDANCE_TOLERANCE, "",
        f"Tittley+2001 {paper.SHELL_OVERABUNDANCE.citation}; {where}")
    rows.append(overabundance)
    errors = third.errors("correlation shell: 1 + xi at the peak")
    rows.append(checks.info("correlation shell at Mach 1/3: excess over its block error",
                            float(np.mean((peaks - 1.0) / errors)), "standard errors",
                            f"(1 + xi - 1) / block error at the peak; {where}"))
    rows.append(checks.info("correlation shell at Mach 1/3: a shell of the paper's height in "
                            "block errors", float(np.mean(
                                (paper.SHELL_OVERABUNDANCE.value - 1.0) / errors)),
                            "standard errors", "(100 - 1) / the stacked peak's block error: "
                            "how far above noise the paper's shell would stand here"))
    radius = third.mean("correlation shell: radius / 2 h_ij")
    cite = (f"Tittley+2001 {paper.SHELL_RADIUS.citation}: 'just beyond 2h_ij' (the printed 70 "
            f"kpc is h_ij: {third.mean('correlation shell: radius'):.0f} kpc here); {where}")
    name = "correlation shell at Mach 1/3: radius / 2 h_ij"
    rows.append(checks.relative(name, radius, 1.0, SHELL_POSITION_TOLERANCE, "", cite)
                if overabundance.passed else
                checks.info(name, radius, "", cite + "; not judged: no shell"))
    rows.append(checks.info("correlation shell at Mach 1/3: width",
                            third.mean("correlation shell: width"), "kpc",
                            f"Tittley+2001 {paper.SHELL_WIDTH.citation}: 10 kpc; not judged "
                            f"(4 kpc bins); {where}", expected=paper.SHELL_WIDTH.value))
    return rows


def paper_rows(models, params_class, axes):
    """Every paper row of the decelerating models at one setting of the ablation axes."""
    mine = paper_models(models, params_class, axes)
    rows = []
    scatter, dof = radius_scatter(mine, "R_eff")
    if dof:
        rows.append(checks.info("realisation scatter of one fitted R_eff (relative)", scatter,
                                "", f"std over glass/clump seeds, pooled, {dof} degrees of "
                                "freedom; added to the table rows"))
    rows += table_mean_rows(mine)
    rows += density_exponent_rows(models, params_class, axes)
    rows += remora_and_shell_rows(mine)
    return rows
