"""Scene ``cluster_halo_relax``: set 4's cluster halo (comparisons.halo.model) relaxed in
isolation, cached for ``cluster_halo`` and ``cluster_infall``.

The dark matter starts in equilibrium (drawn from the distribution function); the gas starts at
rest at its hydrostatic temperature but at random positions, whose SPH density is noisy by
~1/sqrt(N_SPH) = 14 %; and both species start in the equilibrium of the unsoftened model,
while inside ~3 softening lengths the softened gravity is weaker, so there the gas is too hot
and the dark matter too fast for it. Measured: a halo left alone straight after the 0.3 Gyr
isothermal relaxation this scene first used lost 5 % of its gas from inside 0.5 Mpc and 15 %
of the thermal energy there within 1 Gyr (gas profile change 10.1 %, dark matter 5.4 %).
So the relaxation is adiabatic: for ``relax_time_gyr`` (the sound-crossing time of the inner
1 Mpc, 1 Mpc / 1,300 km/s = 0.75 Gyr, and more) the gas's velocities are damped on
``damping_time_gyr``, about the sound-crossing time of a smoothing length (50 kpc / 1,000 km/s
= 0.05 Gyr), so it expands quasi-statically into the hydrostatic equilibrium of the softened
potential, cooling as it does, and its noise settles; the dark matter moves freely (its core
settles into the softened potential in a few of its dynamical times there, 0.2 Gyr at 0.2 Mpc).
The relaxed halo's departure from the model is measured by cluster_halo. The paper does not
say how its halo was made.
"""

import sys
from dataclasses import dataclass

import numpy as np

from spf.physics import Damping

from ..common import checks
from ..common.cost import Cost, courant_steps
from ..common.parameters import parameter
from ..halo import model

NAME = "cluster_halo_relax"
DESCRIPTION = ("set 4's 1e15 Msun Hernquist cluster halo of gas and dark matter, relaxed in "
               "isolation (cached)")
CACHE_VERSION = 2  # 2: adiabatic relaxation for 1 Gyr
GYR, KPC, UNITS = model.GYR, model.KPC, model.UNITS


@dataclass(frozen=True)
class Params(model.HaloParams):
    relax_time_gyr: float = parameter(1.0, "relaxation time", units="Gyr", above=0.0)
    damping_time_gyr: float = parameter(0.05, "damping time of the gas's velocities while it "
                                        "relaxes", units="Gyr", above=0.0)
    output_times: tuple = parameter((), "extra snapshot times", units="code time", minimum=0.0)

    @property
    def t_end(self):
        return self.relax_time_gyr * GYR


def parameter_problems(p):
    if p.n_sph >= p.n_halo:
        return [f"n_sph = {p.n_sph} needs more than n_halo = {p.n_halo} gas particles"]
    return []


def halo_steps(p, t_end):
    """Courant steps at the halo's centre: h at h_min (the centre's h sits at the floor) and
    v_sig = 2 c at the peak sound speed (measured 85 steps for 0.3 Gyr and 214 for 1 Gyr at
    low resolution, estimated 66 and 220)."""
    return courant_steps(t_end, p.h_min_kpc * KPC, 2.0 * model.central_sound_speed(p))


def cost(p):
    return Cost(2 * p.n_halo, halo_steps(p, p.t_end))


box = model.box


def initial_conditions(p):
    return model.halo_particles(p), box(p), UNITS


def physics(p):
    return [model.hydro(p, adiabatic=True), model.gravity(p),
            Damping(p.damping_time_gyr * GYR, group=model.HALO_GAS), model.halo_core()]


TIERS = {"quick": {}, "full": {}}  # a utility scene: cluster_halo checks its end state


def reference(p, t):
    return None


def metrics(result, p):
    particles = result.particles
    gas = particles.group == model.HALO_GAS
    v = particles.velocity[gas]
    kinetic = 0.5 * np.sum(particles.mass[gas] * np.einsum("ij,ij->i", v, v))
    thermal = np.sum(particles.mass[gas] * particles.internal_energy[gas])
    drift = np.linalg.norm(result.records["halo"]["centre"][-1]
                           - result.records["halo"]["centre"][0])
    return [checks.info("gas kinetic / thermal energy at end", kinetic / thermal, "",
                        "the damped gas is close to rest"),
            checks.info("halo centre moved", drift / KPC, "kpc", "shrinking sphere")]


def relaxed_halo(progress=None, **overrides):
    """The relaxed halo, centred on its shrinking-sphere centre and at rest as a whole (its
    mass-weighted mean velocity removed): (particles, hit)."""
    from ..common.cache import cached_end_state
    from ..halo.profile import halo_centre

    particles, _, hit = cached_end_state(sys.modules[__name__], overrides, progress)
    particles.position -= halo_centre(particles)
    particles.velocity -= np.average(particles.velocity, axis=0, weights=particles.mass)
    return particles, hit
