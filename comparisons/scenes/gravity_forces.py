"""Scene ``gravity_forces``: isolated gravity of a Plummer and a Hernquist sphere against REBOUND.

Issue 4, "forces vs REBOUND". N equal-mass particles drawn from a Plummer (1911) sphere,
M(<r)/M = r^3/(r^2+a^2)^(3/2), or a cuspy Hernquist (1990) sphere, M(<r)/M = r^2/(r+a)^2, in
Henon units (G = M = 1, E = -1/4 for the untruncated model: a = 3 pi/16 and 1/3), with Plummer
softening a = -G m r/(r^2+eps^2)^(3/2). One force evaluation, no time integration: ``physics`` is
the direct solver under test, run() evaluates it once on the initial particles and stops
(``n_steps = 0``; t_end = 0 alone is refused by run(), whose first step would have dt = 0).

Judged against REBOUND's ``gravity = "basic"`` pair sum (reference.rebound_adapter), which has the
same pair law, so the only difference left is the order of summation:
- direct: max over particles of |a - a_REBOUND| / |a_REBOUND| <= 1e-12;
- direct: |sum_i m_i a_i| below 1e-10 of the mean particle force m |a| (momentum conservation);
- tree (Barnes-Hut octree with quadrupoles): median and 99th-percentile relative error for
  opening angles 0.3..1.0 (info rows), and at the default opening angle the checks
  median <= 1e-3 and 99th percentile <= 1e-2.
"""

import inspect
from dataclasses import dataclass

import numpy as np

from reference.rebound_adapter import rebound_accelerations
from spf.particles import PARTICLE_TYPE_COLLISIONLESS, Box, Particles
from spf.physics import Gravity
from spf.snapshot import git_revision
from spf.units import DIMENSIONLESS

from ..common import checks
from ..common.cost import Cost
from ..common.parameters import parameter

NAME = "gravity_forces"
DESCRIPTION = ("one force evaluation of a Plummer or Hernquist sphere (Plummer softening): direct "
               "and tree solvers against REBOUND basic gravity")

MODELS = ("plummer", "hernquist")
PLUMMER_SCALE = 3.0 * np.pi / 16.0  # Henon units: E = -3 pi G M^2/(64 a) = -1/4
HERNQUIST_SCALE = 1.0 / 3.0  # Henon units: E = -G M^2/(12 a) = -1/4
# The outer 1 % of the mass (beyond 12 a for Plummer, 200 a for Hernquist) is left out: it would
# only stretch the tree's root cell and send a few particles on orbits far outside the system.
MASS_TRUNCATION = 0.99
# A third of the mean interparticle spacing inside a 1000-particle Plummer sphere's half-mass
# radius ((4 pi r_h^3/3 / 500)^(1/3) = 0.156 at r_h = 0.769): close pairs are softened, the
# mean field is not.
PLUMMER_SOFTENING = 0.05
# Aarseth, Henon & Wielen (1974): rejection bound of g(q) = q^2 (1-q^2)^(7/2), whose maximum
# is 0.092 at q^2 = 2/9.
VELOCITY_REJECTION_BOUND = 0.1

# Same pair law as REBOUND's basic gravity, only the order of summation differs: each particle's
# sum of N terms is rounded to ~1e-16 sqrt(N) of its largest terms, 1e-12 leaves room for
# particles near the centre whose net force is a cancellation of large pair terms.
REBOUND_RELATIVE_TOLERANCE = 1e-12
# Every pair enters twice with opposite signs; what remains of sum m a is rounding, ~1e-16 sqrt(N)
# of a particle's force per particle, ~1e-13 of one particle's force for N = 1e4.
NET_FORCE_TOLERANCE = 1e-10
# Issue 4's accuracy targets for the tree at its default opening angle.
TREE_MEDIAN_TOLERANCE = 1e-3
TREE_P99_TOLERANCE = 1e-2


def default_theta():
    """The tree's default opening angle, read from spf.gravity so the checks follow the solver."""
    from spf.gravity import accelerations

    return float(inspect.signature(accelerations).parameters["theta"].default)


@dataclass(frozen=True)
class Params:
    model: str = parameter("plummer", "density profile of the sphere", choices=MODELS)
    n_particles: int = parameter(1000, "particles", units="particles", minimum=2)
    softening: float = parameter(PLUMMER_SOFTENING, "Plummer softening length eps",
                                 units="Henon length", minimum=0.0)
    seed: int = parameter(1, "random seed of the sphere", minimum=0)
    thetas: tuple = parameter((0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0),
                              "tree opening angles reported", above=0.0)
    t_end: float = parameter(0.0, "end time: a force comparison has no time integration",
                             units="Henon time", minimum=0.0, maximum=0.0)
    output_times: tuple = parameter((), "extra snapshot times (none: no time integration)",
                                    units="Henon time", minimum=0.0, maximum=0.0)

    def __post_init__(self):
        if self.model not in MODELS:
            raise ValueError(f"unknown model {self.model!r}; valid: {', '.join(MODELS)}")
        if not self.n_particles >= 2:
            raise ValueError(f"n_particles must be >= 2, got {self.n_particles!r}")


def discussion(summaries, rows):
    """Report prose, every number taken from the rows."""
    from ..harness.claims import select

    direct = [r["measured"] for r in select(rows, check="direct vs REBOUND: max relative force "
                                                         "error")]
    if not direct:
        return ""
    text = [f"The direct solver and REBOUND's basic gravity evaluate the same Plummer pair law: "
            f"their largest per-particle difference is {max(direct):.1e} of the force over "
            f"{len(direct)} spheres, rounding, since only the order of summation differs. The "
            "tree's error is its multipole truncation:"]
    for case in dict.fromkeys(r["case"] for r in rows):
        medians = {r["check"]: r["measured"] for r in select(rows, case=case)
                   if r["check"].startswith("tree theta = ") and "median" in r["check"]}
        if medians:
            values = sorted((float(k.split("= ")[1].split(":")[0]), v)
                            for k, v in medians.items())
            text.append(f"in {case} the median error grows from {values[0][1]:.1e} at theta = "
                        f"{values[0][0]:g} to {values[-1][1]:.1e} at theta = {values[-1][0]:g};")
    text.append("the default opening angle is judged against the accuracy targets (median 1e-3, "
                "99th percentile 1e-2), and the cuspy Hernquist sphere tests the opening "
                "criterion against a strong density contrast.")
    return " ".join(text)


def claims(summaries, rows):
    from ..harness.claims import VERIFICATION, figure_of, from_rows, select

    direct = (select(rows, check="direct vs REBOUND: max relative force error")
              + select(rows, check="direct: |net force| / mean particle force"))
    tree = [r for r in rows if r["check"].startswith("tree (default theta") and r["kind"] != "info"]
    figure, caption = figure_of(summaries, summaries[0]["case"]) if summaries else (None, "")
    out = []
    if direct:
        worst = max(r["measured"] for r in direct if "REBOUND" in r["check"])
        out.append(from_rows(VERIFICATION, "Gravity: direct summation equals REBOUND's", direct,
                             NAME, reference=f"per-particle force difference <= "
                                             f"{REBOUND_RELATIVE_TOLERANCE:g}",
                             measured=f"{worst:.1e}"))
    if tree:
        medians = [r["measured"] for r in tree if "median" in r["check"]]
        out.append(from_rows(VERIFICATION, "Gravity: tree forces within the targets", tree, NAME,
                             reference=f"median <= {TREE_MEDIAN_TOLERANCE:g}, 99th percentile "
                                       f"<= {TREE_P99_TOLERANCE:g} against REBOUND",
                             measured=f"median {max(medians):.1e} (worst sphere)",
                             figure=figure, caption=caption))
    return out



TIERS = {
    "quick": {"plummer_1000": {}, "hernquist_1000": {"model": "hernquist"}},
    "full": {"plummer_1000": {}, "plummer_10000": {"n_particles": 10_000},
             "hernquist_1000": {"model": "hernquist"},
             "hernquist_10000": {"model": "hernquist", "n_particles": 10_000}},
}


def _isotropic(rng, n):
    direction = rng.standard_normal((n, 3))
    return direction / np.linalg.norm(direction, axis=1)[:, None]


def sphere(model, n, seed, velocities=False):
    """Positions, velocities and masses of an n-particle sphere, centre of mass at rest at 0.

    Radii invert M(<r) for a uniform mass fraction below MASS_TRUNCATION. Plummer velocities
    (``velocities=True``) follow its isotropic distribution function, f(E) ~ (-E)^(7/2): the speed
    is q v_esc(r), v_esc = sqrt(2 G M / sqrt(r^2+a^2)), with q drawn from q^2 (1-q^2)^(7/2) by
    rejection (Aarseth, Henon & Wielen 1974, A&A 37, 183). Hernquist spheres are positions only.
    """
    rng = np.random.default_rng(seed)
    fraction = rng.uniform(0.0, MASS_TRUNCATION, n)
    if model == "plummer":
        radius = PLUMMER_SCALE / np.sqrt(fraction ** (-2.0 / 3.0) - 1.0)
    elif model == "hernquist":
        root = np.sqrt(fraction)
        radius = HERNQUIST_SCALE * root / (1.0 - root)
    else:
        raise ValueError(f"unknown model {model!r}; valid: {', '.join(MODELS)}")
    position = radius[:, None] * _isotropic(rng, n)
    velocity = np.zeros((n, 3))
    if velocities:
        if model != "plummer":
            raise ValueError("velocities are drawn for the Plummer sphere only")
        q = np.empty(0)
        while q.size < n:
            x, y = rng.random((2, 2 * (n - q.size)))
            q = np.concatenate([q, x[VELOCITY_REJECTION_BOUND * y < x * x * (1 - x * x) ** 3.5]])
        escape = np.sqrt(2.0 / np.sqrt(radius ** 2 + PLUMMER_SCALE ** 2))
        velocity = (q[:n] * escape)[:, None] * _isotropic(rng, n)
    mass = np.full(n, 1.0 / n)
    position -= position.mean(axis=0)
    velocity -= velocity.mean(axis=0)
    return np.ascontiguousarray(position), np.ascontiguousarray(velocity), mass


def cost(p):
    """One force evaluation (no step): spf's direct sum and REBOUND's, N^2 pairs each."""
    return Cost(p.n_particles, 0, pairs_per_step=2.0 * p.n_particles ** 2)


def box(p):
    return Box(None, periodic=False)


def initial_conditions(p):
    position, velocity, mass = sphere(p.model, p.n_particles, p.seed)
    particles = Particles(position, velocity, mass, np.zeros(p.n_particles),
                          particle_type=np.full(p.n_particles, PARTICLE_TYPE_COLLISIONLESS))
    return particles, box(p), DIMENSIONLESS


def physics(p):
    return [Gravity(softening=p.softening, method="direct", softening_kernel="plummer")]


def run_options(p):
    return {"n_steps": 0}  # one force evaluation on the initial particles, no step


def reference(p, t):
    particles, _, _ = initial_conditions(p)
    return {"acceleration": rebound_accelerations(particles.position, particles.mass, p.softening)}


def relative_errors(acceleration, acceleration_reference):
    return (np.linalg.norm(acceleration - acceleration_reference, axis=1)
            / np.linalg.norm(acceleration_reference, axis=1))


_CACHE = {}


def measure(result, p):
    """Accelerations of direct and tree (each theta) on the run's particles, with REBOUND's."""
    key = (id(result), p)
    if _CACHE.get("key") != key:
        from spf.gravity import accelerations

        particles = result.particles
        position, mass = particles.position, particles.mass
        rebound = rebound_accelerations(position, mass, p.softening)
        direct = accelerations(position, mass, p.softening, method="direct")
        thetas = sorted(set(p.thetas) | {default_theta()})
        tree = {theta: relative_errors(accelerations(position, mass, p.softening, method="tree",
                                                     theta=theta), rebound)
                for theta in thetas}
        _CACHE.clear()
        _CACHE.update(key=key, result=result, value={
            "direct": relative_errors(direct, rebound),
            "net_force": float(np.linalg.norm((mass[:, None] * direct).sum(axis=0))),
            "mean_force": float(np.mean(mass * np.linalg.norm(direct, axis=1))),
            "tree": tree})
    return _CACHE["value"]


def metrics(result, p):
    m = measure(result, p)
    rows = [
        checks.upper_bound("direct vs REBOUND: max relative force error", m["direct"].max(),
                           REBOUND_RELATIVE_TOLERANCE, "fraction",
                           "REBOUND basic, same Plummer pair law (target <= 1e-12)"),
        checks.upper_bound("direct: |net force| / mean particle force",
                           m["net_force"] / m["mean_force"], NET_FORCE_TOLERANCE, "fraction",
                           "momentum conservation: pairs cancel (target < 1e-10)"),
    ]
    for theta in sorted(p.thetas):
        errors = m["tree"][theta]
        rows += [checks.info(f"tree theta = {theta:g}: median relative error",
                             np.median(errors), "fraction", "REBOUND basic"),
                 checks.info(f"tree theta = {theta:g}: 99th percentile relative error",
                             np.percentile(errors, 99), "fraction", "REBOUND basic")]
    theta = default_theta()
    errors = m["tree"][theta]
    rows += [
        checks.upper_bound(f"tree (default theta = {theta:g}): median relative error",
                           np.median(errors), TREE_MEDIAN_TOLERANCE, "fraction",
                           "REBOUND basic (target <= 1e-3)"),
        checks.upper_bound(f"tree (default theta = {theta:g}): 99th percentile "
                           "relative error", np.percentile(errors, 99), TREE_P99_TOLERANCE,
                           "fraction", "REBOUND basic (target <= 1e-2)"),
    ]
    return rows


def stamp(fig, parts):
    """Provenance line on a figure: spf's git revision, then the run's solver settings."""
    fig.text(0.01, 0.005, " | ".join([f"spf {git_revision()}", *parts]), fontsize=7,
             color="0.35", ha="left", va="bottom")
    fig.tight_layout(rect=(0, 0.04, 1, 1))


def figure(result, p, out_dir):
    import matplotlib.pyplot as plt
    import rebound

    m = measure(result, p)
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2))
    floor = 1e-17  # errors that are exactly 0 are drawn at the left edge
    thetas = sorted(m["tree"])
    default = default_theta()
    colours = plt.cm.viridis(np.linspace(0.0, 0.9, len(thetas)))
    for theta, colour in zip(thetas, colours):
        errors = np.sort(np.maximum(m["tree"][theta], floor))
        left.plot(errors, np.arange(1, errors.size + 1) / errors.size, color=colour,
                  lw=2.0 if theta == default else 1.0,
                  label=f"tree theta {theta:g}" + (" (default)" if theta == default else ""))
    errors = np.sort(np.maximum(m["direct"], floor))
    left.plot(errors, np.arange(1, errors.size + 1) / errors.size, color="k", ls="--",
              label="direct")
    left.axvline(REBOUND_RELATIVE_TOLERANCE, color="k", ls=":", lw=0.8)
    left.set(xscale="log", xlabel="|a - a_REBOUND| / |a_REBOUND|", ylabel="fraction of particles",
             title=f"{p.model} sphere, N = {result.particles.n}: force error CDF")
    left.legend(fontsize=7, loc="lower right")
    medians = [np.median(m["tree"][t]) for t in thetas]
    p99 = [np.percentile(m["tree"][t], 99) for t in thetas]
    right.plot(thetas, medians, "o-", label="median")
    right.plot(thetas, p99, "s-", label="99th percentile")
    right.axhline(TREE_MEDIAN_TOLERANCE, color="C0", ls=":", label="median ceiling (default theta)")
    right.axhline(TREE_P99_TOLERANCE, color="C1", ls=":", label="p99 ceiling (default theta)")
    right.axvline(default, color="0.5", lw=0.8)
    right.set(yscale="log", xlabel="opening angle theta", ylabel="relative force error",
              title="tree error vs opening angle")
    right.legend(fontsize=7)
    stamp(fig, [f"{p.model} N = {result.particles.n} seed {p.seed}",
                f"Plummer softening eps = {p.softening:g}", "direct and tree (quadrupole)",
                f"vs REBOUND {rebound.__version__} basic"])
    path = f"{out_dir}/gravity_forces.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
