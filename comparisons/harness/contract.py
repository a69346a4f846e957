"""The scene contract, written down once (STYLE.md; pyro2 gives every problem the same pieces).

A scene is a module in ``comparisons/scenes/`` listed in ``harness/registry.py``. The runner and
``spf verify`` call only what this Protocol names; the optional hooks are looked up with
``hasattr`` and skipped when absent.

A scene's report hooks (provenance.REPORT_HOOKS) may instead live in its report companion,
``comparisons/report_hooks/<scene NAME>.py``, which the scene does not import: the code hash of a
scene covers its own file, so a hook added there would invalidate every stored run of the scene,
while the companion's code is report code and changes only how stored runs are judged and shown.
``report_hook`` finds a hook in either; a hook defined in both is an error.
"""

import importlib
import importlib.util
from typing import Any, Protocol, runtime_checkable

REQUIRED = ("NAME", "DESCRIPTION", "Params", "initial_conditions", "physics", "reference",
            "metrics")
OPTIONAL = ("figure", "run_options", "TIERS", "tiers", "METRICS_VERSION", "tier_checks",
            "tier_markdown", "tier_figure", "case_is_judged", "discussion", "claims",
            "parameter_problems", "cost", "box", "ic_defaults", "time_problems",
            "breakdown_checks")


@runtime_checkable
class Scene(Protocol):
    NAME: str
    DESCRIPTION: str
    # A frozen dataclass: defaults live there and only there, every field declared with
    # comparisons.common.parameters.parameter (meaning, units, valid range); it carries t_end
    # and output_times; an unknown key is a TypeError.
    Params: type

    def initial_conditions(self, p) -> tuple:
        """(particles, box, units) for the resolved parameters."""

    def physics(self, p) -> list:
        """The spf.physics specs (force terms, constraints, measurements) the run needs."""

    def reference(self, p, t) -> Any:
        """The reference solution at time t, from reference/ (never from spf)."""

    def metrics(self, result, p) -> list:
        """[comparisons.common.checks.Check, ...] for one finished run."""


# Optional hooks and their signatures (documentation; looked up with hasattr):
OptionalHooks = {
    "figure": "figure(result, p, out_dir) -> path | None: the run's figure, stamped",
    "run_options": "run_options(p) -> dict: extra keyword arguments of spf.integrator.run",
    "TIERS": "{tier: {case: overrides}}: the cases spf verify runs per tier",
    "tiers": "tiers() -> the same as TIERS, built on demand: case lists kept outside the code "
             "hash (its imports are not run code, harness/provenance.py)",
    "METRICS_VERSION": "int, bumped when metrics() gains rows",
    "tier_checks": "tier_checks(summaries) -> [Check]: checks across a tier's cases",
    "tier_markdown": "tier_markdown(summaries) -> str: tables for the report",
    "tier_figure": "tier_figure(summaries, out_dir) -> path | None, or a list of paths or "
                   "(path, caption) pairs",
    "case_is_judged": "case_is_judged(overrides) -> bool: False for extra realisations",
    "discussion": "discussion(summaries, rows) -> str: report prose filled from the data",
    "claims": "claims(summaries, rows) -> [harness.claims.Claim]: the report's first page",
    "parameter_problems": "parameter_problems(p) -> [str]: constraints between parameters, "
                          "one line each (e.g. resolution a multiple of the glass tile)",
    "cost": "cost(p) -> comparisons.common.cost.Cost: particles and expected steps",
    "box": "box(p) -> spf.particles.Box: the box an initial-condition file must have",
    "ic_defaults": "ic_defaults(p) -> {attribute: value}: fields an initial-condition file "
                   "may omit (the run's log says when one was taken)",
    "time_problems": "time_problems(p) -> [str]: why the metrics do not hold at t_end (spf "
                     "score judges another code's snapshot at its time with them)",
    "breakdown_checks": "breakdown_checks(error, p) -> [Check]: the rows of a case stopped by "
                        "spf.errors.NumericalBreakdown (default: one FAIL row, see "
                        "verify.breakdown_summary)",
}


def missing_pieces(scene) -> list:
    """The required names a scene module lacks (a test asserts every registered scene has all)."""
    return [name for name in REQUIRED if not hasattr(scene, name)]



COMPANIONS = "comparisons.report_hooks"


def report_companion(scene):
    """The scene's report companion module (``comparisons/report_hooks/<scene NAME>.py``), or
    None (also for an object without a NAME, such as a test's stand-in scene)."""
    name = getattr(scene, "NAME", None)
    if not isinstance(name, str):
        return None
    try:
        found = importlib.util.find_spec(f"{COMPANIONS}.{name}")
    except (ImportError, ValueError):
        return None
    return importlib.import_module(f"{COMPANIONS}.{name}") if found is not None else None


def report_hook(scene, name):
    """The report hook ``name`` of a scene, from the scene or its report companion, or None."""
    from .provenance import REPORT_HOOKS

    if name not in REPORT_HOOKS:
        raise ValueError(f"{name!r} is not a report hook; report hooks: "
                         f"{', '.join(sorted(REPORT_HOOKS))}")
    companion = report_companion(scene)
    own, theirs = getattr(scene, name, None), getattr(companion, name, None)
    if own is not None and theirs is not None:
        raise TypeError(f"scene {scene.NAME} and {companion.__name__} both define {name}: "
                        "a report hook lives in one of them")
    return own if own is not None else theirs
