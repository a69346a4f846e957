"""The drag suite's report text, generated from the runs and their rows: every number is read
from the rows it describes and every sentence that states a verdict is chosen by that verdict.
A paragraph whose rows the tier did not produce is left out; a scene whose tier ran none of the
cases its text is about gets "".
"""

import numpy as np

from reference import tittley2001 as paper

from ..common import checks
from . import ablation
from . import cases
from . import cross_code
from . import decelerating_rows
from . import diagnostics
from . import fixed_rows
from . import h_response
from . import mechanism
from . import remora_sensitivity
from . import runs
from . import set6_readings
from . import stats
from .run_checks import ALTERNATIVE, MIN_BLOCK_OVER_AUTOCORRELATION, MIN_TRAVEL_HIJ

PRIMARY = f"T = {cases.PRIMARY_T:.0e} K"
ALT = f"T = {cases.ALTERNATIVE_T:.0e} K"


def _checks(rows):
    """Rows as Checks (spf verify hands over result rows as dicts)."""
    return [r if isinstance(r, checks.Check) else checks.from_row(r) for r in rows]


def _tier(rows):
    return {r.check: r for r in _checks(rows) if r.case in ("", "tier")}


def _g(x, digits=3):
    return f"{x:.{digits}g}" if np.isfinite(x) else "nan"


def _pm(check, digits=2):
    """'value +- error' of an info row (its tolerance holds the error)."""
    error = f" +- {_g(check.tolerance, digits)}" if np.isfinite(check.tolerance) else ""
    return f"{_g(check.measured)}{error}"


def _within(check):
    return "within" if check.passed else "outside"


def _verdict(check):
    return "PASS" if check.passed else "FAIL"


def _paragraphs(parts):
    return "\n\n".join(p for p in parts if p)


def _criteria():
    return (f"Pass criteria. A row with a paper error passes when |measured - expected| is "
            f"within the combined error, sqrt(paper's^2 + ours^2); where the paper gives none, "
            f"the row names the tolerance the code states with its reason (set-5 and set-6 "
            f"drags {fixed_rows.SET5_DRAG_RELATIVE_TOLERANCE:.0%}, drag and cross-section ratios "
            f"{fixed_rows.RATIO_RELATIVE_TOLERANCE:.0%}, remora counts within a factor "
            f"{fixed_rows.REMORA_COUNT_FACTOR:g} of 44, a step of the symmetrisation order "
            f"beyond {fixed_rows.ORDER_SIGNIFICANCE:g} standard errors). Every comparison reads "
            "the drag law with the printed a0 = 1e-9 cm and set 5 and set 6 in the 1e8 K medium "
            "(docs/design.md, 'Drag law'); rows starting 'alternative reading (a0 = 1e-10 cm)' "
            "repeat a comparison under the other reading as info, with the paper's value as "
            "expected and the combined 1-sigma error as tolerance, and count in no verdict. A "
            "run too short to measure what it claims fails its 'run length' rows (fewer than "
            f"10 steps per block, blocks shorter than {MIN_BLOCK_OVER_AUTOCORRELATION:g} "
            f"autocorrelation times, less than {MIN_TRAVEL_HIJ:g} h_ij of travel, or no remora "
            "window).")


def _run_length(rows):
    rules = [r for r in _checks(rows) if r.check.startswith("run length") and r.judged]
    if not rules:
        return ""
    failed = [r for r in rules if not r.passed]
    cases_failed = sorted({r.case for r in failed})
    if not failed:
        return (f"Run length. All {len(rules)} run-length rows of the judged runs pass: every "
                "run was long enough to measure what it claims.")
    return (f"Run length. {len(failed)} of {len(rules)} run-length rows fail, in "
            f"{len(cases_failed)} run(s) ({'; '.join(cases_failed)}): their paper rows measure "
            "too short a stretch to be trusted, whatever their own verdicts.")


def _ablation_conclusions(rows, claims):
    """Per claim: the settings under which it passes, and the claims none reproduces."""
    tier = _tier(rows)
    if not any(name.startswith("ablation [") for name in tier):
        return ""
    lines, never = [], []
    for claim, holding in ablation.outcomes({k: r.passed for k, r in tier.items()}, claims):
        if holding:
            lines.append(f"{claim.label}: reproduced under {', '.join(holding)}.")
        else:
            never.append(claim.label)
    if never:
        lines.append("No setting tried reproduces: " + "; ".join(never) + ".")
    if not lines:
        return ""
    return "Ablation (one option changed at a time from the defaults). " + " ".join(lines)


def fixed_discussion(summaries, rows):
    tier = _tier(rows)
    if not any(name.startswith(("set 1", "set 5", "set 6", "remoras", ALTERNATIVE, "ablation"))
               for name in tier):
        return ""
    parts = [_criteria()]
    scatter = tier.get("realisation scatter of one drag (relative)")
    excess = tier.get("realisation scatter beyond the block error (relative)")
    if scatter and excess:
        parts.append(f"Errors. Our error on a drag is the standard error of "
                     f"{stats.BLOCKS} block means of its time series. Independent realisations "
                     f"of glass and clump scatter by {scatter.measured:.1%} per drag "
                     f"({scatter.reference.split('; ')[0].split(', pooled, ')[-1]}), "
                     f"{excess.measured:.1%} beyond the block noise; that excess is added to "
                     "every set-1 point and carried through the drag law.")
    a = tier.get("set 1: coefficient a of R_eff/h_ij = a M^-1/2")
    alt_a = tier.get(ALTERNATIVE + "set 1: coefficient a of R_eff/h_ij = a M^-1/2")
    if a:
        text = (f"Set 1 (eq. 4). Over set 1 spf gives R_eff/h_ij = {_g(a.measured)} M^-1/2, "
                f"{_within(a)} the combined error of the paper's 2.4 +- 0.2 ({_verdict(a)})")
        if alt_a:
            sigmas = abs(alt_a.measured - alt_a.expected) / alt_a.tolerance
            text += (f"; under the alternative reading the same drags give {_g(alt_a.measured)} "
                     f"M^-1/2, {sigmas:.1f} standard errors from 2.4")
        plateau = [r for name, r in tier.items() if name.startswith("open question: d ln")]
        for r in plateau:
            text += (f". Below Mach 0.2 (the paper's open question of a plateau) the slope "
                     f"d ln(R_eff/h_ij)/d ln M is {_pm(r)} at "
                     f"{r.check.rsplit(', ', 1)[-1]} (eq. 4: -0.5; a plateau: 0)")
        parts.append(text + ".")
    label = f"set 5 ({PRIMARY})"
    drags = [tier.get(f"{label} drag, {name}") for name in fixed_rows.SET5_PAPER]
    if any(drags):
        listed = ", ".join(f"{name} {_g(r.measured)} dyne ({_verdict(r)} against "
                           f"{_g(r.expected)})" for name, r in zip(fixed_rows.SET5_PAPER, drags)
                           if r)
        text = f"Set 5 in the 1e8 K medium (sec. 5.1.4). Mean drags: {listed}."
        ratio = tier.get(f"{label} drag ratio kernel / harmonic")
        order = next((r for n, r in tier.items() if n.startswith(f"{label}: order")), None)
        if ratio:
            text += (f" Kernel over harmonic is {_g(ratio.measured)} against the paper's 2.4, "
                     f"{_within(ratio)} {fixed_rows.RATIO_RELATIVE_TOLERANCE:.0%} "
                     f"({_verdict(ratio)}).")
        if order:
            steps = [(t, b, tier.get(f"{label}: (F_{t} - F_{b}) / its standard error"))
                     for t, b in (("kernel", "arithmetic"), ("arithmetic", "harmonic"))]
            resolved = ", ".join(f"{t} - {b} = {_g(s.measured, 2)} standard errors"
                                 for t, b, s in steps if s)
            text += (" The order kernel > arithmetic > harmonic is "
                     + ("resolved" if order.passed else "not resolved")
                     + f" ({_verdict(order)}; {resolved}).")
        parts.append(text)
    label6 = f"set 6 ({PRIMARY})"
    ratio6 = tier.get(f"{label6} drag ratio compact / extended")
    section6 = tier.get(f"{label6} cross-section ratio extended / compact")
    if ratio6 and section6:
        parts.append(
            f"Set 6 in the 1e8 K medium (sec. 5.2.2). The repulsion widens the clump's "
            f"cross-section by {_g(section6.measured)} (paper 1.6, {_verdict(section6)}); the "
            f"compact clump drags {_g(ratio6.measured)} times the extended one (paper 1.43, "
            f"{_verdict(ratio6)}): "
            + ("a compact core raises the drag, as the paper found." if ratio6.measured > 1 else
               "in spf the drag follows the cross-section, and the paper's 'a compact core "
               "doubles the drag' is not reproduced."))
    counts = [r for name, r in tier.items() if name.startswith("remoras at Mach 0.33 (fixed")]
    if counts:
        listed = "; ".join(f"{r.check.split('(fixed velocity, ')[1].split(')')[0]}: "
                           + (f"{_g(10 ** r.measured)}" if np.isfinite(r.measured) else
                              "not counted (no remora window)") + f" ({_verdict(r)})"
                           for r in counts)
        parts.append(f"Remoras about the fixed-velocity Mach 1/3 clumps (sec. 5.2.1, by the "
                     f"criterion of DragParams): mean counts {listed}, against the 44 of the "
                     "paper's decelerating run within a factor "
                     f"{fixed_rows.REMORA_COUNT_FACTOR:g}.")
    parts.append(_run_length(rows))
    parts.append(_ablation_conclusions(rows, ablation.FIXED_CLAIMS))
    parts.append(_h_response(summaries))
    parts.append(_mechanism(summaries))
    parts.append(_set6_readings(tier))
    return _paragraphs(parts)


def _set6_readings(tier):
    """Set 6 under each reading: a table from the tier rows, and which reading the paper's
    own numbers support."""
    labels = list(dict.fromkeys(filter(None, map(set6_readings.reading_of, tier))))
    if not labels:
        return ""

    def value(label, what):
        row = tier.get(set6_readings.row_name(label, what))
        return _g(row.measured) if row is not None and np.isfinite(row.measured) else "-"

    lines = ["| reading | spf compact [dyne] | spf extended [dyne] | compact / extended "
             "(paper 1.43) | the paper's own drag here / 6.0e35 |", "|---|---|---|---|---|"]
    for label in labels:
        lines.append(f"| {label} | {value(label, 'drag, compact')} | "
                     f"{value(label, 'drag, extended')} | "
                     f"{value(label, set6_readings.RATIO)} | "
                     f"{value(label, set6_readings.OWN)} |")
    consistent = set6_readings.consistent_readings({n: r.measured for n, r in tier.items()})
    ratios = [tier.get(set6_readings.row_name(label, set6_readings.RATIO)) for label in labels]
    above = [label for label, r in zip(labels, ratios) if r is not None and r.measured > 1.0]
    text = (f"Set 6 under each reading the paper allows (issue 24; info rows, "
            f"comparisons.drag.set6_readings). The paper's compact drag, 6.0e35 dyne 'found "
            f"earlier', agrees with its own numbers at that configuration (within "
            f"{set6_readings.TOLERANCE:.0%}) under "
            + (", ".join(consistent) if consistent else "no reading tried")
            + ". In spf the compact clump drags more than the extended one under "
            + (", ".join(above) if above else "no reading") + ".")
    return text + "\n\n" + "\n".join(lines)


def _mechanism(summaries):
    """The mechanism's diagnostics per setting of set 5, its rules' verdicts and its table
    (comparisons.drag.mechanism)."""
    from ..scenes import drag_fixed

    found = mechanism.measure(ablation.claiming_models(summaries, drag_fixed.Params),
                              drag_fixed.Params)
    if not found:
        return ""
    lines = []
    for label, f in found.items():
        edges = ", ".join(f"{m} {_g(f[f'edge {m}'][0])}" for m in mechanism.MEANS)
        nominal = ", ".join(_g(f[f"nominal {m}"][0]) for m in mechanism.MEANS)
        lines.append(f"- {label}: void edges {edges} kpc against nominal 2 h_ij {nominal} kpc; "
                     f"E = {_g(f['E'][0])} ± {_g(f['E'][1])} (pinned 1, following the mean "
                     f"{_g(f['E nominal'][0])}): {f['pinning']}; 2 h_clump "
                     f"{_g(f['2 h_clump'][0])} kpc; K/H {_g(f['K/H'][0])}; hot h at the edge / "
                     f"h_hot {_g(f['h_edge/h_hot arithmetic'][0])} (arithmetic).")
    floor = mechanism.floor_rule(found)
    verdicts = []
    if floor is not None:
        verdicts.append(f"with the medium's floor halved, {floor[0]} and {floor[1]} (edge ratio "
                        f"{_g(floor[2])} ± {_g(floor[3])})")
    clump = mechanism.clump_floor_rule(found)
    if clump is not None:
        verdicts.append(
            f"with the clump's floor halved and the medium's kept, {clump[0]} (E moved by "
            f"{clump[2]:+.2f} standard errors; pinning there: "
            f"{found[mechanism.CLUMP_FLOOR_SETTING]['pinning']}) and {clump[1]} (the "
            f"arithmetic edge over the defaults' {_g(clump[3])} ± {_g(clump[4])}; the clump "
            "relaxes larger at the lower floor)")
    for limit in cases.MECHANISM_H_CHANGE_LIMITS:
        lag = mechanism.lag_rule(found, limit)
        if lag is not None:
            verdicts.append(f"with h's change held to {limit * 100:g}% per step, the lead is {lag} "
                            f"(K/H {_g(found[mechanism.LAG_SETTINGS[limit]]['K/H'][0])})")
    return ("The drag mechanism (issue 24; every drag run records the hot gas about the clump, "
            "comparisons.drag.diagnostics; the void edge is where the stacked density of hot "
            f"particles first reaches {diagnostics.EDGE_LEVEL:g} of the mean, and the "
            "rules were fixed before the runs in docs/mechanism_plan.md, which also shows why a "
            "hot particle whose h holds the clump at its kernel's rim, or sits at the clump's "
            "h, interacts with it inside 2 h_clump in every mean)"
            + (": " + "; ".join(verdicts) if verdicts else "") + ".\n\n" + "\n".join(lines)
            + "\n\n" + mechanism.markdown(found))


def _h_response(summaries):
    """The h-response experiment's paragraph and table (comparisons.drag.h_response)."""
    from ..scenes import drag_fixed

    params_class = drag_fixed.Params
    models = ablation.claiming_models(summaries, params_class)
    found = h_response.measure(models, params_class)
    outcome = h_response.verdict(found)
    if outcome is None:
        return ""
    kh, s = (h_response.rise(found, q) for q in ("K/H", "S"))
    exact = found.get("exact h")
    bracket = (f" With h solved every step (no lag) K/H is {_g(exact['K/H'][0])} and S "
               f"{_g(exact['S'][0])}." if exact else "")
    return (f"The h-response experiment (issue 24; set 5, all four means, criterion fixed "
            f"before the runs in comparisons.drag.h_response). Doubling the step moves the "
            f"clump {_g(found['courant x2']['approach'][0])} kpc per h update instead of "
            f"{_g(found['defaults']['approach'][0])}; against the defaults, the kernel/harmonic "
            f"ratio moves by {kh:+.2f} and R_eff arithmetic/harmonic by {s:+.2f} standard "
            f"errors (from {_g(found['defaults']['K/H'][0])} to "
            f"{_g(found['courant x2']['K/H'][0])}, and from {_g(found['defaults']['S'][0])} to "
            f"{_g(found['courant x2']['S'][0])}, where R_eff following h_ij would give "
            f"{_g(found['defaults']['S nominal'][0])}). The pinning lead is **{outcome}** "
            f"(a rise above {h_response.LEAD_SIGNIFICANCE:g} standard errors supports it)."
            + bracket + "\n\n" + h_response.markdown(found))


def _poisson_sentence(model):
    """What the last sample's peak bin means (the '6 particles' question)."""
    found = model.mean("correlation shell, last sample: hot particles in the peak bin")
    expected = model.mean("correlation shell, last sample: hot particles a uniform medium puts "
                          "there")
    probability = model.mean("correlation shell, last sample: Poisson probability of that many")
    if not np.isfinite(found):
        return ""
    bins = next((int(r["reference"].split("; ")[1].split()[0])
                 for r in model.realisations[0].summary["checks"]
                 if r["check"].endswith("Poisson probability of that many")), 0)
    return (f" In one snapshot (the last sample) the peak bin holds {found:.1f} hot particles "
            f"(mean over {model.n} runs) where a uniform medium puts {_g(expected, 2)}: a "
            f"Poisson count of that mean reaches it with probability {_g(probability, 2)} per "
            f"bin, so among the {bins} bins searched about {_g(bins * probability, 2)} would by "
            "chance; a count like that is "
            + ("noise, not a shell" if bins * probability > 0.05 else
               "more than noise in a uniform medium (the medium near a clump is not uniform)")
            + ". Stacking the window's samples is what tells a lasting shell from it.")


def decelerating_discussion(summaries, rows):
    tier = _tier(rows)
    if not any(name.startswith(("R_eff", "set 3", "remoras", "correlation", "ablation",
                                ALTERNATIVE)) for name in tier):
        return ""
    parts = [_criteria()]
    scatter = tier.get("realisation scatter of one fitted R_eff (relative)")
    if scatter:
        parts.append(f"Errors. Our error on a fitted R_eff is the fit's plus the scatter "
                     f"between realisations of glass and clump, {scatter.measured:.1%} per fit "
                     "(printed a0), pooled over the models run more than once.")
    table = [r for name, r in tier.items() if name.startswith("R_eff / h_ij vs Table")]
    if table:
        passed = sum(r.passed for r in table)
        listed = "; ".join(f"{r.check.split('vs ')[1]}: {_g(r.measured)} "
                           f"against {_g(r.expected)} ({_verdict(r)})" for r in table)
        parts.append(f"Tables 1 and 2 (printed a0; each model once, as the mean of its "
                     f"realisations where it has several). R_eff/h_ij: "
                     f"{listed}. {passed} of {len(table)} within the combined error.")
    exponents = [r for name, r in tier.items() if name.startswith("set 3 (") and r.judged]
    if exponents:
        listed = "; ".join(f"{r.check.split(': exponent of drag vs rho_hot, ')[1]}: "
                           f"{_g(r.measured)} against {_g(r.expected)} ({_verdict(r)})"
                           for r in exponents)
        parts.append(f"Set 3's exponent of drag against rho_hot (F ~ rho^n through eq. 1). "
                     f"{listed}.")
    models = ablation.claiming_models(summaries, _params_class(summaries))
    third = [m for m in models if ablation._x1_third(m)
             and runs.setting(m.params, tuple(cases.ABLATION_AXES))
             == runs.default_setting(_params_class(summaries), tuple(cases.ABLATION_AXES))
             and m["symmetrisation"] == "arithmetic"]
    count = tier.get("remoras at Mach 1/3: log10 of the count (factor "
                     f"{fixed_rows.REMORA_COUNT_FACTOR:g})")
    if count and third:
        m = third[0]
        instant = tier.get("remoras at Mach 1/3: instantaneous count (one sample)")
        shell = tier.get("correlation shell at Mach 1/3: log10 of the overabundance")
        excess = tier.get("correlation shell at Mach 1/3: excess over its block error")
        values = m.values("remoras")
        criterion = ("By the criterion of DragParams (resident within 3 h_ij over the clump's "
                     "last residence diameter of travel, moving less than half as far relative "
                     "to it as it moved) ")
        if np.all(np.isfinite(values)):
            counts = ", ".join(f"{c:.0f}" for c in values)
            text = (f"Remoras and the shell (sec. 5.2.1, Figs. 5-6). {criterion}the "
                    f"{m.n} Mach 1/3 runs hold {counts} remoras ({_verdict(count)} against 44 "
                    f"within a factor {fixed_rows.REMORA_COUNT_FACTOR:g})")
        else:
            missing = int(np.sum(~np.isfinite(values)))
            text = (f"Remoras and the shell (sec. 5.2.1, Figs. 5-6). {criterion}the remoras "
                    f"cannot be counted in {missing} of the {m.n} Mach 1/3 runs: the clump did "
                    "not travel one residence diameter after the transient, so there is no "
                    f"window ({_verdict(count)})")
        if instant:
            text += (f"; {_g(instant.measured, 2)} pass the instantaneous criterion at the last "
                     "sample alone")
        text += "."
        if shell and np.isfinite(shell.measured):
            peak = 10 ** shell.measured
            text += (f" The correlation of hot particles about the clump, stacked over the "
                     f"window's samples, peaks at 1 + xi = {_g(peak)} (paper 100, "
                     f"{_verdict(shell)})")
            if excess:
                text += f", {_g(excess.measured, 2)} block errors above 1"
            height = tier.get("correlation shell at Mach 1/3: a shell of the paper's height in "
                              "block errors")
            if height and np.isfinite(height.measured):
                text += (f"; a shell of the paper's height would stand "
                         f"{_g(height.measured, 2)} block errors above 1, so the stack tells "
                         "it from noise")
            text += "."
        text += _poisson_sentence(m)
        parts.append(text)
    parts.append(_run_length(rows))
    parts.append(_ablation_conclusions(rows, ablation.DECELERATING_CLAIMS))
    # the paper, spf and SWIFT side by side (issue 25; reference/peers/drag)
    parts.append(cross_code.markdown(summaries, _params_class(summaries)))
    # the remora count against its criterion, on the stored records (issue 24 item 4)
    parts.append(remora_sensitivity.markdown(remora_sensitivity.sweeps(),
                                             _params_class(summaries)))
    return _paragraphs(parts)


def _params_class(summaries):
    from ..scenes import drag_decelerating, drag_fixed

    scene = (summaries[0].get("scene") if summaries else None) or "drag_decelerating"
    return drag_fixed.Params if scene == "drag_fixed" else drag_decelerating.Params


def tables_side_by_side(summaries, params_class):
    """Markdown: the paper's Tables 1 and 2 next to spf's means over realisations (default
    setting), with both readings."""
    axes = tuple(cases.ABLATION_AXES)
    default = runs.default_setting(params_class, axes)
    models = [m for m in decelerating_rows.paper_models(
        ablation.claiming_models(summaries, params_class), params_class, axes)
        if runs.setting(m.params, axes) == default]
    if not models:
        return ""
    lines = []
    for table, title in ((1, "Table 1 (set 2: number density x1, x2, x5 at fixed mass density)"),
                         (2, "Table 2 (set 3: mass density x1, x2, x5 at fixed particle mass)")):
        lines += [f"### {title}", "",
                  "| Mach | factor | paper R_eff [Mpc] | spf R_eff, printed a0 | spf R_eff, "
                  "a0 = 1e-10 cm | paper R_eff/h_ij | spf R_eff/h_ij | runs | spf h_clump, "
                  "h_hot, h_ij [kpc] |", "|---|---|---|---|---|---|---|---|---|"]
        for m in models:
            for row in decelerating_rows.table_rows_of(m.params):
                if row.table != table:
                    continue
                value, error = row.r_eff_mpc_read
                h = [m.mean(name) for name in ("h_clump", "h_hot", "h_ij")]
                lines.append(
                    f"| {row.mach_label} | x{row.factor} | {value} +- {error:g} | "
                    f"{m.mean('R_eff'):.3f} | {m.mean(ALTERNATIVE + 'R_eff'):.3f} | "
                    f"{row.r_eff_over_h_ij[0]} +- {row.r_eff_over_h_ij[1]} | "
                    f"{m.mean('R_eff') / h[2]:.2f} | {m.n} | "
                    f"{h[0] * 1e3:.0f}, {h[1] * 1e3:.0f}, {h[2] * 1e3:.0f} |")
        lines.append("")
    if any(row.table == 2 for m in models for row in decelerating_rows.table_rows_of(m.params)):
        lines.append(f"Table 2's R_eff errors are read as +- {paper.TABLE2_R_EFF_ERROR_READ:g} "
                     "Mpc, the error its R_eff/h columns imply (printed +- 0.1).")
    return "\n".join(lines) + "\n"

