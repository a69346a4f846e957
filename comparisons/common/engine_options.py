"""The SPH engine options every hydro scene takes (``--set symmetrisation=...`` and friends).

Scenes inherit ``HydroOptions`` in their Params and build their Hydro term with ``hydro_spec``,
so the options, their defaults and their validation live in one place.
"""

from dataclasses import dataclass

from spf.density import SMOOTHING_MODES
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


def hydro_spec(p, **extra):
    """spf.physics.Hydro from a scene's HydroOptions, plus scene-specific settings."""
    return Hydro(symmetrisation=p.symmetrisation, kernel=p.kernel, n_sph=p.n_sph, alpha=p.alpha,
                 beta=p.beta, balsara=p.balsara, smoothing=p.smoothing, equations=p.equations,
                 **extra)
