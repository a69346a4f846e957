"""SPH density and smoothing lengths.

Density (Tittley et al. 2001 eq. 2 with the run's symmetrisation, the self term included):
    rho_i = sum_j m_j W_ij,     W_ii = W(0, h_i) for every symmetrisation
(``density_estimate = "symmetrised"``, the default), or the gather estimate with i's own
smoothing length, rho_i = sum_j m_j W(r_ij, h_i) (``"gather"``, as in most modern codes).

Smoothing lengths, two modes:
- ``hydra``: once per step, from the neighbour count of the previous step (Thacker et al. 2000
  eqs 10-11): s = (N_SPH / N_neigh)^(1/3), a = 0.2 (1 + s^2) if s < 1 else 0.2 (1 + s^-3),
  h_new = h_old (1 - a + a s); then h >= h_min. An experiment may cap the factor
  (1 - a + a s) within [1 / (1 + limit), 1 + limit] (``Hydro.h_change_limit``), and give some
  groups another floor (``Hydro.h_min_groups``, see ``h_floor``).
- ``exact``: per particle, 2h_i placed midway between the distances of the N_SPH-th and the
  (N_SPH+1)-th nearest particle (counting i itself), so exactly N_SPH lie inside 2h_i.
N_neigh counts, i itself included, the particles within 2h_i (``neighbour_count = "support"``,
the default, so N_neigh = N_SPH for the N_SPH-1 nearest others) or those with W_ij > 0 under
the run's symmetrisation (``"interacting"``); the paper does not say, and the first choice
shifts h by ~0.6 % against excluding i.
"""

import functools

import numpy as np
from numba import njit, prange
from scipy.spatial import cKDTree

from .kernels import KERNEL_CUBIC_SPLINE, KERNEL_CUBIC_SPLINE_TC92, kernel_dwdr, kernel_w
from .neighbours import periodic_delta
from .symmetrisation import PAIR_LOOP_FASTMATH, pair_dwdr_held, pair_support2, pair_w

SMOOTHING_MODES = ("hydra", "exact")
NEIGHBOUR_COUNTS = {"support": 0, "interacting": 1}  # spf.physics.Hydro.neighbour_count
DENSITY_ESTIMATES = {"symmetrised": 0, "gather": 1}  # spf.physics.Hydro.density_estimate
COUNT_SUPPORT, COUNT_INTERACTING = 0, 1
ESTIMATE_SYMMETRISED, ESTIMATE_GATHER = 0, 1


@functools.lru_cache(maxsize=None)
def _density_loop(symmetrisation, kernel, counting, estimate, with_dh):
    """The density loop with its switches frozen at compile time (symmetrisation and kernel as
    integers cost ~70 % more per pair in the innermost loop, measured)."""
    shape = KERNEL_CUBIC_SPLINE if kernel == KERNEL_CUBIC_SPLINE_TC92 else kernel

    @njit(cache=True, parallel=True, fastmath=PAIR_LOOP_FASTMATH,
          error_model="numpy")
    def loop(position, mass, h, offsets, index, lengths, density, neighbour_count, density_dh):
        n = position.shape[0]
        for i in prange(n):
            hi = h[i]
            reach2 = 4.0 * hi * hi
            xi = position[i, 0]
            yi = position[i, 1]
            zi = position[i, 2]
            rho = mass[i] * kernel_w(0.0, hi, kernel)
            # d rho_i / d h_i of the gather sum at h_i: dW/dh = -(3 W + r dW/dr)/h, the
            # self term -3 W(0, h)/h (the TC92 hold is not part of W: the M4 shape's slope)
            rho_dh = -3.0 * mass[i] * kernel_w(0.0, hi, kernel) / hi
            count = 1
            for k in range(offsets[i], offsets[i + 1]):
                j = index[k]
                dx = periodic_delta(xi - position[j, 0], lengths[0])
                dy = periodic_delta(yi - position[j, 1], lengths[1])
                dz = periodic_delta(zi - position[j, 2], lengths[2])
                r2 = dx * dx + dy * dy + dz * dz
                if counting == COUNT_SUPPORT:
                    count += 1 if r2 < reach2 else 0
                else:
                    count += 1 if r2 < pair_support2(hi, h[j], symmetrisation) else 0
                # no test of the pair's reach: the kernel is 0 beyond it, and a branch here
                # would stop the loop vectorising
                if estimate == ESTIMATE_SYMMETRISED:
                    rho += mass[j] * pair_w(r2 ** 0.5, hi, h[j], symmetrisation, kernel)
                else:
                    rho += mass[j] * kernel_w(r2 ** 0.5, hi, kernel)
                if with_dh:
                    r = r2 ** 0.5
                    rho_dh -= mass[j] * (3.0 * kernel_w(r, hi, kernel)
                                         + r * kernel_dwdr(r, hi, shape)) / hi
            density[i] = rho
            neighbour_count[i] = count
            if with_dh:
                density_dh[i] = rho_dh

    return loop


def density_sum(position, mass, h, offsets, index, lengths, symmetrisation, kernel,
                density, neighbour_count, counting="support", estimate="symmetrised",
                density_dh=None):
    """rho_i = m_i W(0, h_i) + sum_{j in L(i)} m_j W_ij (symmetrised; or W(r_ij, h_i) for
    estimate="gather"); neighbour_count[i] is N_neigh of the hydra update, i included: the
    particles within 2 h_i (counting="support") or with W_ij > 0 ("interacting").

    The pair list may hold pairs beyond the kernels' reach (a Verlet skin): they add nothing.
    lengths: periodic box edges, or inf for open boundaries (see neighbours.kernel_lengths).
    Sums are accumulated in a vectorised order: the same to round-off (~1e-15) as a serial sum.
    ``density_dh`` (N,), when given, receives d rho_i/d h_i of the gather sum at h_i, for the
    grad-h factors (grad_h_factors).
    """
    with_dh = density_dh is not None
    _density_loop(int(symmetrisation), int(kernel), NEIGHBOUR_COUNTS[counting],
                  DENSITY_ESTIMATES[estimate], with_dh)(
        position, mass, h, offsets, index, lengths, density, neighbour_count,
        density_dh if with_dh else np.empty(0))


GRAD_H_DENOMINATOR_FLOOR = 0.1  # 1 + (h/3 rho) d rho/dh -> 0 for a particle whose sum is its
# own term alone (rho ~ h^-3): the factor is capped at 10 there rather than let it diverge


def grad_h_factors(h, density, density_dh):
    """f_i = [1 + (h_i / 3 rho_i) d rho_i/d h_i]^-1 (Springel & Hernquist 2002; Price 2012 eq.
    103), the denominator floored at GRAD_H_DENOMINATOR_FLOOR."""
    return 1.0 / np.maximum(1.0 + h * density_dh / (3.0 * density), GRAD_H_DENOMINATOR_FLOOR)


@functools.lru_cache(maxsize=None)
def _divergence_curl_loop(symmetrisation, kernel, hold_by_group):
    @njit(cache=True, parallel=True, fastmath=PAIR_LOOP_FASTMATH,
          error_model="numpy")
    def loop(position, velocity, mass, density, h, offsets, index, lengths, group, hold_group,
             divergence, curl):
        n = position.shape[0]
        for i in prange(n):
            hi = h[i]
            in_group = group[i] == hold_group if hold_by_group else True
            div = 0.0
            cx = 0.0
            cy = 0.0
            cz = 0.0
            for k in range(offsets[i], offsets[i + 1]):
                j = index[k]
                dx = periodic_delta(position[i, 0] - position[j, 0], lengths[0])
                dy = periodic_delta(position[i, 1] - position[j, 1], lengths[1])
                dz = periodic_delta(position[i, 2] - position[j, 2], lengths[2])
                r2 = dx * dx + dy * dy + dz * dz
                r = r2 ** 0.5
                inverse_r = 1.0 / r if r2 > 0.0 else 0.0  # coincident pair: no direction
                hold = in_group & (group[j] == hold_group) if hold_by_group else True
                g = pair_dwdr_held(r, hi, h[j], symmetrisation, kernel, hold) * inverse_r
                gx = g * dx
                gy = g * dy
                gz = g * dz
                vx = velocity[i, 0] - velocity[j, 0]
                vy = velocity[i, 1] - velocity[j, 1]
                vz = velocity[i, 2] - velocity[j, 2]
                div -= mass[j] * (vx * gx + vy * gy + vz * gz)
                cx += mass[j] * (vy * gz - vz * gy)
                cy += mass[j] * (vz * gx - vx * gz)
                cz += mass[j] * (vx * gy - vy * gx)
            divergence[i] = div / density[i]
            curl[i] = (cx * cx + cy * cy + cz * cz) ** 0.5 / density[i]

    return loop


def velocity_divergence_curl(position, velocity, mass, density, h, offsets, index, lengths,
                             symmetrisation, kernel, divergence, curl, group=None,
                             tc92_group=-1):
    """SPH estimates of div v and |curl v| (Monaghan 1992 eq. 4.1 form), for the Balsara switch.

    div v_i = -(1/rho_i) sum_j m_j v_ij . grad_i W_ij,
    curl v_i = (1/rho_i) sum_j m_j v_ij x grad_i W_ij,
    the gradient as in the forces (tc92_group >= 0: the TC92 hold only within that group).
    """
    by_group = tc92_group >= 0
    tags = group if by_group else np.empty(0, dtype=np.int32)
    _divergence_curl_loop(int(symmetrisation), int(kernel), by_group)(
        position, velocity, mass, density, h, offsets, index, lengths, tags, int(tc92_group),
        divergence, curl)


def hydra_update(h, n_neigh, n_sph, h_min, change_limit=np.inf):
    """Thacker et al. 2000 eqs 10-11: one relaxation step of h towards N_neigh = N_SPH; the
    factor h_new / h_old capped within [1 / (1 + change_limit), 1 + change_limit], then
    h >= h_min (a number, or one floor per particle)."""
    s = np.cbrt(n_sph / np.maximum(n_neigh, 1.0))
    a = np.where(s < 1.0, 0.2 * (1.0 + s * s), 0.2 * (1.0 + s ** -3))
    factor = 1.0 - a + a * s
    if np.isfinite(change_limit):
        factor = np.clip(factor, 1.0 / (1.0 + change_limit), 1.0 + change_limit)
    return np.maximum(h * factor, h_min)


def h_floor(h_min, h_min_groups, group):
    """The floor of h: ``h_min`` itself without ``h_min_groups``, else one per particle, the
    floor of its group where ((group tag, floor), ...) names it and h_min elsewhere."""
    if not h_min_groups:
        return h_min
    floor = np.full(len(group), float(h_min))
    for tag, value in h_min_groups:
        floor[group == tag] = float(value)
    return floor


def exact_smoothing_lengths(position, n_sph, box, h_min=0.0, queries=None):
    """h_i with exactly n_sph particles (i included) inside 2h_i, then h >= h_min; for the
    particles ``queries`` (indices) only when given, in their order."""
    n = position.shape[0]
    if n_sph >= n:
        raise ValueError(f"N_SPH = {n_sph} needs more than {n} particles")
    if box.periodic:
        tree = cKDTree(position, boxsize=box.lengths)
    else:
        tree = cKDTree(position)
    wanted = position if queries is None else position[queries]
    distance, _ = tree.query(wanted, k=[n_sph, n_sph + 1], workers=-1)
    return np.maximum(0.25 * (distance[:, 0] + distance[:, 1]), h_min)
