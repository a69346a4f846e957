"""Scene ``drag_decelerating``: the cold clump starts at V and slows in the hot medium.

Tittley et al. 2001 sets 2 and 3 (sec. 5.1.2-5.1.3): R_eff is fitted to the clump's V(t) by
integrating dV/dt = -F_D(V, R_eff)/M (eq. 1, reference.drag.fit_effective_radius), with the
self-consistent a0 (the printed a0 alongside); the measured h_clump, h_hot and h_ij give the
Tables 1 and 2 columns, compared row by row with the paper's. Remoras (sec. 5.2.1: 44 in the
Mach 1/3 run, none at Mach 1 and 2; criterion in comparisons.drag.setup.DragParams, applied at five
samples over the last 20 % of the run) and the shell of the hot-about-clump correlation function
in the final state (Fig. 6: just beyond 2 h_ij, 100x overabundant, ~10 kpc wide) are measured in
every run and judged, in the tier checks, for the x1 models, which Figs. 4-6 show.
"""

from dataclasses import dataclass

import numpy as np

from reference import drag as drag_law
from reference import tittley2001 as paper

from ..common import checks
from ..common.parameters import parameter
from ..drag import analysis
from ..drag import setup

NAME = "drag_decelerating"
DESCRIPTION = "cold clump decelerating freely in the hot periodic medium (paper sets 2 and 3)"

# Bumped when metrics() gains rows, so that spf verify flags stored runs that lack them.
# 1: remoras, the correlation shell (interpolated width, radius in kpc), captured at one sample.
METRICS_VERSION = 1
MACH_LABELS = {1.0 / 3.0: "1/3", 1.0: "1", 2.0: "2"}
REALISATION_SEEDS = (1, 2)  # glass and clump seeds beside 0: three realisations of each x1 model
SHELL_SEARCH_HIJ = (1.0, 4.0)  # the shell peak is looked for between h_ij and 4 h_ij


@dataclass(frozen=True)
class Params(setup.DragParams):
    transient_fraction: float = parameter(0.1, "the fit skips this first fraction of the run "
                                          "(the flow forming)", minimum=0.0, below=1.0)


initial_conditions = setup.initial_conditions
case_is_judged = setup.case_is_judged
parameter_problems, cost, box = setup.parameter_problems, setup.cost, setup.box


def physics(p):
    return [setup.hydro(p), setup.gravity(p), *setup.repulsion(p), *setup.measurements(),
            setup.samples(p)]


def mach_label(p):
    """"1/3", "1" or "2" when the run is at one of the paper's Mach numbers, else None."""
    mach = float(setup.mach(p))
    label = min(MACH_LABELS, key=lambda m: abs(np.log(m / mach)))
    return MACH_LABELS[label] if abs(np.log(label / mach)) <= 0.1 else None


def table_rows(p):
    """The paper's rows for this run: Table 1 (number density factor) and/or Table 2 (mass
    density factor); the x1 model appears in both."""
    label = mach_label(p)
    if label is None:
        return []
    rows = []
    if p.mass_density_factor == 1 and p.number_density_factor in (1, 2, 5):
        rows.append(paper.table_row(1, label, p.number_density_factor))
    if p.number_density_factor == 1 and p.mass_density_factor in (1, 2, 5):
        rows.append(paper.table_row(2, label, p.mass_density_factor))
    return rows


def reference(p, t):
    return table_rows(p)


def summary(result, p):
    motion = result.records["clump"]
    t = motion["time"]
    keep = t >= p.transient_fraction * t[-1]  # the fit sees only the post-transient record
    v = motion["velocity"][keep, 0]
    mpc, kms = drag_law.MEGAPARSEC, setup.UNITS.velocity_cm_s
    fits = {a0: analysis.deceleration_fit(t[keep], v, p, a0=a0)
            for a0 in (drag_law.A0_ALTERNATIVE, drag_law.A0_PRINTED)}
    consistent, printed = fits[drag_law.A0_ALTERNATIVE], fits[drag_law.A0_PRINTED]
    r_eff, r_err = consistent.radius / mpc, consistent.radius_error / mpc
    r_printed, r_printed_err = printed.radius / mpc, printed.radius_error / mpc
    h_clump, h_hot, h_ij = analysis.smoothing_lengths(result.particles, motion["centre"][-1], p)
    last, centre, velocity = analysis.sample_states(result)[-1]
    captured_last = analysis.captured_hot_particles(last, centre, velocity, p.box_mpc,
                                                    p.remora_radius_hij * h_ij,
                                                    p.remora_speed_fraction)
    from ..drag.figures import correlation

    r_kpc, xi_clump, _ = correlation(result.particles, p)
    h_ij_kpc = h_ij / setup.KPC
    shell_r, shell_height, shell_width = analysis.shell_peak(
        r_kpc, xi_clump, SHELL_SEARCH_HIJ[0] * h_ij_kpc, SHELL_SEARCH_HIJ[1] * h_ij_kpc)
    # Poisson context: hot particles a uniform medium puts in the peak bin about one centre
    # (the clump is ~5 kpc across, so its centres see nearly the same particles)
    n_hot = int(np.sum(result.particles.group == setup.MEDIUM))
    bin_mpc = float(np.median(np.diff(r_kpc))) * setup.KPC
    uniform_in_bin = n_hot / p.box_mpc ** 3 * 4.0 * np.pi * (shell_r * setup.KPC) ** 2 * bin_mpc
    return {"r_eff_mpc": r_eff, "r_eff_error_mpc": r_err, "r_eff_printed_a0_mpc": r_printed,
            "r_eff_printed_a0_error_mpc": r_printed_err, "h_clump_mpc": h_clump,
            "h_hot_mpc": h_hot, "h_ij_mpc": h_ij, "mach": float(setup.mach(p)),
            "final_velocity_kms": float(motion["velocity"][-1, 0]),
            "fit_start_time": float(t[keep][0]),
            "fit_initial_velocity_kms": consistent.initial_velocity / kms,
            "fit_initial_velocity_printed_a0_kms": printed.initial_velocity / kms,
            "remoras": len(analysis.remoras_of_run(result, p, h_ij)),
            "captured_last_sample": len(captured_last), "shell_radius_kpc": shell_r,
            "shell_one_plus_xi": shell_height, "shell_width_kpc": shell_width,
            "shell_uniform_count": float(uniform_in_bin)}


def figure(result, p, out_dir):
    """Figs. 4-6 of the paper from the final state, and V(t) with both drag-law fits."""
    from ..drag.figures import deceleration_panels, drag_figure

    s = summary(result, p)
    fits = [("a0 = 1e-10 cm", s["r_eff_mpc"], s["fit_initial_velocity_kms"],
             drag_law.A0_ALTERNATIVE),
            ("printed a0 = 1e-9 cm", s["r_eff_printed_a0_mpc"],
             s["fit_initial_velocity_printed_a0_kms"], drag_law.A0_PRINTED)]
    return drag_figure(result, p, physics(p), out_dir, bottom=lambda axes: deceleration_panels(
        axes, result, p, fits, s["fit_start_time"], s["h_ij_mpc"]))


def metrics(result, p):
    s = summary(result, p)
    rows = [
        checks.upper_bound("clump slows down (V_end / V_0)", s["final_velocity_kms"] /
                           p.velocity_kms, 1.0, "", "physics: drag decelerates"),
        checks.info("R_eff", s["r_eff_mpc"], "Mpc", "fit of V(t), a0 = 1e-10 cm",
                    s["r_eff_error_mpc"]),
        checks.info("R_eff (printed a0)", s["r_eff_printed_a0_mpc"], "Mpc",
                    "fit of V(t), a0 = 1e-9 cm", s["r_eff_printed_a0_error_mpc"]),
        checks.info("h_clump", s["h_clump_mpc"], "Mpc", "measured: median over the clump"),
        checks.info("h_hot", s["h_hot_mpc"], "Mpc", "measured: median, > 0.5 Mpc from clump"),
        checks.info("h_ij", s["h_ij_mpc"], "Mpc", f"{p.symmetrisation} mean of the two"),
        checks.info("Mach", s["mach"], "", "V / V_s, eq. 3"),
        checks.info("V", p.velocity_kms, "km/s", "initial"),
        checks.info("T_hot", p.temperature_k, "K", "imposed"),
        checks.info("hot particles captured at the last sample", s["captured_last_sample"],
                    "particles", "remora criterion at one sample only (no dwell time)"),
        checks.info("correlation shell: 1 + xi at the peak", s["shell_one_plus_xi"], "",
                    f"hot about clump, highest bin in {SHELL_SEARCH_HIJ[0]:g}-"
                    f"{SHELL_SEARCH_HIJ[1]:g} h_ij, final state"),
        checks.info("correlation shell: radius / 2 h_ij", s["shell_radius_kpc"] * setup.KPC /
                    (2.0 * s["h_ij_mpc"]), "", "peak bin"),
        checks.info("correlation shell: radius", s["shell_radius_kpc"], "kpc", "peak bin"),
        checks.info("correlation shell: width", s["shell_width_kpc"], "kpc",
                    "full width at half maximum of the excess xi, interpolated"),
        checks.info("correlation shell: hot particles a uniform medium puts in the peak bin",
                    s["shell_uniform_count"], "particles",
                    "Poisson context: with ~1 expected, a peak 1 + xi of a few is noise"),
    ]
    rows.append(checks.info("remoras", s["remoras"], "particles",
                            "criterion: comparisons.drag.setup.DragParams; judged in the tier checks"))
    for row in table_rows(p):
        where = f"Tittley+2001 Table {row.table}, Mach {row.mach_label}, x{row.factor}"
        for name, key, ours, our_error in (
                ("R_eff [Mpc]", "r_eff_mpc", s["r_eff_mpc"], s["r_eff_error_mpc"]),
                ("R_eff / h_clump", "r_eff_over_h_clump", s["r_eff_mpc"] / s["h_clump_mpc"],
                 s["r_eff_error_mpc"] / s["h_clump_mpc"]),
                ("R_eff / h_hot", "r_eff_over_h_hot", s["r_eff_mpc"] / s["h_hot_mpc"],
                 s["r_eff_error_mpc"] / s["h_hot_mpc"]),
                ("R_eff / h_ij", "r_eff_over_h_ij", s["r_eff_mpc"] / s["h_ij_mpc"],
                 s["r_eff_error_mpc"] / s["h_ij_mpc"])):
            value, error = getattr(row, key)
            rows.append(checks.absolute(f"{name} vs Table {row.table}", ours, value,
                                        float(np.hypot(error, our_error)), "",
                                        f"{where}; combined error"))
    return rows


def _cases():
    """Sets 2 and 3 (sec. 4): Mach 1/3 (500 km/s in 1e8 K), 1 (500 km/s in 1e7 K) and 2
    (1000 km/s in 1e7 K), each at factors 1, 2, 5 of number density (set 2) or mass density
    (set 3). The x1 models are common to both sets. Ordered cheapest first (x1, x2, x5), so an
    interrupted run (spf verify --resume) has the most."""
    models = (("1/3", 1e8, 500.0), ("1", 1e7, 500.0), ("2", 1e7, 1000.0))
    cases = {f"M={label} x1": {"temperature_k": t, "velocity_kms": v} for label, t, v in models}
    for factor in (2, 5):
        for label, temperature, velocity in models:
            base = {"temperature_k": temperature, "velocity_kms": velocity}
            cases[f"set2 M={label} n x{factor}"] = {**base, "number_density_factor": factor}
            cases[f"set3 M={label} rho x{factor}"] = {**base, "mass_density_factor": factor}
    # Independent realisations of the x1 models (glass and clump seeds 1 and 2): their scatter
    # is our realisation error on every fitted R_eff (issue 5, "where affordable").
    for seed in REALISATION_SEEDS:
        for label, temperature, velocity in models:
            cases[f"M={label} x1 seed={seed}"] = {"temperature_k": temperature,
                                                  "velocity_kms": velocity,
                                                  "glass_seed": seed, "clump_seed": seed}
    return cases


TIERS = {"quick": {}, "full": _cases()}


def tier_checks(summaries):
    """Set 3's drag-density exponent across the x1, x2, x5 mass-density cases."""
    from ..drag.tiers import decelerating_tier_checks

    return decelerating_tier_checks(summaries)


def tier_markdown(summaries):
    """Tables 1 and 2 side by side with spf's values (for the report)."""
    from ..drag.tiers import tables_side_by_side

    return tables_side_by_side(summaries)


DISCUSSION = """
Method and pass criteria. R_eff is fitted to the clump's V(t) after the first 10 % of the run,
through eq. 1 with the initial velocity a nuisance parameter (the figures show both fits and
their residuals). Our error on a fitted R_eff is the fit's (0.2-2 %) plus the scatter between
three realisations of glass and clump of the x1 models: 6.8 % per fit (printed a0), pooled
over 3 models, 6 degrees of freedom, applied to every table row (over sqrt(3) for the x1
means). Table rows pass within the combined error, paper's and ours. The set-3 exponent is
the slope of ln F_D(R_eff, V_0) against ln rho_hot; it is judged against the paper's "~1/3"
(0.15 absolute) and against the slope the paper's own Table 2 gives by the same computation
(combined propagated error). Remoras: within a factor 2 of the paper's 44 at Mach 1/3; "none"
at Mach 1 and 2 is judged only if the criterion finds remoras at Mach 1/3. The shell: log10
of its overabundance within 0.5 of 2; its radius only if the shell is real.

Tables 1 and 2. With a0 = 1e-10 cm every row FAILS by about a factor of ten (as set 1 in
drag_fixed). With the printed a0 spf is close to the paper and follows its trends: at x1 (mean
of three realisations) R_eff = 0.376, 0.153 and 0.120 Mpc at Mach 1/3, 1 and 2 against Table
1's 0.26, 0.19, 0.14 and Table 2's 0.34, 0.17, 0.14. Set 2 (more particles at fixed density)
shrinks R_eff as the paper found: x5/x1 = 0.65, 0.69, 0.81 against 0.62, 0.42, 0.64. Set 3
(denser medium, fixed particle mass) leaves R_eff about constant at Mach 1 and 2 (0.153,
0.133, 0.144 and 0.120, 0.114, 0.112 Mpc; paper 0.17, 0.16, 0.15 and 0.14, 0.13, 0.12), but at
Mach 1/3 spf's R_eff grows (0.376, 0.426, 0.476) where the paper's falls (0.34, 0.32, 0.30):
in the x5 medium the Mach 1/3 clump stops within the run (V_end/V_0 = -0.03), so the late
data are not a free deceleration. Of the 18 printed-a0 R_eff rows 8 pass, 7 of them Table 2
rows, which carry the paper's printed +- 0.1 Mpc (probably +- 0.01, reference tittley2001):
that error is what lets them pass. Realisation scatter matters: the Mach 2 x1 fit is 0.134,
0.107 and 0.118 Mpc on the three seeds.

Set 3 exponent. spf's drag grows as rho_hot^0.63 (Mach 1) and ^0.69 (Mach 2) with a0 = 1e-10
cm, and ^0.73 and ^0.78 with the printed a0; not ~1/3. The paper's own Table 2 through the same
computation gives 0.22 and 0.26 with a0 = 1e-10 cm, and 0.65 and 0.70 with the printed a0. So
spf agrees with the paper's table under the printed a0 (PASS at Mach 1 and 2) and with neither
its table nor its text under a0 = 1e-10 cm. The paper's "~1/3" follows from R_eff ~ h_ij, which
its own Table 2 does not show at Mach 1 and 2 (R_eff nearly constant in Mpc while h_ij shrinks
1.4x), and it agrees with the Table only with a0 = 1e-10 cm. At Mach 1/3 spf is steeper (0.81,
1.03) because of the stopping clump above.

Remoras and the shell (sec. 5.2.1, Figs. 5-6). spf finds no remoras in any x1 realisation at any
Mach number (paper: 44 at Mach 1/3): FAIL, and the "none" rows at Mach 1 and 2 are therefore not
a test. At the last sample alone 0-3 hot particles pass the capture criterion at Mach 1/3. A
looser criterion (one run, seed 0: within 4 h_ij, within 50 % of the clump's speed, at 3
samples over the last 10 %; `spf run drag_decelerating --set temperature_k=1e8 --set
velocity_kms=500 --set remora_radius_hij=4 --set remora_speed_fraction=0.5 --set
remora_dwell_fraction=0.1 --set remora_samples=3`) finds 5 remoras, and 24 hot particles pass it
at the last sample alone: the count depends on the criterion, but none found here gives a
lasting co-moving population of 44. The
hot-about-clump correlation function peaks at 0.66 x 2 h_ij (87 kpc) with 1 + xi = 10 (mean
log10 1.01; paper: 100x just beyond 2 h_ij): with 0.6 hot particles expected per 4 kpc bin
that peak is about six particles, a Poisson-level excess, not a shell. The paper's printed
"70 kpc" for the shell is h_ij (its Table 1 gives h_ij = 68 kpc), not 2 h_ij; spf's peak is
nearer that reading. In the x5 Mach 1/3 medium, where the clump stops, two concentric layers
of hot particles at 1.5 and 2.6 h_ij form around it (its figure): ordering around a resting
clump, not the co-moving accretion the paper describes.
"""
