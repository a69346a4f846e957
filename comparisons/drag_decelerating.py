"""Scene ``drag_decelerating``: the cold clump starts at V and slows in the hot medium.

Tittley et al. 2001 sets 2 and 3 (sec. 5.1.2-5.1.3): R_eff is fitted to the clump's V(t) by
integrating dV/dt = -F_D(V, R_eff)/M (eq. 1, reference.drag.fit_effective_radius), with the
self-consistent a0 (the printed a0 alongside); the measured h_clump, h_hot and h_ij give the
Tables 1 and 2 columns, compared row by row with the paper's. Remoras (sec. 5.2.1: 44 in the
Mach 1/3 run, none at Mach 1 and 2; criterion in drag_setup.DragParams, applied at five
samples over the last 20 % of the run) and the shell of the hot-about-clump correlation function
in the final state (Fig. 6: just beyond 2 h_ij, 100x overabundant, ~10 kpc wide) are measured in
every run and judged, in the tier checks, for the x1 models, which Figs. 4-6 show.
"""

from dataclasses import dataclass

import numpy as np

from reference import drag as drag_law
from reference import tittley2001 as paper

from . import checks
from . import drag_analysis as analysis
from . import drag_setup as setup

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
    transient_fraction: float = 0.1  # the fit skips the first 10 % (the flow forming)


initial_conditions = setup.initial_conditions
case_is_judged = setup.case_is_judged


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
            for a0 in (drag_law.A0_SELF_CONSISTENT, drag_law.A0_PRINTED)}
    consistent, printed = fits[drag_law.A0_SELF_CONSISTENT], fits[drag_law.A0_PRINTED]
    r_eff, r_err = consistent.radius / mpc, consistent.radius_error / mpc
    r_printed, r_printed_err = printed.radius / mpc, printed.radius_error / mpc
    h_clump, h_hot, h_ij = analysis.smoothing_lengths(result.particles, motion["centre"][-1], p)
    last, centre, velocity = analysis.sample_states(result)[-1]
    captured_last = analysis.captured_hot_particles(last, centre, velocity, p.box_mpc,
                                                    p.remora_radius_hij * h_ij,
                                                    p.remora_speed_fraction)
    from .drag_figures import correlation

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
    from .drag_figures import deceleration_panels, drag_figure

    s = summary(result, p)
    fits = [("a0 = 1e-10 cm", s["r_eff_mpc"], s["fit_initial_velocity_kms"],
             drag_law.A0_SELF_CONSISTENT),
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
                            "criterion: drag_setup.DragParams; judged in the tier checks"))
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
    from .drag_tiers import decelerating_tier_checks

    return decelerating_tier_checks(summaries)


def tier_markdown(summaries):
    """Tables 1 and 2 side by side with spf's values (for the report)."""
    from .drag_tiers import tables_side_by_side

    return tables_side_by_side(summaries)


DISCUSSION = """
The decelerating models fit R_eff to the clump's V(t) through the paper's drag law. As for the
fixed-velocity models (see drag_fixed), the self-consistent a0 = 1e-10 cm makes every Table 1
and 2 comparison FAIL by about a factor of ten, while the printed a0 = 1e-9 cm brings spf close
to the paper: at x1, R_eff = 0.366, 0.155 and 0.134 Mpc at Mach 1/3, 1 and 2 against Table 1's
0.26, 0.19 and 0.14 (Table 2: 0.34, 0.17, 0.14). The fit errors quoted are those of the fit to
one realisation only; realisation scatter (other glass and clump seeds) is not yet included.
"""
