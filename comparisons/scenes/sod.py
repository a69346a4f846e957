"""Scene ``sod``: the Sod shock tube in SWIFT's SodShock_3D geometry, against the exact solution.

Periodic box 2 x 0.5 x 0.5; left state (rho, v, P) = (1, 0, 1) for x < 1 and right state
(0.125, 0, 0.1) for x >= 1, so a mirrored interface sits at x = 0 (= 2); gamma = 5/3; t = 0.2.
Equal-mass particles from one relaxed glass tile, scaled twice as wide on the right (8x fewer
particles per volume). At t = 0.2 the waves from x = 1 (rarefaction head 0.742, tail 0.966,
contact 1.168, shock 1.369) lie inside the window 0.6 < x < 1.5, which the waves from the
mirrored interface (reaching 0.258 and 1.650) do not enter, so the one exact Riemann solution
(reference.riemann, Toro 2009 ch. 4) judges it.

Metrics (SPHENIX, Borrow et al. 2022 sec. 5.1), judged in layers (docs/judge.md):
(a) convergence: L1 per particle of density, x-velocity and pressure in the window falls
    monotonically over the full tier's resolutions 32, 64, 128 of one family of initial
    particles (glass seed 0, hydra's equations), at an order fixed in advance (tier_checks);
(b) features in units of h: the undisturbed left state's density and pressure, the positions of
    the rarefaction's head and tail, the contact and the shock, the pressure blip at the
    contact, total energy; (preconditions) the shock has left the initial jump; (spf's scheme)
    momentum at round-off;
(c) same-equations equivalence: spf's peer configuration (SWIFT minimal's documented equations,
    neighbour number, h solve and viscosity parameters) on the very particles SWIFT ran from
    has SWIFT minimal's density and pressure L1 within twice the seed scatter of that L1;
(d) hydra against SWIFT: the ratio of spf's L1 to SWIFT minimal's per field, a ranking (info),
    never an allowance.
The peers are SWIFT minimal and SPHENIX run from spf's own initial particles (reference/peers):
at 32 and 64 both are scored here from their snapshots by the same functions that measure
spf; at 128 their values are the ones reference/peers/README.md tabulates (the snapshots are
too large to keep), on spf's glass seed 0 particles.
"""

import functools
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from reference import peers, riemann, smoothing
from spf.particles import Box, Particles
from spf.symmetrisation import SYMMETRISATIONS
from spf.physics import Conservation
from spf.units import DIMENSIONLESS

from ..common import checks, stress
from ..common.cost import Cost, courant_steps, smoothing_length
from ..common.peer_particles import INITIAL_PARTICLES, peer_initial_particles, peer_problems
from ..common.engine_options import HydroOptions, hydro_spec
from ..common.parameters import parameter
from .glass import cached_glass, glass_problems, tile
from ..common.profiles import (binned_profile, convergence_order, l1_per_particle, measured_value,
                       profile_figure)

NAME = "sod"
METRICS_VERSION = 1  # 1: the "long enough" row (shock travel in h)
DESCRIPTION = ("Sod shock tube (SWIFT SodShock_3D geometry, 2 x 0.5 x 0.5, gamma 5/3, t = 0.2) "
               "against the exact Riemann solution")

GAMMA = 5.0 / 3.0
LEFT = (1.0, 0.0, 1.0)  # (rho, v_x, P) for x < 1
RIGHT = (0.125, 0.0, 0.1)  # (rho, v_x, P) for x >= 1
INTERFACE = 1.0
BOX = (2.0, 0.5, 0.5)
WINDOW = (0.6, 1.5)  # SPHENIX's window: free of the mirrored interface's waves up to t = 0.2
FEATURE_HALF_WIDTH = 0.05  # SPHENIX (Borrow et al. 2022 sec. 5.1): +-0.05 around each wave


# Momentum: pair forces are antisymmetric bit for bit and the ICs are at rest, so |sum m v|
# stays at round-off relative to sum m |v| (1e-16 per operation, ~1e5 accumulations). A
# property of spf's global step (individual steps break it), so a precondition of spf's runs.
MOMENTUM_ROUND_OFF = 1e-12
# Wave positions: SPH spreads a discontinuity over a few h; its level crossing lies within one
# h of the exact one (the rarefaction's head and tail: the crossings of 10 % and 90 % of the
# density drop; the contact: (rho*_L + rho*_R)/2; the shock: (P* + P_R)/2 of the binned
# pressure). Positive controls at 32: SWIFT minimal and SPHENIX within 0.60 h (head 0.46-0.50,
# tail 0.48-0.59), spf's glass seeds 0-2 within 0.79 h (docs/judge.md).
WAVE_POSITION_TOLERANCE_H = 1.0
SHOCK_POSITION_TOLERANCE_H = WAVE_POSITION_TOLERANCE_H
# The undisturbed left state (between the mirrored interface's rarefaction head, 0.258 at
# t = 0.2, and the rarefaction's head, 0.742, 2h in from each): the SPH density of a relaxed glass at rest is
# the exact one but for the kernel sum's bias, -0.22 % for spf's M4 at N_SPH 52, 0.00 % for
# SWIFT minimal (grad-h, 48) on the same particles; 1 % is 4x the largest and 1/5 of a 5 %
# normalisation error (the negative control, tests/test_judge_controls.py).
UNDISTURBED_STATE_TOLERANCE = 0.01
# Total energy: the pair-symmetric equations conserve it in continuous time (Monaghan 1992
# sec. 3); what remains is the KDK error: spf -1e-5 at 32, SWIFT +1.3e-3 (individual steps with
# its limiter); 1 % flags a leak (as the Sedov scene).
ENERGY_TOLERANCE = 1e-2
# L1 order between two resolutions: a contact, which SPH does not sharpen, limits L1 to order
# ~1/2 even for perfect shocks; positive controls SWIFT minimal 0.59-0.74 and SPHENIX 0.50-0.71
# (32 -> 64, reference/peers); 0.4 allows one pair's noise.
MINIMUM_L1_ORDER = 0.4
# Long enough to measure: the shock forms over ~2-3 h; until it has moved 3 h from the
# interface the profile is the smoothed initial jump, and L1 measures the initial smoothing.
MINIMUM_SHOCK_TRAVEL_H = 3.0
# The reproducibility of the L1 norms per resolution: their relative standard deviation over
# glass seeds 0, 1, 2 (docs/judge.md), the larger of hydra's equations and the peer
# configuration per field. A resolution without one has no equivalence check (an allowance is
# never borrowed from another resolution).
SEED_SCATTER = {32: {"density": 0.026, "velocity": 0.025, "pressure": 0.026},
                64: {"density": 0.019, "velocity": 0.025, "pressure": 0.022}}
SEED_SCATTER_32 = SEED_SCATTER[32]
# Same-equations equivalence (layer c): spf's peer configuration and SWIFT minimal on the same
# particles agree within twice the seed scatter: a difference below it is one this test cannot
# resolve, one above it is a difference of scheme. Velocity is left out: its L1 is set by the
# post-shock ringing, i.e. by the viscosity, whose form differs (Monaghan's mu against SWIFT's
# signal velocity): changing only spf's alpha, beta and switch to SWIFT's moves spf's v_x L1 by
# 12 % and its density and pressure L1 by 1.3 % and 0.0 % (docs/judge.md).
EQUIVALENCE_FIELDS = ("density", "pressure")
EQUIVALENCE_MARGIN = {n: {field: 2.0 * scatter[field] for field in EQUIVALENCE_FIELDS}
                      for n, scatter in SEED_SCATTER.items()}
FIELDS = ("density", "velocity", "pressure")
SWEEP_L1 = f"L1 density in {WINDOW[0]} < x < {WINDOW[1]}"  # what the stress tier's sweep plots


@dataclass(frozen=True)
class Params(HydroOptions):
    resolution: int = parameter(64, "left-state particles per unit length along x (SWIFT: 64, "
                                "128)", units="1/code length", minimum=1,
                                constraint=lambda d: "with the glass, a multiple of 4 x "
                                f"glass_n_per_side ({4 * d['glass_n_per_side']} at the default "
                                f"glass_n_per_side = {d['glass_n_per_side']})")
    glass_n_per_side: int = parameter(8, "particles per side of the glass tile; resolution "
                                      "must be a multiple of 4x this", units="particles",
                                      minimum=1)
    glass_seed: int = parameter(0, "random seed of the glass tile", minimum=0)
    # "glass": particles from the scene's own glass; "peer": the very particles the peer
    # code (SWIFT, reference/peers) ran from, at resolution 32
    initial_particles: str = parameter("glass", "initial particles: the scene's own glass, or "
                                       "the ones the peer code ran from",
                                       choices=INITIAL_PARTICLES)
    t_end: float = parameter(0.2, "end time; the exact solution holds while the mirrored "
                             "interface's waves stay outside the window, until 0.28",
                             units="code time", above=0.0, below=0.28)
    output_times: tuple = parameter((), "extra snapshot times", units="code time", minimum=0.0)

    def __post_init__(self):
        if self.initial_particles not in INITIAL_PARTICLES:
            raise ValueError(f"initial_particles must be one of {', '.join(INITIAL_PARTICLES)}, "
                             f"got {self.initial_particles!r}")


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


def parameter_problems(p):
    if p.initial_particles == "peer":
        return peer_problems("sod", p.resolution)
    try:
        _tile_counts(p)
    except ValueError as error:
        return [str(error)]
    return glass_problems(p.glass_n_per_side ** 3, p.n_sph)


def cost(p):
    """Particles: res^3/4 on the left, 1/8 of that on the right. Steps: Courant on the left
    state's h with v_sig = 2 c_L + u* (the star-state speed; measured 67 and 122 steps at
    resolutions 32 and 64, estimated 63 and 126)."""
    c_left = math.sqrt(GAMMA * LEFT[2] / LEFT[0])
    _, u_star = riemann.star_state(*LEFT, *RIGHT, GAMMA)
    h = smoothing_length(LEFT[0] * p.resolution ** 3, p.n_sph)
    return Cost(9 * p.resolution ** 3 // 32, courant_steps(p.t_end, h, 2 * c_left + abs(u_star)))


def box(p):
    return Box(BOX)


def initial_conditions(p):
    """Equal-mass glass particles: left tile edge G/n, right tile edge 2G/n (density 1/8); or
    the peer runs' own initial particles (``initial_particles="peer"``)."""
    if p.initial_particles == "peer":
        particles, peer_box = peer_initial_particles(
            "sod", p.resolution, group=lambda x: x[:, 0] >= INTERFACE,
            group_names={0: "left", 1: "right"})
        return particles, peer_box, DIMENSIONLESS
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
    return particles, box(p), DIMENSIONLESS


def physics(p):
    return [hydro_spec(p, gamma=GAMMA), Conservation()]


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


def initial_energy():
    """Total energy of the initial state, exactly: the internal energy P/(gamma - 1) per volume
    of each half of the box (both states at rest); an SPH code's particles carry it exactly."""
    half = 0.5 * BOX[0] * BOX[1] * BOX[2]
    return half * (LEFT[2] + RIGHT[2]) / (GAMMA - 1.0)


def on_peer_particles(p):
    """True when the run starts from the particles SWIFT ran from: the peer's own file, or spf's
    glass seed 0 at the default tile, neighbour number and kernel, from which every peer run
    started (reference/peers/README.md; tests/test_reference_peers.py checks the files)."""
    return p.initial_particles == "peer" or (
        p.glass_seed == 0 and p.n_sph == Params.n_sph and p.kernel == Params.kernel
        and p.glass_n_per_side == Params.glass_n_per_side)


def is_peer_configuration(p):
    """True for spf's settings nearest SWIFT minimal's (PEER_CONFIGURATION) on its particles."""
    return all(getattr(p, key) == value for key, value in PEER_CONFIGURATION.items())


def level_crossing(x, values, level, lower, upper, bin_width):
    """Where the binned profile of ``values`` crosses ``level`` once between lower and upper
    (linear between bin centres); NaN when it crosses none or several times."""
    if upper - lower < 2.0 * bin_width:  # no room for a crossing (a run too short)
        return float("nan")
    edges = np.arange(lower, upper + 1e-12, bin_width)
    centres, mean, _, _ = binned_profile(x, values, edges)
    good = np.isfinite(mean)
    centres, mean = centres[good], mean[good]
    above = mean > level
    where = np.flatnonzero(above[:-1] != above[1:])
    if where.size != 1:
        return float("nan")
    k = where[0]
    fraction = (mean[k] - level) / (mean[k] - mean[k + 1])
    return float(centres[k] + fraction * (centres[k + 1] - centres[k]))


def wave_fronts(t):
    """{front: (density level, search interval)} of the fronts judged by their level crossing:
    the rarefaction's head and tail (10 % and 90 % of the density drop to rho*_L) and the
    contact ((rho*_L + rho*_R)/2)."""
    waves = riemann.wave_positions(t, INTERFACE, LEFT, RIGHT, GAMMA)
    rho_left, rho_right = riemann.star_densities(LEFT, RIGHT, GAMMA)
    drop = LEFT[0] - rho_left
    gap = FEATURE_HALF_WIDTH  # keep each search clear of the neighbouring front
    return {"rarefaction head": (LEFT[0] - 0.1 * drop, (WINDOW[0], waves["rarefaction tail"])),
            "rarefaction tail": (LEFT[0] - 0.9 * drop, (waves["rarefaction head"],
                                                        waves["contact"] - gap)),
            "contact": (0.5 * (rho_left + rho_right), (waves["rarefaction tail"] + gap,
                                                       waves["shock"] - gap))}


def feature_rows(x, density, pressure, velocity, mass, internal_energy, h, t, resolution):
    """Layer (b): the fronts in units of h, the undisturbed left state, the blip, total energy,
    the shock's travel (a precondition): from particle arrays, spf's or another code's alike."""
    rows = []
    waves = riemann.wave_positions(t, INTERFACE, LEFT, RIGHT, GAMMA)
    p_star, _ = riemann.star_state(*LEFT, *RIGHT, GAMMA)
    # the mirrored interface at x = 0 (right state below it) sends a rarefaction into the left
    # state too: the undisturbed left state lies between the two heads
    mirrored_head = riemann.wave_positions(t, 0.0, RIGHT, LEFT, GAMMA)["rarefaction head"]
    h_left = float(np.median(h[(x > mirrored_head) & (x < waves["rarefaction head"])]))
    bin_width = 0.5 / resolution
    fine = np.linspace(WINDOW[0], WINDOW[1], 4001)
    for name, (level, (lower, upper)) in wave_fronts(t).items():
        near = np.abs(x - waves[name]) < FEATURE_HALF_WIDTH
        h_front = float(np.median(h[near]))
        # the exact profile smoothed at the front's h: what SPH at that h can reach
        smoothed = smoothing.smoothed_slab(lambda s: exact(s, t)[0], fine, h_front)
        expected = level_crossing(fine, smoothed, level, lower, upper, fine[1] - fine[0])
        measured = level_crossing(x, density, level, lower, upper, bin_width)
        rows.append(checks.absolute(
            f"{name} position", measured, expected, WAVE_POSITION_TOLERANCE_H * h_front,
            "code length", f"within {WAVE_POSITION_TOLERANCE_H:g} h (median h at the front) of "
            f"where the exact density smoothed at that h crosses {level:.4g} (Toro 2009 "
            "ch. 4; reference.smoothing)"))
    near_shock = np.abs(x - waves["shock"]) < FEATURE_HALF_WIDTH
    h_shock = float(np.median(h[near_shock]))
    rows.append(checks.absolute(
        "shock position", shock_position(x, pressure, resolution, waves["contact"], p_star),
        waves["shock"], SHOCK_POSITION_TOLERANCE_H * h_shock, "code length",
        f"within {SHOCK_POSITION_TOLERANCE_H:g} h (median h at the shock) of the exact position "
        "(Toro 2009 eq. 4.59); midpoint of the binned pressure jump"))
    undisturbed = (x > mirrored_head + 2.0 * h_left) & (x < waves["rarefaction head"]
                                                          - 2.0 * h_left)
    for label, values, state in (("density", density, LEFT[0]), ("pressure", pressure, LEFT[2])):
        rows.append(checks.relative(
            f"undisturbed left state: median {label}", float(np.median(values[undisturbed])),
            state, UNDISTURBED_STATE_TOLERANCE, "code",
            f"the left state, 2h inside {mirrored_head:.3f} < x < {waves['rarefaction head']:.3f}"
            " (no wave has reached it); kernel-sum bias of a relaxed glass only"))
    rho_star_left, rho_star_right = riemann.star_densities(LEFT, RIGHT, GAMMA)
    rows.append(checks.upper_bound(
        "pressure blip at contact", pressure_blip(x, pressure, resolution, waves["contact"],
                                                  p_star),
        0.5 * (rho_star_left / rho_star_right - 1.0), "fraction of P*",
        "max of binned (P - P*)/P* within 0.05 of the contact; ceiling: density smoothed to "
        "(rho*_L + rho*_R)/2 at the hot side's u, the largest blip standard SPH can make"))
    energy = float(np.sum(mass * (internal_energy + 0.5 * np.sum(velocity ** 2, axis=1))))
    rows.append(checks.upper_bound(
        "|E_end/E_0 - 1|", abs(energy / initial_energy() - 1.0), ENERGY_TOLERANCE, "fraction",
        "total energy against the initial state's (periodic box, no sources): KDK error only"))
    rows.append(checks.lower_bound(
        "shock travel from the interface / h", (waves["shock"] - INTERFACE) / h_left,
        MINIMUM_SHOCK_TRAVEL_H, "h (left state)", "long enough to measure: the shock has left "
        "the smoothed initial jump (Toro 2009 eq. 4.59 for its position)", role="precondition"))
    return rows


def metrics(result, p):
    particles = result.particles
    t = result.time
    x = particles.position[:, 0]
    fields = _particle_fields(particles)
    exact_fields = dict(zip(FIELDS, exact(x, t)))
    errors = window_l1(x, fields, t)
    rows = l1_rows(errors, p.resolution, on_peer_particles(p), is_peer_configuration(p))
    waves = riemann.wave_positions(t, INTERFACE, LEFT, RIGHT, GAMMA)
    for name, position in waves.items():
        near = np.abs(x - position) < FEATURE_HALF_WIDTH
        # Across the contact only the density changes; its pressure is the blip check.
        for field in (("density",) if name == "contact" else FIELDS):
            l1 = l1_per_particle(fields[field], exact_fields[field], near)
            rows.append(checks.info(
                f"L1 {field} near {name}", l1, "code",
                f"SPHENIX feature window +-{FEATURE_HALF_WIDTH}: where the error sits (the "
                f"exact {field} changes by {2 * _half_range(field, position, t):.3g} across it)"))
    rows += feature_rows(x, particles.density, particles.pressure, particles.velocity,
                         particles.mass, particles.internal_energy, particles.smoothing_length,
                         t, p.resolution)
    momentum = np.abs((particles.mass[:, None] * particles.velocity).sum(axis=0)).max()
    scale = float(np.sum(particles.mass * np.abs(particles.velocity[:, 0])))
    rows.append(checks.upper_bound(
        "net momentum / sum m|v_x|", momentum / scale, MOMENTUM_ROUND_OFF, "fraction",
        "antisymmetric pair forces (Monaghan 1992 eq. 3.3) and one global step conserve "
        "momentum to round-off", role="scheme"))
    return rows


def window_l1(x, fields, t):
    """{field: L1 per particle in the window} of density, velocity (x) and pressure at time t;
    the one function that measures spf and the peers alike."""
    exact_fields = dict(zip(FIELDS, exact(x, t)))
    in_window = (x > WINDOW[0]) & (x < WINDOW[1])
    return {field: l1_per_particle(fields[field], exact_fields[field], in_window)
            for field in FIELDS}


@functools.lru_cache(maxsize=None)
def peer_l1(resolution):
    """({scheme: {field: L1}}, source, same particles?) of the peers at a resolution ({} when
    there are none)."""
    if peers.path("sod", resolution) is not None:
        values = {}
        for scheme in peers.SCHEMES:
            snapshot = peers.load(peers.path("sod", resolution, scheme))
            fields = {"density": snapshot["density"], "velocity": snapshot["velocity"][:, 0],
                      "pressure": snapshot["pressure"]}
            values[scheme] = window_l1(snapshot["position"][:, 0], fields, snapshot["time"])
        return values, f"{peers.SOURCE}, scored here", True
    if resolution == 64:
        return peers.SOD_L1_64, peers.SOURCE, True
    if resolution == 128:  # on spf's glass seed 0 particles; the snapshots are not kept
        return peers.SOD_L1_128, f"{peers.SOURCE} (tabulated: the snapshot is not kept)", True
    return {}, "", False


def l1_name(field):
    return f"L1 {field} in {WINDOW[0]} < x < {WINDOW[1]}"


def l1_rows(errors, resolution, on_peer_particles, peer_configuration):
    """The L1 rows: each a measured value (convergence judges them across resolutions); beside
    it, where SWIFT minimal ran from these very particles, the ratio to its L1 (layer d, a
    ranking); and for spf's peer configuration there, the equivalence check (layer c)."""
    values, source, same_particles = peer_l1(resolution)
    rows = []
    for field in FIELDS:
        rows.append(checks.info(l1_name(field), errors[field], "code",
                                "SPHENIX window L1 per particle against the exact solution "
                                "(Toro 2009 ch. 4); judged across resolutions"))
        if not values or not (on_peer_particles and same_particles):
            continue  # no peer ran from these particles: nothing to set beside
        minimal = values["minimal"][field]
        rows.append(checks.info(f"L1 {field}: spf / SWIFT minimal", errors[field] / minimal, "",
                                f"ranking, not a verdict; {source}"))
        if peer_configuration and field in EQUIVALENCE_FIELDS:
            margin = EQUIVALENCE_MARGIN.get(resolution, {}).get(field, float("nan"))
            row = checks.relative(
                f"L1 {field}: peer configuration against SWIFT minimal", errors[field], minimal,
                margin, "code", f"same equations on the same particles: within {margin:.3f} "
                f"(2x the seed scatter of this L1) of SWIFT minimal's {minimal:.4g}; {source}")
            rows.append(row if resolution in EQUIVALENCE_MARGIN else checks.unjudged(
                row, f"no seed scatter measured at resolution {resolution}"))
    return rows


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


def case_is_judged(overrides):
    """Courant-sweep cases (other step controls) are judged across the sweep, not alone."""
    return not any(key in overrides for key in stress.STEP_CONTROL_KEYS)


breakdown_checks = stress.breakdown_rows


def in_family(summary):
    """True for a run of the convergence family (layer a): glass seed 0 (the peer's particles at
    32 are glass seed 0's, reference/peers/README.md), spf's default equations, neighbour number,
    h update, viscosity and step controls; what changes along the ladder is the resolution."""
    overrides = summary.get("overrides", {})
    allowed = {"resolution", "initial_particles"}
    return (case_is_judged(overrides) and set(overrides) <= allowed
            and not summary.get("control"))


def tier_checks(summaries):
    """Layer (a): over the family's resolutions (the full tier: 32, 64, 128) each L1 falls
    from one resolution to the next at an order >= MINIMUM_L1_ORDER; the seed scatter of the
    L1 at 32 (info: the measurement that sets the equivalence margin); in the stress tier, the
    Courant sweep's checks (comparisons.common.stress)."""
    rows = stress.sweep_checks(summaries, SWEEP_L1)
    by_resolution = {}
    for s in summaries:
        if in_family(s):
            resolution = int(s.get("overrides", {}).get("resolution", Params.resolution))
            by_resolution.setdefault(resolution, s)
    ladder = sorted(by_resolution)
    for low, high in zip(ladder[:-1], ladder[1:]):
        for field in FIELDS:
            errors = [measured_value(by_resolution[n], l1_name(field)) for n in (low, high)]
            order = convergence_order((low, high), errors)
            rows.append(checks.lower_bound(
                f"L1 {field} order {low}->{high}", order, MINIMUM_L1_ORDER, "order",
                "contact-limited L1 order ~1/2; positive controls SWIFT 0.50-0.74 (32->64)"))
    seeds = {}
    for s in summaries:
        overrides = s.get("overrides", {})
        if (case_is_judged(overrides) and set(overrides) <= {"resolution", "glass_seed",
                                                             "initial_particles"}
                and int(overrides.get("resolution", Params.resolution)) == 32):
            seeds.setdefault(int(overrides.get("glass_seed", 0)), s)
    if len(seeds) >= 3:
        for field in FIELDS:
            values = np.array([measured_value(s, l1_name(field)) for s in seeds.values()])
            rows.append(checks.info(
                f"L1 {field}: relative seed scatter at 32", float(np.std(values, ddof=1)
                                                                  / np.mean(values)), "",
                f"standard deviation over glass seeds {sorted(seeds)} / mean; the equivalence "
                f"margin assumes {SEED_SCATTER_32[field]:.3f}"))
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


def claims(summaries, rows):
    """The report's first-page rows, one per layer: features per resolution (b), the peer
    configuration's equivalence with SWIFT minimal (c), hydra against SWIFT as a ranking (d),
    convergence over the family (a), and spf's round-off momentum (its scheme)."""
    from ..harness.claims import VERIFICATION, figure_of, from_rows, ratio_text, select

    out = []
    feature_names = ([f"{name} position" for name in ("rarefaction head", "rarefaction tail",
                                                      "contact", "shock")]
                     + ["undisturbed left state: median density",
                        "undisturbed left state: median pressure", "pressure blip at contact",
                        "|E_end/E_0 - 1|", "shock travel from the interface / h"])
    for s in summaries:
        case = s["case"]
        params = s.get("parameters", {})
        resolution = params.get("resolution", case)
        figure, caption = figure_of(summaries, case)
        label = (" (peer configuration)" if all(params.get(k) == v for k, v in
                                                PEER_CONFIGURATION.items()) else "")
        if params.get("glass_seed"):
            label += f" (glass seed {params['glass_seed']})"
        features = [r for name in feature_names for r in select(rows, check=name, case=case)]
        if features:
            out.append(from_rows(
                VERIFICATION, f"Sod, resolution {resolution}{label}: waves, left state and "
                "energy where the exact solution puts them", features, NAME,
                reference=f"fronts within {WAVE_POSITION_TOLERANCE_H:g} h of the exact (kernel-"
                          f"smoothed) ones, left state within {UNDISTURBED_STATE_TOLERANCE:.0%},"
                          f" energy within {ENERGY_TOLERANCE:g} (Toro 2009)",
                measured=", ".join(f"{r['check'].replace(' position', '')} "
                                   f"{(r['measured'] - r['expected']) / r['tolerance']:+.2f} h"
                                   for r in features if r["check"].endswith(" position")),
                figure=figure, caption=caption))
        equivalence = [r for f in EQUIVALENCE_FIELDS for r in
                       select(rows, check=f"L1 {f}: peer configuration against SWIFT minimal",
                              case=case)]
        if equivalence:
            out.append(from_rows(
                VERIFICATION, f"Sod, resolution {resolution}: SWIFT's equations in spf give "
                "SWIFT minimal's L1 on the same particles", equivalence, NAME,
                reference="SWIFT minimal: " + ", ".join(
                    f"{r['check'].split(':')[0][3:]} {r['expected']:.4g}" for r in equivalence)
                + " (within 2x the seed scatter)",
                measured=", ".join(f"{r['check'].split(':')[0][3:]} {r['measured']:.4g} "
                                   f"({r['measured'] / r['expected']:.3f}x)"
                                   for r in equivalence)))
        ranking = {f: select(rows, check=f"L1 {f}: spf / SWIFT minimal", case=case)
                   for f in FIELDS}
        if all(ranking.values()) and not label:
            l1 = {f: select(rows, check=l1_name(f), case=case) for f in FIELDS}
            out.append(from_rows(
                VERIFICATION, f"Sod, resolution {resolution}: hydra's equations against SWIFT "
                "minimal (a ranking, not a verdict)", [r[0] for r in ranking.values()], NAME,
                reference=ranking["density"][0]["reference"].split("; ", 1)[-1],
                measured=ratio_text(rows, {f: (l1[f][0] if l1[f] else None, ranking[f][0])
                                           for f in FIELDS})))
    orders = select(rows, contains=" order ", case="tier")
    if orders:
        out.append(from_rows(VERIFICATION, "Sod: L1 converges with resolution (glass seed 0, "
                             "hydra's equations)", orders, NAME,
                             reference=f"order >= {MINIMUM_L1_ORDER} (contact-limited ~1/2)",
                             measured=", ".join(f"{r['check']}: {r['measured']:.2f}"
                                                for r in orders)))
    momentum = select(rows, check="net momentum / sum m|v_x|")
    if momentum:
        out.append(from_rows(VERIFICATION, "Sod: momentum conserved to round-off (spf's "
                             "global step)", momentum, NAME))
    return out


# spf's settings nearest SWIFT minimal's (reference/peers/README.md), fixed from its documented
# settings, not from a result: its equations (grad-h), its neighbour number (48 within the
# kernel's support), an h solved every step, and its viscosity parameters (alpha 0.8, beta 3,
# the Balsara switch) in spf's Monaghan form (SWIFT's signal-velocity form has no exact
# mapping onto it)
PEER_CONFIGURATION = {"equations": "grad_h", "n_sph": 48, "smoothing": "exact", "alpha": 0.8,
                      "beta": 3.0, "balsara": True}

def tier_markdown(summaries):
    return stress.sweep_markdown(summaries, SWEEP_L1)


def tier_figure(summaries, out_dir):
    return stress.stress_figure(Path(out_dir) / "sod_courant_sweep.png", "Sod shock tube",
                                sweep=(summaries, SWEEP_L1, "resolution 32: Courant sweep"))


PEER_32 = {"resolution": 32, "initial_particles": "peer"}
PEER_64 = {"resolution": 64, "initial_particles": "peer"}
TIERS = {
    "stress": stress.sweep_cases(SYMMETRISATIONS, base={"resolution": 32}),
    # the quick cases run from the particles SWIFT ran from: hydra's equations (features, and
    # the ranking against SWIFT) and the peer configuration (its equivalence with SWIFT)
    "quick": {"res32": PEER_32,
              "res32 peer configuration": {**PEER_32, **PEER_CONFIGURATION}},
    # the convergence family (glass seed 0: 32, 64, 128; at 32 and 64 the very particles SWIFT
    # ran from, which are glass seed 0's), the seed scatter at 32 (seeds 1, 2), and the peer
    # configuration at 32 and 64 on SWIFT's particles
    "full": {"res32": PEER_32,
             "res32 peer configuration": {**PEER_32, **PEER_CONFIGURATION},
             "res32 seed=1": {"resolution": 32, "glass_seed": 1},
             "res32 seed=2": {"resolution": 32, "glass_seed": 2},
             "res64": PEER_64,
             "res64 peer configuration": {**PEER_64, **PEER_CONFIGURATION},
             "res128": {"resolution": 128}},  # 128: 589,824 particles, SWIFT's default
}


def discussion(summaries, rows):
    """Where spf's Sod error stands against SWIFT's, every number from the rows."""
    from ..harness.claims import select

    parts = []
    for s in summaries:
        ratios = {f: select(rows, check=f"L1 {f}: spf / SWIFT minimal", case=s["case"])
                  for f in FIELDS}
        if not all(ratios.values()):
            continue
        params = s.get("parameters", {})
        equations = params.get("equations", "hydra")
        text = ", ".join(f"{f} {ratios[f][0]['measured']:.3f}" for f in FIELDS)
        parts.append(f"{s['case']} ({equations} equations, N_SPH {params.get('n_sph')}, "
                     f"{params.get('smoothing')} h, alpha {params.get('alpha')}, beta "
                     f"{params.get('beta')}): L1 / SWIFT minimal's = {text}.")
    if not parts:
        return ""
    text = ("The layers of this scene's judge (docs/judge.md): convergence over one family of "
            "particles, features in units of h, the peer configuration's equivalence with SWIFT "
            "minimal, and hydra against SWIFT as a ranking. The ratios of spf's L1 to SWIFT "
            "minimal's are: " + " ".join(parts) + " hydra's equations carry the pair kernel in "
            "the pressure terms and no grad-h terms; SWIFT's minimal SPH solves the grad-h "
            "equations (spf.hydro): a difference of scheme, which the ranking shows and no "
            "allowance judges.")
    pair = [s["case"] for s in summaries if s["case"] in ("res32", "res32 peer configuration")]
    if len(pair) == 2:
        def l1(case, name):
            found = select(rows, check=name, case=case)
            return found[0]["measured"] if found else float("nan")

        # the feature windows hold per-particle means over their own particles: weight them by
        # the share of the window's particles they hold, as the total does
        fan = ("L1 density near rarefaction head", "L1 density near rarefaction tail")
        gain = l1(pair[0], l1_name("density")) - l1(pair[1], l1_name("density"))
        local = sum(l1(pair[0], name) - l1(pair[1], name) for name in fan)
        text += (f" At resolution 32 the peer configuration lowers the density L1 by "
                 f"{gain:.4f}; the per-particle L1 in the rarefaction's head and tail windows "
                 f"falls by {local:.4f} (a mean over those windows' particles only).")
    return text
