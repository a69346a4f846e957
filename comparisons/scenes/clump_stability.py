"""Scene ``clump_stability``: the relaxed cold clump left alone in isolation (issue 4).

The relaxed clump of ``clump_relax`` (cached) evolves adiabatically under its own gravity and
pressure with no damping. It must stay bound (total softened energy < 0) and keep its half-mass
radius within 10 % over 1 Gyr, or it is not a fit initial condition for the drag suite.
"""

from dataclasses import dataclass, fields

import numpy as np

from spf.physics import GroupMotion

from ..common import checks
from ..common.cost import Cost
from ..common.parameters import parameter
from . import clump_relax as relax

NAME = "clump_stability"
DESCRIPTION = "the relaxed 100-particle cold clump left alone for 1 Gyr: bound, radius steady"

RADIUS_CHANGE_TOLERANCE = 0.10  # issue 4: the radius stays within 10 % over 1 Gyr


@dataclass(frozen=True)
class Params(relax.Params):
    evolve_time_gyr: float = parameter(1.0, "time the relaxed clump is left alone", units="Gyr",
                                       above=0.0)

    @property
    def t_end(self):
        return self.evolve_time_gyr * relax.GYR


TIERS = {
    "quick": {"tc92": {}},
    "full": {"tc92": {}, "m4": {"kernel": "cubic_spline"},
             "extended (set 6 repulsion)": {"repulsion_kpc": 36.0}},
}


def relax_overrides(p):
    """The clump_relax parameters this clump was made with."""
    return {f.name: getattr(p, f.name) for f in fields(relax.Params) if f.name != "output_times"}


parameter_problems = relax.parameter_problems
box = relax.box


def cost(p):
    """The evolution after the (cached) relaxation: t_end / dt_max steps (measured 50 at the
    default, estimated 50)."""
    return Cost(p.n_particles, p.t_end / (p.dt_max_gyr * relax.GYR))


def initial_conditions(p):
    particles, _ = relax.relaxed_clump(**relax_overrides(p))
    return particles, box(p), relax.UNITS


def physics(p):
    return [relax.hydro(p, adiabatic=True), relax.gravity(p), *relax.repulsion(p.repulsion_kpc),
            GroupMotion(0, name="clump")]


run_options = relax.run_options


def reference(p, t):
    return None


def metrics(result, p):
    motion = result.records["clump"]
    radius = motion["half_mass_radius"]
    change = float(np.max(np.abs(radius / radius[0] - 1.0)))
    kinetic, thermal, potential = relax.energies(result.particles, p)
    return [
        checks.upper_bound("total energy at end (bound if < 0)", kinetic + thermal + potential,
                           0.0, "1e10 Msun (km/s)^2", "the clump stays bound (energy < 0)"),
        checks.upper_bound("max |r_half(t)/r_half(0) - 1|", change, RADIUS_CHANGE_TOLERANCE,
                           "fraction", "the clump holds its radius: within 10 % over 1 Gyr"),
        checks.lower_bound("half-mass radius at start", radius[0] / relax.KPC, 0.0, "kpc",
                           "recorded (paper sec. 4: clumps R ~ 70 kpc incl. smoothing)"),
    ]


def figure(result, p, out_dir):
    import matplotlib.pyplot as plt

    from ..common.plotting import stamp_figure

    motion = result.records["clump"]
    fig, ax = plt.subplots(figsize=(6, 4))
    t = motion["time"] / relax.GYR
    ax.plot(t, motion["half_mass_radius"] / relax.KPC, label="half-mass radius")
    ax.plot(t, motion["rms_radius"] / relax.KPC, label="rms radius")
    ax.set(xlabel="time [Gyr]", ylabel="radius [kpc]", title="isolated cold clump")
    ax.legend()
    stamp_figure(fig, result, physics(p))
    path = f"{out_dir}/clump_stability.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
