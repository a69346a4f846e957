"""Scene ``cluster_halo``: the relaxed set-4 cluster halo (cluster_halo_relax, cached) left alone
for 1 Gyr, adiabatic, with the tree gravity and SPH.

Issue 14: the halo must keep its density profile within 10 % outside two softening lengths over
the 1 Gyr a clump falls through it, or the paths of cluster_infall measure the halo's own
evolution. Judged: for gas and dark matter separately, the density in four shells between 2
softening lengths and 5 Mpc (comparisons.halo.profile) at 0.25, 0.5, 0.75 and 1 Gyr against
the same shells at the start. Measured beside it: how far the relaxed halo is from the model
(Hernquist 1990) it was drawn from, and where its gas density crosses Fig. 1's contour levels.
"""

from dataclasses import dataclass, fields

import numpy as np

from spf.physics import Samples

from ..common import checks
from ..common.cost import Cost
from ..common.parameters import parameter
from ..halo import model, profile
from . import cluster_halo_relax as relax

NAME = "cluster_halo"
DESCRIPTION = ("set 4's relaxed cluster halo left alone for 1 Gyr: its gas and dark-matter "
               "density profiles hold within 10 %")
GYR, KPC, UNITS = model.GYR, model.KPC, model.UNITS

PROFILE_TOLERANCE = 0.10  # issue 14: the density profile within 10 % over 1 Gyr
PROFILE_SAMPLES = 4  # judged at 1/4, 1/2, 3/4 and all of the evolution time


@dataclass(frozen=True)
class Params(relax.Params):
    evolve_time_gyr: float = parameter(1.0, "time the relaxed halo is left alone", units="Gyr",
                                       above=0.0)

    @property
    def t_end(self):
        return self.evolve_time_gyr * GYR


def relax_overrides(p):
    """The cluster_halo_relax parameters this halo was relaxed with."""
    return {f.name: getattr(p, f.name) for f in fields(relax.Params) if f.name != "output_times"}


parameter_problems = relax.parameter_problems
box = model.box


def cost(p):
    """The evolution after the (cached) relaxation: Courant steps at the centre (measured 214
    at the default, estimated 220)."""
    return Cost(2 * p.n_halo, relax.halo_steps(p, p.t_end))


def initial_conditions(p):
    particles, _ = relax.relaxed_halo(**relax_overrides(p))
    return particles, box(p), UNITS


def sample_times(p):
    return tuple(p.t_end * k / PROFILE_SAMPLES for k in range(PROFILE_SAMPLES + 1))


def physics(p):
    return [model.hydro(p, adiabatic=True), model.gravity(p), model.halo_core(),
            Samples(sample_times(p), name="samples")]


TIERS = {"quick": {},
         "full": {"res15000": {"n_halo": model.PAPER_LOW_PARTICLES}}}


def reference(p, t):
    return None


def profile_rows(samples, p):
    """The judged profile rows: per species, the largest |rho(t)/rho(0) - 1| over the shells
    and the sampled times; with the model comparison of the start as info."""
    edges = profile.shell_edges(p)
    start_time, start = samples[0]
    start_centre = profile.halo_centre(start)
    rows = []
    for species, group in profile.SPECIES.items():
        initial, count = profile.shell_densities(start, group, edges, start_centre)
        change = 0.0
        for _, state in samples[1:]:
            now, _ = profile.shell_densities(state, group, edges, profile.halo_centre(state))
            change = max(change, float(np.max(np.abs(now / initial - 1.0))))
        noise = float(np.sqrt(2.0 / count.min()))
        rows.append(checks.upper_bound(
            f"{species}: max |rho(t)/rho(0) - 1| outside 2 softening lengths", change,
            PROFILE_TOLERANCE, "fraction",
            f"the halo holds: within 10 % over {p.evolve_time_gyr:g} Gyr; {shells_text(edges)}"
            f", at {PROFILE_SAMPLES} times; counting noise up to {noise:.3f} "
            f"({count.min()} particles in the emptiest shell)"))
        model_density = profile.model_shell_densities(p, group, edges)
        rows.append(checks.info(f"{species}: relaxed halo / model, worst shell",
                                _worst(initial / model_density - 1.0), "fraction",
                                "the start against the Hernquist model it was drawn from",
                                error=float(np.sqrt(1.0 / count.min()))))
    return rows


def shells_text(edges):
    return "shells " + ", ".join(f"{e:.3g}" for e in edges) + " Mpc"


def _worst(values):
    return float(values[np.argmax(np.abs(values))])


def contour_rows(samples, p):
    """Where the relaxed halo's gas density crosses Fig. 1's levels, against the model's."""
    rows = []
    for t, state in (samples[0], samples[-1]):
        centre = profile.halo_centre(state)
        for level in model.PAPER_CONTOURS_GCC:
            measured = profile.gas_density_radius(state, level / UNITS.density_g_cm3, centre)
            when = "start" if t == samples[0][0] else "end"
            rows.append(checks.info(f"radius of gas density {level:.0e} g/cm^3 at {when}",
                                    measured, "Mpc", "running median of the SPH density; model "
                                    f"{model.contour_radius(p, level):.3f} Mpc",
                                    expected=model.contour_radius(p, level)))
    return rows


def metrics(result, p):
    samples = result.records["samples"]
    halo = result.records["halo"]
    drift = float(np.linalg.norm(halo["centre"][-1] - halo["centre"][0]))
    gas = result.particles.group == model.HALO_GAS
    start_gas = samples[0][1].group == model.HALO_GAS
    heating = (np.sum(result.particles.mass[gas] * result.particles.internal_energy[gas])
               / np.sum(samples[0][1].mass[start_gas] * samples[0][1].internal_energy[start_gas])
               - 1.0)
    return [*profile_rows(samples, p), *contour_rows(samples, p),
            checks.info("halo centre moved", drift / KPC, "kpc", "shrinking sphere"),
            checks.info("gas thermal energy change", heating, "fraction", "viscous heating and "
                        "compression over the run")]


def figure(result, p, out_dir):
    """Density profiles of both species at the start and the end against the model."""
    import matplotlib.pyplot as plt

    from ..common.plotting import stamp_figure

    samples = result.records["samples"]
    edges = np.geomspace(0.5 * profile.INNER_SOFTENINGS * p.softening_kpc * KPC, 10.0, 25)
    middle = np.sqrt(edges[1:] * edges[:-1])
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), sharex=True)
    for ax, (species, group) in zip(axes, profile.SPECIES.items()):
        for (t, state), style in zip((samples[0], samples[-1]), ("C0-", "C1--")):
            density, _ = profile.shell_densities(state, group, edges, profile.halo_centre(state))
            ax.plot(middle, density * UNITS.density_g_cm3, style,
                    label=f"t = {t / GYR:.2f} Gyr")
        ax.plot(middle, profile.model_shell_densities(p, group, edges) * UNITS.density_g_cm3,
                "k:", label="Hernquist model")
        for edge in profile.shell_edges(p):
            ax.axvline(edge, color="0.8", lw=0.8)
        if group == model.HALO_GAS:
            for level in model.PAPER_CONTOURS_GCC:
                ax.axhline(level, color="0.5", ls="-.", lw=0.8)
        ax.set(xscale="log", yscale="log", xlabel="r [Mpc]", ylabel="density [g/cm^3]",
               title=f"{species}, {p.n_halo} particles")
        ax.legend(fontsize=8)
    stamp_figure(fig, result, physics(p))
    path = f"{out_dir}/cluster_halo.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
