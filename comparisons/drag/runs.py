"""The drag suite's runs as the tier checks see them: keyed on the parameters each run was made
with, never on its case name (a renamed case keeps its rows).

A summary from spf verify carries the run's resolved ``parameters`` (runner) or at least its
``overrides``; either is resolved against the scene's Params, so a parameter added since a run
was stored takes its default (which, by the scenes' convention, reproduces the earlier run).

Realisations: runs that differ only in REALISATION_KEYS are realisations of one model. Runs that
differ only in MEASUREMENT_KEYS or RUN_LENGTH_KEYS measure the same model the same way; of
those, the longest run (most travel) of each realisation is used once.
"""

from dataclasses import dataclass, field, fields

import numpy as np

from . import setup

REALISATION_KEYS = ("glass_seed", "clump_seed")
MEASUREMENT_KEYS = ("track_grazers", "compare_with_paper", "transient_fraction",
                    "remora_radius_hij", "remora_comoving_fraction", "remora_window_diameters",
                    "remora_instant_speed_fraction", "neighbourhood_samples", "output_times")
RUN_LENGTH_KEYS = ("travel_mpc",)
MACH_MATCH = 0.1  # |ln(M / M_label)| within which a run is at one of the paper's Mach numbers


@dataclass
class Run:
    """One finished run: its case name (for display only), every resolved parameter and its
    rows by check name (measured, tolerance)."""

    case: str
    params: dict
    rows: dict
    summary: dict = field(repr=False, default=None)

    def value(self, check):
        return self.rows.get(check, (float("nan"), float("nan")))[0]

    def error(self, check):
        return self.rows.get(check, (float("nan"), float("nan")))[1]

    @property
    def seed(self):
        return tuple(self.params[k] for k in REALISATION_KEYS)


def _as_field(value):
    return tuple(value) if isinstance(value, list) else value


def resolved_parameters(summary, params_class):
    """Every parameter of the run: the summary's ``parameters`` (resolved by the runner) if
    present, else its ``overrides`` over the defaults; keys the class no longer has dropped."""
    names = {f.name for f in fields(params_class)}
    given = summary.get("parameters") or summary.get("overrides") or {}
    known = {k: _as_field(v) for k, v in given.items() if k in names}
    p = params_class(**known)
    return {name: getattr(p, name) for name in names}


def runs_from(summaries, params_class):
    runs = []
    for s in summaries:
        if s.get("figure_only"):
            continue
        rows = {r["check"]: (float("nan") if r["measured"] is None else float(r["measured"]),
                             float("nan") if r.get("tolerance") is None else float(r["tolerance"]))
                for r in s.get("checks", [])}
        runs.append(Run(s.get("case", ""), resolved_parameters(s, params_class), rows, s))
    return runs


def physics_key(params):
    """The model a run realises: its parameters without realisation, measurement and run-length
    keys."""
    skip = set(REALISATION_KEYS + MEASUREMENT_KEYS + RUN_LENGTH_KEYS)
    return tuple(sorted((k, v) for k, v in params.items() if k not in skip))


@dataclass
class Model:
    """A model and its realisations (one run per distinct seed, the longest)."""

    params: dict
    realisations: list

    def values(self, check):
        return np.array([run.value(check) for run in self.realisations])

    def errors(self, check):
        return np.array([run.error(check) for run in self.realisations])

    def mean(self, check):
        return float(np.mean(self.values(check)))

    def __getitem__(self, key):
        return self.params[key]

    @property
    def n(self):
        return len(self.realisations)


def models_of(runs):
    """[Model] from runs: grouped by physics_key, one run per seed (the longest travel), the
    default seed first."""
    def preference(run):  # the longest run; between equals, a choice independent of names and order
        return run.params["travel_mpc"], repr(sorted(run.rows.items()))

    grouped = {}
    for run in runs:
        seeds = grouped.setdefault(physics_key(run.params), {})
        best = seeds.get(run.seed)
        if best is None or preference(run) > preference(best):
            seeds[run.seed] = run
    models = []
    for key, seeds in sorted(grouped.items(), key=lambda item: repr(item[0])):
        realisations = [seeds[s] for s in sorted(seeds)]
        models.append(Model(dict(key), realisations))
    return models


def mach(params):
    return params["velocity_kms"] / setup.sound_speed_kms(params["temperature_k"], params["mu"],
                                                          params["gamma"])


def at_mach(params, target):
    return abs(np.log(mach(params) / target)) <= MACH_MATCH


MACH_LABELS = {"1/3": 1.0 / 3.0, "1": 1.0, "2": 2.0}


def mach_label(params):
    """"1/3", "1" or "2" when the run is at one of the paper's set-2/3 Mach numbers, else None."""
    return next((label for label, m in MACH_LABELS.items() if at_mach(params, m)), None)


def defaults_except(params, params_class, free, axes=()):
    """True when every physics parameter except ``free`` (and the ablation ``axes``) is at the
    scene's default: the run is one of the paper's models, not a variation of it."""
    skip = set(free) | set(axes) | set(REALISATION_KEYS + MEASUREMENT_KEYS + RUN_LENGTH_KEYS)
    default = params_class()
    return all(params[f.name] == getattr(default, f.name) for f in fields(params_class)
               if f.name not in skip)


def setting(params, axes):
    """The run's values of the ablation axes, as a tuple of (key, value)."""
    return tuple((key, params[key]) for key in axes)


def default_setting(params_class, axes):
    default = params_class()
    return tuple((key, getattr(default, key)) for key in axes)
