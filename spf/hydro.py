"""SPH momentum and energy equations with Monaghan artificial viscosity.

Momentum (Monaghan 1992 eq. 3.3; Thacker et al. 2000):
    dv_i/dt = -sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2 + Pi_ij) grad_i W_ij
Energy (Monaghan 1992 eq. 3.7, per unit mass):
    du_i/dt = sum_j m_j (P_i/rho_i^2 + Pi_ij/2) v_ij . grad_i W_ij
Viscosity (Monaghan 1992 eq. 4.2), for v_ij . r_ij < 0:
    mu_ij = h_ij v_ij . r_ij / (r_ij^2 + eta^2 h_ij^2),
    Pi_ij = (-alpha cbar_ij mu_ij + beta mu_ij^2) / rhobar_ij,
optionally times the mean Balsara (1995) factor (f_i + f_j)/2,
    f_i = |div v|_i / (|div v|_i + |curl v|_i + 1e-4 c_i/h_i).
The signal speed for the time step is v_sig_ij = c_i + c_j - 3 min(0, v_ij . r_ij / r_ij)
(Monaghan 1997). Pressure and viscous accelerations can be returned separately for diagnostics
(Tittley et al. 2001 figs 8-9 split a remora's force this way).
"""

import numpy as np
from numba import njit, prange

from .neighbours import periodic_delta
from .symmetrisation import pair_dwdr, pair_length

BALSARA_EPSILON = 1e-4  # Balsara 1995: keeps f finite where div v and curl v both vanish


@njit(cache=True, inline="always")
def monaghan_viscosity(vdotr, r2, h_ij, c_i, c_j, rho_i, rho_j, alpha, beta, eta2, f_i, f_j):
    """Pi_ij (Monaghan 1992 eq. 4.2) times the mean Balsara factor (f_i + f_j)/2; 0 unless the
    pair approaches (v_ij . r_ij < 0). rhobar = (rho_i + rho_j)/2, cbar = (c_i + c_j)/2."""
    if not vdotr < 0.0:
        return 0.0
    mu = h_ij * vdotr / (r2 + eta2 * h_ij * h_ij)
    cbar = 0.5 * (c_i + c_j)
    rhobar = 0.5 * (rho_i + rho_j)
    visc = (-alpha * cbar * mu + beta * mu * mu) / rhobar
    return visc * (0.5 * (f_i + f_j))


@njit(cache=True, parallel=True)
def hydro_forces(position, velocity, mass, h, density, pressure, sound_speed, balsara,
                 offsets, index, lengths, symmetrisation, kernel,
                 alpha, beta, eta2, acceleration, dudt, signal_speed,
                 viscous_acceleration, split):
    """Fill acceleration (N,3), dudt (N,), signal_speed (N,) (max over neighbours).

    If ``split`` is True, viscous_acceleration (N,3) receives the viscous part alone.
    """
    n = position.shape[0]
    for i in prange(n):
        hi = h[i]
        pi_term = pressure[i] / (density[i] * density[i])
        ax = 0.0
        ay = 0.0
        az = 0.0
        vax = 0.0
        vay = 0.0
        vaz = 0.0
        du = 0.0
        vsig_max = 2.0 * sound_speed[i]
        for k in range(offsets[i], offsets[i + 1]):
            j = index[k]
            dx = periodic_delta(position[i, 0] - position[j, 0], lengths[0])
            dy = periodic_delta(position[i, 1] - position[j, 1], lengths[1])
            dz = periodic_delta(position[i, 2] - position[j, 2], lengths[2])
            r2 = dx * dx + dy * dy + dz * dz
            if r2 == 0.0:
                continue  # coincident pair: the gradient direction is undefined
            r = r2 ** 0.5
            dwdr = pair_dwdr(r, hi, h[j], symmetrisation, kernel)
            if dwdr == 0.0:
                continue
            g = dwdr / r
            vx = velocity[i, 0] - velocity[j, 0]
            vy = velocity[i, 1] - velocity[j, 1]
            vz = velocity[i, 2] - velocity[j, 2]
            vdotr = vx * dx + vy * dy + vz * dz
            visc = 0.0
            vsig = sound_speed[i] + sound_speed[j]
            if vdotr < 0.0:
                visc = monaghan_viscosity(vdotr, r2, pair_length(hi, h[j], symmetrisation),
                                          sound_speed[i], sound_speed[j], density[i],
                                          density[j], alpha, beta, eta2, balsara[i], balsara[j])
                vsig -= 3.0 * vdotr / r
            if vsig > vsig_max:
                vsig_max = vsig
            pj_term = pressure[j] / (density[j] * density[j])
            scale = mass[j] * (pi_term + pj_term + visc) * g
            ax -= scale * dx
            ay -= scale * dy
            az -= scale * dz
            if split:
                vscale = mass[j] * visc * g
                vax -= vscale * dx
                vay -= vscale * dy
                vaz -= vscale * dz
            du += mass[j] * (pi_term + 0.5 * visc) * g * vdotr
        acceleration[i, 0] = ax
        acceleration[i, 1] = ay
        acceleration[i, 2] = az
        if split:
            viscous_acceleration[i, 0] = vax
            viscous_acceleration[i, 1] = vay
            viscous_acceleration[i, 2] = vaz
        dudt[i] = du
        signal_speed[i] = vsig_max


def balsara_factor(divergence, curl, sound_speed, h):
    """Balsara (1995) shear limiter f = |div v| / (|div v| + |curl v| + eps c/h)."""
    adiv = np.abs(divergence)
    return adiv / (adiv + curl + BALSARA_EPSILON * sound_speed / h)
