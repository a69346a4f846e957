"""Neighbour search by cell lists, periodic or open, for smoothing lengths that vary widely.

The pair list holds, for each particle i, every j != i with r_ij < max(R_i, R_j), where R is the
search radius (2h for SPH). It is symmetric (j in L(i) <=> i in L(j)), so the density and force
loops can gather over it in parallel without write races, and any pair symmetrisation
(whose support never exceeds 2 max(h_i, h_j)) finds all its pairs.

It is built in two steps: a parallel gather over the cells that [x_i - R_i, x_i + R_i]^3
overlaps (the range adapts to R_i, so a 10x spread of h costs only where the large h are; the
cells are read as contiguous runs of a cell-sorted copy of the positions), then a transpose
that adds the pairs seen only from the other side (R_i <= r_ij < R_j), marked by the gather.
"""

import math

import numpy as np
from numba import njit, prange

CELLS_PER_SUPPORT = 1  # cell edge = median search radius: measured fastest (fewer, fuller cells)
MAX_CELLS_PER_PARTICLE = 2  # cap on total cells relative to N, so sparse systems stay cheap


@njit(cache=True, inline="always")
def periodic_delta(d, length):
    """Minimum-image separation along one axis; exact negation for (i, j) -> (j, i).

    Open boundaries pass length = inf, so neither branch is ever taken; keeping a boolean
    "periodic" flag out of the innermost loops measured 2x faster (LLVM keeps them branch-light).
    """
    half = 0.5 * length
    if d > half:
        return d - length
    if d < -half:
        return d + length
    return d


def kernel_lengths(box):
    """Box edge lengths for the numba loops: the periodic edges, or inf for open boundaries."""
    return box.lengths if box.periodic else np.full(3, np.inf)


@njit(cache=True)
def _cell_index(x, origin, cell_size, ncell):
    c = int(math.floor((x - origin) / cell_size))
    if c < 0:
        return 0
    if c >= ncell:
        return ncell - 1
    return c


@njit(cache=True)
def build_cell_list(position, origin, cell_size, ncell):
    """Counting sort of particles into cells; returns (cell_start, order).

    order lists particle indices sorted by cell (x-major), so order is also the permutation
    used to re-sort particles for memory locality.
    """
    n = position.shape[0]
    total = ncell[0] * ncell[1] * ncell[2]
    cell_of = np.empty(n, dtype=np.int64)
    for i in range(n):
        cx = _cell_index(position[i, 0], origin[0], cell_size[0], ncell[0])
        cy = _cell_index(position[i, 1], origin[1], cell_size[1], ncell[1])
        cz = _cell_index(position[i, 2], origin[2], cell_size[2], ncell[2])
        cell_of[i] = (cx * ncell[1] + cy) * ncell[2] + cz
    return _sorted_by_cell(cell_of, total)


@njit(cache=True)
def _sorted_by_cell(cell_of, total):
    """Counting sort of particles by their cell numbers: (cell_start, order), order listing the
    particles cell by cell (each cell's in index order)."""
    n = cell_of.shape[0]
    cell_start = np.zeros(total + 1, dtype=np.int64)
    for i in range(n):
        cell_start[cell_of[i] + 1] += 1
    for c in range(total):
        cell_start[c + 1] += cell_start[c]
    cursor = cell_start[:-1].copy()
    order = np.empty(n, dtype=np.int64)
    for i in range(n):
        c = cell_of[i]
        order[cursor[c]] = i
        cursor[c] += 1
    return cell_start, order


@njit(cache=True, inline="always")
def _cell_span(x, reach, origin, cell_size, ncell, periodic):
    """Unwrapped cell indices [lo, hi] overlapped by [x - reach, x + reach] along one axis.

    Periodic: indices outside [0, ncell) stand for images of the box (see _image); the span may
    exceed ncell cells, each visit then being a different image, none of which can hold the
    same particle within reach twice (reach < L/2). Open: clamped to the grid.
    """
    lo = int(math.floor((x - reach - origin) / cell_size))
    hi = int(math.floor((x + reach - origin) / cell_size))
    if not periodic:
        lo = max(lo, 0)
        hi = min(hi, ncell - 1)
    return lo, hi


@njit(cache=True, inline="always")
def _image(c, ncell, length):
    """(wrapped cell index, coordinate shift of the image) of an unwrapped cell index.

    By comparisons, not %: an integer division per visited row measured as costly as the
    distance tests themselves.
    """
    wrapped = c
    shift = 0.0
    while wrapped < 0:
        wrapped += ncell
        shift -= length
    while wrapped >= ncell:
        wrapped -= ncell
        shift += length
    return wrapped, shift


@njit(cache=True, inline="always")
def _gap(x, c, origin, cell_size):
    """Distance from x to the slab of unwrapped cell c along one axis (0 inside it)."""
    low = origin + c * cell_size
    if x < low:
        return low - x
    high = low + cell_size
    if x > high:
        return x - high
    return 0.0


def _make_gather(fill):
    """Build the gather loop with ``fill`` frozen at compile time (a runtime flag in the
    innermost loop measured ~2x slower)."""

    @njit(cache=True, parallel=True)
    def gather(position, radius, slack, origin, cell_size, ncell, periodic, lengths, cell_start,
               order, sorted_position, sorted_radius, offsets, out_index, one_sided):
        """Count (fill=False, into offsets[i+1]) or list (fill=True) j != i with r_ij < R_i.

        Cells are visited as (x, y) rows whose slab lies within R_i of x_i, each row as one
        contiguous run (per image) of the cell-sorted positions along z, trimmed to the chord
        sqrt(R_i^2 - d_xy^2) (so the candidates fill little more than the sphere); periodic
        images by explicit shifts. Cell bounds are widened by ``slack`` so that rounding of the
        cell assignment never hides a neighbour. fill=True also marks in one_sided[k] the pairs
        with r_ij >= R_j (j does not list i: the completion adds them). Writes are branch-free:
        each candidate is stored at the row's next free slot and kept only if it is within R_i
        (out_index[-1] takes the overflow of a full row).
        """
        n = position.shape[0]
        nx = ncell[0]
        ny = ncell[1]
        nz = ncell[2]
        overflow = out_index.shape[0] - 1
        for i in prange(n):
            xi = position[i, 0]
            yi = position[i, 1]
            zi = position[i, 2]
            ri = radius[i]
            r2max = ri * ri
            reach = ri + slack
            reach2 = reach * reach
            lox, hix = _cell_span(xi, reach, origin[0], cell_size[0], nx, periodic)
            loy, hiy = _cell_span(yi, reach, origin[1], cell_size[1], ny, periodic)
            count = 0
            start = offsets[i]
            end = offsets[i + 1]
            for a in range(lox, hix + 1):
                gx = _gap(xi, a, origin[0], cell_size[0])
                wa, shift_x = _image(a, nx, lengths[0])
                px = xi - shift_x
                for b in range(loy, hiy + 1):
                    gy = _gap(yi, b, origin[1], cell_size[1])
                    d2 = gx * gx + gy * gy
                    if d2 >= reach2:
                        continue
                    chord = math.sqrt(reach2 - d2)
                    loz, hiz = _cell_span(zi, chord, origin[2], cell_size[2], nz, periodic)
                    wb, shift_y = _image(b, ny, lengths[1])
                    py = yi - shift_y
                    row = (wa * ny + wb) * nz
                    c = loz
                    while c <= hiz:
                        wc, shift_z = _image(c, nz, lengths[2])
                        run = min(hiz - c, nz - 1 - wc)  # cells after c in the same image
                        pz = zi - shift_z
                        k_end = cell_start[row + wc + run + 1]
                        if fill:
                            for k in range(cell_start[row + wc], k_end):
                                dx = px - sorted_position[0, k]
                                dy = py - sorted_position[1, k]
                                dz = pz - sorted_position[2, k]
                                r2 = dx * dx + dy * dy + dz * dz
                                j = order[k]
                                slot = start + count
                                if slot >= end:
                                    slot = overflow
                                rj = sorted_radius[k]
                                out_index[slot] = j
                                one_sided[slot] = r2 >= rj * rj
                                count += (r2 < r2max) & (j != i)
                        else:
                            for k in range(cell_start[row + wc], k_end):
                                dx = px - sorted_position[0, k]
                                dy = py - sorted_position[1, k]
                                dz = pz - sorted_position[2, k]
                                count += dx * dx + dy * dy + dz * dz < r2max
                        c += run + 1
            if not fill:
                offsets[i + 1] = count - 1  # i found itself once (its own image, r = 0)

    return gather


_count_within = _make_gather(False)
_list_within = _make_gather(True)


@njit(cache=True, parallel=True)
def _symmetric_completion(offsets_a, index_a, one_sided):
    """Add to L(j) every i whose gather found j with r_ij >= R_j (seen only from i's side).

    The marked pairs are few wherever h varies smoothly; their scatter is serial (it would
    race), the copy of the gathered rows parallel. Extras follow each row, sources ascending.
    """
    n = offsets_a.shape[0] - 1
    marked = np.zeros(n, dtype=np.int64)  # marked pairs in row i
    for i in prange(n):
        m = 0
        for k in range(offsets_a[i], offsets_a[i + 1]):
            m += one_sided[k]
        marked[i] = m
    extra = np.zeros(n, dtype=np.int64)
    for i in range(n):
        if marked[i]:
            for k in range(offsets_a[i], offsets_a[i + 1]):
                if one_sided[k]:
                    extra[index_a[k]] += 1
    offsets = np.zeros(n + 1, dtype=np.int64)
    for i in range(n):
        offsets[i + 1] = offsets[i] + (offsets_a[i + 1] - offsets_a[i]) + extra[i]
    index = np.empty(offsets[n], dtype=np.int32)
    for i in prange(n):
        base = offsets[i] - offsets_a[i]
        for k in range(offsets_a[i], offsets_a[i + 1]):
            index[base + k] = index_a[k]
    cursor = np.empty(n, dtype=np.int64)
    for i in range(n):
        cursor[i] = offsets[i] + (offsets_a[i + 1] - offsets_a[i])
    for i in range(n):
        if marked[i]:
            for k in range(offsets_a[i], offsets_a[i + 1]):
                if one_sided[k]:
                    j = index_a[k]
                    index[cursor[j]] = i
                    cursor[j] += 1
    return offsets, index


SKIN_BINS = 64  # classes of h (log-spaced) for the skin criterion below


@njit(cache=True)
def skin_covers(position, built_at, lengths, h, radius):
    """True if a pair list built at ``built_at`` to radii ``radius`` still holds every pair
    within 2 max(h_i, h_j) now (the pairs any loop needs): skin_use(...) <= radius for all."""
    use = skin_use(position, built_at, lengths, h)
    for k in range(use.shape[0]):
        if not use[k] <= radius[k]:
            return False
    return True


@njit(cache=True)
def skin_use(position, built_at, lengths, h):
    """Per particle, the search radius at the build that the pairs it needs now call for: the
    list holds them all when skin_use <= radius everywhere.

    With d_k = x_k - x_k(build) (minimum image) and a pair (i, j) in which i has the larger h
    now, r(build) <= r(now) + |d_i - d_j| < 2 h_i + |d_i - d_j|, which is <= R_i (so the pair
    was listed) if 2 h_i + |d_i - c| + D <= R_i, where c is the centre of the bounding box of
    the displacements of all particles with h <= h_i and D its half-diagonal. Those sets are
    taken as prefixes of log-spaced classes of h. So only motion relative to particles of
    smaller h uses up a particle's skin: a small-h clump moving through a medium at rest
    exhausts the medium's wide skin, not its own narrow one.
    """
    n = position.shape[0]
    use = np.empty(n)
    if n == 0:
        return use
    low = math.log(h[0])
    high = low
    for k in range(n):
        v = math.log(h[k])
        low = min(low, v)
        high = max(high, v)
    width = (high - low) / SKIN_BINS if high > low else 1.0
    box_lo = np.full((SKIN_BINS, 3), np.inf)
    box_hi = np.full((SKIN_BINS, 3), -np.inf)
    bins = np.empty(n, dtype=np.int64)
    moved = np.empty((n, 3))
    for k in range(n):
        b = min(int((math.log(h[k]) - low) / width), SKIN_BINS - 1)
        bins[k] = b
        for a in range(3):
            d = periodic_delta(position[k, a] - built_at[k, a], lengths[a])
            moved[k, a] = d
            box_lo[b, a] = min(box_lo[b, a], d)
            box_hi[b, a] = max(box_hi[b, a], d)
    for b in range(1, SKIN_BINS):  # prefixes: every class of h up to this one
        for a in range(3):
            box_lo[b, a] = min(box_lo[b, a], box_lo[b - 1, a])
            box_hi[b, a] = max(box_hi[b, a], box_hi[b - 1, a])
    for k in range(n):
        b = bins[k]
        offset2 = 0.0
        half2 = 0.0
        for a in range(3):
            centre = 0.5 * (box_lo[b, a] + box_hi[b, a])
            offset2 += (moved[k, a] - centre) ** 2
            half2 += (0.5 * (box_hi[b, a] - box_lo[b, a])) ** 2
        use[k] = 2.0 * h[k] + math.sqrt(offset2) + math.sqrt(half2)
    return use


@njit(cache=True)
def widen_rows(offsets, index, built_at, new_radius, rows, lengths):
    """The pair list of ``neighbour_list(built_at, R')`` from the one built to radii R, where
    R' = ``new_radius`` >= R differs only at the particles ``rows`` (a few, ascending): their rows
    listed again by brute force over every particle (r_ij < max(R'_i, R'_j) at the build
    positions), each new partner j given i at the end of its row. The pairs are those of a
    rebuild to R'; a row's order may differ (sums over it agree to round-off).

    O(len(rows) N + pairs): for the few particles whose h outgrew the skin in one step, where
    a rebuild would cost O(N) searches. Returns (offsets, index)."""
    n = offsets.shape[0] - 1
    m = rows.shape[0]
    slot = np.full(n, -1, dtype=np.int64)  # t for rows[t], -1 for the rows kept
    for t in range(m):
        slot[rows[t]] = t
    counts = np.zeros(m, dtype=np.int64)
    extra = np.zeros(n, dtype=np.int64)
    new_offsets = np.zeros(n + 1, dtype=np.int64)
    new_index = np.empty(0, dtype=index.dtype)
    cursor = np.empty(n, dtype=np.int64)
    for listing in (False, True):  # count, then list
        if listing:
            for i in range(n):
                size = (counts[slot[i]] if slot[i] >= 0
                        else offsets[i + 1] - offsets[i] + extra[i])
                new_offsets[i + 1] = new_offsets[i] + size
            new_index = np.empty(new_offsets[n], dtype=index.dtype)
            for i in range(n):
                cursor[i] = new_offsets[i]
                if slot[i] < 0:  # the old row first
                    for k in range(offsets[i], offsets[i + 1]):
                        new_index[cursor[i]] = index[k]
                        cursor[i] += 1
        for t in range(m):
            f = rows[t]
            for j in range(n):
                if j == f:
                    continue
                r2 = 0.0
                for c in range(3):
                    d = periodic_delta(built_at[f, c] - built_at[j, c], lengths[c])
                    r2 += d * d
                reach = max(new_radius[f], new_radius[j])
                if not r2 < reach * reach:
                    continue
                if listing:
                    new_index[cursor[f]] = j
                    cursor[f] += 1
                else:
                    counts[t] += 1
                if slot[j] >= 0:
                    continue  # a widened row: listed in full by its own pass
                listed = False  # in j's old row already (searched, so no rounding doubt)
                for k in range(offsets[j], offsets[j + 1]):
                    if index[k] == f:
                        listed = True
                        break
                if not listed:
                    if listing:
                        new_index[cursor[j]] = f
                        cursor[j] += 1
                    else:
                        extra[j] += 1
    return new_offsets, new_index


@njit(cache=True, parallel=True)
def permute_pairs(offsets, index, order):
    """The CSR pair list of particles re-sorted by ``order`` (new particle k = old order[k]):
    the same pairs, each row in the same order, so sums over it are unchanged bit for bit."""
    n = order.shape[0]
    inverse = np.empty(n, dtype=np.int64)
    for k in prange(n):
        inverse[order[k]] = k
    new_offsets = np.zeros(n + 1, dtype=np.int64)
    for k in range(n):
        new_offsets[k + 1] = new_offsets[k] + (offsets[order[k] + 1] - offsets[order[k]])
    new_index = np.empty_like(index)
    for k in prange(n):
        old = order[k]
        base = new_offsets[k] - offsets[old]
        for m in range(offsets[old], offsets[old + 1]):
            new_index[base + m] = inverse[index[m]]
    return new_offsets, new_index


def cell_grid(position, radius, box):
    """Choose (origin, cell_size, ncell, lengths) for a cell list.

    Cells are about median(radius)/CELLS_PER_SUPPORT wide, capped at
    MAX_CELLS_PER_PARTICLE * N cells in total. Open boxes get a grid fitted to the particles.
    """
    n = position.shape[0]
    lengths = kernel_lengths(box)
    if box.periodic:
        origin = np.zeros(3)
        extent = lengths
    else:
        lo = position.min(axis=0)
        hi = position.max(axis=0)
        extent = np.maximum(hi - lo, 1e-12 * max(1.0, float(np.abs(hi).max())))
        origin = lo
    target = float(np.median(radius)) / CELLS_PER_SUPPORT if n else 1.0
    target = max(target, float(extent.max()) / max(1, int(round((MAX_CELLS_PER_PARTICLE * max(n, 1)) ** (1 / 3)))))
    ncell = np.maximum(1, np.floor(extent / target)).astype(np.int64)
    cell_size = extent / ncell
    if not box.periodic:
        # Particles exactly on the upper face belong in the last cell (handled by clamping).
        cell_size = cell_size * (1.0 + 1e-12)
    return origin, cell_size, ncell, lengths


def neighbour_list(position, radius, box):
    """Symmetric pair list for search radii ``radius`` (e.g. 2h), as CSR arrays.

    Returns (offsets, index, gather_count, order): neighbours of i are
    index[offsets[i]:offsets[i+1]] (all j != i with r_ij < max(radius_i, radius_j));
    gather_count[i] is the number of j != i with r_ij < radius_i; order is the cell-sorted
    permutation of the particles (for re-sorting them for locality).
    """
    position = np.ascontiguousarray(position, dtype=np.float64)
    radius = np.ascontiguousarray(radius, dtype=np.float64)
    if box.periodic:
        half = 0.5 * float(box.lengths.min())
        if radius.size and radius.max() > half:
            worst = int(np.argmax(radius))
            raise ValueError(
                f"search radius {radius[worst]:.6g} of particle {worst} exceeds half the periodic "
                f"box ({half:.6g}); the minimum image would miss neighbours: use more particles "
                f"or a smaller N_SPH"
            )
    if radius.size and not radius.min() > 0.0:
        worst = int(np.argmin(radius))
        raise ValueError(f"search radius {radius[worst]!r} of particle {worst} must be > 0")
    origin, cell_size, ncell, _ = cell_grid(position, radius, box)
    cell_start, order = build_cell_list(position, origin, cell_size, ncell)
    sorted_position = np.ascontiguousarray(position[order].T)  # (3, N): contiguous runs per axis
    sorted_radius = np.ascontiguousarray(radius[order])
    n = position.shape[0]
    offsets_a = np.zeros(n + 1, dtype=np.int64)
    no_index = np.empty(0, dtype=np.int32)
    no_flags = np.empty(0, dtype=np.uint8)
    image_lengths = box.lengths  # zeros for an open box: no images (inf would give 0 x inf)
    # rounding of a coordinate (~1e-16 of its size) must never move a neighbour out of the
    # visited cells: widen them by far more than that, far less than any cell
    slack = 1e-12 * (float(np.max(np.abs(origin))) + float(np.max(cell_size * ncell))
                     + float(radius.max(initial=0.0)))
    _count_within(position, radius, slack, origin, cell_size, ncell, box.periodic,
                  image_lengths, cell_start, order, sorted_position, sorted_radius, offsets_a,
                  no_index, no_flags)
    gather_count = offsets_a[1:].copy()
    np.cumsum(offsets_a, out=offsets_a)
    index_a = np.empty(offsets_a[-1] + 1, dtype=np.int32)  # + 1: the overflow slot
    one_sided = np.empty(offsets_a[-1] + 1, dtype=np.uint8)
    _list_within(position, radius, slack, origin, cell_size, ncell, box.periodic,
                 image_lengths, cell_start, order, sorted_position, sorted_radius, offsets_a,
                 index_a, one_sided)
    offsets, index = _symmetric_completion(offsets_a, index_a, one_sided)
    return offsets, index, gather_count, order


# The pair rows of a few particles (individual time steps): a grid per class of search radius.
LEVEL_RATIO = 2.0  # radii within a factor 2 share a level's grid
# Relative widening of the row search's cells and grid against rounding (as neighbour_list's):
# far above a coordinate's rounding (~1e-16 of its size), far below any cell.
CELL_ROUNDING = 1e-12
ROW_CELLS_PER_SUPPORT = 2  # cell edge: half the level's largest R (measured: 2.5x fewer ns
# per pair than 1 where R spreads 4x, the same where it does not)


@njit(cache=True)
def _level(radius, r_min, n_levels):
    """The level of a search radius: floor(log_LEVEL_RATIO(R / r_min)), at most the last."""
    return min(int(math.floor(math.log(radius / r_min) / math.log(LEVEL_RATIO))), n_levels - 1)


@njit(cache=True)
def _level_sizes(radius, r_min, n_levels):
    """(particles, largest R) of each level."""
    count = np.zeros(n_levels, dtype=np.int64)
    largest = np.zeros(n_levels)
    for i in range(radius.shape[0]):
        lv = _level(radius[i], r_min, n_levels)
        count[lv] += 1
        largest[lv] = max(largest[lv], radius[i])
    return count, largest


@njit(cache=True)
def _level_cell_sort(position, radius, r_min, origin, cell_sizes, ncells, cell_bases, total):
    """Counting sort of the particles into the cells of their levels' grids, all levels' cells
    numbered in one range (level lv's from cell_bases[lv]): (cell_start, order)."""
    n = position.shape[0]
    n_levels = cell_bases.shape[0]
    cell_of = np.empty(n, dtype=np.int64)
    for i in range(n):
        lv = _level(radius[i], r_min, n_levels)
        cx = _cell_index(position[i, 0], origin[0], cell_sizes[lv, 0], ncells[lv, 0])
        cy = _cell_index(position[i, 1], origin[1], cell_sizes[lv, 1], ncells[lv, 1])
        cz = _cell_index(position[i, 2], origin[2], cell_sizes[lv, 2], ncells[lv, 2])
        cell_of[i] = cell_bases[lv] + (cx * ncells[lv, 1] + cy) * ncells[lv, 2] + cz
    return _sorted_by_cell(cell_of, total)


@njit(cache=True, inline="always")
def _visit_level(xi, yi, zi, i, ri2, reach, origin, cell_size, ncell, periodic, lengths,
                 cell_start, order, sorted_position, sorted_radius, start, end, out_index,
                 fill):
    """Count (fill=False) or list (from out_index[start], the overflow past ``end`` into
    out_index[-1]) the j != i of one level's grid with r_ij < max(R_i, R_j), visiting its
    cells within ``reach`` (at least both radii, widened by the slack) of x_i."""
    count = 0
    overflow = out_index.shape[0] - 1
    reach2 = reach * reach
    lox, hix = _cell_span(xi, reach, origin[0], cell_size[0], ncell[0], periodic)
    loy, hiy = _cell_span(yi, reach, origin[1], cell_size[1], ncell[1], periodic)
    for a in range(lox, hix + 1):
        gx = _gap(xi, a, origin[0], cell_size[0])
        wa, shift_x = _image(a, ncell[0], lengths[0])
        px = xi - shift_x
        for b in range(loy, hiy + 1):
            gy = _gap(yi, b, origin[1], cell_size[1])
            d2 = gx * gx + gy * gy
            if d2 >= reach2:
                continue
            chord = math.sqrt(reach2 - d2)
            loz, hiz = _cell_span(zi, chord, origin[2], cell_size[2], ncell[2], periodic)
            wb, shift_y = _image(b, ncell[1], lengths[1])
            py = yi - shift_y
            row = (wa * ncell[1] + wb) * ncell[2]
            c = loz
            while c <= hiz:
                wc, shift_z = _image(c, ncell[2], lengths[2])
                run = min(hiz - c, ncell[2] - 1 - wc)  # cells after c in the same image
                pz = zi - shift_z
                for k in range(cell_start[row + wc], cell_start[row + wc + run + 1]):
                    dx = px - sorted_position[0, k]
                    dy = py - sorted_position[1, k]
                    dz = pz - sorted_position[2, k]
                    r2 = dx * dx + dy * dy + dz * dz
                    rj = sorted_radius[k]
                    j = order[k]
                    if fill:
                        slot = start + count
                        if slot >= end:
                            slot = overflow
                        out_index[slot] = j
                    count += (r2 < max(ri2, rj * rj)) & (j != i)
                c += run + 1
    return count


def _make_row_gather(fill):
    """The row search with ``fill`` frozen at compile time (as _make_gather)."""

    @njit(cache=True, parallel=True)
    def row_gather(position, radius, rows, slack, periodic, lengths, level_max, origin,
                   cell_sizes, ncells, cell_bases, cell_start, order, sorted_position,
                   sorted_radius, offsets, out_index, counts):
        """For each particle i of ``rows``: count (into offsets[i + 1]) or list (into
        out_index[offsets[i]:offsets[i + 1]], its count into counts[i], what does not fit
        lost) its j != i with r_ij < max(R_i, R_j), over every level's grid (its cells
        within max(R_i, the level's largest R) of x_i)."""
        for a in prange(rows.shape[0]):
            i = rows[a]
            ri = radius[i]
            count = 0
            for level in range(level_max.shape[0]):
                if level_max[level] == 0.0:
                    continue  # an empty level
                base = cell_bases[level]
                total = ncells[level, 0] * ncells[level, 1] * ncells[level, 2]
                count += _visit_level(
                    position[i, 0], position[i, 1], position[i, 2], i, ri * ri,
                    max(ri, level_max[level]) + slack, origin, cell_sizes[level],
                    ncells[level], periodic, lengths, cell_start[base:base + total + 1],
                    order, sorted_position, sorted_radius, offsets[i] + count, offsets[i + 1],
                    out_index, fill)
            if fill:
                counts[i] = count
            else:
                offsets[i + 1] = count
    return row_gather


_count_rows = _make_row_gather(False)
_list_rows = _make_row_gather(True)


def row_pairs(position, radius, box, rows, capacity=None):
    """The pair list's rows of the particles ``rows`` only, as CSR arrays over all particles
    (the other rows empty): every j != i with r_ij < max(R_i, R_j), the pairs neighbour_list
    lists, found from the current positions alone (no Verlet skin) in O(N) for a counting
    sort and O(candidates of ``rows``) for the search. For individual time steps, where a
    substep needs the rows of its few active particles and a full list would cost O(N pairs).

    One grid would make the search slow wherever R varies much: a small-R row would visit
    every cell a large R_j reaches across, a large-R row many small cells. So the particles
    are sorted into levels of R within a factor LEVEL_RATIO, each with its own grid of cells
    about as wide as its largest R, and a row visits each level's cells within max(R_i, that
    level's largest R): a few cells per level. Returns (offsets, index), index int64.

    ``capacity`` (per row of ``rows``, e.g. its count at the last query) gives each row room
    for that many pairs, so that one pass lists them (the count pass costs as much as the
    listing); rows with too little room are counted and listed again.
    """
    position = np.ascontiguousarray(position, dtype=np.float64)
    radius = np.ascontiguousarray(radius, dtype=np.float64)
    rows = np.ascontiguousarray(rows, dtype=np.int64)
    n = position.shape[0]
    offsets = np.zeros(n + 1, dtype=np.int64)
    if n == 0 or rows.size == 0:
        return offsets, np.zeros(0, dtype=np.int64)
    if not radius.min() > 0.0:
        worst = int(np.argmin(radius))
        raise ValueError(f"search radius {radius[worst]!r} of particle {worst} must be > 0")
    r_min, r_max = float(radius.min()), float(radius.max())
    if box.periodic and r_max > 0.5 * float(box.lengths.min()):
        worst = int(np.argmax(radius))
        raise ValueError(f"search radius {r_max:.6g} of particle {worst} exceeds half the "
                         f"periodic box ({0.5 * float(box.lengths.min()):.6g}); the minimum "
                         "image would miss neighbours: use more particles or a smaller N_SPH")
    n_levels = int(math.floor(math.log(r_max / r_min) / math.log(LEVEL_RATIO))) + 1
    count, level_max = _level_sizes(radius, r_min, n_levels)
    if box.periodic:
        origin, extent = np.zeros(3), box.lengths.astype(np.float64)
    else:
        origin = position.min(axis=0)
        extent = np.maximum(position.max(axis=0) - origin, CELL_ROUNDING * max(1.0, r_max))
    cell_sizes = np.empty((n_levels, 3))
    ncells = np.ones((n_levels, 3), dtype=np.int64)
    for lv in range(n_levels):
        if count[lv]:  # cells ROW_CELLS_PER_SUPPORT per largest R, at most 2 per particle
            fewest = float(extent.max()) / max(1, int(round(
                (MAX_CELLS_PER_PARTICLE * int(count[lv])) ** (1 / 3))))
            edge = max(float(level_max[lv]) / ROW_CELLS_PER_SUPPORT, fewest)
            ncells[lv] = np.maximum(1, np.floor(extent / edge)).astype(np.int64)
        cell_sizes[lv] = extent / ncells[lv]
    if not box.periodic:
        cell_sizes *= 1.0 + CELL_ROUNDING  # particles on the upper face belong in the last cell
    sizes = np.prod(ncells, axis=1)
    cell_bases = np.concatenate(([0], np.cumsum(sizes)[:-1])).astype(np.int64)
    cell_start, order = _level_cell_sort(position, radius, r_min, origin, cell_sizes, ncells,
                                         cell_bases, int(sizes.sum()))
    sorted_position = np.ascontiguousarray(position[order].T)  # (3, N): contiguous runs
    sorted_radius = np.ascontiguousarray(radius[order])
    # as neighbour_list: rounding must never move a neighbour out of the visited cells
    slack = CELL_ROUNDING * (float(np.max(np.abs(origin))) + float(np.max(extent)) + r_max)
    grids = (slack, box.periodic, box.lengths, level_max, origin, cell_sizes, ncells,
             cell_bases, cell_start, order, sorted_position, sorted_radius)
    # (box.lengths: zeros for an open box, no images)
    counts = np.zeros(n, dtype=np.int64)
    if capacity is None:  # count, then list
        _count_rows(position, radius, rows, *grids, offsets, counts, counts)
        np.cumsum(offsets, out=offsets)
        index = np.empty(offsets[-1] + 1, dtype=np.int64)  # + 1: the overflow slot
        _list_rows(position, radius, rows, *grids, offsets, index, counts)
        return offsets, index[:-1]
    room = np.zeros(n + 1, dtype=np.int64)
    room[rows + 1] = capacity
    np.cumsum(room, out=room)
    spare = np.empty(room[-1] + 1, dtype=np.int64)  # + 1: the overflow slot
    _list_rows(position, radius, rows, *grids, room, spare, counts)
    short = rows[counts[rows] > np.asarray(capacity)]
    if short.size:  # rows without room for all their pairs: counted and listed again
        redo_offsets, redo_index = row_pairs(position, radius, box, short)
    else:
        redo_offsets, redo_index = offsets, spare  # (not read)
    offsets[1:] = counts
    np.cumsum(offsets, out=offsets)
    index = np.empty(offsets[-1], dtype=np.int64)
    _gather_rows(rows, room, spare, offsets, index, counts, redo_offsets, redo_index)
    return offsets, index


@njit(cache=True, parallel=True)
def _gather_rows(rows, room, spare, offsets, index, counts, redo_offsets, redo_index):
    """The final rows: each from its room in ``spare``, or from the list made again when it
    had too little room."""
    for a in prange(rows.shape[0]):
        i = rows[a]
        if counts[i] <= room[i + 1] - room[i]:
            for k in range(counts[i]):
                index[offsets[i] + k] = spare[room[i] + k]
        else:
            for k in range(counts[i]):
                index[offsets[i] + k] = redo_index[redo_offsets[i] + k]


def brute_force_pairs(position, radius, box):
    """Reference O(N^2) numpy pair search: the set of (i, j) with r_ij < max(R_i, R_j)."""
    d = position[:, None, :] - position[None, :, :]
    if box.periodic:
        lengths = box.lengths
        d = d - lengths * np.round(d / lengths)
    r2 = np.einsum("ijk,ijk->ij", d, d)
    reach = np.maximum(radius[:, None], radius[None, :])
    mask = r2 < reach * reach
    np.fill_diagonal(mask, False)
    return mask
