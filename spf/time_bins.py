"""Hierarchical power-of-two time bins with a time-step limiter (individual time steps).

The time line. Each stretch of the run between outputs (a *segment*, of length T) is cut into
2^MAX_BIN ticks. A particle's step is 2^b ticks, b its time bin, the largest with
T 2^(b - MAX_BIN) <= dt_i, its own limit (Courant, energy, acceleration, dt_max: the limits the
global step takes the minimum of), so dt_i / 2 < step <= dt_i. A step begins only at a tick
divisible by its length, so the bins nest: whenever a particle of bin b ends a step, every
particle of a smaller bin does too, and every particle ends its last step exactly at the
segment's end (the output), where all are synchronised (GADGET-2, Springel 2005 sec. 5; SWIFT).

The limiter (Saitoh & Makino 2009, ApJ 697, L99). A particle starting a step takes
b_i <= b_j + LIMITER_BINS for every neighbour j (r_ij < 2 max(h_i, h_j)): its step is at most
LIMITER_FACTOR = 4 times its neighbours' (their paper's A = 4). The bins of the particles
starting together are the largest assignment satisfying both their own limits and these
constraints (``limited_bins``: a shortest-path solve, exact, one visit per particle).

The wake-up (Durier & Dalla Vecchia 2012, MNRAS 419, 465). A particle in the middle of a step
more than LIMITER_FACTOR times a neighbour's new step (a shock arriving: the neighbour's signal
velocity shortened its step) has its step cut to end when that neighbour's step ends
(``wake_ups``). The part of its first half-kick beyond the shortened step is taken back, and the
drift made so far with the over-kicked velocity is corrected, so its trajectory is exactly the
KDK step of the shortened length (spf.individual).
"""

import numpy as np
from numba import njit

from .neighbours import periodic_delta

MAX_BIN = 40  # ticks per segment 2^40: a tick is 9.1e-13 of a segment, below the integrator's
# collapse threshold (1e-12 of t_end), so any step the global integrator accepts has a bin
LIMITER_FACTOR = 4  # Saitoh & Makino 2009: neighbours' steps differ by at most this factor
LIMITER_BINS = 2  # log2(LIMITER_FACTOR)
NO_GROUP = -1


def step_length(segment, bins):
    """Step of bin b in time units, exactly T 2^(b - MAX_BIN) (ldexp is exact)."""
    return np.ldexp(segment, np.asarray(bins, dtype=np.int64) - MAX_BIN)


def bins_from_limits(limit, segment, cap):
    """The largest b <= cap with T 2^(b - MAX_BIN) <= limit, per particle (int64).

    A limit below one tick gives -1 (no bin holds it: the caller reports a collapse)."""
    limit = np.asarray(limit, dtype=np.float64)
    with np.errstate(divide="ignore"):
        guess = np.floor(np.log2(limit / segment)).astype(np.float64) + MAX_BIN
    guess = np.clip(np.nan_to_num(guess, nan=-1.0, posinf=cap, neginf=-1.0), -1, cap)
    bins = guess.astype(np.int64)
    # log2 of a rounded ratio may be off by one at an exact power of two: settle it exactly
    too_long = (bins >= 0) & (step_length(segment, np.maximum(bins, 0)) > limit)
    bins[too_long] -= 1
    fits_next = (bins < cap) & (step_length(segment, bins + 1) <= limit)
    bins[fits_next] += 1
    return bins


def alignment_cap(tick, cap=MAX_BIN):
    """The largest b <= cap with tick divisible by 2^b (a step of bin b may start there)."""
    if tick == 0:
        return cap
    b = 0
    while b < cap and tick % (2 << b) == 0:
        b += 1
    return b


@njit(cache=True)
def floor_log2(lengths):
    """floor(log2(L)) of positive integer step lengths (the bin of a shortened step)."""
    out = np.empty(lengths.shape[0], dtype=np.int64)
    for k in range(lengths.shape[0]):
        value = lengths[k]
        b = 0
        while value > 1:
            value >>= 1
            b += 1
        out[k] = b
    return out


@njit(cache=True, inline="always")
def _reached(position, h, lengths, i, j):
    """True if i and j interact: r_ij < 2 max(h_i, h_j), the widest pair support."""
    dx = periodic_delta(position[i, 0] - position[j, 0], lengths[0])
    dy = periodic_delta(position[i, 1] - position[j, 1], lengths[1])
    dz = periodic_delta(position[i, 2] - position[j, 2], lengths[2])
    reach = 2.0 * max(h[i], h[j])
    return dx * dx + dy * dy + dz * dz < reach * reach


@njit(cache=True)
def limited_bins(starting, starting_mask, bins, offsets, index, position, h, lengths,
                 limiter_bins, max_bin):
    """The largest bins b_i <= bins[i] (their own limits) of the particles ``starting`` a step
    with b_i <= b_j + limiter_bins for every neighbour j, in place.

    Neighbours in the middle of a step hold their bins fixed. The greatest assignment is a
    shortest-path problem (each constraint an edge of weight limiter_bins), solved in order of
    increasing bin: a particle is final when its level is reached, and then tightens its
    neighbours; every particle's pairs are visited at most twice (bins >= max_bin -
    limiter_bins tighten nothing)."""
    for a in range(starting.shape[0]):
        i = starting[a]
        for k in range(offsets[i], offsets[i + 1]):
            j = index[k]
            if not starting_mask[j] and bins[j] + limiter_bins < bins[i] \
                    and _reached(position, h, lengths, i, j):
                bins[i] = bins[j] + limiter_bins
    # a tightening sets a bin to level + limiter_bins > level, so one pass per level suffices
    for level in range(max_bin + 1 - limiter_bins):
        for a in range(starting.shape[0]):
            i = starting[a]
            if bins[i] != level:
                continue
            for k in range(offsets[i], offsets[i + 1]):
                j = index[k]
                if starting_mask[j] and bins[j] > level + limiter_bins \
                        and _reached(position, h, lengths, i, j):
                    bins[j] = level + limiter_bins


@njit(cache=True)
def wake_ups(starting, bins, ti_begin, ti_end, tick, offsets, index, position, h, lengths,
             limiter_factor, new_end):
    """Shortened ends (into new_end, which starts as a copy of ti_end) of the particles in the
    middle of a step longer than limiter_factor times a starting neighbour's new step: each ends
    when the shortest such neighbour step ends (Durier & Dalla Vecchia 2012)."""
    woken = 0
    for a in range(starting.shape[0]):
        i = starting[a]
        step = np.int64(1) << bins[i]
        end = tick + step
        for k in range(offsets[i], offsets[i + 1]):
            j = index[k]
            if ti_begin[j] < tick and ti_end[j] - ti_begin[j] > limiter_factor * step \
                    and end < new_end[j] and _reached(position, h, lengths, i, j):
                if new_end[j] == ti_end[j]:
                    woken += 1
                new_end[j] = end
    return woken


def synchronise_groups(members_of_groups, selected, values, reduce=np.minimum):
    """For each group (a bool mask) with members in ``selected`` (bool mask), set ``values`` of
    its selected members to their minimum: a constrained group steps as one. Returns True if
    anything changed."""
    changed = False
    for members in members_of_groups:
        picked = members & selected
        if picked.any():
            low = values[picked].min()
            if np.any(values[picked] != low):
                values[picked] = low
                changed = True
    return changed
