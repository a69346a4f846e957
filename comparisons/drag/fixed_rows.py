"""Checks across the fixed-velocity cases (drag_fixed): eq. 4 over set 1, set 5's drags and
their order, set 6, and the fixed-velocity remoras; each under the printed reading (judged) and
the alternative reading (info rows, run_checks.ALTERNATIVE). Keyed on parameters (runs).
"""

import numpy as np

from reference import tittley2001 as paper
from spf.symmetrisation import SYMMETRISATIONS

from ..common import checks
from . import runs
from . import setup
from . import stats
from .run_checks import ALTERNATIVE, alternative

SET5_DRAG_RELATIVE_TOLERANCE = 0.3  # paper drags carry no error; its R_eff errors (5-10 %,
# Table 1) imply 10-20 % on a drag, plus our realisation scatter: 30 % stated up front
RATIO_RELATIVE_TOLERANCE = 0.2  # ratios of two such drags: their rounding (2.33 vs 2.4) and ours
ORDER_SIGNIFICANCE = 2.0  # a step in the symmetrisation order counts when it exceeds two
# standard errors of the difference (~98 % one-sided); a weaker difference is not a measured order
OUTSIDE_SIGNIFICANCE = 1.0  # "between": not outside the interval by more than one standard error
REMORA_COUNT_FACTOR = 2.0  # the paper gives neither an error nor its criterion: a count within a
# factor 2 of 44 (22-88) shows the same shell
REMORA_NONE_LIMIT = 2  # "none": up to 2 hot particles co-moving by chance are not a shell
VELOCITY_EXPONENT_RANGES = ((0.09, 0.6), (0.9, 2.1))  # subsonic (Mach 0.1-0.5), and Mach 1-2
PLATEAU_RANGE = (0.09, 0.21)  # Mach 0.1-0.2: the paper's open question (sec. 6)
SET5_PAPER = {"kernel": paper.SET5_DRAG_KERNEL, "arithmetic": paper.SET5_DRAG_ARITHMETIC,
              "harmonic": paper.SET5_DRAG_HARMONIC}
MEDIUM = {setup.PRIMARY_T: "", setup.ALTERNATIVE_T: ALTERNATIVE}  # set 5/6 medium -> row prefix


def _free(*keys):
    return ("velocity_kms", "temperature_k", *keys)


def set1_models(models, params_class, axes):
    """Set 1: arithmetic, the paper's clump, any speed and medium."""
    return [m for m in models if m["symmetrisation"] == "arithmetic"
            and runs.defaults_except(m.params, params_class, _free(), axes)]


def set5_models(models, params_class, axes):
    """{T: {symmetrisation: model}} at Mach 1."""
    out = {}
    for m in models:
        if runs.at_mach(m.params, 1.0) and runs.defaults_except(
                m.params, params_class, _free("symmetrisation"), axes):
            out.setdefault(m["temperature_k"], {})[m["symmetrisation"]] = m
    return out


def set6_models(models, params_class, axes):
    """{T: {"compact": model, "extended": model}} at Mach 1/3."""
    out = {}
    for m in models:
        if not runs.at_mach(m.params, 1.0 / 3.0) or m["symmetrisation"] != "arithmetic":
            continue
        if runs.defaults_except(m.params, params_class, _free(), axes):
            out.setdefault(m["temperature_k"], {})["compact"] = m
        elif (m["clump_repulsion_kpc"] > 0 and runs.defaults_except(
                m.params, params_class, _free("clump_repulsion_kpc"), axes)):
            out.setdefault(m["temperature_k"], {})["extended"] = m
    return out


def drag_scatter(set5):
    """(pooled relative scatter of one drag, dof, rms relative block error) over set 5."""
    groups = [m.values("drag") for variants in set5.values() for m in variants.values()]
    scatter, dof = stats.pooled_relative_scatter(groups)
    block = [m.errors("drag") / m.values("drag") for variants in set5.values()
             for m in variants.values() if m.n > 1]
    rms = float(np.sqrt(np.mean(np.square(np.concatenate(block))))) if block else float("nan")
    return scatter, dof, rms


def set1_points(models, excess, printed=True):
    """(mach, R_eff/h_ij, error, T) per set-1 model (realisations averaged); the realisation
    excess scatter (relative, on a drag) added through the run's own d ln R_eff / d ln F."""
    check = "R_eff" if printed else ALTERNATIVE + "R_eff"
    points = []
    for m in models:
        r_eff, r_err = m.mean(check), float(np.sqrt(np.mean(m.errors(check) ** 2)))
        drag, drag_err = m.mean("drag"), float(np.sqrt(np.mean(m.errors("drag") ** 2)))
        if np.isfinite(excess) and drag_err > 0:
            slope = (r_err / r_eff) / (drag_err / drag)
            r_err = float(np.hypot(r_err, excess * slope * r_eff))
        r_err /= np.sqrt(m.n)
        h_ij = m.mean("h_ij")
        points.append((runs.mach(m.params), r_eff / h_ij, r_err / h_ij, m["temperature_k"]))
    return np.array(points).reshape(-1, 4)


def fit_eq4(points):
    """R_eff/h_ij = a M^-1/2 over the paper's eq. 4 range: (a, error)."""
    lo, hi = paper.EQ4_MACH_RANGE
    use = (points[:, 0] >= lo * 0.99) & (points[:, 0] <= hi * 1.01)
    return stats.fit_power_law_coefficient(points[use, 0], points[use, 1], points[use, 2], -0.5)


def set1_rows(models, excess):
    rows = []
    if not models:
        return rows
    for printed in (True, False):
        points = set1_points(models, excess, printed)
        a, a_err = fit_eq4(points)
        if not np.isfinite(a_err):
            break  # fewer than two set-1 models in eq. 4's range: no fit
        name = "set 1: coefficient a of R_eff/h_ij = a M^-1/2"
        error = float(np.hypot(a_err, paper.EQ4_COEFFICIENT.error))
        where = "Tittley+2001 eq. 4 (2.4 +- 0.2); combined error"
        rows.append(checks.absolute(name, a, paper.EQ4_COEFFICIENT.value, error, "",
                                    where + "; printed a0") if printed
                    else alternative(name, a, paper.EQ4_COEFFICIENT.value, error, "", where))
    points = set1_points(models, excess)
    for temperature in sorted(set(points[:, 3])):
        mine = points[(points[:, 3] == temperature) & (points[:, 0] >= PLATEAU_RANGE[0])
                      & (points[:, 0] <= PLATEAU_RANGE[1])]
        for mach, ratio, error, _ in mine:
            rows.append(checks.info(
                f"open question (plateau below Mach 0.2?): R_eff/h_ij at Mach {mach:.2g}, "
                f"T = {temperature:.0e} K", ratio, "", "Tittley+2001 sec. 6: 'the ratio may "
                f"plateau ... this behavior was not verified'; eq. 4 gives "
                f"{paper.eq4_r_eff_over_h_ij(mach)[0]:.2f}", error))
        if len(mine) >= 3:
            slope, slope_err = stats.log_log_slope(mine[:, 0], mine[:, 1], mine[:, 2] / mine[:, 1])
            rows.append(checks.info(
                f"open question: d ln(R_eff/h_ij) / d ln M over Mach "
                f"{mine[:, 0].min():.2g}-{mine[:, 0].max():.2g}, T = {temperature:.0e} K",
                slope, "", "eq. 4: -0.5; a plateau: 0", slope_err))
    rows += _velocity_exponent_rows(models, excess)
    return rows


def _velocity_exponent_rows(models, excess):
    """Beyond the paper: n of F ~ V^n per medium, subsonic and Mach 1-2 (a fixed-area quadratic
    drag law has n = 2); at least three drags per fit."""
    rows = []
    for temperature in sorted({m["temperature_k"] for m in models}):
        points = np.array([(runs.mach(m.params), m["velocity_kms"], m.mean("drag"),
                            float(np.hypot(np.sqrt(np.mean(m.errors("drag") ** 2)) / m.mean("drag"),
                                           excess if np.isfinite(excess) else 0.0)) / np.sqrt(m.n))
                           for m in models if m["temperature_k"] == temperature])
        for lo, hi in VELOCITY_EXPONENT_RANGES:
            use = (points[:, 0] > lo) & (points[:, 0] < hi)
            slope, error = stats.log_log_slope(points[use, 1], points[use, 2], points[use, 3])
            if np.isfinite(slope):
                machs = ", ".join(f"{m:.2g}" for m in sorted(points[use, 0]))
                rows.append(checks.info(
                    f"beyond the paper: n of F ~ V^n, Mach {machs}, T = {temperature:.0e} K",
                    slope, "", "weighted least squares over the set-1 drags", error))
    return rows


def set5_rows(variants, scatter, prefix=""):
    """Set 5 drags against the paper's, their ratios, the order and the geometric mean's place.
    ``prefix`` "" judges (the printed reading's medium), ALTERNATIVE makes info rows."""
    means = {name: stats.realisation_mean(m.values("drag"), m.errors("drag"), scatter)
             for name, m in sorted(variants.items(),
                                   key=lambda item: list(SYMMETRISATIONS).index(item[0]))}
    label = f"{prefix}set 5 (T = {next(iter(variants.values()))['temperature_k']:.0e} K)"
    rows = [checks.info(f"{label} drag, {name}: mean of {n}", mean, "dyne",
                        f"realisations (glass and clump seeds); error: scatter {spread:.2g} / "
                        f"sqrt({n})", error)
            for name, (mean, error, n, spread) in means.items()]

    def sigmas(top, bottom):
        return stats.significance(means[top][0], means[top][1], means[bottom][0],
                                  means[bottom][1])

    def verdict(name, measured, expected, tolerance, units, where, kind):
        if prefix:
            error = tolerance * abs(expected) if kind == "relative" else tolerance
            return alternative(name.removeprefix(prefix), measured, expected, error, units,
                               where + ("; paper's allowance as its error" if kind == "relative"
                                        else ""))
        return checks.Check(name, float(measured), float(expected), tolerance, units, where,
                            kind)

    for top, bottom in (("kernel", "arithmetic"), ("arithmetic", "geometric"),
                        ("geometric", "harmonic"), ("arithmetic", "harmonic")):
        if {top, bottom} <= set(means):
            rows.append(checks.info(f"{label}: (F_{top} - F_{bottom}) / its standard error",
                                    sigmas(top, bottom), "", "significance of the order"))
    for name, value in SET5_PAPER.items():
        if name in means:
            rows.append(verdict(f"{label} drag, {name}", means[name][0], value.value,
                                SET5_DRAG_RELATIVE_TOLERANCE, "dyne",
                                f"Tittley+2001 {value.citation}", "relative"))
    for top, bottom, value in (("kernel", "harmonic", paper.SET5_RATIO_KERNEL_TO_HARMONIC),
                               ("kernel", "arithmetic", paper.SET5_RATIO_KERNEL_TO_ARITHMETIC)):
        if {top, bottom} <= set(means):
            rows.append(verdict(f"{label} drag ratio {top} / {bottom}",
                                means[top][0] / means[bottom][0], value.value,
                                RATIO_RELATIVE_TOLERANCE, "", value.citation, "relative"))
    if {"arithmetic", "harmonic", "geometric"} <= set(means):
        name = (f"{label}: geometric drag between harmonic and arithmetic (not outside by > "
                f"{OUTSIDE_SIGNIFICANCE:g} standard error)")
        inside = (sigmas("arithmetic", "geometric") > -OUTSIDE_SIGNIFICANCE
                  and sigmas("geometric", "harmonic") > -OUTSIDE_SIGNIFICANCE)
        where = "Tittley+2001 sec. 6 (predicted, never run)"
        if sigmas("arithmetic", "harmonic") > ORDER_SIGNIFICANCE and not prefix:
            rows.append(checks.Check(name, float(inside), 1.0, 1.0, "bool", where, "lower_bound"))
        else:
            rows.append(checks.info(name, float(inside), "bool", where + "; not judged: "
                                    + ("alternative reading" if prefix else
                                       "arithmetic and harmonic are not resolved")))
    if {"kernel", "arithmetic", "harmonic"} <= set(means):
        ordered = (sigmas("kernel", "arithmetic") > ORDER_SIGNIFICANCE
                   and sigmas("arithmetic", "harmonic") > ORDER_SIGNIFICANCE)
        runs_text = ", ".join(f"{name} x{n}" for name, (_, _, n, _) in means.items())
        rows.append(verdict(f"{label}: order kernel > arithmetic > harmonic (each step > "
                            f"{ORDER_SIGNIFICANCE:g} standard errors)", float(ordered), 1.0, 1.0,
                            "bool", f"Tittley+2001 sec. 5.1.4; runs: {runs_text}",
                            "lower_bound"))
    return rows


def set6_rows(pair, scatter, prefix=""):
    """Set 6 (sec. 5.2.2): the compact and extended drags against 6.0e35 and 4.2e35 dyne (30 %,
    as set 5's), their ratio, and the cross-section ratio against 1.6."""
    compact, extended = pair["compact"], pair["extended"]
    label = f"{prefix}set 6 (T = {compact['temperature_k']:.0e} K)"
    rows = []

    def add(name, measured, value, tolerance, units, where):
        if prefix:
            rows.append(alternative(name.removeprefix(prefix), measured, value,
                                    tolerance * abs(value), units,
                                    where + "; paper's allowance as its error"))
        else:
            rows.append(checks.relative(name, measured, value, tolerance, units, where))

    for kind, model, value in (("compact", compact, paper.SET6_DRAG_COMPACT),
                               ("extended", extended, paper.SET6_DRAG_EXTENDED)):
        add(f"{label} drag, {kind}", model.mean("drag"), value.value,
            SET5_DRAG_RELATIVE_TOLERANCE, "dyne", f"{value.citation}; mean of {model.n}")
    add(f"{label} drag ratio compact / extended", compact.mean("drag") / extended.mean("drag"),
        paper.SET6_DRAG_COMPACT.value / paper.SET6_DRAG_EXTENDED.value, RATIO_RELATIVE_TOLERANCE,
        "", paper.SET6_DRAG_COMPACT.citation)
    add(f"{label} cross-section ratio extended / compact",
        extended.mean("cross-section") / compact.mean("cross-section"),
        paper.SET6_CROSS_SECTION_RATIO.value, RATIO_RELATIVE_TOLERANCE, "",
        paper.SET6_CROSS_SECTION_RATIO.citation)
    return rows


def remora_count_row(name, model, where):
    """log10 of the mean remora count against log10 44 within a factor REMORA_COUNT_FACTOR; the
    tolerance column holds that factor's log, the reference the realisations' spread."""
    counts = model.values("remoras")
    mean = float(np.mean(counts))
    spread = (f"; counts {', '.join(f'{c:.0f}' for c in counts)}" if model.n > 1 else "")
    log_mean = np.log10(mean) if mean > 0 else (-np.inf if mean == 0 else float("nan"))
    return checks.absolute(name, log_mean,
                           np.log10(paper.REMORAS_MACH_THIRD.value),
                           np.log10(REMORA_COUNT_FACTOR), "",
                           f"{where}; mean of {model.n}{spread}")


def fixed_remora_rows(models):
    """Sec. 5.2.1: 'remoras are also found about the subsonic clumps, which are not permitted to
    decelerate'; the paper counts 44 only in its decelerating Mach 1/3 run, so that count is the
    scale the fixed-velocity Mach 1/3 models are judged against (in each medium: the count is a
    function of the Mach number, sec. 5.1.1). Other Mach numbers: info."""
    rows = []
    for m in sorted(models, key=lambda m: (m["temperature_k"], runs.mach(m.params))):
        mach = runs.mach(m.params)
        name = f"remoras at Mach {mach:.2g} (fixed velocity, T = {m['temperature_k']:.0e} K)"
        if runs.at_mach(m.params, 1.0 / 3.0):
            rows.append(remora_count_row(
                name + f": log10 of the count (factor {REMORA_COUNT_FACTOR:g} of 44)", m,
                f"Tittley+2001 {paper.REMORAS_MACH_THIRD.citation} (44 in the decelerating "
                "run) and 'also found about the subsonic clumps' (fixed velocity)"))
        else:
            rows.append(checks.info(name, m.mean("remoras"), "particles",
                                    f"mean of {m.n}; the paper gives no count",
                                    float(np.std(m.values("remoras")))))
    return rows


def paper_rows(models, params_class, axes):
    """Every paper row of the fixed-velocity models at one setting of the ablation axes."""
    set5 = set5_models(models, params_class, axes)
    scatter, dof, block = drag_scatter(set5)
    excess = stats.excess_scatter(scatter, block)
    rows = []
    if dof:
        rows.append(checks.info("realisation scatter of one drag (relative)", scatter, "",
                                f"std of set 5 drags over glass/clump seeds, pooled, {dof} "
                                f"degrees of freedom; their rms block error is {block:.3f}"))
        rows.append(checks.info("realisation scatter beyond the block error (relative)", excess,
                                "", "sqrt(scatter^2 - block^2); added to every set 1 point"))
    set1 = set1_models(models, params_class, axes)
    rows += set1_rows(set1, excess)
    for temperature, variants in sorted(set5.items()):
        rows += set5_rows(variants, scatter, MEDIUM.get(temperature, ALTERNATIVE))
    for temperature, pair in sorted(set6_models(models, params_class, axes).items()):
        if {"compact", "extended"} <= set(pair):
            rows += set6_rows(pair, scatter, MEDIUM.get(temperature, ALTERNATIVE))
    rows += fixed_remora_rows(set1)
    return rows
