"""Deliberately wrong engines: the negative controls of the judge (tests/test_judge_controls.py).

Each mutation alters one engine formula where the step loop calls it (spf.terms, and
spf.hydro_active for individual steps), for the duration of a ``with`` block, by wrapping the
Python function that hands the formula's inputs to its numba loop; the numba code itself is
unchanged. A judge that passes a run made under a mutation cannot see that fault.

- ``density_normalisation``: the density sum 5 % low, as if W were divided by 1.05 pi h^3
  instead of pi h^3 (the pressure, P = (gamma - 1) rho u, follows it);
- ``viscosity_beta``: the viscosity's beta halved (Monaghan 1992 eq. 4.2, beta mu^2 term).
"""

import contextlib
import inspect

import spf.hydro
import spf.hydro_active
import spf.terms

DENSITY_FACTOR = 1.0 / 1.05  # W / (1.05 pi h^3)
BETA_FACTOR = 0.5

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
        bound.arguments["beta"] = BETA_FACTOR * float(bound.arguments["beta"])
        return original(*bound.args, **bound.kwargs)
    return hydro_forces


MUTATIONS = {"density_normalisation": ("density_sum", _wrapped_density_sum),
             "viscosity_beta": ("hydro_forces", _wrapped_hydro_forces)}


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
