"""The drag suite's first-page claims (comparisons/harness/claims.py): each statement of
Tittley, Pearce & Couchman 2001 that spf tests, with the paper's value, spf's, the verdict of
the rows it rests on, and its figure. Claims are found by the tier rows' names, which the row
builders (fixed_rows, decelerating_rows) make from the runs' parameters; a claim whose rows the
tier did not make is left out (a report of a smaller tier shows fewer claims).
"""

from reference import tittley2001 as paper

from ..harness.claims import PAPER, figure_of, from_rows, row_value, select
from ..harness.formatting import number, value_with_error
from . import ablation, cases

PRIMARY = f"T = {cases.PRIMARY_T:.0e} K"


def _judged(rows):
    return [r for r in rows if r["kind"] != "info"]


def _value(rows, text):
    """'label value' for each row, joined: the spf column of a claim."""
    return "; ".join(f"{label} {row_value(r)}" for label, r in text if r is not None)


def _first(rows, **select_by):
    found = select(rows, **select_by)
    return found[0] if found else None


def _case_figure(summaries, **parameters):
    """The figure of the first seed-0 run whose parameters include ``parameters``."""
    for s in summaries:
        p = s.get("parameters", {})
        if p.get("glass_seed", 0) == 0 and all(p.get(k) == v for k, v in parameters.items()):
            return figure_of(summaries, s["case"])
    return None, ""


def ablation_claim(rows, claims, scene):
    """One INFO claim (outside the headline's counts): for each paper claim the ablation
    follows, the option settings under which spf reproduces it, from the matrix's rows."""
    tier = {r["check"]: r for r in rows if r["case"] == "tier"}
    varied = [r for name, r in tier.items() if name.startswith("ablation [")]
    if not varied:
        return []
    found = ablation.outcomes({k: r["passed"] for k, r in tier.items()}, claims)
    measured = "; ".join(f"{claim.label}: {', '.join(holding) if holding else 'none'}"
                         for claim, holding in found)
    return [from_rows(PAPER, "ablation: the engine options (one at a time) under which the "
                      "claims spf misses hold", [{**r, "kind": "info"} for r in varied], scene,
                      reference="each claim's paper value (the matrix in this scene's section)",
                      measured=measured, note="measurements of the alternatives, not verdicts: "
                      "not counted in the headline")]


def fixed_claims(summaries, rows, scene):
    out = []
    tier = [r for r in rows if r["case"] == "tier" and not r["check"].startswith("ablation [")]
    eq4 = _first(tier, check="set 1: coefficient a of R_eff/h_ij = a M^-1/2")
    if eq4:
        out.append(from_rows(
            PAPER, "eq. 4: R_eff/h_ij = a M^-1/2 (set 1, Mach 0.2-2, both media)", [eq4], scene,
            reference=f"a = {paper.EQ4_COEFFICIENT.value} ± {paper.EQ4_COEFFICIENT.error} "
                      f"({paper.EQ4_COEFFICIENT.citation})",
            measured=f"a = {number(eq4['measured'], 3)} (combined error "
                     f"{number(eq4['tolerance'], 2)})",
            figure="figure2_reff_vs_mach.png",
            caption="Figure 2: spf's R_eff/h_ij against Mach number with the paper's eq. 4"))
    label = f"set 5 ({PRIMARY})"
    drags = [_first(tier, check=f"{label} drag, {name}") for name in ("kernel", "arithmetic",
                                                                       "harmonic")]
    if any(drags):
        out.append(from_rows(
            PAPER, f"set 5: the drags of three symmetrisations at Mach 1 ({PRIMARY})",
            [r for r in drags if r], scene,
            reference="kernel 1.4e36, arithmetic 1.0e36, harmonic 0.6e36 dyne (sec. 5.1.4)",
            measured=_value(tier, [(name, _first(tier, check=f"{label} drag, {name}: mean of 3")
                                    or r) for name, r in zip(("kernel", "arithmetic",
                                                              "harmonic"), drags)]),
            figure=_case_figure(summaries, symmetrisation="kernel",
                                temperature_k=cases.PRIMARY_T, clump_repulsion_kpc=0.0)[0]))
    ratios = [_first(tier, check=f"{label} drag ratio {a} / {b}")
              for a, b in (("kernel", "harmonic"), ("kernel", "arithmetic"))]
    if any(ratios):
        out.append(from_rows(PAPER, "set 5: the kernel-averaged drag is 2.4x the harmonic one "
                             "and 1.4x the arithmetic one", [r for r in ratios if r], scene,
                             reference="2.4 and 1.4 (sec. 5.1.4)",
                             measured=_value(tier, [("k/h", ratios[0]), ("k/a", ratios[1])])))
    order = [r for r in tier if r["check"].startswith(f"{label}: order")]
    between = [r for r in tier if r["check"].startswith(f"{label}: geometric drag between")]
    if order:
        steps = [r for r in tier if r["check"].startswith(f"{label}: (F_")]
        out.append(from_rows(PAPER, "set 5: drag order kernel > arithmetic > harmonic, "
                             "geometric between", order + between, scene,
                             reference="the order, each step resolved (sec. 5.1.4)",
                             measured="; ".join(f"{r['check'].split(': ', 1)[1].split(' /')[0]}"
                                                f" {number(r['measured'], 2)} σ" for r in steps)))
    label6 = f"set 6 ({PRIMARY})"
    set6 = [r for r in tier if r["check"].startswith(label6)]
    if set6:
        ratio = _first(tier, check=f"{label6} drag ratio compact / extended")
        section = _first(tier, check=f"{label6} cross-section ratio extended / compact")
        out.append(from_rows(
            PAPER, "set 6: a compact core drags 1.4x more than a spread clump", set6, scene,
            reference="compact 6.0e35, extended 4.2e35 dyne; cross-sections 1.6x (sec. 5.2.2)",
            measured=_value(tier, [("compact/extended", ratio), ("cross-sections", section)]),
            figure=_case_figure(summaries, temperature_k=cases.PRIMARY_T,
                                clump_repulsion_kpc=cases.SET6_REPULSION_KPC)[0]))
    remoras = [r for r in tier if r["check"].startswith("remoras at Mach")
               and "fixed velocity" in r["check"]]
    if remoras:
        out.append(from_rows(PAPER, "remoras around the subsonic fixed-velocity clumps",
                             remoras, scene, reference="44 at Mach 1/3 (sec. 5.2.1)",
                             measured=_value(tier, [("count (log10)", r) for r in
                                                    _judged(remoras)] or
                                             [("count", remoras[0])])))
    plateau = [r for r in tier if r["check"].startswith("open question")]
    if plateau:
        out.append(from_rows(PAPER, "open question: does R_eff/h_ij plateau below Mach 0.2?",
                             plateau, scene, reference="'may plateau ... not verified' (sec. 6)",
                             measured="; ".join(f"{r['check'].split('at ')[-1]}: "
                                                f"{value_with_error(r['measured'], r['tolerance'])}"
                                                for r in plateau if "R_eff/h_ij at" in r["check"])))
    return out + ablation_claim(rows, ablation.FIXED_CLAIMS, scene) + experiment_claims(rows,
                                                                                      scene)


def experiment_claims(rows, scene):
    """INFO claims (outside the headline's counts) for the experiments on the paper's
    mechanism: set 5's h-response and set 6 under each reading (issue 24)."""
    from . import h_response, set6_readings

    tier = {r["check"]: r for r in rows if r["case"] == "tier"}
    out = []
    lead = next((r for name, r in tier.items()
                 if name.startswith(f"{h_response.PREFIX}: the pinning lead")), None)
    if lead:
        out.append(from_rows(
            PAPER, "h-response: does a lagging h separate set 5's means? (the pinning lead)",
            [{**r, "kind": "info"} for name, r in tier.items()
             if name.startswith(h_response.PREFIX)], scene,
            reference="the paper's 'suddenly sees many more than N_SPH neighbours' (sec. 5.1.4) "
                      "presupposes a lag",
            measured=lead["reference"].split(" (criterion")[0],
            note="an experiment on the mechanism, not a verdict on the engine"))
    readings = [r for name, r in tier.items() if set6_readings.reading_of(name)]
    if readings:
        consistent = set6_readings.consistent_readings(
            {name: r["measured"] for name, r in tier.items()})
        # set 6's own claim under the reading(s) the paper's numbers point to (the ratio row
        # carries the paper's ratio as its expected value)
        ratios = [tier[name] for name in (set6_readings.row_name(reading, set6_readings.RATIO)
                                          for reading in consistent) if name in tier]
        out.append(from_rows(
            PAPER, "set 6 under each reading: which configuration gives the paper's 6.0e35?",
            [{**r, "kind": "info"} for r in readings], scene,
            reference="compact 6.0e35 dyne 'found earlier' (sec. 5.2.2)",
            measured="the paper's own numbers give it under "
                     + (", ".join(consistent) if consistent else "no reading tried")
                     + ("; there spf's compact / extended is "
                        + ", ".join(number(r["measured"], 3) for r in ratios)
                        + f" (paper {number(ratios[0]['expected'], 3)})" if ratios else ""),
            note="which reading the paper used is the question: info rows"))
    return out



TABLE_MACHS = ("1/3", "1", "2")


def decelerating_claims(summaries, rows, scene):
    out = []
    tier = [r for r in rows if r["case"] == "tier" and not r["check"].startswith("ablation [")]
    for table, what in ((1, "number density (set 2)"), (2, "mass density (set 3)")):
        for mach in TABLE_MACHS:
            found = [r for r in tier if r["check"].startswith("R_eff")
                     and f"vs Table {table}, Mach {mach}, x" in r["check"]]
            if not found:
                continue
            per_h = [r for r in found if r["check"].startswith("R_eff / h_ij")]
            velocity = 1000.0 if mach == "2" else 500.0
            temperature = 1e8 if mach == "1/3" else 1e7
            figure, caption = _case_figure(summaries, temperature_k=temperature,
                                           velocity_kms=velocity, number_density_factor=1,
                                           mass_density_factor=1,
                                           density_estimate="symmetrised",
                                           symmetrisation="arithmetic")
            out.append(from_rows(
                PAPER, f"Table {table}, Mach {mach}: R_eff against {what} x1, x2, x5",
                found, scene,
                reference="Tittley+2001 Table " + str(table) + ": R_eff/h_ij " + ", ".join(
                    f"x{r['check'].rsplit('x', 1)[1]} {number(r['expected'], 3)}"
                    for r in per_h),
                measured="R_eff/h_ij " + ", ".join(
                    f"x{r['check'].rsplit('x', 1)[1]} {number(r['measured'], 3)}"
                    for r in per_h), figure=figure, caption=caption))
    exponent = [r for r in tier if r["check"].startswith("set 3 (arithmetic): exponent")]
    if exponent:
        out.append(from_rows(PAPER, "set 3: the drag grows as rho_hot^(1/3)", exponent, scene,
                             reference="~1/3 (sec. 5.1.3), and the exponent of its own Table 2",
                             measured="; ".join(f"{r['check'].split('Mach ')[1].split(' (')[0]}"
                                                f": {number(r['measured'], 2)}"
                                                for r in exponent if "~1/3" in r["check"])))
    geometric = [r for r in tier if r["check"].startswith("set 3 (geometric): exponent")]
    if geometric:
        out.append(from_rows(PAPER, "open question: with geometric averaging, drag ~ "
                             "rho_hot^(2/3)?", geometric, scene,
                             reference="predicted, never run (sec. 5.1.3)",
                             measured="; ".join(f"{r['check'].split('Mach ')[1].split(' (')[0]}"
                                                f": {number(r['measured'], 2)}"
                                                for r in geometric)))
    remoras = [r for r in tier if r["check"].startswith("remoras at Mach")
               and "instantaneous" not in r["check"]]
    if remoras:
        third = _first(tier, check="remoras at Mach 1/3: log10 of the count (factor 2)")
        out.append(from_rows(PAPER, "remoras: 44 at Mach 1/3, none at Mach 1 and 2", remoras,
                             scene, reference="44, 0, 0 (sec. 5.2.1)",
                             measured=(f"{10 ** third['measured']:.0f} at Mach 1/3"
                                       if third and third["measured"] == third["measured"]
                                       else row_value(remoras[0]))))
    shell = [r for r in tier if r["check"].startswith("correlation shell at Mach 1/3")]
    if shell:
        height = _first(tier, check="correlation shell at Mach 1/3: log10 of the overabundance")
        out.append(from_rows(PAPER, "the hot particles' correlation shell: 100x just beyond "
                             "2 h_ij", shell, scene, reference="100x at ~2 h_ij (Fig. 6)",
                             measured=(f"{10 ** height['measured']:.3g}x" if height else "")))
    gather = [r for r in rows if r["check"].startswith("ablation [density_estimate=gather]: "
                                                        "remoras")]
    if gather:
        out.append(from_rows(PAPER, "open question: do the remoras follow the density "
                             "estimate? (gather density)", gather, scene,
                             reference="the paper ties them to the symmetrised density "
                                       "(sec. 5.2.1)", measured=row_value(gather[0])))
    return out + ablation_claim(rows, ablation.DECELERATING_CLAIMS, scene)
