"""Scene ``drag_fixed``: the cold clump held at constant velocity through the hot medium.

Tittley et al. 2001 sets 1, 5 and 6 (sec. 4): the clump's centre-of-mass velocity is held at V
by a constraint; the drag is the time average of the hydrodynamic force on the clump once the
start-up transient has passed (the first ``transient_fraction`` of the run), with the standard
error of ten block means as its error. R_eff follows from inverting eq. 1 with the self-consistent
a0 (the printed a0 is reported alongside), and R_eff/h_ij is compared with eq. 4. Remoras (sec.
5.2.1) are hot particles within ``remora_radius_hij`` h_ij of the clump centre moving within
``remora_speed_fraction`` V of the clump at each of the last ``remora_samples`` samples, spread
over the last ``remora_dwell_fraction`` of the run.
"""

from dataclasses import dataclass

import numpy as np

from reference import tittley2001 as paper
from spf.physics import Track

from ..common import checks
from ..common.parameters import parameter
from ..drag import analysis
from ..drag import setup

NAME = "drag_fixed"
DESCRIPTION = "cold clump held at constant velocity in the hot periodic medium (paper sets 1, 5, 6)"


@dataclass(frozen=True)
class Params(setup.DragParams):
    transient_fraction: float = parameter(0.3, "the drag average skips this first fraction of the "
                                          "run (the flow still forming)", minimum=0.0,
                                          below=1.0)
    # > 0: track this many hot particles near the path (figs 7-9)
    track_grazers: int = parameter(0, "hot particles near the path to track (figs 7-9)",
                                   units="particles", minimum=0)
    # False: the eq. 4 rows are info (runs too short to judge)
    compare_with_paper: bool = parameter(True, "judge the eq. 4 rows against the paper")


initial_conditions = setup.initial_conditions
case_is_judged = setup.case_is_judged
parameter_problems, cost, box = setup.parameter_problems, setup.cost, setup.box


def physics(p):
    track = ([Track(setup.grazer_ids(p, p.track_grazers), name="grazers")]
             if p.track_grazers > 0 else [])
    return [setup.hydro(p, split_viscosity=p.track_grazers > 0), setup.gravity(p),
            *setup.repulsion(p), setup.constraint(p), *setup.measurements(),
            setup.samples(p), *track]


def figure(result, p, out_dir):
    from ..drag.figures import drag_figure

    return drag_figure(result, p, physics(p), out_dir)


def reference(p, t):
    return {"eq4_r_eff_over_h_ij": paper.eq4_r_eff_over_h_ij(setup.mach(p))}


def summary(result, p):
    """Measured drag, R_eff (both a0 choices), smoothing lengths and remoras of one run."""
    force, error = analysis.mean_drag(result, p.transient_fraction)
    motion = result.records["clump"]
    h_clump, h_hot, h_ij = analysis.smoothing_lengths(result.particles, motion["centre"][-1], p)
    r_eff, r_eff_printed = analysis.effective_radii(force, p.velocity_kms, p)
    r_hi, _ = analysis.effective_radii(force + error, p.velocity_kms, p)
    captured = analysis.remoras_of_run(result, p, h_ij)
    cross_section = analysis.cross_section(result.particles, motion["centre"][-1], h_ij, p)
    return {"drag_dyne": force, "drag_error_dyne": error, "r_eff_mpc": r_eff,
            "r_eff_error_mpc": abs(r_hi - r_eff), "r_eff_printed_a0_mpc": r_eff_printed,
            "h_clump_mpc": h_clump, "h_hot_mpc": h_hot, "h_ij_mpc": h_ij,
            "mach": float(setup.mach(p)), "remoras": len(captured),
            "cross_section_mpc2": cross_section}


def metrics(result, p):
    s = summary(result, p)
    ratio = s["r_eff_mpc"] / s["h_ij_mpc"]
    ratio_error = s["r_eff_error_mpc"] / s["h_ij_mpc"]
    expected, expected_error = paper.eq4_r_eff_over_h_ij(s["mach"])
    mach = f"Mach {s['mach']:.3g}"
    judge = checks.absolute if p.compare_with_paper else (
        lambda name, value, expected_value, error, units, where: checks.info(
            name, value, units, where + " (not judged: run too short)", error, expected_value))
    return [
        checks.lower_bound("drag opposes the motion (mean -F_x > 0)", s["drag_dyne"], 0.0,
                           "dyne", "physics: drag decelerates"),
        judge("R_eff / h_ij vs eq. 4 (a0 = 1e-10 cm)", ratio, expected,
                        float(np.hypot(ratio_error, expected_error)), "",
                        f"Tittley+2001 eq. 4, {mach}; combined error"),
        judge("R_eff / h_ij vs eq. 4 (printed a0 = 1e-9 cm)",
                        s["r_eff_printed_a0_mpc"] / s["h_ij_mpc"], expected,
                        float(np.hypot(ratio_error, expected_error)), "",
                        f"Tittley+2001 eq. 4, {mach}; shown for the erratum"),
        checks.info("drag", s["drag_dyne"], "dyne", "measured; error: block standard error",
                    s["drag_error_dyne"]),
        checks.info("R_eff", s["r_eff_mpc"], "Mpc", "eq. 1 inverted, a0 = 1e-10 cm",
                    s["r_eff_error_mpc"]),
        checks.info("R_eff (printed a0)", s["r_eff_printed_a0_mpc"], "Mpc",
                    "eq. 1 inverted, a0 = 1e-9 cm"),
        checks.info("h_clump", s["h_clump_mpc"], "Mpc", "measured: median over the clump"),
        checks.info("h_hot", s["h_hot_mpc"], "Mpc", "measured: median, > 0.5 Mpc from clump"),
        checks.info("h_ij", s["h_ij_mpc"], "Mpc", f"{p.symmetrisation} mean of the two"),
        checks.info("remoras", s["remoras"], "particles", "definition: scene docstring"),
        checks.info("cross-section", s["cross_section_mpc2"], "Mpc^2",
                    "area of the union of 2 h_ij disks about the projected clump particles"),
        checks.info("Mach", s["mach"], "", "V / V_s, eq. 3"),
        checks.info("V", p.velocity_kms, "km/s", "imposed"),
        checks.info("T_hot", p.temperature_k, "K", "imposed"),
    ]


def tier_checks(summaries):
    """Across-case checks of the full tier: eq. 4 fit to set 1, set 5 drags and ratios, set 6."""
    from ..drag.tiers import fixed_velocity_tier_checks

    return fixed_velocity_tier_checks(summaries)


def _velocity(mach, temperature_k):
    return round(float(mach * setup.sound_speed_kms(temperature_k)), 1)


def _set1_cases():
    """Set 1 (sec. 4): 6 Mach numbers in each medium, overlapping between them (the paper gives
    only the ranges 100-1000 km/s in 1e7 K and 150-2250 km/s in 1e8 K), plus Mach 0.1 in 1e7 K
    gas (beyond the paper: does R_eff/h_ij plateau below Mach 0.2?)."""
    cases = {}
    for temperature, machs in ((1e7, (2.0, 1.5, 1.0, 0.5, 1 / 3, 0.2, 0.1)),
                               (1e8, (1.5, 1.0, 0.5, 1 / 3, 0.2, 0.1))):
        for mach in machs:
            v = _velocity(mach, temperature)
            cases[f"set1 T={temperature:.0e} M={mach:.3g}"] = {
                "temperature_k": temperature, "velocity_kms": v,
                # slow clumps travel less far: keep the run within ~2500 steps
                "travel_mpc": 1.2 if mach >= 0.5 else 0.6}
    return cases


SET5_VARIANTS = ("kernel", "arithmetic", "harmonic", "geometric")
REALISATION_SEEDS = (1, 2)  # glass and clump seeds beside 0: three realisations in all

TIERS = {
    # Quick: set 5's arithmetic model for 0.3 Mpc of travel (~0.6 Gyr): the drag must oppose
    # the motion; the paper comparison rows are computed but this run is too short to judge them.
    "quick": {"quick: Mach 1 arithmetic, 0.3 Mpc": {"travel_mpc": 0.3,
                                                     "compare_with_paper": False}},
    # Ordered cheapest first, so that an interrupted run (spf verify --resume) has the most.
    "full": {
        **{f"set5 {s}": {"symmetrisation": s} for s in SET5_VARIANTS},
        "set6 compact": {"temperature_k": 1e7, "velocity_kms": _velocity(1 / 3, 1e7)},
        "set6 extended": {"temperature_k": 1e7, "velocity_kms": _velocity(1 / 3, 1e7),
                          "clump_repulsion_kpc": 36.0},
        **_set1_cases(),
        # Set 5 again in the 1e8 K medium: "the speed of sound in the hot medium" does not say
        # which medium; spf's 1e8 K Mach 1 drag (set 1) is close to the paper's set-5 value.
        **{f"set5 T=1e8 {s}": {"symmetrisation": s, "temperature_k": 1e8,
                               "velocity_kms": _velocity(1.0, 1e8)} for s in SET5_VARIANTS},
        # Set 6 again in the 1e8 K medium: with the printed a0, eq. 4 predicts ~4e35 dyne for
        # Mach 1/3 there, close to the paper's set-6 drags (tests/test_reference_drag.py).
        "set6 T=1e8 compact": {"temperature_k": 1e8, "velocity_kms": _velocity(1 / 3, 1e8)},
        "set6 T=1e8 extended": {"temperature_k": 1e8, "velocity_kms": _velocity(1 / 3, 1e8),
                                "clump_repulsion_kpc": 36.0},
        # Figures 7-9: a Mach 1/3 clump (the remora regime) with tracked hot particles.
        "figs7-9 M=0.333 tracked": {"temperature_k": 1e7, "velocity_kms": _velocity(1 / 3, 1e7),
                                    "travel_mpc": 0.6, "track_grazers": 12},
        # Independent realisations (issue 5: our error "from 3 independent realisations of glass
        # and clump, where affordable"): set 5 again with glass and clump seeds 1 and 2, in both
        # media. Their scatter is the error of the set-5 drags and is added to every set-1 point.
        **{f"set5 {s} seed={k}": {"symmetrisation": s, "glass_seed": k, "clump_seed": k}
           for k in REALISATION_SEEDS for s in SET5_VARIANTS},
        **{f"set5 T=1e8 {s} seed={k}": {"symmetrisation": s, "temperature_k": 1e8,
                                         "velocity_kms": _velocity(1.0, 1e8),
                                         "glass_seed": k, "clump_seed": k}
           for k in REALISATION_SEEDS for s in SET5_VARIANTS},
    },
}


def tier_figure(summaries, out_dir):
    """Figure 2 of the paper from the set 1 cases."""
    from pathlib import Path

    from ..drag.tiers import figure2

    return figure2(summaries, Path(out_dir) / "figure2_reff_vs_mach.png")


DISCUSSION = """
Pass criteria. A row with a paper error passes when |measured - expected| is within the
combined error, sqrt(paper's^2 + ours^2). Ours is the drag's standard error over ten block means
of the time series (11.7 % rms for set 5). Three independent realisations of glass and clump
(set 5 rerun with seeds 1 and 2, 8 models, 16 degrees of freedom) scatter by 12.3 % per drag,
so they add only 3.7 % beyond the block noise; that excess is added to every set-1 point and
carried through the drag law, and the eq. 4 fit uses these errors as absolute (scaled up by
sqrt(chi^2/dof) when above 1). Where the paper gives no error the tolerance is stated in the
row and named in the code with its reason: set-5 drags 30 %, drag and cross-section ratios 20 %,
the set-3 exponent 0.15 absolute; a step in the order of the symmetrisations counts when it
exceeds two standard errors of the difference (each mean's error: the pooled scatter over
sqrt(3)). Rows of the extra-seed cases are kept as info; they enter through the tier rows.

How to read the drag rows. Every paper comparison inverts a measured drag through the paper's own
drag law (eq. 1, A1-A4). DESIGN.md's erratum fixes a0 = 1e-10 cm, chosen so that the paper's
set-5 drag (1.0e36 dyne "at the speed of sound in the hot medium", read as 484 km/s in 1e7 K gas)
agrees with eq. 4 and Table 1. The checks use that value, as the issue asks; a second row repeats
each comparison with the printed a0 = 1e-9 cm.

What spf measures (the paper's 13,100 particles, arithmetic symmetrisation unless stated). At
Mach 1 in 1e7 K gas the time-averaged drag is 8.2e34 +- 0.8e34 dyne, twelve times below 1.0e36.
That is 0.7 rho V^2 pi (2 h_ij)^2, the ram pressure on a sphere of radius 2 h_ij with a drag
coefficient of 0.7: the size one expects for a blunt body at Mach 1. With a0 = 1e-10 cm it
inverts to R_eff = 0.28 h_ij, and every eq. 4 row FAILS (set 1 fit: a = 0.25, paper 2.4 +- 0.2).

With the printed a0 the same drags give R_eff/h_ij = (2.31 +- 0.07) M^-1/2 over set 1 (Mach 0.2
to 2, both media), inside eq. 4's 2.4 +- 0.2; the 1e7 K and 1e8 K models agree at equal Mach
number (2.96 and 3.03 at Mach 0.5, 2.08 and 2.14 at Mach 1), so the
paper's finding that R_eff depends on the Mach number alone is reproduced. The decelerating
Mach-1 model agrees independently: R_eff = 0.155 Mpc with the printed a0 (Table 1: 0.19 +-
0.01). And set 5 run in the 1e8 K medium gives, as means of three realisations, kernel
(9.9 +- 0.3)e35, arithmetic (7.3 +- 0.6)e35 and harmonic (7.4 +- 0.7)e35 dyne against the paper's
1.4e36, 1.0e36 and 0.6e36: all three within the stated 30 % (kernel and arithmetic only just:
-29 % and -27 %).

So spf's numbers favour another resolution of the paper's inconsistency than DESIGN.md's: a0 =
1e-9 cm as printed, with set 5 run in the 1e8 K medium (1529 km/s). Under that reading spf
agrees with eq. 4 and the three set-5 drags at once (not with their spread, below), and its
Table 1 radii are within about 20-30 % of the paper's at Mach 1 and 2 (1.5x high at Mach 1/3).
The full tier therefore also runs set 5 in 1e8 K gas. One statement of the paper points the
other way: its "drag ~ rho_hot^(1/3)" (sec. 5.1.3) follows from its own Table 2 through eq. 1
only with a0 = 1e-10 cm (exponent 0.17-0.26; printed a0: 0.61-0.70; see drag_decelerating).
spf cannot prove which reading the authors meant; both are shown.

Below Mach 0.2 (beyond the paper): at Mach 0.1 R_eff/h_ij (printed a0) is 9.2 (1e7 K) and 8.2
(1e8 K), above eq. 4's 7.6; there is no plateau, the rise steepens. The drags themselves show
why: from Mach 0.1 to 0.5 they grow as V^(0.49 +- 0.09) in 1e7 K gas and V^(0.65 +- 0.05) in
1e8 K gas, from Mach 1 to 2 as V^(1.5 +- 0.3). A drag sub-linear in V, read through a
quadratic drag law, needs an effective radius growing as the speed falls.

Symmetrisation (set 5, three realisations each). Only the first step of the paper's order is
resolved: the kernel-averaged drag is 1.31 times the arithmetic one in 1e7 K gas (2.7 standard
errors; 1.37 and 3.1 in 1e8 K gas; paper 1.4). Arithmetic, geometric and harmonic agree within
a fraction of a standard error (1e7 K: 7.8, 7.7, 7.6 e34 dyne; 1e8 K: 7.3, 7.8, 7.4 e35 dyne),
so the order check FAILS and kernel/harmonic is 1.34 (paper 2.4). Whether geometric lies
between arithmetic and harmonic, as the paper predicted without running it, cannot be tested:
there is no resolved interval (the row is info). Seed 0 alone showed kernel > arithmetic >
geometric > harmonic; the other seeds reorder the last three. h_ij differs by 1.26x between
arithmetic and harmonic, so a drag ~ h_ij^2 (the paper's cross-section picture) would give
them a ratio of 1.6; spf measures 1.02 +- 0.13 (1e7 K).

Set 6 (Mach 1/3; the paper does not say in which medium). Eq. 4 predicts 5.0e35 dyne in 1e7 K
gas with a0 = 1e-10 cm and 3.9e35 in 1e8 K gas with the printed a0, both near the paper's
6.0e35 and 4.2e35, so set 6 runs in both. The repulsion spreads the clump to r_half = 36 kpc
and its cross-section (union of 2 h_ij disks) grows by 1.55 (1e7 K) and 1.54 (1e8 K; paper
1.6). But in both media the extended clump drags about 1.45 times more than the compact one
(ratio compact/extended 0.71 and 0.69; paper 1.43), so spf does not reproduce "a compact core
doubles the drag": in spf the drag follows the cross-section. In 1e8 K gas the drags
themselves are 3.2e35 (compact, paper 6.0e35) and 4.6e35 (extended, paper 4.2e35); in 1e7 K
gas ten times lower.

Remoras. spf finds none in the fixed-velocity Mach 1/3 runs (the paper's 44 are from its
decelerating runs, judged in drag_decelerating) with the stated criterion (within 3 h_ij, moving
within 25 % of the clump's speed of it at five samples over the last 20 % of the run). The flow
figure shows slow hot particles inside 2 h_clump and the correlation function an excess at ~80
kpc, but no co-moving shell at 2 h_ij.

The clump. With the paper's recipe (100 particles placed at random inside 72 kpc, relaxed in
isolation) and the Thomas & Couchman gradient the clump settles to r_half = 5 kpc, well inside
h_min = 36 kpc; with the plain M4 gradient it has no pressure equilibrium and keeps collapsing
(clump_stability, full tier). Hot particles within h_min of the clump centre are removed; the
hole refills during the start-up transient, which the drag average skips (the first 30 %).
"""
