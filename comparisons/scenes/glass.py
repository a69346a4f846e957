"""Scene ``glass``: random particles in a periodic box relaxed into a glass.

As the paper made its hot medium (Tittley et al. 2001 sec. 4): particles placed at random, then
relaxed to a stable state. Here the gas is held isothermal (u fixed, so the damped kinetic energy
does not heat it) and velocities are damped; pressure forces drive the density towards uniform.
Glasses are cached on disk keyed by their parameters (``cached_glass``), so no scene recomputes
one it already has; ``tile`` repeats a periodic glass to fill larger or elongated boxes.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from spf.density import SMOOTHING_MODES
from spf.kernels import KERNELS
from spf.particles import Box, Particles
from spf.physics import Damping, Hydro
from spf.symmetrisation import SYMMETRISATIONS
from spf.units import DIMENSIONLESS

from ..common import checks
from ..common.cost import Cost, courant_steps, periodic_fit_problem, smoothing_length
from ..common.parameters import parameter

NAME = "glass"
DESCRIPTION = "random particles in a periodic unit box relaxed with damping into a glass"

CACHE_VERSION = 1  # bump when the relaxation changes, so stale cached glasses are not reused
DENSITY_SCATTER_TOLERANCE = 0.01  # issue 2: a 16^3 glass must have rms density scatter < 1 %
MEAN_DENSITY_TOLERANCE = 0.02  # SPH density of a glass is biased by a few 0.1 %; 2 % is gross error
MINIMUM_PARTICLES = 64  # fewer cannot relax into anything that deserves the name


@dataclass(frozen=True)
class Params:
    n_per_side: int = parameter(16, "particles per side of the unit box (n_per_side^3 in all), "
                                "unless n_particles > 0", units="particles", minimum=1)
    n_particles: int = parameter(0, "particle count (e.g. the paper's 13,000); 0: n_per_side^3",
                                 units="particles", minimum=0)
    seed: int = parameter(0, "random seed of the initial positions", minimum=0)
    sound_speed: float = parameter(1.0, "isothermal sound speed (box length 1, mean density 1)",
                                   units="code velocity", above=0.0)
    n_sph: int = parameter(52, "neighbours within 2h (N_SPH), counting the particle itself",
                           units="particles", minimum=2)
    symmetrisation: str = parameter("arithmetic", "force symmetrisation of the SPH pair terms",
                                    choices=SYMMETRISATIONS)
    kernel: str = parameter("cubic_spline", "SPH kernel", choices=KERNELS)
    # measured: same 0.59 % scatter as "exact" at half the cost
    smoothing: str = parameter("hydra", "smoothing-length update", choices=SMOOTHING_MODES)
    # ~1.5 particle spacings / c at 16^3
    damping_time: float = parameter(0.1, "velocity damping time", units="code time", above=0.0)
    t_end: float = parameter(3.0, "relaxation time (box sound-crossing times at sound_speed 1)",
                             units="code time", above=0.0)
    output_times: tuple = parameter((), "extra snapshot times", units="code time", minimum=0.0)


def particle_count(p):
    return p.n_particles if p.n_particles > 0 else p.n_per_side ** 3


def glass_problems(n_particles, n_sph, random=True):
    """Why a unit-box glass of this many particles cannot be made (empty list if it can)."""
    if n_particles < MINIMUM_PARTICLES:
        return [f"a glass needs at least {MINIMUM_PARTICLES} particles, got {n_particles}"]
    fit = periodic_fit_problem((1.0, 1.0, 1.0), n_particles, n_sph, random=random)
    return [f"a glass of {n_particles} particles: {fit}"] if fit else []


def parameter_problems(p):
    return glass_problems(particle_count(p), p.n_sph)


def cost(p):
    """Courant steps at v_sig = 2c with h from n_sph at the mean density (measured at the
    default: 320 steps, estimated 276)."""
    n = particle_count(p)
    return Cost(n, courant_steps(p.t_end, smoothing_length(n, p.n_sph), 2.0 * p.sound_speed))


def box(p):
    return Box((1.0, 1.0, 1.0))


def ic_defaults(p):
    """Defaults for fields an initial-condition file may omit: at rest, at the scene's
    temperature."""
    return {"velocity": 0.0, "internal_energy": _internal_energy(p)}


def _internal_energy(p):
    # isothermal c^2 = (gamma - 1) gamma u at gamma = 5/3 (Hydro's default): see physics()
    return p.sound_speed ** 2 / ((5.0 / 3.0) * (2.0 / 3.0))


def initial_conditions(p):
    n = particle_count(p)
    rng = np.random.default_rng(p.seed)
    position = rng.random((n, 3))
    particles = Particles(position, np.zeros((n, 3)), np.full(n, 1.0 / n),
                          np.full(n, _internal_energy(p)), group_names={0: "medium"})
    return particles, box(p), DIMENSIONLESS


def physics(p):
    return [Hydro(symmetrisation=p.symmetrisation, kernel=p.kernel, n_sph=p.n_sph,
                  smoothing=p.smoothing, adiabatic=False),
            Damping(timescale=p.damping_time)]


def reference(p, t):
    """A glass has uniform density 1 (total mass 1 in a unit box) and no velocity."""
    return {"density": 1.0}


def density_scatter(particles):
    rho = particles.density
    return float(np.std(rho) / np.mean(rho))


def metrics(result, p):
    rho = result.particles.density
    v = np.sqrt(np.einsum("ij,ij->i", result.particles.velocity, result.particles.velocity))
    return [
        checks.upper_bound("density rms scatter", density_scatter(result.particles),
                           DENSITY_SCATTER_TOLERANCE, "fraction", "a usable glass: scatter < 1 %"),
        checks.relative("mean density", float(np.mean(rho)), 1.0, MEAN_DENSITY_TOLERANCE,
                        "code", "mass 1 in a unit box"),
        checks.upper_bound("rms velocity / c", float(np.sqrt(np.mean(v ** 2))) / p.sound_speed,
                           0.01, "fraction", "a relaxed glass is at rest (1 % of c allowed)"),
    ]


def figure(result, p, out_dir):
    from ..common.plotting import stamp_figure

    import matplotlib.pyplot as plt

    fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(10, 4.2))
    pos = result.particles.position
    slab = np.abs(pos[:, 2] - 0.5) < particle_count(p) ** (-1.0 / 3.0)
    ax0.scatter(pos[slab, 0], pos[slab, 1], s=4)
    ax0.set(xlabel="x", ylabel="y", title="slice |z - 0.5| < one spacing", aspect="equal")
    ax1.hist(result.particles.density, bins=40)
    ax1.set(xlabel="SPH density / mean", ylabel="particles",
            title=f"rms scatter {density_scatter(result.particles):.3%}")
    stamp_figure(fig, result, physics(p))
    path = Path(out_dir) / "glass.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def cached_glass(progress=None, **overrides):
    """A relaxed glass in the unit box, from the cache or made now; returns (particles, hit)."""
    import sys

    from ..common.cache import cached_end_state

    particles, _, hit = cached_end_state(sys.modules[__name__], overrides, progress)
    return particles, hit


def tile(glass, repeats, scale):
    """Repeat a unit-box periodic glass ``repeats`` = (nx, ny, nz) times and scale each tile to
    edge lengths ``scale`` = (sx, sy, sz); returns positions (N, 3). Periodicity of the tile
    makes the result a glass in the periodic box (nx sx, ny sy, nz sz)."""
    base = glass.position
    shifts = np.array([(a, b, c) for a in range(repeats[0]) for b in range(repeats[1])
                       for c in range(repeats[2])], dtype=np.float64)
    position = (base[None, :, :] + shifts[:, None, :]).reshape(-1, 3)
    return position * np.asarray(scale, dtype=np.float64)
