"""Figure 1 of Tittley et al. 2001: the clumps' paths in the halo's orbital plane (z = 0) at both
resolutions, with the halo gas's isodensity contours at 1e-29 and 1e-28 g/cm^3.

Each cluster_infall run's figure hook writes ``clump_path.json`` (its path every step, and the
halo gas's density on a grid in the plane z = 0 at the run's end); the tier figure draws them.
The density on the grid is an SPH gather estimate from the halo gas particles alone,
rho(x) = sum_j m_j W(|x - x_j|, h), with the M4 kernel and h half the distance to the N_SPH-th
nearest gas particle of the grid point (the engine's own definition of h, spf/density.py).
"""

import json
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from ..common.jsonio import write_json
from . import model, paths

MAP_HALF_WIDTH_MPC = 4.0  # the plotted square: the clumps start 3 Mpc out
MAP_POINTS = 81  # 0.1 Mpc grid: finer than the low-resolution gas's h at the contours
MAX_PATH_POINTS = 400
STYLES = {"dark": ("k", "--", "collisionless"), "gas": ("C3", "-", "gas only"),
          "mixed": ("C0", "-.", "mixed"), "dark light": ("C2", ":", "collisionless, gas mass")}
DATA_FILE = "clump_path.json"


def m4_kernel(r, h):
    """W(r, h) = f(q)/(pi h^3), the engine's M4 cubic spline with support 2h (docs/design.md)."""
    q = r / h
    f = np.where(q < 1.0, 1.0 - 1.5 * q * q + 0.75 * q ** 3,
                 np.where(q < 2.0, 0.25 * (2.0 - q) ** 3, 0.0))
    return f / (np.pi * h ** 3)


def gas_density_map(particles, n_sph, half_width=MAP_HALF_WIDTH_MPC, points=MAP_POINTS):
    """(grid coordinates [Mpc], density [g/cm^3] (points, points) on z = 0, index [y, x])."""
    gas = particles.group == model.HALO_GAS
    position, mass = particles.position[gas], particles.mass[gas]
    axis = np.linspace(-half_width, half_width, points)
    gx, gy = np.meshgrid(axis, axis)
    grid = np.column_stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)])
    distance, index = cKDTree(position).query(grid, k=n_sph)
    h = 0.5 * distance[:, -1]
    density = np.sum(mass[index] * m4_kernel(distance, h[:, None]), axis=1)
    return axis, (density * model.UNITS.density_g_cm3).reshape(points, points)


def run_data(result, p):
    """The path (relative to the halo's centre) every step, thinned to MAX_PATH_POINTS, and the
    density map of the end state."""
    time, position, _ = paths.relative_path(result.records)
    keep = np.unique(np.linspace(0, len(time) - 1, min(len(time), MAX_PATH_POINTS)).astype(int))
    centre = result.records["halo"]["centre"][-1]
    shifted = result.particles.copy()
    shifted.position -= centre
    axis, density = gas_density_map(shifted, p.n_sph)
    return {"species": p.species, "n_halo": p.n_halo, "n_clump": p.n_clump,
            "duration_gyr": p.duration_gyr,
            "clump_dark_mass_msun": p.clump_dark_mass_msun,
            "time_gyr": (time[keep] / model.GYR).tolist(), "x": position[keep, 0].tolist(),
            "y": position[keep, 1].tolist(), "map_axis_mpc": axis.tolist(),
            "map_log10_density_gcc": np.log10(np.maximum(density, 1e-40)).tolist()}


def role(data_or_params):
    """dark, gas, mixed or 'dark light' (the collisionless clump of the gas-only mass)."""
    get = (data_or_params.get if isinstance(data_or_params, dict)
           else lambda key: getattr(data_or_params, key))
    if get("species") == "dark" and get("clump_dark_mass_msun") < 1e12:
        return "dark light"
    return get("species")


def _panel(ax, runs, title):
    contour_from = next((d for d in runs if role(d) == "dark"), runs[0])
    axis = np.array(contour_from["map_axis_mpc"])
    levels = np.log10(model.PAPER_CONTOURS_GCC)
    ax.contour(axis, axis, np.array(contour_from["map_log10_density_gcc"]), levels=levels,
               colors="0.55", linewidths=0.9, linestyles="solid")
    for data in sorted(runs, key=lambda d: list(STYLES).index(role(d))):
        color, style, label = STYLES[role(data)]
        ax.plot(data["x"], data["y"], color=color, ls=style, label=label)
        ax.plot(data["x"][-1], data["y"][-1], "o", color=color, ms=4)
    ax.plot(0, 0, "k+", ms=8)
    reach = max(max(np.abs(d["x"]).max(), np.abs(d["y"]).max()) for d in runs)
    half = max(MAP_HALF_WIDTH_MPC, 1.05 * reach)  # a long run's apocentre may lie outside
    ax.set(xlim=(-half, half), ylim=(-half, half), aspect="equal", xlabel="x [Mpc]",
           ylabel="y [Mpc]", title=title)
    ax.legend(fontsize=7, loc="lower left")


def run_figure(result, p, specs, out_dir):
    """The run's path on the contours of its own end state; writes DATA_FILE beside it."""
    import matplotlib.pyplot as plt

    from ..common.plotting import stamp_figure

    data = run_data(result, p)
    write_json(Path(out_dir) / DATA_FILE, data)
    fig, ax = plt.subplots(figsize=(5.5, 5.8))
    _panel(ax, [data], f"{STYLES[role(data)][2]} clump, {p.n_halo} halo particles per species")
    stamp_figure(fig, result, specs)
    path = Path(out_dir) / "cluster_infall.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def figure1(summaries, out_dir):
    """Tittley et al. 2001 Fig. 1 from the runs' DATA_FILEs: one panel per resolution and run
    length (the paper's 1 Gyr, then the longer runs)."""
    import matplotlib.pyplot as plt

    panels = {}
    for s in summaries:
        path = Path(out_dir) / s["out_dir"] / DATA_FILE
        if path.exists():
            data = json.loads(path.read_text())
            key = (data.get("duration_gyr", 1.0), data["n_halo"])
            panels.setdefault(key, []).append(data)
    if not panels:
        return None
    fig, axes = plt.subplots(1, len(panels), figsize=(5.6 * len(panels), 6.0), squeeze=False)
    for ax, key in zip(axes[0], sorted(panels)):
        runs, n = panels[key], key[1]
        gas_mass = model.PAPER_HALO_MASS_MSUN / (n * (1.0 + model.PAPER_DARK_TO_GAS_MASS))
        ends = max(d["time_gyr"][-1] for d in runs)
        _panel(ax, runs, f"{n} per species, m_g = {gas_mass:.2g} Msun, {ends:.2g} Gyr")
    fig.suptitle("Figure 1: paths through the cluster halo (contours: gas 1e-29, 1e-28 g/cm^3)",
                 fontsize=10)
    fig.tight_layout()
    path = Path(out_dir) / "cluster_infall_figure1.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
