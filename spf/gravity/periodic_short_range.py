"""Short-range (particle-particle) part of P3M: erfc-split pair forces through a periodic cell list.

Pair law for r < r_cut, x = r/(2 r_s) (Hockney & Eastwood 1988; GADGET-2's split, Springel 2005):

    Newtonian:  a = -G m r_vec [erfc(x) + (2x/sqrt(pi)) exp(-x^2)] / r^3,   phi = -G m erfc(x)/r
    softened:   a = -G m r_vec [F_soft(r) - F_long(r)],                     phi = -G m [P_soft - P_long]

with F_long = [erf(x) - (2x/sqrt(pi)) exp(-x^2)]/r^3 and P_long = erf(x)/r the part the mesh
supplies, so the sum mesh + pairs reproduces the softened law F_soft, P_soft inside r_cut.

The mesh's part F_long, P_long (smooth on the scale r_s) is read from a table of cubic
polynomials over [0, r_cut] (TABLE_INTERVALS intervals, each through four exact values;
interpolation error < 1e-12 of the factor, tests/test_gravity_short_range.py), the softened
law itself is evaluated exactly, branch-free: erfc and exp took ~60% of the pair cost.

Cells have side >= r_cut/reach and the stencil spans +-reach cells: with reach = 2 the visited
volume is (5/2)^3 = 15.6 r_cut^3 instead of 27 r_cut^3 for reach = 1. Per cell, the stencil's
particles are copied (at their periodic image) into one contiguous candidate list, over which
each target of the cell sums, writing only its own row: no races, the same sums on any number
of threads, and each pair evaluated from both sides (a pair-once sum with scattered updates
measured slower: the scatter kept its loop scalar). Potentials are summed only when asked for.
"""
from __future__ import annotations

import functools
import math

import numpy as np
from numba import njit, prange
from scipy.special import erf

from spf.gravity.parallel import PARALLEL_MIN_PARTICLES
from spf.gravity.softening import KERNEL_SPLINE
from spf.symmetrisation import PAIR_LOOP_FASTMATH

ROOT_PI = math.sqrt(math.pi)
TABLE_INTERVALS = 4096
CELL_CHUNKS = 256  # units of parallel work (cells in order), each with its own scratch
SERIES_LIMIT = 0.05  # below this x the long-range factors use their Taylor series (long_range_shapes)


def long_range_shapes(r, split_radius):
    """(F_long, P_long) = ([1 - S(x)]/r^3, [1 - erfc(x)]/r), x = r/(2 r_s): the mesh's pair law.

    For x < SERIES_LIMIT the Taylor series (1/(sqrt(pi) r_s^3)) (1/6 - x^2/10 + x^4/28 - x^6/108)
    and (1/(sqrt(pi) r_s)) (1 - x^2/3 + x^4/10 - x^6/42) avoid the cancellation 1 - S ~ x^3
    (truncation < 1e-12 relative at the limit).
    """
    r = np.asarray(r, dtype=np.float64)
    x = r / (2.0 * split_radius)
    x2 = x * x
    series_force = (1.0 / 6.0 - x2 * (0.1 - x2 * (1.0 / 28.0 - x2 / 108.0))) / (
        ROOT_PI * split_radius ** 3)
    series_potential = (1.0 - x2 * (1.0 / 3.0 - x2 * (0.1 - x2 / 42.0))) / (ROOT_PI * split_radius)
    small = x < SERIES_LIMIT
    safe = np.where(small, 1.0, r)
    xs = safe / (2.0 * split_radius)
    force = (erf(xs) - 2.0 * xs * np.exp(-xs * xs) / ROOT_PI) / safe ** 3
    potential = erf(xs) / safe
    return np.where(small, series_force, force), np.where(small, series_potential, potential)


# Cubic through the values at t = -1, 0, 1, 2: coefficients (c0, c1, c2, c3) of
# c0 + c1 t + c2 t^2 + c3 t^3. The first interval's value at r = -step is the one at +step:
# the mesh's law is even in r.
_CENTRED = np.linalg.inv(np.vander([-1.0, 0.0, 1.0, 2.0], 4, increasing=True))


@functools.lru_cache(maxsize=8)
def long_range_table(split_radius, r_cut):
    """((TABLE_INTERVALS+1, 8) read-only cubic coefficients [F_long c0..c3, P_long c0..c3] per
    interval of r, inverse step). Row k covers [k, k+1) steps; the last row guards r = r_cut."""
    step = r_cut / TABLE_INTERVALS
    nodes = step * np.abs(np.arange(-1, TABLE_INTERVALS + 3))  # k - 1 .. k + 2 for every k
    force, potential = long_range_shapes(nodes, split_radius)
    table = np.empty((TABLE_INTERVALS + 1, 8))
    for column, values in ((0, force), (4, potential)):
        windows = np.lib.stride_tricks.sliding_window_view(values, 4)[:TABLE_INTERVALS + 1]
        table[:, column:column + 4] = windows @ _CENTRED.T
    table.flags.writeable = False
    return table, 1.0 / step


@njit(cache=True, error_model="numpy")
def _interpolate(r, table, inv_step, column):
    s = r * inv_step
    k = min(int(s), table.shape[0] - 1)
    t = s - k
    return table[k, column] + t * (table[k, column + 1] + t * (table[k, column + 2]
                                                                 + t * table[k, column + 3]))


SOFTENING_NEWTON, SOFTENING_PLUMMER, SOFTENING_SPLINE = 0, 1, 2


@njit(cache=True, inline="always")
def _softened_law(r2, softening, length, inv_length, with_potential):
    """(F_soft, P_soft) of spf.gravity.softening, with selects instead of branches (every
    piece computed, one kept) so that the pair loop vectorises. Newton: undefined at r = 0."""
    if softening == SOFTENING_PLUMMER:
        inv_s = 1.0 / math.sqrt(r2 + length * length)
        return inv_s * inv_s * inv_s, inv_s
    r = math.sqrt(r2)
    inv_r = 1.0 / r
    inv_r3 = inv_r * inv_r * inv_r
    if softening == SOFTENING_NEWTON:
        return inv_r3, inv_r
    u = r * inv_length
    u2 = u * u
    h3 = inv_length * inv_length * inv_length
    inner = h3 * (32.0 / 3.0 + u2 * (32.0 * u - 38.4))
    # inv_h^3 / (15 u^3) = 1 / (15 r^3): the outer piece needs no second division
    middle = (h3 * (64.0 / 3.0 - 48.0 * u + 38.4 * u2 - 32.0 / 3.0 * u2 * u)
              - inv_r3 * (1.0 / 15.0))
    force = inner if u < 0.5 else (middle if u < 1.0 else inv_r3)
    if not with_potential:
        return force, 0.0
    p_inner = inv_length * (2.8 - u2 * (16.0 / 3.0 + u2 * (-9.6 + 6.4 * u)))
    p_middle = (inv_length * (3.2 - u2 * (32.0 / 3.0 + u * (-16.0 + u * (9.6 - 32.0 / 15.0 * u))))
                - inv_r * (1.0 / 15.0))
    potential = p_inner if u < 0.5 else (p_middle if u < 1.0 else inv_r)
    return force, potential


def cell_layout(box, r_cut):
    """(n_cells, reach): the finest stencil whose +-reach cells cover r_cut without revisiting a cell."""
    for reach in (2, 1):
        n_cells = int(reach * box / r_cut)
        if n_cells >= 2 * reach + 1:
            return n_cells, reach
    return 1, 0  # one cell: every pair is a candidate, minimum image per pair


@njit(cache=True)
def build_cells(pos, box, n_cells):
    """Counting sort into n_cells^3 cells: (cell_start (n_cells^3+1,), order (N,), cell_of (N,))."""
    n = pos.shape[0]
    n_total = n_cells * n_cells * n_cells
    cell_of = np.empty(n, dtype=np.int64)
    counts = np.zeros(n_total + 1, dtype=np.int64)
    scale = n_cells / box
    for p in range(n):
        cx = min(int(pos[p, 0] * scale), n_cells - 1)
        cy = min(int(pos[p, 1] * scale), n_cells - 1)
        cz = min(int(pos[p, 2] * scale), n_cells - 1)
        cell_of[p] = (cx * n_cells + cy) * n_cells + cz
        counts[cell_of[p] + 1] += 1
    for c in range(n_total):
        counts[c + 1] += counts[c]
    fill = counts[:n_total].copy()
    order = np.empty(n, dtype=np.int64)
    for p in range(n):
        order[fill[cell_of[p]]] = p
        fill[cell_of[p]] += 1
    return counts, order, cell_of[order]


@njit(cache=True, inline="always")
def _wrap(c, n_cells, box):
    """(wrapped cell index, coordinate shift of the image)."""
    if c < 0:
        return c + n_cells, -box
    if c >= n_cells:
        return c - n_cells, box
    return c, 0.0


@njit(cache=True, inline="always")
def _pair_terms(i, xi, yi, zi, count, cx, cy, cz, cm, ci, table, inv_step, r_cut2, softening,
                length, inv_length, minimum_image, box, with_potential):
    """Sums over the first ``count`` candidates (image coordinates cx, cy, cz, masses cm,
    indices ci), candidate i itself excluded, of target i's pair terms:
    (sum m_j F dx, sum m_j F dy, sum m_j F dz, sum m_j P)."""
    ax = 0.0
    ay = 0.0
    az = 0.0
    phi = 0.0
    for k in range(count):
        dx = xi - cx[k]
        dy = yi - cy[k]
        dz = zi - cz[k]
        if minimum_image:
            dx -= box * math.floor(dx / box + 0.5)
            dy -= box * math.floor(dy / box + 0.5)
            dz -= box * math.floor(dz / box + 0.5)
        r2 = dx * dx + dy * dy + dz * dz
        r = math.sqrt(r2)
        soft_force, soft_potential = _softened_law(r2, softening, length, inv_length,
                                                   with_potential)
        inside = (r2 < r_cut2) & (ci[k] != i)
        if softening == SOFTENING_NEWTON:
            inside = inside & (r2 > 0.0)  # coincident Newtonian pair: undefined, skipped
        force = soft_force - _interpolate(r, table, inv_step, 0)
        mf = cm[k] * force if inside else 0.0
        ax += mf * dx
        ay += mf * dy
        az += mf * dz
        if with_potential:
            potential = soft_potential - _interpolate(r, table, inv_step, 4)
            phi += cm[k] * potential if inside else 0.0
    return ax, ay, az, phi


@functools.lru_cache(maxsize=None)
def pair_sum(parallel, softening, with_potential, minimum_image):
    """The short-range sums per target, parallel (over cells) or serial (the same sums either
    way), its switches frozen at compile time so that the inner loop is branch-free.

    Per cell, the particles of its +-reach stencil are first copied, shifted to their periodic
    image, into one contiguous candidate list that every target of the cell then sums over:
    one long vectorised loop per target instead of 25 runs of ~13 (measured 4x faster).
    """
    loop_range = prange if parallel else range

    @njit(cache=True, parallel=parallel, fastmath=PAIR_LOOP_FASTMATH, error_model="numpy")
    def pairs(x, y, z, mass, box, n_cells, reach, cell_start, table, inv_step, r_cut, length,
              G, acc, pot):
        r_cut2 = r_cut * r_cut
        inv_length = 1.0 / length if length > 0.0 else 0.0
        n_total = n_cells * n_cells * n_cells
        chunks = min(n_total, CELL_CHUNKS)
        for chunk in loop_range(chunks):
            capacity = 0
            cx = np.empty(0)
            cy = np.empty(0)
            cz = np.empty(0)
            cm = np.empty(0)
            ci = np.empty(0, dtype=np.int64)
            for cell in range(chunk * n_total // chunks, (chunk + 1) * n_total // chunks):
                first = cell_start[cell]
                end = cell_start[cell + 1]
                if first == end:
                    continue
                c_z = cell % n_cells
                c_y = (cell // n_cells) % n_cells
                c_x = cell // (n_cells * n_cells)
                size = 0
                for ox in range(-reach, reach + 1):
                    wx, sx = _wrap(c_x + ox, n_cells, box)
                    for oy in range(-reach, reach + 1):
                        wy, sy = _wrap(c_y + oy, n_cells, box)
                        base = (wx * n_cells + wy) * n_cells
                        for oz in range(-reach, reach + 1):
                            wz, sz = _wrap(c_z + oz, n_cells, box)
                            size += cell_start[base + wz + 1] - cell_start[base + wz]
                if size > capacity:  # the chunk's scratch grows to its largest stencil
                    capacity = 2 * size
                    cx = np.empty(capacity)
                    cy = np.empty(capacity)
                    cz = np.empty(capacity)
                    cm = np.empty(capacity)
                    ci = np.empty(capacity, dtype=np.int64)
                count = 0
                for ox in range(-reach, reach + 1):
                    wx, sx = _wrap(c_x + ox, n_cells, box)
                    for oy in range(-reach, reach + 1):
                        wy, sy = _wrap(c_y + oy, n_cells, box)
                        base = (wx * n_cells + wy) * n_cells
                        for oz in range(-reach, reach + 1):
                            wz, sz = _wrap(c_z + oz, n_cells, box)
                            for j in range(cell_start[base + wz], cell_start[base + wz + 1]):
                                cx[count] = x[j] + sx
                                cy[count] = y[j] + sy
                                cz[count] = z[j] + sz
                                cm[count] = mass[j]
                                ci[count] = j
                                count += 1
                for i in range(first, end):
                    ax, ay, az, phi = _pair_terms(i, x[i], y[i], z[i], count, cx, cy, cz, cm, ci,
                                                  table, inv_step, r_cut2, softening, length,
                                                  inv_length, minimum_image, box, with_potential)
                    acc[i, 0] = -G * ax
                    acc[i, 1] = -G * ay
                    acc[i, 2] = -G * az
                    if with_potential:
                        pot[i] = -G * phi

    return pairs


def short_range(pos, mass, box, split_radius, r_cut, G, kernel_id, length, potential=True):
    """Short-range accelerations (and potentials, else None) of wrapped positions, caller's order."""
    n_cells, reach = cell_layout(box, r_cut)
    cell_start, order, _ = build_cells(pos, box, n_cells)
    spos = np.ascontiguousarray(pos[order].T)  # (3, N): contiguous runs per axis
    smass = np.ascontiguousarray(mass[order])
    table, inv_step = long_range_table(float(split_radius), float(r_cut))
    if not length > 0.0:
        softening = SOFTENING_NEWTON
    elif kernel_id == KERNEL_SPLINE:
        softening = SOFTENING_SPLINE
    else:
        softening = SOFTENING_PLUMMER
    acc_sorted = np.empty((pos.shape[0], 3))
    pot_sorted = np.empty(pos.shape[0] if potential else 0)
    pairs = pair_sum(pos.shape[0] >= PARALLEL_MIN_PARTICLES, softening, bool(potential),
                     n_cells == 1)
    pairs(spos[0], spos[1], spos[2], smass, float(box), n_cells, reach, cell_start, table,
          inv_step, float(r_cut), float(length), float(G), acc_sorted, pot_sorted)
    acc = np.empty_like(acc_sorted)
    acc[order] = acc_sorted
    if not potential:
        return acc, None
    pot = np.empty(pos.shape[0])
    pot[order] = pot_sorted
    return acc, pot


@njit(cache=True, error_model="numpy")
def _target_pairs(tx, ty, tz, target_index, sx, sy, sz, smass, source_index, box, n_cells,
                  cell_start, table, inv_step, r_cut, softening, length, G, acc):
    """Short-range sums at the targets from the cell-sorted sources (cells of side >= r_cut, the
    +-1 stencil), a pair whose target and source are one particle (equal index) skipped.
    Serial: used where either side is a few hundred particles (cross_short_range)."""
    r_cut2 = r_cut * r_cut
    inv_length = 1.0 / length if length > 0.0 else 0.0
    scale = n_cells / box
    reach = 1 if n_cells >= 3 else 0
    for t in range(tx.shape[0]):
        xi = tx[t]
        yi = ty[t]
        zi = tz[t]
        c_x = min(int(xi * scale), n_cells - 1)
        c_y = min(int(yi * scale), n_cells - 1)
        c_z = min(int(zi * scale), n_cells - 1)
        ax = 0.0
        ay = 0.0
        az = 0.0
        for ox in range(-reach, reach + 1):
            wx, shx = _wrap(c_x + ox, n_cells, box)
            for oy in range(-reach, reach + 1):
                wy, shy = _wrap(c_y + oy, n_cells, box)
                base = (wx * n_cells + wy) * n_cells
                for oz in range(-reach, reach + 1):
                    wz, shz = _wrap(c_z + oz, n_cells, box)
                    for k in range(cell_start[base + wz], cell_start[base + wz + 1]):
                        dx = xi - (sx[k] + shx)
                        dy = yi - (sy[k] + shy)
                        dz = zi - (sz[k] + shz)
                        if reach == 0:
                            dx -= box * math.floor(dx / box + 0.5)
                            dy -= box * math.floor(dy / box + 0.5)
                            dz -= box * math.floor(dz / box + 0.5)
                        r2 = dx * dx + dy * dy + dz * dz
                        if r2 >= r_cut2 or source_index[k] == target_index[t]:
                            continue
                        if softening == SOFTENING_NEWTON and r2 == 0.0:
                            continue
                        soft_force, _ = _softened_law(r2, softening, length, inv_length, False)
                        mf = smass[k] * (soft_force - _interpolate(math.sqrt(r2), table,
                                                                    inv_step, 0))
                        ax += mf * dx
                        ay += mf * dy
                        az += mf * dz
        acc[t, 0] = -G * ax
        acc[t, 1] = -G * ay
        acc[t, 2] = -G * az


def cross_short_range(target_pos, target_index, source_pos, source_mass, source_index, box,
                      split_radius, r_cut, G, kernel_id, length):
    """Short-range accelerations at ``target_pos`` (wrapped) from the sources alone (wrapped
    positions, masses), the law of :func:`short_range`; a target and a source with the same
    index are one particle (no self-force). For few targets or few sources (the pairs of a
    clump), where the stencil copy of :func:`short_range` would not pay."""
    n_cells = int(box / r_cut)  # cells >= r_cut: the +-1 stencil holds every pair
    if n_cells < 3:
        n_cells = 1  # one cell, the minimum image per pair
    cell_start, order, _ = build_cells(source_pos, box, n_cells)
    spos = np.ascontiguousarray(source_pos[order].T)
    table, inv_step = long_range_table(float(split_radius), float(r_cut))
    if not length > 0.0:
        softening = SOFTENING_NEWTON
    elif kernel_id == KERNEL_SPLINE:
        softening = SOFTENING_SPLINE
    else:
        softening = SOFTENING_PLUMMER
    tpos = np.ascontiguousarray(target_pos.T)
    acc = np.empty((target_pos.shape[0], 3))
    _target_pairs(tpos[0], tpos[1], tpos[2], np.ascontiguousarray(target_index, dtype=np.int64),
                  spos[0], spos[1], spos[2], np.ascontiguousarray(source_mass[order]),
                  np.ascontiguousarray(np.asarray(source_index, dtype=np.int64)[order]),
                  float(box), n_cells, cell_start, table, inv_step, float(r_cut), softening,
                  float(length), float(G), acc)
    return acc
