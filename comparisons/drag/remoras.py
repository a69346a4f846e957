"""Remoras and the correlation shell (Tittley et al. 2001 sec. 5.2.1, Figs. 5-6), from the
clump's neighbourhood recorded over the run (spf.physics.GroupNeighbourhood).

The criterion (its parameters and the reasoning for their defaults are in
comparisons.drag.setup.DragParams, fixed before any count was made): over a window at the end of
the run, in which the clump moved ``remora_window_diameters`` residence diameters through the
medium, a hot particle is a remora when it stays within ``remora_radius_hij`` h_ij of the clump's
centre at every sample, and its displacement relative to the clump over the window is below
``remora_comoving_fraction`` of the clump's own displacement (its time-averaged velocity relative
to the clump is that fraction of the clump's mean velocity). h_ij is the arithmetic mean of
h_hot and h_clump, as sec. 5.2.1 defines it for this discussion, whatever the run's
symmetrisation.

The correlation function of hot particles about the clump particles is stacked over the same
window's samples; its error is the scatter of CORRELATION_BLOCKS block means in time.
"""

from dataclasses import dataclass

import numpy as np
from scipy import stats as scipy_stats

from . import analysis

CORRELATION_BLOCKS = 5  # block means in time for the stacked correlation's error: 5 blocks
# give a standard error from 4 degrees of freedom, while each block still stacks several samples
MIN_WINDOW_SAMPLES = 2 * CORRELATION_BLOCKS  # at least two samples per block


@dataclass(frozen=True)
class Window:
    """Samples first..last (inclusive) of the neighbourhood record, and the clump's displacement
    through the medium over them (code length units)."""

    first: int
    last: int
    travel: float

    @property
    def samples(self):
        return self.last - self.first + 1


def clump_path(record, box):
    """The clump centre's path, unwrapped across periodic faces: (S, 3) displacements from the
    first sample (consecutive samples are much closer than half the box)."""
    steps = analysis.minimum_image(np.diff(record["centre"], axis=0), box)
    return np.vstack([np.zeros(3), np.cumsum(steps, axis=0)])


def remora_window(record, box, travel, earliest_time=0.0):
    """The shortest final stretch of the record over which the clump moved at least ``travel``
    through the medium (the medium as a whole stays at rest), starting no earlier than
    ``earliest_time``; None when the run holds no such stretch."""
    times = record["time"]
    if len(times) < 2:
        return None
    path = clump_path(record, box)
    moved = np.linalg.norm(path[-1] - path, axis=1)
    last = len(times) - 1
    for first in range(last - 1, -1, -1):
        if times[first] < earliest_time:
            return None
        if moved[first] >= travel:
            return Window(first, last, float(moved[first]))
    return None


def neighbours(record, k):
    """(ids, positions, relative velocities) of sample k."""
    start, end = record["offsets"][k], record["offsets"][k + 1]
    return (record["ids"][start:end], record["position"][start:end],
            record["relative_velocity"][start:end])


@dataclass(frozen=True)
class RemoraCount:
    """Remoras of one run: their ids, and for every particle inside the residence radius at both
    ends of the window its comoving ratio (displacement relative to the clump / the clump's
    displacement) and whether it stayed inside throughout."""

    ids: tuple
    window: Window
    candidate_ids: np.ndarray
    comoving_ratio: np.ndarray
    resident: np.ndarray
    final_radius: np.ndarray


def count_remoras(record, box, residence_radius, window, comoving_fraction):
    """The criterion of the module docstring over ``window`` (see remora_window)."""
    ids_first, x_first, _ = neighbours(record, window.first)
    ids_last, x_last, _ = neighbours(record, window.last)
    inside_first = dict(zip(ids_first[np.linalg.norm(x_first, axis=1) < residence_radius],
                            x_first[np.linalg.norm(x_first, axis=1) < residence_radius]))
    r_last = np.linalg.norm(x_last, axis=1)
    inside_last = {i: (x, r) for i, x, r in zip(ids_last, x_last, r_last) if r < residence_radius}
    candidates = np.array(sorted(set(inside_first) & set(inside_last)), dtype=np.int64)
    resident = set(candidates.tolist())
    for k in range(window.first + 1, window.last):
        ids, x, _ = neighbours(record, k)
        resident &= set(ids[np.linalg.norm(x, axis=1) < residence_radius].tolist())
    ratio = np.array([np.linalg.norm(inside_last[i][0] - inside_first[i]) / window.travel
                      for i in candidates])
    is_resident = np.array([i in resident for i in candidates], dtype=bool)
    final_radius = np.array([inside_last[i][1] for i in candidates])
    remora = is_resident & (ratio < comoving_fraction) if len(candidates) else np.zeros(0, bool)
    return RemoraCount(tuple(int(i) for i in candidates[remora]), window, candidates, ratio,
                       is_resident, final_radius)


def captured_at_sample(record, k, residence_radius, speed_fraction):
    """The instantaneous count: ids within ``residence_radius`` of the clump moving within
    ``speed_fraction`` of the clump's speed relative to it at sample k alone."""
    ids, x, dv = neighbours(record, k)
    speed = float(np.linalg.norm(record["velocity"][k]))
    near = np.linalg.norm(x, axis=1) < residence_radius
    slow = np.linalg.norm(dv, axis=1) < speed_fraction * speed
    return ids[near & slow]


@dataclass(frozen=True)
class StackedCorrelation:
    """1 + xi(r) of hot particles about clump particles, stacked over the window's samples, with
    its block standard error, and the counts behind it."""

    radius: np.ndarray  # bin centres
    one_plus_xi: np.ndarray
    error: np.ndarray  # standard error of 1 + xi from CORRELATION_BLOCKS block means
    stacked_counts: np.ndarray  # (member, hot) pairs per bin, summed over the samples
    expected_counts: np.ndarray  # the same for a uniform medium
    samples: int


def stacked_correlation(record, box_volume, window):
    """The hot-about-clump correlation of the samples first..last of ``window``: pair counts
    over n_members x n_hot/V x shell volume per sample (Poisson expectation), and the standard
    error from CORRELATION_BLOCKS contiguous blocks of samples."""
    bins = record["bins"]
    pick = slice(window.first, window.last + 1)
    counts = record["pair_counts"][pick].astype(float)
    shell = 4.0 / 3.0 * np.pi * np.diff(bins ** 3)
    expected = (record["n_members"][pick] * record["n_others"][pick] / box_volume)[:, None] * shell
    blocks = [b for b in np.array_split(np.arange(len(counts)), CORRELATION_BLOCKS) if len(b)]
    per_block = np.array([counts[b].sum(axis=0) / expected[b].sum(axis=0) for b in blocks])
    error = (per_block.std(axis=0, ddof=1) / np.sqrt(len(blocks)) if len(blocks) > 1
             else np.full(len(shell), np.nan))
    return StackedCorrelation(0.5 * (bins[1:] + bins[:-1]), counts.sum(axis=0)
                              / expected.sum(axis=0), error, counts.sum(axis=0),
                              expected.sum(axis=0), len(counts))


def single_sample_peak_counts(record, k, box_volume, peak_bin):
    """What one snapshot's peak bin means: (hot particles in that shell about the clump centre,
    the number a uniform medium puts there, the Poisson probability of at least that many)."""
    bins = record["bins"]
    _, x, _ = neighbours(record, k)
    r = np.linalg.norm(x, axis=1)
    low, high = bins[peak_bin], bins[peak_bin + 1]
    found = int(np.sum((r >= low) & (r < high)))
    expected = float(record["n_others"][k] / box_volume * 4.0 / 3.0 * np.pi
                     * (high ** 3 - low ** 3))
    return found, expected, float(scipy_stats.poisson.sf(found - 1, expected))
