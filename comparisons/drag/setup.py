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

from spf.density import DENSITY_ESTIMATES, NEIGHBOUR_COUNTS, SMOOTHING_MODES
from spf.hydro import VISCOSITY_DENSITIES
from spf.gravity import GRAVITY_METHODS
from spf.gravity.softening import SOFTENING_KERNELS
from spf.integrator import ACCELERATION_FACTOR
from spf.kernels import KERNELS
from spf.particles import Box, Particles
from reference.tittley2001 import DENSITY_CONTRAST as PAPER_DENSITY_CONTRAST
from spf.physics import (ConstantVelocity, GroupForce, GroupMotion, GroupNeighbourhood, Gravity,
                         Hydro)
from spf.symmetrisation import SYMMETRISATIONS
from spf.units import (ATOMIC_MASS_UNIT_G, BOLTZMANN_CGS, SOLAR_MASS_G,
                       internal_energy_from_temperature)

from ..common.cost import Cost, courant_steps, periodic_fit_problem, smoothing_length
from ..common.parameters import parameter
from ..scenes.clump_relax import GYR, KPC, UNITS, relaxed_clump
from ..scenes.clump_relax import repulsion as clump_repulsion
from ..scenes.glass import Params as GlassParams
from ..scenes.glass import cached_glass, glass_problems

MEDIUM, CLUMP = 0, 1
PERIODIC_METHODS = tuple(name for name, method in GRAVITY_METHODS.items() if method.periodic)
# The relaxed clump's half-mass radius (clump_relax, seed 0): its smoothing lengths sit at
# h_min, or near this when h_min is 0.
RELAXED_CLUMP_RADIUS_KPC = 5.0
DENSITY_CONTRAST = PAPER_DENSITY_CONTRAST.value  # sec. 4, set 1: clump / medium density
CLUMP_PREPARATIONS = ("relaxed", "contrast100")
REALISATION_SEEDS = (0, 1, 2)  # glass and clump seeds: three realisations of each model (the
# first is the default model's, the others are extra realisations judged across cases)
CORRELATION_BINS_KPC = tuple(np.linspace(2.0, 400.0, 100))  # Fig. 6's range; 4 kpc bins
NEIGHBOURHOOD_RADIUS_MPC = 0.45  # recorded surroundings: the correlation's 400 kpc and the
# residence radius (3 h_ij <= 0.21 Mpc at the paper's h) with room to spare
# The engine options a DragParams field passes to spf.physics.Hydro under the same name: wiring a
# new Hydro option into the drag suite is a DragParams field plus its name here.
ENGINE_OPTIONS = ("symmetrisation", "kernel", "n_sph", "smoothing", "alpha", "beta", "eta2",
                  "balsara", "neighbour_count", "density_estimate", "viscosity_density",
                  "courant", "energy_factor")
TC92_PAIRS = ("all", "clump", "none")  # where the Thomas & Couchman gradient applies
PRIMARY_T, ALTERNATIVE_T = 1e8, 1e7  # set 5 and set 6: the printed reading's medium, and the
# alternative reading's (docs/design.md, "Drag law"); the rows name them (fixed_rows.MEDIUM)
# The parameters the ablation tier varies (comparisons.drag.cases.ABLATION_AXES, whose values
# are tier definitions, outside the code hash): a run off their defaults is still one of the
# paper's models for its Table rows (drag_decelerating.table_rows), so the names are run code.
ABLATION_OPTIONS = ("clump_preparation", "neighbour_count", "density_estimate",
                    "viscosity_density", "tc92_pairs")


@dataclass(frozen=True)
class DragParams:
    temperature_k: float = parameter(1e7, "temperature of the hot medium", units="K", above=0.0)
    # Mach 1 in 1e7 K gas
    velocity_kms: float = parameter(484.0, "clump velocity (initial, for a decelerating clump)",
                                    units="km/s", above=0.0)
    hot_density_gcc: float = parameter(2e-28, "density of the hot medium", units="g/cm^3",
                                       above=0.0)
    n_hot: int = parameter(13000, "hot particles (before the factors of sets 2 and 3)",
                           units="particles", minimum=1)
    # set 2
    number_density_factor: int = parameter(1, "hot and clump particle numbers x this at fixed "
                                           "mass densities (set 2)", minimum=1)
    # set 3
    mass_density_factor: int = parameter(1, "hot particle number and density x this at fixed "
                                         "particle mass (set 3)", minimum=1)
    box_mpc: float = parameter(2.0, "side of the periodic box", units="Mpc", above=0.0)
    n_clump: int = parameter(100, "clump particles", units="particles", minimum=2)
    clump_mass_msun: float = parameter(2e11, "clump mass", units="Msun", above=0.0)
    clump_temperature_k: float = parameter(1e4, "clump temperature", units="K", above=0.0)
    mu: float = parameter(0.59, "mean molecular weight", units="m_u", above=0.0)
    gamma: float = parameter(5.0 / 3.0, "adiabatic index", above=1.0)
    softening_kpc: float = parameter(72.0, "gravitational softening length (Plummer-equivalent)",
                                     units="kpc", above=0.0)
    softening_kernel: str = parameter("spline", "softening law", choices=SOFTENING_KERNELS)
    gravity_method: str = parameter("p3m", "periodic gravity solver", choices=PERIODIC_METHODS)
    # The medium's gravity on itself (see gravity() below): off by default, every pair with a
    # clump particle kept
    medium_self_gravity: bool = parameter(False, "include the gravity of the hot medium on "
                                          "itself (negligible: its Jeans length exceeds the box)")
    h_min_kpc: float = parameter(36.0, "smallest smoothing length", units="kpc", minimum=0.0)
    n_sph: int = parameter(52, "neighbours within 2h (N_SPH), counting the particle itself",
                           units="particles", minimum=2)
    symmetrisation: str = parameter("arithmetic", "force symmetrisation of the SPH pair terms",
                                    choices=SYMMETRISATIONS)
    # as the clump (see clump_relax)
    kernel: str = parameter("cubic_spline_tc92", "SPH kernel", choices=KERNELS)
    alpha: float = parameter(1.0, "Monaghan viscosity alpha", minimum=0.0)
    beta: float = parameter(2.0, "Monaghan viscosity beta", minimum=0.0)
    eta2: float = parameter(Hydro.eta2, "softening of mu_ij in the viscosity, in units of "
                            "h_ij^2 (Monaghan 1992)", minimum=0.0)
    balsara: bool = parameter(False, "Balsara (1995) switch on the viscosity")
    smoothing: str = parameter("hydra", "smoothing-length update", choices=SMOOTHING_MODES)
    # The h-response experiments (issue 24; docs/mechanism_plan.md): off at the defaults
    medium_h_floor: float = parameter(1.0, "the hot medium's floor of h as a fraction of h_min "
                                      "(the clump keeps h_min)", above=0.0)
    h_change_limit: float = parameter(0.0, "largest fractional change of h in one hydra update "
                                      "(spf.physics.Hydro.h_change_limit; 0: no limit)",
                                      minimum=0.0)
    # The engine's choices the paper does not state (spf.physics.Hydro; docs/design.md), at
    # spf's original settings; the ablation tier varies them
    neighbour_count: str = parameter("support", "N_neigh of the h update: particles within 2 h_i "
                                     "(support) or pairs with W_ij > 0 (interacting)",
                                     choices=NEIGHBOUR_COUNTS)
    density_estimate: str = parameter("symmetrised", "SPH density: the symmetrised pair kernel "
                                      "or the gather sum with the particle's own h",
                                      choices=DENSITY_ESTIMATES)
    viscosity_density: str = parameter("arithmetic", "the mean density in the viscosity Pi_ij",
                                       choices=VISCOSITY_DENSITIES)
    tc92_pairs: str = parameter("all", "where the kernel's Thomas & Couchman gradient applies: "
                                "every pair, pairs within the clump, or none (plain M4; the "
                                "clump is still relaxed with it)", choices=TC92_PAIRS)
    # step controls (comparisons.common.engine_options); acceleration_factor reaches the
    # integrator through the runner's step_options
    courant: float = parameter(Hydro.courant, "Courant factor: dt <= courant h_i / v_sig,i",
                               above=0.0)
    energy_factor: float = parameter(Hydro.energy_factor, "energy limit: dt <= energy_factor "
                                     "u_i / |du_i/dt| where u falls", above=0.0)
    acceleration_factor: float = parameter(ACCELERATION_FACTOR, "acceleration limit: dt <= "
                                           "acceleration_factor sqrt(h_i / |a_i|)", above=0.0)
    glass_seed: int = parameter(0, "random seed of the hot glass", minimum=0)
    clump_seed: int = parameter(0, "random seed of the clump", minimum=0)
    # clump centre at x = start_fraction * L
    start_fraction: float = parameter(0.1, "clump start, as a fraction of the box along x",
                                      above=0.0, below=1.0)
    clear_radius_kpc: float = parameter(36.0, "hot particles within this of the clump centre "
                                        "are removed", units="kpc", minimum=0.0)
    # set 6: > 0 spreads the clump (clump_relax.repulsion)
    clump_repulsion_kpc: float = parameter(0.0, "range of set 6's repulsion in the clump (0: "
                                           "none)", units="kpc", minimum=0.0)
    # run until the clump has moved this far (at the initial speed)
    travel_mpc: float = parameter(1.2, "distance the clump travels (at its initial speed)",
                                  units="Mpc", above=0.0)
    output_times: tuple = parameter((), "extra snapshot times", units="Mpc/(km/s)", minimum=0.0)
    # The clump (sec. 4): "relaxed" is the paper's recipe as spf reads it (100 particles at random
    # inside 72 kpc, relaxed in isolation under gravity and pressure: clump_relax), which ends as
    # a ~5 kpc clump whose SPH density (438 rho_hot) is set by h_min, not by the paper's stated
    # contrast; "contrast100" keeps the contrast the paper states (see contrast100_clump).
    clump_preparation: str = parameter("relaxed", "how the clump is made: relaxed in isolation, "
                                       "or a uniform sphere at the paper's density contrast "
                                       "of 100", choices=CLUMP_PREPARATIONS)
    # Remoras (sec. 5.2.1; the paper gives no numeric criterion; comparisons.drag.remoras). These
    # defaults were fixed from the paper's words before any count was made, and are not tuned:
    # residence radius, in h_ij = (h_hot + h_clump)/2 (sec. 5.2.1's definition): the remoras
    # "form a narrow shell about the clump at ... 2h_ij" and "oscillate outside the radius of
    # twice the averaged smoothing radius", bouncing between 2 h_ij and 2 h_hot; with the
    # paper's h_hot/h_clump = 2.7, 2 h_hot = 2.9 h_ij, so 3 h_ij holds the whole bounce and no more
    remora_radius_hij: float = parameter(3.0, "remora: stays within this of the clump centre "
                                         "throughout the window", units="h_ij", above=0.0)
    # time-averaged co-motion: over the window the particle moved less than half as far relative
    # to the clump as the clump moved through the medium. Remoras "move with the clump", are
    # brought "to rest relative to the moving clump" (ratio ~0), while the flow passes at the
    # clump's speed (ratio ~1); the paper gives no threshold, so the midpoint between the two
    remora_comoving_fraction: float = parameter(0.5, "remora: displacement relative to the "
                                                "clump below this fraction of the clump's "
                                                "travel over the window", above=0.0)
    # the window is the last stretch of the run in which the clump moved this many residence
    # diameters (2 x remora_radius_hij h_ij): the shortest in which a particle carried past at
    # the clump's speed cannot stay within the residence radius throughout, so particles
    # accreted late in the run ("as particles are accreted", sec. 5.2.1) still count
    remora_window_diameters: float = parameter(1.0, "remora window: the clump's last travel of "
                                               "this many residence diameters",
                                               units="diameters", above=0.0)
    # the instantaneous count (info only): inside the residence radius and moving within 25 %
    # of the clump's speed relative to it at the last sample
    remora_instant_speed_fraction: float = parameter(0.25, "instantaneous count: moving within "
                                                     "this fraction of the clump's speed "
                                                     "relative to it", above=0.0)
    neighbourhood_samples: int = parameter(100, "samples of the clump's surroundings, evenly "
                                           "over the run", units="samples", minimum=2)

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
    clump = clump_state(p)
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


def contrast100_radius_mpc(p):
    """Radius [Mpc] of the sphere whose mean density is DENSITY_CONTRAST x rho_hot for the
    clump's mass: R = (3 M / (4 pi 100 rho_hot))^(1/3) = 54.5 kpc for the paper's clump (the
    base rho_hot: set 3 changes the medium only, "nothing was changed for the clump")."""
    mass_g = p.clump_mass_msun * SOLAR_MASS_G
    radius_cm = (3.0 * mass_g / (4.0 * np.pi * DENSITY_CONTRAST * p.hot_density_gcc)) ** (1 / 3)
    return radius_cm / UNITS.length_cm


def contrast100_clump(p):
    """The clump at the paper's density contrast (sec. 4: the media "are 1/100 as dense as the
    cold clumps"): a uniform sphere of radius contrast100_radius_mpc, the n_clump particles of
    the relaxed glass nearest a point (so the sphere starts relaxed, without particle noise),
    at rest at the clump temperature, centred on its centre of mass.

    Why not relaxed in isolation: at 1e4 K the clump's thermal energy is ~1 % of its softened
    gravitational energy, so no equilibrium of this size exists under the paper's forces, and
    any relaxation with them collapses it (clump_relax: to ~5 kpc). Holding it up with a
    repulsion is set 6's experiment (clump_repulsion_kpc) and changes the very dynamics the
    option is to isolate. So it starts at contrast 100 and evolves freely under gravity and
    pressure in the run; every run records its radius and density at the start and the end."""
    n = p.n_clump * p.number_density_factor
    # the medium's own glass (cached for the run anyway), if it holds the sphere 40 times over
    glass, _ = cached_glass(n_particles=max(hot_particle_count(p), 40 * n), seed=p.clump_seed)
    d = glass.position - 0.5
    d -= np.round(d)
    r = np.sqrt(np.einsum("ij,ij->i", d, d))
    order = np.argsort(r)
    # the sphere's edge midway between the n-th and the (n+1)-th particle
    scale = contrast100_radius_mpc(p) / (0.5 * (r[order[n - 1]] + r[order[n]]))
    position = d[order[:n]] * scale
    position -= position.mean(axis=0)
    mass = np.full(n, p.clump_mass_msun * SOLAR_MASS_G / UNITS.mass_g / n)
    u = internal_energy_from_temperature(p.clump_temperature_k, p.mu, p.gamma) \
        / UNITS.velocity_cm_s ** 2
    return Particles(position, np.zeros((n, 3)), mass, np.full(n, u),
                     smoothing_length=np.full(n, p.h_min_kpc * KPC))


def clump_state(p):
    """The clump of ``p.clump_preparation``, centred on the origin and at rest."""
    if p.clump_preparation == "contrast100":
        return contrast100_clump(p)
    clump, _ = relaxed_clump(**clump_overrides(p))
    return clump


def hydro(p, split_viscosity=False):
    """spf.physics.Hydro with the run's ENGINE_OPTIONS and the drag suite's fixed settings;
    ``tc92_pairs`` picks the kernel's gradient pair by pair (spf.physics.Hydro.tc92_group)."""
    options = {name: getattr(p, name) for name in ENGINE_OPTIONS}
    if p.tc92_pairs == "none":
        options["kernel"] = "cubic_spline"
    elif p.tc92_pairs == "clump":
        options["tc92_group"] = CLUMP
    floor = medium_h_floor(p)
    return Hydro(**options, h_min=p.h_min_kpc * KPC, gamma=p.gamma,
                 split_viscosity=split_viscosity,
                 h_min_groups=((MEDIUM, floor),) if floor != p.h_min_kpc * KPC else (),
                 h_change_limit=p.h_change_limit if p.h_change_limit > 0 else float("inf"))


def medium_h_floor(p):
    """The hot medium's floor of h (code length): h_min x medium_h_floor."""
    return p.medium_h_floor * p.h_min_kpc * KPC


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


# The P3M mesh when only the clump's pairs are computed (medium_self_gravity off): 32^3
# (r_cut = 0.47 Mpc) keeps the solver's relative error model (the table in spf.gravity.periodic
# is in mesh units) and costs 1/8 of the 64^3 mesh's FFTs, which then dominate (four mesh
# solves: the clump's mesh and every particle's); 32^3 against 64^3 for the same pairs: 7e-4
# rms relative difference (13,000 random + 100 clustered particles).
CLUMP_PAIRS_MESH = 32


def gravity(p):
    """The P3M gravity of the clump (on itself and on the medium) and of the medium on the
    clump; the medium's gravity on itself is left out unless ``medium_self_gravity``.

    Why it may be: the hot medium is Jeans-stable in the box, lambda_J = c_s (pi/(G rho))^(1/2)
    = 7.6 Mpc at 1e7 K (24 Mpc at 1e8 K) > L = 2 Mpc, so its self-gravity only acts on its
    density perturbations, with (L_pert/lambda_J)^2 ~ 1e-3 of their pressure force. Measured
    on drag_fixed at the default (step 250; benchmarks/results/drag_speed.md): the medium's
    gravity on hot particles within 0.3 Mpc of the clump is 6e-4 of their hydro acceleration
    (rms; the clump's gravity on them 1.7e-2), and on the clump 0.5 % of its particles' hydro
    acceleration, almost all of it a uniform pull (the constant-velocity constraint removes it
    in drag_fixed; in drag_decelerating it is kept, as every pair with the clump is). It cost
    half of every step (the 13,100-particle pair sum and the 64^3 meshes); the drag results
    with and without it are compared in that record."""
    if p.medium_self_gravity:
        return Gravity(softening=p.softening_kpc * KPC, method=p.gravity_method,
                       softening_kernel=p.softening_kernel, G=UNITS.gravitational_constant)
    return Gravity(softening=p.softening_kpc * KPC, method=p.gravity_method,
                   softening_kernel=p.softening_kernel, G=UNITS.gravitational_constant,
                   options={"n_mesh": CLUMP_PAIRS_MESH}, background_group=MEDIUM)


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


def neighbourhood(p):
    """The clump's surroundings at neighbourhood_samples times evenly over the run (remoras and
    the stacked correlation function, comparisons.drag.remoras)."""
    times = tuple(float(t) for t in np.linspace(p.t_end / p.neighbourhood_samples, p.t_end,
                                                p.neighbourhood_samples))
    return GroupNeighbourhood(CLUMP, times, NEIGHBOURHOOD_RADIUS_MPC,
                              tuple(b * KPC for b in CORRELATION_BINS_KPC), name="neighbourhood")


def constraint(p):
    return ConstantVelocity(CLUMP, (p.velocity_kms, 0.0, 0.0))


def force_to_dyne(force_code):
    return force_code * UNITS.force_dyne


def parameter_problems(p):
    """The hot glass must be makeable, and N_SPH neighbours must fit in the periodic box."""
    n_hot = hot_particle_count(p)
    lines = glass_problems(n_hot, GlassParams.n_sph)  # the glass is made at its own N_SPH
    if p.tc92_pairs != "all" and p.kernel != "cubic_spline_tc92":
        lines.append(f"tc92_pairs = {p.tc92_pairs!r} chooses where the kernel's Thomas & "
                     f"Couchman gradient applies; kernel {p.kernel!r} has none (valid with "
                     "kernel 'cubic_spline_tc92')")
    fit = periodic_fit_problem((p.box_mpc,) * 3, n_hot / p.box_mpc ** 3, p.n_sph)
    return lines + ([f"the hot medium of {n_hot} particles: {fit}"] if fit else [])


def cost(p):
    """Particles: hot and clump. Steps: Courant at the clump, whose particles keep h = h_min,
    with v_sig = c_hot + c_clump + 3 V (the approach term), over t_end = travel / V (measured
    555 steps at the default, estimated 447; the paper's full tier took 400-1,600)."""
    c_hot = sound_speed_kms(p.temperature_k, p.mu, p.gamma)
    c_clump = sound_speed_kms(p.clump_temperature_k, p.mu, p.gamma)
    h_clump = max(p.h_min_kpc, RELAXED_CLUMP_RADIUS_KPC) * KPC
    h_hot = smoothing_length(hot_particle_count(p) / p.box_mpc ** 3, p.n_sph)
    steps = max(courant_steps(p.t_end, h_clump, c_hot + c_clump + 3.0 * p.velocity_kms),
                courant_steps(p.t_end, h_hot, 2.0 * c_hot + 3.0 * p.velocity_kms))
    return Cost(hot_particle_count(p) + p.n_clump * p.number_density_factor, steps)


def box(p):
    return Box((p.box_mpc,) * 3)


__all__ = ["DragParams", "initial_conditions", "hydro", "gravity", "measurements",
           "constraint", "mach", "sound_speed_kms", "GYR", "KPC", "UNITS", "MEDIUM", "CLUMP"]
