"""Scene ``sedov``: the Sedov-Taylor point blast (SWIFT's SedovBlast_3D), against the similarity
solution.

Periodic unit box of glass particles, rho0 = 1, P0 = 1e-6, gamma = 5/3; E = 1 deposited as
thermal energy in the N_SPH particles nearest the centre, weighted by the kernel W(r, h_c) with
2 h_c just beyond the N_SPH-th of them; t = 0.05, when the exact shock is at
R = xi0 (E t^2/rho0)^(1/5) = 0.34747 (xi0 = 1.15167; reference.sedov, Sedov 1959 ch. IV).

Metrics: the shock radius as the centre of the radial bin (0.01 wide, as SWIFT's peer values)
of highest mean density, the peak density (exact: (gamma+1)/(gamma-1) = 4), L1 per particle of
density, radial velocity and pressure in the shell 0.2 < r/R < 1.2, total energy, and the
symmetry of the radial momentum.

Judged in layers (docs/judge.md), as the Sod scene:
(a) convergence: the density L1 against its smoothing floor, the L1 of the exact solution
    smoothed by the kernel at the ambient h (reference.smoothing), over the same particles: what
    SPH at that h cannot beat. spf's L1 must stay within a fixed factor of the floor at every
    resolution, so it converges as the floor does (the floor's own order, 0.42 over 16-64, is
    what a perfect code reaches here; a fixed order would fail one);
(b) features: the shock at the similarity radius within one ambient h, energy conserved, the
    blast spherical; (preconditions) the shock outside the deposition region; (spf's scheme)
    momentum at round-off;
(c) same-equations equivalence: spf's peer configuration on the particles SWIFT ran from has
    SWIFT minimal's density L1 within twice its seed scatter;
(d) hydra against SWIFT: ratios of spf's values to SWIFT minimal's (info), a ranking.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np

import functools

from reference import peers, sedov, smoothing
from spf.kernels import kernel_id, kernel_w_array
from spf.particles import Box, Particles
from spf.physics import Conservation
from spf.symmetrisation import SYMMETRISATIONS
from spf.units import DIMENSIONLESS

from ..common import checks, stress
from ..common.cost import Cost, courant_steps, smoothing_length
from ..common.peer_particles import INITIAL_PARTICLES, peer_initial_particles, peer_problems
from ..common.engine_options import HydroOptions, hydro_spec
from ..common.parameters import parameter
from .glass import cached_glass, glass_problems, tile
from .sod import PEER_CONFIGURATION
from ..common.profiles import (binned_profile, convergence_order, l1_per_particle, measured_values,
                       periodic_offset, profile_figure)

NAME = "sedov"
METRICS_VERSION = 1  # 1: "long enough" and Mach rows; rows beyond the similarity solution unjudged
DESCRIPTION = ("Sedov-Taylor blast (SWIFT SedovBlast_3D: E = 1, rho0 = 1, P0 = 1e-6, gamma 5/3, "
               "t = 0.05) against the similarity solution")

GAMMA = 5.0 / 3.0
DENSITY = 1.0
PRESSURE = 1e-6
ENERGY = 1.0
CENTRE = (0.5, 0.5, 0.5)
BIN_WIDTH = 0.01  # radial bins 0.01 wide, as the SWIFT peer values were measured
SHELL = (0.2, 1.2)  # the L1 shell 0.2 < r/R < 1.2: the blast's structure, short of the periodic images
PEAK_DENSITY_EXACT = (GAMMA + 1.0) / (GAMMA - 1.0)  # strong-shock jump

# Shock radius: SPH spreads the shock over ~2h and the density peak sits behind the front by
# about one h; more than one pre-shock h means the blast runs at the wrong speed.
SHOCK_RADIUS_TOLERANCE_H = 1.0
# The pair-symmetric equations conserve energy exactly in continuous time (Monaghan 1992
# sec. 3); what remains is the O(dt^2) KDK error of an impulsive start. 1 % flags a leak.
ENERGY_TOLERANCE = 1e-2
# Net momentum of a blast at rest: antisymmetric pair forces keep it at round-off.
MOMENTUM_ROUND_OFF = 1e-12
# Octant spread of the radial momentum: the energy goes into ~N_SPH/8 particles per octant of
# a glass; a spread beyond 10 % means a directional force error, not deposition noise.
OCTANT_SPREAD_TOLERANCE = 0.1
# The density L1's relative seed scatter per resolution, the larger of spf's hydra defaults and
# the peer configuration over glass seeds 0-2 (docs/judge.md): 16^3 hydra 2.0 %, peer
# configuration 2.65 %; 32^3 hydra 1.6 % (0.4141, 0.4015, 0.4087), peer configuration 0.65 %.
# A resolution without one has no equivalence check (an allowance is never borrowed).
SEED_SCATTER = {16: 0.0265, 32: 0.016}
# The density L1 against its smoothing floor: SPH at h cannot beat the exact solution smoothed
# at h, and a correct code stays within a fixed factor of it at every resolution. The factor:
# the largest of the positive controls' (SWIFT minimal and SPHENIX on spf's particles: 1.043 and
# 1.057 at 16^3, 1.121 and 1.163 at 32^3, 1.581 and 1.385 at 64^3, the last two from runs too
# large to keep, reference/peers/README.md), widened by twice the largest seed scatter. Loose by
# necessity: SWIFT minimal's shock lags 3.6 % at 64^3 (0.7 h, within the radius check) and its
# L1 follows. Its L1 order over 16-64 is 0.16 (SPHENIX 0.07, the floor's 0.33): no fixed order
# is one that correct codes reach here, so the orders are measured values.
FLOOR_RATIO_OF_CONTROLS = 1.581
FLOOR_RATIO_CEILING = FLOOR_RATIO_OF_CONTROLS * (1.0 + 2.0 * max(SEED_SCATTER.values()))
# Same-equations equivalence (layer c): spf's peer configuration and SWIFT minimal on the same
# particles have density L1 within twice its seed scatter at that resolution.
EQUIVALENCE_MARGIN = {n: 2.0 * scatter for n, scatter in SEED_SCATTER.items()}
FIELDS = ("density", "radial velocity", "pressure")
# Long enough to measure: the energy starts in the N_SPH particles within ~2h of the centre;
# the blast is self-similar only once its shock is well outside them, R >= 3 ambient h.
MINIMUM_SHOCK_RADIUS_H = 3.0
# The similarity solution holds until the shock meets its periodic images at R = 1/2 (the
# half box); a 5 % margin keeps the spread-out SPH shock (~2h wide) away from them.
IMAGE_RADIUS = 0.5 * 0.95
USUAL_T_END = 0.05  # the scene's own t_end (SWIFT SedovBlast_3D); the stress tier runs 10x
SWEEP_RESOLUTION = 32
SWEEP_L1 = f"L1 density in {SHELL[0]} < r/R < {SHELL[1]} vs SWIFT at {SWEEP_RESOLUTION}"


@dataclass(frozen=True)
class Params(HydroOptions):
    resolution: int = parameter(32, "particles per unit length (per side of the unit box)",
                                units="1/code length", minimum=1,
                                constraint=lambda d: "with the glass, a multiple of "
                                f"glass_n_per_side (default {d['glass_n_per_side']})")
    glass_n_per_side: int = parameter(16, "particles per side of the glass tile; resolution "
                                      "must be a multiple of it", units="particles", minimum=1)
    glass_seed: int = parameter(0, "random seed of the glass tile", minimum=0)
    # "glass": particles from the scene's own glass; "peer": the very particles the peer
    # code (SWIFT, reference/peers) ran from, at resolution 32
    initial_particles: str = parameter("glass", "initial particles: the scene's own glass, or "
                                       "the ones the peer code ran from",
                                       choices=INITIAL_PARTICLES)
    t_end: float = parameter(USUAL_T_END, "end time", units="code time", above=0.0)
    long_run: bool = parameter(False, "allow t_end past ~0.077, where the shell meets its "
                               "periodic images: a conservation run whose similarity rows are "
                               "kept but not judged (the stress tier's 10x run)")
    ambient_pressure: float = parameter(PRESSURE, "ambient pressure P0 (the stress tier's strong "
                                        "shock: 1e-10)", units="code pressure", above=0.0)
    output_times: tuple = parameter((), "extra snapshot times", units="code time", minimum=0.0)

    def __post_init__(self):
        if self.initial_particles not in INITIAL_PARTICLES:
            raise ValueError(f"initial_particles must be one of {', '.join(INITIAL_PARTICLES)}, "
                             f"got {self.initial_particles!r}")


def parameter_problems(p):
    if p.initial_particles == "peer":
        lines = peer_problems("sedov", p.resolution)
        if p.ambient_pressure != PRESSURE:
            lines.append(f"the peer's particles carry P0 = {PRESSURE:g}, not ambient_pressure = "
                         f"{p.ambient_pressure:g}: use initial_particles=glass")
    else:
        lines = glass_problems(p.glass_n_per_side ** 3, p.n_sph)
        if p.resolution % p.glass_n_per_side:
            lines.append(f"resolution ({p.resolution}) must be a multiple of "
                         f"glass_n_per_side ({p.glass_n_per_side}) so that whole glass tiles "
                         "fill the unit box")
    return lines + time_problems(p)


def time_problems(p):
    """The times at which the metrics hold: the profiles reach 1.2 R (the L1 shell), which must
    fit inside the half box around the centre; a ``long_run`` opts out (its similarity rows are
    kept but not judged; energy and momentum still mean what they say)."""
    t_max = (0.5 / SHELL[1] / sedov.sedov_xi0(GAMMA)) ** 2.5 * (DENSITY / ENERGY) ** 0.5
    if p.t_end > t_max and not p.long_run:
        return [f"t_end = {p.t_end:g} puts the shell r < {SHELL[1]:g} R beyond half the unit "
                f"box; valid: t_end <= {t_max:.4g} (or long_run=true, a conservation run)"]
    return []


def cost(p):
    """Particles: resolution^3. Steps: the Courant limit in the shocked shell integrated over
    the blast, int v_sig / (C h) dt = (v_sig / v_s) R(t_end) / (C h_shell): v_sig = 2 c_2 + 3 v_2
    behind a strong shock (v_2 = 2 v_s/(gamma+1), c_2^2 = 2 gamma (gamma-1) v_s^2/(gamma+1)^2)
    and h_shell at the jump's density (gamma+1)/(gamma-1) rho0 (measured 73 steps at 16,
    estimated 86)."""
    v2 = 2.0 / (GAMMA + 1.0)
    c2 = (2.0 * GAMMA * (GAMMA - 1.0)) ** 0.5 / (GAMMA + 1.0)
    shell = smoothing_length(PEAK_DENSITY_EXACT * p.resolution ** 3, p.n_sph)
    radius = sedov.shock_radius(ENERGY, DENSITY, p.t_end, GAMMA)
    return Cost(p.resolution ** 3, courant_steps(radius, shell, 2.0 * c2 + 3.0 * v2))


def box(p):
    return Box((1.0, 1.0, 1.0))


def initial_conditions(p):
    if p.initial_particles == "peer":
        particles, peer_box = peer_initial_particles("sedov", p.resolution)
        return particles, peer_box, DIMENSIONLESS
    if p.resolution % p.glass_n_per_side:
        raise ValueError(f"resolution ({p.resolution}) must be a multiple of glass_n_per_side "
                         f"({p.glass_n_per_side}) so that whole glass tiles fill the unit box")
    glass, _ = cached_glass(n_per_side=p.glass_n_per_side, seed=p.glass_seed, n_sph=p.n_sph,
                            kernel=p.kernel)
    repeats = p.resolution // p.glass_n_per_side
    edge = 1.0 / repeats
    position = tile(glass, (repeats,) * 3, (edge,) * 3)
    n = len(position)
    mass = DENSITY / n
    u = np.full(n, p.ambient_pressure / ((GAMMA - 1.0) * DENSITY))
    u += deposit_energy(position, mass, p.n_sph, p.kernel) / mass
    particles = Particles(position, np.zeros((n, 3)), np.full(n, mass), u)
    return particles, box(p), DIMENSIONLESS


def deposit_energy(position, mass, n_sph, kernel):
    """Energy per particle: E W(r_i, h_c) / sum W over the n_sph particles nearest the centre,
    2 h_c midway between the n_sph-th and the next distance (so all n_sph get a share)."""
    r = np.linalg.norm(periodic_offset(position, CENTRE, (1.0, 1.0, 1.0)), axis=1)
    nearest = np.argsort(r)[:n_sph + 1]
    h_c = 0.25 * (r[nearest[-2]] + r[nearest[-1]])
    weight = kernel_w_array(r[nearest[:-1]], h_c, kernel_id(kernel))
    energy = np.zeros(len(position))
    energy[nearest[:-1]] = ENERGY * weight / weight.sum()
    return energy


def physics(p):
    return [hydro_spec(p, gamma=GAMMA),
            Conservation()]


def reference(p, t):
    """Similarity profiles on a radial grid and the shock radius at time t."""
    r = np.linspace(0.0, 0.5 * np.sqrt(3.0), 2001)
    radius = sedov.shock_radius(ENERGY, DENSITY, t, GAMMA)
    rho, v, pressure = sedov.profiles(r, t, ENERGY, DENSITY, GAMMA)
    return {"r": r, "density": rho, "radial velocity": v, "pressure": pressure,
            "shock_radius": radius}


def radial_fields(particles):
    offset = periodic_offset(particles.position, CENTRE, (1.0, 1.0, 1.0))
    r = np.linalg.norm(offset, axis=1)
    unit = offset / np.maximum(r, 1e-300)[:, None]
    v_r = np.einsum("ij,ij->i", particles.velocity, unit)
    return r, unit, {"density": particles.density, "radial velocity": v_r,
                     "pressure": particles.pressure}


def density_peak(r, density):
    """(radius, mean density) of the 0.01-wide radial bin with the highest mean density."""
    edges = np.arange(0.0, 0.5 + 1e-12, BIN_WIDTH)
    centres, mean, _, _ = binned_profile(r, density, edges)
    k = int(np.nanargmax(mean))
    return float(centres[k]), float(mean[k])


def ambient_smoothing_length(r, h, radius):
    """The median h ahead of the shock (r > 1.3 R); once the shock fills the box, of all gas."""
    ahead = r > 1.3 * radius
    return float(np.median(h[ahead if ahead.any() else slice(None)]))


def smoothing_floor(r, t, h_ambient, shell):
    """L1 per particle over ``shell`` of the exact density smoothed by the kernel at the ambient h
    against the exact density (reference.smoothing): the L1 below which SPH at that h cannot go."""
    grid = np.linspace(0.0, float(np.max(r[shell])) + 2.0 * h_ambient, 400)

    def profile(radii):
        return sedov.profiles(radii, t, ENERGY, DENSITY, GAMMA)[0]

    smoothed = np.interp(r[shell], grid, smoothing.smoothed_sphere(profile, grid, h_ambient))
    return l1_per_particle(smoothed, profile(r[shell]))


def blast(position, velocity, density, pressure, mass, internal_energy, h, t, energy_start):
    """What the metrics measure of a blast, from particle arrays (spf's or a peer's alike):
    the binned peak's radius / R and height, L1 per field in the shell and the density L1's
    smoothing floor, |E_end/E_0 - 1|, and the ambient h."""
    radius = sedov.shock_radius(ENERGY, DENSITY, t, GAMMA)
    offset = periodic_offset(position, CENTRE, (1.0, 1.0, 1.0))
    r = np.linalg.norm(offset, axis=1)
    unit = offset / np.maximum(r, 1e-300)[:, None]
    fields = {"density": density, "radial velocity": np.einsum("ij,ij->i", velocity, unit),
              "pressure": pressure}
    exact = dict(zip(FIELDS, sedov.profiles(r, t, ENERGY, DENSITY, GAMMA)))
    peak_radius, peak_density = density_peak(r, density)
    shell = (r > SHELL[0] * radius) & (r < SHELL[1] * radius)
    energy_end = float(np.sum(mass * (internal_energy
                                      + 0.5 * np.einsum("ij,ij->i", velocity, velocity))))
    h_ambient = ambient_smoothing_length(r, h, radius)
    out = {"radius error": abs(1.0 - peak_radius / radius), "peak radius": peak_radius / radius,
           "peak density": peak_density, "h ambient": h_ambient,
           "energy change": abs(energy_end / energy_start - 1.0),
           "floor": smoothing_floor(r, t, h_ambient, shell)}
    out.update({f"L1 {field}": l1_per_particle(fields[field], exact[field], shell)
                for field in FIELDS})
    return out


@functools.lru_cache(maxsize=None)
def peer_blast(resolution):
    """{scheme: blast(...)} of the peer snapshots at a resolution ({} when none are kept); h is
    the scene's, (1/2)(3 N_SPH m/(4 pi rho))^(1/3) (harness/score.py), so that the ambient h
    means one length for every code."""
    if peers.path("sedov", resolution) is None:
        return {}
    start = peers.load(peers.initial_path("sedov", resolution))
    energy_start = float(np.sum(start["mass"] * start["internal_energy"]))
    values = {}
    for scheme in peers.SCHEMES:
        s = peers.load(peers.path("sedov", resolution, scheme))
        h = 0.5 * (3.0 * Params.n_sph * s["mass"] / (4.0 * np.pi * s["density"])) ** (1 / 3)
        values[scheme] = blast(s["position"], s["velocity"], s["density"], s["pressure"],
                               s["mass"], s["internal_energy"], h, s["time"], energy_start)
    return values


# The quantities set beside SWIFT minimal's (layer d, a ranking): (row name, key in blast()).
PEER_QUANTITIES = (("|1 - r_peak/R|", "radius error"), ("binned peak density", "peak density"),
                   ("|E_end/E_0 - 1|", "energy change"),
                   *((f"L1 {f} in {SHELL[0]} < r/R < {SHELL[1]}", f"L1 {f}") for f in FIELDS))


def is_peer_configuration(p):
    """True for spf's settings nearest SWIFT minimal's (the Sod scene's PEER_CONFIGURATION)."""
    return all(getattr(p, key) == value for key, value in PEER_CONFIGURATION.items())


def peer_rows(measured, p):
    """Where SWIFT ran from the same particles: the ratio of each quantity to SWIFT minimal's
    (layer d, info), and for the peer configuration the density L1's equivalence (layer c)."""
    values = peer_blast(p.resolution) if p.initial_particles == "peer" else {}
    if not values:
        return []
    source = f"{peers.SOURCE}, scored here, same particles"
    rows = []
    for name, key in PEER_QUANTITIES:
        minimal = values["minimal"][key]
        rows.append(checks.info(f"{name}: spf / SWIFT minimal", measured[key] / minimal, "",
                                f"ranking, not a verdict; {source}"))
    if is_peer_configuration(p):
        minimal = values["minimal"]["L1 density"]
        margin = EQUIVALENCE_MARGIN.get(p.resolution)
        row = checks.relative(
            "L1 density: peer configuration against SWIFT minimal", measured["L1 density"],
            minimal, margin if margin is not None else float("nan"), "code",
            f"same equations on the same particles: within 2x the seed scatter of this L1 "
            f"({margin if margin is not None else float('nan'):.3f}) of SWIFT minimal's "
            f"{minimal:.4g}; {source}")
        rows.append(row if margin is not None else checks.unjudged(
            row, f"no seed scatter measured at {p.resolution}^3"))
    return rows


def metrics(result, p):
    particles = result.particles
    t = result.time
    radius = sedov.shock_radius(ENERGY, DENSITY, t, GAMMA)
    r, _, _ = radial_fields(particles)
    conservation = result.records["conservation"]
    energy = conservation["kinetic"] + conservation["thermal"]
    measured = blast(particles.position, particles.velocity, particles.density,
                     particles.pressure, particles.mass, particles.internal_energy,
                     particles.smoothing_length, t, energy[0])
    h_ambient = measured["h ambient"]
    rows = [checks.absolute(
        "shock radius r_peak/R", measured["peak radius"], 1.0,
        SHOCK_RADIUS_TOLERANCE_H * h_ambient / radius, "fraction of R",
        f"within {SHOCK_RADIUS_TOLERANCE_H:g} ambient h of R = {radius:.5f} (Sedov 1959)")]
    rows.append(checks.upper_bound(
        "L1 density / its smoothing floor", measured["L1 density"] / measured["floor"],
        FLOOR_RATIO_CEILING, "", "the floor: the exact density smoothed by the kernel at the "
        f"ambient h = {h_ambient:.4g} (reference.smoothing); the ceiling: the positive controls "
        "(SWIFT minimal and SPHENIX) widened by twice the seed scatter"))
    rows.append(checks.info("L1 density smoothing floor", measured["floor"], "code",
                            "L1 of the kernel-smoothed exact density against the exact one over "
                            "the shell's particles"))
    rows.append(checks.info("binned peak density", measured["peak density"], "code",
                            f"exact {PEAK_DENSITY_EXACT:g} at the shock; a binned SPH peak is "
                            "the shell smoothed over ~2h"))
    for field in FIELDS:
        rows.append(checks.info(f"L1 {field} in {SHELL[0]} < r/R < {SHELL[1]}",
                                measured[f"L1 {field}"], "code", "against the similarity "
                                "solution (Sedov 1959); the density's is judged against its "
                                "smoothing floor"))
    peer = peer_rows(measured, p)
    if p.ambient_pressure != PRESSURE:  # the peer ran P0 = 1e-6: kept, not judged
        peer = [checks.unjudged(c, f"the peer ran P0 = {PRESSURE:g}, this run "
                                   f"{p.ambient_pressure:g}") for c in peer]
    rows += peer
    lengths = max(1.0, t / USUAL_T_END)
    rows.append(checks.upper_bound(
        "total energy drift", abs(energy[-1] - energy[0]) / energy[0],
        ENERGY_TOLERANCE * lengths, "fraction", "pair-symmetric SPH conserves energy; KDK "
        "error only" + (f"; {ENERGY_TOLERANCE:g} x {lengths:.3g} usual lengths (a drift "
                        "growing at most linearly in time)" if lengths > 1.0 else "")))
    _, unit, fields = radial_fields(particles)
    momentum = np.abs((particles.mass[:, None] * particles.velocity).sum(axis=0)).max()
    radial_momentum = particles.mass * fields["radial velocity"]
    rows.append(checks.upper_bound(
        "net momentum / sum m|v_r|", momentum / float(np.sum(np.abs(radial_momentum))),
        MOMENTUM_ROUND_OFF, "fraction", "antisymmetric pair forces and one global step: "
        "round-off only", role="scheme"))
    octant = (unit > 0.0) @ np.array([1, 2, 4])
    per_octant = np.bincount(octant, weights=radial_momentum, minlength=8)
    rows.append(checks.upper_bound(
        "octant spread of radial momentum", float(np.max(np.abs(per_octant / per_octant.mean()
                                                                 - 1.0))),
        OCTANT_SPREAD_TOLERANCE, "fraction", "max |p_octant/mean - 1|; a spherical blast has 0"))
    rows.append(checks.lower_bound(
        "shock radius R / ambient h", radius / h_ambient, MINIMUM_SHOCK_RADIUS_H, "h",
        "long enough to measure: the shock is outside the deposition region",
        role="precondition"))
    rows.append(checks.info(
        "shock Mach number at t_end", 0.4 * radius / t / np.sqrt(GAMMA * p.ambient_pressure
                                                                  / DENSITY), "",
        "dR/dt = (2/5) R/t (Sedov 1959) over the ambient sound speed sqrt(gamma P0/rho0)"))
    if radius > IMAGE_RADIUS:
        # Past the periodic images the similarity solution judges nothing; energy, momentum
        # and the run length still mean what they say.
        why = (f"the shock (R = {radius:.3g}) has met its periodic images at R = 1/2; the "
               "similarity solution no longer applies")
        kept = ("total energy drift", "net momentum / sum m|v_r|", "shock radius R / ambient h")
        rows = [c if c.check in kept else checks.unjudged(c, why) for c in rows]
    if lengths > 1.0:
        rows += stress.drift_rows(
            stress.conservation_drift(conservation, particles),
            energy_tolerance=ENERGY_TOLERANCE * lengths,
            energy_reason=f"{ENERGY_TOLERANCE:g} x {lengths:.3g} usual lengths (linear growth)",
            momentum_tolerance=MOMENTUM_ROUND_OFF, usual_time=USUAL_T_END)
    return rows


def case_is_judged(overrides):
    """Courant-sweep cases (other step controls) are judged across the sweep, not alone."""
    return not any(key in overrides for key in stress.STEP_CONTROL_KEYS)


breakdown_checks = stress.breakdown_rows


def tier_checks(summaries):
    """The L1 orders over the tier's resolutions (16, 32, 64), spf's and its smoothing floor's
    (info: the per-case floor ratio is the judged convergence statement); in the stress tier,
    the Courant sweep's checks (comparisons.common.stress)."""
    rows = stress.sweep_checks(summaries, SWEEP_L1)
    # the ladder: cases at the default step controls, ambient pressure, length and equations
    summaries = [s for s in summaries if case_is_judged(s.get("overrides", {}))
                 and set(s.get("overrides", {})) <= {"resolution", "initial_particles"}
                 and not s.get("control")]
    resolutions = {s["case"]: int(s.get("overrides", {}).get("resolution", Params.resolution))
                   for s in summaries}
    if len(set(resolutions.values())) < 2:
        return rows
    ladder = "->".join(str(n) for n in sorted(set(resolutions.values())))
    for name, label in ((f"L1 density in {SHELL[0]} < r/R < {SHELL[1]}", "L1 density"),
                        ("L1 density smoothing floor", "smoothing floor")):
        values = measured_values(summaries, name)
        cases = sorted(values, key=resolutions.get)
        order = convergence_order([resolutions[c] for c in cases], [values[c] for c in cases])
        rows.append(checks.info(f"{label} order {ladder}", order, "order",
                                "least-squares order over the ladder; the floor's is what a "
                                "perfect code at this N_SPH reaches"))
    return rows


def figure(result, p, out_dir):
    particles = result.particles
    r, _, fields = radial_fields(particles)
    fields["internal energy u"] = particles.internal_energy
    ref = reference(p, result.time)
    ref["internal energy u"] = np.where(ref["density"] > 0, ref["pressure"] / np.maximum(
        (GAMMA - 1.0) * ref["density"], 1e-300), 0.0)
    edges = np.arange(0.0, 0.5 + 1e-12, BIN_WIDTH)
    panels = [{"label": name, "coordinate": r, "values": values, "edges": edges,
               "exact_coordinate": ref["r"], "exact_values": ref[name], "xlabel": "r",
               "xlim": (0.0, 0.5), "vlines": {"R": ref["shock_radius"]}}
              for name, values in fields.items()]
    panels[-1]["ylim"] = (0.0, 2.0 * np.nanmax(ref["internal energy u"][ref["r"] > 0.1]))
    stress.write_drift(out_dir, result, USUAL_T_END)
    return profile_figure(Path(out_dir) / "sedov.png", panels, result, physics(p),
                          f"Sedov-Taylor blast, {particles.n} particles (R = "
                          f"{ref['shock_radius']:.4f} dotted)", ncols=2)


def claims(summaries, rows):
    """First-page rows: the density L1 against its smoothing floor per resolution (a), the shock
    radius, energy and sphericity (b), the peer configuration's equivalence (c), the ranking
    against SWIFT (d), and spf's round-off momentum (its scheme)."""
    from ..harness.claims import VERIFICATION, from_rows, figure_of, select

    out = []
    floor = select(rows, check="L1 density / its smoothing floor")
    if floor:
        out.append(from_rows(
            VERIFICATION, "Sedov: density L1 within a fixed factor of its smoothing floor at "
            "every resolution", floor, NAME,
            reference=f"<= {FLOOR_RATIO_CEILING:.3g} x the L1 of the kernel-smoothed exact "
                      "solution (the positive controls SWIFT minimal and SPHENIX, widened)",
            measured=", ".join(f"{r['case']}: {r['measured']:.3f}" for r in floor)))
    radius = select(rows, check="shock radius r_peak/R")
    if radius:
        out.append(from_rows(VERIFICATION, "Sedov: the shock at the similarity radius", radius,
                             NAME, reference="within one ambient h of R (Sedov 1959)"))
    conserved = (select(rows, check="total energy drift")
                 + select(rows, check="octant spread of radial momentum"))
    if conserved:
        out.append(from_rows(VERIFICATION, "Sedov: energy conserved, blast spherical", conserved,
                             NAME, reference=f"energy drift <= {ENERGY_TOLERANCE:g}, octants "
                                             f"within {OCTANT_SPREAD_TOLERANCE:g}"))
    equivalence = select(rows, check="L1 density: peer configuration against SWIFT minimal")
    if equivalence:
        out.append(from_rows(
            VERIFICATION, "Sedov: SWIFT's equations in spf give SWIFT minimal's density L1 on "
            "the same particles", equivalence, NAME,
            reference="SWIFT minimal " + ", ".join(f"{r['expected']:.4g} ({r['case']})"
                                                   for r in equivalence)
            + " (within 2x the seed scatter)",
            measured=", ".join(f"{r['measured']:.4g} ({r['measured'] / r['expected']:.3f}x)"
                               for r in equivalence)))
    for s in summaries:
        case = s["case"]
        ranking = select(rows, case=case, contains="spf / SWIFT minimal")
        if ranking and not is_peer_configuration(resolve(s)):
            figure, caption = figure_of(summaries, case)
            out.append(from_rows(
                VERIFICATION, f"Sedov, {s['parameters']['resolution']}^3: hydra's equations "
                "against SWIFT minimal (a ranking, not a verdict)", ranking, NAME,
                reference="SWIFT minimal on the same particles",
                measured=", ".join(f"{r['check'].split(':')[0]} {r['measured']:.3g}x"
                                   for r in ranking),
                figure=figure, caption=caption))
    momentum = select(rows, check="net momentum / sum m|v_r|")
    if momentum:
        out.append(from_rows(VERIFICATION, "Sedov: momentum conserved to round-off (spf's "
                             "global step)", momentum, NAME))
    return out


def resolve(summary):
    """The Params of a stored run's recorded parameters (its overrides on the defaults)."""
    names = {f for f in Params.__dataclass_fields__}
    return Params(**{k: (tuple(v) if isinstance(v, list) else v)
                     for k, v in summary.get("parameters", {}).items() if k in names})


def tier_markdown(summaries):
    return stress.sweep_markdown(summaries, SWEEP_L1)


def tier_figure(summaries, out_dir):
    bound = ENERGY_TOLERANCE * 10.0
    long_runs = [s for s in summaries if "t_end" in s.get("overrides", {})
                 or "ambient_pressure" in s.get("overrides", {})]
    return stress.stress_figure(
        Path(out_dir) / "sedov_stress.png", "Sedov-Taylor blast",
        sweep=(summaries, SWEEP_L1, f"resolution {SWEEP_RESOLUTION}: Courant sweep"),
        drift=(long_runs, out_dir, {f"{bound:g} (10x length)": (bound, MOMENTUM_ROUND_OFF)}))


TIERS = {
    "stress": {
        **stress.sweep_cases(SYMMETRISATIONS, base={"resolution": SWEEP_RESOLUTION}),
        "strong shock P0=1e-10": {"resolution": 32, "ambient_pressure": 1e-10},
        "10x usual length": {"resolution": 16, "t_end": 10 * USUAL_T_END, "long_run": True},
    },
    # 32^3, where both spf and SWIFT resolve the shell, from the particles SWIFT ran from:
    # hydra's equations and the peer configuration (layer c)
    "quick": {"res32": {"resolution": 32, "initial_particles": "peer"},
              "res32 peer configuration": {"resolution": 32, "initial_particles": "peer",
                                           **PEER_CONFIGURATION}},
    "full": {"res16": {"resolution": 16, "initial_particles": "peer"},
             "res16 peer configuration": {"resolution": 16, "initial_particles": "peer",
                                          **PEER_CONFIGURATION},
             "res32": {"resolution": 32, "initial_particles": "peer"},
             "res32 peer configuration": {"resolution": 32, "initial_particles": "peer",
                                          **PEER_CONFIGURATION},
             "res64": {"resolution": 64}},
}
