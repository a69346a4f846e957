"""A slow, obviously correct O(N^2) NumPy SPH backend: the reference the numba loops are tested
against (STYLE.md: a reference backend beside the fast one).

Written from the formulas in docs/design.md, sharing no code with spf's kernels or loops, so that
an error in spf's formulas cannot cancel here. Every pair (i, j), i != j, is evaluated from the
full N x N separation matrix (minimum image in a periodic box); nothing is cut by a pair list.

- Kernel: M4 cubic spline W = f(q)/(pi h^3), q = r/h, f = 1 - 1.5 q^2 + 0.75 q^3 (q < 1),
  0.25 (2 - q)^3 (1 <= q < 2); the Thomas & Couchman (1992) variant holds f' at f'(2/3) = -1 for
  q < 2/3; Wendland C2 f = (21/16)(1 - q/2)^4 (1 + 2q) (Dehnen & Aly 2012).
- Symmetrisation (Tittley et al. 2001 sec. 2): kernel W_ij = [W(r, h_i) + W(r, h_j)]/2;
  arithmetic, harmonic, geometric: W(r, h_ij) with h_ij the named mean of h_i and h_j.
- Density rho_i = sum_j m_j W_ij + m_i W(0, h_i); N_neigh,i = #{j : r_ij < 2 h_i}, i included.
- Forces (Monaghan 1992 eqs 3.3, 3.7, 4.2): see hydro_reference.
"""

import numpy as np

SUPPORT = 2.0


def f_m4(q):
    q = np.asarray(q, dtype=float)
    inner = 1.0 - 1.5 * q ** 2 + 0.75 * q ** 3
    outer = 0.25 * (2.0 - q) ** 3
    return np.where(q < 1.0, inner, np.where(q < 2.0, outer, 0.0))


def df_m4(q):
    q = np.asarray(q, dtype=float)
    inner = -3.0 * q + 2.25 * q ** 2
    outer = -0.75 * (2.0 - q) ** 2
    return np.where(q < 1.0, inner, np.where(q < 2.0, outer, 0.0))


def df_tc92(q):
    q = np.asarray(q, dtype=float)
    return np.where(q < 2.0 / 3.0, -1.0, df_m4(q))


def f_wendland(q):
    q = np.asarray(q, dtype=float)
    return np.where(q < 2.0, (21.0 / 16.0) * (1.0 - 0.5 * q) ** 4 * (1.0 + 2.0 * q), 0.0)


def df_wendland(q):
    # d/dq of (21/16)(1 - q/2)^4 (1 + 2q) = (21/16)(1 - q/2)^3 [-2(1 + 2q) + 2(1 - q/2)]
    q = np.asarray(q, dtype=float)
    t = 1.0 - 0.5 * q
    return np.where(q < 2.0, (21.0 / 16.0) * t ** 3 * (-5.0 * q), 0.0)


KERNEL_SHAPES = {
    "cubic_spline": (f_m4, df_m4),
    "cubic_spline_tc92": (f_m4, df_tc92),
    "wendland_c2": (f_wendland, df_wendland),
}


def w(r, h, kernel="cubic_spline"):
    f, _ = KERNEL_SHAPES[kernel]
    return f(r / h) / (np.pi * h ** 3)


def dwdr(r, h, kernel="cubic_spline"):
    _, df = KERNEL_SHAPES[kernel]
    return df(r / h) / (np.pi * h ** 4)


def mean_length(h_i, h_j, symmetrisation):
    """h_ij; kernel averaging uses the arithmetic mean wherever one pair length is needed."""
    if symmetrisation == "harmonic":
        return 2.0 * h_i * h_j / (h_i + h_j)
    if symmetrisation == "geometric":
        return np.sqrt(h_i * h_j)
    return 0.5 * (h_i + h_j)


def pair_w(r, h_i, h_j, symmetrisation, kernel="cubic_spline"):
    if symmetrisation == "kernel":
        return 0.5 * (w(r, h_i, kernel) + w(r, h_j, kernel))
    return w(r, mean_length(h_i, h_j, symmetrisation), kernel)


def pair_dwdr(r, h_i, h_j, symmetrisation, kernel="cubic_spline", tc92_pairs=None):
    """dW_ij/dr; with kernel cubic_spline_tc92 and a boolean ``tc92_pairs``, the pairs outside
    it take the plain M4 gradient (spf.physics.Hydro.tc92_group)."""
    if symmetrisation == "kernel":
        value = 0.5 * (dwdr(r, h_i, kernel) + dwdr(r, h_j, kernel))
    else:
        value = dwdr(r, mean_length(h_i, h_j, symmetrisation), kernel)
    if tc92_pairs is None or kernel != "cubic_spline_tc92":
        return value
    return np.where(tc92_pairs, value, pair_dwdr(r, h_i, h_j, symmetrisation, "cubic_spline"))


def separations(position, lengths=None):
    """d[i, j] = x_i - x_j (minimum image if ``lengths`` is given) and r[i, j]."""
    d = position[:, None, :] - position[None, :, :]
    if lengths is not None:
        d = d - lengths * np.round(d / lengths)
    return d, np.sqrt(np.einsum("ijk,ijk->ij", d, d))


def density_reference(position, mass, h, symmetrisation, kernel="cubic_spline", lengths=None,
                      counting="support", estimate="symmetrised"):
    """(rho, N_neigh) by direct summation over all pairs.

    estimate: ``symmetrised`` rho_i = sum_j m_j W_ij + m_i W(0, h_i); ``gather`` with
    W(r_ij, h_i). counting, i itself included: ``support`` the j with r_ij < 2 h_i;
    ``interacting`` the j with W_ij > 0 (symmetrised W_ij, whatever the estimate).
    """
    _, r = separations(position, lengths)
    wij = pair_w(r, h[:, None], h[None, :], symmetrisation, kernel)
    if estimate == "gather":
        weights = w(r, h[:, None] * np.ones_like(r), kernel)
    else:
        weights = wij.copy()
    np.fill_diagonal(weights, 0.0)
    rho = weights @ mass + mass * w(0.0, h, kernel)
    if counting == "interacting":
        n_neigh = np.sum(wij > 0.0, axis=1)  # the diagonal W_ii > 0 counts i itself
    else:
        n_neigh = np.sum(r < SUPPORT * h[:, None], axis=1)  # the diagonal r = 0 counts i
    return rho, n_neigh


def monaghan_pi(vdotr, r2, h_ij, c_i, c_j, rho_i, rho_j, alpha, beta, eta2,
                f_i=1.0, f_j=1.0, viscosity_density="arithmetic"):
    """Pi_ij of Monaghan 1992 eq. 4.2 (zero for receding pairs), times (f_i + f_j)/2."""
    mu = h_ij * vdotr / (r2 + eta2 * h_ij ** 2)
    if viscosity_density == "geometric":
        rhobar = np.sqrt(rho_i * rho_j)
    elif viscosity_density == "harmonic":
        rhobar = 2.0 * rho_i * rho_j / (rho_i + rho_j)
    else:
        rhobar = 0.5 * (rho_i + rho_j)
    pi = (-alpha * 0.5 * (c_i + c_j) * mu + beta * mu ** 2) / rhobar
    return np.where(vdotr < 0.0, pi * 0.5 * (f_i + f_j), 0.0)


def hydro_reference(position, velocity, mass, h, density, pressure, sound_speed,
                    symmetrisation, kernel="cubic_spline", alpha=1.0, beta=2.0, eta2=0.01,
                    balsara=None, lengths=None, viscosity_density="arithmetic",
                    tc92_pairs=None):
    """(acceleration, du/dt, signal speed, scale) by direct summation over all pairs i != j:

    dv_i/dt = -sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2 + Pi_ij) dW_ij/dr (x_i - x_j)/r_ij
    du_i/dt =  sum_j m_j (P_i/rho_i^2 + Pi_ij/2) dW_ij/dr (v_ij . x_ij)/r_ij
    v_sig,i = max(2 c_i, max over pairs inside the kernel's support of
                  c_i + c_j - 3 min(0, v_ij . x_ij / r_ij))   (Monaghan 1997)
    scale = (sum_j |acceleration term|, sum_j |du/dt term|) per particle: the size of the
    round-off of sums whose terms cancel. rhobar_ij in Pi_ij by ``viscosity_density``;
    ``tc92_pairs`` (boolean N x N) as in pair_dwdr.
    """
    n = len(mass)
    d, r = separations(position, lengths)
    v = velocity[:, None, :] - velocity[None, :, :]
    vdotr = np.einsum("ijk,ijk->ij", v, d)
    hi, hj = h[:, None], h[None, :]
    h_ij = mean_length(hi, hj, symmetrisation)
    grad = pair_dwdr(r, hi, hj, symmetrisation, kernel, tc92_pairs)
    off_diagonal = ~np.eye(n, dtype=bool)
    safe_r = np.where(off_diagonal, r, 1.0)
    f = np.ones(n) if balsara is None else balsara
    pi = monaghan_pi(vdotr, r * r, h_ij, sound_speed[:, None], sound_speed[None, :],
                     density[:, None], density[None, :], alpha, beta, eta2,
                     f[:, None], f[None, :], viscosity_density)
    p_over_rho2 = pressure / density ** 2
    g = np.where(off_diagonal, mass[None, :] * grad / safe_r, 0.0)
    pair_a = g * (p_over_rho2[:, None] + p_over_rho2[None, :] + pi)
    acceleration = -np.einsum("ij,ijk->ik", pair_a, d)
    pair_du = g * (p_over_rho2[:, None] + 0.5 * pi) * vdotr
    dudt = np.sum(pair_du, axis=1)
    scale = (np.sum(np.abs(pair_a) * r, axis=1), np.sum(np.abs(pair_du), axis=1))
    inside = off_diagonal & (grad != 0.0)
    vsig = sound_speed[:, None] + sound_speed[None, :] - 3.0 * np.minimum(0.0, vdotr / safe_r)
    signal_speed = np.maximum(2.0 * sound_speed, np.max(np.where(inside, vsig, 0.0), axis=1))
    return acceleration, dudt, signal_speed, scale


def divergence_curl_reference(position, velocity, mass, density, h, symmetrisation,
                              kernel="cubic_spline", lengths=None):
    """div v_i = -(1/rho_i) sum_j m_j v_ij . grad_i W_ij and
    |curl v|_i = |(1/rho_i) sum_j m_j v_ij x grad_i W_ij| (Monaghan 1992 eq. 4.1 form),
    with (sum_j |div term|, sum_j |curl term|)/rho_i as the round-off scale."""
    n = len(mass)
    d, r = separations(position, lengths)
    v = velocity[:, None, :] - velocity[None, :, :]
    off_diagonal = ~np.eye(n, dtype=bool)
    safe_r = np.where(off_diagonal, r, 1.0)
    g = np.where(off_diagonal, pair_dwdr(r, h[:, None], h[None, :], symmetrisation, kernel)
                 / safe_r, 0.0)
    grad = g[:, :, None] * d
    div_terms = -mass[None, :] * np.einsum("ijk,ijk->ij", v, grad)
    curl_terms = mass[None, :, None] * np.cross(v, grad)
    divergence = div_terms.sum(axis=1) / density
    curl = np.linalg.norm(curl_terms.sum(axis=1), axis=1) / density
    scale = (np.abs(div_terms).sum(axis=1) / density,
             np.abs(curl_terms).sum(axis=(1, 2)) / density)
    return divergence, curl, scale


def density_dh_reference(position, mass, h, kernel="cubic_spline", lengths=None, step=1e-6):
    """d rho_i/d h_i of the gather sum rho_i(h_i) = sum_j m_j W(r_ij, h_i), i included, by a
    centred finite difference in h_i: independent of any analytic dW/dh."""
    _, r = separations(position, lengths)
    shape = "cubic_spline" if kernel == "cubic_spline_tc92" else kernel

    def gather(scale):
        hh = (h * scale)[:, None] * np.ones_like(r)
        return np.sum(w(r, hh, shape) * mass[None, :], axis=1)

    return (gather(1.0 + step) - gather(1.0 - step)) / (2.0 * step * h)


def grad_h_hydro_reference(position, velocity, mass, h, density, pressure, sound_speed, factor,
                           symmetrisation, kernel="cubic_spline", alpha=1.0, beta=2.0,
                           eta2=0.01, lengths=None):
    """(acceleration, du/dt, signal speed, scale) of the grad-h equations (Price 2012 eqs
    103-104), by direct summation over all pairs i != j:

    dv_i/dt = -sum_j m_j [f_i P_i/rho_i^2 dW(r,h_i)/dr + f_j P_j/rho_j^2 dW(r,h_j)/dr
                          + Pi_ij dW_ij/dr] (x_i - x_j)/r
    du_i/dt =  sum_j m_j [f_i P_i/rho_i^2 dW(r,h_i)/dr + Pi_ij/2 dW_ij/dr] (v_ij . x_ij)/r
    v_sig,i over the pairs either kernel reaches."""
    n = len(mass)
    d, r = separations(position, lengths)
    v = velocity[:, None, :] - velocity[None, :, :]
    vdotr = np.einsum("ijk,ijk->ij", v, d)
    hi, hj = h[:, None], h[None, :]
    off_diagonal = ~np.eye(n, dtype=bool)
    safe_r = np.where(off_diagonal, r, 1.0)
    grad_sym = pair_dwdr(r, hi, hj, symmetrisation, kernel)
    grad_i = dwdr(r, hi * np.ones_like(r), kernel)
    grad_j = dwdr(r, hj * np.ones_like(r), kernel)
    pi = monaghan_pi(vdotr, r * r, mean_length(hi, hj, symmetrisation), sound_speed[:, None],
                     sound_speed[None, :], density[:, None], density[None, :], alpha, beta,
                     eta2)
    q = factor * pressure / density ** 2
    m_over_r = np.where(off_diagonal, mass[None, :] / safe_r, 0.0)
    pair_a = m_over_r * (q[:, None] * grad_i + q[None, :] * grad_j + pi * grad_sym)
    acceleration = -np.einsum("ij,ijk->ik", pair_a, d)
    pair_du = m_over_r * (q[:, None] * grad_i + 0.5 * pi * grad_sym) * vdotr
    dudt = np.sum(pair_du, axis=1)
    scale = (np.sum(np.abs(pair_a) * r, axis=1), np.sum(np.abs(pair_du), axis=1))
    inside = off_diagonal & ((grad_sym != 0.0) | (grad_i != 0.0) | (grad_j != 0.0))
    vsig = sound_speed[:, None] + sound_speed[None, :] - 3.0 * np.minimum(0.0, vdotr / safe_r)
    signal_speed = np.maximum(2.0 * sound_speed, np.max(np.where(inside, vsig, 0.0), axis=1))
    return acceleration, dudt, signal_speed, scale
