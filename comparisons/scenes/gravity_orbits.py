"""Scene ``gravity_orbits``: a Plummer sphere integrated by spf and by REBOUND's leapfrog.

Issue 4, "orbits vs REBOUND". The 1000-particle Plummer sphere of ``gravity_forces`` (Henon units,
G = M = 1, crossing time t_cr = 2 sqrt(2); Plummer softening eps = 0.05), with velocities from its
distribution function, is integrated for a few crossing times with the same fixed step
dt = 1/128 (~t_cr/360, 7x below spf's own acceleration criterion 0.25 sqrt(eps/|a|_max)), by
spf.integrator.run with only the Gravity term (direct summation; dt_max sets every step) and by
REBOUND's ``leapfrog`` with ``gravity = "basic"`` (reference.rebound_adapter). dt is a power of
two, so t = k dt is exact and no output time shortens a step.

The two leapfrogs differ. spf kicks, drifts, kicks (KDK); REBOUND drifts, kicks, drifts (DKD,
integrator_leapfrog.c, order 2). From the same (x0, v0) they part at O(dt^3) per step, O(dt^2)
after a while, and chaos amplifies that. Both are the same map (x, v) -> (x + dt v, v + dt a(x + dt
v)) seen at different half steps: spf's (x_k, v_{k+1/2}) and REBOUND's (X_{k-1/2}, V_k). So
REBOUND is also run from the conjugate start X0 = x0 + (dt/2) v_1/2, V0 = v_1/2, v_1/2 = v0 +
(dt/2) a(x0) (a from REBOUND itself), after which X_{k-1/2} = X_k - (dt/2) V_k must equal spf's
x_k up to rounding, grown by the system's chaos. Checks:
- softened total energy (reference.rebound_adapter.softened_total_energy) conserved to 1e-4 by
  spf and by REBOUND from the same start (issue 4);
- the rms |x_spf - x_REBOUND| (conjugate start) stays below the round-off envelope
  eps_mach exp(lambda t)/(lambda dt) at every sampled time (see LYAPUNOV_RATE);
- every step was exactly dt.
The rms difference at each crossing time, from both starts, and the growth rates fitted to
ln(difference) over the second half of the run are info rows.
"""

import math
from dataclasses import dataclass

import numpy as np

from reference.rebound_adapter import (make_simulation, read_state, rebound_accelerations,
                                       softened_total_energy)
from spf.particles import PARTICLE_TYPE_COLLISIONLESS, Box, Particles
from spf.physics import Gravity, Samples
from spf.units import DIMENSIONLESS

from ..common import checks
from ..common.cost import Cost
from ..common.parameters import parameter
from .gravity_forces import PLUMMER_SOFTENING, sphere, stamp

NAME = "gravity_orbits"
DESCRIPTION = ("a 1000-particle Plummer sphere for a few crossing times, spf KDK vs REBOUND "
               "leapfrog at the same fixed step: energy and trajectories")

CROSSING_TIME = 2.0 * math.sqrt(2.0)  # Henon units: t_cr = G M^(5/2) / (-2E)^(3/2), E = -1/4

# Issue 4: softened total energy conserved to 1e-4 over the run, by both codes.
ENERGY_TOLERANCE = 1e-4
# Largest Lyapunov rate of this sphere, per Henon time unit (e-folding ~0.85 t_cr), measured:
# twin spf runs whose positions differ by 1e-14 (random, per coordinate) separate as exp(lambda t)
# with lambda = 0.405, 0.41, 0.42 (seeds 1, 2, 3; fitted over t = 10..17, ~5 e-folds); the full
# tier's spf-vs-REBOUND differences grow at 0.41, 0.43 (conjugate start) and 0.44, 0.45 (same
# start) over t = 8.5..17, seeds 1, 2. 0.5 lies above all of them. It holds for N = 1000,
# eps = 0.05 (softening tames close encounters, the main source of chaos): re-measure if they
# change.
LYAPUNOV_RATE = 0.5
# Round-off envelope: each step rounds positions of order 1 by ~eps_mach in either code; a
# difference seeded at step k has grown by exp(lambda (t - t_k)) at t, so even if every step's
# rounding pushed the same way, sum_k eps exp(lambda (t - t_k)) <= eps exp(lambda t)/(lambda dt).
# (Rounding of random sign gives eps exp(lambda t)/sqrt(2 lambda dt), 20x less: the seed-1 run
# measures 1.1e-15 exp(0.41 t), against 2.7e-15 exp(0.41 t) so predicted at lambda = 0.41.)
MACHINE_EPSILON = float(np.finfo(np.float64).eps)


@dataclass(frozen=True)
class Params:
    n_particles: int = parameter(1000, "particles of the Plummer sphere", units="particles",
                                 minimum=2)
    seed: int = parameter(1, "random seed of the sphere", minimum=0)
    softening: float = parameter(PLUMMER_SOFTENING, "Plummer softening length eps",
                                 units="Henon length", minimum=0.0)
    # a power of two keeps t = k dt exact
    dt: float = parameter(1.0 / 128.0, "fixed time step", units="Henon time", above=0.0)
    crossing_times: float = parameter(3.0, "run length (rounded up to whole steps)",
                                      units="crossing times", above=0.0)
    samples_per_crossing: int = parameter(4, "states compared (energy and positions) per "
                                          "crossing time", minimum=1)
    output_times: tuple = parameter((), "extra snapshot times", units="Henon time", minimum=0.0)

    def __post_init__(self):
        if not self.dt > 0.0:
            raise ValueError(f"dt must be > 0, got {self.dt!r}")
        if not self.crossing_times > 0.0:
            raise ValueError(f"crossing_times must be > 0, got {self.crossing_times!r}")
        if not self.samples_per_crossing >= 1:
            raise ValueError("samples_per_crossing must be >= 1, "
                             f"got {self.samples_per_crossing!r}")

    @property
    def n_steps(self):
        return int(math.ceil(self.crossing_times * CROSSING_TIME / self.dt - 1e-9))

    @property
    def t_end(self):
        return self.n_steps * self.dt

    @property
    def sample_steps(self):
        n = int(math.ceil(self.crossing_times * self.samples_per_crossing))
        return tuple(sorted({int(round(k * self.n_steps / n)) for k in range(n + 1)}))


def discussion(summaries, rows):
    """Report prose, every number taken from the rows."""
    from ..harness.claims import select

    parts = []
    for s in summaries:
        case = s["case"]
        same = [r for r in select(rows, case=case) if r["check"].endswith(", same start")
                and r["check"].startswith("t = ")]
        conjugate = [r for r in select(rows, case=case)
                     if r["check"].endswith(", conjugate start") and r["check"].startswith("t = ")]
        growth = select(rows, case=case, check="growth rate of rms|x_spf - x_REBOUND|, same "
                                                "start")
        energy = select(rows, case=case, check="spf: max |E(t)/E(0) - 1|")
        if not (same and conjugate):
            continue
        gap = np.log10(same[-1]["measured"] / conjugate[-1]["measured"])
        text = (f"In {case}, started from the same state, spf's kick-drift-kick and REBOUND's "
                f"drift-kick-drift leapfrog are {same[-1]['measured']:.1e} apart at the end "
                f"({same[-1]['check'].split(':')[0]})")
        if growth and growth[0]["measured"] > 0:
            text += (f", the difference growing by e every {1.0 / growth[0]['measured']:.2g} "
                     "Henon times through the system's chaos")
        text += (f"; started half a step apart, the same discrete map, they differ by "
                 f"{conjugate[-1]['measured']:.1e}, {gap:.0f} orders of magnitude less, and stay "
                 "under the envelope of one rounding per step grown at the measured Lyapunov "
                 "rate.")
        if energy:
            text += f" spf conserves the softened energy to {energy[0]['measured']:.1e}."
        parts.append(text)
    return "\n\n".join(parts)


def claims(summaries, rows):
    from ..harness.claims import VERIFICATION, figure_of, from_rows

    judged = [r for r in rows if r["kind"] != "info"]
    if not judged:
        return []
    figure, caption = figure_of(summaries, summaries[0]["case"])
    envelope = max(r["measured"] for r in judged if "envelope" in r["check"])
    return [from_rows(VERIFICATION, "Gravity: orbits agree with REBOUND's leapfrog", judged, NAME,
                      reference="within the round-off envelope; energy <= "
                                f"{ENERGY_TOLERANCE:g}",
                      measured=f"{envelope:.2g} of the envelope", figure=figure,
                      caption=caption)]



TIERS = {
    "quick": {"plummer_1000_3tcr": {}},
    "full": {"plummer_1000_6tcr": {"crossing_times": 6.0},
             "plummer_1000_6tcr_seed2": {"crossing_times": 6.0, "seed": 2}},
}


def initial_conditions(p):
    position, velocity, mass = sphere("plummer", p.n_particles, p.seed, velocities=True)
    particles = Particles(position, velocity, mass, np.zeros(p.n_particles),
                          particle_type=np.full(p.n_particles, PARTICLE_TYPE_COLLISIONLESS))
    return particles, box(p), DIMENSIONLESS


def cost(p):
    """n_steps fixed steps of spf's direct sum and REBOUND's, N^2 pairs each per step."""
    return Cost(p.n_particles, p.n_steps, pairs_per_step=2.0 * p.n_particles ** 2)


def box(p):
    return Box(None, periodic=False)


def physics(p):
    # Samples at half a step before each sampled step: recorded at exactly that step.
    times = tuple((k - 0.5) * p.dt for k in p.sample_steps)
    return [Gravity(softening=p.softening, method="direct", softening_kernel="plummer"),
            Samples(times, name="samples")]


def run_options(p):
    return {"dt_max": p.dt, "acceleration_factor": math.inf}  # dt_max rules every step


def rebound_leapfrog_states(position, velocity, mass, p, steps):
    """[(pos, vel)] of REBOUND's leapfrog (DKD, basic gravity, Plummer softening) after each of
    ``steps`` (increasing) steps of p.dt from (position, velocity)."""
    sim = make_simulation(position, velocity, mass, p.softening)
    sim.integrator = "leapfrog"
    sim.dt = p.dt
    states, done = [], 0
    for k in steps:
        if k > done:
            sim.steps(int(k - done))
            done = k
        states.append(read_state(sim))
    return states


def conjugate_start(position, velocity, mass, p):
    """REBOUND's DKD start whose half-step positions are spf's KDK positions (module docstring)."""
    half_kick = velocity + 0.5 * p.dt * rebound_accelerations(position, mass, p.softening)
    return position + 0.5 * p.dt * half_kick, half_kick


def reference(p, t):
    """REBOUND's leapfrog from the same start: positions and velocities at the sampled steps."""
    particles, _, _ = initial_conditions(p)
    steps = [k for k in p.sample_steps if k * p.dt <= t]
    return rebound_leapfrog_states(particles.position, particles.velocity, particles.mass, p,
                                   steps)


def rms_difference(a, b):
    return float(np.sqrt(np.mean(np.sum((a - b) ** 2, axis=1))))


def growth_rate(times, values):
    """Least-squares slope of ln(values) against time over the second half of the run."""
    late = times >= 0.5 * times[-1]
    if late.sum() < 2:
        return float("nan")
    return float(np.polyfit(times[late], np.log(values[late]), 1)[0])


_CACHE = {}


def measure(result, p):
    key = (id(result), p)
    if _CACHE.get("key") != key:
        samples = [(t, s.take(np.argsort(s.ids))) for t, s in result.records["samples"]]
        steps = [int(round(t / p.dt)) for t, _ in samples]
        first = samples[0][1]
        mass = first.mass
        same = rebound_leapfrog_states(first.position, first.velocity, mass, p, steps)
        conjugate = rebound_leapfrog_states(*conjugate_start(first.position, first.velocity, mass,
                                                             p), mass, p, steps)

        def energy(position, velocity):
            return softened_total_energy(position, velocity, mass, p.softening)

        spf_energy = np.array([energy(s.position, s.velocity) for _, s in samples])
        rebound_energy = np.array([energy(x, v) for x, v in same])
        _CACHE.clear()
        _CACHE.update(key=key, result=result, value={
            "time": np.array([t for t, _ in samples]),
            "steps": np.array(steps),
            "spf_energy_error": spf_energy / spf_energy[0] - 1.0,
            "rebound_energy_error": rebound_energy / rebound_energy[0] - 1.0,
            "conjugate": np.array([rms_difference(s.position, x - 0.5 * p.dt * v)
                                   for (_, s), (x, v) in zip(samples, conjugate)]),
            "same_start": np.array([rms_difference(s.position, x)
                                    for (_, s), (x, _) in zip(samples, same)])})
    return _CACHE["value"]


def roundoff_envelope(p, t):
    """eps_mach exp(lambda t)/(lambda dt): rounding of every step, grown at the Lyapunov rate."""
    return MACHINE_EPSILON * np.exp(LYAPUNOV_RATE * t) / (LYAPUNOV_RATE * p.dt)


def metrics(result, p):
    m = measure(result, p)
    t = m["time"]
    dt_history = result.dt_history
    rows = [
        checks.upper_bound("spf: max |E(t)/E(0) - 1|", np.max(np.abs(m["spf_energy_error"])),
                           ENERGY_TOLERANCE, "fraction",
                           "softened energy, reference.rebound_adapter (target <= 1e-4)"),
        checks.upper_bound("REBOUND leapfrog, same start: max |E(t)/E(0) - 1|",
                           np.max(np.abs(m["rebound_energy_error"])), ENERGY_TOLERANCE,
                           "fraction", "softened energy (target <= 1e-4)"),
        checks.upper_bound("max over t of rms|x_spf - x_REBOUND| / round-off envelope",
                           np.max(m["conjugate"][1:] / roundoff_envelope(p, t[1:])), 1.0,
                           "fraction", f"envelope eps_mach exp(lambda t)/(lambda dt), lambda = "
                           f"{LYAPUNOV_RATE:g} (measured Lyapunov rates 0.41-0.45)"),
        checks.upper_bound("max |dt_step/dt - 1|",
                           np.max(np.abs(dt_history / p.dt - 1.0)) if dt_history.size else 0.0,
                           0.0, "fraction", "the same fixed step as REBOUND's"),
    ]
    for crossing in range(1, int(math.floor(t[-1] / CROSSING_TIME + 1e-9)) + 1):
        k = int(np.argmin(np.abs(t - crossing * CROSSING_TIME)))
        rows += [checks.info(f"t = {t[k]:.3g} ({t[k] / CROSSING_TIME:.2f} t_cr): rms |x_spf - "
                             "x_REBOUND|, conjugate start", m["conjugate"][k], "Henon length",
                             "round-off grown by chaos"),
                 checks.info(f"t = {t[k]:.3g} ({t[k] / CROSSING_TIME:.2f} t_cr): rms |x_spf - "
                             "x_REBOUND|, same start", m["same_start"][k], "Henon length",
                             "KDK vs DKD: O(dt^2), grown by chaos")]
    rows += [
        checks.info("growth rate of rms|x_spf - x_REBOUND|, conjugate start",
                    growth_rate(t[1:], m["conjugate"][1:]), "per Henon time",
                    "fit over the second half of the run"),
        checks.info("growth rate of rms|x_spf - x_REBOUND|, same start",
                    growth_rate(t[1:], m["same_start"][1:]), "per Henon time",
                    "fit over the second half of the run"),
    ]
    return rows


def figure(result, p, out_dir):
    import matplotlib.pyplot as plt
    import rebound

    m = measure(result, p)
    t = m["time"] / CROSSING_TIME
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2))
    # t = 0 is left out: the energy error is exactly 0 there
    left.plot(t[1:], np.abs(m["spf_energy_error"][1:]), "o-", ms=3, label="spf (KDK, direct)")
    left.plot(t[1:], np.abs(m["rebound_energy_error"][1:]), "s-", ms=3,
              label="REBOUND leapfrog (DKD), same start")
    left.axhline(ENERGY_TOLERANCE, color="k", ls=":", label="ceiling")
    left.set(yscale="log", ylim=(1e-9, 1e-3), xlabel="t / t_cr", ylabel="|E(t)/E(0) - 1|",
             title="softened total energy")
    left.legend(fontsize=7)
    late = m["time"][1:]
    right.plot(t[1:], m["same_start"][1:], "s-", ms=3, label="same start (KDK vs DKD)")
    right.plot(t[1:], m["conjugate"][1:], "o-", ms=3, label="conjugate start (same map)")
    right.plot(t[1:], roundoff_envelope(p, late), "k:",
               label=f"round-off envelope, lambda = {LYAPUNOV_RATE:g}")
    right.set(yscale="log", xlabel="t / t_cr", ylabel="rms |x_spf - x_REBOUND| [Henon]",
              title="spf vs REBOUND trajectories")
    right.legend(fontsize=7)
    stamp(fig, [f"Plummer N = {result.particles.n} seed {p.seed}",
                f"Plummer softening eps = {p.softening:g}", f"dt = {p.dt:g} fixed",
                "spf KDK, direct", f"REBOUND {rebound.__version__} leapfrog, basic",
                f"steps = {result.steps}"])
    path = f"{out_dir}/gravity_orbits.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
