"""Time and check the gravity solvers: python benchmarks/bench_gravity.py [--threads 2] [--quick].

1. One force evaluation for N = 1e3, 1e4, 1e5 (Plummer sphere, Plummer softening): direct and
   tree with ``--threads`` numba threads next to REBOUND's basic gravity (single-threaded C, the
   reb_simulation_update_acceleration call alone), plus the tree's error against direct.
2. P3M on 13,100 particles in a periodic box (the Tittley et al. 2001 set-up: 13,000 hot particles
   in a (2 Mpc)^3 box and a 100-particle clump inside 72 kpc; spline softening 72 kpc), with the
   mesh and pair parts timed separately and an isolated octree walk over the same particles.
2b. The issue-4 target, periodic gravity no dearer than the SPH force loop per step: the Hydro
   and Gravity (P3M) terms of the drag scenes, each timed as the step loop calls it, on the real
   drag box (comparisons.drag.setup: cached glass + relaxed clump; built on first use).
3. P3M force accuracy against reference/ewald.py versus mesh size, split radius, cutoff and
   interlacing (N = 1000 random and clustered particles).

Speed is measured here, never asserted in a test.  Timings are the best of ``repeats`` runs
after a warm-up call (which also compiles or loads the numba cache).
"""
from __future__ import annotations

import argparse
import ctypes
import os
import sys
import time


def parse_args():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", type=int, default=2, help="numba threads (default 2)")
    parser.add_argument("--quick", action="store_true", help="skip N = 1e5 and the accuracy scan")
    return parser.parse_args()


ARGS = parse_args()
os.environ["NUMBA_NUM_THREADS"] = str(ARGS.threads)  # before numba is imported
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

import numba  # noqa: E402
import numpy as np  # noqa: E402
import rebound  # noqa: E402

from reference.ewald import ewald_accelerations  # noqa: E402
from reference.rebound_adapter import make_simulation  # noqa: E402
from spf.gravity import accelerations  # noqa: E402
from spf.gravity.periodic import mesh_long_range  # noqa: E402
from spf.gravity.periodic_short_range import short_range  # noqa: E402
from spf.gravity.softening import kernel_length  # noqa: E402


def best_time(function, repeats, warm_up=True):
    if warm_up:
        function()  # numba compilation / cache load, FFT plans
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def plummer_sphere(n, rng, scale=1.0):
    u = rng.uniform(0.0, 0.99, n)
    r = scale / np.sqrt(u ** (-2.0 / 3.0) - 1.0)
    direction = rng.normal(size=(n, 3))
    direction /= np.linalg.norm(direction, axis=1)[:, None]
    return np.ascontiguousarray(r[:, None] * direction)


def relative_errors(acc, acc_ref):
    return np.linalg.norm(acc - acc_ref, axis=1) / np.linalg.norm(acc_ref, axis=1)


def isolated_table(sizes):
    print(f"\n## One force evaluation, Plummer sphere, eps = 0.01 (numba threads: "
          f"{numba.get_num_threads()}; REBOUND basic: 1 thread)")
    print(f"{'N':>7} {'direct [s]':>11} {'tree [s]':>9} {'REBOUND [s]':>12} "
          f"{'tree median err':>16} {'tree p99 err':>13} {'direct-REBOUND':>15}")
    rng = np.random.default_rng(1)
    for n in sizes:
        pos = plummer_sphere(n, rng)
        mass = np.full(n, 1.0 / n)
        repeats = 3 if n <= 10_000 else 1
        # the smaller sizes ran first, so a 1e5 call needs no warm-up (compiled per type, not size)
        warm_up = n <= 10_000
        result = {}

        def run_direct():
            result["direct"] = accelerations(pos, mass, 0.01, method="direct")

        def run_tree():
            result["tree"] = accelerations(pos, mass, 0.01, method="tree")

        sim = make_simulation(pos, None, mass, 0.01)

        def run_rebound():
            rebound.clibrebound.reb_simulation_update_acceleration(ctypes.byref(sim))

        t_direct = best_time(run_direct, repeats, warm_up)
        t_tree = best_time(run_tree, 3)
        t_rebound = best_time(run_rebound, repeats, warm_up)
        reb = np.array([(p.ax, p.ay, p.az) for p in sim.particles])
        err = relative_errors(result["tree"], result["direct"])
        worst = relative_errors(result["direct"], reb).max()
        print(f"{n:>7} {t_direct:>11.4f} {t_tree:>9.4f} {t_rebound:>12.4f} "
              f"{np.median(err):>16.2e} {np.percentile(err, 99):>13.2e} {worst:>15.1e}",
              flush=True)


def paper_box(rng):
    """13,000 uniform hot particles in a 2 Mpc box plus a 100-particle clump inside 72 kpc."""
    box = 2.0  # Mpc
    hot = rng.uniform(0.0, box, (13_000, 3))
    direction = rng.normal(size=(100, 3))
    direction /= np.linalg.norm(direction, axis=1)[:, None]
    clump = 0.5 * box + 0.072 * rng.uniform(0.0, 1.0, 100)[:, None] ** (1.0 / 3.0) * direction
    pos = np.ascontiguousarray(np.concatenate([hot, clump]))
    mass = np.concatenate([np.full(13_000, 1.0), np.full(100, 50.0)])
    return pos, mass, box


def periodic_timing():
    rng = np.random.default_rng(2)
    pos, mass, box = paper_box(rng)
    eps = 0.072
    print(f"\n## P3M on {pos.shape[0]} particles, box {box} Mpc, spline softening {eps} Mpc "
          f"(gadget h_s = 2.8 eps), threads {numba.get_num_threads()}")
    print(f"{'settings':>34} {'total [s]':>10} {'mesh [s]':>9} {'pairs [s]':>10}")
    kernel_id, length = kernel_length("spline", eps)
    for n_mesh, split_cells, cutoff, interlace in [(64, 1.25, 6.0, True), (64, 1.25, 6.0, False),
                                                   (32, 1.0, 6.0, True), (128, 1.25, 6.0, True)]:
        rs = split_cells * box / n_mesh
        label = f"n={n_mesh} r_s={split_cells}H r_cut={cutoff}r_s il={int(interlace)}"
        if length > cutoff * rs:
            print(f"{label:>34}  skipped: spline support {length:.3f} > r_cut {cutoff * rs:.3f}")
            continue
        options = dict(n_mesh=n_mesh, split_cells=split_cells, cutoff_splits=cutoff,
                       interlace=interlace)
        total = best_time(lambda: accelerations(pos, mass, eps, method="p3m", box=box,
                                                softening_kernel="spline", **options), 3)
        meshes = 2 if interlace else 1
        mesh = meshes * best_time(
            lambda: mesh_long_range(np.mod(pos, box), mass, box, n_mesh, rs, 1.0,
                                    numba.get_num_threads()), 3)
        pairs = best_time(lambda: short_range(np.mod(pos, box), mass, box, rs, cutoff * rs, 1.0,
                                              kernel_id, length), 3)
        print(f"{label:>34} {total:>10.4f} {mesh:>9.4f} {pairs:>10.4f}", flush=True)
    t_tree = best_time(lambda: accelerations(pos, mass, eps, method="tree",
                                             softening_kernel="spline"), 3)
    print(f"{'isolated octree, same particles':>34} {t_tree:>10.4f}")


def sph_versus_gravity_step():
    """One step's Hydro term (h update, neighbour search, density, forces) against its Gravity
    term (P3M, spline softening) on the drag scenes' 13,100-particle box, as run() calls them."""
    from comparisons.drag import setup as drag_setup
    from spf.integrator import State
    from spf.terms import build_term

    p = drag_setup.DragParams()
    particles, box, _ = drag_setup.initial_conditions(p)
    state = State(particles=particles, box=box, acceleration=np.zeros((particles.n, 3)),
                  dudt=np.zeros(particles.n))
    hydro = build_term(drag_setup.hydro(p), state)
    gravity = build_term(drag_setup.gravity(p), state)
    velocity, energy = particles.velocity, particles.internal_energy
    t_hydro = best_time(lambda: hydro.add_forces(state, velocity, energy), 3)
    t_gravity = best_time(lambda: gravity.add_forces(state, velocity, energy), 3)
    print(f"\n## One step's force terms on the drag box ({particles.n} particles, "
          f"{state.neighbour_pairs} neighbour pairs), threads {numba.get_num_threads()}")
    print(f"{'Hydro term [s]':>15} {'Gravity p3m [s]':>16} {'gravity / hydro':>16}")
    print(f"{t_hydro:>15.4f} {t_gravity:>16.4f} {t_gravity / t_hydro:>16.2f}", flush=True)


def accuracy_scan():
    rng = np.random.default_rng(3)
    n = 1000
    sets = {"random": rng.uniform(0.0, 1.0, (n, 3))}
    clumps = [rng.uniform(0.0, 1.0, (n // 2, 3))]
    for centre in rng.uniform(0.0, 1.0, (5, 3)):
        clumps.append(centre + plummer_sphere(n // 10, rng, scale=0.02))
    sets["clustered"] = np.mod(np.concatenate(clumps), 1.0)
    mass = np.full(n, 1.0 / n)
    reference = {name: ewald_accelerations(pos, mass, 1.0) for name, pos in sets.items()}
    print(f"\n## P3M force error vs Ewald, N = {n}, box 1 (rms / 99th percentile relative error)")
    print(f"{'n_mesh':>6} {'r_s/H':>6} {'r_cut/r_s':>9} {'interlace':>9} "
          f"{'random rms':>11} {'p99':>9} {'clustered rms':>14} {'p99':>9}")
    grid = [(32, 1.25, 6.0, True), (64, 1.0, 6.0, True), (64, 1.25, 4.5, True),
            (64, 1.25, 6.0, False), (64, 1.25, 6.0, True), (64, 1.5, 6.0, True),
            (64, 2.0, 6.0, True), (64, 2.0, 6.0, False), (128, 1.25, 6.0, True)]
    for n_mesh, split_cells, cutoff, interlace in grid:
        row = f"{n_mesh:>6} {split_cells:>6} {cutoff:>9} {str(interlace):>9}"
        for name, pos in sets.items():
            acc = accelerations(pos, mass, 0.0, method="p3m", box=1.0, n_mesh=n_mesh,
                                split_cells=split_cells, cutoff_splits=cutoff, interlace=interlace)
            err = relative_errors(acc, reference[name])
            width = 11 if name == "random" else 14
            row += f" {np.sqrt(np.mean(err ** 2)):>{width}.2e} {np.percentile(err, 99):>9.2e}"
        print(row, flush=True)


if __name__ == "__main__":
    print(f"numba {numba.__version__} ({numba.config.THREADING_LAYER} threading layer requested), "
          f"rebound {rebound.__version__}, numpy {np.__version__}, cpus {os.cpu_count()}, "
          f"load average at start {os.getloadavg()[0]:.2f}")
    isolated_table([1_000, 10_000] if ARGS.quick else [1_000, 10_000, 100_000])
    periodic_timing()
    sph_versus_gravity_step()
    if not ARGS.quick:
        accuracy_scan()
