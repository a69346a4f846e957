"""Checks across the cases of the drag suite's full tier (called by spf verify), and Figure 2.

Inputs are the per-case summaries spf verify collects: each holds its case name and its check
rows (measured values by check name), so nothing is re-run.
"""

from dataclasses import replace as dataclass_replace

import numpy as np
from scipy.optimize import curve_fit

from reference import tittley2001 as paper

from ..common import checks

SET5_DRAG_RELATIVE_TOLERANCE = 0.3  # paper drags carry no error; its R_eff errors (5-10 %,
# Table 1) imply 10-20 % on a drag, plus our realisation scatter: 30 % stated up front
RATIO_RELATIVE_TOLERANCE = 0.2  # ratios of two such drags: their rounding (2.33 vs 2.4) and ours
ORDER_SIGNIFICANCE = 2.0  # a step in the symmetrisation order counts when it exceeds two
# standard errors of the difference (~98 % one-sided); a weaker difference is not a measured order
OUTSIDE_SIGNIFICANCE = 1.0  # "between": not outside the interval by more than one standard error
REMORA_COUNT_FACTOR = 2.0  # the paper gives neither an error nor its capture criterion: a count
# within a factor 2 of 44 (22-88) shows the same shell
REMORA_NONE_LIMIT = 2  # "none": up to 2 hot particles co-moving by chance are not a shell
SHELL_POSITION_TOLERANCE = 0.25  # "just beyond 2 h_ij"; the paper's own figures put 2 h_ij at
# 70-137 kpc (reference tittley2001 SHELL_RADIUS)
SHELL_LOG_OVERABUNDANCE_TOLERANCE = 0.5  # "2 orders of magnitude": within a factor ~3 of 100
DENSITY_EXPONENT_TOLERANCE = 0.15  # the paper writes "~1/3"; 0.15 absolute separates 1/3 from 2/3


def measured(summary, check):
    for row in summary["checks"]:
        if row["check"] == check:
            return row["measured"], row["tolerance"]
    return float("nan"), float("nan")


def by_case(summaries, prefix):
    return {s["case"]: s for s in summaries if s["case"].startswith(prefix)}


SET5_VARIANTS = ("kernel", "arithmetic", "harmonic", "geometric")


def realisation_seed(case):
    """0 for a case run on the default glass and clump, k for a case named "... seed=k"."""
    last = case.split()[-1]
    return int(last[len("seed="):]) if last.startswith("seed=") else 0


def set5_drags(summaries):
    """{T_hot: {variant: [(seed, drag, block error), ...]}} over every set 5 case."""
    drags = {}
    for case, s in sorted(by_case(summaries, "set5").items(),
                          key=lambda item: realisation_seed(item[0])):
        variant = next(word for word in case.split() if word in SET5_VARIANTS)
        temperature = measured(s, "T_hot")[0]
        drag, error = measured(s, "drag")
        drags.setdefault(temperature, {}).setdefault(variant, []).append(
            (realisation_seed(case), drag, error))
    return drags


def realisation_mean(runs, pooled_scatter=float("nan")):
    """(mean drag, its error, n, scatter of one run). The scatter of one run is the pooled
    relative realisation scatter times the mean when there is one (it has many more degrees of
    freedom than one model's few seeds), else the run's block error; the mean's error is the
    scatter over sqrt(n)."""
    drags = np.array([drag for _, drag, _ in runs])
    mean = float(drags.mean())
    if np.isfinite(pooled_scatter):
        scatter = pooled_scatter * mean
    else:
        scatter = float(np.sqrt(np.mean(np.square([error for _, _, error in runs]))))
    return mean, scatter / np.sqrt(len(drags)), len(drags), scatter


def pooled_relative_scatter(summaries):
    """(relative standard deviation of one drag, degrees of freedom, rms relative block error
    of the same runs), pooled over every set 5 model that has more than one realisation;
    (nan, 0, nan) when none has. The scatter contains the block (time-average) noise; what the
    realisations add beyond it is excess_scatter()."""
    squares, dof, block = 0.0, 0, []
    for variants in set5_drags(summaries).values():
        for runs in variants.values():
            if len(runs) > 1:
                drags = np.array([drag for _, drag, _ in runs])
                squares += float(np.sum((drags / drags.mean() - 1.0) ** 2))
                dof += len(drags) - 1
                block += [error / drag for _, drag, error in runs]
    if not dof:
        return float("nan"), 0, float("nan")
    return float(np.sqrt(squares / dof)), dof, float(np.sqrt(np.mean(np.square(block))))


def excess_scatter(scatter, block):
    """The part of a realisation scatter beyond the block noise it already holds (relative):
    sqrt(max(0, scatter^2 - block^2)); nan when there are no realisations."""
    if not np.isfinite(scatter):
        return float("nan")
    return float(np.sqrt(max(0.0, scatter ** 2 - block ** 2)))


def set1_points(summaries, printed_a0=False, drag_scatter=float("nan")):
    """(mach, R_eff/h_ij, error, T) for every set 1 case; with ``printed_a0`` R_eff is the
    printed-a0 inversion, given the relative error of the self-consistent one. A finite
    ``drag_scatter`` (relative realisation scatter of one drag beyond its block error, see
    excess_scatter) is added to each point's error, carried through the drag law by the run's
    own d ln R_eff / d ln F."""
    points = []
    for s in by_case(summaries, "set1").values():
        mach, _ = measured(s, "Mach")
        r_eff, r_err = measured(s, "R_eff")
        drag, drag_err = measured(s, "drag")
        if np.isfinite(drag_scatter) and drag_err > 0:
            slope = (r_err / r_eff) / (drag_err / drag)
            r_err = float(np.hypot(r_err, drag_scatter * slope * r_eff))
        if printed_a0:
            r_printed, _ = measured(s, "R_eff (printed a0)")
            r_eff, r_err = r_printed, r_err * r_printed / r_eff
        h_ij, _ = measured(s, "h_ij")
        temperature, _ = measured(s, "T_hot")
        points.append((mach, r_eff / h_ij, r_err / h_ij, temperature))
    return np.array(points).reshape(-1, 4)


def fit_eq4(points):
    """Fit R_eff/h_ij = a M^-1/2 over 0.2 <= M <= 2 (the paper's eq. 4 range): (a, error), the
    error from the points' absolute errors, scaled up when the fit's reduced chi^2 exceeds 1."""
    lo, hi = paper.EQ4_MACH_RANGE
    use = (points[:, 0] >= lo * 0.99) & (points[:, 0] <= hi * 1.01)
    if use.sum() < 2:
        return float("nan"), float("nan")
    mach, ratio, error = points[use, 0], points[use, 1], points[use, 2]
    sigma = np.where(error > 0, error, np.nan)
    sigma = np.where(np.isfinite(sigma), sigma, np.nanmax(np.r_[sigma, 1e-3]))
    model = lambda m, a: a * m ** -0.5  # noqa: E731
    best, cov = curve_fit(model, mach, ratio, p0=[2.0], sigma=sigma, absolute_sigma=True)
    # the points' errors are absolute; if the model misfits them (reduced chi^2 > 1) the error
    # is scaled up by sqrt(chi^2 / dof), never down (the PDG scale factor)
    dof = max(int(use.sum()) - 1, 1)
    chi2 = float(np.sum(((ratio - model(mach, best[0])) / sigma) ** 2))
    return float(best[0]), float(np.sqrt(cov[0, 0]) * max(1.0, np.sqrt(chi2 / dof)))


def fixed_velocity_tier_checks(summaries):
    rows = []
    scatter, dof, block = pooled_relative_scatter(summaries)
    excess = excess_scatter(scatter, block)
    if dof:
        rows.append(checks.info("realisation scatter of one drag (relative)", scatter, "",
                                f"std of set 5 drags over glass/clump seeds, pooled, {dof} "
                                f"degrees of freedom; their rms block error is {block:.3f}"))
        rows.append(checks.info("realisation scatter beyond the block error (relative)", excess,
                                "", "sqrt(scatter^2 - block^2); added to every set 1 point"))
    points = set1_points(summaries, drag_scatter=excess)
    if len(points):
        a, a_err = fit_eq4(points)
        rows.append(checks.absolute("set 1: coefficient a of R_eff/h_ij = a M^-1/2", a,
                                    paper.EQ4_COEFFICIENT.value,
                                    float(np.hypot(a_err, paper.EQ4_COEFFICIENT.error)), "",
                                    "Tittley+2001 eq. 4 (2.4 +- 0.2); combined error"))
        printed = set1_points(summaries, printed_a0=True, drag_scatter=excess)
        a_p, a_p_err = fit_eq4(printed)
        rows.append(checks.absolute("set 1: coefficient a, printed a0 = 1e-9 cm", a_p,
                                    paper.EQ4_COEFFICIENT.value,
                                    float(np.hypot(a_p_err, paper.EQ4_COEFFICIENT.error)), "",
                                    "Tittley+2001 eq. 4; shown for the erratum"))
        slow = printed[printed[:, 0] < 0.15]
        for mach, ratio, error, temperature in slow:
            rows.append(checks.info(f"beyond the paper: R_eff/h_ij (printed a0) at Mach "
                                    f"{mach:.2g}, T = {temperature:.0e} K", ratio, "",
                                    "issue 5: plateau below Mach 0.2? eq. 4 gives "
                                    f"{2.4 * mach ** -0.5:.2f}", error))
    rows += _velocity_exponent_rows(summaries, excess)
    for temperature, variants in sorted(set5_drags(summaries).items()):
        rows += _set5_rows({name: realisation_mean(runs, scatter)
                            for name, runs in variants.items()},
                           f"set 5 (T = {temperature:.0e} K)")
    media = {}
    for case, summary in by_case(summaries, "set6").items():
        media.setdefault(measured(summary, "T_hot")[0], {})[case.split()[-1]] = summary
    for temperature, pair in sorted(media.items()):
        if {"compact", "extended"} <= set(pair):
            rows += _set6_rows(pair["compact"], pair["extended"],
                               f"set 6 (T = {temperature:.0e} K)")
    return rows


def _set6_rows(compact, extended, label):
    """Set 6 (sec. 5.2.2): the compact and the spread clump's drags against 6.0e35 and 4.2e35
    dyne (30 %, as set 5's), their ratio, and the cross-section ratio against 1.6."""
    rows = []
    for summary, value in ((compact, paper.SET6_DRAG_COMPACT),
                           (extended, paper.SET6_DRAG_EXTENDED)):
        rows.append(checks.relative(f"{label} drag, {summary['case'].split()[-1]}",
                                    measured(summary, "drag")[0], value.value,
                                    SET5_DRAG_RELATIVE_TOLERANCE, "dyne", value.citation))
    rows.append(checks.relative(
        f"{label} drag ratio compact / extended",
        measured(compact, "drag")[0] / measured(extended, "drag")[0],
        paper.SET6_DRAG_COMPACT.value / paper.SET6_DRAG_EXTENDED.value,
        RATIO_RELATIVE_TOLERANCE, "", paper.SET6_DRAG_COMPACT.citation))
    rows.append(checks.relative(
        f"{label} cross-section ratio extended / compact",
        measured(extended, "cross-section")[0] / measured(compact, "cross-section")[0],
        paper.SET6_CROSS_SECTION_RATIO.value, RATIO_RELATIVE_TOLERANCE, "",
        paper.SET6_CROSS_SECTION_RATIO.citation))
    return rows


VELOCITY_EXPONENT_RANGES = ((0.09, 0.6), (0.9, 2.1))  # subsonic (Mach 0.1-0.5), and Mach 1-2


def _velocity_exponent_rows(summaries, drag_scatter=float("nan")):
    """Beyond the paper: the exponent n of F ~ V^n over set 1, per medium, in the subsonic and
    the transonic-supersonic ranges (a quadratic drag law with a fixed area has n = 2). A
    weighted least-squares fit of ln F on ln V (weights: block errors, plus the realisation
    excess when known), with its error scaled up by sqrt(chi^2/dof) when above 1; at least
    three drags per fit."""
    rows = []
    runs = {}
    for s in by_case(summaries, "set1").values():
        drag, error = measured(s, "drag")
        relative = error / drag
        if np.isfinite(drag_scatter):
            relative = float(np.hypot(relative, drag_scatter))
        runs.setdefault(measured(s, "T_hot")[0], []).append(
            (measured(s, "Mach")[0], measured(s, "V")[0], drag, relative))
    for temperature, points in sorted(runs.items()):
        points = np.array(points)
        for lo, hi in VELOCITY_EXPONENT_RANGES:
            use = (points[:, 0] > lo) & (points[:, 0] < hi)
            if use.sum() < 3:
                continue
            x, y, sigma = np.log(points[use, 1]), np.log(points[use, 2]), points[use, 3]
            (slope, intercept), cov = np.polyfit(x, y, 1, w=1.0 / sigma, cov="unscaled")
            chi2 = float(np.sum(((y - slope * x - intercept) / sigma) ** 2))
            error = float(np.sqrt(cov[0, 0]) * max(1.0, np.sqrt(chi2 / (use.sum() - 2))))
            machs = ", ".join(f"{m:.2g}" for m in points[use, 0])
            rows.append(checks.info(
                f"beyond the paper: n of F ~ V^n, Mach {machs}, T = {temperature:.0e} K", slope,
                "", "weighted least squares over the set-1 drags", error))
    return rows


def _set5_rows(drags, label):
    """Set 5 drags against the paper's, their ratios, and the geometric mean's place. ``drags``
    maps a variant to ``realisation_mean``'s (mean, error, n, scatter)."""
    rows = []
    for name, (mean, error, n, scatter) in drags.items():
        if n > 1:
            rows.append(checks.info(f"{label} drag, {name}: mean of {n} realisations", mean,
                                    "dyne", "glass and clump seeds 0.."
                                    f"{n - 1}; error: pooled scatter {scatter:.2g} / sqrt({n})",
                                    error))

    def sigmas(top, bottom):
        """(F_top - F_bottom) in standard errors of the difference."""
        return (drags[top][0] - drags[bottom][0]) / float(np.hypot(drags[top][1],
                                                                   drags[bottom][1]))

    for top, bottom in zip(("kernel", "arithmetic", "geometric"),
                           ("arithmetic", "geometric", "harmonic")):
        if {top, bottom} <= set(drags):
            rows.append(checks.info(f"{label}: (F_{top} - F_{bottom}) / its standard error",
                                    sigmas(top, bottom), "", "significance of the order"))
    expected = {"kernel": paper.SET5_DRAG_KERNEL, "arithmetic": paper.SET5_DRAG_ARITHMETIC,
                "harmonic": paper.SET5_DRAG_HARMONIC}
    for name, value in expected.items():
        if name in drags:
            rows.append(checks.relative(f"{label} drag, {name}", drags[name][0], value.value,
                                        SET5_DRAG_RELATIVE_TOLERANCE, "dyne",
                                        f"Tittley+2001 {value.citation}"))
    for top, bottom, value in (("kernel", "harmonic", paper.SET5_RATIO_KERNEL_TO_HARMONIC),
                               ("kernel", "arithmetic", paper.SET5_RATIO_KERNEL_TO_ARITHMETIC)):
        if {top, bottom} <= set(drags):
            rows.append(checks.relative(f"{label} drag ratio {top} / {bottom}",
                                        drags[top][0] / drags[bottom][0], value.value,
                                        RATIO_RELATIVE_TOLERANCE, "", value.citation))
    runs = ", ".join(f"{name} x{n}" for name, (_, _, n, _) in drags.items())
    if {"arithmetic", "harmonic", "geometric"} <= set(drags):
        name = (f"{label}: geometric drag between harmonic and arithmetic (not outside by > "
                f"{OUTSIDE_SIGNIFICANCE:g} standard error)")
        inside = (sigmas("arithmetic", "geometric") > -OUTSIDE_SIGNIFICANCE
                  and sigmas("geometric", "harmonic") > -OUTSIDE_SIGNIFICANCE)
        where = "Tittley+2001 sec. 6 (predicted, never run)"
        if sigmas("arithmetic", "harmonic") > ORDER_SIGNIFICANCE:
            rows.append(checks.Check(name, float(inside), 1.0, 1.0, "bool", where, "lower_bound"))
        else:  # no interval to lie in: not a test
            rows.append(checks.info(name, float(inside), "bool", where + "; not judged: "
                                    "arithmetic and harmonic are not resolved"))
    if {"kernel", "arithmetic", "harmonic"} <= set(drags):
        ordered = (sigmas("kernel", "arithmetic") > ORDER_SIGNIFICANCE
                   and sigmas("arithmetic", "harmonic") > ORDER_SIGNIFICANCE)
        rows.append(checks.Check(f"{label}: order kernel > arithmetic > harmonic (each step > "
                                 f"{ORDER_SIGNIFICANCE:g} standard errors)", float(ordered), 1.0,
                                 1.0, "bool", f"Tittley+2001 sec. 5.1.4; runs: {runs}",
                                 "lower_bound"))
    return rows


def _table_rows_of(case):
    """The paper's Table rows a decelerating case compares with, from its name
    ("M=1 x1" -> both tables' x1 rows; "set2 M=1 n x2" -> Table 1; "set3 ... rho x5" -> 2)."""
    import re

    label = re.search(r"M=(\S+)", case).group(1)
    if case.startswith("set2"):
        return [paper.table_row(1, label, int(re.search(r"n x(\d)", case).group(1)))]
    if case.startswith("set3"):
        return [paper.table_row(2, label, int(re.search(r"rho x(\d)", case).group(1)))]
    return [paper.table_row(1, label, 1), paper.table_row(2, label, 1)]


def base_case(case):
    """The case name without its " seed=k" realisation suffix."""
    return case.rsplit(" seed=", 1)[0]


def realisation_groups(summaries):
    """{base case: [summary of each realisation]}, seed 0 first."""
    groups = {}
    for s in sorted(summaries, key=lambda s: realisation_seed(s["case"])):
        groups.setdefault(base_case(s["case"]), []).append(s)
    return groups


def pooled_radius_scatter(summaries, check="R_eff (printed a0)"):
    """(relative standard deviation of one fitted R_eff, degrees of freedom), pooled over the
    decelerating models run in more than one realisation; (nan, 0) when none was."""
    squares, dof = 0.0, 0
    for group in realisation_groups(summaries).values():
        if len(group) > 1:
            radii = np.array([measured(s, check)[0] for s in group])
            squares += float(np.sum((radii / radii.mean() - 1.0) ** 2))
            dof += len(radii) - 1
    return (float(np.sqrt(squares / dof)), dof) if dof else (float("nan"), 0)


def printed_a0_table_rows(summaries):
    """Tables 1 and 2 again with the printed a0 = 1e-9 cm (shown for the erratum), from the
    stored R_eff (printed a0) and smoothing lengths of each run. A model run in several
    realisations enters once, with its mean R_eff; our error is the fit's plus, when
    realisations exist, their pooled scatter (divided by sqrt(n) for a mean of n)."""
    rows = []
    scatter, _ = pooled_radius_scatter(summaries)
    for case, group in realisation_groups(summaries).items():
        s = group[0]
        radii = [measured(g, "R_eff (printed a0)") for g in group]
        r_eff = float(np.mean([r for r, _ in radii]))
        r_err = float(np.mean([e for _, e in radii]))
        if np.isfinite(scatter):
            r_err = float(np.hypot(r_err, scatter * r_eff / np.sqrt(len(group))))
        h = {name: measured(s, name)[0] for name in ("h_clump", "h_hot", "h_ij")}
        for row in _table_rows_of(case):
            where = (f"Tittley+2001 Table {row.table}, Mach {row.mach_label}, x{row.factor}; "
                     "printed a0, shown for the erratum"
                     + (f"; mean of {len(group)} realisations" if len(group) > 1 else ""))
            for name, key, scale in (("R_eff [Mpc]", "r_eff_mpc", 1.0),
                                     ("R_eff / h_clump", "r_eff_over_h_clump", h["h_clump"]),
                                     ("R_eff / h_hot", "r_eff_over_h_hot", h["h_hot"]),
                                     ("R_eff / h_ij", "r_eff_over_h_ij", h["h_ij"])):
                value, error = getattr(row, key)
                rows.append(dataclass_replace(checks.absolute(
                    f"{name} vs Table {row.table} (printed a0)", r_eff / scale, value,
                    float(np.hypot(error, r_err / scale)), "", where), case=case))
    return rows


def decelerating_tier_checks(summaries):
    """Tables 1-2 with the printed a0, and set 3's exponent of drag against rho_hot (paper: ~1/3
    for arithmetic averaging)."""
    rows = []
    scatter, dof = pooled_radius_scatter(summaries)
    if dof:
        rows.append(checks.info("realisation scatter of one fitted R_eff (printed a0, relative)",
                                scatter, "", f"std over glass/clump seeds of the x1 models, "
                                f"pooled, {dof} degrees of freedom; added to the table rows"))
    rows += printed_a0_table_rows(summaries)
    rows += _density_exponent_rows(summaries)
    rows += _remora_and_shell_rows(summaries)
    return rows


def _remora_and_shell_rows(summaries):
    """Sec. 5.2.1 and Fig. 6 for the x1 models (the runs the paper's Figs. 4-6 show), averaged
    over their realisations: remoras against 44 at Mach 1/3 and none at Mach 1 and 2 (judged
    only when the criterion finds remoras at Mach 1/3, else it cannot tell the regimes apart),
    and at Mach 1/3 the correlation shell (its radius judged only when the shell is real)."""
    groups = realisation_groups(summaries)
    expected = {"1/3": paper.REMORAS_MACH_THIRD, "1": paper.REMORAS_MACH_1,
                "2": paper.REMORAS_MACH_2}
    counts = {}
    for label in expected:
        group = groups.get(f"M={label} x1", [])
        values = [measured(g, "remoras")[0] for g in group]
        if group and all(np.isfinite(values)):
            counts[label] = (float(np.mean(values)), len(values))
        elif group:
            return [checks.info("remoras and shell", float("nan"), "", "not measured: the stored "
                                "x1 runs predate the remora rows (rerun them)")]
    rows = []
    third = counts.get("1/3")
    for label, (count, n) in counts.items():
        where = f"Tittley+2001 {expected[label].citation}, Mach {label}; mean of {n} realisations"
        if expected[label].value > 0:
            rows.append(checks.absolute(
                f"remoras at Mach {label}: log10 of the count (factor {REMORA_COUNT_FACTOR:g})",
                np.log10(count) if count > 0 else -np.inf, np.log10(expected[label].value),
                np.log10(REMORA_COUNT_FACTOR), "", where))
        elif third is not None and third[0] > REMORA_NONE_LIMIT:
            rows.append(checks.upper_bound(f"remoras at Mach {label} ('none')", count,
                                           REMORA_NONE_LIMIT, "particles", where))
        else:
            rows.append(checks.info(f"remoras at Mach {label} ('none')", count, "particles",
                                    where + "; not judged: the criterion finds none at Mach "
                                    "1/3 either"))
    group = groups.get("M=1/3 x1", [])
    peaks = [measured(g, "correlation shell: 1 + xi at the peak")[0] for g in group]
    if group and all(np.isfinite(peaks)):
        where = f"mean of {len(group)} realisations"
        log_peak = float(np.mean(np.log10(peaks)))
        overabundance = checks.absolute(
            "correlation shell at Mach 1/3: log10 of the overabundance", log_peak,
            np.log10(paper.SHELL_OVERABUNDANCE.value), SHELL_LOG_OVERABUNDANCE_TOLERANCE, "",
            f"Tittley+2001 {paper.SHELL_OVERABUNDANCE.citation}; {where}")
        radius = float(np.mean([measured(g, "correlation shell: radius / 2 h_ij")[0]
                                for g in group]))
        radius_kpc = float(np.mean([measured(g, "correlation shell: radius")[0] for g in group]))
        name = "correlation shell at Mach 1/3: radius / 2 h_ij"
        cite = (f"Tittley+2001 {paper.SHELL_RADIUS.citation}: 'just beyond 2h_ij' (the printed "
                f"70 kpc is h_ij: {radius_kpc:.0f} kpc here); {where}")
        rows.append(overabundance)
        if overabundance.passed:
            rows.append(checks.relative(name, radius, 1.0, SHELL_POSITION_TOLERANCE, "", cite))
        else:
            rows.append(checks.info(name, radius, "", cite + "; not judged: no shell"))
        rows.append(checks.info("correlation shell at Mach 1/3: width",
                                float(np.mean([measured(g, "correlation shell: width")[0]
                                               for g in group])), "kpc",
                                f"Tittley+2001 {paper.SHELL_WIDTH.citation}: 10 kpc; not judged "
                                f"(4 kpc bins); {where}", expected=paper.SHELL_WIDTH.value))
    return rows


def density_exponent(radii_mpc, errors_mpc, factors, velocity_kms, temperature_k, a0):
    """Exponent of the drag F_D(R_eff, V) (eq. 1) against rho_hot = factor x 2e-28 g/cm^3: the
    least-squares slope of ln F against ln rho, and its 1-sigma error from the R_eff errors,
    propagated linearly (d ln F / d ln R by a centred difference)."""
    from reference import drag as drag_law

    rho = paper.HOT_DENSITY.value * np.asarray(factors, dtype=float)
    radii = np.asarray(radii_mpc, dtype=float) * drag_law.MEGAPARSEC
    v = velocity_kms * 1e5

    def log_force(scale):
        return np.log([drag_law.drag_force(r * scale, v, d, temperature_k, particle_diameter=a0)
                       for r, d in zip(radii, rho)])

    x = np.log(rho)
    weights = (x - x.mean()) / np.sum((x - x.mean()) ** 2)
    slope = float(weights @ log_force(1.0))
    d_log_f = (log_force(1.001) - log_force(1.0 / 1.001)) / (2.0 * np.log(1.001))
    relative = np.asarray(errors_mpc, dtype=float) / np.asarray(radii_mpc, dtype=float)
    return slope, float(np.sqrt(np.sum((weights * d_log_f * relative) ** 2)))


def _density_exponent_rows(summaries):
    """Set 3's exponent of drag against rho_hot (x1, x2, x5 at fixed particle mass), from spf's
    fitted R_eff, against the paper's "~1/3" and against the exponent the paper's own Table 2
    gives by the same computation, for each a0."""
    from reference import drag as drag_law

    groups = realisation_groups(summaries)
    rows = []
    for label in ("1/3", "1", "2"):
        names = [(1, f"M={label} x1")] + [(f, f"set3 M={label} rho x{f}") for f in (2, 5)]
        names = [(factor, name) for factor, name in names if name in groups]
        if len(names) < 2:
            continue
        factors = [factor for factor, _ in names]
        first = groups[names[0][1]][0]
        v, temperature = measured(first, "V")[0], measured(first, "T_hot")[0]
        listed = ", ".join(f"x{factor}" for factor in factors)
        for check, a0, note in (("R_eff", drag_law.A0_ALTERNATIVE, "a0 = 1e-10 cm"),
                                ("R_eff (printed a0)", drag_law.A0_PRINTED, "printed a0")):
            scatter, _ = pooled_radius_scatter(summaries, check)
            radii, errors = [], []
            for _, name in names:
                group = groups[name]
                values = [measured(g, check) for g in group]
                r = float(np.mean([value for value, _ in values]))
                e = float(np.mean([error for _, error in values]))
                if np.isfinite(scatter):
                    e = float(np.hypot(e, scatter * r / np.sqrt(len(group))))
                radii.append(r)
                errors.append(e)
            ours, our_error = density_exponent(radii, errors, factors, v, temperature, a0)
            # The paper's relative R_eff errors from its R_eff/h_clump column (h_clump = h_min
            # in every set-3 run): the R_eff column's printed +- 0.1 Mpc (see reference
            # tittley2001 _T2_NOTE) would allow any exponent.
            table = [paper.table_row(2, label, factor) for factor in factors]
            theirs, their_error = density_exponent(
                [t.r_eff_mpc[0] for t in table],
                [t.r_eff_mpc[0] * t.r_eff_over_h_clump[1] / t.r_eff_over_h_clump[0]
                 for t in table], factors, v, temperature, a0)
            name = f"set 3: exponent of drag vs rho_hot, Mach {label} ({listed}), {note}"
            if a0 == drag_law.A0_ALTERNATIVE:
                rows.append(checks.absolute(name + ", vs the paper's ~1/3", ours,
                                            paper.DRAG_DENSITY_EXPONENT_ARITHMETIC.value,
                                            DENSITY_EXPONENT_TOLERANCE, "",
                                            paper.DRAG_DENSITY_EXPONENT_ARITHMETIC.citation))
            rows.append(checks.absolute(
                name + ", vs the paper's Table 2 by the same computation", ours, theirs,
                float(np.hypot(our_error, their_error)), "",
                f"Tittley+2001 Table 2 R_eff through eq. 1 ({note}), its errors from the "
                "R_eff/h_clump column; combined error"
                + ("" if a0 == drag_law.A0_ALTERNATIVE else "; shown for the erratum")))
    return rows


def figure2(summaries, path):
    """Tittley+2001 Figure 2: R_eff/h_ij against Mach for set 1, with eq. 4 and R_eff = 2 h_ij."""
    import matplotlib.pyplot as plt

    scatter, _, block = pooled_relative_scatter(summaries)
    excess = excess_scatter(scatter, block)
    points = set1_points(summaries, drag_scatter=excess)
    if not len(points):
        return None
    printed = set1_points(summaries, printed_a0=True, drag_scatter=excess)
    fig, ax = plt.subplots(figsize=(6.5, 4.8))
    for data, fill, a0 in ((points, "full", "1e-10"), (printed, "none", "1e-9 (printed)")):
        for temperature, marker in ((1e7, "o"), (1e8, "s")):
            pick = data[:, 3] == temperature
            ax.errorbar(data[pick, 0], data[pick, 1], data[pick, 2], fmt=marker,
                        fillstyle=fill, label=f"spf, {temperature:.0e} K, a0 = {a0} cm")
    mach = np.logspace(-1.1, 0.4, 100)
    ax.plot(mach, 2.4 * mach ** -0.5, "k-", label="paper eq. 4: 2.4 M^-1/2")
    for data, style, a0 in ((points, "C3--", "1e-10"), (printed, "C2--", "1e-9")):
        a, _ = fit_eq4(data)
        if np.isfinite(a):
            ax.plot(mach, a * mach ** -0.5, style, label=f"spf fit, a0 = {a0}: {a:.2f} M^-1/2")
    ax.axhline(2.0, color="0.5", ls=":", label="R_eff = 2 h_ij")
    ax.set(xscale="log", yscale="log", xlabel="Mach", ylabel="R_eff / h_ij",
           title="Figure 2: effective radius against Mach number")
    ax.legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def tables_side_by_side(summaries):
    """Markdown: the paper's Tables 1 and 2 next to spf's values, row by row."""
    lines = []
    for table, title in ((1, "Table 1 (set 2: number density x1, x2, x5 at fixed mass density)"),
                         (2, "Table 2 (set 3: mass density x1, x2, x5 at fixed particle mass)")):
        lines += [f"### {title}", "",
                  "| Mach | factor | paper R_eff [Mpc] | spf R_eff, a0=1e-10 | spf R_eff, printed a0 "
                  "| paper R_eff/h_ij | spf R_eff/h_ij, printed a0 | spf h_clump, h_hot, h_ij [kpc] |",
                  "|---|---|---|---|---|---|---|---|"]
        for s in summaries:
            if realisation_seed(s["case"]):
                continue  # the table shows seed 0; the realisations enter the checks
            for row in _table_rows_of(s["case"]):
                if row.table != table:
                    continue
                r_eff = measured(s, "R_eff")[0]
                r_printed = measured(s, "R_eff (printed a0)")[0]
                h = [measured(s, name)[0] for name in ("h_clump", "h_hot", "h_ij")]
                lines.append(
                    f"| {row.mach_label} | x{row.factor} | {row.r_eff_mpc[0]} +- {row.r_eff_mpc[1]} "
                    f"| {r_eff:.3f} | {r_printed:.3f} | {row.r_eff_over_h_ij[0]} +- "
                    f"{row.r_eff_over_h_ij[1]} | {r_printed / h[2]:.2f} | "
                    f"{h[0] * 1e3:.0f}, {h[1] * 1e3:.0f}, {h[2] * 1e3:.0f} |")
        lines.append("")
    return "\n".join(lines)
