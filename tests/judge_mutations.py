"""Deliberately wrong engines: the negative controls of the judge (tests/test_judge_controls.py).

Each mutation alters one engine formula where the step loop calls it (spf.terms, and
spf.hydro_active for individual steps), for the duration of a ``with`` block, by wrapping the
Python function that hands the formula's inputs to its numba loop; the numba code itself is
unchanged. A judge that passes a run made under a mutation cannot see that fault.

- ``density_normalisation``: the density sum 5 % low, as if W were divided by 1.05 pi h^3
  instead of pi h^3 (the pressure, P = (gamma - 1) rho u, follows it);
- ``pressure_force``: the pressure in the momentum and energy equations 5 % high, as if the
  equation of state's gamma - 1 were 5 % large in the forces only (sound 2.5 % fast).

Not a fault, so not here: the viscosity's beta halved (1 for 2) moves Sod's L1 at 32 by 1-3 %,
within the seed scatter, and its fronts by < 0.003: beta = 1 is a legitimate Monaghan viscosity,
which the judge rightly passes (docs/judge.md).
"""

import contextlib
import inspect

import spf.hydro
import spf.hydro_active
import spf.terms

DENSITY_FACTOR = 1.0 / 1.05  # W / (1.05 pi h^3)
PRESSURE_FACTOR = 1.05

CALLERS = (spf.terms, spf.hydro_active)  # the modules whose step code calls the formulas


def _wrapped_density_sum(original):
    def density_sum(*args, **kwargs):
        bound = inspect.signature(original).bind(*args, **kwargs)
        original(*args, **kwargs)
        bound.arguments["density"] *= DENSITY_FACTOR
        if bound.arguments.get("density_dh") is not None:
            bound.arguments["density_dh"] *= DENSITY_FACTOR
    return density_sum


def _wrapped_hydro_forces(original):
    signature = inspect.signature(original)

    def hydro_forces(*args, **kwargs):
        bound = signature.bind(*args, **kwargs)
        bound.arguments["pressure"] = PRESSURE_FACTOR * bound.arguments["pressure"]
        return original(*bound.args, **bound.kwargs)
    return hydro_forces


MUTATIONS = {"density_normalisation": ("density_sum", _wrapped_density_sum),
             "pressure_force": ("hydro_forces", _wrapped_hydro_forces)}


@contextlib.contextmanager
def mutated(name):
    """Run the block with the engine formula ``name`` (a MUTATIONS key) altered."""
    attribute, wrap = MUTATIONS[name]
    saved = [(module, getattr(module, attribute)) for module in CALLERS
             if hasattr(module, attribute)]
    try:
        for module, original in saved:
            setattr(module, attribute, wrap(original))
        yield
    finally:
        for module, original in saved:
            setattr(module, attribute, original)
