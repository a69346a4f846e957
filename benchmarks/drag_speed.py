"""The drag scenes' cost per particle-step: python benchmarks/drag_speed.py [--steps N]
[--label NAME] [--out FILE.json].

Runs a limited number of steps (default 100) of three cases with the code on the import path,
each after a 2-step warm-up that compiles and caches (glass, clump): drag_fixed at its defaults
(13,100 particles; the median full-tier case), drag_decelerating's Mach 1/3 x1 model (13,100)
and its set 2 Mach 1/3 n x5 (65,498 particles; the largest). It records wall and CPU time
(os.times: this process and its threads) per particle-step, and the load average before and
after. The machine's 2 cores are shared, so run the code before and after a change the same
way, one after the other (e.g. the older revision from a ``git archive`` on PYTHONPATH), and
compare CPU times first. Record: benchmarks/results/drag_speed.md.
"""

import argparse
import json
import os
import platform
import time

import numba

from comparisons.common.engine_options import step_options
from comparisons.harness.runner import resolve_params
from comparisons.scenes import drag_decelerating, drag_fixed
from spf.integrator import run

CASES = {
    "drag_fixed default": (drag_fixed, {}),
    "drag_decelerating M=1/3 x1": (drag_decelerating, {"temperature_k": 1e8,
                                                        "velocity_kms": 500.0}),
    "drag_decelerating set2 M=1/3 n x5": (drag_decelerating, {"temperature_k": 1e8,
                                                               "velocity_kms": 500.0,
                                                               "number_density_factor": 5}),
}
WARM_UP_STEPS = 2


def measure(scene, overrides, steps):
    p = resolve_params(scene, overrides)
    particles, box, _ = scene.initial_conditions(p)
    physics = scene.physics(p)
    options = step_options(p)
    run(particles, box, physics, p.t_end, n_steps=WARM_UP_STEPS, progress=False, **options)
    load_before = os.getloadavg()[0]
    cpu, wall = os.times(), time.perf_counter()
    result = run(particles, box, physics, p.t_end, n_steps=steps, progress=False, **options)
    wall = time.perf_counter() - wall
    after = os.times()
    cpu = after.user - cpu.user + after.system - cpu.system
    particle_steps = result.steps * result.particles.n
    return {"particles": result.particles.n, "steps": result.steps, "wall_s": wall,
            "cpu_s": cpu, "us_per_particle_step_wall": 1e6 * wall / particle_steps,
            "us_per_particle_step_cpu": 1e6 * cpu / particle_steps,
            "load_average_before": load_before, "load_average_after": os.getloadavg()[0]}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=100, help="steps timed per case (100)")
    parser.add_argument("--label", default="", help="a name for the code measured")
    parser.add_argument("--only", nargs="*", help="case names (default: every case)")
    parser.add_argument("--out", help="write the record here (JSON)")
    args = parser.parse_args()
    record = {"label": args.label, "numba_threads": numba.get_num_threads(),
              "machine": f"{platform.machine()}, {os.cpu_count()} cores", "cases": {}}
    for name, (scene, overrides) in CASES.items():
        if args.only and name not in args.only:
            continue
        record["cases"][name] = row = measure(scene, overrides, args.steps)
        print(f"{name}: {row['particles']} particles, {row['steps']} steps, "
              f"{row['us_per_particle_step_cpu']:.2f} us CPU / "
              f"{row['us_per_particle_step_wall']:.2f} us wall per particle-step (load "
              f"{row['load_average_before']:.1f} -> {row['load_average_after']:.1f})", flush=True)
    if args.out:
        with open(args.out, "w") as f:
            json.dump(record, f, indent=1)


if __name__ == "__main__":
    main()
