"""Shared analysis of the hydro scenes: binned profiles, L1 norms, convergence orders, and the
particles-against-the-exact-solution figure.

The L1 norm is the SPHENIX one (Borrow et al. 2022 sec. 5): the mean over the particles in a
window of |q_i - q_exact(x_i)|, with the exact solution sampled at each particle's position.
A convergence order between resolutions n_1 < n_2 with errors e_1, e_2 is
log(e_1/e_2)/log(n_2/n_1); over a ladder, the least-squares slope of -log e against log n.
"""

import math
from pathlib import Path

import numpy as np


def l1_per_particle(measured, exact, mask=None):
    """mean_i |measured_i - exact_i| over the particles selected by ``mask`` (NaN if none)."""
    measured = np.asarray(measured, dtype=float)
    exact = np.asarray(exact, dtype=float)
    if mask is not None:
        measured, exact = measured[mask], exact[mask]
    if measured.size == 0:
        return float("nan")
    return float(np.mean(np.abs(measured - exact)))


def binned_profile(coordinate, values, edges):
    """Mean, standard deviation and count of ``values`` in bins of ``coordinate``.

    Returns (centres, mean, std, count); empty bins have NaN mean and std.
    """
    coordinate = np.asarray(coordinate, dtype=float)
    values = np.asarray(values, dtype=float)
    edges = np.asarray(edges, dtype=float)
    which = np.digitize(coordinate, edges) - 1
    inside = (which >= 0) & (which < len(edges) - 1)
    nbins = len(edges) - 1
    count = np.bincount(which[inside], minlength=nbins).astype(float)
    total = np.bincount(which[inside], weights=values[inside], minlength=nbins)
    squares = np.bincount(which[inside], weights=values[inside] ** 2, minlength=nbins)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(count > 0, total / count, np.nan)
        variance = np.where(count > 0, squares / count - mean ** 2, np.nan)
    std = np.sqrt(np.maximum(variance, 0.0))
    return 0.5 * (edges[1:] + edges[:-1]), mean, std, count


def convergence_order(resolutions, errors):
    """Least-squares order p of error ~ resolution^-p (two points: the pairwise order).

    NaN when fewer than two finite, positive errors are given.
    """
    n = np.asarray(resolutions, dtype=float)
    e = np.asarray(errors, dtype=float)
    good = np.isfinite(e) & (e > 0.0) & (n > 0.0)
    if good.sum() < 2:
        return float("nan")
    slope = np.polyfit(np.log(n[good]), np.log(e[good]), 1)[0]
    return float(-slope)


def measured_value(summary, check_name):
    """The measured value of one check in one run summary (NaN if the run has no such check)."""
    for row in summary["checks"]:
        if row["check"] == check_name:
            return float(row["measured"])
    return float("nan")


def measured_values(summaries, check_name):
    """{case: measured} of one check across the run summaries of a scene (spf verify)."""
    values = {}
    for summary in summaries:
        for row in summary["checks"]:
            if row["check"] == check_name:
                values[summary["case"]] = float(row["measured"])
    return values


def periodic_offset(position, centre, lengths):
    """Minimum-image offsets of positions from a centre in a periodic box."""
    d = np.asarray(position, dtype=float) - np.asarray(centre, dtype=float)
    lengths = np.asarray(lengths, dtype=float)
    return d - lengths * np.round(d / lengths)


def profile_figure(path, panels, result, specs, title, ncols=None):
    """Particles (points), binned mean +- scatter, and the exact solution, one panel per field.

    ``panels`` is a list of dicts with keys: label, coordinate, values (per particle), edges
    (bins), exact_coordinate, exact_values, optional xlabel, xlim, ylim and vlines
    ({name: x} marked with dotted lines). The figure is stamped with the run's provenance
    (comparisons.common.plotting.stamp_figure) and written to ``path``.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .plotting import stamp_figure

    ncols = ncols or min(len(panels), 3)
    nrows = math.ceil(len(panels) / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.6 * ncols, 3.6 * nrows), squeeze=False)
    for ax, panel in zip(axes.flat, panels):
        coordinate = np.asarray(panel["coordinate"])
        values = np.asarray(panel["values"])
        stride = max(1, coordinate.size // 40000)  # keep the scatter readable and the file small
        ax.scatter(coordinate[::stride], values[::stride], s=1.0, color="C0", alpha=0.25,
                   rasterized=True, label="particles", linewidths=0)
        centres, mean, std, _ = binned_profile(coordinate, values, panel["edges"])
        ax.errorbar(centres, mean, yerr=std, fmt="o", ms=2.5, color="C1", elinewidth=0.8,
                    label="binned mean +- scatter")
        ax.plot(panel["exact_coordinate"], panel["exact_values"], color="k", lw=1.2,
                label="exact")
        for name, x in panel.get("vlines", {}).items():
            ax.axvline(x, color="0.6", ls=":", lw=0.8)
        ax.set(xlabel=panel.get("xlabel", "x"), ylabel=panel["label"])
        if "xlim" in panel:
            ax.set_xlim(*panel["xlim"])
        if "ylim" in panel:
            ax.set_ylim(*panel["ylim"])
    for ax in list(axes.flat)[len(panels):]:
        ax.set_visible(False)
    axes.flat[0].legend(fontsize=7, loc="best")
    fig.suptitle(title, fontsize=10)
    stamp_figure(fig, result, specs)
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
