"""Hydro verification scenes (issue 3) at their quick resolution, and Sod per symmetrisation.

Each scene's quick case runs through comparisons.harness.runner.run_scene and its checks must pass.
Checks that fail honestly at the quick resolution (spf is behind its peer there) are split out
into strict xfail tests that name the reason, so the rest of the scene still guards regressions
and a fix shows up as an XPASS. Full-resolution runs are marked slow.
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

SOD_L1_FAILING = tuple(f"L1 {field} in {sod.WINDOW[0]} < x < {sod.WINDOW[1]}"
                       for field in ("density", "pressure"))
SOD_L1_REASON = ("on the particles SWIFT ran from, spf's Sod density and pressure L1 at 32 are "
                 "1.14x SWIFT minimal's, beyond the 4 % and 1 % by which SWIFT's two schemes "
                 "differ (the peer rule): hydra's equations have no grad-h terms; with them "
                 "(equations=grad_h) the gap is 2 % (docs/design.md)")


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
    checks, _ = run("soundwave", quick_case(soundwave, case))
    assert not failures(checks)


def test_sod_quick_case_passes_apart_from_density_and_pressure_l1():
    checks, _ = run("sod", quick_case(sod, "res32"))
    assert not failures(checks, exclude=SOD_L1_FAILING)
    velocity = f"L1 velocity in {sod.WINDOW[0]} < x < {sod.WINDOW[1]}"
    assert checks[velocity].judged  # the peer rule judges every field at 32


@pytest.mark.xfail(strict=True, reason=SOD_L1_REASON)
def test_sod_quick_density_and_pressure_l1_within_the_peer_rule():
    checks, _ = run("sod", quick_case(sod, "res32"))
    assert not failures({name: checks[name] for name in SOD_L1_FAILING})


def test_sedov_quick_case_passes_against_swift_on_the_same_particles():
    checks, _ = run("sedov", quick_case(sedov, "res32"))
    assert not failures(checks)
    assert sum(name.endswith("vs SWIFT at 32") for name in checks) == 6


def test_sedov_l1_order_reads_each_resolution_whether_judged_against_a_peer_or_not():
    # 16^3 and 32^3 have peer snapshots (their rows end "vs SWIFT at N"), 64^3 has none
    shell = f"in {sedov.SHELL[0]} < r/R < {sedov.SHELL[1]}"
    l1 = {16: 0.46, 32: 0.41, 64: 0.28}
    summaries = [{"case": f"res{n}", "overrides": {"resolution": n},
                  "checks": [{"check": f"L1 {f} {shell}" + ("" if n == 64 else f" vs SWIFT at {n}"),
                              "measured": l1[n]} for f in sedov.FIELDS]}
                 for n in l1]
    resolutions = {f"res{n}": n for n in l1}
    assert sedov.shell_l1(summaries, "density", resolutions) == {f"res{n}": l1[n] for n in l1}
    rows = {r.check: r for r in sedov.tier_checks(summaries)}
    for field in sedov.FIELDS:
        assert rows[f"L1 {field} order 16->32->64"].measured == pytest.approx(
            convergence_order([16, 32, 64], [l1[16], l1[32], l1[64]]))


@pytest.mark.parametrize("symmetrisation", list(SYMMETRISATIONS))
def test_sod_keeps_momentum_to_round_off_for_each_symmetrisation(symmetrisation):
    overrides = dict(sod.TIERS["quick"]["res32"])
    if symmetrisation != sod.Params.symmetrisation:  # the default reuses the quick run
        overrides["symmetrisation"] = symmetrisation
    checks, _ = run("sod", tuple(sorted(overrides.items())))
    assert checks["net momentum / sum m|v_x|"].measured < MOMENTUM_ROUND_OFF
    assert checks["shock position"].passed  # the tube ran to t = 0.2 and made its shock


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason=SOD_L1_REASON)
def test_sod_64_no_worse_than_swift():
    checks, _ = run("sod", (("resolution", 64),))
    assert not failures(checks)


@pytest.mark.slow
def test_soundwave_viscous_damping_converges_at_first_order():
    summaries = []
    for n in (16, 32, 64):
        _, summary = run("soundwave", (("resolution", n),))
        summaries.append({**summary, "case": f"lattice_viscous_{n}",
                          "overrides": {"resolution": n}})
    rows = {c.check: c for c in soundwave.tier_checks(summaries)}
    for name, row in rows.items():
        if "amplitude error order" in name or "phase Richardson order" in name:
            assert row.passed, f"{name}: {row.measured:.3g} < {row.tolerance:.3g}"
