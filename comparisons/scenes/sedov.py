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

Peers: the peer rule of the Sod scene (a peer on the same particles at the same resolution,
times 1 + s, s the relative difference between SWIFT's minimal and SPHENIX schemes in the same
quantity). At 32^3 both schemes' values are computed here from their snapshots (reference/peers)
by the same functions that measure spf; at 16^3 and 64^3 only SWIFT minimal's binned peak is
known (reference/peers README; issue 3), with the spread of 32^3.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np

import functools

from reference import peers, sedov
from spf.kernels import kernel_id, kernel_w_array
from spf.particles import Box, Particles
from spf.physics import Conservation
from spf.symmetrisation import SYMMETRISATIONS
from spf.units import DIMENSIONLESS

from ..common import checks, stress
from ..common.cost import Cost, courant_steps, smoothing_length
from ..common.peer_particles import INITIAL_PARTICLES, peer_initial_particles, peer_problems
from ..common.peer_rule import peer_bound
from ..common.engine_options import HydroOptions, hydro_spec
from ..common.parameters import parameter
from .glass import cached_glass, glass_problems, tile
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
BIN_WIDTH = 0.01  # issue 3: SWIFT's peer values use radial bins 0.01 wide
SHELL = (0.2, 1.2)  # issue 3: L1 over 0.2 < r/R < 1.2
PEAK_DENSITY_EXACT = (GAMMA + 1.0) / (GAMMA - 1.0)  # strong-shock jump

# SWIFT minimal SPH's binned density peak (r/R and height) where no peer snapshot is kept:
# 16^3 on spf's particles (reference/peers/README.md), 64^3 on SWIFT's own glass (issue 3).
SWIFT_PEAK = {16: ({"radius": 0.907, "density": 1.56}, "SWIFT minimal, reference/peers/README.md"),
              64: ({"radius": 0.964, "density": 2.81}, "SWIFT minimal on its own glass, issue 3")}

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
# L1 order over the ladder: the shock limits L1 to first order; 0.5 leaves room for the
# pre-asymptotic coarse end (R/h = 4.8 at 16^3).
MINIMUM_L1_ORDER = 0.5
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
                                units="1/code length", minimum=1)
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


def blast(position, velocity, density, pressure, mass, internal_energy, t, energy_start):
    """What the metrics measure of a blast, from particle arrays (spf's or a peer's alike):
    the binned peak's radius / R and height, L1 per field in the shell, and |E_end/E_0 - 1|."""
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
    out = {"radius error": abs(1.0 - peak_radius / radius), "peak radius": peak_radius / radius,
           "peak density": peak_density,
           "energy change": abs(energy_end / energy_start - 1.0)}
    out.update({f"L1 {field}": l1_per_particle(fields[field], exact[field], shell)
                for field in FIELDS})
    return out


@functools.lru_cache(maxsize=None)
def peer_blast(resolution):
    """{scheme: blast(...)} of the peer snapshots at a resolution ({} when none are kept)."""
    if peers.path("sedov", resolution) is None:
        return {}
    start = peers.load(peers.initial_path("sedov", resolution))
    energy_start = float(np.sum(start["mass"] * start["internal_energy"]))
    values = {}
    for scheme in peers.SCHEMES:
        s = peers.load(peers.path("sedov", resolution, scheme))
        values[scheme] = blast(s["position"], s["velocity"], s["density"], s["pressure"],
                               s["mass"], s["internal_energy"], s["time"], energy_start)
    return values


# The peer-judged quantities: (row name, key in blast(), lower is better?, units).
PEER_QUANTITIES = (("|1 - r_peak/R|", "radius error", True, "fraction of R"),
                   ("binned peak density", "peak density", False, "code"),
                   ("|E_end/E_0 - 1|", "energy change", True, "fraction"),
                   *((f"L1 {f} in {SHELL[0]} < r/R < {SHELL[1]}", f"L1 {f}", True, "code")
                     for f in FIELDS))


def peer_rows(measured, resolution):
    """Rows judged by the peer rule (see the module docstring), with spf / SWIFT beside each."""
    values = peer_blast(resolution)
    rows = []
    if values:
        source = f"{peers.SOURCE}, scored here, same particles"
    elif resolution in SWIFT_PEAK:
        peak, source = SWIFT_PEAK[resolution]
        values = {"minimal": {"radius error": abs(1.0 - peak["radius"]),
                              "peak density": peak["density"]}}
    else:
        return rows
    spread_source = peer_blast(32)
    for name, key, lower_is_better, units in PEER_QUANTITIES:
        if key not in values["minimal"]:
            continue
        minimal = values["minimal"][key]
        if "sphenix" in values:
            bound, spread = peer_bound(minimal, values["sphenix"][key], lower_is_better)
        else:  # only minimal at this resolution: the spread measured at 32^3
            spread = abs(spread_source["sphenix"][key] / spread_source["minimal"][key] - 1.0)
            bound, spread = peer_bound(minimal, None, lower_is_better, spread)
        sign = "+" if lower_is_better else "-"
        where = (f"peer rule: SWIFT minimal {minimal:.4g}, allowance 1 {sign} {spread:.3f} (the spread "
                 f"of SWIFT's two schemes{'' if 'sphenix' in values else ' at 32^3'}); {source}")
        if lower_is_better:
            rows.append(checks.upper_bound(f"{name} vs SWIFT at {resolution}", measured[key],
                                           bound, units, where))
        else:
            rows.append(checks.lower_bound(f"{name} vs SWIFT at {resolution}", measured[key],
                                           bound, units, where,
                                           expected=PEAK_DENSITY_EXACT))
        rows.append(checks.info(f"{name}: spf / SWIFT minimal", measured[key] / minimal, "",
                                f"ranking beside the verdict; {source}"))
    return rows


def metrics(result, p):
    particles = result.particles
    t = result.time
    radius = sedov.shock_radius(ENERGY, DENSITY, t, GAMMA)
    r, _, _ = radial_fields(particles)
    conservation = result.records["conservation"]
    energy = conservation["kinetic"] + conservation["thermal"]
    measured = blast(particles.position, particles.velocity, particles.density,
                     particles.pressure, particles.mass, particles.internal_energy, t, energy[0])
    ahead = r > 1.3 * radius
    # ambient h ahead of the shock; once the shock fills the box, the median h of all gas
    h_ambient = float(np.median(particles.smoothing_length[ahead if ahead.any() else slice(None)]))
    rows = [checks.absolute(
        "shock radius r_peak/R", measured["peak radius"], 1.0,
        SHOCK_RADIUS_TOLERANCE_H * h_ambient / radius, "fraction of R",
        f"within {SHOCK_RADIUS_TOLERANCE_H:g} ambient h of R = {radius:.5f} (Sedov 1959)")]
    if p.ambient_pressure == PRESSURE:
        rows += peer_rows(measured, p.resolution)
    else:  # the peer ran P0 = 1e-6: its rows are kept for the record, not judged
        rows += [checks.unjudged(c, f"the peer ran P0 = {PRESSURE:g}, this run "
                                    f"{p.ambient_pressure:g}")
                 for c in peer_rows(measured, p.resolution)]
    if not any(row.check.startswith("binned peak density") for row in rows):
        rows.append(checks.lower_bound(
            "peak density", measured["peak density"], DENSITY, "code",
            f"a compressed shell above the ambient rho0 (exact {PEAK_DENSITY_EXACT:g}); no peer "
            "value at this resolution", expected=PEAK_DENSITY_EXACT))
    for field in FIELDS:
        name = f"L1 {field} in {SHELL[0]} < r/R < {SHELL[1]}"
        if not any(row.check.startswith(name) for row in rows):
            rows.append(checks.info(name, measured[f"L1 {field}"], "code",
                                    "no peer value at this resolution"))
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
        MOMENTUM_ROUND_OFF, "fraction", "antisymmetric pair forces: round-off only"))
    octant = (unit > 0.0) @ np.array([1, 2, 4])
    per_octant = np.bincount(octant, weights=radial_momentum, minlength=8)
    rows.append(checks.upper_bound(
        "octant spread of radial momentum", float(np.max(np.abs(per_octant / per_octant.mean()
                                                                 - 1.0))),
        OCTANT_SPREAD_TOLERANCE, "fraction", "max |p_octant/mean - 1|; a spherical blast has 0"))
    rows.append(checks.lower_bound(
        "shock radius R / ambient h", radius / h_ambient, MINIMUM_SHOCK_RADIUS_H, "h",
        "long enough to measure: the shock is outside the deposition region"))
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


def shell_l1(summaries, field, resolutions):
    """{case: L1 of a field in the shell} across run summaries ({case: resolution} given),
    whether a case's row is judged against a peer (named "... vs SWIFT at N", where a peer
    snapshot is kept) or is a measured value (no peer at that resolution)."""
    name = f"L1 {field} in {SHELL[0]} < r/R < {SHELL[1]}"
    values = {}
    for summary in summaries:
        for check in (name, f"{name} vs SWIFT at {resolutions[summary['case']]}"):
            values.update(measured_values([summary], check))
    return values


def tier_checks(summaries):
    """L1 convergence order of each field over the tier's resolutions (issue 3: 16, 32, 64);
    in the stress tier, the Courant sweep's checks (comparisons.common.stress)."""
    rows = stress.sweep_checks(summaries, SWEEP_L1)
    # the ladder: cases at the default step controls, ambient pressure and length
    summaries = [s for s in summaries if case_is_judged(s.get("overrides", {}))
                 and not set(s.get("overrides", {})) & {"ambient_pressure", "t_end"}]
    resolutions = {s["case"]: int(s.get("overrides", {}).get("resolution", Params.resolution))
                   for s in summaries}
    if len(set(resolutions.values())) < 2:
        return rows
    ladder = "->".join(str(n) for n in sorted(set(resolutions.values())))
    for field in FIELDS:
        values = shell_l1(summaries, field, resolutions)
        cases = sorted(values, key=resolutions.get)
        order = convergence_order([resolutions[c] for c in cases], [values[c] for c in cases])
        rows.append(checks.lower_bound(f"L1 {field} order {ladder}", order, MINIMUM_L1_ORDER,
                                       "order", "shock-limited first order, with margin"))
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
    """First-page rows: the blast against SWIFT on the same particles per resolution, the
    shock radius, energy and momentum, and (full tier) the L1 orders."""
    from ..harness.claims import VERIFICATION, figure_of, from_rows, ratio_text, select

    out = []
    for s in summaries:
        case = s["case"]
        peer = [r for r in select(rows, case=case) if " vs SWIFT at " in r["check"]]
        figure, caption = figure_of(summaries, case)
        resolution = s["parameters"]["resolution"]
        if peer:
            shown = {"peak r/R": "|1 - r_peak/R|", "peak rho": "binned peak density",
                     "|dE/E|": "|E_end/E_0 - 1|", "L1 rho": "L1 density in"}
            pairs = {}
            for label, start in shown.items():
                value = [r for r in peer if r["check"].startswith(start)]
                ratio = [r for r in select(rows, case=case, contains="spf / SWIFT minimal")
                         if r["check"].startswith(start)]
                pairs[label] = (value[0] if value else None, ratio[0] if ratio else None)
            out.append(from_rows(
                VERIFICATION, f"Sedov, {resolution}^3: shock radius, peak density, energy and "
                "L1 no worse than SWIFT's (peer rule)", peer, NAME,
                reference="SWIFT minimal on the same particles, allowance: the spread of "
                          "SWIFT's two schemes", measured=ratio_text(rows, pairs),
                figure=figure, caption=caption))
    radius = select(rows, check="shock radius r_peak/R")
    if radius:
        out.append(from_rows(VERIFICATION, "Sedov: the shock at the similarity radius", radius,
                             NAME, reference="within one ambient h of R (Sedov 1959)"))
    conserved = (select(rows, check="total energy drift")
                 + select(rows, check="net momentum / sum m|v_r|")
                 + select(rows, check="octant spread of radial momentum"))
    if conserved:
        out.append(from_rows(VERIFICATION, "Sedov: energy and momentum conserved, blast "
                             "spherical", conserved, NAME,
                             reference=f"energy drift <= {ENERGY_TOLERANCE:g}, momentum "
                                       f"<= {MOMENTUM_ROUND_OFF:g}, octants within "
                                       f"{OCTANT_SPREAD_TOLERANCE:g}"))
    orders = select(rows, contains=" order ", case="tier")
    if orders:
        out.append(from_rows(VERIFICATION, "Sedov: L1 converges with resolution", orders, NAME,
                             reference=f"order >= {MINIMUM_L1_ORDER} (shock-limited first "
                                       "order)",
                             measured=", ".join(f"{r['check']}: {r['measured']:.2f}"
                                                for r in orders)))
    return out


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
    # 32^3, where both spf and SWIFT resolve the shell, from the particles SWIFT ran from
    "quick": {"res32": {"resolution": 32, "initial_particles": "peer"}},
    "full": {"res16": {"resolution": 16},
             "res32": {"resolution": 32, "initial_particles": "peer"},
             "res64": {"resolution": 64}},
}
