"""Scene ``drag_fixed``: the cold clump held at constant velocity through the hot medium.

Tittley et al. 2001 sets 1, 5 and 6 (sec. 4): the clump's centre-of-mass velocity is held at V
by a constraint; the drag is the time average of the hydrodynamic force on the clump once the
start-up transient has passed (the first ``transient_fraction`` of the run), with the standard
error of ten block means as its error. R_eff follows from inverting eq. 1 with the printed
a0 = 1e-9 cm (docs/design.md's reading; the alternative a0 = 1e-10 cm is reported as an info
row), and R_eff/h_ij is compared with eq. 4. Remoras and the correlation shell (sec. 5.2.1) are
counted as comparisons.drag.remoras describes, from the clump's neighbourhood sampled over the
run; a run too short to measure what it claims fails the rules of comparisons.drag.run_checks.
"""

from dataclasses import dataclass

import numpy as np

from reference import tittley2001 as paper
from spf.physics import Track

from ..common import checks
from ..common.parameters import parameter
from ..drag import analysis
from ..drag import diagnostics
from ..drag import run_checks
from ..drag import runs
from ..drag import setup
from ..drag import stats

NAME = "drag_fixed"
DESCRIPTION = "cold clump held at constant velocity in the hot periodic medium (paper sets 1, 5, 6)"
# Bumped when metrics() gains rows, so that spf verify flags stored runs that lack them.
# 2: the printed a0 is primary ("R_eff" is its inversion); remoras by residence and co-motion;
#    the stacked shell; the clump's state; the run-length rules.
# 3: the mechanism's diagnostics (comparisons.drag.diagnostics).
METRICS_VERSION = 3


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
    return [setup.hydro(p, split_viscosity=True), setup.gravity(p),
            *setup.repulsion(p), setup.constraint(p), *setup.measurements(),
            setup.neighbourhood(p), diagnostics.hot_neighbourhood(p), *track]


def figure(result, p, out_dir):
    from ..drag.figures import drag_figure

    return drag_figure(result, p, physics(p), out_dir)


def reference(p, t):
    return {"eq4_r_eff_over_h_ij": paper.eq4_r_eff_over_h_ij(setup.mach(p))}


def summary(result, p):
    """Measured drag, R_eff (both readings), smoothing lengths, remoras and shell of one run."""
    times, series = analysis.drag_series(result, p.transient_fraction)
    force, error = stats.block_mean_error(series)
    motion = result.records["clump"]
    h_clump, h_hot, h_ij = analysis.smoothing_lengths(result.particles, motion["centre"][-1], p)
    r_eff, r_alternative = analysis.effective_radii(force, p.velocity_kms, p)
    r_hi, r_alternative_hi = analysis.effective_radii(force + error, p.velocity_kms, p)
    remora, _ = run_checks.remora_measurement(result, p, h_clump, h_hot, p.transient_fraction)
    cross_section = analysis.cross_section(result.particles, motion["centre"][-1], h_ij, p)
    travel = p.velocity_kms * (times[-1] - times[0]) if len(times) else 0.0
    return {"drag_dyne": force, "drag_error_dyne": error, "r_eff_mpc": r_eff,
            "r_eff_error_mpc": abs(r_hi - r_eff), "r_eff_alternative_mpc": r_alternative,
            "r_eff_alternative_error_mpc": abs(r_alternative_hi - r_alternative),
            "h_clump_mpc": h_clump, "h_hot_mpc": h_hot, "h_ij_mpc": h_ij,
            "mach": float(setup.mach(p)), "cross_section_mpc2": cross_section,
            "steps_after_transient": len(series), "travel_after_transient_mpc": travel,
            "tau_int_steps": stats.integrated_autocorrelation_time(series), "remora": remora,
            "diagnostics": diagnostics.measure(result, p, h_clump, h_hot)}


def metrics(result, p):
    s = summary(result, p)
    expected, expected_error = paper.eq4_r_eff_over_h_ij(s["mach"])
    mach = f"Mach {s['mach']:.3g}"
    ratio, ratio_error = s["r_eff_mpc"] / s["h_ij_mpc"], s["r_eff_error_mpc"] / s["h_ij_mpc"]
    eq4 = checks.absolute("R_eff / h_ij vs eq. 4", ratio, expected,
                          float(np.hypot(ratio_error, expected_error)), "",
                          f"Tittley+2001 eq. 4, {mach}; printed a0 = 1e-9 cm; combined error")
    if not p.compare_with_paper:
        eq4 = checks.unjudged(eq4, "compare_with_paper is off (a smoke run)")
    alt, alt_error = (s["r_eff_alternative_mpc"] / s["h_ij_mpc"],
                      s["r_eff_alternative_error_mpc"] / s["h_ij_mpc"])
    remora = s["remora"]
    arithmetic = run_checks.arithmetic_h_ij(s["h_clump_mpc"], s["h_hot_mpc"])
    return [
        checks.lower_bound("drag opposes the motion (mean -F_x > 0)", s["drag_dyne"], 0.0,
                           "dyne", "physics: drag decelerates"),
        eq4,
        run_checks.alternative("R_eff / h_ij vs eq. 4", alt, expected,
                               float(np.hypot(alt_error, expected_error)), "",
                               f"Tittley+2001 eq. 4, {mach}; combined error"),
        checks.info("drag", s["drag_dyne"], "dyne", "measured; error: block standard error",
                    s["drag_error_dyne"]),
        checks.info("R_eff", s["r_eff_mpc"], "Mpc", "eq. 1 inverted, printed a0 = 1e-9 cm",
                    s["r_eff_error_mpc"]),
        checks.info(run_checks.ALTERNATIVE + "R_eff", s["r_eff_alternative_mpc"], "Mpc",
                    "eq. 1 inverted, a0 = 1e-10 cm", s["r_eff_alternative_error_mpc"]),
        checks.info("h_clump", s["h_clump_mpc"], "Mpc", "measured: median over the clump"),
        checks.info("h_hot", s["h_hot_mpc"], "Mpc", "measured: median, > 0.5 Mpc from clump"),
        checks.info("h_ij", s["h_ij_mpc"], "Mpc", f"{p.symmetrisation} mean of the two "
                    "(kernel: the larger, comparisons.drag.analysis.pair_length)"),
        checks.info("cross-section", s["cross_section_mpc2"], "Mpc^2",
                    "area of the union of 2 h_ij disks about the projected clump particles"),
        checks.info("Mach", s["mach"], "", "V / V_s, eq. 3"),
        checks.info("V", p.velocity_kms, "km/s", "imposed"),
        checks.info("T_hot", p.temperature_k, "K", "imposed"),
        *run_checks.remora_rows(remora, p),
        *run_checks.clump_state_rows(result, p),
        *run_checks.run_length_rows(p.compare_with_paper, s["steps_after_transient"],
                                    s["travel_after_transient_mpc"], arithmetic,
                                    remora["window_samples"], s["tau_int_steps"],
                                    remoras_claimed=abs(np.log(3.0 * s["mach"])) <= runs.MACH_MATCH),
        *diagnostics.rows(s["diagnostics"], p),
    ]


def tier_checks(summaries):
    """Across-case checks: eq. 4 over set 1, set 5, set 6 and the fixed-velocity remoras at the
    default setting, and the ablation's claims at every other setting (keyed on parameters)."""
    from ..drag import ablation, fixed_rows

    return ablation.tier_rows(summaries, Params, fixed_rows.paper_rows, ablation.FIXED_CLAIMS)


def tier_markdown(summaries):
    """The ablation matrix of the fixed-velocity claims (when the runs span several settings)."""
    from ..drag import ablation, fixed_rows

    cells, default = ablation.matrix(summaries, Params, fixed_rows.paper_rows,
                                     ablation.FIXED_CLAIMS, ablation.fixed_scatter)
    text = ablation.matrix_markdown(cells, default)
    return f"### Ablation matrix (fixed velocity)\n\n{text}\n" if text else ""


def tier_figure(summaries, out_dir):
    """Figure 2 of the paper from the set 1 models."""
    from pathlib import Path

    from ..drag.figures import figure2

    return figure2(summaries, Params, Path(out_dir) / "figure2_reff_vs_mach.png")


def discussion(summaries, rows):
    """The report's prose for this scene, every number and verdict taken from the rows."""
    from ..drag.report_text import fixed_discussion

    return fixed_discussion(summaries, rows)


def tiers():
    """{tier: {case: overrides}}: comparisons.drag.cases. A hook outside the run code (the code
    hash leaves it out: the cases only choose parameters, which every run records)."""
    from ..drag import cases

    return cases.fixed_tiers(Params)


def claims(summaries, rows):
    """The paper's statements this scene tests, for the report's first page."""
    from ..drag.claims import fixed_claims

    return fixed_claims(summaries, rows, NAME)
