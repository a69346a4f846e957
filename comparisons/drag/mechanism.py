"""The drag mechanism across drag_mechanism's runs (issue 24; report code: it reads stored rows
only): per setting, set 5's spread (K/H, S), the void edge in each mean against its nominal
2 h_ij, the hot h and neighbour count there, the remoras' forces by kind, and the pinning rule.

The pinning rule (docs/mechanism_plan.md, fixed before the runs): at each setting the ratio
E = edge(arithmetic) / edge(harmonic) over the realisations is compared with 1 (the edge does not
follow the mean of h: pinned) and with the nominal ratio N of their 2 h_ij (the edge follows the
mean), each at PINNING_SIGNIFICANCE standard errors. "pinned" when E is consistent with 1 and not
with N, "follows the mean" for the converse, "undecided" otherwise. The rows are info rows: the
verdict is a finding about the paper's mechanism and judges no engine.
"""

import numpy as np

from ..common import checks
from . import analysis
from . import cases
from . import runs
from . import stats

PINNING_SIGNIFICANCE = 2.0  # two standard errors, as the h-response and set 5's order steps
MEANS = ("kernel", "arithmetic", "geometric", "harmonic")
PREFIX = "mechanism"
FORCE_KINDS = ("pressure", "viscous", "gravity")


def _mean_and_error(values):
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    if not len(values):
        return float("nan"), float("nan")
    error = values.std(ddof=1) / np.sqrt(len(values)) if len(values) > 1 else float("nan")
    return float(values.mean()), float(error)


def _ratio(a, b):
    value = a[0] / b[0]
    return value, abs(value) * float(np.hypot(a[1] / a[0], b[1] / b[0]))


def pinning(ratio, error, nominal, significance=PINNING_SIGNIFICANCE):
    """"pinned", "follows the mean" or "undecided" (the rule of the module docstring)."""
    if not (np.isfinite(ratio) and np.isfinite(error) and error > 0 and np.isfinite(nominal)):
        return "undecided"
    with_one = abs(ratio - 1.0) <= significance * error
    with_nominal = abs(ratio - nominal) <= significance * error
    if with_one and not with_nominal:
        return "pinned"
    if with_nominal and not with_one:
        return "follows the mean"
    return "undecided"


def setting_models(models, params_class):
    """{setting label: {mean: model}} of set 5 at each cases.MECHANISM_SETTINGS that ran."""
    keys = sorted({k for setting in cases.MECHANISM_SETTINGS for k in setting})
    default = params_class()
    out = {}
    for setting in cases.MECHANISM_SETTINGS:
        label = cases.setting_label(setting)
        wanted = {k: setting.get(k, getattr(default, k)) for k in keys}
        for m in models:
            if (runs.at_mach(m.params, 1.0) and m["temperature_k"] == cases.PRIMARY_T
                    and all(m[k] == v for k, v in wanted.items())
                    and runs.defaults_except(m.params, params_class, ("symmetrisation",
                                                                      "temperature_k",
                                                                      "velocity_kms"), keys)):
                out.setdefault(label, {})[m["symmetrisation"]] = m
    return out


def measure(models, params_class):
    """{setting: {quantity: (value, error)}} for the settings that ran in every mean."""
    out = {}
    for label, by_mean in setting_models(models, params_class).items():
        if set(MEANS) - set(by_mean):
            continue
        drags = {name: _mean_and_error(by_mean[name].values("drag")) for name in MEANS}
        radii = {name: _mean_and_error(by_mean[name].values("R_eff")) for name in MEANS}
        found = {"K/H": _ratio(drags["kernel"], drags["harmonic"]),
                 "S": _ratio(radii["arithmetic"], radii["harmonic"])}
        nominal = {}
        for name in MEANS:
            m = by_mean[name]
            h_hot, h_clump = m.mean("h_hot"), m.mean("h_clump")
            nominal[name] = 2.0 * analysis.pair_length(h_hot, h_clump, name) * 1e3  # kpc
            found[f"edge {name}"] = _mean_and_error(m.values("void edge"))
            found[f"edge/2h_ij {name}"] = _mean_and_error(
                m.values(f"void edge / 2 h_ij ({name})"))
            found[f"h_edge/h_hot {name}"] = _mean_and_error(
                m.values("hot h at the void edge / h_hot"))
            found[f"N_edge {name}"] = _mean_and_error(
                m.values("hot neighbour count at the void edge"))
            for kind in FORCE_KINDS:
                found[f"{kind} {name}"] = _mean_and_error(
                    m.values(f"remora force along the motion: {kind}"))
            found[f"nominal {name}"] = (nominal[name], float("nan"))
        found["E"] = _ratio(found["edge arithmetic"], found["edge harmonic"])
        found["E nominal"] = (nominal["arithmetic"] / nominal["harmonic"], float("nan"))
        found["pinning"] = pinning(*found["E"], found["E nominal"][0])
        out[label] = found
    return out


def rows(models, params_class):
    """Info rows, one set per setting, and the pinning verdict of each."""
    out = []
    where = f"set 5, T = {cases.PRIMARY_T:.0e} K, Mach 1, mean over the realisations"
    for label, f in measure(models, params_class).items():
        name = f"{PREFIX} [{label}]"
        out.append(checks.info(f"{name}: drag ratio kernel / harmonic", f["K/H"][0], "",
                               where + "; paper 2.4", f["K/H"][1]))
        out.append(checks.info(f"{name}: R_eff arithmetic / harmonic", f["S"][0], "", where,
                               f["S"][1]))
        for mean in MEANS:
            out.append(checks.info(
                f"{name}: void edge, {mean}", f[f"edge {mean}"][0], "kpc",
                f"{where}; nominal 2 h_ij {f[f'nominal {mean}'][0]:.1f} kpc",
                f[f"edge {mean}"][1]))
        out.append(checks.info(
            f"{name}: pinning (void edge arithmetic / harmonic)", f["E"][0], "",
            f"{f['pinning']}: pinned 1, following the mean {f['E nominal'][0]:.3g}, each at "
            f"{PINNING_SIGNIFICANCE:g} standard errors (rule fixed before the runs, "
            "docs/mechanism_plan.md)", f["E"][1]))
    return out


def _cell(value, error, digits=3):
    if isinstance(value, str):
        return value
    if not np.isfinite(value):
        return "-"
    return f"{value:.{digits}g}" + (f" ± {error:.2g}" if np.isfinite(error) else "")


def markdown(found):
    """The measurements as a table, a column per setting."""
    if not found:
        return ""
    labels = list(found)
    lines = ["| quantity | " + " | ".join(labels) + " |",
             "|---|" + "---|" * len(labels)]
    quantities = [("K/H (drag, kernel / harmonic; paper 2.4)", "K/H"),
                  ("S (R_eff, arithmetic / harmonic)", "S"),
                  *((f"void edge [kpc], {m}", f"edge {m}") for m in MEANS),
                  *((f"nominal 2 h_ij [kpc], {m}", f"nominal {m}") for m in MEANS),
                  ("E (edge arithmetic / harmonic)", "E"),
                  ("E if the edge follows the mean", "E nominal"),
                  ("pinning rule", "pinning"),
                  *((f"hot h at the edge / h_hot, {m}", f"h_edge/h_hot {m}") for m in MEANS),
                  *((f"hot N_neigh at the edge, {m}", f"N_edge {m}") for m in MEANS),
                  *((f"remora force, {k}, {m} [(km/s)^2/Mpc]", f"{k} {m}")
                    for k in FORCE_KINDS for m in MEANS)]
    for title, key in quantities:
        cells = [found[label][key] for label in labels]
        lines.append(f"| {title} | " + " | ".join(
            c if isinstance(c, str) else _cell(*c) for c in cells) + " |")
    return "\n".join(lines) + "\n"


def significance_of(found, quantity, label):
    """(setting - defaults) / standard error of the difference, for one quantity."""
    if label not in found or "defaults" not in found:
        return float("nan")
    (a, a_error), (b, b_error) = found[label][quantity], found["defaults"][quantity]
    return stats.significance(a, a_error, b, b_error)
