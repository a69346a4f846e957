"""Numerical breakdown is caught at the step it happens, named, and never reaches an output."""

import math
import subprocess
import sys

import h5py
import numpy as np
import pytest

from comparisons.common import checks, stress
from comparisons.harness.registry import get_scene
from comparisons.harness.runner import resolve_params
from comparisons.harness.verify import _run_case
from spf.errors import NumericalBreakdown
from spf.integrator import State, run
from spf.particles import Box, Particles, wrap_positions
from spf.physics import Conservation, Hydro
from spf.stability import check_energy, check_state, total_energy

# A sum of 1000 positive terms in another order: a few ulps of the total (1e-13 leaves ~500).
SUM_ORDER_ROUND_OFF = 1e-13


def _noisy_box(n=600, seed=3):
    rng = np.random.default_rng(seed)
    return Particles(rng.random((n, 3)), 0.2 * rng.standard_normal((n, 3)), np.full(n, 1.0 / n),
                     rng.uniform(0.5, 1.5, n), ids=np.arange(n) + 1000)


def _state():
    particles = _noisy_box()
    particles.density[:] = 1.0
    particles.smoothing_length[:] = 0.1
    return State(particles=particles, box=Box((1.0, 1.0, 1.0)), time=0.25, step=17)


@pytest.mark.parametrize("field, index, value", [
    ("position", (5, 1), np.nan), ("velocity", (9, 2), np.inf), ("internal_energy", 11, np.nan),
    ("density", 13, -np.inf), ("smoothing_length", 599, np.nan)])
def test_a_non_finite_value_is_named_with_particle_quantity_step_and_time(field, index, value):
    state = _state()
    getattr(state.particles, field)[index] = value
    with pytest.raises(NumericalBreakdown) as caught:
        check_state(state)
    error = caught.value
    particle = index[0] if isinstance(index, tuple) else index
    assert (error.quantity, error.particle, error.particle_id, error.step, error.time) == \
        (field, particle, particle + 1000, 17, 0.25)
    assert f"{field} of particle {particle} (id {particle + 1000}) is not finite" in str(error)
    assert "step 17, t = 0.25" in str(error)


def test_the_first_bad_particle_in_order_is_named_and_the_rest_counted():
    state = _state()
    state.particles.velocity[[40, 7, 300], 0] = np.nan
    with pytest.raises(NumericalBreakdown, match=r"particle 7 \(id 1007\).*3 of 600"):
        check_state(state)


def test_a_negative_internal_energy_is_a_breakdown():
    state = _state()
    state.particles.internal_energy[21] = -1e-3
    with pytest.raises(NumericalBreakdown, match=r"internal_energy of particle 21 .* negative"):
        check_state(state)


def test_a_sound_state_passes():
    assert check_state(_state()) is None


def test_a_runaway_of_the_total_energy_is_a_breakdown_naming_the_hottest_particle():
    state = _state()
    start = total_energy(state.particles)
    assert check_energy(state, start) == start
    state.particles.internal_energy[42] = 10.0 * start / state.particles.mass[42]
    with pytest.raises(NumericalBreakdown, match=r"times its initial.*particle 42's \(id 1042\)"):
        check_energy(state, start)


def test_a_term_refusing_the_state_mid_run_is_a_breakdown(monkeypatch):
    """A ValueError from a force term after the start (inputs were validated then) means the
    state became unusable: NumericalBreakdown, not a traceback of the term."""
    from dataclasses import dataclass

    from spf import terms

    @dataclass(frozen=True)
    class Fragile:
        fail_at_call: int = 3

    class FragileTerm:
        role, name, calls = terms.FORCE, "fragile", 0

        def __init__(self, spec, state):
            self.spec = spec

        def add_forces(self, state, velocity, internal_energy):
            FragileTerm.calls += 1
            if FragileTerm.calls >= self.spec.fail_at_call:
                raise ValueError("search radius exceeds half the periodic box")

        def timestep(self, state):
            return 0.01

        def length_scale(self, state):
            return np.ones(state.particles.n)

    monkeypatch.setitem(terms.TERMS, Fragile, FragileTerm)
    with pytest.raises(NumericalBreakdown, match="step 2.*refused the state: search radius"):
        run(_noisy_box(), Box((1.0, 1.0, 1.0)), [Fragile()], 1.0, progress=False)


def test_a_courant_factor_far_too_large_stops_the_run_before_any_output_sees_it():
    """C = 8 with the other limits off: the gas heats without bound (or a particle's energy goes
    negative) within a few steps; every state handed to on_output (the snapshot writer) is
    finite."""
    seen = []

    def on_output(state):
        p = state.particles
        seen.append(all(np.all(np.isfinite(a)) for a in
                        (p.position, p.velocity, p.internal_energy, p.density)))
        seen[-1] &= bool(np.all(p.internal_energy >= 0.0))

    with pytest.raises(NumericalBreakdown) as caught:
        run(_noisy_box(), Box((1.0, 1.0, 1.0)), [Hydro(courant=8.0, energy_factor=math.inf),
                                                  Conservation()],
            0.5, output_times=(0.1, 0.2), on_output=on_output,
            acceleration_factor=math.inf, progress=False)
    assert caught.value.step >= 1
    assert caught.value.quantity in ("internal_energy", "total energy")
    assert seen and all(seen)


def test_the_default_step_controls_keep_the_same_box_stable():
    result = run(_noisy_box(), Box((1.0, 1.0, 1.0)), [Hydro()], 0.5, progress=False)
    assert result.time == 0.5


def test_a_collapsed_time_step_is_a_breakdown_naming_its_limiter():
    with pytest.raises(NumericalBreakdown, match="time step collapsed.*set by dt_max"):
        run(_noisy_box(), Box((1.0, 1.0, 1.0)), [Hydro()], 1.0, dt_max=1e-13, progress=False)


def test_the_step_budget_is_a_breakdown():
    with pytest.raises(NumericalBreakdown, match="max_steps = 3") as caught:
        run(_noisy_box(), Box((1.0, 1.0, 1.0)), [Hydro()], 1.0, max_steps=3, progress=False)
    assert caught.value.quantity == "step budget" and caught.value.step == 3


def test_t_end_zero_is_the_initial_state_not_a_collapse():
    outputs = []
    result = run(_noisy_box(), Box((1.0, 1.0, 1.0)), [Hydro()], 0.0,
                 on_output=lambda s: outputs.append(s.time), progress=False)
    assert result.steps == 0 and outputs == [0.0]


def test_verify_turns_a_sweep_breakdown_into_info_rows(tmp_path):
    overrides = {"resolution": 32, "courant": 10.0, **stress.COURANT_ALONE}
    summary = _run_case("sod", "sweep C=10", overrides, tmp_path)
    assert summary["breakdown"]["quantity"] in ("internal_energy", "time step")
    assert summary["passed"] is None and all(r["kind"] == "info" for r in summary["checks"])
    assert summary["code_hash"] and (tmp_path / "metrics.json").exists()


def test_a_breakdown_at_the_default_step_controls_is_a_fail_with_the_fraction_reached():
    p = resolve_params(get_scene("sod"), {"resolution": 32})
    error = NumericalBreakdown("boom", quantity="density", particle=3, particle_id=3, step=5,
                               time=0.05)
    (row,) = stress.breakdown_rows(error, p)
    assert row.judged and not row.passed and row.measured == pytest.approx(0.25)
    assert checks.all_passed([row]) is False


def test_spf_run_writes_no_snapshot_with_a_nan(tmp_path):
    out = tmp_path / "run"
    result = subprocess.run([sys.executable, "-m", "comparisons.harness.cli", "run", "sod",
                             "--set", "resolution=32", "--set", "courant=10",
                             "--set", "courant_only=true",
                             "--set", "output_times=0.02,0.04,0.06", "--out", str(out)],
                            capture_output=True, text=True)
    assert result.returncode == 3, result.stderr
    assert "numerical breakdown" in result.stderr or "time step collapsed" in result.stderr
    assert not (out / "metrics.json").exists()
    snapshots = sorted(out.glob("snapshot_*.hdf5"))
    assert snapshots  # the initial state is written
    for path in snapshots:
        with h5py.File(path, "r") as f:
            for name in ("Coordinates", "Velocities", "InternalEnergy", "Density",
                         "SmoothingLength"):
                values = f["PartType0"][name][...]
                assert np.all(np.isfinite(values)) and (name != "InternalEnergy"
                                                        or np.all(values >= 0.0))


@pytest.mark.parametrize("scene_name, overrides, check", [
    ("sod", {"resolution": 32, "t_end": 0.01}, "shock travel from the interface / h"),
    ("sedov", {"resolution": 16, "t_end": 0.002}, "shock radius R / ambient h"),
    ("noisy_glass", {"length": 0.05}, "run length / usual length (3 crossings)"),
    ("cold_clump", {"crossings": 0.02}, "run length in clump sound-crossing times"),
])
def test_a_run_too_short_to_measure_its_claim_fails_a_check(scene_name, overrides, check):
    """The 20-step drag run of issue 10 passed everything; a run this short must say FAIL."""
    from comparisons.harness.runner import run_scene

    _, rows, summary = run_scene(get_scene(scene_name), overrides, progress=False)
    (row,) = [c for c in rows if c.check == check]
    assert row.judged and row.passed is False
    assert summary["passed"] is False


def test_the_stress_tier_lists_a_sweep_per_symmetrisation_and_the_named_cases():
    from comparisons.harness.verify import cases
    from spf.symmetrisation import SYMMETRISATIONS

    for scene_name in ("sod", "sedov"):
        stress_cases = cases(get_scene(scene_name), "stress")
        for symmetrisation in SYMMETRISATIONS:
            swept = [o["courant"] for o in stress_cases.values()
                     if o.get("symmetrisation") == symmetrisation and stress.is_sweep(o)]
            assert sorted(swept) == list(stress.SWEEP_COURANT)
    assert "strong shock P0=1e-10" in cases(get_scene("sedov"), "stress")
    assert cases(get_scene("glass"), "stress") == {}  # a scene without stress cases
    assert cases(get_scene("clump_relax"), "stress") == {}


def test_total_energy_is_the_sum_of_kinetic_and_internal():
    rng = np.random.default_rng(5)
    n = 1000
    mass, u, v = rng.random(n), rng.random(n), rng.standard_normal((n, 3))
    p = Particles(rng.random((n, 3)), v, mass, u)
    expected = float(np.sum(mass * u) + 0.5 * np.sum(mass[:, None] * v ** 2))
    assert total_energy(p) == pytest.approx(expected, rel=SUM_ORDER_ROUND_OFF)


def test_wrapping_into_the_box_is_np_mod_bit_for_bit():
    """The one-pass wrap gives np.mod's values (also at 0, -0, L, -L and a hair below 0 or L,
    which np.mod returns as exactly L and the wrap folds to 0)."""
    rng = np.random.default_rng(0)
    lengths = np.array([1.0, 2.5, 0.7])
    x = rng.normal(0.0, 3.0, (5000, 3))
    for k, special in enumerate((0.0, -0.0, -1e-18, 1e-300, 1.0, -1.0, 1.0 - 1e-16)):
        x[10 * k:10 * k + 10] = special * (lengths if abs(special) >= 1e-16 else 1.0)
    x[80:90] = rng.random((10, 3)) * lengths  # already inside
    expected = np.mod(x, lengths)
    expected[expected >= lengths] = 0.0
    wrapped = wrap_positions(x.copy(), Box(tuple(lengths)))
    assert np.array_equal(wrapped.view(np.int64), expected.view(np.int64))
