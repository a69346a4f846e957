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
5. What Fig. 1's paths show, in the quantities a path's shape follows from (issue 24): at each
   resolution the gas-only clump loses more specific orbital energy, and more angular momentum,
   than the collisionless clump over the same time, by at least the collisionless clump's own
   largest change over that time (NON_HYDRO_MARGIN): dynamical friction, the live halo's
   departure from the model potential and the integration's error, none of them the gas's drag.
   Position alone cannot show it in 1 Gyr: a clump stopped dead at 2.5 Mpc falls only ~0.2 Mpc
   in that time.
Separations are between the runs' path samples (every 0.1 Gyr, comparisons.halo.paths) over
the time both runs reached. A separation below the softening length is not resolved
(RESOLUTION_FLOOR): the midpoint rule counts it as one softening length, and it is judged only
where the gas-only path leaves the collisionless one by at least 2 softening lengths (a
precondition row), since otherwise half that separation is below the resolution.

Each energy and angular-momentum rule has a negative control at low resolution: the
collisionless clump of the gas-only mass put in the gas-only clump's place, which loses less
than the massive one (dynamical friction scales with the mass) and must FAIL.

The long runs (cluster_infall.LONG_CASES, low resolution, past the paper's 1 Gyr) are kept out
of the paper's comparisons; they state when each clump first reaches Fig. 1's inner contour.
"""

from dataclasses import replace

import numpy as np

from ..common import checks
from . import paths
from .figures import role

MIDPOINT = 0.5  # path A follows B rather than C when max|A - B| <= max|C - B| / 2
MORE_DRAG_RATIO = 1.0  # "more" drag: the paper gives a direction, not a size
# a separation is resolved no finer than the softening length (the force is smoothed on it)
RESOLUTION_FLOOR = 1.0  # in softening lengths
# the gas-only clump's loss must exceed the collisionless one's by that clump's largest own
# change: the changes that are not drag (dynamical friction, the live halo against the model
# potential, integration error) are measured by it, and the paper gives a direction, not a size
NON_HYDRO_MARGIN = 1.0
PAPER_DURATION_GYR = 1.0  # Fig. 1's paths: "followed for 1 Gyr"
CONTOUR_ROW = "time of first reaching the inner contour of Fig. 1"  # the runs' row
# the long runs' tier rows: "{resolution}, {length}: {role}" + one of these
REACHES = " clump first reaches the inner contour"
ENDS = " clump's distance from the centre at the end"
NAMES = {"closer": "gas-only clump ends closer to the centre than the collisionless one",
         "mixed": "mixed clump's path stays near the collisionless clump's",
         "resolution": "gas-only clump loses more to drag at low than at high resolution",
         "light": "collisionless clump of the gas-only mass follows the massive one's path",
         "energy": "gas-only clump loses more orbital energy than the collisionless one",
         "spin": "gas-only clump loses more angular momentum than the collisionless one",
         "separated": "gas-only path leaves the collisionless one by at least 2 softening "
                      "lengths"}
# each orbit rule's per-run rows: (their name at t, the change's units, what they hold)
ORBIT = {"energy": (paths.energy_row_name, "V0^2/2", "specific orbital energy"),
         "spin": (paths.spin_row_name, "L0", "specific angular momentum |r x v|")}


def is_long(summary):
    return float(summary["parameters"].get("duration_gyr", PAPER_DURATION_GYR)) \
        > PAPER_DURATION_GYR * (1 + 1e-9)


def runs_by_role(summaries):
    """{n_halo: {role: summary}} of the paper's runs (1 Gyr) from their recorded parameters."""
    out = {}
    for s in summaries:
        if is_long(s):
            continue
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


def orbit_loss_row(name, key, dark, other, role="physics"):
    """lower_bound: [change(collisionless) - change(other)] at the last common sample, at least
    NON_HYDRO_MARGIN times the collisionless clump's largest own |change| over the samples up to
    then (its change wanders by ~0.1 V0^2/2 over the Gyr: the value at the end alone can be
    small by chance)."""
    row_name, units, what = ORBIT[key]
    a, b = ({t: _number(v) for t, v in paths.sampled(s["checks"], row_name).items()}
            for s in (dark, other))
    common = sorted(set(a) & set(b) - {0.0})
    t = common[-1] if common else float("nan")
    loss = a[t] - b[t] if common else float("nan")
    margin = (NON_HYDRO_MARGIN * max(abs(a[u]) for u in a if u <= t) if common
              else float("nan"))
    return checks.lower_bound(
        name, loss, margin, units,
        f"Tittley+2001 sec. 1, Fig. 1 (the drag pulls the clump into the centre); {what}: "
        f"change(collisionless) - change(this clump) at t = {t:.1f} Gyr "
        f"({a.get(t, np.nan):.4g} - {b.get(t, np.nan):.4g}), at least the collisionless "
        "clump's largest own |change| to then (what is not drag: dynamical friction, the live "
        "halo against the model potential, integration error)", role=role)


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
            floor = RESOLUTION_FLOOR * softening_mpc(by["gas"])
            rows.append(checks.lower_bound(
                f"{label}: {NAMES['closer']}", margin, floor, "Mpc",
                f"Tittley+2001 sec. 1, Fig. 1; r(collisionless) - r(gas only) at t = {t:.1f} "
                "Gyr, at least one softening length (positions are resolved no finer)"))
            for key in ("energy", "spin"):
                rows.append(orbit_loss_row(f"{label}: {NAMES[key]}", key, by["dark"],
                                           by["gas"]))
                if "dark light" in by:
                    rows.append(orbit_loss_row(
                        f"{label}: control: collisionless clump of the gas-only mass in the "
                        f"gas-only clump's place, by the {key} rule", key, by["dark"],
                        by["dark light"], role="control"))
            gas_gap, _ = separation(gas, dark)
            rows.append(checks.info(f"{label}: gas-only path's largest separation from the "
                                    "collisionless path", gas_gap, "Mpc", "path samples"))
            resolved = checks.lower_bound(
                f"{label}: {NAMES['separated']}", gas_gap, 2.0 * floor, "Mpc",
                "the midpoint rule compares half the gas-only clump's separation with the "
                "others': both must be resolved (one softening length each)",
                role="precondition")
            rows.append(resolved)
            for key, other in (("mixed", "mixed"), ("light", "dark light")):
                if other not in by:
                    continue
                gap, t_common = separation(path_of(by[other]), dark)
                row = checks.upper_bound(
                    f"{label}: {NAMES[key]}", max(gap, floor) / gas_gap, MIDPOINT, "",
                    f"Tittley+2001 sec. 1; max separation from the collisionless path / the "
                    f"gas-only clump's ({gap:.3f} / {gas_gap:.3f} Mpc, to t = {t_common:.1f} "
                    f"Gyr, a separation below {floor:.3f} Mpc counted as {floor:.3f}: the "
                    "softening); the midpoint rule")
                if not resolved.passed:  # an info row's tolerance column is its error: none
                    row = replace(checks.unjudged(
                        row, f"the gas-only path stays within {2 * floor:.3f} Mpc of the "
                             "collisionless one: not resolved"), tolerance=float("nan"))
                rows.append(row)
    rows += long_rows(summaries)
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


def _number(value):
    """A stored row's value: NaN is stored as null."""
    return float("nan") if value is None else float(value)


def long_rows(summaries):
    """Info rows of the long runs: when each clump first reaches Fig. 1's inner contour, and
    where it is at the end."""
    rows = []
    for s in sorted((s for s in summaries if is_long(s)), key=lambda s: s["case"]):
        p = s["parameters"]
        label = f"{int(p['n_halo'])} per species, {float(p['duration_gyr']):g} Gyr: {role(p)}"
        values = {r["check"]: r for r in s["checks"]}
        reached = values.get(CONTOUR_ROW)
        if reached is not None:
            rows.append(checks.info(f"{label}{REACHES}",
                                    _number(reached["measured"]), "Gyr", reached["reference"]))
        end = values.get("distance from the halo centre at end")
        if end is not None:
            rows.append(checks.info(f"{label}{ENDS}",
                                    _number(end["measured"]), "Mpc", "clump core - halo centre"))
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
                      "(sec. 1)"),
            ("energy", "the drag pulls the clump into the centre (sec. 1, Fig. 1): it loses "
                       "orbital energy the collisionless clump keeps"),
            ("spin", "the drag pulls the clump into the centre (sec. 1, Fig. 1): it loses "
                     "angular momentum the collisionless clump keeps")):
        matched = select(tier, contains=NAMES[key])
        # one value per resolution: the claim's verdict rests on every row, so show each
        measured = "; ".join(f"{r['check'].split(': ')[0]}: {row_value(r)}"
                             + (" (not judged: not resolved)" if r["kind"] == "info" else "")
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
    reached = [r for r in rows if r["case"] == "tier" and r["check"].endswith(REACHES)]
    ends = {r["check"].replace(ENDS, ""): r["measured"] for r in rows
            if r["case"] == "tier" and r["check"].endswith(ENDS)}
    if reached:
        parts = []
        for r in reached:
            label = r["check"].replace(REACHES, "")
            parts.append(f"{label} clump " + (
                f"first reaches Fig. 1's inner contour at {r['measured']:.2f} Gyr"
                if np.isfinite(r["measured"]) else "never reaches Fig. 1's inner contour")
                + (f" and ends {ends[label]:.3g} Mpc from the centre" if label in ends else ""))
        lines.append("Past the paper's 1 Gyr: " + "; ".join(parts)
                     + f" (the contour: {reached[0]['reference']}).")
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
