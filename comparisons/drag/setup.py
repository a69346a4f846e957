"""Initial conditions and physics shared by the clump-drag scenes (Tittley et al. 2001 sec. 4).

Hot medium: a cached glass of n_hot particles scaled into the periodic (2 Mpc)^3 box at
rho_hot = 2e-28 g/cm^3 and T = 1e7 or 1e8 K (mu = 0.59, gamma = 5/3). Clump: the cached relaxed
100-particle 2e11 Msun 1e4 K clump of ``clump_relax``, centred one tenth of the box from the left
face (x = 0.1 L, y = z = L/2). Sets 2 and 3 multiply the particle numbers (``number_density_factor``:
hot and clump numbers x f at fixed mass densities; ``mass_density_factor``: hot number and density
x f at fixed particle mass, clump unchanged).

Overlap (the paper is silent): hot particles within ``clear_radius_kpc`` (default h_min = 36 kpc)
of the clump centre are removed, so that no hot particle starts inside the compact clump
(r_half ~ 5 kpc); the hole is smaller than one hot smoothing length (~100 kpc) and refills during
the start-up transient, which the drag average skips.
Units: Mpc, 1e10 Msun, km/s.
"""

from dataclasses import dataclass

import numpy as np

from spf.particles import Box, Particles
from spf.physics import ConstantVelocity, GroupForce, GroupMotion, Gravity, Hydro, Samples
from spf.units import (ATOMIC_MASS_UNIT_G, BOLTZMANN_CGS, internal_energy_from_temperature)

from ..scenes.clump_relax import GYR, KPC, UNITS, relaxed_clump
from ..scenes.clump_relax import repulsion as clump_repulsion
from ..scenes.glass import cached_glass

MEDIUM, CLUMP = 0, 1


@dataclass(frozen=True)
class DragParams:
    temperature_k: float = 1e7
    velocity_kms: float = 484.0  # Mach 1 in 1e7 K gas
    hot_density_gcc: float = 2e-28
    n_hot: int = 13000
    number_density_factor: int = 1  # set 2
    mass_density_factor: int = 1  # set 3
    box_mpc: float = 2.0
    n_clump: int = 100
    clump_mass_msun: float = 2e11
    clump_temperature_k: float = 1e4
    mu: float = 0.59
    gamma: float = 5.0 / 3.0
    softening_kpc: float = 72.0
    softening_kernel: str = "spline"
    gravity_method: str = "p3m"
    h_min_kpc: float = 36.0
    n_sph: int = 52
    symmetrisation: str = "arithmetic"
    kernel: str = "cubic_spline_tc92"  # as the clump (see clump_relax)
    alpha: float = 1.0
    beta: float = 2.0
    smoothing: str = "hydra"
    glass_seed: int = 0
    clump_seed: int = 0
    start_fraction: float = 0.1  # clump centre at x = start_fraction * L
    clear_radius_kpc: float = 36.0
    clump_repulsion_kpc: float = 0.0  # set 6: > 0 spreads the clump (clump_relax.repulsion)
    travel_mpc: float = 1.2  # run until the clump has moved this far (at the initial speed)
    output_times: tuple = ()
    # Remoras (sec. 5.2.1; the paper gives no criterion): hot particles within remora_radius_hij
    # h_ij of the clump centre moving within remora_speed_fraction of the clump's speed relative
    # to it, at each of remora_samples samples spread over the last remora_dwell_fraction of
    # the run.
    remora_radius_hij: float = 3.0  # the paper's shell sits just beyond 2 h_ij (sec. 5.2.1)
    remora_speed_fraction: float = 0.25  # co-moving: within a quarter of the clump's speed
    remora_dwell_fraction: float = 0.2  # captured throughout the last 20 % of the run
    remora_samples: int = 5

    @property
    def t_end(self):
        return self.travel_mpc / self.velocity_kms


def sound_speed_kms(temperature_k, mu=0.59, gamma=5.0 / 3.0):
    """Tittley et al. 2001 eq. 3: V_s = (gamma k T / (mu m_u))^(1/2), in km/s."""
    return np.sqrt(gamma * BOLTZMANN_CGS * temperature_k / (mu * ATOMIC_MASS_UNIT_G)) / 1e5


def mach(p):
    return p.velocity_kms / sound_speed_kms(p.temperature_k, p.mu, p.gamma)


def hot_particle_count(p):
    return p.n_hot * p.number_density_factor * p.mass_density_factor


def clump_overrides(p):
    n_clump = p.n_clump * p.number_density_factor
    # An isolated clump of fewer than N_SPH particles cannot have N_SPH neighbours; it relaxes
    # with N_SPH = n - 1 (its h sits at h_min either way: the relaxed clump is ~5 kpc across).
    n_sph = min(p.n_sph, n_clump - 1)
    return {"n_particles": n_clump, "mass_msun": p.clump_mass_msun,
            "temperature_k": p.clump_temperature_k, "mu": p.mu,
            "softening_kpc": p.softening_kpc, "softening_kernel": p.softening_kernel,
            "h_min_kpc": p.h_min_kpc, "n_sph": n_sph, "kernel": p.kernel, "seed": p.clump_seed,
            "repulsion_kpc": p.clump_repulsion_kpc}
    # The symmetrisation is not passed: inside the clump every h = h_min, so all four agree.


def initial_conditions(p):
    """Hot glass plus relaxed clump; the clump moves at +V along x, the medium is at rest."""
    n_hot = hot_particle_count(p)
    glass, _ = cached_glass(n_particles=n_hot, seed=p.glass_seed)
    length = p.box_mpc
    position = glass.position * length
    density = p.hot_density_gcc * p.mass_density_factor / UNITS.density_g_cm3
    hot_mass = density * length ** 3 / n_hot
    u_hot = internal_energy_from_temperature(p.temperature_k, p.mu, p.gamma) / UNITS.velocity_cm_s ** 2
    clump, _ = relaxed_clump(**clump_overrides(p))
    centre = np.array([p.start_fraction * length, 0.5 * length, 0.5 * length])
    d = position - centre
    keep = np.einsum("ij,ij->i", d, d) >= (p.clear_radius_kpc * KPC) ** 2
    position = position[keep]
    n_kept = int(keep.sum())
    n_clump = clump.n
    velocity = np.zeros((n_kept + n_clump, 3))
    velocity[n_kept:, 0] = p.velocity_kms
    particles = Particles(
        np.vstack([position, clump.position + centre]) % length, velocity,
        np.concatenate([np.full(n_kept, hot_mass), clump.mass]),
        np.concatenate([np.full(n_kept, u_hot), clump.internal_energy]),
        smoothing_length=np.concatenate([glass.smoothing_length[keep] * length,
                                         clump.smoothing_length]),
        group=np.concatenate([np.full(n_kept, MEDIUM, np.int32), np.full(n_clump, CLUMP, np.int32)]),
        group_names={MEDIUM: "medium", CLUMP: "clump"})
    return particles, Box((length,) * 3), UNITS


def hydro(p, split_viscosity=False):
    return Hydro(symmetrisation=p.symmetrisation, kernel=p.kernel, n_sph=p.n_sph,
                 smoothing=p.smoothing, h_min=p.h_min_kpc * KPC, alpha=p.alpha, beta=p.beta,
                 gamma=p.gamma, split_viscosity=split_viscosity)


def grazer_ids(p, count):
    """Ids of the ``count`` hot particles closest to the clump's path (smallest impact
    parameter) among those it will reach, from 0.05 Mpc ahead to 80 % of its travel:
    candidates for remoras and for the paper's grazed-particle figures (7-9)."""
    particles, _, _ = initial_conditions(p)
    hot = particles.group == MEDIUM
    centre = np.array([p.start_fraction * p.box_mpc, 0.5 * p.box_mpc, 0.5 * p.box_mpc])
    d = particles.position - centre
    impact = np.hypot(d[:, 1], d[:, 2])
    ahead = (d[:, 0] > 0.05) & (d[:, 0] < 0.8 * p.travel_mpc)
    pick = np.flatnonzero(hot & ahead)
    pick = pick[np.argsort(impact[pick])][:count]
    return tuple(int(i) for i in particles.ids[pick])


def gravity(p):
    return Gravity(softening=p.softening_kpc * KPC, method=p.gravity_method,
                   softening_kernel=p.softening_kernel, G=UNITS.gravitational_constant)


def repulsion(p):
    """Set 6's short-range repulsion within the clump (empty unless clump_repulsion_kpc > 0)."""
    return clump_repulsion(p.clump_repulsion_kpc, group=CLUMP)


def measurements():
    return [GroupForce(CLUMP, "hydro", name="drag"), GroupMotion(CLUMP, name="clump")]


def case_is_judged(overrides):
    """Cases on other glass/clump seeds are extra realisations: they feed the tier checks'
    scatter and means, and their own rows are not judged (spf verify's hook)."""
    return (int(overrides.get("glass_seed", 0)) == 0
            and int(overrides.get("clump_seed", 0)) == 0)


def sample_times(p):
    """Times of the remora samples: evenly over the last remora_dwell_fraction of the run."""
    start = (1.0 - p.remora_dwell_fraction) * p.t_end
    return tuple(np.linspace(start, p.t_end, p.remora_samples))


def samples(p):
    return Samples(sample_times(p), name="samples")


def constraint(p):
    return ConstantVelocity(CLUMP, (p.velocity_kms, 0.0, 0.0))


def force_to_dyne(force_code):
    return force_code * UNITS.force_dyne


__all__ = ["DragParams", "initial_conditions", "hydro", "gravity", "measurements",
           "constraint", "mach", "sound_speed_kms", "GYR", "KPC", "UNITS", "MEDIUM", "CLUMP"]
