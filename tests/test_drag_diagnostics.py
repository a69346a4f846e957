"""Drag-suite diagnostics on constructed particle sets with known answers, and the momentum
budget of the constant-velocity constraint."""

import numpy as np

from comparisons.drag import analysis
from comparisons.drag import setup
from spf.integrator import run
from spf.particles import Box, Particles
from spf.physics import Conservation, ConstantVelocity, GroupForce, Hydro

CORRELATION_NOISE_TOLERANCE = 0.1  # Poisson noise on ~1e4 pairs per shell is ~1 %: 10 % is gross
MOMENTUM_BUDGET_TOLERANCE = 1e-12  # hydro pair forces are antisymmetric: only round-off remains


def constructed_state(box=2.0):
    """A 10-particle clump at (1, 1, 1) moving at +100 along x, hot particles placed by hand."""
    clump = np.tile([1.0, 1.0, 1.0], (10, 1))
    hot = np.array([
        [1.10, 1.0, 1.0],   # near, co-moving: captured
        [1.0, 1.15, 1.0],   # near, co-moving within 25 %: captured
        [1.0, 1.0, 1.12],   # near but at rest: not captured
        [1.5, 1.0, 1.0],    # co-moving but far: not captured
        [0.02, 1.0, 1.0],   # far across the periodic boundary
    ])
    velocity = np.zeros((15, 3))
    velocity[:10, 0] = 100.0
    velocity[10, 0] = 100.0
    velocity[11, 0] = 80.0
    velocity[13, 0] = 100.0
    group = np.r_[np.full(10, setup.CLUMP), np.full(5, setup.MEDIUM)].astype(np.int32)
    particles = Particles(np.vstack([clump, hot]), velocity, np.ones(15), np.ones(15),
                          ids=np.arange(15), group=group)
    return particles, np.array([1.0, 1.0, 1.0]), np.array([100.0, 0.0, 0.0]), box


def test_captured_hot_particles_known_answer():
    particles, centre, v, box = constructed_state()
    ids = analysis.captured_hot_particles(particles, centre, v, box, radius=0.2,
                                          speed_fraction=0.25)
    assert sorted(ids.tolist()) == [10, 11]


def test_remoras_must_stay_captured_at_every_sample():
    first, centre, v, box = constructed_state()
    second = first.copy()
    second.velocity[11, 0] = 0.0  # particle 11 lets go before the last sample
    assert analysis.remoras([(first, centre, v), (second, centre, v)], box, 0.2, 0.25) == [10]


def test_capture_uses_the_minimum_image():
    particles, _, v, box = constructed_state()
    centre = np.array([1.98, 1.0, 1.0])  # particle 14 at x = 0.02 is 0.04 away through the face
    particles.velocity[14, 0] = 100.0
    ids = analysis.captured_hot_particles(particles, centre, v, box, 0.1, 0.25)
    assert 14 in ids.tolist()


def test_correlation_of_uniform_points_is_zero():
    rng = np.random.default_rng(4)
    points = rng.random((20000, 3))
    centres = rng.random((200, 3))
    bins = np.linspace(0.02, 0.2, 10)
    _, xi = analysis.correlation_about(points, centres, 1.0, bins, density=20000.0)
    assert np.all(np.abs(xi) < CORRELATION_NOISE_TOLERANCE)


def test_correlation_finds_a_shell():
    """Points on a thin shell of radius 0.1 about each centre give a peak in that bin only."""
    rng = np.random.default_rng(5)
    centres = rng.random((50, 3))
    direction = rng.standard_normal((50, 200, 3))
    direction /= np.linalg.norm(direction, axis=2)[..., None]
    shell = (centres[:, None, :] + 0.1 * direction).reshape(-1, 3) % 1.0
    background = rng.random((5000, 3))
    points = np.vstack([shell, background])
    bins = np.array([0.05, 0.08, 0.095, 0.105, 0.12, 0.15])
    r, xi = analysis.correlation_about(points, centres, 1.0, bins, density=len(points))
    assert int(np.argmax(xi)) == 2 and 0.095 < r[2] < 0.105
    assert xi[2] > 10 * max(xi[0], xi[1], xi[3], xi[4])


def test_constraint_impulse_closes_the_momentum_budget():
    """With the clump held at constant velocity, momentum changes only by what the constraint
    injects: p(t) - p(0) = constraint impulse, to round-off (hydro only, no mesh gravity)."""
    rng = np.random.default_rng(8)
    n_hot, n_clump = 1200, 60
    position = np.vstack([rng.random((n_hot, 3)), 0.3 + 0.02 * rng.standard_normal((n_clump, 3))])
    velocity = np.zeros((n_hot + n_clump, 3))
    u = np.r_[np.full(n_hot, 1.0), np.full(n_clump, 1e-3)]
    group = np.r_[np.zeros(n_hot), np.ones(n_clump)].astype(np.int32)
    particles = Particles(position % 1.0, velocity, np.full(n_hot + n_clump, 1.0 / n_hot), u,
                          group=group)
    result = run(particles, Box((1.0, 1.0, 1.0)),
                 [Hydro(h_min=0.01), ConstantVelocity(1, (1.0, 0.0, 0.0)),
                  GroupForce(1, "hydro", name="drag"), Conservation()],
                 t_end=1.0, n_steps=60, progress=False)
    c = result.records["conservation"]
    budget = c["momentum"] - c["momentum"][0] - c["constraint_impulse"]
    scale = particles.mass[group == 1].sum() * 1.0
    assert np.abs(budget).max() / scale < MOMENTUM_BUDGET_TOLERANCE
    drag = result.records["drag"]["force"]
    assert np.all(np.isfinite(drag)) and drag[len(drag) // 2:, 0].mean() < 0.0


def _summary(case, drag, drag_error=1.0, temperature=1e7):
    rows = [{"check": "drag", "measured": drag, "tolerance": drag_error},
            {"check": "T_hot", "measured": temperature, "tolerance": float("nan")}]
    return {"case": case, "checks": rows}


def test_realisations_are_averaged_and_their_scatter_pooled():
    from comparisons.drag import tiers as drag_tiers

    summaries = [_summary("set5 arithmetic", 9.0), _summary("set5 arithmetic seed=1", 10.0),
                 _summary("set5 arithmetic seed=2", 11.0), _summary("set5 kernel", 20.0),
                 _summary("set5 T=1e8 kernel seed=1", 5.0, temperature=1e8)]
    drags = drag_tiers.set5_drags(summaries)
    assert [seed for seed, _, _ in drags[1e7]["arithmetic"]] == [0, 1, 2]
    assert drags[1e8]["kernel"] == [(1, 5.0, 1.0)]
    mean, error, n, scatter = drag_tiers.realisation_mean(drags[1e7]["arithmetic"])
    assert (mean, n, scatter) == (10.0, 3, 1.0)
    assert np.isclose(error, 1.0 / np.sqrt(3.0))
    assert drag_tiers.realisation_mean(drags[1e7]["kernel"]) == (20.0, 1.0, 1, 1.0)
    relative, dof, block = drag_tiers.pooled_relative_scatter(summaries)
    assert dof == 2 and np.isclose(relative, 0.1)  # deviations -0.1, 0, +0.1 over 2 dof
    assert np.isclose(block, np.sqrt(np.mean(np.square([1 / 9, 1 / 10, 1 / 11]))))
    assert drag_tiers.excess_scatter(relative, block) == 0.0  # block noise explains the scatter
    assert np.isclose(drag_tiers.excess_scatter(0.13, 0.05), 0.12)
    mean, error, _, scatter = drag_tiers.realisation_mean(drags[1e7]["arithmetic"], 0.2)
    assert np.isclose(scatter, 2.0) and np.isclose(error, 2.0 / np.sqrt(3.0))  # pooled


def test_shell_peak_finds_position_height_and_width():
    r = np.arange(2.0, 400.0, 4.0)
    xi = 99.0 * np.exp(-0.5 * ((r - 138.0) / 4.25) ** 2)  # 1 + xi peaks at 100, FWHM 10 kpc
    xi[r < 40.0] = 500.0  # a higher peak outside the search range is ignored
    radius, height, width = analysis.shell_peak(r, xi, 60.0, 300.0)
    assert radius == 138.0 and np.isclose(height, 100.0)
    assert abs(width - 10.0) <= 1.5  # interpolated half-maximum crossings on 4 kpc bins


def test_symmetrisation_order_needs_significance_once_realised():
    from comparisons.drag import tiers as drag_tiers

    # kernel clearly above; arithmetic and harmonic equal within their scatter
    values = {"kernel": (20.0, 21.0, 19.0), "arithmetic": (10.0, 12.0, 8.0),
              "harmonic": (9.0, 12.0, 6.0), "geometric": (9.5, 12.0, 7.0)}
    summaries = [_summary("set5 " + name + ("" if k == 0 else f" seed={k}"), drag)
                 for name, drags in values.items() for k, drag in enumerate(drags)]
    rows = {r.check: r for r in drag_tiers.fixed_velocity_tier_checks(summaries)}
    order = next(r for name, r in rows.items() if "order kernel" in name)
    between = next(r for name, r in rows.items() if "geometric drag between" in name)
    assert not order.passed  # arithmetic > harmonic by 1 with a standard error of ~2.3
    assert between.kind == "info"  # arithmetic and harmonic unresolved: nothing to lie between
    # one run each: the block errors (1.0) judge; arithmetic - harmonic = 1 is 0.7 of them
    single = [_summary(f"set5 {name}", drags[0]) for name, drags in values.items()]
    rows = {r.check: r for r in drag_tiers.fixed_velocity_tier_checks(single)}
    assert not next(r for name, r in rows.items() if "order kernel" in name).passed
    between = next(r for name, r in rows.items() if "geometric drag between" in name)
    assert between.kind == "info"  # no resolved interval: not a test


def test_decelerating_realisations_enter_the_tables_once_with_their_scatter():
    from comparisons.drag import tiers as drag_tiers

    def run(case, radius):
        rows = [{"check": "R_eff (printed a0)", "measured": radius, "tolerance": 0.001}]
        rows += [{"check": name, "measured": 0.1, "tolerance": float("nan")}
                 for name in ("h_clump", "h_hot", "h_ij")]
        return {"case": case, "checks": rows}

    summaries = [run("M=1 x1", 0.18), run("M=1 x1 seed=1", 0.20), run("M=1 x1 seed=2", 0.22),
                 run("set2 M=1 n x2", 0.15)]
    scatter, dof = drag_tiers.pooled_radius_scatter(summaries)
    assert dof == 2 and np.isclose(scatter, 0.1)
    rows = drag_tiers.printed_a0_table_rows(summaries)
    x1 = [r for r in rows if r.case == "M=1 x1" and r.check.startswith("R_eff [Mpc]")]
    assert len(x1) == 2  # Tables 1 and 2, once each, not once per realisation
    assert np.isclose(x1[0].measured, 0.20)
    x2 = next(r for r in rows if r.case == "set2 M=1 n x2" and r.check.startswith("R_eff [Mpc]"))
    paper_error = 0.01  # Table 1, Mach 1, x2
    assert np.isclose(x2.tolerance, np.hypot(paper_error, np.hypot(0.001, 0.1 * 0.15)))
    assert "seed" not in drag_tiers.tables_side_by_side(summaries)


def test_density_exponent_is_the_log_log_slope_of_the_drag_law():
    from comparisons.drag import tiers as drag_tiers
    from reference import drag as drag_law

    factors, radii = (1, 2, 5), np.array([0.20, 0.16, 0.12])
    rho = 2e-28 * np.array(factors)
    forces = [drag_law.drag_force(r * drag_law.MEGAPARSEC, 5e7, d, 1e7) for r, d in zip(radii, rho)]
    slope, error = drag_tiers.density_exponent(radii, 0.0 * radii, factors, 500.0, 1e7,
                                               drag_law.A0_PRINTED)
    assert np.isclose(slope, np.polyfit(np.log(rho), np.log(forces), 1)[0], rtol=1e-12)
    assert error == 0.0
    _, half = drag_tiers.density_exponent(radii, 0.01 * radii, factors, 500.0, 1e7,
                                          drag_law.A0_ALTERNATIVE)
    _, full = drag_tiers.density_exponent(radii, 0.02 * radii, factors, 500.0, 1e7,
                                          drag_law.A0_ALTERNATIVE)
    assert half > 0 and np.isclose(full, 2 * half)  # linear propagation


def test_remora_none_is_judged_only_when_the_criterion_can_find_remoras():
    from comparisons.drag import tiers as drag_tiers

    def run(case, remoras, peak=3.0):
        names = {"remoras": remoras, "correlation shell: 1 + xi at the peak": peak,
                 "correlation shell: radius / 2 h_ij": 1.1, "correlation shell: radius": 140.0,
                 "correlation shell: width": 10.0}
        return {"case": case, "checks": [{"check": k, "measured": v, "tolerance": float("nan")}
                                         for k, v in names.items()]}

    blind = {r.check: r for r in drag_tiers._remora_and_shell_rows(
        [run("M=1/3 x1", 0), run("M=1 x1", 0), run("M=2 x1", 0)])}
    assert not blind["remoras at Mach 1/3: log10 of the count (factor 2)"].passed
    assert blind["remoras at Mach 1 ('none')"].kind == "info"
    assert blind["correlation shell at Mach 1/3: radius / 2 h_ij"].kind == "info"  # no shell
    seeing = {r.check: r for r in drag_tiers._remora_and_shell_rows(
        [run("M=1/3 x1", 30, peak=80.0), run("M=1/3 x1 seed=1", 40, peak=120.0),
         run("M=1 x1", 1)])}
    assert seeing["remoras at Mach 1/3: log10 of the count (factor 2)"].passed  # mean 35
    assert seeing["remoras at Mach 1 ('none')"].kind == "upper_bound"
    assert seeing["correlation shell at Mach 1/3: radius / 2 h_ij"].passed


def test_other_seeds_are_realisations_not_judged_cases():
    assert setup.case_is_judged({"velocity_kms": 161.0})
    assert not setup.case_is_judged({"glass_seed": 1, "clump_seed": 1})
