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
    # remoras and the shell are measured in every run (judged across runs in the tier checks)
    assert check(checks, "remoras").measured >= 0
    assert np.isfinite(check(checks, "correlation shell: radius / 2 h_ij").measured)
    assert len(result.records["samples"]) == drag_decelerating.Params().remora_samples
    assert any(tmp_path.rglob("*.png"))  # figs 4-6 and V(t) with its fits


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
