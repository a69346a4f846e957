"""The Hernquist (1990, ApJ 356, 359) sphere: density, mass, potential, isotropic velocity
dispersion, distribution function, and samples of its positions and velocities.

    rho(r)   = M a / (2 pi r (r + a)^3)                                   eq. 2
    M(<r)    = M r^2 / (r + a)^2                                          eq. 3
    Phi(r)   = -G M / (r + a)                                             eq. 5
    sigma_r^2(r) = G M / (12 a) { 12 r (r + a)^3 / a^4 ln((r + a)/r)
                   - r/(r + a) [25 + 52 r/a + 42 (r/a)^2 + 12 (r/a)^3] }   eq. 10 (isotropic)
    f(E)     = M / (8 sqrt(2) pi^3 a^3 v_g^3) (1 - q^2)^(-5/2)
               [3 asin q + q (1 - q^2)^(1/2) (1 - 2 q^2) (8 q^4 - 8 q^2 - 3)]   eq. 17
               with q = sqrt(-E a / (G M)), v_g = sqrt(G M / a), E = Phi + v^2/2 < 0.

A component whose density is a fixed fraction of the total (gas and dark matter tracing one
profile) has the same dispersion, and its distribution function is that fraction of f(E). Gas
in hydrostatic equilibrium in the sphere's potential with rho_gas proportional to rho obeys the
isotropic Jeans equation, d(rho sigma^2)/dr = -rho dPhi/dr, so P_gas / rho_gas = sigma_r^2(r).

Any consistent units; G is an argument. Imports nothing from spf.
"""

import numpy as np

# Rejection sampling of speeds: the envelope is the largest v^2 f(Phi + v^2/2) on a grid of this
# many speeds per particle, raised by ENVELOPE_MARGIN (the density v^2 f is smooth and
# single-peaked below the escape speed, so a 256-point grid finds its peak within far less).
SPEED_GRID = 256
ENVELOPE_MARGIN = 1.05


def density(r, mass, a):
    """Hernquist 1990 eq. 2."""
    r = np.asarray(r, dtype=float)
    return mass * a / (2.0 * np.pi * r * (r + a) ** 3)


def enclosed_mass(r, mass, a):
    """Hernquist 1990 eq. 3."""
    r = np.asarray(r, dtype=float)
    return mass * r * r / (r + a) ** 2


def potential(r, mass, a, G):
    """Hernquist 1990 eq. 5."""
    return -G * mass / (np.asarray(r, dtype=float) + a)


SERIES_FROM = 10.0  # r/a beyond which eq. 10's terms cancel (to ~1e-11 at 10 a) and its series is used
SERIES_TERMS = 16  # the first term left out, x^17 / 4, is 1e-16 of x / 5 at x = a/r = 1/10


def _dispersion_series(x):
    """sigma^2 a / (G M) for x = a/r small: eq. 10's bracket expanded in x,
    sum_m e_m x^m with e_m = (-1)^(m+1) [1/4 - 6 / ((m+1)(m+2)(m+3)(m+4))] (e_1 = 1/5: the
    r^-4 tail's sigma^2 = G M / (5 r))."""
    total = np.zeros_like(x)
    for m in range(SERIES_TERMS, 0, -1):
        e = (-1) ** (m + 1) * (0.25 - 6.0 / ((m + 1) * (m + 2) * (m + 3) * (m + 4)))
        total = x * (e + total)
    return total


def radial_dispersion_squared(r, mass, a, G):
    """Hernquist 1990 eq. 10: the isotropic one-dimensional velocity dispersion squared.

    Beyond r = SERIES_FROM a the closed form's leading terms (~ (r/a)^3) cancel to leave
    ~ a/(5 r), so there its series in a/r is summed instead (_dispersion_series)."""
    r = np.asarray(r, dtype=float)
    s = np.atleast_1d(r / a)
    out = np.empty_like(s)
    near = s < SERIES_FROM
    sn = s[near]
    out[near] = (12.0 * sn * (1.0 + sn) ** 3 * np.log1p(1.0 / sn)
                 - sn / (1.0 + sn) * (25.0 + 52.0 * sn + 42.0 * sn ** 2 + 12.0 * sn ** 3)) / 12.0
    out[~near] = _dispersion_series(1.0 / s[~near])
    return (G * mass / a * out).reshape(np.shape(r))


def distribution_function(energy, mass, a, G):
    """Hernquist 1990 eq. 17, f(E) for binding energies -G M / a < E < 0 (zero for E >= 0)."""
    energy = np.asarray(energy, dtype=float)
    q2 = np.clip(-energy * a / (G * mass), 0.0, 1.0 - 1e-15)
    q = np.sqrt(q2)
    v_g = np.sqrt(G * mass / a)
    bracket = (3.0 * np.arcsin(q)
               + q * np.sqrt(1.0 - q2) * (1.0 - 2.0 * q2) * (8.0 * q2 * q2 - 8.0 * q2 - 3.0))
    f = mass / (8.0 * np.sqrt(2.0) * np.pi ** 3 * a ** 3 * v_g ** 3) * bracket \
        / (1.0 - q2) ** 2.5
    return np.where(energy < 0.0, f, 0.0)


def sample_radii(n, a, r_max, rng):
    """n radii drawn from the sphere truncated at r_max, by inverting eq. 3:
    r = a sqrt(m) / (1 - sqrt(m)) for m uniform in [0, M(<r_max)/M)."""
    m = rng.random(n) * (r_max / (r_max + a)) ** 2
    root = np.sqrt(m)
    return a * root / (1.0 - root)


def isotropic_directions(n, rng):
    v = rng.standard_normal((n, 3))
    return v / np.linalg.norm(v, axis=1)[:, None]


def sample_speeds(r, mass, a, G, rng):
    """Speeds at radii r drawn from the isotropic distribution function: density in v
    proportional to v^2 f(Phi(r) + v^2/2) on 0 <= v < v_esc = sqrt(-2 Phi(r)), by rejection
    under a per-particle flat envelope (the largest value on a grid, ENVELOPE_MARGIN above)."""
    r = np.asarray(r, dtype=float)
    phi = potential(r, mass, a, G)
    v_escape = np.sqrt(-2.0 * phi)
    grid = np.linspace(0.0, 1.0, SPEED_GRID + 1)[1:-1]
    v_grid = grid[None, :] * v_escape[:, None]
    values = v_grid ** 2 * distribution_function(phi[:, None] + 0.5 * v_grid ** 2, mass, a, G)
    envelope = ENVELOPE_MARGIN * values.max(axis=1)
    speed = np.empty_like(r)
    pending = np.arange(len(r))
    while pending.size:
        v = rng.random(pending.size) * v_escape[pending]
        value = v ** 2 * distribution_function(phi[pending] + 0.5 * v ** 2, mass, a, G)
        accept = rng.random(pending.size) * envelope[pending] < value
        speed[pending[accept]] = v[accept]
        pending = pending[~accept]
    return speed
