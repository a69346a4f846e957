"""``spf benchmark``: time the engine's hot loops on a glass, in ns per neighbour pair.

Pairs are counted as stored in the symmetric pair list (each pair twice, once per side), which is
what each loop iterates over. Timings are the best of ``repeats`` after a warm-up call, so numba
compilation is excluded; the compile cost is reported separately by ``spf benchmark --startup``.
"""

import os
import subprocess
import sys
import time

import numpy as np

from spf.density import density_sum, exact_smoothing_lengths
from spf.hydro import hydro_forces
from spf.kernels import kernel_id
from spf.neighbours import neighbour_list
from spf.particles import Box
from spf.symmetrisation import symmetrisation_id

from ..common.jsonio import write_json
from ..scenes.glass import cached_glass, tile

GLASS_SIDE = 16  # the tile: a 16^3 glass (4,096 particles)


def _best(function, repeats):
    function()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def engine_benchmark(tiles=3, glass_side=GLASS_SIDE, n_sph=52, symmetrisation="arithmetic",
                     repeats=3):
    """Time neighbour search, density and force loops on a tiled glass; returns a dict."""
    glass, _ = cached_glass(n_per_side=glass_side)
    position = tile(glass, (tiles, tiles, tiles), (1.0, 1.0, 1.0))
    n = len(position)
    box = Box((float(tiles),) * 3)
    mass = np.full(n, 1.0 / glass_side ** 3)
    h = exact_smoothing_lengths(position, n_sph, box)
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
    ones = np.ones(n)
    empty = np.empty((0, 3))

    def forces():
        hydro_forces(position, velocity, mass, h, rho, pressure, cs, ones, offsets, index,
                     lengths, sym, kern, 1.0, 2.0, 0.01, acc, dudt, vsig, empty, False)

    t_search = _best(lambda: neighbour_list(position, 2 * h, box), repeats)
    t_density = _best(density, repeats)
    t_forces = _best(forces, repeats)
    t_exact_h = _best(lambda: exact_smoothing_lengths(position, n_sph, box), repeats)
    from numba import get_num_threads

    return {"n_particles": n, "pairs_stored": pairs, "pairs_per_particle": pairs / n,
            "threads": get_num_threads(), "symmetrisation": symmetrisation,
            "neighbour_search_s": t_search, "density_s": t_density, "forces_s": t_forces,
            "exact_h_s": t_exact_h,
            "density_ns_per_pair": 1e9 * t_density / pairs,
            "forces_ns_per_pair": 1e9 * t_forces / pairs,
            "search_ns_per_pair": 1e9 * t_search / pairs}


def startup_benchmark():
    """Wall time of a tiny `spf run glass` in a fresh process: cold (empty numba cache is not
    forced here; run after clearing __pycache__ for a true cold number) and cached."""
    command = [sys.executable, "-m", "comparisons.harness.cli", "run", "glass", "--overwrite",
               "--set", "n_per_side=6",
               "--set", "t_end=0.001", "--set", "n_sph=32", "--out",
               os.path.join(os.environ.get("TMPDIR", "/tmp"), "spf_startup")]
    times = []
    for _ in range(2):
        start = time.perf_counter()
        subprocess.run(command, capture_output=True, check=False)
        times.append(time.perf_counter() - start)
    return {"first_run_s": times[0], "cached_run_s": times[1]}


def main(tiles=3, startup=False, out=None):
    result = engine_benchmark(tiles=tiles)
    if startup:
        result.update(startup_benchmark())
    for key, value in result.items():
        print(f"{key:>24}: {value:.4g}" if isinstance(value, float) else f"{key:>24}: {value}")
    if out:
        write_json(out, result)
    return result
