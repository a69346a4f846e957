"""SPH momentum and energy equations with Monaghan artificial viscosity.

Momentum (Monaghan 1992 eq. 3.3; Thacker et al. 2000):
    dv_i/dt = -sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2 + Pi_ij) grad_i W_ij
Energy (Monaghan 1992 eq. 3.7, per unit mass):
    du_i/dt = sum_j m_j (P_i/rho_i^2 + Pi_ij/2) v_ij . grad_i W_ij
Viscosity (Monaghan 1992 eq. 4.2), for v_ij . r_ij < 0:
    mu_ij = h_ij v_ij . r_ij / (r_ij^2 + eta^2 h_ij^2),
    Pi_ij = (-alpha cbar_ij mu_ij + beta mu_ij^2) / rhobar_ij,
rhobar_ij the arithmetic mean of the densities (Monaghan's; geometric or harmonic optional),
optionally times the mean Balsara (1995) factor (f_i + f_j)/2,
    f_i = |div v|_i / (|div v|_i + |curl v|_i + 1e-4 c_i/h_i).
The signal speed for the time step is v_sig_ij = c_i + c_j - 3 min(0, v_ij . r_ij / r_ij)
(Monaghan 1997).

``equations = "grad_h"`` replaces the pressure terms by each particle's own kernel with its
grad-h factor f_i = [1 + (h_i/3 rho_i) d rho_i/d h_i]^-1 (Springel & Hernquist 2002; Price 2012
eqs 103-104), the form modern codes such as SWIFT's minimal SPH solve:
    dv_i/dt = -sum_j m_j [f_i P_i/rho_i^2 grad W(h_i) + f_j P_j/rho_j^2 grad W(h_j)
                          + Pi_ij grad W_ij],
    du_i/dt = sum_j m_j [f_i P_i/rho_i^2 v_ij . grad W(h_i) + Pi_ij/2 v_ij . grad W_ij],
the viscosity keeping the run's symmetrised kernel. hydra's equations (the default) have no
grad-h terms. Pressure and viscous accelerations can be returned separately for diagnostics
(Tittley et al. 2001 figs 8-9 split a remora's force this way).
"""

import functools

import numpy as np
from numba import njit, prange

from .neighbours import periodic_delta
from .kernels import kernel_dwdr
from .symmetrisation import PAIR_LOOP_FASTMATH, pair_dwdr_held, pair_length

BALSARA_EPSILON = 1e-4  # Balsara 1995: keeps f finite where div v and curl v both vanish


VISCOSITY_DENSITIES = {"arithmetic": 0, "geometric": 1, "harmonic": 2}  # Hydro.viscosity_density
EQUATIONS = {"hydra": 0, "grad_h": 1}  # spf.physics.Hydro.equations
RHOBAR_ARITHMETIC, RHOBAR_GEOMETRIC, RHOBAR_HARMONIC = 0, 1, 2


@njit(cache=True, inline="always")
def monaghan_viscosity(vdotr, r2, h_ij, c_i, c_j, rho_i, rho_j, alpha, beta, eta2, f_i, f_j,
                       viscosity_density):
    """Pi_ij (Monaghan 1992 eq. 4.2) times the mean Balsara factor (f_i + f_j)/2; 0 unless the
    pair approaches (v_ij . r_ij < 0). cbar = (c_i + c_j)/2; rhobar the arithmetic mean
    (rho_i + rho_j)/2 (Monaghan's), the geometric sqrt(rho_i rho_j) or the harmonic
    2 rho_i rho_j / (rho_i + rho_j), by ``viscosity_density`` (RHOBAR_*).

    Computed for every pair and selected (not branched), so that the force loop vectorises;
    a receding or coincident pair's value (possibly 0/0) is discarded by the select."""
    mu = h_ij * vdotr / (r2 + eta2 * h_ij * h_ij)
    cbar = 0.5 * (c_i + c_j)
    if viscosity_density == RHOBAR_GEOMETRIC:
        rhobar = (rho_i * rho_j) ** 0.5
    elif viscosity_density == RHOBAR_HARMONIC:
        rhobar = 2.0 * rho_i * rho_j / (rho_i + rho_j)
    else:
        rhobar = 0.5 * (rho_i + rho_j)
    visc = (-alpha * cbar * mu + beta * mu * mu) / rhobar
    visc = visc * (0.5 * (f_i + f_j))
    return visc if vdotr < 0.0 else 0.0


@functools.lru_cache(maxsize=None)
def _force_loop(symmetrisation, kernel, split, balsara, viscosity_density, hold_by_group,
                grad_h=False):
    """The force loop with its switches frozen at compile time (see density._density_loop)."""

    @njit(cache=True, parallel=True, fastmath=PAIR_LOOP_FASTMATH,
          error_model="numpy")
    def loop(position, velocity, mass, h, density, pressure_term, sound_speed, balsara_factor,
             offsets, index, lengths, alpha, beta, eta2, group, hold_group, acceleration, dudt,
             signal_speed, viscous_acceleration, grad_h_factor):
        n = position.shape[0]
        for i in prange(n):
            hi = h[i]
            xi = position[i, 0]
            yi = position[i, 1]
            zi = position[i, 2]
            vxi = velocity[i, 0]
            vyi = velocity[i, 1]
            vzi = velocity[i, 2]
            ci = sound_speed[i]
            rhoi = density[i]
            fi = balsara_factor[i] if balsara else 1.0
            pi_term = pressure_term[i]
            omega_i = grad_h_factor[i] if grad_h else 1.0
            in_group = group[i] == hold_group if hold_by_group else True
            ax = 0.0
            ay = 0.0
            az = 0.0
            vax = 0.0
            vay = 0.0
            vaz = 0.0
            du = 0.0
            vsig_bits = np.float64(2.0 * ci).view(np.int64)
            for k in range(offsets[i], offsets[i + 1]):
                j = index[k]
                dx = periodic_delta(xi - position[j, 0], lengths[0])
                dy = periodic_delta(yi - position[j, 1], lengths[1])
                dz = periodic_delta(zi - position[j, 2], lengths[2])
                r2 = dx * dx + dy * dy + dz * dz
                r = r2 ** 0.5
                # coincident pair: the gradient direction is undefined, the pair is skipped
                inverse_r = 1.0 / r if r2 > 0.0 else 0.0
                hj = h[j]
                hold = in_group & (group[j] == hold_group) if hold_by_group else True
                g = pair_dwdr_held(r, hi, hj, symmetrisation, kernel, hold) * inverse_r
                vx = vxi - velocity[j, 0]
                vy = vyi - velocity[j, 1]
                vz = vzi - velocity[j, 2]
                vdotr = vx * dx + vy * dy + vz * dz
                cj = sound_speed[j]
                fj = balsara_factor[j] if balsara else 1.0
                visc = monaghan_viscosity(vdotr, r2, pair_length(hi, hj, symmetrisation), ci, cj,
                                          rhoi, density[j], alpha, beta, eta2, fi, fj,
                                          viscosity_density)
                # signal speed (Monaghan 1997) over the pairs the kernel reaches, maximised
                # on the bit patterns: for v >= 0 they order as the values (and a NaN wins),
                # and an integer maximum vectorises where a floating-point one does not
                vsig = ci + cj - (3.0 * vdotr * inverse_r if vdotr < 0.0 else 0.0)
                if grad_h:
                    gi = kernel_dwdr(r, hi, kernel) * inverse_r * omega_i
                    gj = kernel_dwdr(r, hj, kernel) * inverse_r * grad_h_factor[j]
                    reached = (g != 0.0) | (gi != 0.0) | (gj != 0.0)
                    pressure_i = pi_term * gi
                    scale = mass[j] * (pressure_i + pressure_term[j] * gj + visc * g)
                else:
                    reached = g != 0.0
                    pressure_i = 0.0
                    scale = mass[j] * (pi_term + pressure_term[j] + visc) * g
                bits = np.float64(vsig if reached else 0.0).view(np.int64)
                vsig_bits = bits if bits > vsig_bits else vsig_bits
                ax -= scale * dx
                ay -= scale * dy
                az -= scale * dz
                if split:
                    vscale = mass[j] * visc * g
                    vax -= vscale * dx
                    vay -= vscale * dy
                    vaz -= vscale * dz
                if grad_h:
                    du += mass[j] * (pressure_i + 0.5 * visc * g) * vdotr
                else:
                    du += mass[j] * (pi_term + 0.5 * visc) * g * vdotr
            acceleration[i, 0] = ax
            acceleration[i, 1] = ay
            acceleration[i, 2] = az
            if split:
                viscous_acceleration[i, 0] = vax
                viscous_acceleration[i, 1] = vay
                viscous_acceleration[i, 2] = vaz
            dudt[i] = du
            signal_speed[i] = np.int64(vsig_bits).view(np.float64)

    return loop


def hydro_forces(position, velocity, mass, h, density, pressure, sound_speed, balsara,
                 offsets, index, lengths, symmetrisation, kernel,
                 alpha, beta, eta2, acceleration, dudt, signal_speed,
                 viscous_acceleration, split, viscosity_density="arithmetic", group=None,
                 tc92_group=-1, grad_h_factor=None):
    """Fill acceleration (N,3), dudt (N,), signal_speed (N,) (max over neighbours).

    If ``split`` is True, viscous_acceleration (N,3) receives the viscous part alone.
    ``balsara`` is the per-particle Balsara factor, or None for none (f = 1).
    ``viscosity_density``: the rhobar of Pi_ij (VISCOSITY_DENSITIES). ``tc92_group`` >= 0 with
    kernel cubic_spline_tc92: the Thomas & Couchman gradient only for pairs with both
    particles in that group (``group``: the particles' tags), the plain M4 gradient elsewhere;
    -1: everywhere. ``grad_h_factor`` (N,): the f_i of the grad-h equations (module docstring;
    density.grad_h_factors), or None for hydra's equations.
    Sums are accumulated in a vectorised order: the same to round-off (~1e-15) as a serial
    sum, and each pair's force is still exactly antisymmetric.
    """
    pressure_term = pressure / (density * density)
    use_balsara = balsara is not None
    factor = balsara if use_balsara else np.empty(0)
    by_group = tc92_group >= 0
    tags = group if by_group else np.empty(0, dtype=np.int32)
    grad_h = grad_h_factor is not None
    _force_loop(int(symmetrisation), int(kernel), bool(split), use_balsara,
                VISCOSITY_DENSITIES[viscosity_density], by_group, grad_h)(
        position, velocity, mass, h, density, pressure_term, sound_speed, factor, offsets,
        index, lengths, float(alpha), float(beta), float(eta2), tags, int(tc92_group),
        acceleration, dudt, signal_speed, viscous_acceleration,
        grad_h_factor if grad_h else np.empty(0))


def balsara_factor(divergence, curl, sound_speed, h):
    """Balsara (1995) shear limiter f = |div v| / (|div v| + |curl v| + eps c/h)."""
    adiv = np.abs(divergence)
    return adiv / (adiv + curl + BALSARA_EPSILON * sound_speed / h)
