"""Scene ``cluster_infall``: a clump falls through the cluster halo (Tittley et al. 2001 set 4,
sec. 4 and Figure 1).

The relaxed halo (cluster_halo_relax, cached) at rest at the origin; the relaxed clump
(infall_clump, cached) placed 3 Mpc from the halo's centre with a 1 Mpc impact parameter,
r0 = (-sqrt(3^2 - 1^2), 1, 0) Mpc, moving at 1000 km/s along +x, so the orbit lies in the
z = 0 plane; followed for 1 Gyr with the tree gravity and SPH (adiabatic). Recorded each step:
the clump's core (a shrinking sphere on its own particles, stopped at half of them) and the
halo's centre (a shrinking sphere stopped at 1000 particles), and the hydro force on the clump.
Halo particles within clear_radius_kpc of the clump's start are removed (the paper is silent;
as the drag suite).

The seven runs (TIERS): dark-matter, gas and mixed clumps at both resolutions, and a
collisionless clump of the gas-only mass at low resolution. The checks of the paper's findings
across them are comparisons.halo.findings.
"""

from dataclasses import dataclass, fields

import numpy as np

from reference import hernquist
from spf.particles import Particles
from spf.physics import GroupForce, GroupMotion

from ..common import checks
from ..common.cost import Cost, courant_steps
from ..common.parameters import parameter
from ..halo import model, paths
from . import cluster_halo_relax as halo_relax
from . import infall_clump

NAME = "cluster_infall"
DESCRIPTION = ("set 4 (Fig. 1): a dark-matter, gas or mixed clump falls through the 1e15 Msun "
               "cluster halo for 1 Gyr")
GYR, KPC, UNITS = model.GYR, model.KPC, model.UNITS
METRICS_VERSION = 1


@dataclass(frozen=True)
class Params(infall_clump.ClumpParams, halo_relax.Params):
    start_distance_mpc: float = parameter(3.0, "the clump's start: distance from the halo's "
                                          "centre", units="Mpc", above=0.0)
    impact_parameter_mpc: float = parameter(1.0, "the clump's impact parameter", units="Mpc",
                                            minimum=0.0)
    velocity_kms: float = parameter(1000.0, "the clump's initial speed (along +x)",
                                    units="km/s", minimum=0.0)
    duration_gyr: float = parameter(1.0, "how long the clump is followed", units="Gyr",
                                    above=0.0)
    clear_radius_kpc: float = parameter(36.0, "halo particles within this of the clump's start "
                                        "are removed", units="kpc", minimum=0.0)

    @property
    def t_end(self):
        return self.duration_gyr * GYR


def halo_overrides(p):
    return {f.name: getattr(p, f.name) for f in fields(halo_relax.Params)
            if f.name != "output_times"}


def clump_overrides(p):
    return {f.name: getattr(p, f.name) for f in fields(infall_clump.Params)
            if f.name != "output_times"}


def parameter_problems(p):
    lines = halo_relax.parameter_problems(p)
    if p.impact_parameter_mpc > p.start_distance_mpc:
        lines.append(f"impact_parameter_mpc = {p.impact_parameter_mpc} exceeds "
                     f"start_distance_mpc = {p.start_distance_mpc}; valid: impact parameter "
                     "<= start distance")
    return lines


def start(p):
    """(position, velocity) of the clump's start."""
    x = -np.sqrt(p.start_distance_mpc ** 2 - p.impact_parameter_mpc ** 2)
    return np.array([x, p.impact_parameter_mpc, 0.0]), np.array([p.velocity_kms, 0.0, 0.0])


def pericentre_speed(p):
    """The clump's speed [km/s] at the model potential's deepest point it could reach: an
    upper bound of its speed along the path (energy conservation in the Hernquist potential)."""
    mass, a = model.hernquist_parameters(p)
    G = UNITS.gravitational_constant
    depth = (hernquist.potential(p.start_distance_mpc, mass, a, G)
             - hernquist.potential(0.0, mass, a, G))
    return float(np.sqrt(p.velocity_kms ** 2 + 2.0 * depth))


def cost(p):
    """Courant steps at the halo's centre, or, for a gas clump, at the clump (h = h_min, v_sig
    = c_halo + 3 V at its largest speed); measured 210 and 540 steps for the dark and gas clumps
    at low resolution, estimated 220 and 610."""
    c = model.central_sound_speed(p)
    steps = halo_relax.halo_steps(p, p.t_end)
    if infall_clump.has_gas(p):
        steps = max(steps, courant_steps(p.t_end, p.h_min_kpc * KPC,
                                         c + 3.0 * pericentre_speed(p)))
    n_clump = p.n_clump * (infall_clump.has_gas(p) + infall_clump.has_dark(p))
    return Cost(2 * p.n_halo + n_clump, steps)


box = model.box


def initial_conditions(p):
    halo, _ = halo_relax.relaxed_halo(**halo_overrides(p))
    clump, _ = infall_clump.relaxed_clump(**clump_overrides(p))
    position, velocity = start(p)
    d = halo.position - position
    keep = np.einsum("ij,ij->i", d, d) >= (p.clear_radius_kpc * KPC) ** 2
    halo = halo.take(np.flatnonzero(keep))
    names = {**halo.group_names, **clump.group_names}
    both = [halo, clump]
    particles = Particles(
        np.vstack([halo.position, clump.position + position]),
        np.vstack([halo.velocity, clump.velocity + velocity]),
        np.concatenate([s.mass for s in both]), np.concatenate([s.internal_energy for s in both]),
        smoothing_length=np.concatenate([s.smoothing_length for s in both]),
        ids=np.concatenate([halo.ids, clump.ids + halo.ids.max() + 1]),
        group=np.concatenate([s.group for s in both]),
        particle_type=np.concatenate([s.particle_type for s in both]), group_names=names)
    return particles, box(p), UNITS


def physics(p):
    return [model.hydro(p, adiabatic=True), model.gravity(p), infall_clump.core(),
            model.halo_core(), GroupMotion(model.CLUMP, name="clump_mass_centre"),
            GroupForce(model.CLUMP, "hydro", name="drag")]


def reference(p, t):
    return None


def clump_mass(particles):
    return float(particles.mass[particles.group == model.CLUMP].sum())


def orbital_energy(p, position, velocity):
    """Specific orbital energy [(km/s)^2] in the model's potential (Hernquist 1990 eq. 5)."""
    mass, a = model.hernquist_parameters(p)
    r = np.sqrt(np.einsum("ij,ij->i", position, position))
    return (0.5 * np.einsum("ij,ij->i", velocity, velocity)
            + hernquist.potential(r, mass, a, UNITS.gravitational_constant))


def angular_momentum(position, velocity):
    """Specific orbital angular momentum |r x v| [Mpc km/s] about the halo's centre."""
    return np.linalg.norm(np.cross(position, velocity), axis=1)


def first_time_within(time, r, radius):
    """The first time [code units] r(t) <= radius (linear between steps), or NaN if never."""
    inside = np.flatnonzero(r <= radius)
    if inside.size == 0:
        return float("nan")
    k = int(inside[0])
    if k == 0:
        return float(time[0])
    return float(np.interp(radius, [r[k], r[k - 1]], [time[k], time[k - 1]]))


def bound_fraction(particles, centre, radius):
    """Fraction of the clump's mass within ``radius`` of its core's centre."""
    members = particles.group == model.CLUMP
    d = particles.position[members] - centre
    inside = np.einsum("ij,ij->i", d, d) < radius * radius
    return float(particles.mass[members][inside].sum() / particles.mass[members].sum())


def metrics(result, p):
    records = result.records
    time, position, velocity = paths.relative_path(records)
    r = np.linalg.norm(position, axis=1)
    energy = orbital_energy(p, position, velocity)
    spin = angular_momentum(position, velocity)
    x0, v0 = start(p)
    spin0 = float(np.linalg.norm(np.cross(x0, v0)))  # b V0, the start's
    inner = model.contour_radius(p, max(model.PAPER_CONTOURS_GCC))
    mass = clump_mass(result.particles)
    work = paths.hydro_work(records, mass)
    core = 2.0 * p.softening_kpc * KPC
    rows = [
        checks.info("distance from the halo centre at end", r[-1], "Mpc",
                    "clump core - halo centre"),
        checks.info("closest approach to the halo centre", float(r.min()), "Mpc", ""),
        checks.info("time of closest approach", float(time[np.argmin(r)] / GYR), "Gyr", ""),
        checks.info("largest |z| (orbital plane z = 0)", float(np.abs(position[:, 2]).max()),
                    "Mpc", "the orbit starts in z = 0"),
        checks.info("orbital energy change / (V0^2/2)", (energy[-1] - energy[0])
                    / (0.5 * p.velocity_kms ** 2), "", "model potential; drag, dynamical "
                    "friction and the halo's departure from the model"),
        checks.info("angular momentum change / L0", (spin[-1] - spin[0]) / spin0, "",
                    "|r x v| about the halo's centre; L0 = b V0 at the start"),
        checks.info("time of first reaching the inner contour of Fig. 1",
                    first_time_within(time, r, inner) / GYR, "Gyr",
                    f"the model gas's {max(model.PAPER_CONTOURS_GCC):g} g/cm^3 contour, r = "
                    f"{inner:.3g} Mpc; NaN: not reached"),
        checks.info("hydro work / (V0^2/2) at end", work[-1] / (0.5 * p.velocity_kms ** 2), "",
                    "int F_hydro . v dt / M in the halo's frame; zero without clump gas"),
        checks.info("clump mass within 2 softening lengths of its core at end",
                    bound_fraction(result.particles, records["clump"]["centre"][-1], core),
                    "fraction", "how much of the clump stays with its core"),
        checks.info("time reached", result.time / GYR, "Gyr", f"of {p.duration_gyr:g} Gyr"),
        checks.info("wall time per step", result.wall_s / max(result.steps, 1), "s",
                    "this run, as measured (machine load not controlled)"),
        checks.info("steps per Gyr", result.steps / (result.time / GYR), "", "this run"),
        *paths.path_rows(records, mass, p.velocity_kms),
        *paths.orbit_rows(time, (energy - energy[0]) / (0.5 * p.velocity_kms ** 2),
                          (spin - spin[0]) / spin0),
    ]
    return rows


def figure(result, p, out_dir):
    """This run's path with the halo gas's isodensity contours; writes the path and the density
    map the tier figure draws (clump_path.json)."""
    from ..halo.figures import run_figure

    return run_figure(result, p, physics(p), out_dir)


LOW = {"n_halo": model.PAPER_LOW_PARTICLES, "n_clump": 30}
HIGH = {"n_halo": model.PAPER_HIGH_PARTICLES, "n_clump": 200}
SEVENTH = {"species": "dark", "clump_dark_mass_msun": 2.3e11}  # the gas-only clump's mass
PAPER_CASES = {
    "low dark": {**LOW, "species": "dark"},
    "low gas": {**LOW, "species": "gas"},
    "low mixed": {**LOW, "species": "mixed"},
    "low dark, gas-clump mass": {**LOW, **SEVENTH},
    "high dark": {**HIGH, "species": "dark"},
    "high gas": {**HIGH, "species": "gas"},
    "high mixed": {**HIGH, "species": "mixed"},
}
# Beyond the paper's 1 Gyr: in the model potential a collisionless clump on this orbit first
# reaches Fig. 1's inner contour (1e-28 g/cm^3, r = 1.25 Mpc) after 1.4 Gyr, and a clump
# stopped dead at 2.5 Mpc (spf's low-resolution gas clump) falls to it in 2.2 Gyr more (test
# particle orbits, computed at this revision); 3 Gyr covers both, at low resolution only (a
# 1 Gyr low-resolution run costs ~2 min, a high-resolution one 30-60 min)
LONG_GYR = 3.0
LONG_CASES = {f"{name}, {LONG_GYR:g} Gyr": {**PAPER_CASES[name], "duration_gyr": LONG_GYR}
              for name in ("low dark", "low gas", "low mixed")}
# The full tier runs the paper's seven to 1 Gyr (about 20 min per high-resolution run on one
# core after a 16 min relaxation of the 200,000-particle halo that the three share: measured at
# edefe59 by the 0.2 Gyr run this tier used to make instead), and LONG_CASES
TIERS = {
    "quick": {"smoke": {"n_halo": 1000, "n_clump": 10, "species": "mixed",
                        "duration_gyr": 0.02, "relax_time_gyr": 0.02, "clump_relax_gyr": 1.0}},
    "full": {**PAPER_CASES, **LONG_CASES},
}


def tier_checks(summaries):
    from ..halo import findings

    return findings.tier_rows(summaries)


def tier_figure(summaries, out_dir):
    from ..halo import figures

    return figures.figure1(summaries, out_dir)


def discussion(summaries, rows):
    from ..halo import findings

    return findings.discussion(summaries, rows)


def claims(summaries, rows):
    from ..halo import findings

    return findings.claims(summaries, rows)
