"""Scene ``noisy_glass``: a relaxed glass given random velocities, evolved adiabatically with no
damping, for energy and momentum conservation over long runs.

The cached glass of ``glass`` (16^3 or 12^3 in the periodic unit box, rho = 1, c = 1) with Gaussian
velocities of rms Mach ``mach`` (their mean removed, so the total momentum starts at round-off);
the viscosity turns the noise into heat while the total energy must stay put: the pair-symmetric
SPH equations conserve energy and momentum exactly in continuous time (Monaghan 1992 sec. 3), so
what drifts is the KDK time-integration error (energy) and round-off (momentum).
The usual length is the glass's own relaxation run, 3 box sound-crossing times; the stress tier
runs 10x that.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from spf.particles import Box, Particles
from spf.physics import Conservation
from spf.units import DIMENSIONLESS

from ..common import checks
from ..common.engine_options import HydroOptions, hydro_spec
from ..common.parameters import parameter
from ..common.stress import conservation_drift, drift_figure, drift_rows, stress_figure
from . import glass as glass_scene

NAME = "noisy_glass"
DESCRIPTION = ("a relaxed glass with random Mach-0.3 velocities, adiabatic, no damping: "
               "energy and momentum drift")

GAMMA = 5.0 / 3.0
SOUND_SPEED = 1.0
USUAL_T_END = glass_scene.Params.t_end  # the glass's relaxation run: 3 sound-crossing times
# Energy: tests/test_hydro_engine.py's bound for a noisy adiabatic box, 1e-3 of the total over
# ~200 KDK steps (about the usual length here); a drift growing at most linearly in time stays
# within (t_end / usual length) times it, an accelerating one (an instability) does not.
USUAL_ENERGY_TOLERANCE = 1e-3
# Momentum: antisymmetric pair forces; the sum over particles is exact up to round-off.
MOMENTUM_ROUND_OFF = 1e-12
# The run must be at least the usual length, or the drift it reports says nothing about it.
MINIMUM_LENGTH = 1.0


@dataclass(frozen=True)
class Params(HydroOptions):
    mach: float = parameter(0.3, "rms speed of the velocity noise / c", minimum=0.0)
    noise_seed: int = parameter(0, "random seed of the velocity noise", minimum=0)
    glass_n_per_side: int = parameter(16, "particles per side of the glass", units="particles",
                                      minimum=1)
    glass_seed: int = parameter(0, "random seed of the glass", minimum=0)
    length: float = parameter(1.0, "run length in usual lengths (3 box sound-crossing times)",
                              units="usual lengths", above=0.0)
    output_times: tuple = parameter((), "extra snapshot times", units="code time", minimum=0.0)

    @property
    def t_end(self):
        return self.length * USUAL_T_END / SOUND_SPEED


def initial_conditions(p):
    if not (p.mach >= 0.0 and p.length > 0.0):
        raise ValueError(f"noisy_glass needs mach >= 0 and length > 0, got {p.mach!r}, "
                         f"{p.length!r}")
    glass, _ = glass_scene.cached_glass(n_per_side=p.glass_n_per_side, seed=p.glass_seed,
                                        n_sph=p.n_sph, kernel=p.kernel)
    n = glass.n
    rng = np.random.default_rng(p.noise_seed)
    velocity = rng.standard_normal((n, 3))
    velocity -= velocity.mean(axis=0)
    velocity *= p.mach * SOUND_SPEED / np.sqrt(np.mean(np.sum(velocity ** 2, axis=1)))
    u = SOUND_SPEED ** 2 / (GAMMA * (GAMMA - 1.0))
    particles = Particles(glass.position, velocity, np.full(n, 1.0 / n), np.full(n, u),
                          smoothing_length=glass.smoothing_length, group_names={0: "medium"})
    return particles, Box((1.0, 1.0, 1.0)), DIMENSIONLESS


def physics(p):
    return [hydro_spec(p, gamma=GAMMA), Conservation()]


def reference(p, t):
    """Energy and momentum are constants of the motion."""
    return {"energy drift": 0.0, "momentum drift": 0.0}


def metrics(result, p):
    drift = conservation_drift(result.records["conservation"], result.particles)
    length = result.time / USUAL_T_END
    rows = [checks.lower_bound("run length / usual length (3 crossings)", length, MINIMUM_LENGTH,
                               "fraction", "a drift over less than the usual length says "
                                           "nothing about it")]
    rows += drift_rows(drift, energy_tolerance=USUAL_ENERGY_TOLERANCE * max(length, 1.0),
                       energy_reason=f"{USUAL_ENERGY_TOLERANCE:g} (tests' noisy-box bound) x "
                                     f"{max(length, 1.0):.3g} usual lengths, linear growth",
                       momentum_tolerance=MOMENTUM_ROUND_OFF, usual_time=USUAL_T_END)
    kinetic = result.records["conservation"]["kinetic"]
    rows.append(checks.info("kinetic energy left / initial", kinetic[-1] / kinetic[0],
                            "fraction", "what the viscosity has turned into heat"))
    return rows


def figure(result, p, out_dir):
    return drift_figure(Path(out_dir) / "noisy_glass.png", result, physics(p),
                        f"noisy glass, Mach {p.mach:g}, {p.length:g} x usual length",
                        usual_time=USUAL_T_END)


def tier_figure(summaries, out_dir):
    lengths = max(float(s.get("overrides", {}).get("length", 1.0)) for s in summaries)
    bound = USUAL_ENERGY_TOLERANCE * max(lengths, 1.0)
    return stress_figure(Path(out_dir) / "noisy_glass_drift.png", "noisy glass: drift",
                         drift=(summaries, out_dir,
                                {f"{bound:g} ({lengths:g}x length)": (bound, MOMENTUM_ROUND_OFF)}))


TIERS = {
    "quick": {}, "full": {},
    # 12^3: a third of the cost of 16^3 for the 30 crossings (~3,000 steps)
    "stress": {"10x usual length": {"length": 10.0, "glass_n_per_side": 12}},
}
