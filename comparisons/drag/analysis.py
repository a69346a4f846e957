"""Measurements of the clump-drag runs: drag, R_eff, smoothing lengths, cross-section.

Conventions (stated in the report): drag = -x component of the hydrodynamic force on the clump;
R_eff inverts Tittley et al. 2001 eq. 1 with the printed a0 = 1e-9 cm, the primary reading of
docs/design.md; the alternative a0 = 1e-10 cm is computed alongside (reference/drag.py gives the
evidence for each). Remoras and the correlation shell: comparisons.drag.remoras.
"""

import numpy as np
from scipy.spatial import cKDTree

from reference import drag as drag_law

from . import setup
from . import stats

FAR_FROM_CLUMP_MPC = 0.5  # "undisturbed medium": hot particles farther than this from the clump


def drag_series(result, transient_fraction):
    """(times, drag in dyne) after the transient: minus the x force on the clump."""
    record = result.records["drag"]
    t = record["time"]
    keep = t >= transient_fraction * t[-1]
    return t[keep], -setup.force_to_dyne(record["force"][keep, 0])


def mean_drag(result, transient_fraction):
    """(mean drag, its error) in dyne after the transient, the error being the standard error
    of stats.BLOCKS block means."""
    return stats.block_mean_error(drag_series(result, transient_fraction)[1])


def pair_length(h_hot, h_clump, symmetrisation):
    """h_ij for a hot-clump pair, the length R_eff/h_ij is measured in. The kernel-average rule,
    defined here only: for kernel averaging the larger h, the averaged kernel's reach (Tittley et
    al. 2001 sec. 5.1.4: "for kernel averaging we have h_ij ~ h_hot, which is a maximum")."""
    return {"arithmetic": 0.5 * (h_hot + h_clump),
            "harmonic": 2 * h_hot * h_clump / (h_hot + h_clump),
            "geometric": np.sqrt(h_hot * h_clump),
            "kernel": max(h_hot, h_clump)}[symmetrisation]


def minimum_image(d, length):
    return d - length * np.round(d / length)


def smoothing_lengths(particles, centre, p):
    """Measured h_clump (median over the clump), h_hot (median over the undisturbed medium) and
    h_ij (the run's symmetrisation), in Mpc."""
    clump = particles.group == setup.CLUMP
    d = minimum_image(particles.position - centre, p.box_mpc)
    far = (~clump) & (np.einsum("ij,ij->i", d, d) > FAR_FROM_CLUMP_MPC ** 2)
    h_clump = float(np.median(particles.smoothing_length[clump]))
    h_hot = float(np.median(particles.smoothing_length[far]))
    return h_clump, h_hot, float(pair_length(h_hot, h_clump, p.symmetrisation))


def effective_radii(force_dyne, velocity_kms, p):
    """R_eff (Mpc) from eq. 1: (printed a0, alternative a0 = 1e-10 cm)."""
    rho = p.hot_density_gcc * p.mass_density_factor
    force = max(force_dyne, 1e-300)
    v = velocity_kms * 1e5
    return tuple(drag_law.effective_radius(force, v, rho, p.temperature_k,
                                           particle_diameter=a0) / drag_law.MEGAPARSEC
                 for a0 in (drag_law.A0_PRINTED, drag_law.A0_ALTERNATIVE))


def deceleration_fit(time, velocity, p, a0=drag_law.A0_PRINTED, points=200):
    """Fit R_eff to the clump's V(t) (code units) by integrating dV/dt = -F_D(V, R_eff)/M
    (Tittley et al. 2001 sec. 5.1.2; reference.drag), the initial velocity a nuisance
    parameter: the reference.drag.EffectiveRadiusFit (cgs)."""
    t = np.asarray(time) * setup.UNITS.time_s
    v = np.asarray(velocity) * setup.UNITS.velocity_cm_s
    pick = np.unique(np.linspace(0, len(t) - 1, min(points, len(t))).astype(int))
    mass = p.clump_mass_msun * drag_law.SOLAR_MASS
    rho = p.hot_density_gcc * p.mass_density_factor
    return drag_law.fit_effective_radius(t[pick], v[pick], mass, rho, p.temperature_k,
                                         particle_diameter=a0)


def shell_peak(r, xi, r_min, r_max):
    """The highest peak of 1 + xi(r) with r_min <= r <= r_max: (radius, 1 + xi there, full
    width at half maximum of the excess xi about it, in r's units). The half-maximum crossings
    are interpolated linearly between bins; a peak one bin wide has the width of the bins it
    spans by that interpolation."""
    pick = np.flatnonzero((r >= r_min) & (r <= r_max))
    if not len(pick):
        return float("nan"), float("nan"), float("nan")
    top = pick[np.argmax(xi[pick])]
    half = 0.5 * xi[top]

    def crossing(step):
        k = top
        while 0 <= k + step < len(r) and xi[k + step] > half:
            k += step
        if not 0 <= k + step < len(r):
            return float(r[k])
        inner, outer = xi[k], xi[k + step]
        return float(r[k] + (r[k + step] - r[k]) * (inner - half) / (inner - outer))

    return float(r[top]), float(1.0 + xi[top]), crossing(1) - crossing(-1)


def correlation_about(points, centres, box, bins, density):
    """Cross-correlation xi(r) of ``points`` about ``centres`` in a periodic box:
    counts in shells divided by the Poisson expectation n 4/3 pi (r2^3 - r1^3) per centre, minus 1.
    Returns (bin centres, xi)."""
    tree = cKDTree(points, boxsize=box)
    counts = np.array([tree.query_ball_point(centres, r, return_length=True).sum() for r in bins],
                      dtype=float)
    shells = np.diff(counts)
    volume = 4.0 / 3.0 * np.pi * np.diff(bins ** 3)
    expected = density * volume * len(centres)
    return 0.5 * (bins[1:] + bins[:-1]), shells / expected - 1.0


def cross_section(particles, centre, h_ij, p, cells=400):
    """Tittley et al. 2001 sec. 5.2.2: the clump's cross-section from its particles "convolved
    with their effective smoothing radius for interaction with the hot particles": here the area
    (Mpc^2) of the union of disks of radius 2 h_ij about the clump particles projected on the
    plane perpendicular to the motion (y, z), measured on a cells x cells grid."""
    clump = particles.group == setup.CLUMP
    d = minimum_image(particles.position[clump] - centre, p.box_mpc)[:, 1:]
    reach = 2.0 * h_ij
    half = np.abs(d).max() + reach
    axis = np.linspace(-half, half, cells)
    y, z = np.meshgrid(axis, axis, indexing="ij")
    covered = np.zeros(y.shape, dtype=bool)
    for dy, dz in d:
        covered |= (y - dy) ** 2 + (z - dz) ** 2 < reach * reach
    return float(covered.sum() * (axis[1] - axis[0]) ** 2)
