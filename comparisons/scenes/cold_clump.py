"""Scene ``cold_clump``: a dense cold sphere in a hot glass, at rest, held or left alone.

A stress test of the density contrasts the drag suite lives with (Tittley et al. 2001: a 1e4 K
clump in 1e7-1e8 K gas, r_half ~ 5 kpc inside one hot h ~ 100 kpc). Periodic unit box, hot
glass (the cached 16^3 glass: rho_h = 1, P_h = 1, gamma 5/3, c_h = 1.29); the clump is a
sphere cut from the same glass and shrunk by chi^(-1/3), so with equal particle masses its
density is exactly chi rho_h; hot particles inside it are removed. Its temperature is T_h / tau
(tau = ``temperature_ratio``), so its pressure is (chi / tau) P_h: equilibrium for tau = chi.
Equal masses put ~chi^(1/3) clump spacings into one hot spacing: a hot particle near the clump
counts hundreds of clump particles inside its 2h, which is where standard SPH is known to
misbehave (Agertz et al. 2007 sec. 5; Ritchie & Thomas 2001).

What the clump must do, and the checks (each tolerance below with its reason):
- not blow up: no breakdown; no particle faster than the hot sound speed (pressure errors of
  order P_h cannot drive supersonic flow); the half-mass radius steady to one clump h;
- keep its identity: its particles stay together (mass within 2 R0 of its centre) and hot gas
  does not get into it (hot mass fraction inside its half-mass radius);
- stay a clump: its median density stays near chi rho_h;
- conserve momentum when left alone (antisymmetric pair forces).
The run lasts ``crossings`` internal sound-crossing times R0/c_cold, the time a pressure error
needs to act across the clump; a shorter run cannot see it and FAILs the "long enough" check.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from spf.particles import Box, Particles
from spf.physics import ConstantVelocity, Conservation, GroupMotion, Samples
from spf.units import DIMENSIONLESS

from ..common import checks
from ..common.engine_options import HydroOptions, hydro_spec
from ..common.parameters import parameter
from .glass import cached_glass

NAME = "cold_clump"
DESCRIPTION = ("a dense cold sphere (density contrast chi, temperature ratio tau) at rest in a "
               "hot periodic glass, held or left alone: must neither blow up nor dissolve")

GAMMA = 5.0 / 3.0
HOT_DENSITY = 1.0
HOT_PRESSURE = 1.0
CENTRE = (0.5, 0.5, 0.5)
MEDIUM, CLUMP = 0, 1

# The clump's particles stay together: a clump that keeps its identity keeps (nearly) all its
# mass within twice its initial radius; 95 % allows a few particles of its outermost layer
# (500 particles are ~10 spacings across; a few of the ~150 on the surface may be stripped).
IDENTITY_RADIUS_FACTOR = 2.0
IDENTITY_MASS_FRACTION = 0.95
# Hot gas inside the clump: pressure equilibrium gives it no reason to enter; 1 % of the mass
# inside the half-mass radius is a few particles, more means the clump is being mixed away.
HOT_INSIDE_TOLERANCE = 0.01
# The half-mass radius may move by one initial clump smoothing length (the SPH surface layer,
# whose density the kernel underestimates, settles by about h_c); more is an expansion or
# collapse.
RADIUS_CHANGE_TOLERANCE_H = 1.0
# No supersonic motion: a static set-up whose pressure errors are of order P_h cannot drive
# flow faster than c_h; a particle faster than that has been shot out by a spurious blast.
MAX_SPEED_TOLERANCE_CH = 1.0
# The clump's median SPH density stays within a factor 2 of its value at t = 0 (a clump that
# doubles or halves its density has been compressed or torn, not held in equilibrium). Judged
# against the initial SPH estimate, not chi: the kernel sum of a 500-particle sphere is biased
# low near its surface from the start (reported beside it).
DENSITY_FACTOR_TOLERANCE = 2.0
# Momentum of a system at rest under antisymmetric pair forces: round-off only.
MOMENTUM_ROUND_OFF = 1e-12
# The run must last at least one internal sound-crossing time R0/c_cold (module docstring).
MINIMUM_CROSSINGS = 1.0


@dataclass(frozen=True)
class Params(HydroOptions):
    density_contrast: float = parameter(1e3, "chi = rho_clump / rho_hot", minimum=1.0)
    temperature_ratio: float = parameter(1e3, "tau = T_hot / T_clump (tau = chi: pressure "
                                         "equilibrium)", above=0.0)
    clump_particles: int = parameter(500, "particles in the clump", units="particles",
                                     minimum=2)
    hold: bool = parameter(False, "hold the clump's centre-of-mass velocity at 0 (as "
                                  "drag_fixed does at its speed)")
    crossings: float = parameter(1.2, "run length in internal sound-crossing times R0 / c_cold",
                                 units="R0/c_cold", above=0.0)
    glass_n_per_side: int = parameter(16, "particles per side of the hot glass", units="particles",
                                      minimum=1)
    glass_seed: int = parameter(0, "random seed of the hot glass", minimum=0)
    output_times: tuple = parameter((), "extra snapshot times", units="code time", minimum=0.0)

    @property
    def t_end(self):
        return self.crossings * clump_radius(self) / cold_sound_speed(self)


def hot_internal_energy():
    return HOT_PRESSURE / ((GAMMA - 1.0) * HOT_DENSITY)


def cold_sound_speed(p):
    return np.sqrt(GAMMA * (GAMMA - 1.0) * hot_internal_energy() / p.temperature_ratio)


def clump_radius(p):
    """R0 with clump_particles of the glass's mass at density chi: (4/3) pi R0^3 chi N = n_c."""
    n_hot = p.glass_n_per_side ** 3
    return (3.0 * p.clump_particles / (4.0 * np.pi * p.density_contrast * n_hot)) ** (1.0 / 3.0)


def initial_conditions(p):
    if not (p.density_contrast >= 1.0 and p.temperature_ratio > 0.0 and p.clump_particles >= 2):
        raise ValueError("cold_clump needs density_contrast >= 1, temperature_ratio > 0 and "
                         f"clump_particles >= 2, got {p.density_contrast!r}, "
                         f"{p.temperature_ratio!r}, {p.clump_particles!r}")
    glass, _ = cached_glass(n_per_side=p.glass_n_per_side, seed=p.glass_seed, n_sph=p.n_sph,
                            kernel=p.kernel)
    n_hot = glass.n
    mass = HOT_DENSITY / n_hot
    centre = np.array(CENTRE)
    offset = glass.position - centre
    r = np.linalg.norm(offset, axis=1)
    radius = clump_radius(p)
    # the clump: the clump_particles glass particles nearest the centre, shrunk by chi^(-1/3)
    nearest = np.argsort(r)[:p.clump_particles]
    shrink = p.density_contrast ** (-1.0 / 3.0)
    clump = centre + offset[nearest] * shrink
    hot = glass.position[r >= radius]
    position = np.vstack([hot, clump])
    n = len(position)
    group = np.concatenate([np.full(len(hot), MEDIUM, np.int32),
                            np.full(len(clump), CLUMP, np.int32)])
    u = np.where(group == CLUMP, hot_internal_energy() / p.temperature_ratio,
                 hot_internal_energy())
    h = np.concatenate([glass.smoothing_length[r >= radius],
                        glass.smoothing_length[nearest] * shrink])
    particles = Particles(position, np.zeros((n, 3)), np.full(n, mass), u, smoothing_length=h,
                          group=group, group_names={MEDIUM: "medium", CLUMP: "clump"})
    return particles, Box((1.0, 1.0, 1.0)), DIMENSIONLESS


def physics(p):
    held = [ConstantVelocity(CLUMP, (0.0, 0.0, 0.0))] if p.hold else []
    return [hydro_spec(p, gamma=GAMMA), *held, Conservation(), GroupMotion(CLUMP, name="clump"),
            Samples((0.0,), name="initial")]


def reference(p, t):
    """The equilibrium: the clump at rest with its initial radius and density chi rho_h."""
    return {"radius": clump_radius(p), "density": p.density_contrast * HOT_DENSITY}


def _clump_geometry(particles):
    """(centre, distances of every particle from it, clump mask): centre of the clump's mass."""
    clump = particles.group == CLUMP
    centre = np.average(particles.position[clump], axis=0, weights=particles.mass[clump])
    d = particles.position - centre
    d -= np.round(d)  # unit periodic box: minimum image
    return centre, np.linalg.norm(d, axis=1), clump


def metrics(result, p):
    particles = result.particles
    motion = result.records["clump"]
    radius0 = clump_radius(p)
    _, r, clump = _clump_geometry(particles)
    mass = particles.mass
    r_half = motion["half_mass_radius"]
    (_, initial), = result.records["initial"]
    initial_clump = initial.group == CLUMP
    h_clump = float(np.median(initial.smoothing_length[initial_clump]))
    density_initial = float(np.median(initial.density[initial_clump]))
    inside = r < r_half[-1]
    hot_inside = float(mass[inside & ~clump].sum() / max(mass[inside].sum(), 1e-300))
    kept = float(mass[clump & (r < IDENTITY_RADIUS_FACTOR * radius0)].sum() / mass[clump].sum())
    speed = float(np.sqrt(np.einsum("ij,ij->i", particles.velocity, particles.velocity)).max())
    c_hot = np.sqrt(GAMMA * HOT_PRESSURE / HOT_DENSITY)
    density = float(np.median(particles.density[clump])) / density_initial
    crossings = result.time * cold_sound_speed(p) / radius0
    pressure_ratio = p.density_contrast / p.temperature_ratio
    rows = [
        checks.lower_bound(
            "run length in clump sound-crossing times", crossings, MINIMUM_CROSSINGS,
            "R0/c_cold", "a pressure error acts across the clump in one internal crossing; a "
                         "shorter run cannot show the clump holding"),
        checks.lower_bound(
            f"clump mass within {IDENTITY_RADIUS_FACTOR:g} R0 of its centre", kept,
            IDENTITY_MASS_FRACTION, "fraction", "the clump keeps its identity (its particles "
                                                "stay together)", expected=1.0),
        checks.upper_bound(
            "hot mass fraction inside the clump's half-mass radius", hot_inside,
            HOT_INSIDE_TOLERANCE, "fraction", "hot gas does not mix into the clump"),
        checks.upper_bound(
            "max particle speed / c_hot", speed / c_hot, MAX_SPEED_TOLERANCE_CH, "fraction",
            "no spurious blast: a static set-up drives no supersonic flow"),
    ]
    radius_change = float(np.max(np.abs(r_half - r_half[0]))) / h_clump
    radius_name = "max |r_half(t) - r_half(0)| in initial clump h"
    radius_why = (f"steady radius (h_c(0) = {h_clump:.3g}, r_half(0) = {r_half[0]:.3g}); "
                  f"P_clump/P_hot = {pressure_ratio:g}")
    density_name = "log2 of median clump density / its value at t = 0"
    rows.append(checks.info("median clump SPH density at t = 0 / (chi rho_h)",
                            density_initial / (p.density_contrast * HOT_DENSITY), "fraction",
                            "the kernel estimate of the set-up's density chi rho_h"))
    if np.isclose(pressure_ratio, 1.0):
        rows += [checks.upper_bound(radius_name, radius_change, RADIUS_CHANGE_TOLERANCE_H,
                                    "clump h", radius_why),
                 checks.absolute(density_name, float(np.log2(density)), 0.0,
                                 float(np.log2(DENSITY_FACTOR_TOLERANCE)), "log2",
                                 "the clump keeps its density, within a factor 2")]
    else:  # out of pressure equilibrium the clump must change; its radius and density are data
        rows += [checks.info(radius_name, radius_change, "clump h",
                             radius_why + ": not in equilibrium, so not judged"),
                 checks.info(density_name, float(np.log2(density)), "log2",
                             "not in pressure equilibrium, so not judged")]
    if not p.hold:
        momentum = np.abs((mass[:, None] * particles.velocity).sum(axis=0)).max()
        scale = float(np.sum(mass * np.sqrt(np.einsum("ij,ij->i", particles.velocity,
                                                       particles.velocity))))
        rows.append(checks.upper_bound(
            "net momentum / sum m|v|", momentum / max(scale, 1e-300), MOMENTUM_ROUND_OFF,
            "fraction", "antisymmetric pair forces: round-off only"))
    return rows


def figure(result, p, out_dir):
    import matplotlib.pyplot as plt

    from ..common.plotting import stamp_figure

    particles = result.particles
    _, r, clump = _clump_geometry(particles)
    motion = result.records["clump"]
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    radius0 = clump_radius(p)
    centre = np.array(CENTRE)
    near = np.abs(particles.position[:, 2] - centre[2]) < 2.0 * radius0
    for mask, colour, label in ((~clump & near, "tab:red", "hot"),
                                (clump & near, "tab:blue", "clump")):
        axes[0].scatter(particles.position[mask, 0], particles.position[mask, 1], s=3,
                        c=colour, label=label)
    axes[0].set(xlim=(0.5 - 4 * radius0, 0.5 + 4 * radius0),
                ylim=(0.5 - 4 * radius0, 0.5 + 4 * radius0), aspect="equal",
                title=f"slab |z - 0.5| < 2 R0 at t = {result.time:.3g}")
    axes[0].legend(fontsize=7)
    axes[1].plot(motion["time"], motion["half_mass_radius"] / radius0)
    axes[1].set(xlabel="t", ylabel="r_half / R0", title="clump half-mass radius")
    axes[2].semilogy(r / radius0, particles.density, ".", ms=2)
    axes[2].axhline(p.density_contrast * HOT_DENSITY, ls=":", c="k")
    axes[2].set(xlabel="r / R0", ylabel="SPH density", xlim=(0, 6),
                title=f"chi = {p.density_contrast:g}, tau = {p.temperature_ratio:g}"
                      + (", held" if p.hold else ""))
    stamp_figure(fig, result, physics(p))
    path = Path(out_dir) / "cold_clump.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def tier_markdown(summaries):
    """One line per case: what the clump did, from the stored rows."""
    columns = (("mass kept", "clump mass within"), ("hot inside", "hot mass fraction"),
               ("r_half change / h_c(0)", "max |r_half(t) - r_half(0)|"),
               ("log2 density / t=0", "log2 of median clump density"),
               ("max speed / c_hot", "max particle speed"),
               ("crossings", "run length in clump"))
    lines = ["| case | " + " | ".join(name for name, _ in columns) + " |",
             "|---|" + "---|" * len(columns)]
    for s in summaries:
        cells = []
        for _, start in columns:
            row = next((r for r in s["checks"] if r["check"].startswith(start)), None)
            if row is None or row["measured"] is None:
                cells.append("-")
            else:
                mark = {True: "", False: " **FAIL**", None: " (info)"}[row["passed"]]
                cells.append(f"{row['measured']:.3g}{mark}")
        if "breakdown" in s:
            cells = [f"stopped: {s['breakdown']['message']}"] + [""] * (len(columns) - 1)
        lines.append(f"| {s['case']} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


TIERS = {
    "quick": {}, "full": {},
    "stress": {
        "chi=1e3 tau=1e3": {"density_contrast": 1e3, "temperature_ratio": 1e3},
        "chi=1e4 tau=1e4": {"density_contrast": 1e4, "temperature_ratio": 1e4},
        "chi=1e4 tau=1e4 held": {"density_contrast": 1e4, "temperature_ratio": 1e4,
                                 "hold": True},
        # the wording: contrast 1e3 at temperature ratio 1e4, a clump at a tenth of
        # the ambient pressure, squeezed by it
        "chi=1e3 tau=1e4 (P 0.1)": {"density_contrast": 1e3, "temperature_ratio": 1e4},
    },
}
