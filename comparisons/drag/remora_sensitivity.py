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
- ``cadence``: every k-th neighbourhood sample kept (default 1: all 100), ending at the last.

At the default point the count equals the run's own in-run count (a known answer,
tests/test_remora_sensitivity.py). Only radii up to the kept radius can be counted: the records
hold nothing beyond it.

Report code only: read by comparisons.drag.report_text and the scene's report companion.
"""

import functools
import math
from pathlib import Path

import numpy as np

from reference import tittley2001 as paper

from . import remoras
from .fixed_rows import REMORA_COUNT_FACTOR
from .run_checks import arithmetic_h_ij

PEER_FOLDER = Path(__file__).resolve().parents[2] / "reference" / "peers" / "drag"
RUNS = {"spf arithmetic": "spf", "SWIFT minimal": "minimal", "SWIFT SPHENIX": "sphenix"}
MODEL = "M=1_3_x1"  # the model the paper counts its 44 remoras in (sec. 5.2.1)
FIGURE = "remora_sensitivity.png"
MIN_SAMPLES = 3  # a window's first and last sample and one between, where residence is tested
# (the in-run count also needs remoras.MIN_WINDOW_SAMPLES for the shell's blocks; a subsampled
# record may hold fewer, and the count itself needs only this)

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
                    residence=1.0, cadence=1):
    """The remora count of one record under the default criterion of ``p`` with the given
    knobs changed; NaN when the run holds no such window (as run_checks.remora_measurement)."""
    radius = p.remora_radius_hij if radius is None else radius
    comoving = p.remora_comoving_fraction if comoving is None else comoving
    window = p.remora_window_diameters if window is None else window
    record = subsampled(record, cadence)
    residence_radius = radius * arithmetic_h_ij(h_clump, h_hot)
    stretch = remoras.remora_window(record, p.box_mpc, window * 2 * residence_radius,
                                    p.transient_fraction * p.t_end)
    if stretch is None or stretch.samples < MIN_SAMPLES:
        return float("nan")
    return float(count(record, p.box_mpc, residence_radius, stretch, comoving, residence))


def kept_radius_hij(path, h_clump, h_hot):
    import h5py

    with h5py.File(path, "r") as f:
        return float(f.attrs["kept_radius_mpc"]) / arithmetic_h_ij(h_clump, h_hot)


def sweep(path):
    """{knob: [count at each of AXES[knob]]} of one reduced series file."""
    from ..harness.score_drag_reduced import read_reduced

    p, _, _, measured = read_reduced(path)
    record = measured["neighbourhood"]
    h = (measured["h_clump"], measured["h_hot"])
    kept = kept_radius_hij(path, *h)
    out = {}
    for knob, values in AXES.items():
        out[knob] = [float("nan") if knob == "radius" and v > kept else
                     criterion_count(record, p, *h, **{knob: v}) for v in values]
    return out


def sweeps(folder=PEER_FOLDER):
    """{code label: [sweep of each stored run of MODEL, seeds in order]} (read once)."""
    return _sweeps(str(folder))


@functools.lru_cache(maxsize=None)
def _sweeps(folder):
    out = {}
    for label, scheme in RUNS.items():
        files = sorted((Path(folder) / scheme).glob(f"{MODEL}*.hdf5"))
        if files:
            out[label] = [sweep(path) for path in files]
    return out


def defaults_of(params_class):
    p = params_class()
    return {"radius": p.remora_radius_hij, "comoving": p.remora_comoving_fraction,
            "window": p.remora_window_diameters, "residence": 1.0, "cadence": 1}


def markdown(results, params_class):
    """A table of the counts per knob value (mean over the runs, NaN-free) and a sentence,
    generated from them, on the range the criterion spans against the paper's 44."""
    if not results:
        return ""
    expected = paper.REMORAS_MACH_THIRD.value
    defaults = defaults_of(params_class)
    labels = list(results)
    lines = ["| knob | value | " + " | ".join(f"{c} (runs)" for c in labels) + " |",
             "|---|---|" + "---|" * len(labels)]
    span = {c: [] for c in labels}
    for knob, values in AXES.items():
        for j, v in enumerate(values):
            cells = []
            for c in labels:
                counts = [s[knob][j] for s in results[c] if np.isfinite(s[knob][j])]
                span[c] += counts
                cells.append(f"{np.mean(counts):.1f} ({len(counts)})" if counts else "n/a")
            mark = " (default)" if v == defaults[knob] else ""
            lines.append(f"| {LABELS[knob]} | {v:g}{mark} | " + " | ".join(cells) + " |")
    low_band, high_band = expected / REMORA_COUNT_FACTOR, expected * REMORA_COUNT_FACTOR
    said = []
    for c in labels:
        if not span[c]:
            said.append(f"{c}: no window under any of these criteria")
            continue
        within = [f"{LABELS[knob]} {v:g}" for knob, values in AXES.items()
                  for j, v in enumerate(values)
                  if _within(results[c], knob, j, low_band, high_band)]
        said.append(f"{c}: {min(span[c]):.0f} to {max(span[c]):.0f} over these criteria, "
                    + (f"within the tier's factor {REMORA_COUNT_FACTOR:g} of the paper's "
                       f"{expected} (mean of the runs) only under " + ", ".join(within)
                       if within else f"never within the tier's factor "
                       f"{REMORA_COUNT_FACTOR:g} of the paper's {expected}"))
    intro = (f"#### Remoras against their criterion (Mach 1/3 x1; paper: {expected} in sec. "
             "5.2.1)\n\nEach knob of the criterion (comparisons/drag/remora_sensitivity.py) "
             "varied about spf's default, the others held, on the stored neighbourhood records "
             "of reference/peers/drag (spf's seed-0 run and SWIFT's three seeds per scheme); "
             f"n/a: no window of at least {MIN_SAMPLES} samples after the transient. The figure follows this scene's "
             f"discussion ({FIGURE}).\n\n")
    return intro + "\n".join(lines) + "\n\n" + "; ".join(said) + ".\n"


def _within(group, knob, j, low, high):
    counts = [s[knob][j] for s in group if np.isfinite(s[knob][j])]
    return bool(counts) and low <= np.mean(counts) <= high


def figure(results, params_class, out_dir):
    """The count against each knob, per code, with the paper's 44 and its factor-2 band; the
    path, or None when no record is stored."""
    if not results:
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    expected = paper.REMORAS_MACH_THIRD.value
    defaults = defaults_of(params_class)
    fig, axes = plt.subplots(1, len(AXES), figsize=(15, 3.6), sharey=True)
    markers = {"spf arithmetic": "o-", "SWIFT minimal": "s--", "SWIFT SPHENIX": "^:"}
    for ax, (knob, values) in zip(axes, AXES.items()):
        ax.axhspan(expected / REMORA_COUNT_FACTOR, expected * REMORA_COUNT_FACTOR, color="0.9",
                   label=f"paper {expected}, factor {REMORA_COUNT_FACTOR:g}")
        ax.axhline(expected, color="k", lw=0.8)
        ax.axvline(defaults[knob], color="0.5", ls=":", lw=0.8, label="spf default")
        for label, group in results.items():
            for k, s in enumerate(group):
                ax.plot(values, np.maximum(np.array(s[knob]), 0.5), markers.get(label, "x-"),
                        color=f"C{list(results).index(label)}", ms=4, alpha=0.8,
                        label=label if k == 0 else None)
        ax.set(xlabel=LABELS[knob], yscale="log")
        if knob == "cadence":
            ax.set_xscale("log")
    axes[0].set_ylabel("remoras (0 drawn at 0.5)")
    axes[3].legend(fontsize=6, loc="lower left")  # the panel whose lower half is empty
    fig.suptitle("Remoras at Mach 1/3 (x1) against each knob of the criterion: spf and SWIFT "
                 "from their stored neighbourhood records", fontsize=9)
    fig.tight_layout()
    path = Path(out_dir) / FIGURE
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
