"""The SPH engine options every hydro scene takes (``--set symmetrisation=...`` and friends).

Scenes inherit ``HydroOptions`` in their Params and build their Hydro term with ``hydro_spec``,
so the options, their defaults and their validation live in one place. The step controls
(courant, energy_factor: spf.physics.Hydro; acceleration_factor: spf.integrator.run) are
options too; the runner passes ``step_options(p)`` to the integrator for any scene whose Params
has them, and records them in params.json. ``courant_only`` switches the energy and
acceleration limits off (the stress tier's Courant sweep); ``time_stepping`` picks the global
step (the default everywhere: hydra's) or individual time steps (spf.integrator.run).
"""

import math

from dataclasses import dataclass

from spf.density import SMOOTHING_MODES
from spf.integrator import ACCELERATION_FACTOR, TIME_STEPPING
from spf.hydro import EQUATIONS
from spf.kernels import KERNELS
from spf.physics import Hydro
from spf.symmetrisation import SYMMETRISATIONS

from .parameters import parameter


@dataclass(frozen=True)
class HydroOptions:
    symmetrisation: str = parameter("arithmetic", "force symmetrisation of the SPH pair terms",
                                    choices=SYMMETRISATIONS)
    kernel: str = parameter("cubic_spline", "SPH kernel", choices=KERNELS)
    n_sph: int = parameter(52, "neighbours within 2h (N_SPH), counting the particle itself",
                           units="particles", minimum=2)
    alpha: float = parameter(1.0, "Monaghan viscosity alpha", minimum=0.0)
    beta: float = parameter(2.0, "Monaghan viscosity beta", minimum=0.0)
    balsara: bool = parameter(False, "Balsara (1995) switch on the viscosity")
    smoothing: str = parameter("hydra", "smoothing-length update: hydra (Thacker et al. 2000 "
                               "per-step update) or exact (neighbour-count solve)",
                               choices=SMOOTHING_MODES)
    equations: str = parameter("hydra", "SPH equations: hydra (pair kernel, no grad-h terms; "
                               "Thacker et al. 2000) or grad_h (each particle's own kernel "
                               "with its grad-h factor, as SWIFT's minimal SPH)",
                               choices=EQUATIONS)
    courant: float = parameter(Hydro.courant, "Courant factor: dt <= courant h_i / v_sig,i "
                               "(above ~1 a run is expected to break down)", above=0.0)
    energy_factor: float = parameter(Hydro.energy_factor, "energy limit: dt <= energy_factor "
                                     "u_i / |du_i/dt| where u falls", above=0.0)
    acceleration_factor: float = parameter(ACCELERATION_FACTOR, "acceleration limit: dt <= "
                                           "acceleration_factor sqrt(h_i / |a_i|)", above=0.0)
    courant_only: bool = parameter(False, "the Courant factor alone sets the step (energy and "
                                   "acceleration limits off; the stress tier's sweep)")
    time_stepping: str = parameter("global", "global: one step for all particles (hydra's); "
                                   "individual: power-of-two time bins with a limiter (SWIFT's "
                                   "kind; spf.individual)", choices=TIME_STEPPING)


def hydro_spec(p, **extra):
    """spf.physics.Hydro from a scene's HydroOptions, plus scene-specific settings."""
    return Hydro(symmetrisation=p.symmetrisation, kernel=p.kernel, n_sph=p.n_sph, alpha=p.alpha,
                 beta=p.beta, balsara=p.balsara, smoothing=p.smoothing, equations=p.equations,
                 courant=p.courant,
                 energy_factor=math.inf if p.courant_only else p.energy_factor, **extra)


def step_options(p):
    """The spf.integrator.run keywords a scene's parameters set (empty if it has none)."""
    options = {}
    if hasattr(p, "acceleration_factor"):
        options["acceleration_factor"] = (math.inf if getattr(p, "courant_only", False)
                                          else float(p.acceleration_factor))
    if hasattr(p, "time_stepping"):
        options["time_stepping"] = p.time_stepping
    return options
