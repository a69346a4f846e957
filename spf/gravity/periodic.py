"""P3M gravity in a cubic periodic box with the mean density removed (Hockney & Eastwood 1988).

The Newtonian pair force is split with a Gaussian of scale r_s (Hockney & Eastwood 1988; the erfc
form used by GADGET-2's TreePM, Springel 2005), x = r/(2 r_s):

    long range  (mesh):       phi_k = -4 pi G rho_k exp(-k^2 r_s^2) / k^2,   rho_{k=0} := 0
    short range (pairs):      a = -G m r_vec/r^3 [erfc(x) + (2x/sqrt(pi)) exp(-x^2)],
                              phi = -G m erfc(x)/r,   for r < r_cut.

Mesh part: triangular-shaped-cloud (TSC) assignment and interpolation, the window deconvolved
twice, W(k)^2 = prod_a sinc(k_a H/2)^6, one real FFT, spectral gradient a_k = -i k phi_k and four
inverse FFTs (scipy.fft), and by default a second mesh shifted by H/2 along the diagonal averaged
in ("interlacing", Hockney & Eastwood 1988), which cancels the odd aliases of the assignment.
Short-range part: :mod:`spf.gravity.periodic_short_range` (numba cell list).

Softening acts on the short-range part only: the pair term becomes a_soft - a_long, with a_long =
-G m r_vec [erf(x) - (2x/sqrt(pi)) exp(-x^2)]/r^3, so within r_cut the total pair force is exactly
the softened one.  The spline softening is Newtonian beyond its support, hence exact whenever
h_s <= r_cut (enforced).  Plummer softening is truncated at r_cut: beyond it a pair feels Newton,
a relative deviation from Plummer of (3/2)(eps/r_cut)^2; measured against a Plummer-softened Ewald
sum (600 random particles, default mesh) the rms force error is 2.4e-4 at eps = 0.002 L but
1.2e-3 at 0.005 L and 5e-3 at 0.01 L.  Use the spline for periodic runs.

Defaults, chosen by measurement (benchmarks/bench_gravity.py: N = 1000 against
reference/ewald.py, rms / 99th-percentile relative force error, random | clustered):

    n_mesh  r_s/H  r_cut/r_s  interlace   random              clustered
      64    1.25     6.0        yes       3.0e-4 / 6.1e-4     6.3e-5 / 1.8e-4   <- default
      64    1.25     6.0        no        2.3e-3 / 4.3e-3     5.9e-4 / 1.6e-3
      64    1.25     4.5        yes       4.5e-3 / 1.5e-2     1.0e-3 / 3.9e-3
      64    2.0      6.0        yes       8.4e-5 / 2.4e-4     2.8e-5 / 1.1e-4
     128    1.25     6.0        yes       1.5e-4 / 4.0e-4     6.0e-5 / 2.1e-4

The error is set by the mesh near r ~ r_s (interlacing cuts it ~8x for twice the mesh work) and
by the erfc tail dropped at r_cut (4.5 r_s, GADGET's choice, leaves 1.7e-2 of the pair force
there, too much for a 1e-3 target; 6 r_s leaves 4.4e-4).  r_s/H = 1.25 keeps r_cut = 0.117 L, so
the paper's spline support (h_s = 2.8 x 72 kpc = 0.10 L) still fits inside r_cut.

Why P3M rather than TreePM, measured on the paper's set-up (13,000 particles in a 2 Mpc box plus
a 100-particle clump inside 72 kpc, spline softening, 2 threads, quiet machine): one P3M
evaluation takes 0.063 s, of which the exact pair sum 0.033 s and the two meshes 0.026 s; an
isolated octree walk over the same particles (theta = 0.5) takes 0.023 s.  A TreePM pays the same
mesh plus a short-range walk that costs a fraction of the full walk, so it could save at most
~1/3 of the time here; but its walk would add the tree's own error (median
~2e-4 at theta = 0.5, as large as P3M's whole error budget, rms 3e-4), whereas the P3M pair sum
is exact, and it needs a periodic tree.  P3M's weakness, O(n^2) pairs inside a dense clump, is
10^4 pairs for the paper's 100-particle clump.  For strongly clustered cosmological volumes a
TreePM would win; that is not this suite's use.

Potential convention (matches reference/ewald.py): phi_i = sum_{j != i} m_j psi(x_ij) +
m_i psi_self with the zero-mean periodic Green's function psi; the mesh already holds each
particle's own long-range term, to which the self term G m_i/(r_s sqrt(pi)) and the zero-mean
constant 4 pi G M r_s^2/L^3 of the short-range erfc kernel are added.
"""
from __future__ import annotations

import functools
import math

import numba
import numpy as np
import scipy.fft
from numba import njit

from spf.gravity.periodic_short_range import cross_short_range, short_range
from spf.gravity.softening import KERNEL_SPLINE

ROOT_PI = math.sqrt(math.pi)


@njit(cache=True)
def tsc_deposit(pos, mass, n_mesh, cell, rho):
    """Assign mass to the mesh with TSC weights (serial: the scatter would race in parallel)."""
    inv_volume = 1.0 / (cell * cell * cell)
    wx = np.empty(3)
    wy = np.empty(3)
    wz = np.empty(3)
    for p in range(pos.shape[0]):
        sx = pos[p, 0] / cell
        sy = pos[p, 1] / cell
        sz = pos[p, 2] / cell
        ix = int(math.floor(sx + 0.5))
        iy = int(math.floor(sy + 0.5))
        iz = int(math.floor(sz + 0.5))
        _tsc_weights(sx - ix, wx)
        _tsc_weights(sy - iy, wy)
        _tsc_weights(sz - iz, wz)
        m = mass[p] * inv_volume
        for a in range(3):
            gx = (ix + a - 1) % n_mesh
            for b in range(3):
                gy = (iy + b - 1) % n_mesh
                wab = m * wx[a] * wy[b]
                for c in range(3):
                    rho[gx, gy, (iz + c - 1) % n_mesh] += wab * wz[c]


@njit(cache=True, inline="always")
def _tsc_weights(d, w):
    """TSC weights of the three nearest mesh points for offset d in [-1/2, 1/2)."""
    w[0] = 0.5 * (0.5 - d) ** 2
    w[1] = 0.75 - d * d
    w[2] = 0.5 * (0.5 + d) ** 2


@njit(cache=True)
def tsc_interpolate(pos, n_mesh, cell, fields, acc, pot):
    """Gather the acceleration meshes fields[0:3] (and the potential mesh fields[3], if pot has
    room for it) at the particles, TSC weights.

    Serial: ~100 flops a particle, cheaper than waking a thread pool at N ~ 1e4.
    """
    with_potential = pot.shape[0] > 0
    wx = np.empty(3)
    wy = np.empty(3)
    wz = np.empty(3)
    for p in range(pos.shape[0]):
        sx = pos[p, 0] / cell
        sy = pos[p, 1] / cell
        sz = pos[p, 2] / cell
        ix = int(math.floor(sx + 0.5))
        iy = int(math.floor(sy + 0.5))
        iz = int(math.floor(sz + 0.5))
        _tsc_weights(sx - ix, wx)
        _tsc_weights(sy - iy, wy)
        _tsc_weights(sz - iz, wz)
        ax = 0.0
        ay = 0.0
        az = 0.0
        phi = 0.0
        for a in range(3):
            gx = (ix + a - 1) % n_mesh
            for b in range(3):
                gy = (iy + b - 1) % n_mesh
                wab = wx[a] * wy[b]
                for c in range(3):
                    gz = (iz + c - 1) % n_mesh
                    w = wab * wz[c]
                    ax += w * fields[0, gx, gy, gz]
                    ay += w * fields[1, gx, gy, gz]
                    az += w * fields[2, gx, gy, gz]
                    if with_potential:
                        phi += w * fields[3, gx, gy, gz]
        acc[p, 0] = ax
        acc[p, 1] = ay
        acc[p, 2] = az
        if with_potential:
            pot[p] = phi


@functools.lru_cache(maxsize=4)
def mesh_operators(n_mesh, box, split_radius):
    """Influence function and gradient factors of the mesh, cached per (n_mesh, box, r_s).

    green = -4 pi exp(-k^2 r_s^2) / (k^2 W(k)^2), W the TSC window prod_a sinc^3(k_a H/2) taken
    once for assignment and once for interpolation (Hockney & Eastwood 1988); the
    gradient factors are -i k_a with the Nyquist plane zeroed (a real field has no well-defined
    derivative there; the Gaussian has made it ~exp(-15) anyway).  Arrays are read-only.
    """
    cell = box / n_mesh
    k_full = 2.0 * np.pi * np.fft.fftfreq(n_mesh, d=cell)
    k_half = 2.0 * np.pi * np.fft.rfftfreq(n_mesh, d=cell)
    k2 = k_full[:, None, None] ** 2 + k_full[None, :, None] ** 2 + k_half[None, None, :] ** 2
    k2[0, 0, 0] = 1.0
    window = np.sinc(k_full * cell / (2.0 * np.pi)) ** 3
    window_z = np.sinc(k_half * cell / (2.0 * np.pi)) ** 3
    w2 = (window[:, None, None] * window[None, :, None] * window_z[None, None, :]) ** 2
    green = -4.0 * np.pi * np.exp(-k2 * split_radius ** 2) / (k2 * w2)
    green[0, 0, 0] = 0.0  # the mean density is removed
    gradient_full = k_full.copy()
    gradient_half = k_half.copy()
    if n_mesh % 2 == 0:
        gradient_full[n_mesh // 2] = 0.0
        gradient_half[n_mesh // 2] = 0.0
    gradient = (-1j * gradient_full[:, None, None], -1j * gradient_full[None, :, None],
                -1j * gradient_half[None, None, :])
    for array in (green, *gradient):
        array.flags.writeable = False
    return green, gradient


def mesh_long_range(pos, mass, box, n_mesh, split_radius, G, workers, potential=True, at=None):
    """Long-range accelerations and potentials (None unless asked for) at ``pos`` (or at the
    wrapped positions ``at``) from one Gaussian-filtered TSC mesh of the masses at ``pos``."""
    cell = box / n_mesh
    rho = np.zeros((n_mesh, n_mesh, n_mesh))
    tsc_deposit(pos, mass, n_mesh, cell, rho)
    green, gradient = mesh_operators(n_mesh, float(box), float(split_radius))
    phi_k = (G * green) * scipy.fft.rfftn(rho, workers=workers)
    spectra = np.empty((4 if potential else 3,) + phi_k.shape, dtype=complex)
    for axis in range(3):
        np.multiply(gradient[axis], phi_k, out=spectra[axis])
    if potential:
        spectra[3] = phi_k
    fields = scipy.fft.irfftn(spectra, s=rho.shape, axes=(1, 2, 3), workers=workers)
    at = pos if at is None else at
    acc = np.empty((at.shape[0], 3))
    pot = np.empty(at.shape[0] if potential else 0)
    tsc_interpolate(at, n_mesh, cell, np.ascontiguousarray(fields), acc, pot)
    return acc, (pot if potential else None)


def p3m_solver(pos, mass, G, kernel_id, length, box, n_mesh=64, split_cells=1.25,
               cutoff_splits=6.0, interlace=True, potential=True, background=None):
    """Periodic P3M accelerations and potentials. Returns (acc, pot) in the caller's order;
    pot is None if ``potential`` is False (its mesh, interpolation and pair sums are skipped).

    ``n_mesh``: mesh points per side; ``split_cells``: r_s in mesh cells; ``cutoff_splits``:
    r_cut in units of r_s; ``interlace``: average a second mesh shifted by half a cell along
    the diagonal, which cancels the odd aliases of the assignment (Hockney & Eastwood 1988)
    and cuts the pair-force error ~10x for twice the mesh work.  Positions are
    wrapped into [0, box).

    ``background``: a boolean mask (N,) or None. Pairs of two background particles are left
    out; every other pair keeps the law above: a foreground particle feels every particle, a
    background particle only the foreground (p3m_cross). For a uniform medium whose
    self-gravity the problem does not need (Jeans length beyond the box); accelerations only.
    """
    n_mesh = int(n_mesh)
    if n_mesh < 8:
        raise ValueError(f"n_mesh must be >= 8, got {n_mesh!r}")
    if not split_cells > 0.0:
        raise ValueError(f"split_cells must be > 0, got {split_cells!r}")
    if not cutoff_splits > 0.0:
        raise ValueError(f"cutoff_splits must be > 0, got {cutoff_splits!r}")
    split_radius = split_cells * box / n_mesh
    r_cut = cutoff_splits * split_radius
    if r_cut >= 0.5 * box:
        raise ValueError(f"short-range cutoff {r_cut:g} (= cutoff_splits x split_cells x box/n_mesh)"
                         f" must be < box/2 = {0.5 * box:g}; increase n_mesh")
    if kernel_id == KERNEL_SPLINE and length > r_cut:
        raise ValueError(f"spline support {length:g} exceeds the short-range cutoff {r_cut:g}: the "
                         "softening would leak into the mesh; increase split_cells or the mesh cell")
    workers = numba.get_num_threads()
    wrapped = np.ascontiguousarray(np.mod(pos, box))
    wrapped[wrapped >= box] = 0.0  # np.mod can return box itself for tiny negative inputs
    if background is not None:
        if potential:
            raise ValueError("p3m with a background gives accelerations only (potential=False)")
        background = np.asarray(background, dtype=bool)
        if background.shape != (pos.shape[0],):
            raise ValueError(f"background must be a boolean mask of shape ({pos.shape[0]},), "
                             f"got shape {background.shape}")
        mesh = (n_mesh, split_radius, r_cut, interlace, workers)
        acc = np.zeros((pos.shape[0], 3))
        front, back = np.flatnonzero(~background), np.flatnonzero(background)
        everyone = np.arange(pos.shape[0])
        if front.size:  # foreground targets: every source; background targets: the foreground
            acc[front] = p3m_cross(wrapped, mass, everyone, front, wrapped, box, G, kernel_id,
                                   length, *mesh)
            if back.size:
                acc[back] = p3m_cross(wrapped[front], mass[front], front, back, wrapped, box, G,
                                      kernel_id, length, *mesh)
        return acc, None
    acc, pot = mesh_long_range(wrapped, mass, box, n_mesh, split_radius, G, workers, potential)
    if interlace:
        shifted = np.mod(wrapped + 0.5 * box / n_mesh, box)
        acc_shifted, pot_shifted = mesh_long_range(shifted, mass, box, n_mesh, split_radius, G,
                                                   workers, potential)
        acc = 0.5 * (acc + acc_shifted)
        if potential:
            pot = 0.5 * (pot + pot_shifted)
    acc_short, pot_short = short_range(wrapped, mass, box, split_radius, r_cut, G, kernel_id,
                                       length, potential)
    acc += acc_short
    if potential:
        pot += pot_short
        # self term and zero-mean constant of the erfc kernel (module docstring: potential
        # convention)
        pot += (G * mass / (split_radius * ROOT_PI)
                + 4.0 * np.pi * G * mass.sum() * split_radius ** 2 / box ** 3)
    return acc, pot


def p3m_cross(source_pos, source_mass, source_index, target_index, wrapped, box, G, kernel_id,
              length, n_mesh, split_radius, r_cut, interlace, workers):
    """P3M accelerations at the particles ``target_index`` (rows of the wrapped positions
    ``wrapped``) from the sources alone (wrapped positions, masses, their rows): the mesh of
    the sources read at the targets, plus the pairs within r_cut (cross_short_range), the law
    of p3m_solver for each pair kept; a particle among both exerts no force on itself."""
    targets = wrapped[target_index]
    acc, _ = mesh_long_range(source_pos, source_mass, box, n_mesh, split_radius, G, workers,
                             False, at=targets)
    if interlace:
        shift = 0.5 * box / n_mesh
        acc_shifted, _ = mesh_long_range(np.mod(source_pos + shift, box), source_mass, box,
                                         n_mesh, split_radius, G, workers, False,
                                         at=np.mod(targets + shift, box))
        acc = 0.5 * (acc + acc_shifted)
    return acc + cross_short_range(targets, target_index, source_pos, source_mass,
                                   source_index, box, split_radius, r_cut, G, kernel_id, length)
