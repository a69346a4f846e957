"""The SPH engine options every hydro scene takes (``--set symmetrisation=...`` and friends).

Scenes inherit ``HydroOptions`` in their Params and build their Hydro term with ``hydro_spec``,
so the options, their defaults and their validation live in one place.
"""

from dataclasses import dataclass

from spf.physics import Hydro


@dataclass(frozen=True)
class HydroOptions:
    symmetrisation: str = "arithmetic"  # kernel | arithmetic | harmonic | geometric
    kernel: str = "cubic_spline"
    n_sph: int = 52
    alpha: float = 1.0
    beta: float = 2.0
    balsara: bool = False
    smoothing: str = "hydra"  # hydra | exact


def hydro_spec(p, **extra):
    """spf.physics.Hydro from a scene's HydroOptions, plus scene-specific settings."""
    return Hydro(symmetrisation=p.symmetrisation, kernel=p.kernel, n_sph=p.n_sph, alpha=p.alpha,
                 beta=p.beta, balsara=p.balsara, smoothing=p.smoothing, **extra)
