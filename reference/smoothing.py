"""Exact solutions smoothed by the SPH kernel: what an SPH code at smoothing length h can reach.

An SPH density is a kernel sum, rho_i = sum_j m_j W(r_ij, h): for particles that sample a mass
distribution rho(r) faithfully it is rho convolved with W (Monaghan 1992 sec. 2; Price 2012
sec. 2.1). The exact solution convolved with the same kernel at the run's h is therefore the
floor a correct SPH code approaches at that h: the part of the error that only more resolution
(smaller h) removes. Two geometries:

- a slab (a profile rho(x), the Sod tube): rho_s(x) = int rho(x') W_x(x - x', h) dx', with the
  kernel projected onto one axis, W_x(x, h) = 2 pi int_|x|^2h W(r, h) r dr;
- a sphere (rho(r), the Sedov blast): rho_s(r) = (2 pi / r) int rho(r') r' [K(r + r') -
  K(|r - r'|)] dr', K(a) = int_0^a W(s, h) s ds, the shell theorem for a radial kernel.

The kernel is the M4 cubic spline with support 2h, W = f(q)/(pi h^3) (Monaghan & Lattanzio 1985),
written here again: a reference must not share code with the engine it judges.
"""

import math

import numpy as np

# Quadrature points per kernel support (2h) of the convolutions (trapezoid): a smooth profile is
# integrated to ~(1/2000)^2 of its scale; a discontinuity of the profile (Sod's contact and
# shock) costs at most half a panel, 2h/4000 x W_x(0) = 3.5e-4 of the jump: far below the
# percent-level SPH errors the smoothed solution is compared with (tested against closed forms).
POINTS_PER_SUPPORT = 2000


def m4(q):
    """f(q) of the M4 cubic spline, W = f(q)/(pi h^3): 1 - 3/2 q^2 + 3/4 q^3 (q < 1),
    (2 - q)^3/4 (1 <= q < 2), 0 beyond."""
    q = np.abs(np.asarray(q, dtype=float))
    return np.where(q < 1.0, 1.0 - 1.5 * q ** 2 + 0.75 * q ** 3,
                    np.where(q < 2.0, 0.25 * (2.0 - q) ** 3, 0.0))


def _m4_q_integral(q):
    """int_0^q f(s) s ds in closed form (the antiderivative of each piece)."""
    q = np.clip(np.asarray(q, dtype=float), 0.0, 2.0)
    inner = np.minimum(q, 1.0)
    first = inner ** 2 / 2.0 - 0.375 * inner ** 4 + 0.15 * inner ** 5
    outer = np.maximum(q, 1.0)

    def second(s):  # int 0.25 (2 - s)^3 s ds
        return 0.25 * (4.0 * s ** 2 - 4.0 * s ** 3 + 1.5 * s ** 4 - 0.2 * s ** 5)

    return first + np.where(q > 1.0, second(outer) - second(1.0), 0.0)


def projected_kernel(x, h):
    """W_x(x, h) = 2 pi int_|x|^2h W(r, h) r dr = (2/h) int_|x|/h^2 f(q) q dq (per unit length);
    it integrates to 1 over x."""
    q = np.abs(np.asarray(x, dtype=float)) / h
    return 2.0 / h * (_m4_q_integral(2.0) - _m4_q_integral(q))


def smoothed_slab(profile, x, h):
    """rho_s(x) = int rho(x') W_x(x - x', h) dx' of a profile ``profile(x') -> values`` at the
    points x, for one h: the profile sampled once on a uniform grid of POINTS_PER_SUPPORT points
    per 2h, convolved with the kernel's trapezoid weights, and read at x by linear interpolation
    (an error ~(1/2000)^2 of the profile's scale between grid points)."""
    x = np.atleast_1d(np.asarray(x, dtype=float))
    step = 2.0 * h / POINTS_PER_SUPPORT
    offsets = step * np.arange(-POINTS_PER_SUPPORT, POINTS_PER_SUPPORT + 1)
    weight = projected_kernel(offsets, h) * step
    weight[[0, -1]] *= 0.5  # trapezoid ends (where the kernel vanishes anyway)
    count = int(np.ceil((x.max() - x.min()) / step)) + 1
    grid = x.min() + step * np.arange(count)
    padded = x.min() + step * np.arange(-POINTS_PER_SUPPORT, count + POINTS_PER_SUPPORT)
    smoothed = np.convolve(profile(padded), weight[::-1], mode="valid")
    return np.interp(x, grid, smoothed)


def smoothed_sphere(profile, r, h):
    """rho_s(r) of a radial profile ``profile(r') -> values`` (r' >= 0) smoothed by the 3-D
    kernel at h (a scalar or one per point): (2 pi / r) int rho(r') r' [K(r + r') - K(|r - r'|)]
    dr' over |r - r'| < 2h, K(a) = h^2 int_0^(a/h) f(q) q dq / (pi h^3); at r = 0 the kernel-
    weighted volume mean."""
    r = np.atleast_1d(np.asarray(r, dtype=float))
    h = np.broadcast_to(np.asarray(h, dtype=float), r.shape)
    offsets = np.linspace(-1.0, 1.0, 2 * POINTS_PER_SUPPORT + 1)
    out = np.empty_like(r)
    for k in range(len(r)):
        hk, rk = h[k], r[k]
        if rk < 1e-9 * hk:
            s = np.linspace(0.0, 2.0 * hk, 2 * POINTS_PER_SUPPORT + 1)
            weight = 4.0 * math.pi * s ** 2 * m4(s / hk) / (math.pi * hk ** 3)
            out[k] = np.trapezoid(weight * profile(s), s)
            continue
        rp = rk + 2.0 * hk * offsets
        rp = rp[rp >= 0.0]
        big = _m4_q_integral((rk + rp) / hk)
        small = _m4_q_integral(np.abs(rk - rp) / hk)
        weight = 2.0 * math.pi / rk * rp * (big - small) / (math.pi * hk)
        out[k] = np.trapezoid(weight * profile(rp), rp)
    return out
