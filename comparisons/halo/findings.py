"""The paper's findings for set 4 (Tittley et al. 2001 sec. 1 and Fig. 1), each a measurable
comparison across the cluster_infall runs, with the claims and the prose of the report.

The paper states directions, not sizes, so each comparison is stated as the smallest test of
the words, with its margin named:
1. "For the gas halo on its own, the drag forces ... pull the clump rapidly into the center":
   at each resolution the gas-only clump ends closer to the halo's centre than the collisionless
   clump, by at least one softening length (positions are not resolved more finely).
2. "the gas is bound to the dark matter and goes where the dark matter takes it": the mixed
   clump's path stays nearer the collisionless clump's than the gas-only clump's does, by the
   midpoint rule: its greatest separation from the collisionless path is at most half the
   gas-only clump's.
3. "The drag rate is also clearly affected by the resolution of the halo, increasing the drag at
   lower resolutions": the work the hydro forces do on the gas-only clump (a loss) is larger at
   low than at high resolution, over the time both runs cover (ratio > 1).
4. "a collisionless clump of the same mass as the gas-only traces nearly the same path as the
   more massive collisionless clump": by the same midpoint rule, its greatest separation from
   the massive collisionless clump's path is at most half the gas-only clump's.
Separations are between the runs' path samples (every 0.1 Gyr, comparisons.halo.paths) over
the time both runs reached.
"""

import numpy as np

from ..common import checks
from . import paths
from .figures import role

MIDPOINT = 0.5  # path A follows B rather than C when max|A - B| <= max|C - B| / 2
MORE_DRAG_RATIO = 1.0  # "more" drag: the paper gives a direction, not a size
NAMES = {"closer": "gas-only clump ends closer to the centre than the collisionless one",
         "mixed": "mixed clump's path stays near the collisionless clump's",
         "resolution": "gas-only clump loses more to drag at low than at high resolution",
         "light": "collisionless clump of the gas-only mass follows the massive one's path"}


def runs_by_role(summaries):
    """{n_halo: {role: summary}} from the runs' recorded parameters."""
    out = {}
    for s in summaries:
        p = s["parameters"]
        out.setdefault(int(p["n_halo"]), {})[role(p)] = s
    return out


def path_of(summary):
    return paths.sampled_path(summary["checks"])


def separation(a, b):
    """(largest |a(t) - b(t)| over the samples both paths have [Mpc], last common time)."""
    times = sorted(set(a) & set(b))
    if len(times) < 2:
        return float("nan"), float("nan")
    return float(max(np.linalg.norm(a[t] - b[t]) for t in times)), times[-1]


def softening_mpc(summary):
    return float(summary["parameters"]["softening_kpc"]) * 1e-3


def tier_rows(summaries):
    rows = []
    runs = runs_by_role(summaries)
    for n, by in sorted(runs.items()):
        label = f"{n} per species"
        if "dark" in by and "gas" in by:
            dark, gas = path_of(by["dark"]), path_of(by["gas"])
            times = sorted(set(dark) & set(gas))
            t = times[-1] if times else float("nan")
            margin = (np.linalg.norm(dark[t]) - np.linalg.norm(gas[t])) if times else np.nan
            rows.append(checks.lower_bound(
                f"{label}: {NAMES['closer']}", margin, softening_mpc(by["gas"]), "Mpc",
                f"Tittley+2001 sec. 1, Fig. 1; r(collisionless) - r(gas only) at t = {t:.1f} "
                "Gyr, at least one softening length (positions are resolved no finer)"))
            gas_gap, _ = separation(gas, dark)
            rows.append(checks.info(f"{label}: gas-only path's largest separation from the "
                                    "collisionless path", gas_gap, "Mpc", "path samples"))
            for key, other in (("mixed", "mixed"), ("light", "dark light")):
                if other not in by:
                    continue
                gap, t_common = separation(path_of(by[other]), dark)
                rows.append(checks.upper_bound(
                    f"{label}: {NAMES[key]}", gap / gas_gap, MIDPOINT, "",
                    f"Tittley+2001 sec. 1; max separation from the collisionless path / the "
                    f"gas-only clump's ({gap:.3f} / {gas_gap:.3f} Mpc, to t = {t_common:.1f} "
                    "Gyr); the midpoint rule"))
    gas_runs = {n: by["gas"] for n, by in runs.items() if "gas" in by}
    if len(gas_runs) >= 2:
        low, high = min(gas_runs), max(gas_runs)
        work_low, work_high = (paths.sampled_work(gas_runs[n]["checks"]) for n in (low, high))
        common = sorted(set(work_low) & set(work_high) - {0.0})
        if common:
            t = common[-1]
            ratio = work_low[t] / work_high[t]
            rows.append(checks.lower_bound(
                NAMES["resolution"], ratio, MORE_DRAG_RATIO, "",
                f"Tittley+2001 sec. 1, Fig. 1; hydro work on the clump, {low} / {high} per "
                f"species, at t = {t:.1f} Gyr ({work_low[t]:.4g} / {work_high[t]:.4g} of "
                "V0^2/2); the paper gives a direction, not a size"))
    return rows


def claims(summaries, rows):
    from ..harness.claims import PAPER, from_rows, row_value, select
    from ..scenes.cluster_infall import PAPER_CASES

    if not any(s["case"].split(" (")[0] in PAPER_CASES for s in summaries):
        return []  # a smoke run (the quick tier) tests the machinery, not the paper's findings
    tier = [r for r in rows if r["case"] == "tier"]
    out = []
    figure = "cluster_infall_figure1.png"
    for key, reference in (
            ("closer", "the gas-only clump is dragged into the centre (sec. 1, Fig. 1)"),
            ("mixed", "the gas goes where the dark matter takes it (sec. 1)"),
            ("resolution", "more drag at lower resolution (sec. 1, Fig. 1)"),
            ("light", "a collisionless clump of the gas mass traces nearly the same path "
                      "(sec. 1)")):
        matched = select(tier, contains=NAMES[key])
        # one value per resolution: the claim's verdict rests on every row, so show each
        measured = "; ".join(f"{r['check'].split(': ')[0]}: {row_value(r)}"
                             if ": " in r["check"] else row_value(r) for r in matched)
        out.append(from_rows(PAPER, f"Set 4: {NAMES[key]}", matched, "cluster_infall",
                             reference=f"Tittley+2001: {reference}", measured=measured,
                             figure=figure,
                             caption="Figure 1 reproduced: paths in the orbital plane"))
    return out


def _value(rows, name, case=None):
    for r in rows:
        if r["check"] == name and (case is None or r["case"] == case):
            return r["measured"]
    return float("nan")


def discussion(summaries, rows):
    """Prose for the report, every number from the rows and runs."""
    from ..scenes.cluster_infall import PAPER_CASES

    if not any(s["case"].split(" (")[0] in PAPER_CASES for s in summaries):
        return ("This tier runs set 4 only as a smoke case (" + ", ".join(
            f"'{s['case']}': {s['n_particles']} particles, {s['steps']} steps" for s in summaries)
            + "): it exercises the halo, the clump, the core's path and the hydro work, not "
            "the paper's findings, which the full tier's runs judge.")
    runs = runs_by_role(summaries)
    lines = []
    for n, by in sorted(runs.items()):
        parts = []
        for name in ("dark", "gas", "mixed", "dark light"):
            if name in by:
                case = by[name]["case"]
                parts.append(f"{name} {_value(rows, 'distance from the halo centre at end', case):.2f} "
                             f"Mpc after {_value(rows, 'time reached', case):.2g} Gyr")
        lines.append(f"With {n} halo particles per species the clumps end at " + "; ".join(parts)
                     + " from the halo's centre.")
    tier = [r for r in rows if r["case"] == "tier" and r["kind"] != "info"]
    for r in tier:
        verdict = "holds" if r["passed"] else "does not hold"
        lines.append(f"'{r['check']}' {verdict}: measured {r['measured']:.3g} against "
                     f"{r['tolerance']:.3g} ({r['reference']}).")
    if not any(NAMES["resolution"] in r["check"] for r in tier):
        lines.append("The resolution comparison is not made in this tier: it needs the gas-only "
                     "clump at both resolutions over a common time (the full tier's high-resolution "
                     "case).")
    for s in summaries:
        case = s["case"]
        lines.append(f"Run '{case}': {s['steps']} steps, "
                     f"{_value(rows, 'wall time per step', case):.2f} s per step, "
                     f"{_value(rows, 'steps per Gyr', case):.0f} steps per Gyr "
                     f"({s['n_particles']} particles).")
    return "\n\n".join(lines)
