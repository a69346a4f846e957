"""Self-gravity of particles: direct summation, Barnes-Hut octree, and periodic P3M.

One entry point, :func:`accelerations`, and two registries: :data:`GRAVITY_METHODS` (solvers by
name) and :data:`SOFTENING_KERNELS` (softening laws by name, from :mod:`spf.gravity.softening`).

=========  ==============================================  =========================
method     what                                            boundary
=========  ==============================================  =========================
"direct"   O(N^2) pair sum (:mod:`spf.gravity.direct`)      isolated
"tree"     octree, quadrupole, opening angle theta          isolated
           (:mod:`spf.gravity.tree`)
"p3m"      TSC mesh + erfc-split pair sum, mean density     cubic periodic box
           removed (:mod:`spf.gravity.periodic`)
=========  ==============================================  =========================
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from spf.gravity.direct import direct_solver
from spf.gravity.periodic import p3m_solver
from spf.gravity.softening import (SOFTENING_KERNELS, SPLINE_CONVENTIONS, get_softening_kernel,
                                   kernel_length)
from spf.gravity.tree import tree_solver

__all__ = ["accelerations", "GRAVITY_METHODS", "SOFTENING_KERNELS", "SPLINE_CONVENTIONS",
           "GravityMethod"]


@dataclass(frozen=True)
class GravityMethod:
    """A registered solver: its entry point, whether it is periodic, and the options it takes."""

    name: str
    solver: Callable
    periodic: bool
    options: tuple[str, ...]
    description: str


GRAVITY_METHODS = {
    "direct": GravityMethod("direct", direct_solver, False, (),
                            "direct O(N^2) summation, parallel over targets"),
    "tree": GravityMethod("tree", tree_solver, False, ("leaf_size",),
                          "Barnes-Hut octree with quadrupole moments"),
    "p3m": GravityMethod("p3m", p3m_solver, True,
                         ("n_mesh", "split_cells", "cutoff_splits", "interlace"),
                         "P3M: TSC mesh with Gaussian split + erfc pair sum, periodic cube"),
}


def _validated_arrays(pos, mass):
    pos = np.asarray(pos)
    mass = np.asarray(mass)
    if pos.ndim != 2 or pos.shape[1] != 3:
        raise ValueError(f"pos must have shape (N, 3), got {pos.shape}")
    if pos.shape[0] == 0:
        raise ValueError("pos must hold at least one particle")
    if mass.shape != (pos.shape[0],):
        raise ValueError(f"mass must have shape ({pos.shape[0]},) to match pos, got {mass.shape}")
    if not np.issubdtype(pos.dtype, np.number) or not np.issubdtype(mass.dtype, np.number):
        raise ValueError("pos and mass must be numeric arrays")
    pos = np.ascontiguousarray(pos, dtype=np.float64)
    mass = np.ascontiguousarray(mass, dtype=np.float64)
    if not np.all(np.isfinite(pos)):
        bad = int(np.flatnonzero(~np.isfinite(pos).all(axis=1))[0])
        raise ValueError(f"pos contains NaN or inf (first at particle {bad})")
    if not np.all(np.isfinite(mass)):
        raise ValueError("mass contains NaN or inf")
    if np.any(mass < 0.0):
        raise ValueError("mass must be non-negative")
    return pos, mass


def accelerations(pos, mass, softening, *, method="direct", softening_kernel="plummer",
                  box=None, G=1.0, theta=0.5, return_potential=False, spline_convention="gadget",
                  background=None, **solver_options):
    """Gravitational accelerations a_i = -grad phi_i of N particles (and phi_i if asked).

    Pair law a_i = -G sum_j m_j F(r_ij) (x_i - x_j), phi_i = -G sum_j m_j P(r_ij), with the
    softening shapes F, P of :mod:`spf.gravity.softening` (Plummer = REBOUND's ``softening``;
    spline = M4 kernel, Newtonian beyond its support, Monaghan & Lattanzio 1985 in GADGET's form).

    Parameters
    ----------
    pos : (N, 3) float array.  mass : (N,) float array.
    softening : softening length eps >= 0 (0 = Newtonian; the spline needs eps > 0).
    method : a key of :data:`GRAVITY_METHODS`: "direct", "tree" (isolated) or "p3m" (periodic).
    softening_kernel : "plummer" or "spline" (:data:`SOFTENING_KERNELS`).
    box : side of the periodic cube; required by "p3m", rejected by the isolated methods.
    G : gravitational constant.  theta : tree opening angle (used by "tree" only).
    return_potential : also return the (N,) potentials.
    spline_convention : how eps maps to the spline support h_s (:data:`SPLINE_CONVENTIONS`):
        "gadget" h_s = 2.8 eps (Plummer-equivalent), "two_eps" h_s = 2 eps.
    background : None, or an (N,) boolean mask (method "p3m" only): pairs of two background
        particles are left out (a medium whose self-gravity is negligible), every other pair
        kept; accelerations only.
    **solver_options : per method, ``GRAVITY_METHODS[method].options`` (tree: leaf_size;
        p3m: n_mesh, split_cells, cutoff_splits, interlace).

    Returns
    -------
    acc : (N, 3) array, or (acc, pot) if ``return_potential``.

    Example
    -------
    >>> import numpy as np
    >>> from spf.gravity import accelerations
    >>> pos = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    >>> acc = accelerations(pos, np.array([1.0, 1.0]), 0.0)
    >>> acc[0].tolist(), acc[1].tolist()
    ([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0])
    """
    if method not in GRAVITY_METHODS:
        raise ValueError(f"method={method!r} is unknown; valid methods: {sorted(GRAVITY_METHODS)}")
    entry = GRAVITY_METHODS[method]
    unknown = sorted(set(solver_options) - set(entry.options))
    if unknown:
        raise TypeError(f"method {method!r} takes no option(s) {unknown}; "
                        f"its options are {list(entry.options)}")
    pos, mass = _validated_arrays(pos, mass)
    softening = float(softening)
    if not np.isfinite(softening) or softening < 0.0:
        raise ValueError(f"softening must be finite and >= 0, got {softening!r}")
    kernel = get_softening_kernel(softening_kernel)
    if kernel.name == "spline" and softening == 0.0:
        raise ValueError("softening must be > 0 for the spline kernel (use plummer with 0 for Newton)")
    kernel_id, length = kernel_length(kernel.name, softening, spline_convention)
    G = float(G)
    if not np.isfinite(G):
        raise ValueError(f"G must be finite, got {G!r}")
    if entry.periodic:
        if box is None:
            raise ValueError(f"method {method!r} is periodic and needs box (the cube side)")
        box = float(box)
        if not (np.isfinite(box) and box > 0.0):
            raise ValueError(f"box must be finite and > 0, got {box!r}")
        if background is not None and method != "p3m":
            raise ValueError(f"background is supported by method 'p3m' only, not {method!r}")
        extra = {} if background is None else {"background": background}
        acc, pot = entry.solver(pos, mass, G, kernel_id, length, box,
                                potential=return_potential, **extra, **solver_options)
    else:
        if background is not None:
            raise ValueError(f"background is supported by method 'p3m' only, not {method!r}")
        if box is not None:
            raise ValueError(f"method {method!r} is for isolated systems; box={box!r} given "
                             "(use method='p3m' for a periodic box)")
        if method == "tree":
            theta = float(theta)
            if not (np.isfinite(theta) and theta > 0.0):
                raise ValueError(f"theta must be finite and > 0, got {theta!r}")
            acc, pot = entry.solver(pos, mass, G, kernel_id, length, theta=theta, **solver_options)
        else:
            acc, pot = entry.solver(pos, mass, G, kernel_id, length, **solver_options)
    if return_potential:
        return acc, pot
    return acc
