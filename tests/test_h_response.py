"""The h-response experiment's reading (comparisons.drag.h_response): a pinned R_eff is 'not
supported', a separation that opens with the lag is 'supported', a missing setting gives no
verdict; and its rows reach the tier and its paragraph the discussion."""

import numpy as np
import pytest

from comparisons.drag import cases, h_response
from comparisons.scenes import drag_fixed
from tests.test_drag_tiers import fixed_values, rows_by_name, summary

DRAGS = {"kernel": 8.0, "arithmetic": 7.0, "geometric": 6.6, "harmonic": 6.0}  # 1e35 dyne


def set5_runs(setting, radius_of, drags=DRAGS, steps=500):
    """Set 5's four means in three realisations at one setting; R_eff from radius_of(mean)."""
    out = []
    for name, drag in drags.items():
        for seed in (0, 1, 2):
            overrides = {"symmetrisation": name, "temperature_k": cases.PRIMARY_T,
                         "velocity_kms": cases.velocity(1.0, cases.PRIMARY_T), **setting}
            if seed:
                overrides.update(glass_seed=seed, clump_seed=seed)
            values = fixed_values(drag * 1e35 * (1 + 0.02 * (seed - 1)))
            values["R_eff"] = (radius_of(name) * (1 + 0.01 * (seed - 1)), 0.005)
            values["correlation shell: radius"] = 1e3 * radius_of(name) * 0.8
            values["correlation shell: radius / 2 h_ij"] = 0.85
            s = summary(drag_fixed, f"{setting} {name} {seed}", overrides, values)
            s["steps"] = steps
            out.append(s)
    return out


def pinned(name):
    return 0.14


def following(name):  # R_eff proportional to each mean's h_ij
    return 0.14 * {"kernel": 1.1, "arithmetic": 1.0, "geometric": 0.89, "harmonic": 0.79}[name]


def experiment(courant_radius):
    return (set5_runs({}, pinned) + set5_runs(cases.H_RESPONSE_SETTINGS[0], courant_radius,
                                               steps=250)
            + set5_runs(cases.H_RESPONSE_SETTINGS[1], pinned))


def verdict_of(summaries):
    from comparisons.drag import ablation, runs

    models = runs.models_of(ablation.claiming(runs.runs_from(summaries, drag_fixed.Params)))
    found = h_response.measure(models, drag_fixed.Params)
    return found, h_response.verdict(found)


def test_a_pinned_radius_does_not_support_the_lead():
    found, outcome = verdict_of(experiment(pinned))
    assert outcome == "not supported"
    assert found["defaults"]["S"][0] == pytest.approx(1.0)
    assert set(found) == {"defaults", "courant x2", "exact h"}


def test_a_separation_that_opens_with_the_lag_supports_it():
    found, outcome = verdict_of(experiment(following))
    assert outcome == "supported"
    assert found["courant x2"]["S"][0] == pytest.approx(1 / 0.79, rel=1e-3)
    assert h_response.rise(found, "S") > h_response.LEAD_SIGNIFICANCE
    # the approach per step doubles with half the steps
    assert found["courant x2"]["approach"][0] == pytest.approx(
        2 * found["defaults"]["approach"][0])


def test_no_verdict_without_every_setting_and_mean():
    assert verdict_of(set5_runs({}, pinned))[1] is None
    three = {k: v for k, v in DRAGS.items() if k != "geometric"}
    partial = (set5_runs({}, pinned, three)
               + set5_runs(cases.H_RESPONSE_SETTINGS[0], following, three))
    assert verdict_of(partial)[1] is None


def test_the_rows_and_the_paragraph_reach_the_tier():
    summaries = experiment(following)
    rows = rows_by_name(drag_fixed.tier_checks(summaries))
    lead = next(r for name, r in rows.items() if name.startswith("h-response: the pinning"))
    assert lead.kind == "info" and lead.measured > h_response.LEAD_SIGNIFICANCE
    assert "supported" in lead.reference
    assert np.isfinite(rows["h-response [exact h]: drag ratio kernel / harmonic"].measured)
    from comparisons.common.checks import from_row

    per_run = [from_row(r) for s in summaries for r in s["checks"]]
    text = drag_fixed.discussion(summaries, per_run + list(rows.values()))
    assert "The pinning lead is **supported**" in text
    assert "| kernel / harmonic drag (paper 2.4) |" in text


def set6_reading_runs(drag_of):
    """Every set-6 reading, compact and extended, three realisations; drag_of(key, kind)."""
    out = []
    for key in cases.SET6_READINGS:
        mach, temperature, symmetrisation = key
        for kind, extra in (("compact", {}),
                            ("extended", {"clump_repulsion_kpc": cases.SET6_REPULSION_KPC})):
            for seed in (0, 1, 2):
                overrides = {"temperature_k": temperature, "symmetrisation": symmetrisation,
                             "velocity_kms": cases.velocity(mach, temperature), **extra}
                if seed:
                    overrides.update(glass_seed=seed, clump_seed=seed)
                out.append(summary(drag_fixed, f"{key} {kind} {seed}", overrides,
                                   fixed_values(drag_of(key, kind) * (1 + 0.02 * (seed - 1)))))
    return out


def test_set6_readings_are_info_rows_and_name_the_consistent_reading():
    from comparisons.drag import set6_readings

    summaries = set6_reading_runs(lambda key, kind: (3.3e35 if kind == "compact" else 4.0e35))
    rows = rows_by_name(drag_fixed.tier_checks(summaries))
    mine = {n: r for n, r in rows.items() if n.startswith(set6_readings.PREFIX)}
    assert mine and all(r.kind == "info" for r in mine.values())
    assert len({n.split("]")[0] for n in mine}) == len(cases.SET6_READINGS)
    # the paper's set-5 harmonic drag is 6.0e35: the only reading its numbers make consistent
    assert set6_readings.consistent_readings({n: r.measured for n, r in rows.items()}) == [
        "Mach 1, 1e+08 K, harmonic"]
    ratio = rows["set 6 reading [Mach 1/3, 1e+08 K, arithmetic]: drag ratio compact / extended"]
    assert ratio.measured == pytest.approx(3.3 / 4.0) and ratio.expected == pytest.approx(
        6.0 / 4.2)
    text = drag_fixed.discussion(summaries, list(rows.values()))
    assert "under Mach 1, 1e+08 K, harmonic." in text
    assert "more than the extended one under no reading" in text


def test_no_set6_reading_rows_without_both_clumps():
    from comparisons.drag import set6_readings

    compact_only = [s for s in set6_reading_runs(lambda key, kind: 5e35)
                    if "extended" not in s["case"]]
    rows = rows_by_name(drag_fixed.tier_checks(compact_only))
    assert not any(n.startswith(set6_readings.PREFIX) for n in rows)


def test_the_experiments_are_info_claims_on_the_first_page():
    from comparisons.drag.claims import experiment_claims

    summaries = experiment(following) + set6_reading_runs(
        lambda key, kind: (3.3e35 if kind == "compact" else 4.0e35))
    rows = [dict(r.row(), case="tier") for r in drag_fixed.tier_checks(summaries)]
    made = experiment_claims(rows, "drag_fixed")
    assert [c.verdict for c in made] == ["INFO", "INFO"]
    assert made[0].measured.startswith("supported: K/H")
    # the consistent reading, and set 6's own claim under it (made-up drags 3.3e35 / 4.0e35;
    # the paper's 6.0e35 / 4.2e35)
    assert made[1].measured == ("the paper's own numbers give it under Mach 1, 1e+08 K, harmonic;"
                                " there spf's compact / extended is 0.825 (paper 1.43)")
    assert experiment_claims([], "drag_fixed") == []


def test_the_experiment_cases_are_the_models_the_experiments_read():
    """Every case of cases.experiment_cases is a model h_response, mechanism or set6_readings
    reads: set 5 at each h-response and mechanism setting in all four means, and both clumps at
    each reading but the judged one, three realisations each."""
    from comparisons.drag import mechanism

    experiments = cases.experiment_cases()
    seeds = len(cases.setup.REALISATION_SEEDS)
    h_cases = [o for o in experiments.values() if "courant" in o or "smoothing" in o]
    assert len(h_cases) == len(cases.H_RESPONSE_SETTINGS) * len(h_response.MEANS) * seeds
    m_cases = [o for o in experiments.values()
               if "medium_h_floor" in o or "h_change_limit" in o]
    assert len(m_cases) == len(cases.MECHANISM_SETTINGS) * len(mechanism.MEANS) * seeds
    readings = [o for o in experiments.values() if o not in h_cases and o not in m_cases]
    assert len(readings) == (len(cases.SET6_READINGS) - 1) * 2 * seeds
    assert {(o["temperature_k"], o["symmetrisation"]) for o in readings} == {
        (t, s) for _, t, s in cases.SET6_READINGS}
