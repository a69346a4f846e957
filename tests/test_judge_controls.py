"""The judge is tested: its checks pass known-good inputs and fail known-bad ones (docs/judge.md).

Positive controls must PASS every check they are scored on: SWIFT minimal and SPHENIX, two
correct SPH codes, run from spf's own initial particles (reference/peers), scored by ``spf
score`` with the rows spf's runs get; and the exact solution itself, sampled at a peer's
particles. A check that fails a positive control is a wrong check.

Negative controls must FAIL: engines with one formula altered on purpose (tests/judge_mutations.py)
run through the quick tier's judge; and the negative-control cases the tiers carry (the simple
cubic lattice's sound wave), which a verify must report as controls, never as engine failures,
and whose passing would make the verify fail.
"""

import numpy as np
import pytest

from comparisons.harness import verify as verify_module
from comparisons.harness.score import score_snapshots
from comparisons.scenes import sedov, sod
from reference import peers

from judge_mutations import mutated


# The peer files store float32 fields: an exact solution written into them is exact to ~1e-7.
FLOAT32_ROUNDING = 1e-6


def _judged(checks):
    return [c for c in checks if c.judged]


@pytest.mark.parametrize("scheme", list(peers.SCHEMES))
@pytest.mark.parametrize("problem, resolution", sorted(peers.SNAPSHOTS))
def test_swift_passes_every_check_it_is_scored_on(problem, resolution, scheme):
    """SWIFT minimal and SPHENIX at every resolution with a peer: every judged row passes (the
    rows of spf's own scheme, round-off momentum under one global step, are not judged for
    another code)."""
    initial = peers.initial_path(problem, resolution) if problem == "sedov" else None
    _, _, _, checks, _ = score_snapshots(problem, [peers.path(problem, resolution, scheme)],
                                         initial=initial)
    judged = _judged(checks)
    assert len(judged) >= 5
    failing = [(c.check, c.measured, c.tolerance) for c in judged if not c.passed]
    assert not failing, failing
    assert not [c for c in judged if c.role == "scheme"]


def test_the_exact_sod_solution_sampled_at_swifts_particles_passes(tmp_path):
    """The exact solution at the positions of SWIFT's particles, as a snapshot: every feature
    passes and every L1 is zero to float32 rounding (what a perfect code would give)."""
    import h5py
    import shutil

    source = peers.path("sod", 32, "minimal")
    target = tmp_path / "exact.hdf5"
    shutil.copy(source, target)
    with h5py.File(target, "r+") as f:
        gas = f["PartType0"]
        x = gas["Coordinates"][:, 0]
        t = float(np.atleast_1d(f["Header"].attrs["Time"])[0])
        rho, v, pressure = sod.exact(x, t)
        velocity = np.zeros_like(gas["Velocities"][...])
        velocity[:, 0] = v
        gas["Densities"][...] = rho
        gas["Pressures"][...] = pressure
        gas["InternalEnergies"][...] = pressure / ((sod.GAMMA - 1.0) * rho)
        gas["Velocities"][...] = velocity
    _, _, _, checks, _ = score_snapshots("sod", [target])
    rows = {c.check: c for c in checks}
    assert all(c.passed for c in _judged(checks)), [c.check for c in _judged(checks)
                                                    if not c.passed]
    assert rows[sod.l1_name("density")].measured < FLOAT32_ROUNDING


def test_a_density_normalisation_five_percent_low_fails_the_sod_judge(tmp_path):
    """Negative control: the density sum 5 % low (W / (1.05 pi h^3)). The old judge, whose
    density L1 row already failed, gave the same exit status and number of failures as the
    correct engine; the layered one passes the correct engine (the quick tier) and fails this
    one on the undisturbed state and on the peer configuration's equivalence with SWIFT."""
    with mutated("density_normalisation"):
        outcome = verify_module.verify("quick", ["sod"], tmp_path / "r", log=lambda *a: None)
    assert outcome.status == verify_module.SOME_FAILED
    import pandas as pd

    table = pd.read_csv(tmp_path / "r" / "results.csv")
    failed = set(table[table["passed"] == False]["check"])  # noqa: E712 (a column of objects)
    assert "undisturbed left state: median density" in failed
    assert "L1 density: peer configuration against SWIFT minimal" in failed


def test_a_pressure_force_five_percent_high_fails_the_sound_wave_judge(tmp_path):
    """Negative control: the pressure in the forces 5 % high makes sound 2.5 % fast, a phase
    error of ~0.16 rad after one period: the fcc sound wave's phase check fails it."""
    with mutated("pressure_force"):
        outcome = verify_module.verify("quick", ["soundwave"], tmp_path / "r",
                                       log=lambda *a: None)
    assert outcome.status == verify_module.SOME_FAILED
    import pandas as pd

    table = pd.read_csv(tmp_path / "r" / "results.csv")
    failed = table[(table["passed"] == False) & (table["role"] != "control")]  # noqa: E712
    assert "fitted v_x phase error" in set(failed["check"])


def _row(check, passed, role="physics", case="c", kind="upper_bound"):
    return {"scene": "s", "case": case, "check": check, "kind": kind, "role": role,
            "passed": passed}


def test_a_failing_negative_control_is_no_engine_failure_and_a_passing_one_is():
    good = [_row("a", True), _row("b", False, role="control", case="ctl")]
    assert verify_module.verdict_holds(good)
    tally = verify_module.counts(good)
    assert tally["controls"] == {"cases": 1, "failed": 1, "passed_wrongly": []}
    assert tally["physics"] == {"checks": 1, "passed": 1}
    wrong = [_row("a", True), _row("b", True, role="control", case="ctl")]
    assert not verify_module.verdict_holds(wrong)
    assert verify_module.counts(wrong)["controls"]["passed_wrongly"] == ["s / ctl"]
    assert not verify_module.verdict_holds([_row("a", False, role="precondition")])


def test_the_simple_cubic_lattice_long_enough_to_grow_is_a_negative_control():
    from comparisons.harness.runner import resolve_params
    from comparisons.scenes import soundwave

    control = soundwave.TIERS["quick"]["cubic_inviscid_64 two periods (control)"]
    assert soundwave.negative_control(resolve_params(soundwave, control))
    for case, overrides in {**soundwave.TIERS["quick"], **soundwave.TIERS["full"]}.items():
        p = resolve_params(soundwave, overrides)
        assert bool(soundwave.negative_control(p)) == ("(control)" in case), case
        assert not (p.initial == "fcc" and soundwave.negative_control(p))


@pytest.mark.parametrize("resolution", sorted(n for scene, n in peers.SNAPSHOTS
                                               if scene == "sedov"))
def test_sedov_floor_ratio_of_the_positive_controls_is_below_the_ceiling(resolution):
    """The ceiling's basis: SWIFT minimal and SPHENIX on spf's particles (32^3 set it; 16^3 is
    a control it was not set on); a ratio below 1 would be a floor that SPH beats."""
    for scheme, values in sedov.peer_blast(resolution).items():
        ratio = values["L1 density"] / values["floor"]
        assert 1.0 < ratio <= sedov.FLOOR_RATIO_CEILING, (scheme, ratio)
