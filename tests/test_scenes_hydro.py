"""Hydro verification scenes (issue 3) at their quick resolution, and Sod per symmetrisation.

Each scene's quick case runs through comparisons.harness.runner.run_scene and its checks must pass.
Full-resolution runs are marked slow.
"""

import functools

import pytest

from comparisons.common.profiles import convergence_order
from comparisons.scenes import sedov, sod, soundwave
from comparisons.harness.runner import run_scene
from spf.symmetrisation import SYMMETRISATIONS

# Antisymmetric pair forces (Monaghan 1992 eq. 3.3) from ICs at rest: the net momentum is
# round-off, ~1e-16 per operation over ~1e5 accumulations, relative to sum m |v_x|.
MOMENTUM_ROUND_OFF = 1e-12

@functools.lru_cache(maxsize=None)
def run(scene_name, case_items):
    scene = {"soundwave": soundwave, "sod": sod, "sedov": sedov}[scene_name]
    _, checks, summary = run_scene(scene, dict(case_items), progress=False)
    return {c.check: c for c in checks}, summary


def quick_case(scene, case):
    return tuple(sorted(scene.TIERS["quick"][case].items()))


def failures(checks, exclude=()):
    return [f"{c.check}: {c.measured:.4g} vs {c.tolerance:.4g}" for c in checks.values()
            if c.judged and not c.passed and c.check not in exclude]


@pytest.mark.parametrize("case", list(soundwave.TIERS["quick"]))
def test_soundwave_quick_case_passes(case):
    """Every case passes but the negative control, the simple cubic lattice, which must fail
    its transverse-velocity row (its unstable mode)."""
    checks, _ = run("soundwave", quick_case(soundwave, case))
    if "(control)" in case:
        assert not checks["rms transverse velocity / (c_s A)"].passed
    else:
        assert not failures(checks)


@pytest.mark.parametrize("case", list(sod.TIERS["quick"]))
def test_sod_quick_cases_pass(case):
    """Every judged layer passes on the particles SWIFT ran from: the features (both cases), the
    peer configuration's equivalence with SWIFT minimal; hydra's L1 against SWIFT is a ranking."""
    checks, _ = run("sod", quick_case(sod, case))
    assert not failures(checks)
    ranking = f"L1 density: spf / SWIFT minimal"
    assert ranking in checks and not checks[ranking].judged
    equivalence = "L1 density: peer configuration against SWIFT minimal"
    assert (equivalence in checks) == ("peer configuration" in case)


@pytest.mark.parametrize("case", list(sedov.TIERS["quick"]))
def test_sedov_quick_cases_pass(case):
    checks, _ = run("sedov", quick_case(sedov, case))
    assert not failures(checks)
    assert checks["L1 density / its smoothing floor"].judged
    assert sum(name.endswith("spf / SWIFT minimal") for name in checks) == 6


def test_sedov_l1_orders_are_measured_over_the_ladder_with_the_floors_beside_them():
    """The orders of spf's density L1 and of its smoothing floor over 16, 32, 64 (info rows:
    the judged convergence statement is each case's L1 / floor); the peer configuration is no
    step of the ladder."""
    shell = f"in {sedov.SHELL[0]} < r/R < {sedov.SHELL[1]}"
    l1 = {16: 0.46, 32: 0.41, 64: 0.28}
    floor = {16: 0.43, 32: 0.37, 64: 0.26}
    summaries = [{"case": f"res{n}", "overrides": {"resolution": n},
                  "checks": [{"check": f"L1 density {shell}", "measured": l1[n]},
                             {"check": "L1 density smoothing floor", "measured": floor[n]}]}
                 for n in l1]
    summaries.append({"case": "res32 peer configuration",
                      "overrides": {"resolution": 32, **sod.PEER_CONFIGURATION},
                      "checks": [{"check": f"L1 density {shell}", "measured": 9.0}]})
    rows = {r.check: r for r in sedov.tier_checks(summaries)}
    assert rows["L1 density order 16->32->64"].measured == pytest.approx(
        convergence_order([16, 32, 64], [l1[16], l1[32], l1[64]]))
    assert rows["smoothing floor order 16->32->64"].measured == pytest.approx(
        convergence_order([16, 32, 64], [floor[16], floor[32], floor[64]]))
    assert not any(r.judged for r in rows.values())


@pytest.mark.parametrize("symmetrisation", list(SYMMETRISATIONS))
def test_sod_keeps_momentum_to_round_off_for_each_symmetrisation(symmetrisation):
    overrides = dict(sod.TIERS["quick"]["res32"])
    if symmetrisation != sod.Params.symmetrisation:  # the default reuses the quick run
        overrides["symmetrisation"] = symmetrisation
    checks, _ = run("sod", tuple(sorted(overrides.items())))
    assert checks["net momentum / sum m|v_x|"].measured < MOMENTUM_ROUND_OFF
    assert checks["shock position"].passed  # the tube ran to t = 0.2 and made its shock


@pytest.mark.slow
def test_sod_64_passes_its_layers():
    checks, _ = run("sod", (("resolution", 64),))
    assert not failures(checks)


@pytest.mark.slow
def test_soundwave_viscous_damping_converges_at_first_order():
    summaries = []
    for n in (16, 32, 64):
        _, summary = run("soundwave", (("resolution", n),))
        summaries.append({**summary, "case": f"fcc_viscous_{n}",
                          "overrides": {"resolution": n}})
    rows = {c.check: c for c in soundwave.tier_checks(summaries)}
    for name, row in rows.items():
        if "amplitude error order" in name or "phase Richardson order" in name:
            assert row.passed, f"{name}: {row.measured:.3g} < {row.tolerance:.3g}"
