"""Scene ``infall_clump``: set 4's group-sized clump, relaxed in isolation (cached for
cluster_infall).

Tittley et al. 2001 sec. 4, set 4: the clump is dark matter only (1.5e12 Msun), gas only
(2.3e11 Msun at 1e4 K), or both; 30 particles of each species at low resolution, 200 at high;
a seventh run has a collisionless clump of the gas-only mass. The clump is made as the paper
made its cold clumps (sec. 4: particles placed at random within a sphere of radius the
softening length, at rest, then relaxed in isolation under gravity and pressure) and as spf's
clump_relax does: the gas held at its temperature (u fixed) while the viscosity dissipates the
collapse, the dark matter free. The particle masses are then the halo's own at each resolution
(1.5e12/30 = 5.0e10 = 6.5 x 7.7e9 Msun, 2.3e11/30 = 7.7e9 Msun; 7.5e9 and 1.15e9 at 200).
"""

import sys
from dataclasses import dataclass

import numpy as np

from spf.particles import PARTICLE_TYPE_COLLISIONLESS, PARTICLE_TYPE_GAS, Particles
from spf.physics import Gravity, GroupCore, Hydro
from spf.units import SOLAR_MASS_G, internal_energy_from_temperature

from ..common import checks
from ..common.cost import Cost
from ..common.parameters import parameter
from ..halo import model

NAME = "infall_clump"
DESCRIPTION = ("set 4's group-sized clump (dark matter, gas or both) relaxed in isolation "
               "(cached)")
CACHE_VERSION = 1
GYR, KPC, UNITS = model.GYR, model.KPC, model.UNITS
SPECIES = ("dark", "gas", "mixed")
CORE_FRACTION = 0.5  # the clump's centre: the shrinking sphere stopped at half its members


@dataclass(frozen=True)
class ClumpParams:
    species: str = parameter("mixed", "what the clump is made of: dark matter, gas, or both",
                             choices=SPECIES)
    n_clump: int = parameter(30, "clump particles of each species it holds (paper: 30, 200)",
                             units="particles", minimum=2)
    clump_dark_mass_msun: float = parameter(1.5e12, "the clump's dark-matter mass (set 4)",
                                            units="Msun", above=0.0)
    clump_gas_mass_msun: float = parameter(2.3e11, "the clump's gas mass (set 4)",
                                           units="Msun", above=0.0)
    clump_temperature_k: float = parameter(1e4, "the clump gas's temperature", units="K",
                                           above=0.0)
    # the paper's clumps start inside a sphere of the softening length's radius
    clump_radius_kpc: float = parameter(72.0, "radius of the sphere the clump's particles "
                                        "start in", units="kpc", above=0.0)
    clump_seed: int = parameter(0, "random seed of the clump's initial positions", minimum=0)
    # clump_relax: the collapse settles in ~10 Gyr
    clump_relax_gyr: float = parameter(20.0, "relaxation time of the clump", units="Gyr",
                                       above=0.0)
    clump_dt_max_gyr: float = parameter(0.02, "largest time step of the relaxation",
                                        units="Gyr", above=0.0)


@dataclass(frozen=True)
class Params(ClumpParams, model.EngineParams):
    output_times: tuple = parameter((), "extra snapshot times", units="code time", minimum=0.0)

    @property
    def t_end(self):
        return self.clump_relax_gyr * GYR


def has_gas(p):
    return p.species in ("gas", "mixed")


def has_dark(p):
    return p.species in ("dark", "mixed")


def clump_n_sph(p):
    """An isolated clump of fewer than N_SPH gas particles relaxes with N_SPH = n - 1, as the
    drag suite's clump does (its h sits at h_min either way)."""
    return min(p.n_sph, p.n_clump - 1)


def parameter_problems(p):
    return []


def cost(p):
    """Particles: n_clump per species. Steps: t_end / dt_max (measured 1000 at the default,
    estimated 1000)."""
    return Cost(p.n_clump * (has_gas(p) + has_dark(p)), p.t_end / (p.clump_dt_max_gyr * GYR))


box = model.box


def initial_conditions(p):
    """Each species uniform at random in the sphere, at rest; gas at the clump temperature."""
    rng = np.random.default_rng(p.clump_seed)
    parts = []
    for present, kind, mass_msun in ((has_gas(p), PARTICLE_TYPE_GAS, p.clump_gas_mass_msun),
                                     (has_dark(p), PARTICLE_TYPE_COLLISIONLESS,
                                      p.clump_dark_mass_msun)):
        if not present:
            continue
        direction = rng.standard_normal((p.n_clump, 3))
        direction /= np.linalg.norm(direction, axis=1)[:, None]
        radius = p.clump_radius_kpc * KPC * rng.random(p.n_clump) ** (1.0 / 3.0)
        parts.append((direction * radius[:, None], kind,
                      mass_msun * SOLAR_MASS_G / UNITS.mass_g / p.n_clump))
    n = p.n_clump * len(parts)
    u = internal_energy_from_temperature(p.clump_temperature_k, p.mu, p.gamma) \
        / UNITS.specific_energy_erg_g
    kind = np.concatenate([np.full(p.n_clump, k, np.int32) for _, k, _ in parts])
    particles = Particles(np.vstack([x for x, _, _ in parts]), np.zeros((n, 3)),
                          np.concatenate([np.full(p.n_clump, m) for _, _, m in parts]),
                          np.where(kind == PARTICLE_TYPE_GAS, u, 0.0), particle_type=kind,
                          group=np.full(n, model.CLUMP, np.int32),
                          group_names={model.CLUMP: model.GROUP_NAMES[model.CLUMP]})
    return particles, box(p), UNITS


def core(every=1):
    return GroupCore((model.CLUMP,), minimum_fraction=CORE_FRACTION, every=every, name="clump")


def physics(p):
    """Direct gravity (a few hundred particles); SPH on the gas, held at its temperature."""
    gravity = Gravity(softening=p.softening_kpc * KPC, method="direct",
                      softening_kernel=p.softening_kernel, G=UNITS.gravitational_constant)
    hydro = ([Hydro(symmetrisation=p.symmetrisation, kernel=p.kernel, n_sph=clump_n_sph(p),
                    smoothing=p.smoothing, alpha=p.alpha, beta=p.beta, gamma=p.gamma,
                    h_min=p.h_min_kpc * KPC, adiabatic=False)] if has_gas(p) else [])
    return [*hydro, gravity, core()]


def run_options(p):
    return {"dt_max": p.clump_dt_max_gyr * GYR}


TIERS = {"quick": {}, "full": {}}  # a utility scene: cluster_infall uses its end state


def reference(p, t):
    return None


def core_radii(particles):
    """Half-mass radius [Mpc] of each species about the clump's shrinking-sphere centre."""
    from spf.centres import shrinking_sphere

    centre, _, _ = shrinking_sphere(particles.position, particles.mass,
                                    int(np.ceil(CORE_FRACTION * particles.n)))
    radii = {}
    for name, kind in (("gas", PARTICLE_TYPE_GAS), ("dark matter", PARTICLE_TYPE_COLLISIONLESS)):
        mine = particles.particle_type == kind
        if mine.any():
            d = particles.position[mine] - centre
            radii[name] = float(np.median(np.sqrt(np.einsum("ij,ij->i", d, d))))
    return radii


def metrics(result, p):
    return [checks.info(f"{name} half-mass radius at end", radius / KPC, "kpc",
                        "about the shrinking-sphere centre (equal-mass particles: the median)")
            for name, radius in core_radii(result.particles).items()]


def relaxed_clump(progress=None, **overrides):
    """The relaxed clump, its core (shrinking sphere) at the origin and its mean velocity
    removed: (particles, hit)."""
    from ..common.cache import cached_end_state
    from spf.centres import shrinking_sphere

    particles, _, hit = cached_end_state(sys.modules[__name__], overrides, progress)
    centre, _, _ = shrinking_sphere(particles.position, particles.mass,
                                    int(np.ceil(CORE_FRACTION * particles.n)))
    particles.position -= centre
    particles.velocity -= np.average(particles.velocity, axis=0, weights=particles.mass)
    return particles, hit
