"""Before/after check of an engine change: python benchmarks/engine_regression.py save|compare DIR.

``save`` stores (1) the end state of a Sod run at resolution 32 (9,216 particles, t = 0.2, the
default engine settings) and (2) the density, N_neigh, accelerations, du/dt and signal speeds of
a tiled 16^3 glass (32,768 particles, random velocities, h from the exact count solve) under
every symmetrisation. ``compare`` recomputes both with the current code and prints the largest
relative difference of each field (a speed-up must leave them at round-off, ~1e-12; the Sod run
amplifies round-off through its ~500 steps, so it is judged against its own noise floor).
"""

import sys
from pathlib import Path

import numpy as np

from comparisons.harness.runner import run_scene
from comparisons.scenes import sod
from comparisons.scenes.glass import cached_glass, tile
from spf.density import density_sum, exact_smoothing_lengths
from spf.hydro import hydro_forces
from spf.kernels import kernel_id
from spf.neighbours import neighbour_list
from spf.particles import Box
from spf.symmetrisation import SYMMETRISATIONS, symmetrisation_id

FIELDS = ("position", "velocity", "density", "internal_energy", "smoothing_length")


def sod_state():
    result, _, _ = run_scene(sod, {"resolution": 32}, progress=False)
    p = result.particles
    order = np.argsort(p.ids)
    return {f"sod_{name}": getattr(p, name)[order] for name in FIELDS} | {
        "sod_steps": np.array(result.steps)}


def glass_loops():
    glass, _ = cached_glass(n_per_side=16)
    position = tile(glass, (2, 2, 2), (1.0, 1.0, 1.0))
    n = len(position)
    box = Box((2.0, 2.0, 2.0))
    rng = np.random.default_rng(1)
    mass = rng.uniform(0.9, 1.1, n) / 16 ** 3
    velocity = 0.3 * rng.standard_normal((n, 3))
    u = rng.uniform(0.5, 1.5, n)
    h = exact_smoothing_lengths(position, 52, box) * rng.uniform(0.8, 1.25, n)
    offsets, index, _, _ = neighbour_list(position, 2.0 * h * 1.1, box)
    out = {}
    for name in SYMMETRISATIONS:
        sym = symmetrisation_id(name)
        rho = np.empty(n)
        count = np.empty(n)
        density_sum(position, mass, h, offsets, index, box.lengths, sym, kernel_id("cubic_spline"),
                    rho, count)
        pressure = (2.0 / 3.0) * rho * u
        cs = np.sqrt(10.0 / 9.0 * u)
        acc = np.empty((n, 3))
        dudt = np.empty(n)
        vsig = np.empty(n)
        hydro_forces(position, velocity, mass, h, rho, pressure, cs, np.ones(n), offsets, index,
                     box.lengths, sym, kernel_id("cubic_spline"), 1.0, 2.0, 0.01, acc, dudt, vsig,
                     np.empty((0, 3)), False)
        out.update({f"{name}_density": rho, f"{name}_n_neigh": count, f"{name}_acceleration": acc,
                    f"{name}_dudt": dudt, f"{name}_signal_speed": vsig})
    return out


def main(argv):
    command, folder = argv[1], Path(argv[2])
    if command == "save":
        folder.mkdir(parents=True, exist_ok=True)
        np.savez(folder / "glass.npz", **glass_loops())
        np.savez(folder / "sod32.npz", **sod_state())
        return 0
    stored = dict(np.load(folder / "glass.npz")) | dict(np.load(folder / "sod32.npz"))
    now = glass_loops() | sod_state()
    worst = 0.0
    for key, before in stored.items():
        after = now[key]
        scale = np.max(np.abs(before)) if before.ndim else abs(float(before))
        diff = float(np.max(np.abs(after - before))) / scale if scale else 0.0
        worst = max(worst, diff) if not key.startswith("sod") else worst
        print(f"{key:>28}: max |after - before| / max |before| = {diff:.3g}")
    print(f"glass loops, worst: {worst:.3g}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
