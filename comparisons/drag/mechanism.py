"""The drag mechanism across set 5's runs in drag_fixed (issue 24; report code: it reads stored
rows only): per setting (the defaults, the h-response settings, the medium's floor halved, h's
change limited per step, the clump's floor halved), set 5's spread (K/H, S), the void edge in each mean against its
nominal 2 h_ij, the hot h and neighbour count there, the remoras' forces by kind, and the rules.

The pinning rule (docs/mechanism_plan.md, fixed before the runs): at each setting the ratio
E = edge(arithmetic) / edge(harmonic) over the realisations is compared with 1 (the edge does not
follow the mean of h: pinned) and with the nominal ratio N of their 2 h_ij (the edge follows the
mean), each at PINNING_SIGNIFICANCE standard errors. "pinned" when E is consistent with 1 and not
with N, "follows the mean" for the converse, "undecided" otherwise.

The floor rule (the same file, fixed before the runs), at the medium's floor halved: (1) the
arithmetic void edge over the defaults' is tested against the floor's factor ("the floor sets
the edge") and
against 1 ("it does not"), at PINNING_SIGNIFICANCE standard errors; (2) a rise of K/H or of S
above the defaults' by more than PINNING_SIGNIFICANCE standard errors of the difference means
"lowering the floor restores the spread".

The clump's-floor rule (the same file, fixed before its runs), at the clump's floor halved with
the medium's kept: (1) E rising above the defaults' E by more than PINNING_SIGNIFICANCE standard
errors of the difference means "the edges separate when the floors differ", else "the edges stay
together"; (2) as the floor rule's (2), "lowering the clump's floor restores the spread". The
arithmetic edge over the defaults' is given beside them, without a verdict: the clump relaxes to
a larger radius at the lower floor, and the edge is measured from its centre.

The lag rule (fixed with the setting, before its runs), at hydra's h change held to
h_change_limit per step (1 %, and 0.1 % since the frozen hot h bracket, docs/mechanism_plan.md): the lead predicts that a lagging h separates the edges and restores the
spread; "supported" when K/H or S rises above the defaults' by more than PINNING_SIGNIFICANCE
standard errors of the difference, "not supported" otherwise, the pinning verdict beside it.

The rows are info rows: the verdicts are findings about the paper's mechanism and judge no
engine.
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


FLOOR_SETTING = cases.setting_label({"medium_h_floor": cases.MECHANISM_FLOOR})
LAG_SETTINGS = {limit: cases.setting_label({"h_change_limit": limit})
                for limit in cases.MECHANISM_H_CHANGE_LIMITS}
LAG_SETTING = LAG_SETTINGS[cases.MECHANISM_H_CHANGE_LIMIT]
CLUMP_FLOOR_SETTING = cases.setting_label(cases.CLUMP_FLOOR_SETTING)


def _consistent(value, error, target, significance=PINNING_SIGNIFICANCE):
    return bool(np.isfinite(value) and np.isfinite(error) and error > 0
                and abs(value - target) <= significance * error)


def rise(found, quantity, label):
    """(setting - defaults) / the standard error of the difference; nan when either, or the
    error of either (fewer than two realisations), is missing."""
    if label not in found or "defaults" not in found:
        return float("nan")
    (a, a_error), (b, b_error) = found[label][quantity], found["defaults"][quantity]
    if not (np.isfinite(a_error) and np.isfinite(b_error)):
        return float("nan")
    return stats.significance(a, a_error, b, b_error)


def spread_restored(found, label):
    """True, False, or None (a setting, the defaults or a standard error missing): K/H or S
    rose by more than PINNING_SIGNIFICANCE standard errors of the difference."""
    sigmas = [rise(found, q, label) for q in ("K/H", "S")]
    if not all(np.isfinite(sigmas)):
        return None
    return max(sigmas) > PINNING_SIGNIFICANCE


def spread_verdict(found, label, lowering):
    """"LOWERING restores the spread", "... does not restore the spread", or "the spread:
    undecided" when a standard error is missing (spread_restored)."""
    restored = spread_restored(found, label)
    if restored is None:
        return "the spread: undecided (a standard error is missing)"
    return f"{lowering} {'restores' if restored else 'does not restore'} the spread"


def floor_rule(found):
    """(the edge's verdict, the spread's verdict, edge ratio, its error) at FLOOR_SETTING, or
    None when it or the defaults did not run."""
    if FLOOR_SETTING not in found or "defaults" not in found:
        return None
    ratio, error = edge_ratio(found, FLOOR_SETTING)
    half = _consistent(ratio, error, cases.MECHANISM_FLOOR)
    one = _consistent(ratio, error, 1.0)
    edge = ("the floor sets the edge" if half and not one else
            "the floor does not set the edge" if one and not half else "undecided")
    return edge, spread_verdict(found, FLOOR_SETTING, "lowering the floor"), ratio, error


def edge_ratio(found, label):
    """The arithmetic void edge at setting ``label`` over the defaults', and its error."""
    return _ratio(found[label]["edge arithmetic"], found["defaults"]["edge arithmetic"])


def clump_floor_rule(found):
    """(the edges' verdict, the spread's verdict, E's rise in standard errors, the arithmetic
    edge over the defaults', its error) at CLUMP_FLOOR_SETTING, or None when it or the defaults
    did not run."""
    if CLUMP_FLOOR_SETTING not in found or "defaults" not in found:
        return None
    separation = rise(found, "E", CLUMP_FLOOR_SETTING)
    edges = ("undecided" if not np.isfinite(separation) else
             "the edges separate when the floors differ" if separation > PINNING_SIGNIFICANCE
             else "the edges stay together")
    spread = spread_verdict(found, CLUMP_FLOOR_SETTING, "lowering the clump's floor")
    return (edges, spread, separation, *edge_ratio(found, CLUMP_FLOOR_SETTING))


def lag_rule(found, limit=cases.MECHANISM_H_CHANGE_LIMIT):
    """"supported", "not supported", or None when the lag setting at ``limit`` (one of
    cases.MECHANISM_H_CHANGE_LIMITS) or the defaults did not run."""
    restored = spread_restored(found, LAG_SETTINGS[limit])
    if restored is None:
        return None
    return "supported" if restored else "not supported"


SETTINGS = ({}, *cases.H_RESPONSE_SETTINGS, *cases.MECHANISM_SETTINGS)


def setting_models(models, params_class):
    """{setting label: {mean: model}} of set 5 at each SETTINGS that ran."""
    keys = sorted({k for setting in SETTINGS for k in setting})
    default = params_class()
    out = {}
    for setting in SETTINGS:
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
    """{setting: {quantity: (value, error)}} for the settings that ran in every mean with the
    diagnostics recorded (a run made before them has no void edge row)."""
    out = {}
    for label, by_mean in setting_models(models, params_class).items():
        if set(MEANS) - set(by_mean) or not all(
                np.isfinite(by_mean[name].values("void edge")).any() for name in MEANS):
            continue
        drags = {name: _mean_and_error(by_mean[name].values("drag")) for name in MEANS}
        radii = {name: _mean_and_error(by_mean[name].values("R_eff")) for name in MEANS}
        found = {"K/H": _ratio(drags["kernel"], drags["harmonic"]),
                 "S": _ratio(radii["arithmetic"], radii["harmonic"])}
        nominal = {}
        found["2 h_clump"] = (2e3 * float(np.mean([by_mean[name].mean("h_clump")
                                                   for name in MEANS])), float("nan"))  # kpc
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
            found[f"h_clump {name}"] = _mean_and_error(1e3 * np.asarray(m.values("h_clump")))
            found[f"r_half end {name}"] = _mean_and_error(
                m.values("clump: half-mass radius at the end"))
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
    found = measure(models, params_class)
    floor = floor_rule(found)
    if floor is not None:
        edge, spread, ratio, error = floor
        out.append(checks.info(
            f"{PREFIX}: the floor rule (arithmetic void edge, floor halved / defaults)", ratio,
            "", f"{edge}; {spread} (K/H {rise(found, 'K/H', FLOOR_SETTING):+.2f}, S "
            f"{rise(found, 'S', FLOOR_SETTING):+.2f} standard errors); rule fixed before the "
            "runs, docs/mechanism_plan.md", error))
    clump = clump_floor_rule(found)
    if clump is not None:
        edges, spread, separation, ratio, error = clump
        out.append(checks.info(
            f"{PREFIX}: the clump's-floor rule (rise of E, the clump's floor halved over the "
            f"defaults, in standard errors; > {PINNING_SIGNIFICANCE:g}: the edges separate)",
            separation, "standard errors",
            f"{edges}; {spread} (K/H {rise(found, 'K/H', CLUMP_FLOOR_SETTING):+.2f}, S "
            f"{rise(found, 'S', CLUMP_FLOOR_SETTING):+.2f} standard errors); pinning there: "
            f"{found[CLUMP_FLOOR_SETTING]['pinning']}; arithmetic edge over the defaults' "
            f"{ratio:.3g} ± {error:.2g} (the relaxed clump is larger at the lower floor); rule "
            "fixed before the runs, docs/mechanism_plan.md"))
    for limit, label in LAG_SETTINGS.items():
        lag = lag_rule(found, limit)
        if lag is None:
            continue
        sigmas = {q: rise(found, q, label) for q in ("K/H", "S")}
        out.append(checks.info(
            f"{PREFIX}: the lag rule (rise with h's change held to {limit * 100:g}% per step, "
            f"larger of K/H and S, in standard errors; > {PINNING_SIGNIFICANCE:g}: supported)",
            max(sigmas.values()), "standard errors",
            f"{lag}: K/H {sigmas['K/H']:+.2f}, S {sigmas['S']:+.2f}; pinning there: "
            f"{found[label]['pinning']} (rule fixed before the runs, "
            "comparisons.drag.mechanism)"))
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
                  ("2 h_clump [kpc] (every mean's reach for a hot h at its rim or at h_clump)",
                   "2 h_clump"),
                  ("E (edge arithmetic / harmonic)", "E"),
                  ("E if the edge follows the mean", "E nominal"),
                  ("pinning rule", "pinning"),
                  *((f"hot h at the edge / h_hot, {m}", f"h_edge/h_hot {m}") for m in MEANS),
                  *((f"hot N_neigh at the edge, {m}", f"N_edge {m}") for m in MEANS),
                  *((f"h_clump [kpc], {m}", f"h_clump {m}") for m in MEANS),
                  *((f"clump half-mass radius at the end [kpc], {m}", f"r_half end {m}")
                    for m in MEANS),
                  *((f"remora force, {k}, {m} [(km/s)^2/Mpc]", f"{k} {m}")
                    for k in FORCE_KINDS for m in MEANS)]
    for title, key in quantities:
        cells = [found[label][key] for label in labels]
        lines.append(f"| {title} | " + " | ".join(
            c if isinstance(c, str) else _cell(*c) for c in cells) + " |")
    return "\n".join(lines) + "\n"
