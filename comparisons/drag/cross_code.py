"""The drag suite's cross-code section (issue 25): the paper, spf and SWIFT on the decelerating
clump, every number judged by the same rows.

SWIFT's runs are stored as reduced series (reference/peers/drag/SCHEME/*.hdf5, made by
benchmarks/swift_drag.py from spf's own initial files) and re-judged here by spf's scorer
(comparisons.harness.score_drag_reduced), so their rows are the ones ``spf score`` gives the
snapshots; the models' paper rows (Table 1 and 2 means, remoras, the shell) come from
drag.decelerating_rows.paper_rows, the function spf verify's tier applies to spf's own runs.
spf's side is its runs at the default setting (arithmetic, the paper's) and, where the tier ran
them, the x1 models with geometric symmetrisation (R_eff/h_ij only: the paper has no such
row). Each x1 model runs in both media (1e7 and 1e8 K) at the same Mach: the paper's (Table 1's)
and the other (cases.OTHER_MEDIUM_MODELS). eq. 4's coefficient is fitted to each code's x1
models in both media, as set 1's is, and eq. 4's premise, that R_eff/h_ij depends on the medium
only through Mach, is judged per Mach by the two media's difference, with a control: the same
test between two Mach numbers in the paper's media must fail.

Report code only: the scene reads it in its ``discussion`` hook, which the code hash leaves out.
"""

import functools
from pathlib import Path

import numpy as np

from reference import tittley2001 as paper

from . import cases, decelerating_rows, fixed_rows, runs, setup, stats

PEER_FOLDER = Path(__file__).resolve().parents[2] / "reference" / "peers" / "drag"
SCHEMES = {"minimal": "SWIFT minimal", "sphenix": "SWIFT SPHENIX"}
MACH_LABELS = ("1/3", "1", "2")
PAPER_MEDIUM = {label: t for label, t, _ in cases.SET2_MODELS}  # Table 1's medium per Mach
OTHER_MEDIUM = {label: t for label, t, _ in cases.OTHER_MEDIUM_MODELS}
# Two media at one Mach agree when their R_eff/h_ij differ by at most this many combined
# standard errors (each the fit's and the pooled realisation scatter over sqrt(n)): a correct
# code then fails one Mach in ~20 by chance, where one sigma would fail one in three.
MEDIUM_AGREEMENT_SIGMAS = 2.0
# The control: the same test between Mach 1/3 and Mach 1 in the paper's media, where eq. 4
# predicts a ratio of sqrt(3); a test that passes it cannot see a Mach dependence.
CONTROL_MACHS = ("1/3", "1")
FIGURE = "drag_cross_code.png"


@functools.lru_cache(maxsize=None)
def _peer_summaries(folder):
    from ..harness.score_drag_reduced import score_reduced

    out = {}
    for scheme, label in SCHEMES.items():
        files = sorted((Path(folder) / scheme).glob("*.hdf5"))
        out[label] = tuple(score_reduced(path)[1] for path in files)
    return out


def peer_summaries(folder=PEER_FOLDER):
    """{code label: (summary, ...)} of the stored SWIFT runs, each re-judged by spf's scorer."""
    return {k: list(v) for k, v in _peer_summaries(str(folder)).items() if v}


def x1_models(summaries, params_class, symmetrisation="arithmetic"):
    """{(Mach label, temperature K): Model} of the x1 models, in either medium, at the default
    setting but ``symmetrisation``."""
    axes = setup.ABLATION_OPTIONS
    models = runs.models_of(runs.runs_from(summaries, params_class))
    return {(runs.mach_label(m.params), float(m["temperature_k"])): m for m in models
            if runs.mach_label(m.params) is not None and m["symmetrisation"] == symmetrisation
            and m["number_density_factor"] == 1 and m["mass_density_factor"] == 1
            and runs.defaults_except(m.params, params_class,
                                     ("velocity_kms", "temperature_k", "symmetrisation"), axes)}


def ratio_point(model, scatter):
    """(R_eff/h_ij mean over the realisations, its error), as the tier's Table rows make it."""
    r_eff, r_err = decelerating_rows.mean_radius(model, "R_eff", scatter)
    h_ij = model.mean("h_ij")
    return r_eff / h_ij, r_err / h_ij


def agreement(a, b):
    """(b's R_eff/h_ij over a's, their difference in combined standard errors, agreed within
    MEDIUM_AGREEMENT_SIGMAS) of two points, or None when either is missing."""
    if a is None or b is None or not (np.isfinite(a["ratio"]) and np.isfinite(b["ratio"])):
        return None
    sigmas = abs(b["ratio"] - a["ratio"]) / float(np.hypot(a["error"], b["error"]))
    return b["ratio"] / a["ratio"], sigmas, bool(sigmas <= MEDIUM_AGREEMENT_SIGMAS)


def media(points):
    """{Mach label: agreement(paper medium, other medium)} where both ran, and the control,
    agreement(Mach 1/3, Mach 1) in the paper's media (which must fail)."""
    found = {label: agreement(points.get((label, PAPER_MEDIUM[label])),
                              points.get((label, OTHER_MEDIUM[label]))) for label in MACH_LABELS}
    low, high = CONTROL_MACHS
    control = agreement(points.get((low, PAPER_MEDIUM[low])),
                        points.get((high, PAPER_MEDIUM[high])))
    return {k: v for k, v in found.items() if v is not None}, control


def code_column(summaries, params_class, symmetrisation="arithmetic"):
    """One code's column: per x1 model (R_eff/h_ij, error, runs, remoras, V_end/V_0), its judged
    paper rows (arithmetic, the paper's media only) by name, eq. 4's coefficient over its x1
    models in both media, and the media's agreement per Mach with its control."""
    x1 = x1_models(summaries, params_class, symmetrisation)
    scatter, _ = decelerating_rows.radius_scatter(list(x1.values()), "R_eff")
    points = {}
    for key, m in x1.items():
        ratio, error = ratio_point(m, scatter)
        points[key] = {"ratio": ratio, "error": error, "n": m.n,
                         "mach": float(np.mean([runs.mach(r.params) for r in m.realisations])),
                         "remoras": m.values("remoras"),
                         "v_end": m.mean("V_end / V_0"),
                         "captured": m.mean("hot particles captured at the last sample"),
                         "half_mass_end_kpc": m.mean("clump: half-mass radius at the end")}
    rows = {}
    if symmetrisation == "arithmetic":
        models = [m for m in runs.models_of(runs.runs_from(summaries, params_class))
                  if cases.in_paper_medium(m.params)]
        rows = {r.check: r for r in decelerating_rows.paper_rows(
            [m for m in models if runs.setting(m.params, setup.ABLATION_OPTIONS)
             == runs.default_setting(params_class, setup.ABLATION_OPTIONS)],
            params_class, setup.ABLATION_OPTIONS)}
    use = [p for p in points.values() if np.isfinite(p["ratio"])]
    a, a_err = stats.fit_power_law_coefficient([p["mach"] for p in use],
                                               [p["ratio"] for p in use],
                                               [p["error"] for p in use], -0.5)
    agreed, control = media(points)
    return {"points": points, "rows": rows, "eq4": (a, a_err), "media": agreed,
            "control": control}


def columns(summaries, params_class, folder=PEER_FOLDER):
    """{code label: column} for spf (each symmetrisation run) and each stored SWIFT scheme."""
    out = {"spf arithmetic": code_column(summaries, params_class)}
    geometric = code_column(summaries, params_class, "geometric")
    if geometric["points"]:
        out["spf geometric"] = geometric
    for label, peer in peer_summaries(folder).items():
        out[label] = code_column(peer, params_class)
    return out


def _table_row(label):
    return f"R_eff / h_ij vs Table 1, Mach {label}, x1"


CLAIMS = (  # (what the paper says, the judged row's name)
    *((f"Table 1, Mach {label}: R_eff/h_ij = {paper.table_row(1, label, 1).r_eff_over_h_ij[0]}",
       _table_row(label)) for label in MACH_LABELS),
    ("remoras at Mach 1/3: 44 (within a factor "
     f"{fixed_rows.REMORA_COUNT_FACTOR:g})", "remoras at Mach 1/3: log10 of the count (factor "
     f"{fixed_rows.REMORA_COUNT_FACTOR:g})"),
    ("correlation shell at Mach 1/3: 100x overabundant",
     "correlation shell at Mach 1/3: log10 of the overabundance"),
)


def verdict(column, name):
    """True / False where the row was judged, None where it was not measured or not judged."""
    row = column["rows"].get(name)
    if row is None or not row.judged or not np.isfinite(row.measured):
        return None
    return bool(row.passed)


def eq4_verdict(column):
    a, a_err = column["eq4"]
    if not np.isfinite(a_err):
        return None
    return bool(abs(a - paper.EQ4_COEFFICIENT.value)
                <= np.hypot(a_err, paper.EQ4_COEFFICIENT.error))


def media_verdict(column):
    """True when every Mach run in both media agrees between them, None when none did."""
    found = column.get("media", {})
    return None if not found else all(agreed for _, _, agreed in found.values())


MEDIA_CLAIM = ("eq. 4's premise: at one Mach, R_eff/h_ij is the same in 1e7 and 1e8 K gas "
               f"(within {MEDIUM_AGREEMENT_SIGMAS:g} combined standard errors, every Mach)")


def control_sentence(cols):
    """The media test's control per code: Mach 1/3 against Mach 1 must fail it."""
    failed, passed = [], []
    for label, column in cols.items():
        control = column.get("control")
        if control is not None:
            (passed if control[2] else failed).append(f"{label} {control[1]:.1f} sigma")
    if not failed and not passed:
        return ""
    text = (f"Control (reported as one): the same test between Mach {CONTROL_MACHS[0]} and "
            f"Mach {CONTROL_MACHS[1]} in the paper's media, where eq. 4 predicts a ratio of "
            f"sqrt(3), must fail")
    if failed:
        text += f"; it fails in {', '.join(failed)}"
    if passed:
        text += (f"; it passes in {', '.join(passed)}, so there the test cannot tell a Mach "
                 "dependence from noise and its media verdict proves nothing")
    return text + "."


def side(column, name):
    """+1 / -1 where the judged row's value lies above / below the paper's, else None."""
    row = column["rows"].get(name)
    if verdict(column, name) is None or row.expected is None:
        return None
    return 1 if row.measured > row.expected else -1


def kind_of_miss(spf, peers, sides=()):
    """What a claim's verdicts imply: spf-specific, common to every scheme (SPH-generic at
    this resolution, or hydra-specific), SWIFT-specific, or scheme-dependent; ``sides`` (+1 /
    -1 per code that missed) tells a common miss from misses on both sides of the paper."""
    known = [v for v in peers if v is not None]
    if spf is None or not known:
        return "not decidable here (not measured in every code)"
    if spf and all(known):
        return "reproduced by spf and SWIFT"
    if not spf and all(known):
        return "spf-specific: SWIFT reproduces it"
    if not spf and not any(known):
        if len({s for s in sides if s is not None}) > 1:
            return ("missed by every scheme, but on both sides of the paper's value: "
                    "scheme-dependent, not a common SPH result")
        return ("missed by every scheme on the same side: SPH-generic at this resolution, or "
                "specific to hydra's set-up")
    if spf and not any(known):
        return "SWIFT-specific: spf reproduces it, SWIFT does not"
    return "scheme-dependent: the SWIFT schemes disagree"


def sentences(cols):
    """The claims SWIFT reproduces and misses, and what each miss implies, from the verdicts."""
    peers = [label for label in cols if label.startswith("SWIFT")]
    if not peers:
        return ""
    spf = cols["spf arithmetic"]
    judged = [(claim, verdict(spf, name), [verdict(cols[p], name) for p in peers],
               [side(cols[c], name) for c in ("spf arithmetic", *peers)])
              for claim, name in CLAIMS]

    def eq4_side(column):
        a = column["eq4"][0]
        return None if eq4_verdict(column) is None else (1 if a > paper.EQ4_COEFFICIENT.value
                                                         else -1)

    judged.append((f"eq. 4: a = {paper.EQ4_COEFFICIENT.value} +- "
                   f"{paper.EQ4_COEFFICIENT.error} across Mach, both media", eq4_verdict(spf),
                   [eq4_verdict(cols[p]) for p in peers],
                   [eq4_side(cols[c]) for c in ("spf arithmetic", *peers)]))
    judged.append((MEDIA_CLAIM, media_verdict(spf), [media_verdict(cols[p]) for p in peers],
                   [None] * (1 + len(peers))))
    word = {True: "reproduced", False: "missed", None: "not measured"}
    lines = []
    for claim, mine, theirs, sides in judged:
        swift = ", ".join(f"{p} {word[v]}" for p, v in zip(peers, theirs))
        lines.append(f"- {claim}: spf {word[mine]}; {swift}. "
                     f"{kind_of_miss(mine, theirs, sides)}.")
    reproduced = [c for c, _, t, _ in judged if t and all(v is True for v in t)]
    missed = [c for c, _, t, _ in judged if t and all(v is False for v in t)]
    head = (f"SWIFT ({' and '.join(peers)}) reproduces {len(reproduced)} of the paper's "
            f"{len(judged)} claims judged here"
            + (f" ({'; '.join(reproduced)})" if reproduced else "")
            + f" and misses {len(missed)} in every scheme"
            + (f" ({'; '.join(missed)})" if missed else "") + ".")
    control = control_sentence(cols)
    return head + "\n\n" + "\n".join(lines) + (f"\n\n{control}" if control else "")


def _medium(temperature):
    return f"{temperature:.0e} K".replace("e+0", "e")


def _agreement_cell(found, control):
    """'ratio (sigma, verdict)': the media pass when they agree; the control fails as it must
    when the two Mach numbers differ."""
    if found is None:
        return ""
    ratio, sigmas, agreed = found
    verdict = ("agree: the control is broken" if agreed else "differ, as they must") \
        if control else ("agree" if agreed else "differ")
    return f"{ratio:.2f} ({sigmas:.1f} sigma, {verdict})"


def _cell(point):
    if point is None or not np.isfinite(point["ratio"]):
        return ""
    return f"{point['ratio']:.2f} +- {point['error']:.2f} ({point['n']})"


def markdown(summaries, params_class, folder=PEER_FOLDER):
    """The section's markdown ('' when no SWIFT run is stored: then ``figure`` draws nothing
    either)."""
    cols = columns(summaries, params_class, folder)
    if len(cols) == 1 or not any(c.startswith("SWIFT") for c in cols):
        return ""
    labels = list(cols)
    head = ("| model | paper R_eff/h_ij | " + " | ".join(labels) + " |\n|---|---|"
            + "---|" * len(labels))
    body = []
    for label in MACH_LABELS:
        value, error = paper.table_row(1, label, 1).r_eff_over_h_ij
        for temperature, paper_cell in ((PAPER_MEDIUM[label], f"{value} +- {error}"),
                                        (OTHER_MEDIUM[label], f"({value}, other medium)")):
            body.append(f"| Mach {label}, {_medium(temperature)} | {paper_cell} | " + " | ".join(
                _cell(cols[c]["points"].get((label, temperature))) for c in labels) + " |")
    for label in MACH_LABELS:
        body.append(f"| Mach {label}: {_medium(OTHER_MEDIUM[label])} / "
                    f"{_medium(PAPER_MEDIUM[label])} (difference) | 1 | "
                    + " | ".join(_agreement_cell(cols[c]["media"].get(label), False)
                                 for c in labels) + " |")
    low, high = CONTROL_MACHS
    body.append(f"| control: Mach {high} / Mach {low}, paper's media (must differ) | eq. 4: "
                f"{runs.MACH_LABELS[low] ** 0.5 / runs.MACH_LABELS[high] ** 0.5:.2f} | "
                + " | ".join(_agreement_cell(cols[c]["control"], True) for c in labels) + " |")
    eq4 = [f"{cols[c]['eq4'][0]:.2f} +- {cols[c]['eq4'][1]:.2f}"
           if np.isfinite(cols[c]["eq4"][1]) else "" for c in labels]
    body.append(f"| eq. 4: a, both media | {paper.EQ4_COEFFICIENT.value} +- "
                f"{paper.EQ4_COEFFICIENT.error} | " + " | ".join(eq4) + " |")
    for label, expected in (("1/3", paper.REMORAS_MACH_THIRD), ("1", paper.REMORAS_MACH_1),
                            ("2", paper.REMORAS_MACH_2)):
        remoras = []
        for c in labels:
            p = cols[c]["points"].get((label, PAPER_MEDIUM[label]))
            values = p["remoras"] if p else np.array([])
            remoras.append(", ".join("n/a" if not np.isfinite(v) else f"{v:.0f}"
                                     for v in values))
        body.append(f"| remoras, Mach {label}, {_medium(PAPER_MEDIUM[label])} (per run) | "
                    f"{expected.value} | " + " | ".join(remoras) + " |")
    shells = [cols[c]["rows"].get("correlation shell at Mach 1/3: log10 of the overabundance")
              for c in labels]
    body.append("| shell 1 + xi, Mach 1/3 | 100 | " + " | ".join(
        f"{10 ** s.measured:.3g}" if s is not None and np.isfinite(s.measured) else "n/a"
        for s in shells) + " |")
    third = ("1/3", PAPER_MEDIUM["1/3"])
    for name, key, form in (("hot particles captured at the last sample", "captured", ".3g"),
                            ("V_end / V_0", "v_end", ".3f"),
                            ("clump half-mass radius at the end [kpc]", "half_mass_end_kpc",
                             ".2f")):
        body.append(f"| {name}, Mach 1/3 | | " + " | ".join(
            format(cols[c]["points"][third][key], form) if third in cols[c]["points"] else ""
            for c in labels) + " |")
    intro = ("### spf beside SWIFT on the decelerating clump (issue 25)\n\n"
             "SWIFT 2026.04 ran spf's own initial files of the x1 models (the relaxed clump in "
             "the glass), in the paper's medium for each Mach (Table 1's) and in the other one "
             "at the same Mach (the velocity scaled by the sound-speed ratio), "
             "minimal SPH and SPHENIX, with self-gravity, spf's units, softening "
             "and h floor, 52 neighbours and spf's Courant factor (reference/peers/drag/"
             "README.md); its snapshots, at spf's neighbourhood cadence (t_end/100), are "
             "judged by `spf score` with the rows spf's runs get. Cells: R_eff/h_ij (printed "
             "a0) as the mean of the runs (their number in brackets), with the fit's error "
             "and the pooled realisation scatter; n/a: no remora window (the clump did not "
             "travel one residence diameter after the transient). Where the paper has no "
             "model (the other medium) its column repeats Table 1's value at that Mach, which "
             "eq. 4 says holds in either medium; the media rows give the other medium's value "
             "over the paper medium's, with their difference in combined standard errors "
             f"(agreement: at most {MEDIUM_AGREEMENT_SIGMAS:g}). Without gravity and the "
             "clump's own temperature (1e4 K in both media) the two media at one Mach are one "
             "problem in rescaled units (velocities x sqrt(10), times / sqrt(10), lengths and "
             "masses unchanged), so a correct code must agree with itself there: the media rows "
             "test that the terms that do not rescale move no drag and that the code has no "
             "hidden dependence on the temperature. They are a consistency check of each "
             "code, not a test of the paper's physics. The figure of these rows "
             f"against Mach, {FIGURE}, follows this scene's discussion: drawn from this "
             "report's runs and the stored SWIFT series whenever the report is built "
             "(comparisons/report_hooks/drag_decelerating.py).\n\n")
    return intro + head + "\n" + "\n".join(body) + "\n\n" + sentences(cols) + "\n"


def _revisions(revisions, shown=2):
    """The spf revisions for a figure's footer: named when few, counted when many."""
    if not revisions:
        return "?"
    if len(revisions) <= shown:
        return ", ".join(sorted(revisions))
    return f"{len(revisions)} revisions (the runs table)"


def figure(summaries, params_class, out_dir, folder=PEER_FOLDER):
    """R_eff/h_ij against Mach for the paper (Table 1, x1), spf and SWIFT (filled: the paper's
    medium at that Mach, open: the other medium), with eq. 4; the path, or None when there is
    nothing to plot (the signature of a scene's tier_figure)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cols = columns(summaries, params_class, folder)
    if not any(c.startswith("SWIFT") for c in cols):
        return None
    fig, ax = plt.subplots(figsize=(6.5, 4.8))
    table = [(runs.MACH_LABELS[label], *paper.table_row(1, label, 1).r_eff_over_h_ij)
             for label in MACH_LABELS]
    ax.errorbar([t[0] for t in table], [t[1] for t in table], [t[2] for t in table], fmt="k*",
                ms=10, label="paper, Table 1 (x1)")
    markers = {"spf arithmetic": "o", "spf geometric": "D", "SWIFT minimal": "s",
               "SWIFT SPHENIX": "^"}
    for k, (label, col) in enumerate(cols.items()):
        shift = 1.0 + 0.03 * (k - 1.5)  # side by side at each Mach
        for other, fill in ((False, "full"), (True, "none")):
            pts = [p for (mach, t), p in col["points"].items() if np.isfinite(p["ratio"])
                   and (t != PAPER_MEDIUM[mach]) == other]
            if pts:
                step = shift * (1.012 if other else 1.0)  # beside its own medium's point
                ax.errorbar([p["mach"] * step for p in pts], [p["ratio"] for p in pts],
                            [p["error"] for p in pts], fmt=markers.get(label, "x"),
                            color=f"C{k}", fillstyle=fill,
                            label=label + (", other medium" if other else ""))
    mach = np.logspace(-0.6, 0.4, 50)
    ax.plot(mach, paper.EQ4_COEFFICIENT.value * mach ** -0.5, "k--", lw=0.8,
            label="eq. 4: 2.4 M^-1/2")
    ax.axhline(2.0, color="0.6", ls=":", label="R_eff = 2 h_ij")
    ax.set(xscale="log", yscale="log", xlabel="Mach", ylabel="R_eff / h_ij (printed a0)",
           title="Decelerating clump (x1): the paper, spf and SWIFT")
    ax.legend(fontsize=7)
    peers = peer_summaries(folder)
    swift = {s["code"].get("revision", "") for group in peers.values() for s in group}
    mine = {s.get("git_revision") or s.get("revision", "") for s in summaries} - {"", None}
    fig.text(0.01, 0.005, f"SWIFT 2026.04 ({', '.join(sorted(swift)) or '?'}): minimal SPH "
             "and SPHENIX, cubic spline, 52 neighbours\nspf runs at "
             f"{_revisions(mine)} | printed a0", fontsize=6, color="0.35")
    fig.tight_layout(rect=(0, 0.045, 1, 1))
    path = Path(out_dir) / FIGURE
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
