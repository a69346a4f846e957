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
the pressure blip at the contact; total momentum.

The L1 ceilings follow one rule, the peer rule: a peer code run on the same initial particles
at the same resolution (SWIFT's minimal SPH, reference/peers), times an allowance 1 + s, where s
is the relative difference between SWIFT's two schemes (minimal and SPHENIX) in the same
quantity on the same particles: the spread of two correct SPH schemes, not a number fitted to
spf. At resolution 32 both peers' values are computed here from their snapshots by the same L1
function that judges spf; at 64 they are the values reference/peers/README.md tabulates; at 128
only SWIFT minimal on its own glass is known (issue 3), with the spread of 64. Elsewhere there
is no peer, and the L1 rows are measured values only.
"""

import functools
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from reference import peers, riemann
from spf.particles import Box, Particles
from spf.symmetrisation import SYMMETRISATIONS
from spf.units import DIMENSIONLESS

from ..common import checks, stress
from ..common.cost import Cost, courant_steps, smoothing_length
from ..common.peer_particles import INITIAL_PARTICLES, peer_initial_particles, peer_problems
from ..common.peer_rule import peer_bound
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
WINDOW = (0.6, 1.5)  # issue 3 / SPHENIX: free of the mirrored interface's waves up to t = 0.2
FEATURE_HALF_WIDTH = 0.05  # issue 3 / SPHENIX: +-0.05 around each wave

# SWIFT minimal SPH at 128 on SWIFT's own glass (not spf's particles), L1 per particle in the
# window at t = 0.2 (issue 3); the only peer value at this resolution.
SWIFT_L1_128 = {"density": 0.0084, "velocity": 0.0229, "pressure": 0.0102}
SWIFT_128_REFERENCE = "SWIFT minimal SPH at 128 on its own glass (issue 3)"

# Momentum: pair forces are antisymmetric bit for bit and the ICs are at rest, so |sum m v|
# stays at round-off relative to sum m |v| (1e-16 per operation, ~1e5 accumulations).
MOMENTUM_ROUND_OFF = 1e-12
# Shock position: an SPH shock is spread over a few h; its midpoint lies within one h of the
# exact position once the viscosity has established the jump (issue 3).
SHOCK_POSITION_TOLERANCE_H = 1.0
# L1 order between two resolutions: a contact, which SPH does not sharpen, limits L1 to order
# ~1/2 even for perfect shocks; SWIFT measures 0.47-0.65; 0.4 allows one pair's noise.
MINIMUM_L1_ORDER = 0.4
# Long enough to measure: the shock forms over ~2-3 h; until it has moved 3 h from the
# interface the profile is the smoothed initial jump, and L1 measures the initial smoothing.
MINIMUM_SHOCK_TRAVEL_H = 3.0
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
    rows = []
    errors = window_l1(x, fields, t)
    for field in FIELDS:
        rows += l1_rows(field, errors[field], p.resolution)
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
    h_left = float(np.median(particles.smoothing_length[particles.group == 0]))
    rows.append(checks.lower_bound(
        "shock travel from the interface / h", (features["shock"] - INTERFACE) / h_left,
        MINIMUM_SHOCK_TRAVEL_H, "h (left state)", "long enough to measure: the shock has left "
        "the smoothed initial jump (Toro 2009 eq. 4.59 for its position)"))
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


def window_l1(x, fields, t):
    """{field: L1 per particle in the window} of density, velocity (x) and pressure at time t;
    the one function that measures spf and the peers alike."""
    exact_fields = dict(zip(FIELDS, exact(x, t)))
    in_window = (x > WINDOW[0]) & (x < WINDOW[1])
    return {field: l1_per_particle(fields[field], exact_fields[field], in_window)
            for field in FIELDS}


@functools.lru_cache(maxsize=None)
def peer_l1(resolution):
    """{scheme: {field: L1}} of the peers at a resolution ({} when there are none), and where
    the numbers come from."""
    if peers.path("sod", resolution) is not None:
        values = {}
        for scheme in peers.SCHEMES:
            snapshot = peers.load(peers.path("sod", resolution, scheme))
            fields = {"density": snapshot["density"], "velocity": snapshot["velocity"][:, 0],
                      "pressure": snapshot["pressure"]}
            values[scheme] = window_l1(snapshot["position"][:, 0], fields, snapshot["time"])
        return values, f"{peers.SOURCE}, scored here"
    if resolution == 64:
        return peers.SOD_L1_64, peers.SOURCE
    if resolution == 128:
        return {"minimal": SWIFT_L1_128, "sphenix": None}, SWIFT_128_REFERENCE
    return {}, ""


def peer_ceiling(field, resolution):
    """(ceiling, SWIFT minimal's L1, spread s, source) by the peer rule, or None without a peer."""
    values, source = peer_l1(resolution)
    if not values:
        return None
    minimal = values["minimal"][field]
    other = values.get("sphenix")
    if other is None:  # 128: no second scheme measured; the spread of 64 (same rule)
        spread = abs(peers.SOD_L1_64["sphenix"][field] / peers.SOD_L1_64["minimal"][field] - 1)
        ceiling, spread = peer_bound(minimal, None, True, spread)
    else:
        ceiling, spread = peer_bound(minimal, other[field], True)
    return ceiling, minimal, spread, source


def l1_rows(field, l1, resolution):
    """The L1 row of a field: judged by the peer rule where a peer exists (with the ratio
    spf/SWIFT beside it), else a measured value."""
    name = f"L1 {field} in {WINDOW[0]} < x < {WINDOW[1]}"
    peer = peer_ceiling(field, resolution)
    if peer is None:
        return [checks.info(name, l1, "code", f"no peer measured at resolution {resolution}")]
    ceiling, minimal, spread, source = peer
    return [checks.upper_bound(
                name, l1, ceiling, "code",
                f"peer rule: SWIFT minimal {minimal:.4g} x (1 + {spread:.3f}), the spread of "
                f"SWIFT's two schemes; {source}"),
            checks.info(f"L1 {field}: spf / SWIFT minimal", l1 / minimal, "",
                        f"ranking beside the verdict; {source}")]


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


def tier_checks(summaries):
    """L1 convergence order between successive resolutions of a tier (issue 3: 32, 64, 128);
    in the stress tier, the Courant sweep's checks (comparisons.common.stress)."""
    rows = stress.sweep_checks(summaries, SWEEP_L1)
    by_resolution = {}
    for s in summaries:
        if not case_is_judged(s.get("overrides", {})):
            continue
        resolution = int(s.get("overrides", {}).get("resolution", Params.resolution))
        by_resolution[resolution] = s
    ladder = sorted(by_resolution)
    for low, high in zip(ladder[:-1], ladder[1:]):
        for field in FIELDS:
            name = f"L1 {field} in {WINDOW[0]} < x < {WINDOW[1]}"
            errors = [measured_value(by_resolution[n], name) for n in (low, high)]
            order = convergence_order((low, high), errors)
            rows.append(checks.lower_bound(
                f"L1 {field} order {low}->{high}", order, MINIMUM_L1_ORDER, "order",
                f"contact-limited L1 order ~1/2; SWIFT 0.47-0.65 (64->128, issue 3)"))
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
    """The report's first-page rows: L1 against the peer per resolution, the shock, momentum,
    and (full tier) the convergence order."""
    from ..harness.claims import VERIFICATION, figure_of, from_rows, ratio_text, select

    out = []
    for s in summaries:
        case = s["case"]
        l1 = {f: select(rows, check=f"L1 {f} in {WINDOW[0]} < x < {WINDOW[1]}", case=case)
              for f in FIELDS}
        ratio = {f: select(rows, check=f"L1 {f}: spf / SWIFT minimal", case=case)
                 for f in FIELDS}
        judged = [r for f in FIELDS for r in l1[f] if r["kind"] != "info"]
        figure, caption = figure_of(summaries, case)
        resolution = s["parameters"]["resolution"] if "parameters" in s else case
        # two cases share a resolution in the full tier: name the configuration in the title
        configuration = " (peer configuration)" if "peer configuration" in case else ""
        if judged:
            peer = peer_l1(resolution)[0]["minimal"]
            out.append(from_rows(
                VERIFICATION, f"Sod, resolution {resolution}{configuration}: L1 of rho, v_x, P no worse than "
                "SWIFT's (peer rule)", judged, NAME,
                reference="SWIFT minimal: " + ", ".join(f"{f} {peer[f]:.3g}" for f in FIELDS)
                + " (same resolution; allowance: the spread of SWIFT's two schemes)",
                measured=ratio_text(rows, {f: (l1[f][0] if l1[f] else None,
                                              ratio[f][0] if ratio[f] else None)
                                          for f in FIELDS}),
                figure=figure, caption=caption))
    shock = select(rows, check="shock position")
    if shock:
        out.append(from_rows(VERIFICATION, "Sod: the shock where the exact solution puts it",
                             shock, NAME, reference="within one h of x_shock (Toro 2009)"))
    momentum = select(rows, check="net momentum / sum m|v_x|")
    if momentum:
        out.append(from_rows(VERIFICATION, "Sod: momentum conserved to round-off", momentum,
                             NAME))
    orders = select(rows, contains=" order ", case="tier")
    if orders:
        out.append(from_rows(VERIFICATION, "Sod: L1 converges with resolution", orders, NAME,
                             reference=f"order >= {MINIMUM_L1_ORDER} (contact-limited ~1/2)",
                             measured=", ".join(f"{r['check']}: {r['measured']:.2f}"
                                                for r in orders)))
    return out


# spf's settings nearest SWIFT minimal's (reference/peers/README.md), fixed from its documented
# settings, not from a result: its equations (grad-h), its neighbour number (48 within the
# kernel's support) and an h solved every step; spf's viscosity is kept (SWIFT's has another
# mu, with no exact mapping onto Monaghan's)
PEER_CONFIGURATION = {"equations": "grad_h", "n_sph": 48, "smoothing": "exact"}

def tier_markdown(summaries):
    return stress.sweep_markdown(summaries, SWEEP_L1)


def tier_figure(summaries, out_dir):
    return stress.stress_figure(Path(out_dir) / "sod_courant_sweep.png", "Sod shock tube",
                                sweep=(summaries, SWEEP_L1, "resolution 32: Courant sweep"))


TIERS = {
    "stress": stress.sweep_cases(SYMMETRISATIONS, base={"resolution": 32}),
    # the quick case runs from the particles SWIFT ran from, so the peer rule compares like
    # with like
    "quick": {"res32": {"resolution": 32, "initial_particles": "peer"}},
    "full": {"res32": {"resolution": 32, "initial_particles": "peer"},
             "res32 peer configuration": {"resolution": 32, "initial_particles": "peer",
                                          **PEER_CONFIGURATION},
             "res64": {"resolution": 64},
             "res64 peer configuration": {"resolution": 64, **PEER_CONFIGURATION},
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
                     f"{params.get('smoothing')} h): L1 / SWIFT minimal's = {text}.")
    if not parts:
        return ""
    text = ("On the particles SWIFT ran from, the ratios of spf's L1 to SWIFT minimal's are: "
            + " ".join(parts) + " hydra's equations carry the pair kernel in the pressure "
            "terms and no grad-h terms; SWIFT's minimal SPH solves the grad-h equations "
            "(spf.hydro).")
    pair = [s["case"] for s in summaries if s["case"] in ("res32", "res32 peer configuration")]
    if len(pair) == 2:
        def l1(case, name):
            found = select(rows, check=name, case=case)
            return found[0]["measured"] if found else float("nan")

        total = f"L1 density in {WINDOW[0]} < x < {WINDOW[1]}"
        # the feature windows hold per-particle means over their own particles: weight them by
        # the share of the window's particles they hold, as the total does
        fan = ("L1 density near rarefaction head", "L1 density near rarefaction tail")
        gain = l1(pair[0], total) - l1(pair[1], total)
        local = sum(l1(pair[0], name) - l1(pair[1], name) for name in fan)
        text += (f" At resolution 32 the grad-h configuration lowers the density L1 by "
                 f"{gain:.4f}; the per-particle L1 in the rarefaction's head and tail windows "
                 f"falls by {local:.4f} (a mean over those windows' particles only).")
    return text
