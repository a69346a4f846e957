"""The cluster halo of set 4 (Tittley et al. 2001 sec. 4): gas and dark matter in one isolated
Hernquist (1990) sphere, the dark matter from its distribution function, the gas in hydrostatic
equilibrium.

What the paper fixes: a 1e15 Msun "mixed-matter halo" of 15,000 (low resolution) or 100,000
(high) particles of each species, dark-matter particles 6.5 times the gas particles' mass, gas
particles of 7.7e9 Msun (low) and 1.2e9 Msun (high), isolated in a 30 Mpc volume, softening
72 kpc, and Figure 1's gas isodensity contours at 1e-29 and 1e-28 g/cm^3 lying about the clumps'
3 Mpc start. 15,000 x 7.5 x 7.7e9 Msun = 8.66e14 Msun: the paper's particle masses and counts
give its "1e15" rounded; 8.66e14 / (100,000 x 7.5) = 1.155e9 Msun is its "1.2e9" rounded, so the
halo has the same mass at both resolutions and spf keeps both printed particle masses (the total
mass, not the particle mass, is what the paper rounded). The gas fraction by mass is then
1/7.5 = 13.3 %, the same at both resolutions and in the mixed clump (2.3e11 / 1.73e12).

What the paper leaves open, chosen here:
- The profile: Hernquist, because its mass is finite (a sphere truncated at 15 Mpc, the 30 Mpc
  volume's half-width, loses 7 % of it, and only from where orbits take Gyr) and its isotropic
  distribution function (eq. 17) and velocity dispersion (eq. 10) are closed forms, so the dark
  matter starts in equilibrium without a numerical Eddington inversion and the gas temperature
  follows from hydrostatic equilibrium exactly (P/rho = sigma_r^2 when the gas traces the total
  density, reference.hernquist). An NFW profile's mass diverges, so it needs a truncation whose
  edge is not in equilibrium, and a numerical inversion.
- Its scale radius: that of the NFW halo of concentration 5 (typical of 1e15 Msun clusters,
  Navarro, Frenk & White 1997) with the same inner density and M_200 = the Hernquist mass,
  a = r_s sqrt(2 [ln(1 + c) - c/(1 + c)]) (Springel, Di Matteo & Hernquist 2005 eq. 2), r_200
  for H0 = 70 km/s/Mpc. This gives a = 0.558 Mpc, M = 9.32e14 Msun, r_200 = 2.01 Mpc.
  The contours hardly depend on it: the model's gas density is 1e-28 g/cm^3 at 1.26 Mpc and
  1e-29 at 2.55 Mpc for any a from 0.4 to 0.8 Mpc, inside the clumps' 3 Mpc start as in Fig. 1.
- The truncation: every particle is drawn inside 15 Mpc; removing the mass outside changes the
  potential inside by a constant only, so no force inside changes.
Softening: the paper's 72 kpc (Plummer-equivalent, with the compact spline kernel the drag suite
uses: Newtonian beyond 2.8 x 72 = 202 kpc), h_min = 36 kpc, at both resolutions.
Units: Mpc, 1e10 Msun, km/s.
"""

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from reference import hernquist
from spf.density import SMOOTHING_MODES
from spf.gravity.softening import SOFTENING_KERNELS
from spf.kernels import KERNELS
from spf.particles import PARTICLE_TYPE_COLLISIONLESS, PARTICLE_TYPE_GAS, Box, Particles
from spf.physics import Gravity, GroupCore, Hydro
from spf.symmetrisation import SYMMETRISATIONS
from spf.units import (ATOMIC_MASS_UNIT_G, BOLTZMANN_CGS, MPC_1E10MSUN_KMS, SOLAR_MASS_G,
                       YEAR_S)

from ..common.parameters import parameter

UNITS = MPC_1E10MSUN_KMS
GYR = 1e9 * YEAR_S / UNITS.time_s  # one Gyr in code time units
KPC = 1e-3
HALO_GAS, HALO_DARK, CLUMP = 0, 1, 2
GROUP_NAMES = {HALO_GAS: "halo gas", HALO_DARK: "halo dark matter", CLUMP: "clump"}

# Tittley et al. 2001 sec. 4, set 4
PAPER_GAS_PARTICLE_MASS_MSUN = 7.7e9  # low resolution
PAPER_HIGH_GAS_PARTICLE_MASS_MSUN = 1.2e9  # high resolution, as printed
PAPER_DARK_TO_GAS_MASS = 6.5
PAPER_LOW_PARTICLES, PAPER_HIGH_PARTICLES = 15000, 100000  # of each species
PAPER_HALO_MASS_MSUN = PAPER_LOW_PARTICLES * (1 + PAPER_DARK_TO_GAS_MASS) \
    * PAPER_GAS_PARTICLE_MASS_MSUN  # 8.66e14, the "1e15 Msun" halo
PAPER_CONTOURS_GCC = (1e-29, 1e-28)  # Fig. 1's gas isodensity contours
# The halo's centre: a shrinking sphere stopped at 1000 particles (Power et al. 2003 sec. 2.2)
HALO_CORE_PARTICLES = 1000
SCALE_RADIUS_ITERATIONS = 100  # a depends on M (truncation) and M on a: converges in ~10


@dataclass(frozen=True)
class EngineParams:
    """The gas, gravity and SPH settings every set-4 scene shares (halo and clumps alike)."""

    mu: float = parameter(0.59, "mean molecular weight", units="m_u", above=0.0)
    gamma: float = parameter(5.0 / 3.0, "adiabatic index", above=1.0)
    softening_kpc: float = parameter(72.0, "gravitational softening length (Plummer-equivalent)",
                                     units="kpc", above=0.0)
    softening_kernel: str = parameter("spline", "softening law", choices=SOFTENING_KERNELS)
    # 0.7: median force error 3e-4, 99th percentile 1e-3 against direct summation on a
    # 30,000-particle sample of this halo, at 60 % of the cost of 0.5 (measured)
    tree_opening_angle: float = parameter(0.7, "Barnes-Hut opening angle theta", above=0.0,
                                          maximum=1.0)
    h_min_kpc: float = parameter(36.0, "smallest smoothing length", units="kpc", minimum=0.0)
    n_sph: int = parameter(52, "neighbours within 2h (N_SPH), counting the particle itself",
                           units="particles", minimum=2)
    symmetrisation: str = parameter("arithmetic", "force symmetrisation of the SPH pair terms",
                                    choices=SYMMETRISATIONS)
    # the drag suite's kernel: the cold clump needs it (clump_relax)
    kernel: str = parameter("cubic_spline_tc92", "SPH kernel", choices=KERNELS)
    alpha: float = parameter(1.0, "Monaghan viscosity alpha", minimum=0.0)
    beta: float = parameter(2.0, "Monaghan viscosity beta", minimum=0.0)
    smoothing: str = parameter("hydra", "smoothing-length update", choices=SMOOTHING_MODES)


@dataclass(frozen=True)
class HaloParams(EngineParams):
    """The halo model (module docstring) and the engine settings."""

    n_halo: int = parameter(PAPER_LOW_PARTICLES, "halo particles of each species (gas and dark "
                            "matter): 15,000 or 100,000 in the paper", units="particles",
                            minimum=64)
    halo_mass_msun: float = parameter(PAPER_HALO_MASS_MSUN, "halo mass (gas and dark matter) "
                                      "inside the truncation radius; the paper's 15,000 x 7.5 x "
                                      "7.7e9 Msun", units="Msun", above=0.0)
    dark_to_gas_mass: float = parameter(PAPER_DARK_TO_GAS_MASS, "dark-matter particle mass / "
                                        "gas particle mass (equal numbers)", above=0.0)
    concentration: float = parameter(5.0, "NFW concentration of the matched halo that sets "
                                     "the Hernquist scale radius", above=0.0)
    hubble_kms_mpc: float = parameter(70.0, "Hubble constant of r_200", units="km/s/Mpc",
                                      above=0.0)
    truncation_mpc: float = parameter(15.0, "no halo particle starts beyond this radius (half "
                                      "the paper's 30 Mpc volume)", units="Mpc", above=0.0)
    halo_seed: int = parameter(0, "random seed of the halo's particles", minimum=0)


def critical_density(p):
    """rho_crit = 3 H0^2 / (8 pi G) in 1e10 Msun / Mpc^3."""
    return 3.0 * p.hubble_kms_mpc ** 2 / (8.0 * np.pi * UNITS.gravitational_constant)


def hernquist_parameters(p):
    """(M, a): the Hernquist mass [1e10 Msun] and scale radius [Mpc] whose mass inside the
    truncation radius is halo_mass_msun and whose a matches the NFW halo of the concentration
    with M_200 = M (Springel, Di Matteo & Hernquist 2005 eq. 2)."""
    inside = p.halo_mass_msun * SOLAR_MASS_G / UNITS.mass_g
    c = p.concentration
    shape = np.sqrt(2.0 * (np.log1p(c) - c / (1.0 + c)))
    rho_200 = 200.0 * critical_density(p)
    a = 0.0
    for _ in range(SCALE_RADIUS_ITERATIONS):
        mass = inside * ((p.truncation_mpc + a) / p.truncation_mpc) ** 2
        r_200 = (3.0 * mass / (4.0 * np.pi * rho_200)) ** (1.0 / 3.0)
        new = r_200 / c * shape
        if abs(new - a) <= 1e-14 * new:
            return mass, new
        a = new
    raise RuntimeError(f"the Hernquist scale radius did not converge (c = {c})")


def r_200(p):
    mass, _ = hernquist_parameters(p)
    return (3.0 * mass / (4.0 * np.pi * 200.0 * critical_density(p))) ** (1.0 / 3.0)


def gas_fraction(p):
    return 1.0 / (1.0 + p.dark_to_gas_mass)


def particle_masses(p):
    """(gas, dark matter) particle masses in 1e10 Msun."""
    inside = p.halo_mass_msun * SOLAR_MASS_G / UNITS.mass_g
    gas = inside / (p.n_halo * (1.0 + p.dark_to_gas_mass))
    return gas, gas * p.dark_to_gas_mass


def model_gas_density(p, r):
    """The model's gas density [code units] at radius r [Mpc]: the gas fraction of eq. 2."""
    mass, a = hernquist_parameters(p)
    return gas_fraction(p) * hernquist.density(r, mass, a)


def contour_radius(p, level_gcc):
    """The radius [Mpc] at which the model's gas density equals level_gcc [g/cm^3]."""
    level = level_gcc / UNITS.density_g_cm3
    return brentq(lambda r: np.log(model_gas_density(p, r) / level), 1e-4, 1e3, xtol=1e-12)


def temperature_k(p, internal_energy):
    """T = (gamma - 1) mu m_u u / k for u in code units."""
    return ((p.gamma - 1.0) * p.mu * ATOMIC_MASS_UNIT_G * internal_energy
            * UNITS.specific_energy_erg_g / BOLTZMANN_CGS)


def halo_particles(p):
    """The unrelaxed halo: n_halo gas then n_halo dark-matter particles, radii drawn from the
    truncated sphere for each species independently, isotropic directions; the dark matter's
    speeds from f(E) (eq. 17), the gas at rest with u = sigma_r^2 / (gamma - 1) (hydrostatic
    equilibrium); centred on the centre of mass and at rest as a whole."""
    mass, a = hernquist_parameters(p)
    G = UNITS.gravitational_constant
    rng = np.random.default_rng(p.halo_seed)
    n = p.n_halo
    radius = hernquist.sample_radii(2 * n, a, p.truncation_mpc, rng)
    position = hernquist.isotropic_directions(2 * n, rng) * radius[:, None]
    velocity = np.zeros((2 * n, 3))
    dark = slice(n, 2 * n)
    speed = hernquist.sample_speeds(radius[dark], mass, a, G, rng)
    velocity[dark] = hernquist.isotropic_directions(n, rng) * speed[:, None]
    internal_energy = np.zeros(2 * n)
    internal_energy[:n] = hernquist.radial_dispersion_squared(radius[:n], mass, a, G) \
        / (p.gamma - 1.0)
    m_gas, m_dark = particle_masses(p)
    masses = np.r_[np.full(n, m_gas), np.full(n, m_dark)]
    position -= np.average(position, axis=0, weights=masses)
    velocity -= np.average(velocity, axis=0, weights=masses)
    kind = np.r_[np.full(n, PARTICLE_TYPE_GAS, np.int32),
                 np.full(n, PARTICLE_TYPE_COLLISIONLESS, np.int32)]
    group = np.r_[np.full(n, HALO_GAS, np.int32), np.full(n, HALO_DARK, np.int32)]
    return Particles(position, velocity, masses, internal_energy, particle_type=kind,
                     group=group, group_names={k: GROUP_NAMES[k] for k in (HALO_GAS, HALO_DARK)})


def box(p=None):
    return Box(None, periodic=False)


def hydro(p, adiabatic=True):
    return Hydro(symmetrisation=p.symmetrisation, kernel=p.kernel, n_sph=p.n_sph,
                 smoothing=p.smoothing, alpha=p.alpha, beta=p.beta, gamma=p.gamma,
                 h_min=p.h_min_kpc * KPC, adiabatic=adiabatic)


def gravity(p):
    return Gravity(softening=p.softening_kpc * KPC, method="tree",
                   softening_kernel=p.softening_kernel, G=UNITS.gravitational_constant,
                   options={"theta": p.tree_opening_angle})


def halo_core(name="halo", every=1):
    """The halo's centre each step: a shrinking sphere over both halo species."""
    return GroupCore((HALO_GAS, HALO_DARK), minimum_count=HALO_CORE_PARTICLES,
                     minimum_fraction=0.0, every=every, name=name)


def central_sound_speed(p):
    """The largest sound speed of the model's gas [km/s]: c^2 = gamma sigma_r^2, at the peak of
    sigma_r (r ~ 0.3 a)."""
    mass, a = hernquist_parameters(p)
    r = np.linspace(0.01, 2.0, 400) * a
    return float(np.sqrt(p.gamma * hernquist.radial_dispersion_squared(
        r, mass, a, UNITS.gravitational_constant).max()))
