"""Scene ``drag_decelerating``: the cold clump starts at V and slows in the hot medium.

Tittley et al. 2001 sets 2 and 3 (sec. 5.1.2-5.1.3): R_eff is fitted to the clump's V(t) by
integrating dV/dt = -F_D(V, R_eff)/M (eq. 1, reference.drag.fit_effective_radius), with the
printed a0 = 1e-9 cm (docs/design.md's reading; the alternative a0 = 1e-10 cm as info rows);
the measured h_clump, h_hot and h_ij give the Tables 1 and 2 columns, compared row by row with
the paper's. Remoras (sec. 5.2.1: 44 in the Mach 1/3 run, none at Mach 1 and 2) and the shell
of the hot-about-clump correlation function (Fig. 6: just beyond 2 h_ij, 100x overabundant,
~10 kpc wide) are measured in every run as comparisons.drag.remoras describes and judged in the
tier checks; a run too short to measure what it claims fails comparisons.drag.run_checks.
"""

import dataclasses
from dataclasses import dataclass

import numpy as np

from reference import drag as drag_law

from ..common import checks
from ..common.parameters import parameter
from ..drag import analysis
from ..drag import diagnostics
from ..drag import run_checks
from ..drag import setup

NAME = "drag_decelerating"
DESCRIPTION = "cold clump decelerating freely in the hot periodic medium (paper sets 2 and 3)"

# Bumped when metrics() gains rows, so that spf verify flags stored runs that lack them.
# 1: remoras, the correlation shell (interpolated width, radius in kpc), captured at one sample.
# 2: the printed a0 is primary ("R_eff" is its fit); remoras by residence and co-motion; the
#    stacked shell; the clump's state; the run-length rules.
# 3: the mechanism's diagnostics (comparisons.drag.diagnostics).
METRICS_VERSION = 3


@dataclass(frozen=True)
class Params(setup.DragParams):
    transient_fraction: float = parameter(0.1, "the fit skips this first fraction of the run "
                                          "(the flow forming)", minimum=0.0, below=1.0)
    # Kept on here (drag_fixed leaves it out): without it the remora counts rise (M=1/3 x1 over
    # eight paired seeds; Mach 1 went from 'none' to 3 in a full rebuild), while R_eff and
    # V_end/V_0 move within their scatter (benchmarks/results/medium_self_gravity.md), so the
    # paper's all-pairs AP3M stays
    medium_self_gravity: bool = parameter(True, "include the gravity of the hot medium on "
                                          "itself (the paper's AP3M computes every pair)")


initial_conditions = setup.initial_conditions
case_is_judged = setup.case_is_judged
parameter_problems, cost, box = setup.parameter_problems, setup.cost, setup.box


def physics(p):
    return [setup.hydro(p, split_viscosity=True), setup.gravity(p), *setup.repulsion(p),
            *setup.measurements(), setup.neighbourhood(p), diagnostics.hot_neighbourhood(p)]


def table_rows(p):
    """The paper's Table rows for this run when it is one of the paper's models (arithmetic,
    the paper's clump, at a Mach number of sets 2-3): Table 1 for a number-density factor,
    Table 2 for a mass-density factor, both for x1 (comparisons.drag.decelerating_rows)."""
    from ..drag import decelerating_rows, runs

    params = runs.resolved_parameters({"parameters": dataclasses.asdict(p)}, Params)
    if not decelerating_rows.paper_models([runs.Model(params, [])], Params,
                                          setup.ABLATION_OPTIONS):
        return []
    return decelerating_rows.table_rows_of(params)


def reference(p, t):
    return table_rows(p)


def summary(result, p):
    motion = result.records["clump"]
    t = motion["time"]
    keep = t >= p.transient_fraction * t[-1]  # the fit sees only the post-transient record
    v = motion["velocity"][keep, 0]
    mpc, kms = drag_law.MEGAPARSEC, setup.UNITS.velocity_cm_s
    fits = {a0: analysis.deceleration_fit(t[keep], v, p, a0=a0)
            for a0 in (drag_law.A0_PRINTED, drag_law.A0_ALTERNATIVE)}
    printed, alternative = fits[drag_law.A0_PRINTED], fits[drag_law.A0_ALTERNATIVE]
    h_clump, h_hot, h_ij = analysis.smoothing_lengths(result.particles, motion["centre"][-1], p)
    remora, _ = run_checks.remora_measurement(result, p, h_clump, h_hot, p.transient_fraction)
    path = motion["centre"][keep]
    steps = analysis.minimum_image(np.diff(path, axis=0), p.box_mpc)
    travel = float(np.linalg.norm(steps.sum(axis=0))) if len(steps) else 0.0
    return {"r_eff_mpc": printed.radius / mpc, "r_eff_error_mpc": printed.radius_error / mpc,
            "r_eff_alternative_mpc": alternative.radius / mpc,
            "r_eff_alternative_error_mpc": alternative.radius_error / mpc,
            "h_clump_mpc": h_clump, "h_hot_mpc": h_hot, "h_ij_mpc": h_ij,
            "mach": float(setup.mach(p)),
            "final_velocity_kms": float(motion["velocity"][-1, 0]),
            "fit_start_time": float(t[keep][0]),
            "fit_initial_velocity_kms": printed.initial_velocity / kms,
            "fit_initial_velocity_alternative_kms": alternative.initial_velocity / kms,
            "steps_after_transient": int(keep.sum()), "travel_after_transient_mpc": travel,
            "remora": remora, "diagnostics": diagnostics.measure(result, p, h_clump, h_hot)}


def figure(result, p, out_dir):
    """Figs. 4-6 of the paper from the final state, and V(t) with both drag-law fits."""
    from ..drag.figures import deceleration_panels, drag_figure

    s = summary(result, p)
    fits = [("printed a0 = 1e-9 cm", s["r_eff_mpc"], s["fit_initial_velocity_kms"],
             drag_law.A0_PRINTED),
            ("alternative a0 = 1e-10 cm", s["r_eff_alternative_mpc"],
             s["fit_initial_velocity_alternative_kms"], drag_law.A0_ALTERNATIVE)]
    return drag_figure(result, p, physics(p), out_dir, bottom=lambda axes: deceleration_panels(
        axes, result, p, fits, s["fit_start_time"], s["h_clump_mpc"], s["h_hot_mpc"]))


def table_comparison(row, r_eff, r_eff_error, h):
    """[(column name, paper (value, error), ours, our error, note)] for one Table row: the
    R_eff column with the Table 2 error convention (tittley2001.TableRow.r_eff_mpc_read)."""
    return [("R_eff [Mpc]", row.r_eff_mpc_read, r_eff, r_eff_error, row.r_eff_error_note),
            ("R_eff / h_clump", row.r_eff_over_h_clump, r_eff / h["h_clump"],
             r_eff_error / h["h_clump"], ""),
            ("R_eff / h_hot", row.r_eff_over_h_hot, r_eff / h["h_hot"],
             r_eff_error / h["h_hot"], ""),
            ("R_eff / h_ij", row.r_eff_over_h_ij, r_eff / h["h_ij"], r_eff_error / h["h_ij"], "")]


def metrics(result, p):
    s = summary(result, p)
    remora = s["remora"]
    rows = [
        checks.upper_bound("clump slows down (V_end / V_0)", s["final_velocity_kms"] /
                           p.velocity_kms, 1.0, "", "physics: drag decelerates"),
        checks.info("R_eff", s["r_eff_mpc"], "Mpc", "fit of V(t), printed a0 = 1e-9 cm",
                    s["r_eff_error_mpc"]),
        checks.info(run_checks.ALTERNATIVE + "R_eff", s["r_eff_alternative_mpc"], "Mpc",
                    "fit of V(t), a0 = 1e-10 cm", s["r_eff_alternative_error_mpc"]),
        checks.info("h_clump", s["h_clump_mpc"], "Mpc", "measured: median over the clump"),
        checks.info("h_hot", s["h_hot_mpc"], "Mpc", "measured: median, > 0.5 Mpc from clump"),
        checks.info("h_ij", s["h_ij_mpc"], "Mpc", f"{p.symmetrisation} mean of the two "
                    "(kernel: the larger, comparisons.drag.analysis.pair_length)"),
        checks.info("Mach", s["mach"], "", "V / V_s, eq. 3"),
        checks.info("V", p.velocity_kms, "km/s", "initial"),
        checks.info("T_hot", p.temperature_k, "K", "imposed"),
        checks.info("V_end / V_0", s["final_velocity_kms"] / p.velocity_kms, "",
                    "how far the clump slowed"),
        *run_checks.remora_rows(remora, p),
        *run_checks.clump_state_rows(result, p),
        *run_checks.run_length_rows(True, s["steps_after_transient"],
                                    s["travel_after_transient_mpc"],
                                    run_checks.arithmetic_h_ij(s["h_clump_mpc"], s["h_hot_mpc"]),
                                    remora["window_samples"],
                                    remoras_claimed=(p.number_density_factor == 1
                                                     and p.mass_density_factor == 1)),
        *diagnostics.rows(s["diagnostics"], p),
    ]
    h = {name: s[f"{name}_mpc"] for name in ("h_clump", "h_hot", "h_ij")}
    for row in table_rows(p):
        where = f"Tittley+2001 Table {row.table}, Mach {row.mach_label}, x{row.factor}"
        for name, (value, error), ours, our_error, note in table_comparison(
                row, s["r_eff_mpc"], s["r_eff_error_mpc"], h):
            # info here: the tier checks judge each Table row once, over the realisations
            rows.append(checks.info(f"{name} vs Table {row.table}", ours, "",
                                    f"{where}; printed a0; judged in the tier checks"
                                    + (f"; {note}" if note else ""),
                                    error=our_error, expected=value))
        for name, (value, error), ours, our_error, note in table_comparison(
                row, s["r_eff_alternative_mpc"], s["r_eff_alternative_error_mpc"], h):
            rows.append(run_checks.alternative(f"{name} vs Table {row.table}", ours, value,
                                               float(np.hypot(error, our_error)), "",
                                               where + (f"; {note}" if note else "")))
    return rows


def tiers():
    """{tier: {case: overrides}}: comparisons.drag.cases. A hook outside the run code (the code
    hash leaves it out: the cases only choose parameters, which every run records)."""
    from ..drag import cases

    return cases.decelerating_tiers(Params)


def tier_checks(summaries):
    """Tables 1-2 as realisation means, set 3's density exponents, remoras and the shell at the
    default setting, and the ablation's claims at every other setting (keyed on parameters)."""
    from ..drag import ablation, decelerating_rows

    return ablation.tier_rows(summaries, Params, decelerating_rows.paper_rows,
                              ablation.DECELERATING_CLAIMS)


def tier_markdown(summaries):
    """Tables 1 and 2 side by side with spf's values, and the ablation matrix."""
    from ..drag import ablation, decelerating_rows
    from ..drag.report_text import tables_side_by_side

    cells, default = ablation.matrix(summaries, Params, decelerating_rows.paper_rows,
                                     ablation.DECELERATING_CLAIMS, ablation.decelerating_scatter)
    text = ablation.matrix_markdown(cells, default)
    matrix = f"### Ablation matrix (decelerating)\n\n{text}\n" if text else ""
    return tables_side_by_side(summaries, Params) + matrix


def discussion(summaries, rows):
    """The report's prose for this scene, every number and verdict taken from the rows."""
    from ..drag.report_text import decelerating_discussion

    return decelerating_discussion(summaries, rows)


def claims(summaries, rows):
    """The paper's statements this scene tests, for the report's first page."""
    from ..drag.claims import decelerating_claims

    return decelerating_claims(summaries, rows, NAME)
