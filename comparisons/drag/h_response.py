"""The h-response experiment (issue 24 item 2): is set 5's symmetrisation spread hidden because
the hot gas's smoothing lengths keep pace with the approaching clump ("pinning")?

The lead: a hot particle's h shrinks as the clump approaches, fast enough to hold the clump at
the edge of the particle's own kernel, so contact needs r < 2 h_min whatever the mean of h the
force uses; the paper's "suddenly sees many more than N_SPH neighbours" presupposes a lag.
Settings (comparisons.drag.cases.H_RESPONSE_SETTINGS, set 5 at T = 1e8 K, Mach 1, all four
means, three realisations each):

- the defaults (courant 0.3, hydra's per-step h update);
- courant x2: twice the step, so the clump approaches twice as far per h update and h lags;
- smoothing = exact: h solved from the neighbour count every step, no lag (the bracket).

Measured at each setting: the kernel / harmonic drag ratio K/H (paper 2.4), and the separation
S = R_eff(arithmetic) / R_eff(harmonic): 1 when R_eff is pinned, the nominal 2 h_ij ratio
(h_ij arithmetic over harmonic, about 1.27 at spf's h) when R_eff follows the mean; the
correlation shell's radius per mean against its nominal 2 h_ij; the clump's approach per step.

The criterion, fixed before the runs: the lead predicts that at courant x2 K/H or S rises above
the defaults' by more than LEAD_SIGNIFICANCE standard errors of the difference. It is
"supported" when either does, and "not supported over this range of lag" when neither does
(the exact bracket is reported beside it: the lead expects it no higher than the defaults).
The verdict is a finding about the paper's mechanism, so its rows are info rows: they judge
no engine.
"""

import numpy as np

from ..common import checks
from . import cases
from . import fixed_rows
from . import runs
from . import stats

LEAD_SIGNIFICANCE = 2.0  # a rise counts when it exceeds two standard errors of the difference
# (~98 % one-sided), as set 5's order steps (fixed_rows.ORDER_SIGNIFICANCE)
SETTINGS = (("defaults", {}), ("courant x2", cases.H_RESPONSE_SETTINGS[0]),
            ("exact h", cases.H_RESPONSE_SETTINGS[1]))
MEANS = ("kernel", "arithmetic", "geometric", "harmonic")
PREFIX = "h-response"


def _setting_models(models, params_class, overrides):
    """(the models at the ablation's default setting with ``overrides``, set 5 among them)."""
    # the other axes at their defaults (a setting's key may itself be an ablation axis)
    axes = tuple(cases.ABLATION_AXES)
    others = tuple(key for key in axes if key not in overrides)
    group = [m for m in models if runs.setting(m.params, others)
             == runs.default_setting(params_class, others)
             and all(m[key] == value for key, value in overrides.items())]
    free = axes + tuple(overrides)  # the setting's keys may differ from the defaults
    return group, fixed_rows.set5_models(group, params_class, free).get(cases.PRIMARY_T, {})


def _mean_and_error(values):
    values = np.asarray(values, dtype=float)
    error = values.std(ddof=1) / np.sqrt(len(values)) if len(values) > 1 else float("nan")
    return float(values.mean()), float(error)


def _ratio(a, b):
    """(a/b, its error) from (mean, error) pairs with independent errors."""
    value = a[0] / b[0]
    return value, abs(value) * float(np.hypot(a[1] / a[0], b[1] / b[0]))


def measure(models, params_class):
    """{setting label: {quantity: (value, error)}} for the settings whose set 5 ran in every
    mean (quantities: "K/H", "S", f"shell {mean}" in kpc, f"shell/2h_ij {mean}", "approach"
    per step in kpc)."""
    out = {}
    for label, overrides in SETTINGS:
        group, set5 = _setting_models(models, params_class, overrides)
        if set(MEANS) - set(set5):
            continue
        scatter = fixed_rows.drag_scatter({cases.PRIMARY_T: set5})[0]
        drags = {name: stats.realisation_mean(set5[name].values("drag"),
                                              set5[name].errors("drag"), scatter)[:2]
                 for name in MEANS}
        radii = {name: _mean_and_error(set5[name].values("R_eff")) for name in MEANS}
        found = {"K/H": _ratio(drags["kernel"], drags["harmonic"]),
                 "S": _ratio(radii["arithmetic"], radii["harmonic"]),
                 "S nominal": (set5["arithmetic"].mean("h_ij") / set5["harmonic"].mean("h_ij"),
                               float("nan"))}
        for name in MEANS:
            found[f"shell {name}"] = _mean_and_error(
                set5[name].values("correlation shell: radius"))
            found[f"shell/2h_ij {name}"] = _mean_and_error(
                set5[name].values("correlation shell: radius / 2 h_ij"))
        approach = [run.params["travel_mpc"] * 1e3 / run.summary["steps"]
                    for name in MEANS for run in set5[name].realisations
                    if run.summary and run.summary.get("steps")]
        found["approach"] = _mean_and_error(approach) if approach else (float("nan"),) * 2
        out[label] = found
    return out


def rise(found, quantity, label="courant x2"):
    """(setting's value - defaults') / its standard error, or nan when either is missing."""
    if label not in found or "defaults" not in found:
        return float("nan")
    (a, a_error), (b, b_error) = found[label][quantity], found["defaults"][quantity]
    return stats.significance(a, a_error, b, b_error)


def verdict(found):
    """"supported", "not supported" or None (the experiment's settings did not all run)."""
    sigmas = [rise(found, q) for q in ("K/H", "S")]
    if not all(np.isfinite(sigmas)):
        return None
    return "supported" if max(sigmas) > LEAD_SIGNIFICANCE else "not supported"


def rows(models, params_class):
    """Info rows of the experiment (named PREFIX ...), and its verdict as a row; none when the
    tier did not run it (the defaults and courant x2 in every mean)."""
    found = measure(models, params_class)
    outcome = verdict(found)
    if outcome is None:
        return []
    out = []
    for label, values in found.items():
        where = f"set 5, T = {cases.PRIMARY_T:.0e} K, Mach 1, mean of the realisations"
        out.append(checks.info(f"{PREFIX} [{label}]: drag ratio kernel / harmonic",
                               values["K/H"][0], "", where + "; paper 2.4",
                               values["K/H"][1]))
        out.append(checks.info(f"{PREFIX} [{label}]: R_eff arithmetic / harmonic",
                               values["S"][0], "", where + f"; pinned 1, following h_ij "
                               f"{values['S nominal'][0]:.3g}", values["S"][1]))
        for name in MEANS:
            out.append(checks.info(f"{PREFIX} [{label}]: shell radius, {name}",
                                   values[f"shell {name}"][0], "kpc", where + "; radius / "
                                   f"2 h_ij {values[f'shell/2h_ij {name}'][0]:.3g}",
                                   values[f"shell {name}"][1]))
        out.append(checks.info(f"{PREFIX} [{label}]: clump approach per step",
                               values["approach"][0], "kpc", "travel / steps, over set 5's "
                               "runs", values["approach"][1]))
    sigmas = {q: rise(found, q) for q in ("K/H", "S")}
    out.append(checks.info(
        f"{PREFIX}: the pinning lead (rise at courant x2 above the defaults, larger of K/H "
        f"and S, in standard errors; > {LEAD_SIGNIFICANCE:g}: supported)",
        max(sigmas.values()), "standard errors",
        f"{outcome}: K/H {sigmas['K/H']:+.2f}, S {sigmas['S']:+.2f} standard errors "
        "(criterion fixed before the runs, comparisons.drag.h_response)"))
    return out


def markdown(found):
    """The experiment as a table: a column per setting."""
    if not found:
        return ""
    labels = list(found)
    lines = ["| quantity | " + " | ".join(labels) + " |", "|---|" + "---|" * len(labels)]

    def cell(value):
        v, e = value
        return f"{v:.3g}" + (f" +- {e:.2g}" if np.isfinite(e) else "")

    names = [("K/H", "kernel / harmonic drag (paper 2.4)"),
             ("S", "R_eff arithmetic / harmonic (pinned: 1)"),
             *[(f"shell {m}", f"shell radius, {m} [kpc]") for m in MEANS],
             *[(f"shell/2h_ij {m}", f"shell radius / 2 h_ij, {m}") for m in MEANS],
             ("approach", "clump approach per step [kpc]")]
    for key, text in names:
        lines.append(f"| {text} | " + " | ".join(cell(found[label][key]) for label in labels)
                     + " |")
    return "\n".join(lines)
