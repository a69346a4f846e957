"""The drag suite's checks across cases, on constructed summaries: keyed on the runs' parameters
(renaming a case changes no row), realisations averaged once per model, the printed reading
judged and the alternative reading info, and the ablation's rows and matrix."""

import dataclasses

import numpy as np
import pytest

from comparisons.drag import ablation, cases, decelerating_rows, fixed_rows, runs, setup
from comparisons.drag.run_checks import ALTERNATIVE
from comparisons.scenes import drag_decelerating, drag_fixed
from reference import drag as drag_law
from spf.symmetrisation import SYMMETRISATIONS


def summary(scene, case, overrides, values):
    """A stored-run summary as spf verify hands it over: resolved parameters and check rows."""
    p = scene.Params(**overrides)
    rows = [{"check": name, "measured": value[0] if isinstance(value, tuple) else value,
             "tolerance": value[1] if isinstance(value, tuple) else float("nan"), "kind": "info",
             "expected": float("nan"), "units": "", "reference": "", "case": case}
            for name, value in values.items()]
    return {"case": case, "parameters": dataclasses.asdict(p), "overrides": overrides,
            "checks": rows}


def fixed_values(drag, h_ij=0.066, remoras=0.0):
    """The per-run rows the fixed-velocity tier rows read (drag in dyne, block error 10 %)."""
    return {"drag": (drag, 0.1 * drag), "R_eff": (0.15, 0.01),
            ALTERNATIVE + "R_eff": (0.02, 0.001), "h_ij": h_ij, "remoras": remoras,
            "cross-section": 0.05}


def set5(symmetrisation, drag, seed=0, name=None, temperature=1e8):
    overrides = {"symmetrisation": symmetrisation, "temperature_k": temperature,
                 "velocity_kms": cases.velocity(1.0, temperature)}
    if seed:
        overrides.update(glass_seed=seed, clump_seed=seed)
    return summary(drag_fixed, name or f"set5 {symmetrisation} seed={seed}", overrides,
                   fixed_values(drag))


def rows_by_name(rows):
    return {r.check: r for r in rows}


def test_realisations_are_averaged_and_the_order_needs_significance():
    # kernel clearly above; arithmetic and harmonic equal within their scatter
    values = {"kernel": (20.0, 21.0, 19.0), "arithmetic": (10.0, 12.0, 8.0),
              "harmonic": (9.0, 12.0, 6.0), "geometric": (9.5, 12.0, 7.0)}
    summaries = [set5(name, drag * 1e35, seed) for name, drags in values.items()
                 for seed, drag in enumerate(drags)]
    rows = rows_by_name(drag_fixed.tier_checks(summaries))
    label = "set 5 (T = 1e+08 K)"
    assert rows[f"{label} drag, kernel: mean of 3"].measured == pytest.approx(20e35)
    order = next(r for name, r in rows.items() if name.startswith(f"{label}: order kernel"))
    assert order.judged and not order.passed  # arithmetic - harmonic = 1 +- ~2.5
    between = next(r for name, r in rows.items() if "geometric drag between" in name)
    assert between.kind == "info"  # arithmetic and harmonic unresolved: nothing to lie between
    ratio = rows[f"{label} drag ratio kernel / harmonic"]
    assert ratio.judged and ratio.measured == pytest.approx(20.0 / 9.0)
    assert rows["realisation scatter of one drag (relative)"].measured > 0


def test_the_alternative_medium_gives_info_rows_with_the_papers_value_and_an_error():
    summaries = [set5(name, 1e35, temperature=1e7) for name in ("kernel", "arithmetic",
                                                                   "harmonic")]
    rows = drag_fixed.tier_checks(summaries)
    alternative = [r for r in rows if r.check.startswith(ALTERNATIVE)]
    assert alternative and all(r.kind == "info" for r in alternative)
    kernel = next(r for r in alternative if r.check.endswith("drag, kernel"))
    assert kernel.expected == 1.4e36  # the paper's value in the expected column
    assert kernel.tolerance == pytest.approx(fixed_rows.SET5_DRAG_RELATIVE_TOLERANCE * 1.4e36)
    assert not [r for r in rows if r.judged]  # nothing judged: the primary medium did not run


def test_renaming_cases_changes_no_row():
    """The rows are keyed on the runs' parameters: the same runs under other case names (and in
    another order) give the same rows, row for row."""
    rng = np.random.default_rng(0)
    summaries = []
    for name in SYMMETRISATIONS:
        for seed in setup.REALISATION_SEEDS:
            summaries.append(set5(name, rng.uniform(5, 10) * 1e35, seed))
    for temperature, machs in cases.SET1_MACHS.items():
        for mach in machs:
            summaries.append(summary(drag_fixed, f"set1 {temperature} {mach}", {
                "temperature_k": temperature, "velocity_kms": cases.velocity(mach, temperature)},
                fixed_values(rng.uniform(1, 5) * 1e35, remoras=float(rng.integers(0, 50)))))
    renamed = [{**s, "case": f"renamed {k}"} for k, s in enumerate(summaries)][::-1]
    original = [r.row() for r in drag_fixed.tier_checks(summaries)]
    again = [r.row() for r in drag_fixed.tier_checks(renamed)]
    assert original == again and len(original) > 20


def test_a_model_run_twice_enters_once_with_its_longest_run():
    short = summary(drag_fixed, "a", {"travel_mpc": 0.6, "track_grazers": 12},
                    fixed_values(1e35))
    long = summary(drag_fixed, "b", {"travel_mpc": 1.2}, fixed_values(2e35))
    other_seed = summary(drag_fixed, "c", {"glass_seed": 1, "clump_seed": 1}, fixed_values(3e35))
    models = runs.models_of(runs.runs_from([short, long, other_seed], drag_fixed.Params))
    assert len(models) == 1 and models[0].n == 2
    assert list(models[0].values("drag")) == [2e35, 3e35]


def test_cases_that_repeat_a_model_are_merged():
    full = drag_fixed.tiers()["full"]
    keys = [(runs.physics_key(runs.resolved_parameters({"overrides": o}, drag_fixed.Params)),
             o.get("glass_seed", 0)) for o in full.values()]
    assert len(keys) == len(set(keys))
    # set 1 at Mach 1/3 is set 6's compact clump; set 1 at Mach 1 is set 5's arithmetic run
    assert not any(name.startswith("set1") and "M=0.333" in name for name in full)


def deceleration(case, overrides, radius, h=(0.036, 0.096, 0.066), remoras=0.0, peak=3.0):
    values = {"R_eff": (radius, 0.001), ALTERNATIVE + "R_eff": (radius / 10, 0.0001),
              "h_clump": h[0], "h_hot": h[1], "h_ij": h[2], "remoras": remoras,
              "hot particles captured at the last sample": 0.0,
              "correlation shell: 1 + xi at the peak": (peak, 0.5),
              "correlation shell: radius / 2 h_ij": 1.1, "correlation shell: radius": 140.0,
              "correlation shell: width": 10.0}
    return summary(drag_decelerating, case, overrides, values)


MACH1 = {"temperature_k": 1e7, "velocity_kms": 500.0}
MACH3 = {"temperature_k": 1e8, "velocity_kms": 500.0}
MACH2 = {"temperature_k": 1e7, "velocity_kms": 1000.0}


def seeded(overrides, seed):
    return {**overrides, "glass_seed": seed, "clump_seed": seed} if seed else overrides


def test_decelerating_realisations_enter_the_tables_once_with_their_scatter():
    summaries = [deceleration(f"x1 {k}", seeded(MACH1, k), r)
                 for k, r in enumerate((0.18, 0.20, 0.22))]
    summaries.append(deceleration("x2", {**MACH1, "number_density_factor": 2}, 0.15))
    rows = drag_decelerating.tier_checks(summaries)
    x1 = [r for r in rows if r.check.startswith("R_eff [Mpc] vs Table") and r.check.endswith("x1")]
    assert len(x1) == 2  # Tables 1 and 2, once each, not once per realisation
    x2 = [r for r in rows if r.check.startswith("R_eff [Mpc] vs Table") and r.check.endswith("x2")]
    assert len(x2) == 1 and "one realisation" in x2[0].reference  # judged here, not per run
    table2 = next(r for r in x1 if "Table 2" in r.check)
    assert table2.measured == pytest.approx(0.20)
    scatter = 0.1  # deviations -0.1, 0, +0.1 over 2 degrees of freedom
    paper_scatter = decelerating_rows.PAPER_SCATTER["R_eff [Mpc]"] * table2.expected
    assert table2.tolerance == pytest.approx(np.sqrt(0.01 ** 2 + 0.001 ** 2
                                                     + (scatter * 0.2 / np.sqrt(3)) ** 2
                                                     + paper_scatter ** 2))
    assert "read as +- 0.01 Mpc" in table2.reference  # the one Table 2 convention


def test_density_exponent_is_the_log_log_slope_of_the_drag_law():
    factors, radii = (1, 2, 5), np.array([0.20, 0.16, 0.12])
    rho = 2e-28 * np.array(factors)
    forces = [drag_law.drag_force(r * drag_law.MEGAPARSEC, 5e7, d, 1e7) for r, d in zip(radii, rho)]
    slope, error = decelerating_rows.density_exponent(radii, 0.0 * radii, factors, 500.0, 1e7,
                                                      drag_law.A0_PRINTED)
    assert np.isclose(slope, np.polyfit(np.log(rho), np.log(forces), 1)[0], rtol=1e-12)
    assert error == 0.0
    _, half = decelerating_rows.density_exponent(radii, 0.01 * radii, factors, 500.0, 1e7,
                                                 drag_law.A0_PRINTED)
    _, full = decelerating_rows.density_exponent(radii, 0.02 * radii, factors, 500.0, 1e7,
                                                 drag_law.A0_PRINTED)
    assert half > 0 and np.isclose(full, 2 * half)  # linear propagation


def test_geometric_set3_is_judged_against_two_thirds():
    summaries = [deceleration(f"g x{f}", {**MACH2, "mass_density_factor": f,
                                          "symmetrisation": "geometric"}, r)
                 for f, r in ((1, 0.14), (2, 0.12), (5, 0.10))]
    rows = rows_by_name(drag_decelerating.tier_checks(summaries))
    name = ("set 3 (geometric): exponent of drag vs rho_hot, Mach 2 (x1, x2, x5), vs the "
            "paper's predicted 2/3")
    assert rows[name].judged and rows[name].expected == pytest.approx(2 / 3)
    assert not any("Table" in n for n in rows)  # geometric runs are not the paper's tables


def test_remora_none_is_judged_only_when_the_criterion_can_find_remoras():
    blind = rows_by_name(drag_decelerating.tier_checks(
        [deceleration("a", MACH3, 0.3), deceleration("b", MACH1, 0.15),
         deceleration("c", MACH2, 0.12)]))
    assert not blind["remoras at Mach 1/3: log10 of the count (factor 2)"].passed
    assert blind["remoras at Mach 1 ('none')"].kind == "info"
    assert blind["correlation shell at Mach 1/3: radius / 2 h_ij"].kind == "info"  # no shell
    seeing = rows_by_name(drag_decelerating.tier_checks(
        [deceleration("a", MACH3, 0.3, remoras=30, peak=80.0),
         deceleration("a2", seeded(MACH3, 1), 0.3, remoras=40, peak=120.0),
         deceleration("b", MACH1, 0.15, remoras=1)]))
    assert seeing["remoras at Mach 1/3: log10 of the count (factor 2)"].passed  # mean 35
    assert seeing["remoras at Mach 1 ('none')"].kind == "upper_bound"
    assert seeing["correlation shell at Mach 1/3: radius / 2 h_ij"].passed


def test_ablation_rows_and_matrix_follow_the_settings():
    summaries = []
    for preparation, count in (("relaxed", 0.0), ("contrast100", 40.0)):
        for seed in setup.REALISATION_SEEDS:
            summaries.append(deceleration(f"{preparation} {seed}", {
                **seeded(MACH3, seed), "clump_preparation": preparation}, 0.3,
                remoras=count + seed))
    rows = rows_by_name(drag_decelerating.tier_checks(summaries))
    claim = "remoras at Mach 1/3: log10 of the count (factor 2)"
    assert not rows[claim].passed  # the default setting: the paper rows
    other = rows[ablation.ablation_name((("clump_preparation", "contrast100"),), claim)]
    assert other.passed and other.measured == pytest.approx(np.log10(41.0))
    text = drag_decelerating.tier_markdown(summaries)
    assert "clump_preparation=contrast100" in text and "default settings" in text
    assert "1.61 +- " in text  # log10 41 with the realisations' error
    # the first page's ablation claim: where each claim holds, outside the headline's counts
    from comparisons.drag.claims import ablation_claim

    result_rows = [dict(check.row(), case="tier") for check in rows.values()]
    (made,) = ablation_claim(result_rows, ablation.DECELERATING_CLAIMS, "drag_decelerating")
    remora_label = ablation.DECELERATING_CLAIMS[0].label
    assert f"{remora_label}: clump_preparation=contrast100;" in made.measured
    assert made.verdict == "INFO"
    assert ablation_claim([r for r in result_rows if not r["check"].startswith("ablation [")],
                          ablation.DECELERATING_CLAIMS, "drag_decelerating") == []


def test_ablation_cases_span_settings_models_and_realisations():
    n_settings = len(cases.settings())
    assert n_settings == 1 + sum(len(v) - 1 for v in cases.ABLATION_AXES.values()) + len(
        cases.ABLATION_COMBINATIONS)
    both = cases.settings({"a": (1, 2, 3), "b": ("x", "y")}, combinations=({"a": 2, "b": "y"},))
    assert both == [{}, {"a": 2}, {"a": 3}, {"b": "y"}, {"a": 2, "b": "y"}]
    fixed = drag_fixed.tiers()["ablation"]
    assert len(fixed) == (n_settings * len(cases.FIXED_CLAIM_MODELS)
                          + len(cases.H_RESPONSE_SETTINGS)) * len(setup.REALISATION_SEEDS)
    assert {o.get("clump_preparation", "relaxed") for o in fixed.values()} == set(
        setup.CLUMP_PREPARATIONS)


def test_other_seeds_are_realisations_not_judged_cases():
    assert setup.case_is_judged({"velocity_kms": 161.0})
    assert not setup.case_is_judged({"glass_seed": 1, "clump_seed": 1})


def test_discussion_is_generated_from_the_rows_and_follows_the_verdicts():
    from comparisons.common.checks import from_row

    def discussion(kernel):
        summaries = [set5(name, drag * (1 + 0.05 * (seed - 1)) * 1e35, seed)
                     for name, drag in (("kernel", kernel), ("arithmetic", 7.0),
                                        ("harmonic", 6.0)) for seed in (0, 1, 2)]
        rows = [from_row(r) for s in summaries for r in s["checks"]]
        return drag_fixed.discussion(summaries, rows + drag_fixed.tier_checks(summaries))

    near = discussion(14.4)  # kernel / harmonic = 2.4: the paper's ratio
    far = discussion(7.2)  # 1.2
    assert "Kernel over harmonic is 2.4 against the paper's 2.4, within 20% (PASS)" in near
    assert "Kernel over harmonic is 1.2 against the paper's 2.4, outside 20% (FAIL)" in far
    assert "    " not in near  # plain paragraphs: no indented (code) blocks in markdown
    assert drag_fixed.discussion([], []) == ""  # a tier that ran none of its cases
    assert drag_decelerating.discussion([], []) == ""


@pytest.mark.slow
def test_ablation_tier_through_spf_verify(tmp_path, monkeypatch):
    """The ablation tier end to end on small models: two settings x two realisations, the
    matrix in the report and the ablation rows in results.csv."""
    import pandas as pd

    from comparisons.harness.verify import verify

    @dataclasses.dataclass(frozen=True)
    class Small(drag_decelerating.Params):  # the paper's models, 7x smaller
        n_hot: int = 2000
        n_clump: int = 20
        travel_mpc: float = 0.3

    tiers = {"ablation": {f"{prep} {seed}": {**seeded(MACH3, seed), "clump_preparation": prep}
                          for prep in setup.CLUMP_PREPARATIONS for seed in (0, 1)}}
    monkeypatch.setattr(drag_decelerating, "Params", Small)
    monkeypatch.setattr(drag_decelerating, "tiers", lambda: tiers)
    outcome = verify("ablation", only=["drag_decelerating"], out_dir=tmp_path / "report",
                     log=lambda *_: None)
    results = pd.read_csv(outcome.out / "results.csv")
    assert results["check"].str.startswith("ablation [clump_preparation=contrast100]").any()
    report = (outcome.out / "report.md").read_text()
    assert "Ablation matrix (decelerating)" in report


def test_the_case_lists_are_outside_the_code_hash(monkeypatch):
    """The code hash of a drag scene is over files that do not include comparisons/drag/cases.py
    (the run code never imports it), while the run code's files are in it; so adding a case, an
    axis value or a combination there changes no hash, and the tiers see the new cases."""
    from pathlib import Path

    from comparisons.harness import provenance

    before = {}
    for scene in (drag_fixed, drag_decelerating):
        names = {Path(f).as_posix() for f in provenance.scene_files(scene.__name__)}
        assert "comparisons/drag/cases.py" not in names, scene.NAME
        assert {"comparisons/drag/setup.py", f"comparisons/scenes/{scene.NAME}.py"} <= names
        before[scene.NAME] = provenance.code_hash(scene.__name__)
    tiers_before = drag_fixed.tiers()
    monkeypatch.setattr(cases, "ABLATION_COMBINATIONS",
                        ({"neighbour_count": "interacting", "density_estimate": "gather"},))
    monkeypatch.setattr(cases, "SET1_MACHS",
                        {**cases.SET1_MACHS, 1e7: (3.0, *cases.SET1_MACHS[1e7])})
    provenance.code_hash.cache_clear()
    assert {s.NAME: provenance.code_hash(s.__name__)
            for s in (drag_fixed, drag_decelerating)} == before
    assert len(drag_fixed.tiers()["ablation"]) > len(tiers_before["ablation"])
    assert len(drag_fixed.tiers()["full"]) > len(tiers_before["full"])


def test_ablation_axes_hold_the_options_the_run_code_names():
    """cases.ABLATION_AXES (tier definitions) varies every one of setup.ABLATION_OPTIONS (the
    run code's list, which decides a run's per-run Table info rows), each with its default
    first, and every axis is a drag parameter."""
    assert set(setup.ABLATION_OPTIONS) <= set(cases.ABLATION_AXES)
    assert cases.RUN_CODE_AXES == setup.ABLATION_OPTIONS
    default = drag_fixed.Params()
    for key, values in cases.ABLATION_AXES.items():
        assert values[0] == getattr(default, key), key
        assert drag_decelerating.Params(**{key: values[1]})  # a valid value of the parameter
