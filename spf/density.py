"""SPH density and smoothing lengths.

Density (Tittley et al. 2001 eq. 2 with the run's symmetrisation, the self term included):
    rho_i = sum_j m_j W_ij,     W_ii = W(0, h_i) for every symmetrisation.

Smoothing lengths, two modes:
- ``hydra``: once per step, from the neighbour count of the previous step (Thacker et al. 2000
  eqs 10-11): s = (N_SPH / N_neigh)^(1/3), a = 0.2 (1 + s^2) if s < 1 else 0.2 (1 + s^-3),
  h_new = h_old (1 - a + a s); then h >= h_min.
- ``exact``: per particle, 2h_i placed midway between the distances of the N_SPH-th and the
  (N_SPH+1)-th nearest particle (counting i itself), so exactly N_SPH lie inside 2h_i.
N_neigh counts the particles within 2h_i *including i itself* (so N_neigh = N_SPH for the
N_SPH-1 nearest others); the paper does not say, and the choice shifts h by ~0.6 %.
"""

import functools

import numpy as np
from numba import njit, prange
from scipy.spatial import cKDTree

from .kernels import kernel_w
from .neighbours import periodic_delta
from .symmetrisation import PAIR_LOOP_FASTMATH, pair_dwdr, pair_w

SMOOTHING_MODES = ("hydra", "exact")


@functools.lru_cache(maxsize=None)
def _density_loop(symmetrisation, kernel):
    """The density loop with symmetrisation and kernel frozen at compile time (as integers
    they cost ~70 % more per pair in the innermost loop, measured)."""

    @njit(cache=True, parallel=True, fastmath=PAIR_LOOP_FASTMATH,
          error_model="numpy")
    def loop(position, mass, h, offsets, index, lengths, density, neighbour_count):
        n = position.shape[0]
        for i in prange(n):
            hi = h[i]
            reach2 = 4.0 * hi * hi
            xi = position[i, 0]
            yi = position[i, 1]
            zi = position[i, 2]
            rho = mass[i] * kernel_w(0.0, hi, kernel)
            count = 1
            for k in range(offsets[i], offsets[i + 1]):
                j = index[k]
                dx = periodic_delta(xi - position[j, 0], lengths[0])
                dy = periodic_delta(yi - position[j, 1], lengths[1])
                dz = periodic_delta(zi - position[j, 2], lengths[2])
                r2 = dx * dx + dy * dy + dz * dz
                count += 1 if r2 < reach2 else 0
                # no test of the pair's reach: the kernel is 0 beyond it, and a branch here
                # would stop the loop vectorising
                rho += mass[j] * pair_w(r2 ** 0.5, hi, h[j], symmetrisation, kernel)
            density[i] = rho
            neighbour_count[i] = count

    return loop


def density_sum(position, mass, h, offsets, index, lengths, symmetrisation, kernel,
                density, neighbour_count):
    """rho_i = m_i W(0, h_i) + sum_{j in L(i)} m_j W_ij (symmetrised); neighbour_count[i] is
    the number of particles within 2 h_i, i included (N_neigh of the hydra update).

    The pair list may hold pairs beyond the kernels' reach (a Verlet skin): they add nothing.
    lengths: periodic box edges, or inf for open boundaries (see neighbours.kernel_lengths).
    Sums are accumulated in a vectorised order: the same to round-off (~1e-15) as a serial sum.
    """
    _density_loop(int(symmetrisation), int(kernel))(position, mass, h, offsets, index, lengths,
                                                   density, neighbour_count)


@functools.lru_cache(maxsize=None)
def _divergence_curl_loop(symmetrisation, kernel):
    @njit(cache=True, parallel=True, fastmath=PAIR_LOOP_FASTMATH,
          error_model="numpy")
    def loop(position, velocity, mass, density, h, offsets, index, lengths, divergence, curl):
        n = position.shape[0]
        for i in prange(n):
            hi = h[i]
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
                g = pair_dwdr(r, hi, h[j], symmetrisation, kernel) * inverse_r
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
                             symmetrisation, kernel, divergence, curl):
    """SPH estimates of div v and |curl v| (Monaghan 1992 eq. 4.1 form), for the Balsara switch.

    div v_i = -(1/rho_i) sum_j m_j v_ij . grad_i W_ij,
    curl v_i = (1/rho_i) sum_j m_j v_ij x grad_i W_ij.
    """
    _divergence_curl_loop(int(symmetrisation), int(kernel))(
        position, velocity, mass, density, h, offsets, index, lengths, divergence, curl)


def hydra_update(h, n_neigh, n_sph, h_min):
    """Thacker et al. 2000 eqs 10-11: one relaxation step of h towards N_neigh = N_SPH."""
    s = np.cbrt(n_sph / np.maximum(n_neigh, 1.0))
    a = np.where(s < 1.0, 0.2 * (1.0 + s * s), 0.2 * (1.0 + s ** -3))
    return np.maximum(h * (1.0 - a + a * s), h_min)


def exact_smoothing_lengths(position, n_sph, box, h_min=0.0):
    """h_i with exactly n_sph particles (i included) inside 2h_i, then h >= h_min."""
    n = position.shape[0]
    if n_sph >= n:
        raise ValueError(f"N_SPH = {n_sph} needs more than {n} particles")
    if box.periodic:
        tree = cKDTree(position, boxsize=box.lengths)
    else:
        tree = cKDTree(position)
    distance, _ = tree.query(position, k=[n_sph, n_sph + 1], workers=-1)
    return np.maximum(0.25 * (distance[:, 0] + distance[:, 1]), h_min)
