"""Scene ``gravity_periodic``: P3M gravity in a periodic box against Ewald summation.

Issue 4, "periodic forces vs Ewald". N equal point masses (G = 1, total mass 1) in a periodic unit
cube, either uniform at random or clustered (half uniform, half in five Plummer clumps of scale
radius 0.02 L, 1.3 mesh cells at the default mesh), the mean density removed. One force
evaluation, no time integration (run() evaluates the P3M term once and stops, ``n_steps = 0``).

Judged against reference.ewald (exact to rounding for point masses): at spf's default P3M
settings (read from spf.gravity.periodic.p3m_solver) the rms relative force error <= 1e-3 and the
99th percentile <= 1e-2 (issue 4). The error against mesh size and split radius (each varied
about the default, the other held) is reported as info rows when the case asks for a ladder.

Point masses, because the Ewald reference is for point masses. The softening does not enter
this comparison: P3M applies it in the pair part only, exactly within r_cut for the spline
(spf.gravity.periodic), so the approximation being judged, mesh plus split, is the same.
"""

import inspect
from dataclasses import dataclass

import numpy as np

from reference.ewald import ewald_accelerations
from spf.particles import PARTICLE_TYPE_COLLISIONLESS, Box, Particles
from spf.physics import Gravity
from spf.units import DIMENSIONLESS

from ..common import checks
from ..common.cost import Cost
from ..common.parameters import parameter
from .gravity_forces import PLUMMER_SCALE, relative_errors, sphere, stamp

NAME = "gravity_periodic"
DESCRIPTION = ("one P3M force evaluation of random or clustered point masses in a periodic box "
               "against Ewald summation, with the error vs mesh size and split radius")

DISTRIBUTIONS = ("random", "clustered")
BOX = 1.0
CLUMPS = 5  # clustered: this many Plummer clumps hold half the particles
# Clump scale radius: comparable to the default split radius r_s = 1.25 H = 0.0195 L, so a
# clump's internal forces are shared between the pair sum and the mesh, where P3M is weakest.
CLUMP_SCALE = 0.02

# Issue 4's accuracy targets for the periodic solver at its default settings.
PERIODIC_RMS_TOLERANCE = 1e-3
PERIODIC_P99_TOLERANCE = 1e-2


def p3m_defaults():
    """spf's default P3M options (n_mesh, split_cells, cutoff_splits, interlace), read from the
    solver's signature so the checks follow it."""
    from spf.gravity.periodic import p3m_solver

    return {name: parameter.default
            for name, parameter in inspect.signature(p3m_solver).parameters.items()
            if parameter.default is not inspect.Parameter.empty}


@dataclass(frozen=True)
class Params:
    distribution: str = parameter("random", "particle distribution", choices=DISTRIBUTIONS)
    n_particles: int = parameter(1000, "particles", units="particles", minimum=2)
    seed: int = parameter(3, "random seed of the positions", minimum=0)
    # the P3M mesh needs at least 8 cells per side (spf.gravity.periodic)
    mesh_ladder: tuple = parameter((), "n_mesh values to report (split radius held at its "
                                   "default)", units="cells per side", minimum=8)
    split_ladder: tuple = parameter((), "split_cells values to report (mesh held at its "
                                    "default)", units="mesh cells", above=0.0)
    t_end: float = parameter(0.0, "end time: a force comparison has no time integration",
                             units="code time", minimum=0.0, maximum=0.0)
    output_times: tuple = parameter((), "extra snapshot times (none: no time integration)",
                                    units="code time", minimum=0.0, maximum=0.0)

    def __post_init__(self):
        if self.distribution not in DISTRIBUTIONS:
            raise ValueError(f"unknown distribution {self.distribution!r}; "
                             f"valid: {', '.join(DISTRIBUTIONS)}")
        if not self.n_particles >= 2 * CLUMPS:
            raise ValueError(f"n_particles must be >= {2 * CLUMPS}, got {self.n_particles!r}")


def discussion(summaries, rows):
    """Report prose, every number taken from the rows."""
    from ..harness.claims import select

    judged = [r for r in rows if r["kind"] != "info" and "rms" in r["check"]]
    if not judged:
        return ""
    by_case = {r["case"]: r["measured"] for r in judged}
    text = ("P3M splits each pair force at the Gaussian scale r_s: the exact erfc pair sum out "
            "to r_cut and a TSC mesh for the rest. Its error lives where the mesh carries a part "
            "of the force it cannot resolve, near r ~ r_s, and in the erfc tail dropped at "
            "r_cut. At the defaults the rms relative error against the Ewald sum is "
            + ", ".join(f"{v:.1e} ({c})" for c, v in by_case.items()) + ".")
    split = [r for r in rows if r["check"].startswith("r_s = ") and "rms" in r["check"]]
    if split:
        first, last = split[0], split[-1]
        text += (f" Along the split ladder it goes from {first['measured']:.1e} "
                 f"({first['check'].split(':')[0]}) to {last['measured']:.1e} "
                 f"({last['check'].split(':')[0]}) in {first['case']}.")
    return text


def claims(summaries, rows):
    from ..harness.claims import VERIFICATION, figure_of, from_rows

    judged = [r for r in rows if r["kind"] != "info"]
    if not judged:
        return []
    rms = max(r["measured"] for r in judged if "rms" in r["check"])
    figure, caption = figure_of(summaries, summaries[0]["case"])
    return [from_rows(VERIFICATION, "Gravity: periodic P3M forces against the Ewald sum", judged,
                      NAME, reference=f"rms <= {PERIODIC_RMS_TOLERANCE:g}, 99th percentile <= "
                                      f"{PERIODIC_P99_TOLERANCE:g} against the Ewald sum",
                      measured=f"rms {rms:.1e} (worst distribution)", figure=figure,
                      caption=caption)]



LADDERS = {"mesh_ladder": (32, 64, 128), "split_ladder": (1.0, 1.25, 1.5, 2.0)}
TIERS = {
    "quick": {"random_500": {"n_particles": 500},
              "clustered_500": {"distribution": "clustered", "n_particles": 500}},
    "full": {"random_1000": {**LADDERS},
             "clustered_1000": {"distribution": "clustered", **LADDERS}},
}


def positions(p):
    rng = np.random.default_rng(p.seed)
    n = p.n_particles
    if p.distribution == "random":
        return rng.uniform(0.0, BOX, (n, 3))
    parts = [rng.uniform(0.0, BOX, (n - CLUMPS * (n // (2 * CLUMPS)), 3))]
    for k, centre in enumerate(rng.uniform(0.0, BOX, (CLUMPS, 3))):
        clump, _, _ = sphere("plummer", n // (2 * CLUMPS), p.seed + 1 + k)
        parts.append(centre + clump * (CLUMP_SCALE * BOX / PLUMMER_SCALE))
    return np.mod(np.concatenate(parts), BOX)


def initial_conditions(p):
    position = positions(p)
    n = len(position)
    particles = Particles(position, np.zeros((n, 3)), np.full(n, 1.0 / n), np.zeros(n),
                          particle_type=np.full(n, PARTICLE_TYPE_COLLISIONLESS))
    return particles, box(p), DIMENSIONLESS


def cost(p):
    """One P3M force evaluation (no step) and the Ewald reference, ~N^2 pairs."""
    return Cost(p.n_particles, 0, pairs_per_step=2.0 * p.n_particles ** 2)


def box(p):
    return Box((BOX, BOX, BOX))


def physics(p):
    return [Gravity(softening=0.0, method="p3m", softening_kernel="plummer")]


def run_options(p):
    return {"n_steps": 0}  # one force evaluation on the initial particles, no step


def reference(p, t):
    particles, _, _ = initial_conditions(p)
    return {"acceleration": ewald_accelerations(particles.position, particles.mass, BOX)}


def error_summary(errors):
    return float(np.sqrt(np.mean(errors ** 2))), float(np.percentile(errors, 99))


_CACHE = {}


def measure(result, p):
    """Relative P3M errors against Ewald at the defaults and along the ladders."""
    key = (id(result), p)
    if _CACHE.get("key") != key:
        from spf.gravity import accelerations

        position, mass = result.particles.position, result.particles.mass
        ewald = ewald_accelerations(position, mass, BOX)

        def errors(**options):
            return relative_errors(accelerations(position, mass, 0.0, method="p3m", box=BOX,
                                                 **options), ewald)

        _CACHE.clear()
        _CACHE.update(key=key, result=result, value={
            "default": errors(),
            "mesh": {n: errors(n_mesh=int(n)) for n in p.mesh_ladder},
            "split": {s: errors(split_cells=float(s)) for s in p.split_ladder}})
    return _CACHE["value"]


def metrics(result, p):
    m = measure(result, p)
    defaults = p3m_defaults()
    rms, p99 = error_summary(m["default"])
    label = (f"P3M defaults (n_mesh {defaults['n_mesh']}, r_s {defaults['split_cells']:g} H, "
             f"r_cut {defaults['cutoff_splits']:g} r_s, interlace {defaults['interlace']})")
    rows = [
        checks.upper_bound(f"{label}: rms relative force error", rms, PERIODIC_RMS_TOLERANCE,
                           "fraction", "reference.ewald (target: rms <= 1e-3)"),
        checks.upper_bound(f"{label}: 99th percentile relative force error", p99,
                           PERIODIC_P99_TOLERANCE, "fraction",
                           "reference.ewald (target: 99th percentile <= 1e-2)"),
    ]
    for name, ladder, unit in (("n_mesh", m["mesh"], ""), ("r_s", m["split"], " H")):
        for value, errors in ladder.items():
            rms, p99 = error_summary(errors)
            rows += [checks.info(f"{name} = {value:g}{unit}: rms relative force error", rms,
                                 "fraction", "reference.ewald; other settings at defaults"),
                     checks.info(f"{name} = {value:g}{unit}: 99th percentile relative force error",
                                 p99, "fraction", "reference.ewald; other settings at defaults")]
    return rows


def figure(result, p, out_dir):
    import matplotlib.pyplot as plt

    m = measure(result, p)
    defaults = p3m_defaults()
    ladders = [(name, ladder, title) for name, ladder, title in (
        ("n_mesh", m["mesh"], f"error vs n_mesh at r_s = {defaults['split_cells']:g} H"),
        ("split radius r_s / H", m["split"], f"error vs r_s at n_mesh {defaults['n_mesh']}"))
        if ladder]
    fig, axes = plt.subplots(1, 1 + len(ladders), figsize=(4.6 * (1 + len(ladders)), 4.2),
                             squeeze=False)
    axes = axes[0]
    curves = {"defaults": m["default"],
              **{f"n_mesh {n:g}": e for n, e in m["mesh"].items() if n != defaults["n_mesh"]},
              **{f"r_s {s:g} H": e for s, e in m["split"].items()
                 if s != defaults["split_cells"]}}
    for k, (label, errors) in enumerate(curves.items()):
        errors = np.sort(errors)
        axes[0].plot(errors, np.arange(1, errors.size + 1) / errors.size, label=label,
                     lw=2.0 if k == 0 else 1.0, color="k" if k == 0 else f"C{k}")
    for ceiling, style in ((PERIODIC_RMS_TOLERANCE, ":"), (PERIODIC_P99_TOLERANCE, "--")):
        axes[0].axvline(ceiling, color="0.4", ls=style, lw=0.8)
    axes[0].set(xscale="log", xlabel="|a_P3M - a_Ewald| / |a_Ewald|",
                ylabel="fraction of particles",
                title=f"{p.distribution}, N = {result.particles.n}: error CDF")
    axes[0].legend(fontsize=7)
    for ax, (name, ladder, title) in zip(axes[1:], ladders):
        values = sorted(ladder)
        summaries = np.array([error_summary(ladder[v]) for v in values])
        ax.plot(values, summaries[:, 0], "o-", label="rms")
        ax.plot(values, summaries[:, 1], "s-", label="99th percentile")
        ax.axhline(PERIODIC_RMS_TOLERANCE, color="C0", ls=":", lw=0.8, label="rms ceiling")
        ax.axhline(PERIODIC_P99_TOLERANCE, color="C1", ls=":", lw=0.8, label="p99 ceiling")
        ax.set(yscale="log", xlabel=name, ylabel="relative force error",
               title=title)
        if name == "n_mesh":
            ax.set_xscale("log", base=2)
        ax.legend(fontsize=7)
    stamp(fig, [f"{p.distribution} N = {result.particles.n} seed {p.seed}", "point masses",
                "P3M defaults: " + ", ".join(f"{k} {v}" for k, v in defaults.items()),
                "vs reference.ewald"])
    path = f"{out_dir}/gravity_periodic.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
