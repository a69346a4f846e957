"""Scene ``sod``: the Sod shock tube in SWIFT's SodShock_3D geometry, against the exact solution.

Periodic box 2 x 0.5 x 0.5; left state (rho, v, P) = (1, 0, 1) for x < 1 and right state
(0.125, 0, 0.1) for x >= 1, so a mirrored interface sits at x = 0 (= 2); gamma = 5/3; t = 0.2.
Equal-mass particles from one relaxed glass tile, scaled twice as wide on the right (8x fewer
particles per volume). At t = 0.2 the waves from x = 1 (rarefaction head 0.742, tail 0.966,
contact 1.168, shock 1.369) lie inside the window 0.6 < x < 1.5, which the waves from the
mirrored interface (reaching 0.258 and 1.650) do not enter, so the one exact Riemann solution
(reference.riemann, Toro 2009 ch. 4) judges it.

Metrics (SPHENIX, Borrow et al. 2022 sec. 5.1): L1 per particle of density, x-velocity and
pressure in the window, in total and in +-0.05 windows around each wave; the shock position;
the pressure blip at the contact; total momentum. Peer values: SWIFT's 'minimal' SPH (cubic
spline, 48 neighbours, Monaghan viscosity with Balsara switch, glass ICs), measured on this
machine and quoted in issue 3.
"""

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from reference import riemann
from spf.particles import Box, Particles
from spf.units import DIMENSIONLESS

from ..common import checks
from ..common.engine_options import HydroOptions, hydro_spec
from .glass import cached_glass, tile
from ..common.profiles import (binned_profile, convergence_order, l1_per_particle, measured_value,
                       profile_figure)

NAME = "sod"
DESCRIPTION = ("Sod shock tube (SWIFT SodShock_3D geometry, 2 x 0.5 x 0.5, gamma 5/3, t = 0.2) "
               "against the exact Riemann solution")

GAMMA = 5.0 / 3.0
LEFT = (1.0, 0.0, 1.0)  # (rho, v_x, P) for x < 1
RIGHT = (0.125, 0.0, 0.1)  # (rho, v_x, P) for x >= 1
INTERFACE = 1.0
BOX = (2.0, 0.5, 0.5)
WINDOW = (0.6, 1.5)  # issue 3 / SPHENIX: free of the mirrored interface's waves up to t = 0.2
FEATURE_HALF_WIDTH = 0.05  # issue 3 / SPHENIX: +-0.05 around each wave

# SWIFT 'minimal' SPH, L1 per particle (rho, v_x, P) in the window at t = 0.2 (issue 3).
SWIFT_L1 = {64: {"density": 0.0132, "velocity": 0.0318, "pressure": 0.0155},
            128: {"density": 0.0084, "velocity": 0.0229, "pressure": 0.0102}}
SWIFT_REFERENCE = "SWIFT minimal SPH, SodShock_3D, issue 3"
# SWIFT's own L1 order between 64 and 128, per field (0.65, 0.47, 0.60).
SWIFT_ORDER = {f: math.log2(SWIFT_L1[64][f] / SWIFT_L1[128][f]) for f in SWIFT_L1[64]}

# Momentum: pair forces are antisymmetric bit for bit and the ICs are at rest, so |sum m v|
# stays at round-off relative to sum m |v| (1e-16 per operation, ~1e5 accumulations).
MOMENTUM_ROUND_OFF = 1e-12
# Shock position: an SPH shock is spread over a few h; its midpoint lies within one h of the
# exact position once the viscosity has established the jump (issue 3).
SHOCK_POSITION_TOLERANCE_H = 1.0
# L1 order between two resolutions: a contact, which SPH does not sharpen, limits L1 to order
# ~1/2 even for perfect shocks; SWIFT measures 0.47-0.65; 0.4 allows one pair's noise.
MINIMUM_L1_ORDER = 0.4
FIELDS = ("density", "velocity", "pressure")


@dataclass(frozen=True)
class Params(HydroOptions):
    resolution: int = 64  # left-state particles per unit length along x (SWIFT: 64, 128)
    glass_n_per_side: int = 8  # the glass tile; resolution must be a multiple of 4x this
    glass_seed: int = 0
    t_end: float = 0.2
    output_times: tuple = ()


def _tile_counts(p):
    """Tiles (left, right) along (x, y, z); each must be a whole number for periodicity."""
    if p.resolution % (4 * p.glass_n_per_side):
        raise ValueError(f"resolution ({p.resolution}) must be a multiple of 4 x "
                         f"glass_n_per_side ({p.glass_n_per_side}) so that whole glass tiles "
                         f"fill both halves of the {BOX} box")
    per_tile = p.resolution // p.glass_n_per_side  # left tiles per unit length
    left = (per_tile, per_tile // 2, per_tile // 2)
    right = (per_tile // 2, per_tile // 4, per_tile // 4)
    return left, right


def initial_conditions(p):
    """Equal-mass glass particles: left tile edge G/n, right tile edge 2G/n (density 1/8)."""
    left_tiles, right_tiles = _tile_counts(p)
    glass, _ = cached_glass(n_per_side=p.glass_n_per_side, seed=p.glass_seed, n_sph=p.n_sph,
                            kernel=p.kernel)
    edge = p.glass_n_per_side / p.resolution
    left = tile(glass, left_tiles, (edge, edge, edge))
    right = tile(glass, right_tiles, (2 * edge, 2 * edge, 2 * edge)) + [INTERFACE, 0.0, 0.0]
    position = np.vstack([left, right])
    n_left = len(left)
    n = len(position)
    mass = LEFT[0] / p.resolution ** 3
    u = np.where(np.arange(n) < n_left, LEFT[2] / ((GAMMA - 1.0) * LEFT[0]),
                 RIGHT[2] / ((GAMMA - 1.0) * RIGHT[0]))
    group = (np.arange(n) >= n_left).astype(np.int32)
    particles = Particles(position, np.zeros((n, 3)), np.full(n, mass), u, group=group,
                          group_names={0: "left", 1: "right"})
    return particles, Box(BOX), DIMENSIONLESS


def physics(p):
    return [hydro_spec(p, gamma=GAMMA)]


def exact(x, t):
    """(rho, v_x, P) of the periodic tube: the x = 1 problem for 0.5 <= x < 1.5 and the mirrored
    problems at x = 0 and x = 2 outside (valid until their waves reach x = 0.5, 1.5: t < 0.28)."""
    x = np.asarray(x, dtype=float)
    out = [np.empty_like(x) for _ in range(3)]
    middle = (x >= 0.5) & (x < 1.5)
    for where, x0, left, right in ((middle, INTERFACE, LEFT, RIGHT),
                                   (x < 0.5, 0.0, RIGHT, LEFT), (x >= 1.5, 2.0, RIGHT, LEFT)):
        if where.any():
            values = riemann.sample(x[where], t, x0, left, right, GAMMA)
            for k in range(3):
                out[k][where] = values[k]
    return tuple(out)


def reference(p, t):
    """Exact solution on a fine grid over the box and the wave positions of the x = 1 problem."""
    x = np.linspace(0.0, BOX[0], 4001)[:-1]
    rho, v, pressure = exact(x, t)
    features = riemann.wave_positions(t, INTERFACE, LEFT, RIGHT, GAMMA) if t > 0 else {}
    return {"x": x, "density": rho, "velocity": v, "pressure": pressure,
            "internal_energy": pressure / ((GAMMA - 1.0) * rho), "features": features}


def _particle_fields(particles):
    return {"density": particles.density, "velocity": particles.velocity[:, 0],
            "pressure": particles.pressure}


def shock_position(x, pressure, resolution, contact, p_star):
    """Where the binned pressure falls through (P* + P_R)/2 beyond the contact (bins 1/n)."""
    edges = np.arange(contact + FEATURE_HALF_WIDTH, WINDOW[1] + 0.1, 1.0 / resolution)
    centres, mean, _, _ = binned_profile(x, pressure, edges)
    level = 0.5 * (p_star + RIGHT[2])
    above = np.flatnonzero(mean > level)
    if above.size == 0 or above[-1] + 1 >= len(centres):
        return float("nan")
    k = above[-1]
    fraction = (mean[k] - level) / (mean[k] - mean[k + 1])
    return float(centres[k] + fraction * (centres[k + 1] - centres[k]))


def metrics(result, p):
    particles = result.particles
    t = result.time
    x = particles.position[:, 0]
    fields = _particle_fields(particles)
    exact_fields = dict(zip(FIELDS, exact(x, t)))
    in_window = (x > WINDOW[0]) & (x < WINDOW[1])
    rows = []
    for field in FIELDS:
        l1 = l1_per_particle(fields[field], exact_fields[field], in_window)
        rows.append(_l1_ceiling_check(field, l1, p.resolution))
    features = riemann.wave_positions(t, INTERFACE, LEFT, RIGHT, GAMMA)
    for name, position in features.items():
        near = np.abs(x - position) < FEATURE_HALF_WIDTH
        # Across the contact only the density changes; its pressure is the blip check.
        for field in (("density",) if name == "contact" else FIELDS):
            l1 = l1_per_particle(fields[field], exact_fields[field], near)
            rows.append(checks.info(
                f"L1 {field} near {name}", l1, "code",
                f"SPHENIX feature window +-{FEATURE_HALF_WIDTH}: where the error sits (the "
                f"exact {field} changes by {2 * _half_range(field, position, t):.3g} across it)"))
    p_star, _ = riemann.star_state(*LEFT, *RIGHT, GAMMA)
    measured_shock = shock_position(x, particles.pressure, p.resolution, features["contact"],
                                    p_star)
    near_shock = np.abs(x - features["shock"]) < FEATURE_HALF_WIDTH
    h_shock = float(np.median(particles.smoothing_length[near_shock]))
    rows.append(checks.absolute(
        "shock position", measured_shock, features["shock"], SHOCK_POSITION_TOLERANCE_H * h_shock,
        "code length", f"within {SHOCK_POSITION_TOLERANCE_H:g} h (median h at the shock) of "
        "the exact position (Toro 2009 eq. 4.59); midpoint of the binned pressure jump"))
    rho_star_left, rho_star_right = riemann.star_densities(LEFT, RIGHT, GAMMA)
    rows.append(checks.upper_bound(
        "pressure blip at contact", pressure_blip(x, particles.pressure, p.resolution,
                                                  features["contact"], p_star),
        0.5 * (rho_star_left / rho_star_right - 1.0), "fraction of P*",
        "max of binned (P - P*)/P* within 0.05 of the contact; ceiling: density smoothed to "
        "(rho*_L + rho*_R)/2 at the hot side's u, the largest blip standard SPH can make"))
    momentum = np.abs((particles.mass[:, None] * particles.velocity).sum(axis=0)).max()
    scale = float(np.sum(particles.mass * np.abs(particles.velocity[:, 0])))
    rows.append(checks.upper_bound(
        "net momentum / sum m|v_x|", momentum / scale, MOMENTUM_ROUND_OFF, "fraction",
        "antisymmetric pair forces (Monaghan 1992 eq. 3.3) conserve momentum to round-off"))
    return rows


def _l1_ceiling_check(field, l1, resolution):
    """L1 ceiling: at 64 and 128 SWIFT's value at the same resolution (spf no worse than its
    peer); elsewhere SWIFT's 64 value carried to this resolution with SWIFT's own order."""
    name = f"L1 {field} in {WINDOW[0]} < x < {WINDOW[1]}"
    if resolution in SWIFT_L1:
        return checks.upper_bound(name, l1, SWIFT_L1[resolution][field], "code",
                                  f"no worse than {SWIFT_REFERENCE} at {resolution}")
    ceiling = SWIFT_L1[64][field] * (64.0 / resolution) ** SWIFT_ORDER[field]
    return checks.upper_bound(
        name, l1, ceiling, "code", f"{SWIFT_REFERENCE} at 64 scaled by "
        f"(64/n)^{SWIFT_ORDER[field]:.2f}, SWIFT's own 64->128 order")


def _half_range(field, position, t):
    grid = np.linspace(position - FEATURE_HALF_WIDTH, position + FEATURE_HALF_WIDTH, 401)
    values = dict(zip(FIELDS, exact(grid, t)))[field]
    return 0.5 * float(values.max() - values.min())


def pressure_blip(x, pressure, resolution, contact, p_star):
    """max over bins (width 1/n) within 0.05 of the contact of (<P> - P*)/P*."""
    edges = np.arange(contact - FEATURE_HALF_WIDTH, contact + FEATURE_HALF_WIDTH + 1e-12,
                      1.0 / resolution)
    _, mean, _, _ = binned_profile(x, pressure, edges)
    return float(np.nanmax(mean) - p_star) / p_star


def tier_checks(summaries):
    """L1 convergence order between successive resolutions of a tier (issue 3: 32, 64, 128)."""
    by_resolution = {}
    for s in summaries:
        resolution = int(s.get("overrides", {}).get("resolution", Params.resolution))
        by_resolution[resolution] = s
    ladder = sorted(by_resolution)
    rows = []
    for low, high in zip(ladder[:-1], ladder[1:]):
        for field in FIELDS:
            name = f"L1 {field} in {WINDOW[0]} < x < {WINDOW[1]}"
            errors = [measured_value(by_resolution[n], name) for n in (low, high)]
            order = convergence_order((low, high), errors)
            rows.append(checks.lower_bound(
                f"L1 {field} order {low}->{high}", order, MINIMUM_L1_ORDER, "order",
                f"contact-limited L1 order ~1/2; SWIFT {SWIFT_ORDER[field]:.2f} (64->128)"))
    return rows


def figure(result, p, out_dir):
    particles = result.particles
    x = particles.position[:, 0]
    ref = reference(p, result.time)
    edges = np.arange(0.0, BOX[0] + 1e-12, 1.0 / p.resolution)
    values = {"density": particles.density, "velocity": particles.velocity[:, 0],
              "pressure": particles.pressure, "internal_energy": particles.internal_energy}
    labels = {"density": "density", "velocity": "v_x", "pressure": "pressure",
              "internal_energy": "internal energy u"}
    panels = [{"label": labels[k], "coordinate": x, "values": values[k], "edges": edges,
               "exact_coordinate": ref["x"], "exact_values": ref[k], "xlim": (0.4, 1.7),
               "vlines": {**ref["features"], "window lo": WINDOW[0], "window hi": WINDOW[1]}}
              for k in values]
    return profile_figure(Path(out_dir) / "sod.png", panels, result, physics(p),
                          f"Sod shock tube, resolution {p.resolution} (window "
                          f"{WINDOW[0]} < x < {WINDOW[1]} dotted)", ncols=2)


TIERS = {
    "quick": {"res32": {"resolution": 32}},
    "full": {"res32": {"resolution": 32}, "res64": {"resolution": 64},
             "res128": {"resolution": 128}},  # 128: 589,824 particles, SWIFT's default
}
