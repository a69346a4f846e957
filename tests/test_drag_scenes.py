"""Small clump-drag models through the real scenes (the paper's models are in the full tier).

The models here are ~7x smaller than the paper's (2,000 hot particles, a 20-particle clump) so
that they run in seconds. At this size the clump has fewer than N_SPH particles, so its h is set
by hot neighbours and h_clump ~ h_hot: the symmetrisations cannot differ (measured: kernel,
arithmetic and harmonic drags agree to 1 % at 3,000 hot / 20 clump particles), and with a
100-particle clump in 3,000 hot particles the drag's block error (~60 %) hides any ordering. The
ordering test therefore uses the paper's size and is marked slow; even there only kernel >
(arithmetic, harmonic) is resolved (see the test).
"""

import numpy as np
import pytest

from comparisons.scenes import drag_decelerating, drag_fixed
from comparisons.harness.runner import resolve_params, run_scene

SMALL = {"n_hot": 2000, "n_clump": 20, "travel_mpc": 0.2}


def check(checks, name):
    return next(c for c in checks if c.check == name)


def test_small_fixed_velocity_model_has_finite_opposing_drag():
    result, checks, summary = run_scene(drag_fixed, SMALL, progress=False)
    drag = result.records["drag"]["force"]
    assert np.all(np.isfinite(drag))
    assert check(checks, "drag opposes the motion (mean -F_x > 0)").passed
    velocity = result.records["clump"]["velocity"]
    assert np.allclose(velocity[:, 0], 484.0, rtol=1e-12)  # the constraint holds V exactly
    assert summary["n_particles"] > 2000


def test_small_decelerating_model_slows_down(tmp_path):
    result, checks, _ = run_scene(drag_decelerating, SMALL, tmp_path, progress=False)
    assert check(checks, "clump slows down (V_end / V_0)").passed
    v = result.records["clump"]["velocity"][:, 0]
    assert v[-1] < v[0]
    # the neighbourhood is sampled evenly over the run for the remoras and the stacked shell
    record = result.records["neighbourhood"]
    p = drag_decelerating.Params(**SMALL)
    # one sample per requested time, or per step when the steps are longer than the spacing
    assert min(p.neighbourhood_samples, 20) <= len(record["time"]) <= p.neighbourhood_samples
    assert np.all(np.diff(record["time"]) > 0) and record["time"][-1] <= p.t_end * (1 + 1e-12)
    # 0.2 Mpc is under one residence diameter after the transient: no remora window, so the
    # count is NaN and the run-length rule says so
    assert np.isnan(check(checks, "remoras").measured)
    assert not check(checks, "run length: samples in the remora window").passed
    assert any(tmp_path.rglob("*.png"))  # figs 4-6 and V(t) with its fits


def test_a_run_too_short_to_measure_fails_its_run_length_rules(tmp_path):
    """Issue 10: `spf run drag_fixed --set velocity_kms=100000 --set travel_mpc=0.1` took 20
    steps and passed every check. Each rule of comparisons.drag.run_checks now fails it."""
    from comparisons.harness.cli import main

    fast = {**SMALL, "velocity_kms": 100000.0, "travel_mpc": 0.1}
    _, checks, summary = run_scene(drag_fixed, fast, progress=False)
    rules = [c for c in checks if c.check.startswith("run length") and c.judged]
    # steps, travel and the autocorrelation rule; the remora window is judged at Mach 1/3 only
    assert len(rules) == 3 and not any(c.passed for c in rules)
    assert summary["passed"] is False
    sets = [f"--set={key}={value}" for key, value in fast.items()]
    assert main(["run", "drag_fixed", *sets, "--out", str(tmp_path / "fast")]) == 1


def test_a_smoke_run_that_claims_nothing_keeps_its_rules_as_info():
    _, checks, _ = run_scene(drag_fixed, {**SMALL, "compare_with_paper": False}, progress=False)
    rules = [c for c in checks if c.check.startswith("run length")]
    assert rules and not any(c.judged for c in rules)


def test_contrast100_clump_has_the_papers_density_contrast():
    from comparisons.drag import setup

    p = drag_fixed.Params(clump_preparation="contrast100")
    radius = setup.contrast100_radius_mpc(p)
    assert radius == pytest.approx(0.0545, abs=0.0005)  # (3 M / (4 pi 100 rho_hot))^(1/3)
    clump = setup.contrast100_clump(p)
    r = np.linalg.norm(clump.position, axis=1)
    assert clump.n == p.n_clump and r.max() < 1.05 * radius  # recentred on its centre of mass
    mean_density = clump.mass.sum() / (4 / 3 * np.pi * radius ** 3)
    rho_hot = p.hot_density_gcc / setup.UNITS.density_g_cm3
    assert mean_density / rho_hot == pytest.approx(setup.DENSITY_CONTRAST, rel=1e-12)
    # uniform: the half-mass radius of a uniform sphere is R / 2^(1/3); 10 % for 100 particles
    assert np.median(r) == pytest.approx(radius / 2 ** (1 / 3), rel=0.1)
    with pytest.raises(SceneError_or_value_error()):
        resolve_params(drag_fixed, {"clump_preparation": "fluffy"})


def SceneError_or_value_error():
    from comparisons.harness.runner import SceneError

    return SceneError


def test_unknown_drag_parameter_is_refused():
    from comparisons.harness.runner import SceneError

    with pytest.raises(SceneError, match="no parameter 'mach_number'"):
        resolve_params(drag_fixed, {"mach_number": "1"})


@pytest.mark.slow
def test_symmetrisation_ordering_at_the_papers_size():
    """Tittley+2001 sec. 5.1.4: at Mach 1, drag(kernel) > drag(arithmetic) > drag(harmonic).

    Only the first step is resolved at the paper's size. Over three glass/clump realisations
    (full tier) kernel exceeds arithmetic by 3.2 standard errors in 1e7 K gas, but arithmetic,
    geometric and harmonic agree within 0.1 standard error (7.8, 7.7, 7.6 e34 dyne, one run's
    scatter ~1e34). Seed 0 happens to order all three; asserting arithmetic > harmonic would
    test that luck, so this test asserts the resolved step only."""
    drags = {}
    for name in ("kernel", "arithmetic", "harmonic"):
        _, checks, _ = run_scene(drag_fixed, {"symmetrisation": name}, progress=False)
        drags[name] = check(checks, "drag").measured
    assert drags["kernel"] > max(drags["arithmetic"], drags["harmonic"])
