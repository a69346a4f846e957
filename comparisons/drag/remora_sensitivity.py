"""How the remora count depends on its criterion (issue 24 item 4; issue 25's cadence question),
from stored neighbourhood records: spf's own Mach-1/3 x1 run and SWIFT's, reduced to the
neighbours within 1.05 x the default residence radius at every sample
(reference/peers/drag, comparisons.harness.score_drag_reduced).

The paper gives no numeric criterion for a remora (sec. 5.2.1: "particles that are swept up and
carried along with the clump"). spf's (comparisons.drag.remoras, its parameters in
comparisons.drag.setup.DragParams, fixed before any count was made) has four knobs and a
sampling cadence; each is varied here one at a time about the default, the others held:

- ``radius``: the residence radius in arithmetic h_ij (default 3); the window's travel is tied
  to it, as in the criterion (``remora_window_diameters`` residence diameters);
- ``comoving``: the largest displacement relative to the clump, as a fraction of the clump's
  own displacement over the window (default 0.5);
- ``window``: the window's travel in residence diameters (default 1);
- ``residence``: the fraction of the window's inner samples a particle must spend inside the
  radius (default 1: every sample, as count_remoras);
- ``cadence``: every k-th neighbourhood sample kept (default 1: all of them), ending at the last.

A window must hold remoras.MIN_WINDOW_SAMPLES samples, the run's own rule (run_checks), else the
count is NaN (n/a). At the default point the count equals the run's own in-run count (a known
answer, tests/test_remora_sensitivity.py). Only radii up to the kept radius can be counted: the
records hold nothing beyond it (NaN).

Report code only: read by comparisons.drag.report_text and the scene's report companion.
"""

import functools
import math
from pathlib import Path

import numpy as np

from reference import tittley2001 as paper

from ..common import checks
from . import remoras
from .fixed_rows import REMORA_COUNT_FACTOR
from .run_checks import arithmetic_h_ij

PEER_FOLDER = Path(__file__).resolve().parents[2] / "reference" / "peers" / "drag"
RUNS = {"spf arithmetic": "spf", "SWIFT minimal": "minimal", "SWIFT SPHENIX": "sphenix"}
MODEL = "M=1_3_x1"  # the model the paper counts its 44 remoras in (sec. 5.2.1)
FIGURE = "remora_sensitivity.png"

# The values tried per knob (the default among them); radii stop at the default, the kept one.
AXES = {
    "radius": (1.5, 2.0, 2.5, 3.0),
    "comoving": (0.1, 0.25, 0.5, 0.75, 1.0),
    "window": (0.25, 0.5, 1.0, 1.5, 2.0),
    "residence": (0.5, 0.75, 0.9, 1.0),
    "cadence": (1, 2, 4, 5, 10),
}
LABELS = {
    "radius": "residence radius [h_ij]",
    "comoving": "co-motion: displacement / clump's",
    "window": "window travel [residence diameters]",
    "residence": "fraction of samples inside",
    "cadence": "every k-th sample",
}


def subsampled(record, every):
    """The record at every ``every``-th sample, counted back from the last."""
    if every == 1:
        return record
    keep = np.arange(len(record["time"]) - 1, -1, -every)[::-1]
    out = {k: record[k][keep] for k in ("time", "centre", "velocity", "pair_counts",
                                        "n_members", "n_others")}
    out["bins"] = record["bins"]
    offsets = record["offsets"]
    spans = [np.arange(offsets[k], offsets[k + 1]) for k in keep]
    pick = np.concatenate(spans) if spans else np.zeros(0, np.int64)
    out["offsets"] = np.concatenate([[0], np.cumsum([len(s) for s in spans])]).astype(np.int64)
    for k in ("ids", "position", "relative_velocity"):
        out[k] = record[k][pick]
    return out


def count(record, box, residence_radius, window, comoving, residence=1.0):
    """Remoras over ``window``: inside ``residence_radius`` at both ends and in at least
    ``residence`` of the inner samples, displaced relative to the clump by less than
    ``comoving`` of its travel (residence 1: remoras.count_remoras)."""
    ids_first, x_first, _ = remoras.neighbours(record, window.first)
    ids_last, x_last, _ = remoras.neighbours(record, window.last)
    first = {i: x for i, x in zip(ids_first, x_first) if np.linalg.norm(x) < residence_radius}
    last = {i: x for i, x in zip(ids_last, x_last) if np.linalg.norm(x) < residence_radius}
    candidates = sorted(set(first) & set(last))
    inner = range(window.first + 1, window.last)
    inside = dict.fromkeys(candidates, 0)
    for k in inner:
        ids, x, _ = remoras.neighbours(record, k)
        for i in ids[np.linalg.norm(x, axis=1) < residence_radius]:
            if i in inside:
                inside[i] += 1
    needed = math.ceil(residence * len(inner) - 1e-9)
    return sum(1 for i in candidates if inside[i] >= needed
               and np.linalg.norm(last[i] - first[i]) / window.travel < comoving)


def criterion_count(record, p, h_clump, h_hot, radius=None, comoving=None, window=None,
                    residence=1.0, cadence=1, kept_mpc=np.inf):
    """The remora count of one record under the default criterion of ``p`` with the given
    knobs changed; NaN when the run holds no such window (as run_checks.remora_measurement) or
    the radius passes ``kept_mpc``, beyond which the record holds no neighbour."""
    radius = p.remora_radius_hij if radius is None else radius
    comoving = p.remora_comoving_fraction if comoving is None else comoving
    window = p.remora_window_diameters if window is None else window
    record = subsampled(record, cadence)
    residence_radius = radius * arithmetic_h_ij(h_clump, h_hot)
    if residence_radius > kept_mpc:
        return float("nan")
    stretch = remoras.remora_window(record, p.box_mpc, window * 2 * residence_radius,
                                    p.transient_fraction * p.t_end)
    if stretch is None or stretch.samples < remoras.MIN_WINDOW_SAMPLES:
        return float("nan")
    return float(count(record, p.box_mpc, residence_radius, stretch, comoving, residence))


def kept_radius_mpc(path):
    import h5py

    with h5py.File(path, "r") as f:
        return float(f.attrs["kept_radius_mpc"])


def sweep(path):
    """{"counts": {knob: [count at each of AXES[knob]]}, "revision": the code's} of one
    reduced series file."""
    from ..harness.score_drag_reduced import read_reduced

    p, code, _, measured = read_reduced(path)
    record = measured["neighbourhood"]
    h = (measured["h_clump"], measured["h_hot"])
    kept = kept_radius_mpc(path)
    counts = {knob: [criterion_count(record, p, *h, kept_mpc=kept, **{knob: v}) for v in values]
              for knob, values in AXES.items()}
    return {"counts": counts, "revision": code.get("revision") or code.get("git_revision", "")}


def sweeps(folder=PEER_FOLDER):
    """{code label: [sweep of each stored run of MODEL, seeds in order]} (read once; not the
    same Mach in the other medium, M=1_3_x1_T=1e+07*)."""
    return _sweeps(str(folder))


@functools.lru_cache(maxsize=None)
def _sweeps(folder):
    out = {}
    for label, scheme in RUNS.items():
        files = sorted(path for path in (Path(folder) / scheme).glob(f"{MODEL}*.hdf5")
                       if path.stem == MODEL or path.stem.startswith(f"{MODEL}_seed="))
        if files:
            out[label] = [sweep(path) for path in files]
    return out


def defaults_of(params_class):
    p = params_class()
    return {"radius": p.remora_radius_hij, "comoving": p.remora_comoving_fraction,
            "window": p.remora_window_diameters, "residence": 1.0, "cadence": 1}


def mean_count(group, knob, j):
    """(mean count over the runs that have one, how many have one) at AXES[knob][j]."""
    counts = [s["counts"][knob][j] for s in group if np.isfinite(s["counts"][knob][j])]
    return (float(np.mean(counts)) if counts else float("nan")), len(counts)


def within_tier_factor(mean):
    """The tier's own test of a mean count against the paper's 44 (fixed_rows.remora_count_row:
    log10 within log10 REMORA_COUNT_FACTOR, checks.absolute)."""
    log_mean = np.log10(mean) if mean > 0 else -np.inf
    return checks.absolute("", log_mean, np.log10(paper.REMORAS_MACH_THIRD.value),
                           np.log10(REMORA_COUNT_FACTOR), "", "").passed


def _point(knob, v):
    return f"{LABELS[knob]} {v:g}"


def summary_sentence(label, group, defaults):
    """What one code's counts say, from the means: the default's, the range over the criteria,
    and the criteria under which the tier's test of the paper's 44 would pass."""
    expected = paper.REMORAS_MACH_THIRD.value
    at_default = mean_count(group, "radius", AXES["radius"].index(defaults["radius"]))[0]
    means = [(knob, v, mean_count(group, knob, j)[0]) for knob, values in AXES.items()
             for j, v in enumerate(values)]
    counted = [(knob, v, m) for knob, v, m in means if np.isfinite(m)]
    runs = f"{len(group)} run{'s' if len(group) > 1 else ''}"
    if not counted:
        return f"{label} ({runs}): no window under any of these criteria"
    head = (f"{label} ({runs}): {at_default:.1f} at spf's default" if np.isfinite(at_default)
            else f"{label} ({runs}): no count at spf's default (after the transient the "
                 f"clump's last {defaults['window']:g} residence diameter(s) of travel is not "
                 f"there or spans fewer than {remoras.MIN_WINDOW_SAMPLES} samples)")
    low, high = min(counted, key=lambda t: t[2]), max(counted, key=lambda t: t[2])
    within = [_point(knob, v) for knob, v, m in counted if within_tier_factor(m)]
    verdict = (f"the tier's test of the paper's {expected} (factor {REMORA_COUNT_FACTOR:g}) "
               "would pass only under " + ", ".join(within) if within else
               f"the tier's test of the paper's {expected} would pass under none")
    return (f"{head}; {low[2]:.1f} ({_point(low[0], low[1])}) to {high[2]:.1f} "
            f"({_point(high[0], high[1])}) over the criteria with a window; {verdict}")


def markdown(results, params_class):
    """A table of the counts per knob value (mean over the runs with a window) and a sentence
    per code, generated from them."""
    if not results:
        return ""
    expected = paper.REMORAS_MACH_THIRD.value
    defaults = defaults_of(params_class)
    labels = list(results)
    lines = ["| knob | value | " + " | ".join(f"{c} (runs)" for c in labels) + " |",
             "|---|---|" + "---|" * len(labels)]
    for knob, values in AXES.items():
        for j, v in enumerate(values):
            cells = []
            for c in labels:
                mean, n = mean_count(results[c], knob, j)
                cells.append(f"{mean:.1f} ({n})" if n else "n/a")
            mark = " (default)" if v == defaults[knob] else ""
            lines.append(f"| {LABELS[knob]} | {v:g}{mark} | " + " | ".join(cells) + " |")
    stored = ", ".join(f"{c} {len(g)}" for c, g in results.items())
    intro = (f"#### Remoras against their criterion (Mach 1/3 x1; paper: {expected} in sec. "
             "5.2.1)\n\nEach knob of the criterion (comparisons/drag/remora_sensitivity.py) "
             "varied about spf's default, the others held, on the stored neighbourhood records "
             f"of reference/peers/drag (runs: {stored}); n/a: no window of at least "
             f"{remoras.MIN_WINDOW_SAMPLES} samples after the transient, the run's own rule, "
             "or a radius beyond the records' kept radius. The figure follows this scene's "
             f"discussion ({FIGURE}).\n\n")
    said = [summary_sentence(c, results[c], defaults) for c in labels]
    return intro + "\n".join(lines) + "\n\n" + ". ".join(said) + ".\n"


def figure(results, params_class, out_dir):
    """The count against each knob, per code, with the paper's 44 and the tier's band; the
    path, or None when no record is stored."""
    if not results:
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    expected = paper.REMORAS_MACH_THIRD.value
    defaults = defaults_of(params_class)
    fig, axes = plt.subplots(1, len(AXES), figsize=(15, 4.0), sharey=True)
    markers = {"spf arithmetic": "o-", "SWIFT minimal": "s--", "SWIFT SPHENIX": "^-."}
    for ax, (knob, values) in zip(axes, AXES.items()):
        ax.axhspan(expected / REMORA_COUNT_FACTOR, expected * REMORA_COUNT_FACTOR, color="0.9",
                   label=f"paper {expected}, factor {REMORA_COUNT_FACTOR:g}")
        ax.axhline(expected, color="k", lw=0.8)
        ax.axvline(defaults[knob], color="0.5", lw=0.8, label="spf's default")
        for label, group in results.items():
            for k, s in enumerate(group):
                ax.plot(values, np.maximum(np.array(s["counts"][knob]), 0.5),
                        markers.get(label, "x-"), color=f"C{list(results).index(label)}",
                        ms=4, alpha=0.8, label=label if k == 0 else None)
        ax.set(xlabel=LABELS[knob], yscale="log", xticks=values)
    axes[0].set_ylabel("remoras (0 drawn at 0.5)")
    handles, names = axes[0].get_legend_handles_labels()
    fig.legend(handles, names, loc="lower center", ncol=len(names), fontsize=7)
    revisions = sorted({s["revision"] for group in results.values() for s in group} - {""})
    fig.suptitle("Remoras at Mach 1/3 (x1) against each knob of the criterion, from the stored "
                 "neighbourhood records (reference/peers/drag)", fontsize=9)
    fig.text(0.01, 0.005, "records' code: " + (", ".join(revisions) or "?"), fontsize=6,
             color="0.35")
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    path = Path(out_dir) / FIGURE
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
