"""Radial density profiles of the halo's species about its centre, in shells fixed by the model.

The shells lie between two softening lengths (inside which the softened potential is not the
model's, and the issue asks nothing) and PROFILE_OUTER_MPC, and hold equal shares of the model's
mass, so each holds about the same number of particles of each species (3,100 of 15,000 at low
resolution: a count changes by chance by at most sqrt(2/3,100) = 2.5 % between two times, a
quarter of the 10 % the profile is held to).
"""

import numpy as np

from reference import hernquist
from spf.centres import shrinking_sphere

from . import model

PROFILE_OUTER_MPC = 5.0  # beyond the clumps' 3 Mpc start and the 1e-29 g/cm^3 contour (2.5 Mpc)
PROFILE_SHELLS = 4
INNER_SOFTENINGS = 2.0  # issue 14: the profile is held outside two softening lengths
SPECIES = {"gas": model.HALO_GAS, "dark matter": model.HALO_DARK}


def shell_edges(p):
    """PROFILE_SHELLS + 1 radii [Mpc] from 2 softening lengths to PROFILE_OUTER_MPC holding equal
    shares of the model's mass: M(<r) = M r^2/(r + a)^2 inverted, r = a s/(1 - s), s = sqrt(m)."""
    mass, a = model.hernquist_parameters(p)
    inner = INNER_SOFTENINGS * p.softening_kpc * model.KPC
    low, high = (hernquist.enclosed_mass(r, mass, a) / mass for r in (inner, PROFILE_OUTER_MPC))
    root = np.sqrt(np.linspace(low, high, PROFILE_SHELLS + 1))
    edges = a * root / (1.0 - root)
    edges[0], edges[-1] = inner, PROFILE_OUTER_MPC
    return edges


def halo_centre(particles):
    """The halo's centre: the shrinking sphere over both halo species (model.halo_core)."""
    halo = np.isin(particles.group, (model.HALO_GAS, model.HALO_DARK))
    centre, _, _ = shrinking_sphere(particles.position[halo], particles.mass[halo],
                                    model.HALO_CORE_PARTICLES)
    return centre


def shell_densities(particles, group, edges, centre):
    """(density [code units], particle count) of one group in each shell about the centre."""
    members = particles.group == group
    d = particles.position[members] - centre
    r = np.sqrt(np.einsum("ij,ij->i", d, d))
    mass, _ = np.histogram(r, edges, weights=particles.mass[members])
    count, _ = np.histogram(r, edges)
    volume = 4.0 / 3.0 * np.pi * np.diff(edges ** 3)
    return mass / volume, count


def model_shell_densities(p, group, edges):
    """The model's mean density of a species in each shell (its mass in the shell / volume)."""
    mass, a = model.hernquist_parameters(p)
    fraction = model.gas_fraction(p) if group == model.HALO_GAS else 1.0 - model.gas_fraction(p)
    shell_mass = fraction * np.diff(hernquist.enclosed_mass(edges, mass, a))
    return shell_mass / (4.0 / 3.0 * np.pi * np.diff(edges ** 3))


def gas_density_radius(particles, level, centre, edges_count=40):
    """The radius [Mpc] where the SPH density of the halo gas, as a running median over radius,
    falls through ``level`` (code units): log-interpolated between bins of equal particle count."""
    gas = particles.group == model.HALO_GAS
    d = particles.position[gas] - centre
    r = np.sqrt(np.einsum("ij,ij->i", d, d))
    order = np.argsort(r)
    chunks = np.array_split(order, edges_count)
    radius = np.array([np.median(r[c]) for c in chunks])
    density = np.array([np.median(particles.density[gas][c]) for c in chunks])
    below = np.flatnonzero(density < level)
    if below.size == 0 or below[0] == 0:
        return float("nan")
    k = below[0]
    x0, x1 = np.log(radius[k - 1]), np.log(radius[k])
    y0, y1 = np.log(density[k - 1]), np.log(density[k])
    return float(np.exp(x0 + (np.log(level) - y0) * (x1 - x0) / (y1 - y0)))
