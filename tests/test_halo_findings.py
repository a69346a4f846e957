"""Set 4's checks across runs (comparisons.halo.findings) on made-up runs whose answers are
known: the energy and angular-momentum rules pass a clump that loses more than the collisionless
one by more than that clump's own change and fail one that does not (their controls, the light
collisionless clump in the gas clump's place, must fail); the midpoint rule is judged only where
the gas-only path is resolved; the long runs stay out of the paper's 1 Gyr comparisons."""

import numpy as np
import pytest

from comparisons.common import checks
from comparisons.halo import findings, paths
from comparisons.harness import verify

SOFTENING_KPC = 72.0
TIMES = np.round(np.arange(11) * 0.1, 1)


def run(species, n_halo=15000, mass=1.5e12, duration=1.0, drift=(0.0, 0.0), energy=-0.05,
        spin=-0.05, contour=float("nan")):
    """A summary whose path leaves the straight line x = -2.83 + t, y = 1 by drift (Mpc per Gyr
    along -x, -y), and whose orbital energy and angular momentum change linearly to the given
    values at 1 Gyr."""
    rows = []
    times = np.round(np.arange(int(round(duration / 0.1)) + 1) * 0.1, 1)
    for t in times:
        where = (-2.83 + t - drift[0] * t, 1.0 - drift[1] * t, 0.0)
        for axis, value in zip(paths.AXES, where):
            rows.append(checks.info(paths.path_row_name(axis, t), value, "Mpc", "").row())
        rows.append(checks.info(paths.energy_row_name(t), energy * t, "", "").row())
        rows.append(checks.info(paths.spin_row_name(t), spin * t, "", "").row())
        rows.append(checks.info(paths.work_row_name(t), 2.0 * energy * t, "", "").row())
    rows.append(checks.info(findings.CONTOUR_ROW, contour, "Gyr", "r = 1.25 Mpc").row())
    rows.append(checks.info("distance from the halo centre at end", 2.0, "Mpc", "").row())
    return {"case": f"{species} {n_halo} {duration}", "checks": rows,
            "parameters": {"n_halo": n_halo, "species": species, "clump_dark_mass_msun": mass,
                           "softening_kpc": SOFTENING_KPC, "duration_gyr": duration}}


def by_name(rows):
    return {r.check: r for r in rows}


def paper_runs(gas_energy=-0.5, gas_spin=-0.4, gas_drift=(0.0, 0.4), mixed_drift=(0.0, 0.02)):
    return [run("dark", energy=-0.05, spin=-0.03),
            run("gas", energy=gas_energy, spin=gas_spin, drift=gas_drift),
            run("mixed", drift=mixed_drift),
            run("dark", mass=2.3e11, energy=-0.01, spin=-0.01, drift=(0.0, 0.01))]


def test_a_gas_clump_that_loses_more_than_the_collisionless_one_passes_and_the_controls_fail():
    rows = by_name(findings.tier_rows(paper_runs()))
    energy = rows[f"15000 per species: {findings.NAMES['energy']}"]
    spin = rows[f"15000 per species: {findings.NAMES['spin']}"]
    assert energy.passed and spin.passed
    assert energy.measured == pytest.approx(-0.05 - -0.5)
    assert energy.tolerance == pytest.approx(0.05)  # the collisionless clump's largest |change|
    controls = [r for r in rows.values() if r.role == "control"]
    assert len(controls) == 2 and not any(r.passed for r in controls)


@pytest.mark.parametrize("gas_energy", [-0.05, -0.09, 0.2])
def test_a_gas_clump_without_drag_beyond_the_non_hydro_budget_fails_the_energy_rule(gas_energy):
    """The same loss as the collisionless clump, less than twice it, or a gain: all FAIL."""
    rows = by_name(findings.tier_rows(paper_runs(gas_energy=gas_energy)))
    assert not rows[f"15000 per species: {findings.NAMES['energy']}"].passed


def test_the_midpoint_rule_is_judged_only_where_the_gas_only_path_is_resolved():
    unresolved = by_name(findings.tier_rows(paper_runs(gas_drift=(0.0, 0.1))))
    separated = unresolved[f"15000 per species: {findings.NAMES['separated']}"]
    assert separated.role == "precondition" and not separated.passed
    assert unresolved[f"15000 per species: {findings.NAMES['mixed']}"].kind == "info"
    resolved = by_name(findings.tier_rows(paper_runs()))
    mixed = resolved[f"15000 per species: {findings.NAMES['mixed']}"]
    assert resolved[f"15000 per species: {findings.NAMES['separated']}"].passed
    # the mixed clump's 0.02 Mpc is below the softening: counted as one softening length
    assert mixed.measured == pytest.approx(SOFTENING_KPC * 1e-3 / 0.4) and mixed.passed


def test_the_long_runs_stay_out_of_the_paper_comparisons_and_state_the_contour_time():
    long = [run("dark", duration=3.0, energy=0.0, spin=0.0, contour=1.4),
            run("gas", duration=3.0, energy=-5.0, spin=-5.0, contour=2.6)]
    rows = findings.tier_rows(paper_runs() + long)
    assert sorted(findings.runs_by_role(paper_runs() + long)[15000]) == sorted(
        ["dark", "gas", "mixed", "dark light"])
    energy = by_name(rows)[f"15000 per species: {findings.NAMES['energy']}"]
    assert energy.measured == pytest.approx(0.45)  # the 1 Gyr runs, not the long ones
    reached = {r.check: r.measured for r in rows if r.check.endswith("inner contour")}
    assert reached == {"15000 per species, 3 Gyr: dark clump first reaches the inner contour": 1.4,
                       "15000 per species, 3 Gyr: gas clump first reaches the inner contour": 2.6}


def test_each_control_row_of_the_tier_checks_is_a_control_claim_and_counted_apart():
    rows = [{**c.row(), "scene": "cluster_infall", "case": "tier"}
            for c in findings.tier_rows(paper_runs())]

    class Scene:
        NAME = "cluster_infall"

    claims = verify.tier_control_claims(Scene, rows)
    assert len(claims) == 2 and all(c.verdict == "FAIL" for c in claims)
    tally = verify.counts(rows)["controls"]
    assert tally == {"cases": 2, "failed": 2, "passed_wrongly": []}


def test_the_non_drag_margin_is_the_collisionless_clumps_largest_change_not_its_last():
    """A collisionless clump whose energy wanders to +0.3 mid-run and back to +0.01: the margin
    is 0.3, so a gas clump that loses 0.2 more than it fails (0.2 < 0.3)."""
    runs = paper_runs(gas_energy=-0.19)
    wander = {paths.energy_row_name(t): 0.3 * np.sin(np.pi * t) + 0.01 * t for t in TIMES}
    for row in runs[0]["checks"]:
        row["measured"] = wander.get(row["check"], row["measured"])
    energy = by_name(findings.tier_rows(runs))[f"15000 per species: {findings.NAMES['energy']}"]
    assert energy.tolerance == pytest.approx(0.3, rel=0.02)
    assert energy.measured == pytest.approx(0.01 + 0.19) and not energy.passed
