"""How much could individual (power-of-two) time steps save in a drag scene?

    python benchmarks/drag_step_bins.py CASE [--steps N] [--set KEY=VALUE ...]

Runs CASE (one of benchmarks/drag_speed.py's cases) with the global step for N steps and, at
each step, takes every particle's own limit dt_i (Courant h_i / v_sig,i and each force term's
acceleration limit; the energy limit left out), its bin b_i = floor(log2(dt_i / dt_global))
capped at MAX_BIN, and the particle updates a binned run would make per global step,
sum_i 2^-b_i, against N: the most individual steps could save before their own costs
(benchmarks/results/drag_time_stepping.md measures what they do save). Prints the bins' median
populations and N / binned updates over the second half of the steps (the first half's beside).
"""

import argparse
import ast
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import drag_speed  # noqa: E402

import spf.integrator as integrator  # noqa: E402
from comparisons.common.engine_options import step_options  # noqa: E402
from comparisons.harness.runner import resolve_params  # noqa: E402

MAX_BIN = 6  # 64 x the global step: beyond any particle's limit in the drag scenes


def particle_bins(state, forces, acceleration_factor, dt):
    """Each particle's bin against the global step dt (see the module docstring)."""
    p = state.particles
    a = np.sqrt(np.einsum("ij,ij->i", state.acceleration, state.acceleration))
    limit = np.full(p.n, np.inf)
    with np.errstate(divide="ignore"):
        for term in forces:
            if term.name == "hydro":
                limit = np.minimum(limit, term.spec.courant * p.smoothing_length
                                   / state.per_particle["signal_speed"])
            limit = np.minimum(limit, acceleration_factor * np.sqrt(term.length_scale(state) / a))
    return np.clip(np.floor(np.log2(limit / dt)), 0, MAX_BIN).astype(int)


def measure(case, steps, overrides):
    """[(bin populations, N / binned updates)] per step of the case."""
    scene, base = drag_speed.CASES[case]
    p = resolve_params(scene, {**base, **overrides})
    particles, box, _ = scene.initial_conditions(p)
    timestep = integrator._timestep
    out = []

    def recording(state, forces, acceleration_factor, dt_max, t_end):
        dt, limiter = timestep(state, forces, acceleration_factor, dt_max, t_end)
        bins = particle_bins(state, forces, acceleration_factor, dt)
        out.append((np.bincount(bins, minlength=MAX_BIN + 1),
                    bins.size / float(np.sum(2.0 ** -bins))))
        return dt, limiter

    integrator._timestep = recording  # the integrator's step choice, observed, not changed
    try:
        integrator.run(particles, box, scene.physics(p), p.t_end, n_steps=steps, progress=False,
                       **step_options(p))
    finally:
        integrator._timestep = timestep
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("case", choices=sorted(drag_speed.CASES))
    parser.add_argument("--steps", type=int, default=300, help="global steps (300)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="a scene parameter (Python literal), e.g. medium_self_gravity=False")
    args = parser.parse_args()
    overrides = {k: ast.literal_eval(v) for k, v in (s.split("=", 1) for s in args.set)}
    out = measure(args.case, args.steps, overrides)
    half = len(out) // 2
    populations = np.median([o[0] for o in out[half:]], axis=0).astype(int)
    gain = [o[1] for o in out]
    print(f"{args.case} {overrides or ''}: {len(out)} steps; particles in bins 0..{MAX_BIN} "
          f"(median, second half): {populations.tolist()}; N / binned updates per step: "
          f"{np.median(gain[half:]):.2f} (first half {np.median(gain[:half]):.2f})")


if __name__ == "__main__":
    main()
