"""The ablation: the paper's claims that spf misses, at each setting of the option axes
(comparisons.drag.cases.ABLATION_AXES), as a matrix of measured value, error from the
realisations, and verdict; and the tier checks of both drag scenes, which group the runs by
setting and judge the paper rows at the default setting.

Each claim is one judged row of the paper rows (fixed_rows, decelerating_rows), found by its
check name, so a claim's verdict in the matrix is the verdict of the same computation the full
tier makes; its error is the realisations' (the ``error`` function of the claim).
"""

from dataclasses import dataclass, replace
from typing import Callable

import numpy as np

from . import cases
from . import fixed_rows
from . import decelerating_rows
from . import h_response
from . import mechanism
from . import set6_readings
from . import runs
from . import stats

PRIMARY = f"T = {cases.PRIMARY_T:.0e} K"


def _set5(models, params_class, axes):
    return fixed_rows.set5_models(models, params_class, axes).get(cases.PRIMARY_T, {})


def _ratio_error(top, bottom, check="drag"):
    def error(models, params_class, axes, scatter):
        variants = _set5(models, params_class, axes)
        if not {top, bottom} <= set(variants):
            return float("nan")
        a = stats.realisation_mean(variants[top].values(check), variants[top].errors(check),
                                   scatter)
        b = stats.realisation_mean(variants[bottom].values(check),
                                   variants[bottom].errors(check), scatter)
        return a[0] / b[0] * float(np.hypot(a[1] / a[0], b[1] / b[0]))
    return error


def _order_error(models, params_class, axes, scatter):
    return float("nan")  # a yes/no verdict: its step significances are the set 5 info rows


def _set6_error(models, params_class, axes, scatter):
    pair = fixed_rows.set6_models(models, params_class, axes).get(cases.PRIMARY_T, {})
    if {"compact", "extended"} - set(pair):
        return float("nan")
    c = stats.realisation_mean(pair["compact"].values("drag"), pair["compact"].errors("drag"),
                               scatter)
    e = stats.realisation_mean(pair["extended"].values("drag"), pair["extended"].errors("drag"),
                               scatter)
    return c[0] / e[0] * float(np.hypot(c[1] / c[0], e[1] / e[0]))


def _count_error(predicate):
    """The error of log10(mean count): the counts' standard error over the mean, / ln 10."""
    def error(models, params_class, axes, scatter):
        chosen = [m for m in models if predicate(m)]
        if not chosen:
            return float("nan")
        counts = chosen[0].values("remoras")
        if len(counts) < 2 or counts.mean() <= 0:
            return float("nan")
        return float(counts.std(ddof=1) / np.sqrt(len(counts)) / counts.mean() / np.log(10))
    return error


def _x1_third(m):
    return (runs.at_mach(m.params, 1 / 3) and m["number_density_factor"] == 1
            and m["mass_density_factor"] == 1)


def _fixed_third(m):
    return (runs.at_mach(m.params, 1 / 3) and m["temperature_k"] == cases.PRIMARY_T
            and m["clump_repulsion_kpc"] == 0 and m["symmetrisation"] == "arithmetic")


def _shell_error(models, params_class, axes, scatter):
    chosen = [m for m in models if _x1_third(m)]
    if not chosen:
        return float("nan")
    logs = np.log10(chosen[0].values("correlation shell: 1 + xi at the peak"))
    return float(logs.std(ddof=1) / np.sqrt(len(logs))) if len(logs) > 1 else float("nan")


def _table1_error(models, params_class, axes, scatter):
    chosen = [m for m in models if _x1_third(m)]
    if not chosen:
        return float("nan")
    m = chosen[0]
    spread, _ = decelerating_rows.radius_scatter(
        decelerating_rows.paper_models(models, params_class, axes), "R_eff")
    return decelerating_rows.mean_radius(m, "R_eff", spread)[1] / m.mean("h_ij")


@dataclass(frozen=True)
class Claim:
    label: str
    check: str  # the judged paper row's name
    error: Callable


FIXED_CLAIMS = (
    Claim("set 5: kernel / harmonic drag (paper 2.4)",
          f"set 5 ({PRIMARY}) drag ratio kernel / harmonic", _ratio_error("kernel", "harmonic")),
    Claim("set 5: order kernel > arithmetic > harmonic",
          f"set 5 ({PRIMARY}): order kernel > arithmetic > harmonic (each step > "
          f"{fixed_rows.ORDER_SIGNIFICANCE:g} standard errors)", _order_error),
    Claim("remoras at Mach 1/3, fixed velocity: log10 count (paper 44)",
          f"remoras at Mach 0.33 (fixed velocity, {PRIMARY}): log10 of the count (factor "
          f"{fixed_rows.REMORA_COUNT_FACTOR:g} of 44)", _count_error(_fixed_third)),
    Claim("set 6: compact / extended drag (paper 1.43)",
          f"set 6 ({PRIMARY}) drag ratio compact / extended", _set6_error),
)
DECELERATING_CLAIMS = (
    Claim("remoras at Mach 1/3, decelerating: log10 count (paper 44)",
          f"remoras at Mach 1/3: log10 of the count (factor "
          f"{fixed_rows.REMORA_COUNT_FACTOR:g})", _count_error(_x1_third)),
    Claim("correlation shell at Mach 1/3: log10 overabundance (paper 2)",
          "correlation shell at Mach 1/3: log10 of the overabundance", _shell_error),
    Claim("Table 1, Mach 1/3, x1: R_eff / h_ij (paper 3.8)",
          "R_eff / h_ij vs Table 1, Mach 1/3, x1", _table1_error),
)

# Experiments across several settings, whose rows a scene's tier adds to the claims' (by the
# claims it judges): set 5's h-response, the mechanism's diagnostics and rules, and set 6 under
# each reading (issue 24 items 1, 2, 5).
EXPERIMENTS = {FIXED_CLAIMS: (h_response.rows, mechanism.rows, set6_readings.rows),
               DECELERATING_CLAIMS: ()}


def claiming(all_runs, params_class=None):
    """The runs that claim paper measurements: a smoke run with compare_with_paper off feeds
    no comparison across cases, and a decelerating model at a paper Mach number in the other
    medium (cases.OTHER_MEDIUM_MODELS, the cross-code section's) feeds no Table row."""
    from ..scenes import drag_decelerating

    decelerating = params_class is drag_decelerating.Params
    return [run for run in all_runs if run.params.get("compare_with_paper", True)
            and (not decelerating or cases.in_paper_medium(run.params))]


def claiming_models(summaries, params_class):
    """The models of the stored runs that claim paper measurements (``claiming``)."""
    return runs.models_of(claiming(runs.runs_from(summaries, params_class), params_class))


def _holds(verdict):
    return verdict is not None and bool(verdict)  # (numpy's bools too)


def outcomes(passed, claims):
    """Per claim whose models ran: (claim, the settings under which it holds, as their labels
    "key=value"), "defaults" first when it holds there. ``passed`` maps each tier row's check
    name to its verdict (True, False or None)."""
    settings = sorted({name.split("]: ", 1)[0] + "]" for name in passed
                       if name.startswith("ablation [")})
    found = []
    for claim in claims:
        tried = [s for s in settings if f"{s}: {claim.check}" in passed]
        if claim.check not in passed and not tried:
            continue  # the claim's models did not run
        holding = [s[len("ablation ["):-1] for s in tried
                   if _holds(passed[f"{s}: {claim.check}"])]
        if _holds(passed.get(claim.check)):
            holding = ["defaults", *holding]
        found.append((claim, holding))
    return found


def ablation_name(setting, check, default=None):
    """The row name of a claim's check at a setting: only the axes it changes are named."""
    return f"ablation [{cases.setting_label(dict(setting), default)}]: {check}"


def _by_setting(models, params_class, axes):
    by_setting = {}
    for m in models:
        by_setting.setdefault(runs.setting(m.params, axes), []).append(m)
    return by_setting, runs.default_setting(params_class, axes)


def tier_rows(summaries, params_class, paper_rows, claims):
    """The paper rows at the default setting, and for every other setting the claims' rows,
    named ablation_name(setting, check)."""
    axes = tuple(cases.ABLATION_AXES)
    models = claiming_models(summaries, params_class)
    by_setting, default = _by_setting(models, params_class, axes)
    rows = paper_rows(by_setting.get(default, []), params_class, axes)
    wanted = {claim.check for claim in claims}
    for setting, group in by_setting.items():
        if setting != default:
            rows += [replace(r, check=ablation_name(setting, r.check, default))
                     for r in paper_rows(group, params_class, axes) if r.check in wanted]
    for experiment in EXPERIMENTS.get(claims, ()):
        rows += experiment(models, params_class)
    return rows


@dataclass(frozen=True)
class Cell:
    claim: Claim
    setting: tuple
    check: object  # the Check, or None when the setting did not run the claim's models
    error: float


def matrix(summaries, params_class, paper_rows, claims, scatter_of):
    """[Cell] for every claim x setting present in the runs."""
    axes = tuple(cases.ABLATION_AXES)
    models = claiming_models(summaries, params_class)
    by_setting, default = _by_setting(models, params_class, axes)
    order = sorted(by_setting, key=lambda s: (s != default, s))
    cells = []
    for setting in order:
        group = by_setting[setting]
        rows = {r.check: r for r in paper_rows(group, params_class, axes)}
        scatter = scatter_of(group, params_class, axes)
        for claim in claims:
            row = rows.get(claim.check)
            cells.append(Cell(claim, setting, row,
                              claim.error(group, params_class, axes, scatter) if row else
                              float("nan")))
    return cells, default


def fixed_scatter(models, params_class, axes):
    return fixed_rows.drag_scatter(fixed_rows.set5_models(models, params_class, axes))[0]


def decelerating_scatter(models, params_class, axes):
    return float("nan")


def matrix_markdown(cells, default):
    """Claims as rows, settings as columns; each cell 'measured +- error, verdict'."""
    if not cells:
        return ""
    settings = list(dict.fromkeys(c.setting for c in cells))
    if len(settings) < 2:
        return ""
    labels = ["default settings" if s == default else cases.setting_label(dict(s), default)
              for s in settings]
    lines = ["| claim | " + " | ".join(labels) + " |", "|---|" + "---|" * len(settings)]
    for claim in dict.fromkeys(c.claim for c in cells):
        row = [claim.label]
        for setting in settings:
            cell = next(c for c in cells if c.claim == claim and c.setting == setting)
            if cell.check is None:
                row.append("not run")
                continue
            if not np.isfinite(cell.check.measured):
                row.append(f"not measured, {cell.check.status()}")
                continue
            error = f" +- {cell.error:.2g}" if np.isfinite(cell.error) else ""
            row.append(f"{cell.check.measured:.3g}{error}, {cell.check.status()}")
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines)
