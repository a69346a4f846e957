"""SPH smoothing kernels with support 2h, as free numba functions.

Every kernel is written as W(r, h) = f(q) / (pi h^3) with q = r/h and support q < 2, so that
dW/dr = f'(q) / (pi h^4). A kernel is selected by an integer id, resolved from its name through
``KERNELS``; the numba loops branch on the id (numba does not like function objects in hot loops).

- ``cubic_spline``: the M4 B-spline (Monaghan & Lattanzio 1985), as in hydra:
  f = 1 - 1.5 q^2 + 0.75 q^3 (q < 1), 0.25 (2 - q)^3 (1 <= q < 2), f = 0 beyond.
- ``cubic_spline_tc92``: the same W, with the gradient held at its value at q = 2/3 for
  q < 2/3 (Thomas & Couchman 1992, MNRAS 257, 11), which removes the pairing instability
  by keeping close pairs repelling.
- ``wendland_c2``: Wendland C2 in 3-D with support H = 2h (Dehnen & Aly 2012 table 1):
  W = 21/(2 pi H^3) (1 - r/H)^4 (1 + 4 r/H), i.e. f = (21/16)(1 - q/2)^4 (1 + 2q).
"""

import numpy as np
from numba import njit

KERNEL_CUBIC_SPLINE = 0
KERNEL_CUBIC_SPLINE_TC92 = 1
KERNEL_WENDLAND_C2 = 2

KERNELS = {
    "cubic_spline": KERNEL_CUBIC_SPLINE,
    "cubic_spline_tc92": KERNEL_CUBIC_SPLINE_TC92,
    "wendland_c2": KERNEL_WENDLAND_C2,
}

SUPPORT = 2.0  # every kernel here vanishes for r >= 2h


def kernel_id(name):
    """Return the integer id of a kernel name; an unknown name lists the valid ones."""
    try:
        return KERNELS[name]
    except KeyError:
        raise ValueError(
            f"unknown kernel {name!r}; valid kernels: {', '.join(sorted(KERNELS))}"
        ) from None


@njit(cache=True, inline="always")
def kernel_f(q, kernel):
    """Dimensionless kernel f(q); W = f(q)/(pi h^3).

    Written with selects rather than early returns, so that the pair loops compile branch-free
    and vectorise (a data-dependent branch on q < 1 measured ~30 % of the density loop);
    each branch's value is the same expression as before, bit for bit.
    """
    if kernel == KERNEL_WENDLAND_C2:
        t = 1.0 - 0.5 * q
        f = 1.3125 * t * t * t * t * (1.0 + 2.0 * q)
    else:
        t = 2.0 - q
        outer = 0.25 * t * t * t
        inner = 1.0 - 1.5 * q * q + 0.75 * q * q * q
        f = inner if q < 1.0 else outer
    return f if q < 2.0 else 0.0


@njit(cache=True, inline="always")
def kernel_df_held(q, kernel, hold):
    """Derivative f'(q); dW/dr = f'(q)/(pi h^4) (selects, as kernel_f). ``hold`` switches the
    Thomas & Couchman hold of cubic_spline_tc92 on (True) or off (False, the plain M4
    gradient), pair by pair (spf.physics.Hydro.tc92_group); other kernels ignore it."""
    if kernel == KERNEL_WENDLAND_C2:
        t = 1.0 - 0.5 * q
        df = -6.5625 * q * t * t * t
    else:
        t = 2.0 - q
        outer = -0.75 * t * t
        inner = -3.0 * q + 2.25 * q * q
        df = inner if q < 1.0 else outer
        if kernel == KERNEL_CUBIC_SPLINE_TC92:
            # f'(2/3) = -3(2/3) + 2.25(2/3)^2 = -1
            df = -1.0 if (q < 2.0 / 3.0) & hold else df
    return df if q < 2.0 else 0.0


@njit(cache=True, inline="always")
def kernel_df(q, kernel):
    """Derivative f'(q); dW/dr = f'(q)/(pi h^4) (selects, as kernel_f)."""
    return kernel_df_held(q, kernel, True)


@njit(cache=True, inline="always")
def kernel_w(r, h, kernel):
    """W(r, h) = f(r/h) / (pi h^3)."""
    return kernel_f(r / h, kernel) / (np.pi * h * h * h)


@njit(cache=True, inline="always")
def kernel_dwdr(r, h, kernel):
    """dW/dr (r, h) = f'(r/h) / (pi h^4)."""
    return kernel_df(r / h, kernel) / (np.pi * h * h * h * h)


@njit(cache=True, inline="always")
def kernel_dwdr_held(r, h, kernel, hold):
    """dW/dr with the TC92 hold switched by ``hold`` (see kernel_df_held)."""
    return kernel_df_held(r / h, kernel, hold) / (np.pi * h * h * h * h)


@njit(cache=True)
def kernel_w_array(r, h, kernel):
    """Vectorised W for tests and plotting (not for hot loops)."""
    out = np.empty(r.shape[0])
    for i in range(r.shape[0]):
        out[i] = kernel_w(r[i], h, kernel)
    return out


@njit(cache=True)
def kernel_dwdr_array(r, h, kernel):
    """Vectorised dW/dr for tests and plotting (not for hot loops)."""
    out = np.empty(r.shape[0])
    for i in range(r.shape[0]):
        out[i] = kernel_dwdr(r[i], h, kernel)
    return out
