"""``spf benchmark``: time the engine's hot loops, in ns per neighbour pair, and whole steps.

1. On a tiled 16^3 glass (``tiles``^3 copies; 3 gives 110,592 particles), re-sorted by cell as
   runs keep it: the neighbour search (a full pair-list build), the density loop and the force
   loop, in ns per stored pair. The list stores each pair twice (once per side, as the loops
   visit it); ``*_ns_per_interaction`` divides by the pairs counted once, the unit SWIFT
   quotes. Lists are built to 2h (no skin), as they are counted.
2. P3M gravity on a box like the drag scenes' (13,100 particles, p3m_box; no cache needed),
   accelerations only (as the Gravity term asks): the whole evaluation, its two meshes and its
   short-range sum, with ns per short-range pair (pairs within r_cut, counted once).
3. A whole hydro step through spf.integrator.run on the glass with random velocities of 0.3 of
   the sound speed: particle updates per second, with the list reused as the skin allows
   (default settings) and rebuilt every step (neighbour_skin = 0, the worst case).
4. With ``scaling``: the step time of 3 from ~1e4 to ~1e6 particles, and its power-law index.

Timings are the best of ``repeats`` wall-clock runs after a warm-up call (numba compilation
excluded; ``--startup`` times a fresh process). The load average is recorded before and after:
on a shared machine a timing is only as good as the load it ran under.
"""

import os
import subprocess
import sys
import time

import numpy as np
from numba import get_num_threads

from spf.density import density_sum, exact_smoothing_lengths
from spf.hydro import hydro_forces
from spf.integrator import run
from spf.kernels import kernel_id
from spf.neighbours import neighbour_list
from spf.particles import Box, Particles
from spf.physics import Hydro
from spf.symmetrisation import symmetrisation_id

from ..common.jsonio import write_json
from ..scenes.glass import cached_glass, tile

GLASS_SIDE = 16  # the tile: a 16^3 glass (4,096 particles)
SCALING_TILES = ((2, 1, 1), (2, 2, 2), (3, 3, 3), (4, 4, 4), (6, 6, 6))  # 8,192 .. 884,736
STEP_SPEED = 0.3  # random velocities, in units of the sound speed (u = 1, gamma = 5/3)


def _best(function, repeats, clock=time.perf_counter):
    function()
    times = []
    for _ in range(repeats):
        start = clock()
        function()
        times.append(clock() - start)
    return min(times)


def _best_cpu(function, repeats):
    """Best CPU time of the process (all threads): on a loaded machine, a one-thread run's
    CPU time still measures the work, where its wall time measures the queue as well."""
    return _best(function, repeats, time.process_time)


def _glass(tiles):
    """A (tx, ty, tz)-tiled glass in the periodic box of those edge lengths, sorted by cell."""
    glass, _ = cached_glass(n_per_side=GLASS_SIDE)
    position = tile(glass, tiles, (1.0, 1.0, 1.0))
    box = Box(tuple(float(t) for t in tiles))
    h = exact_smoothing_lengths(position, 52, box)
    _, _, _, order = neighbour_list(position, 2.0 * h, box)
    return np.ascontiguousarray(position[order]), np.ascontiguousarray(h[order]), box


def engine_benchmark(tiles=3, n_sph=52, symmetrisation="arithmetic", repeats=3):
    """Time neighbour search, density and force loops on a tiled glass; returns a dict."""
    position, h, box = _glass((tiles, tiles, tiles))
    n = len(position)
    mass = np.full(n, 1.0 / GLASS_SIDE ** 3)
    offsets, index, _, _ = neighbour_list(position, 2 * h, box)
    pairs = int(offsets[-1])
    sym = symmetrisation_id(symmetrisation)
    kern = kernel_id("cubic_spline")
    lengths = box.lengths
    rho = np.empty(n)
    count = np.empty(n)
    velocity = np.random.default_rng(0).standard_normal((n, 3)) * 0.1
    u = np.ones(n)

    def density():
        density_sum(position, mass, h, offsets, index, lengths, sym, kern, rho, count)

    density()
    pressure = (2.0 / 3.0) * rho * u
    cs = np.sqrt(10.0 / 9.0 * u)
    acc = np.empty((n, 3))
    dudt = np.empty(n)
    vsig = np.empty(n)
    empty = np.empty((0, 3))

    def forces():
        hydro_forces(position, velocity, mass, h, rho, pressure, cs, None, offsets, index,
                     lengths, sym, kern, 1.0, 2.0, 0.01, acc, dudt, vsig, empty, False)

    search = lambda: neighbour_list(position, 2 * h, box)  # noqa: E731
    result = {"n_particles": n, "pairs_stored": pairs, "pairs_per_particle": pairs / n,
              "symmetrisation": symmetrisation}
    for name, function in (("search", search), ("density", density), ("forces", forces)):
        wall = _best(function, repeats)
        cpu = _best_cpu(function, repeats)
        result[f"{name}_s"] = wall
        result[f"{name}_ns_per_pair"] = 1e9 * wall / pairs
        result[f"{name}_cpu_ns_per_pair"] = 1e9 * cpu / pairs
    for name in ("density", "forces"):
        result[f"{name}_ns_per_interaction"] = 2.0 * result[f"{name}_ns_per_pair"]
    return result


def p3m_box(seed=0):
    """The drag scenes' gravity problem without their cache: 13,000 particles at random in a
    periodic (2 Mpc)^3 box and a 100-particle clump 5 kpc across, spline softening 72 kpc
    (Tittley et al. 2001 sec. 4; comparisons.drag.setup), in Mpc and unit masses."""
    rng = np.random.default_rng(seed)
    side = 2.0
    medium = rng.random((13_000, 3)) * side
    clump = 0.2 * side + 0.005 * rng.standard_normal((100, 3))
    return np.vstack([medium, clump]) % side, np.full(13_100, 1.0 / 13_100), side, 0.072


def p3m_benchmark(repeats=3):
    """P3M accelerations on a drag-like box: total, meshes, short range, ns per short-range pair."""
    from scipy.spatial import cKDTree

    from spf.gravity import accelerations
    from spf.gravity.periodic import mesh_long_range
    from spf.gravity.periodic_short_range import short_range
    from spf.gravity.softening import kernel_length

    pos, mass, side, softening = p3m_box()
    n_mesh, split_cells, cutoff = 64, 1.25, 6.0  # p3m_solver's defaults
    split_radius = split_cells * side / n_mesh
    r_cut = cutoff * split_radius
    kid, length = kernel_length("spline", softening)
    short_pairs = len(cKDTree(pos, boxsize=side).query_pairs(r_cut, output_type="ndarray"))
    total = lambda: accelerations(pos, mass, softening, method="p3m", box=side,  # noqa: E731
                                  softening_kernel="spline")
    t_total = _best(total, repeats)
    t_total_cpu = _best_cpu(total, repeats)
    t_mesh = 2 * _best(lambda: mesh_long_range(pos, mass, side, n_mesh, split_radius, 1.0,
                                               get_num_threads(), False), repeats)
    t_short = _best(lambda: short_range(pos, mass, side, split_radius, r_cut, 1.0, kid, length,
                                        False), repeats)
    return {"p3m_particles": len(mass), "p3m_short_range_pairs": short_pairs,
            "p3m_s": t_total, "p3m_cpu_s": t_total_cpu, "p3m_meshes_s": t_mesh,
            "p3m_short_range_s": t_short,
            "p3m_short_range_ns_per_pair": 1e9 * t_short / short_pairs}


def _moving_glass(tiles, seed=0):
    position, h, box = _glass(tiles)
    n = len(position)
    speed = STEP_SPEED * np.sqrt(10.0 / 9.0)  # c_s for u = 1, gamma = 5/3
    velocity = speed * np.random.default_rng(seed).standard_normal((n, 3)) / np.sqrt(3.0)
    particles = Particles(position, velocity, np.full(n, 1.0 / GLASS_SIDE ** 3), np.ones(n),
                          smoothing_length=h)
    return particles, box


def step_benchmark(tiles=(3, 3, 3), steps=5, skins=(None, 0.0)):
    """Wall time per whole step (spf.integrator.run, hydro only) and particle updates per
    second, for each neighbour_skin (None: the default)."""
    particles, box = _moving_glass(tiles)
    out = {"step_particles": particles.n}
    for skin in skins:
        spec = Hydro() if skin is None else Hydro(neighbour_skin=skin)
        label = "default_skin" if skin is None else f"skin_{skin:g}"
        run(particles, box, [spec], t_end=1e3, n_steps=2, progress=False)  # warm-up
        start, start_cpu = time.perf_counter(), time.process_time()
        result = run(particles, box, [spec], t_end=1e3, n_steps=steps, progress=False)
        wall = time.perf_counter() - start
        cpu = time.process_time() - start_cpu
        out[f"step_s_{label}"] = wall / result.steps
        out[f"step_cpu_s_{label}"] = cpu / result.steps
        out[f"updates_per_s_{label}"] = particles.n * result.steps / wall
    return out


def scaling_benchmark(steps=3):
    """Step time (default settings) against N over SCALING_TILES; the index of a power law."""
    n, t, t_cpu = [], [], []
    for tiles in SCALING_TILES:
        particles, box = _moving_glass(tiles)
        spec = Hydro()
        run(particles, box, [spec], t_end=1e3, n_steps=1, progress=False)  # warm-up
        start, start_cpu = time.perf_counter(), time.process_time()
        result = run(particles, box, [spec], t_end=1e3, n_steps=steps, progress=False)
        n.append(particles.n)
        t.append((time.perf_counter() - start) / result.steps)
        t_cpu.append((time.process_time() - start_cpu) / result.steps)
        print(f"  N = {particles.n:>8}: {t[-1]:.4f} s per step ({t_cpu[-1]:.4f} s CPU)",
              flush=True)
    index = float(np.polyfit(np.log(n), np.log(t), 1)[0])
    index_cpu = float(np.polyfit(np.log(n), np.log(t_cpu), 1)[0])
    return {"scaling_particles": n, "scaling_step_s": t, "scaling_step_cpu_s": t_cpu,
            "scaling_index": index, "scaling_index_cpu": index_cpu}


def startup_benchmark():
    """Wall time of a tiny `spf run glass` in a fresh process: cold (empty numba cache is not
    forced here; run after clearing __pycache__ for a true cold number) and cached."""
    command = [sys.executable, "-m", "comparisons.harness.cli", "run", "glass", "--overwrite",
               "--set", "n_per_side=6", "--set", "t_end=0.001", "--set", "n_sph=32", "--out",
               os.path.join(os.environ.get("TMPDIR", "/tmp"), "spf_startup")]
    times = []
    for _ in range(2):
        start = time.perf_counter()
        subprocess.run(command, capture_output=True, check=False)
        times.append(time.perf_counter() - start)
    return {"first_run_s": times[0], "cached_run_s": times[1]}


def main(tiles=3, startup=False, out=None, scaling=False, p3m=True, steps=True):
    from spf.snapshot import git_revision

    result = {"spf_revision": git_revision(), "threads": get_num_threads(),
              "cpus": os.cpu_count(), "load_average_before": os.getloadavg()[0]}
    result.update(engine_benchmark(tiles=tiles))
    if p3m:
        result.update(p3m_benchmark())
    if steps:
        result.update(step_benchmark(tiles=(tiles, tiles, tiles)))
    if scaling:
        result.update(scaling_benchmark())
    if startup:
        result.update(startup_benchmark())
    result["load_average_after"] = os.getloadavg()[0]
    for key, value in result.items():
        if isinstance(value, list):
            value = ", ".join(f"{v:.4g}" for v in value)
        print(f"{key:>32}: {value:.4g}" if isinstance(value, float) else f"{key:>32}: {value}")
    if out:
        write_json(out, result)
    return result


if __name__ == "__main__":
    import argparse

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tiles", type=int, default=3, help="glass tiles per side (default 3)")
    parser.add_argument("--scaling", action="store_true",
                        help="also time whole steps from ~1e4 to ~1e6 particles")
    parser.add_argument("--startup", action="store_true", help="also time a fresh process")
    parser.add_argument("--no-p3m", action="store_true", help="skip the P3M timing")
    parser.add_argument("--json", metavar="FILE", help="write the numbers to a JSON file")
    args = parser.parse_args()
    main(tiles=args.tiles, startup=args.startup, out=args.json, scaling=args.scaling,
         p3m=not args.no_p3m)
