"""spf and SWIFT side by side on the same particles, judged by the same exact solutions.

    python benchmarks/swift_side_by_side.py --swift path/to/swift-build/swift \
        --problems sod64 sedov64 --out benchmarks/results/

A developer's tool (issue 11), not part of CI. For each problem it runs ``spf run SCENE`` (which
writes spf's initial state, snapshot_0000.hdf5, and its final state), then SWIFT on that very
snapshot (SWIFT reads spf's GADGET-layout file unchanged), ``--repeats`` times, alternating, and
judges both final snapshots with the scene module's own ``metrics`` (comparisons/scenes/sod.py,
sedov.py). It prints and writes, per code: wall time and CPU time of the whole process (os.times
of the child), particle updates (spf: steps x N with its global step; SWIFT: the Updates column
of its timesteps.txt, its initialising step 0 left out as spf's initial force pass is), the
errors, the ratios spf / SWIFT, and the load average (as ``uptime`` prints it) before and after
each run with the machine's core count. The machine may be shared: the minimum over the repeats
is the reported time, and the load beside it says how much to trust it.

SWIFT settings that make its time step equal to spf's (reference/peers/README.md): the
Courant condition dt = 2 CFL gamma_K h_SWIFT / v_sig with CFL = 0.075 equals spf's
0.3 (2 h_spf) / v_sig, since gamma_K h_SWIFT is the kernel support 2 h_spf; otherwise each code
keeps its own scheme (SWIFT minimal: 48 neighbours, eta = 1.2348, Monaghan viscosity alpha 0.8,
beta 3 with the Balsara switch; spf: its scene defaults), ``--hydro --threads=T`` and
``--limiter`` for Sedov (Saitoh & Makino 2009). spf gets NUMBA_NUM_THREADS = T.

SWIFT build used for the committed results: see benchmarks/results/side_by_side.md (from the
snapshot's Code group: version, configure options, compiler and CFLAGS).
"""

import argparse
import dataclasses
import json
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path
from types import SimpleNamespace

import h5py
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from reference import sedov as sedov_reference  # noqa: E402
from comparisons.common.jsonio import write_atomic, write_json  # noqa: E402
from comparisons.harness.registry import get_scene  # noqa: E402
from comparisons.harness.runner import resolve_params  # noqa: E402
from spf.particles import Particles  # noqa: E402

# problem -> (scene, resolution); SWIFT's own examples run Sod at 64 and 128, Sedov at 64^3.
PROBLEMS = {"sod32": ("sod", 32), "sod64": ("sod", 64), "sod128": ("sod", 128),
            "sedov32": ("sedov", 32), "sedov64": ("sedov", 64)}
# reference/peers/README.md: SWIFT's CFL 0.075 (its definition) = spf's 0.3 x (2h) / v_sig.
SWIFT_CFL = 0.075
SWIFT_ETA = 1.2348  # 48 neighbours with the cubic spline (SWIFT's own default)
SWIFT_ALPHA = 0.8  # SWIFT minimal's Monaghan viscosity (its default); beta = 3 is built in
# The first h guess SWIFT scales the file's h by; it solves h itself before the first step.
SWIFT_H_SCALING = 1.0667
# SWIFT's own examples: dt_min small enough never to bind (SodShock_3D, SedovBlast_3D).
SWIFT_DT = {"sod": (1e-7, 1e-2), "sedov": (1e-9, 1e-2)}
SWIFT_FLAGS = {"sod": ["--hydro"], "sedov": ["--hydro", "--limiter"]}

# Issue 11's targets for spf against SWIFT (other problems are measured, with no target).
TARGET_CPU_RATIO = {"sod64": 1.0, "sod128": 1.0, "sedov64": 1.5}
TARGET_ENERGY_CHANGE = 1e-3  # Sedov: |Delta E / E| <= 1e-3
# "Same shock radius": the radius is the centre of a 0.01-wide radial bin (sedov.BIN_WIDTH), so
# two codes agree when their peaks sit in the same bin or the next.
SAME_RADIUS_BINS = 1


def load_average():
    """(1, 5, 15)-minute load averages, the numbers ``uptime`` prints."""
    return tuple(round(x, 2) for x in os.getloadavg())


def timed_process(command, cwd, env, log_path):
    """Run command; wall time, CPU time of the child (user + system, all its threads), loads."""
    load_before = load_average()
    before = os.times()
    start = time.perf_counter()
    with open(log_path, "w") as log:
        completed = subprocess.run(command, cwd=cwd, env=env, stdout=log, stderr=subprocess.STDOUT)
    wall = time.perf_counter() - start
    after = os.times()
    cpu = (after.children_user - before.children_user
           + after.children_system - before.children_system)
    return {"returncode": completed.returncode, "wall_s": wall, "cpu_s": cpu,
            "load_before": load_before, "load_after": load_average(),
            "command": " ".join(map(str, command))}


def read_snapshot_any(path):
    """Particles and time from an spf (GADGET singular names) or SWIFT (plural) snapshot.

    A small adapter until the general peer reader exists: SWIFT writes Densities,
    InternalEnergies, Pressures, SmoothingLengths, and its h is the kernel support over
    gamma_K ('Kernel gamma' in HydroScheme, 1.825742 for the cubic spline), while spf's h is
    half the support; the returned smoothing lengths are in spf's convention.
    """
    with h5py.File(path, "r") as f:
        gas = f["PartType0"]
        time_ = float(np.ravel(f["Header"].attrs["Time"])[0])
        if "Densities" in gas:
            gamma_k = float(np.ravel(f["HydroScheme"].attrs["Kernel gamma"])[0])
            names = ("InternalEnergies", "SmoothingLengths", "Densities", "Pressures")
            h_factor = 0.5 * gamma_k
        else:
            names = ("InternalEnergy", "SmoothingLength", "Density", "Pressure")
            h_factor = 1.0
        u, h, rho, pressure = (gas[name][...].astype(np.float64) for name in names)
        particles = Particles(gas["Coordinates"][...], gas["Velocities"][...],
                              gas["Masses"][...], u, h * h_factor, rho, pressure,
                              ids=gas["ParticleIDs"][...].astype(np.int64))
    return particles, time_


def total_energy(particles):
    """(kinetic, thermal) = (sum m v^2 / 2, sum m u)."""
    v2 = np.einsum("ij,ij->i", particles.velocity, particles.velocity)
    return 0.5 * float(np.sum(particles.mass * v2)), float(np.sum(particles.mass
                                                                   * particles.internal_energy))


def judge(scene, p, initial_path, final_path):
    """The scene's own metric rows for a final snapshot, plus the signed total energy change."""
    initial, _ = read_snapshot_any(initial_path)
    final, t = read_snapshot_any(final_path)
    energies = np.array([total_energy(initial), total_energy(final)])
    result = SimpleNamespace(particles=final, time=t, records={
        "conservation": {"kinetic": energies[:, 0], "thermal": energies[:, 1]}})
    rows = {c.check: c.measured for c in scene.metrics(result, p)}
    e0, e1 = energies.sum(axis=1)
    rows["total energy change (signed)"] = (e1 - e0) / e0
    return t, rows


def swift_parameters(scene_name, p, periodic):
    dt_min, dt_max = SWIFT_DT[scene_name]
    units = {k: 1 for k in ("UnitMass_in_cgs", "UnitLength_in_cgs", "UnitVelocity_in_cgs",
                            "UnitCurrent_in_cgs", "UnitTemp_in_cgs")}
    return {
        "InternalUnitSystem": units,
        "TimeIntegration": {"time_begin": 0.0, "time_end": p.t_end, "dt_min": dt_min,
                            "dt_max": dt_max},
        "Snapshots": {"basename": "swift", "time_first": 0.0, "delta_time": p.t_end,
                      "compression": 0},
        "Statistics": {"delta_time": p.t_end},
        "Restarts": {"enable": 0},
        "SPH": {"resolution_eta": SWIFT_ETA, "CFL_condition": SWIFT_CFL,
                "viscosity_alpha": SWIFT_ALPHA},
        "InitialConditions": {"file_name": "./ic.hdf5", "periodic": int(periodic),
                              "smoothing_length_scaling": SWIFT_H_SCALING},
    }


def write_yaml(path, sections):
    lines = []
    for section, values in sections.items():
        lines.append(f"{section}:")
        lines += [f"  {key}: {value}"
                  for key, value in values.items()]
    Path(path).write_text("\n".join(lines) + "\n")


def swift_timesteps(path):
    """(steps, particle updates) from SWIFT's timesteps.txt, without the initialising step 0."""
    rows = np.loadtxt(path, comments="#", ndmin=2)
    stepping = rows[rows[:, 0] >= 1]
    return int(len(stepping)), int(stepping[:, 7].sum())


def swift_build(snapshot):
    with h5py.File(snapshot, "r") as f:
        code = f["Code"].attrs
        return {k: (code[k].decode() if isinstance(code[k], bytes) else str(code[k])).strip("'")
                for k in ("Code Version", "Git Revision", "Configuration options",
                          "Compiler Name", "Compiler Version", "CFLAGS") if k in code}


def run_spf(scene_name, resolution, work, threads, sets=()):
    env = dict(os.environ, NUMBA_NUM_THREADS=str(threads))
    out = work / "spf"
    shutil.rmtree(out, ignore_errors=True)
    command = [sys.executable, "-m", "comparisons.harness.cli", "run", scene_name,
               "--set", f"resolution={resolution}", "--out", str(out)]
    for key, value in sets:
        command += ["--set", f"{key}={value}"]
    record = timed_process(command, Path(__file__).resolve().parent.parent, env,
                           work / "spf.log")
    if record["returncode"] not in (0, 1):  # 1: some check failed, the run itself finished
        raise RuntimeError(f"spf failed ({record['returncode']}); see {work / 'spf.log'}")
    summary = json.loads((out / "metrics.json").read_text())
    snapshots = sorted(out.glob("snapshot_*.hdf5"))
    record.update(steps=summary["steps"], n_particles=summary["n_particles"],
                  particle_updates=summary.get("particle_updates")
                  or summary["steps"] * summary["n_particles"],
                  time_stepping=summary.get("time_stepping", "global"),
                  loop_wall_s=summary["wall_s"], git_revision=summary["git_revision"],
                  initial=str(snapshots[0]), final=str(snapshots[-1]))
    return record


def run_swift(swift, scene_name, p, ic, work, threads):
    out = work / "swift"
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir(parents=True)
    shutil.copy(ic, out / "ic.hdf5")
    with h5py.File(ic, "r") as f:
        periodic = bool(np.ravel(f["Header"].attrs["Periodic"])[0])
    write_yaml(out / "params.yml", swift_parameters(scene_name, p, periodic))
    command = [str(swift), *SWIFT_FLAGS[scene_name], f"--threads={threads}", "params.yml"]
    record = timed_process(command, out, dict(os.environ), work / "swift.log")
    if record["returncode"] != 0:
        raise RuntimeError(f"SWIFT failed ({record['returncode']}); see {work / 'swift.log'}")
    steps, updates = swift_timesteps(out / "timesteps.txt")
    final = sorted(out.glob("swift_*.hdf5"))[-1]
    record.update(steps=steps, particle_updates=updates, initial=str(out / "ic.hdf5"),
                  final=str(final), build=swift_build(final))
    return record


# Warm-up runs: the smallest case of each scene for a few steps, so that numba's cache is compiled
# or loaded and the scene's glass is relaxed and cached before anything is timed.
WARM_UP = {"sod": ("resolution=32", "t_end=0.002"), "sedov": ("resolution=16", "t_end=0.0005")}


def warm_up(scenes, work, threads):
    env = dict(os.environ, NUMBA_NUM_THREADS=str(threads))
    work.mkdir(parents=True, exist_ok=True)
    for scene_name in scenes:
        sets = [arg for setting in WARM_UP[scene_name] for arg in ("--set", setting)]
        command = [sys.executable, "-m", "comparisons.harness.cli", "run", scene_name, *sets,
                   "--out", str(work / f"warm_up_{scene_name}")]
        record = timed_process(command, Path(__file__).resolve().parent.parent, env,
                               work / f"warm_up_{scene_name}.log")
        print(f"warm-up {scene_name} (untimed): {record['wall_s']:.1f} s", flush=True)


def _map_strings(value, function):
    """The JSON-like value with ``function`` applied to every string in it."""
    if isinstance(value, str):
        return function(value)
    if isinstance(value, dict):
        return {k: _map_strings(v, function) for k, v in value.items()}
    if isinstance(value, list):
        return [_map_strings(v, function) for v in value]
    return value


def portable(value, replacements):
    """The record with this machine's paths replaced by names (WORK, SWIFT_BUILD, python), so a
    committed result holds no machine paths."""
    def replace(text):
        for old, new in replacements:
            text = text.replace(old, new)
        return text

    return _map_strings(value, replace)


# Machine paths in records written before portable() existed, as patterns
PATTERNS = ((r"/\S*/bin/python[0-9.]*", "python"), (r"/\S*/tmp-swift/work", "WORK"),
            (r"/\S*/swift-build", "SWIFT_BUILD"))


def _scrub(value):
    """Machine paths of an old record (any python, work and swift-build folders) as names."""
    def scrub(text):
        for pattern, name in PATTERNS:
            text = re.sub(pattern, name, text)
        return text

    return _map_strings(value, scrub)


def side_by_side(problem, swift, work, repeats, threads, sets=()):
    scene_name, resolution = PROBLEMS[problem]
    scene = get_scene(scene_name)
    p = resolve_params(scene, {"resolution": resolution, **dict(sets)})
    runs = {"spf": [], "swift": []}
    for repeat in range(repeats):
        folder = work / problem / f"repeat{repeat}"
        folder.mkdir(parents=True, exist_ok=True)
        spf_run = run_spf(scene_name, resolution, folder, threads, sets)
        swift_run = run_swift(swift, scene_name, p, spf_run["initial"], folder, threads)
        for code, run in (("spf", spf_run), ("swift", swift_run)):
            run["time"], run["errors"] = judge(scene, p, spf_run["initial"], run["final"])
            runs[code].append(run)
            print(f"  {problem} repeat {repeat} {code}: wall {run['wall_s']:.1f} s, CPU "
                  f"{run['cpu_s']:.1f} s, {run['steps']} steps, load "
                  f"{run['load_before'][0]} -> {run['load_after'][0]}", flush=True)
    return {"problem": problem, "scene": scene_name, "resolution": resolution,
            "spf_sets": dict(sets),
            "n_particles": runs["spf"][0]["n_particles"], "threads": threads,
            "cores": os.cpu_count(), "t_end": p.t_end,
            "spf_parameters": {f.name: getattr(p, f.name) for f in dataclasses.fields(p)},
            "swift_parameters": swift_parameters(scene_name, p, True),
            "swift_flags": SWIFT_FLAGS[scene_name] + [f"--threads={threads}"],
            "swift_build": runs["swift"][0]["build"],
            "spf_revision": runs["spf"][0]["git_revision"],
            "date": time.strftime("%Y-%m-%d %H:%M:%S %Z"),
            "best": {code: best(code_runs) for code, code_runs in runs.items()},
            "runs": runs}


def best(runs):
    """The run with the least CPU time (the least disturbed by other jobs) and the minima."""
    fastest = min(runs, key=lambda r: r["cpu_s"])
    return {"wall_s": min(r["wall_s"] for r in runs), "cpu_s": fastest["cpu_s"],
            "load_at_best": [fastest["load_before"], fastest["load_after"]],
            "steps": fastest["steps"], "particle_updates": fastest["particle_updates"],
            "loop_wall_s": min((r["loop_wall_s"] for r in runs if "loop_wall_s" in r),
                               default=None),
            "errors": fastest["errors"]}


HEADLINE = {"sod": ("L1 density in 0.6 < x < 1.5", "L1 velocity in 0.6 < x < 1.5",
                    "L1 pressure in 0.6 < x < 1.5", "shock position"),
            "sedov": ("shock radius r_peak/R", "peak density", "L1 density in 0.2 < r/R < 1.2",
                      "L1 radial velocity in 0.2 < r/R < 1.2", "L1 pressure in 0.2 < r/R < 1.2",
                      "total energy change (signed)")}


def headline_errors(record, code):
    errors = record["best"][code]["errors"]
    out = {}
    for name in HEADLINE[record["scene"]]:
        # the scene's row names may carry a suffix ("... vs SWIFT at 64") or a "binned" prefix
        matches = [k for k in errors if k == name or k.startswith(name)
                   or (k.startswith("binned " + name) and ":" not in k)]
        out[name] = errors[matches[0]] if matches else float("nan")
    return out


def targets(record):
    """Issue 11's targets, judged from the record: (met, sentence)."""
    s, w = record["best"]["spf"], record["best"]["swift"]
    ratio = s["cpu_s"] / w["cpu_s"]
    limit = TARGET_CPU_RATIO.get(record["problem"], float("nan"))
    spf_e, swift_e = headline_errors(record, "spf"), headline_errors(record, "swift")
    if record["scene"] == "sod":
        fields = HEADLINE["sod"][:3]
        spf_sum, swift_sum = sum(spf_e[f] for f in fields), sum(swift_e[f] for f in fields)
        accuracy = spf_sum <= swift_sum
        text = (f"summed L1 spf {spf_sum:.4f} vs SWIFT {swift_sum:.4f} "
                f"({'no worse' if accuracy else 'worse'})")
    else:
        scene = get_scene("sedov")
        radius_bin = scene.BIN_WIDTH / sedov_reference.shock_radius(
            scene.ENERGY, scene.DENSITY, record["t_end"], scene.GAMMA)
        same_radius = (abs(spf_e["shock radius r_peak/R"] - swift_e["shock radius r_peak/R"])
                       <= SAME_RADIUS_BINS * radius_bin + 1e-9)
        same_peak = spf_e["peak density"] >= swift_e["peak density"]
        energy_ok = abs(spf_e["total energy change (signed)"]) <= TARGET_ENERGY_CHANGE
        accuracy = same_radius and same_peak and energy_ok
        text = (f"shock radius r/R spf {spf_e['shock radius r_peak/R']:.3f} vs SWIFT "
                f"{swift_e['shock radius r_peak/R']:.3f} ({'same' if same_radius else 'differs'}"
                f" within {SAME_RADIUS_BINS} bin); peak density {spf_e['peak density']:.3f} vs "
                f"{swift_e['peak density']:.3f} ({'no lower' if same_peak else 'lower'}); "
                f"spf energy change {spf_e['total energy change (signed)']:+.2e} "
                f"({'within' if energy_ok else 'beyond'} {TARGET_ENERGY_CHANGE:g})")
    met = ratio <= limit and accuracy
    verdict = "MET" if met else "MISSED"
    # CPU ratio = (particle updates ratio) x (CPU per update ratio): which of the two limits it.
    updates = s["particle_updates"] / w["particle_updates"]
    individual = (record.get("spf_sets") or {}).get("time_stepping") == "individual"
    per_update = ratio / updates
    target = (f"Target CPU spf/SWIFT <= {limit:g} at no worse accuracy: {verdict}"
              if record["problem"] in TARGET_CPU_RATIO else "No issue-11 target at this size")
    if ratio > 1.0:
        target += (". What limits it most: " + (
            "the number of particle updates (spf's steps against SWIFT's time bins)"
            if updates > per_update else "the CPU time per particle update"))
    return met, (f"{target}. CPU ratio "
                 f"{ratio:.2f}" + (f" ({ratio / limit:.2f}x over)" if ratio > limit else "")
                 + f" = {updates:.2f} (particle updates: spf {s['steps']} "
                 f"{'substeps of its time bins' if individual else 'global steps'}, SWIFT "
                 f"{w['steps']} steps of its time bins) x {per_update:.2f} (CPU per particle "
                 f"update); {text}.")


def markdown(records):
    lines = ["# spf and SWIFT side by side (benchmarks/swift_side_by_side.py)", "",
             "Generated by the script from the JSON files beside this one. Both codes run on the "
             "same particles (spf's snapshot_0000.hdf5) and are judged by the same scene metrics. "
             "Times are the minimum over the repeats, on a shared machine: the load average "
             "(1/5/15 min, as uptime prints it) before and after the fastest run is given beside "
             "each number, and numbers taken under a load above the core count are slowed by "
             "other jobs (the ratio suffers less than either time). spf's revision is given per "
             "problem; rerun the script to update a problem.", "",
             "| problem | N | CPU spf / SWIFT | = particle updates | x CPU per update | "
             "target |", "|---|---|---|---|---|---|"]
    for record in records:
        s, w = record["best"]["spf"], record["best"]["swift"]
        ratio = s["cpu_s"] / w["cpu_s"]
        updates = s["particle_updates"] / w["particle_updates"]
        met, _ = targets(record)
        target = (("met" if met else "missed") + f" (<= {TARGET_CPU_RATIO[record['problem']]:g})"
                  if record["problem"] in TARGET_CPU_RATIO else "-")
        lines.append(f"| {_label(record)} | {record['n_particles']:,} | {ratio:.2f} | "
                     f"{updates:.2f} | {ratio / updates:.2f} | {target} |")
    lines.append("")
    for record in records:
        s, w = record["best"]["spf"], record["best"]["swift"]
        build = record["swift_build"]
        lines += [f"## {_label(record)}: {record['scene']}, resolution {record['resolution']}"
                  f" ({record['n_particles']:,} particles, t = {record['t_end']:g})", "",
                  f"{record['date']}; {record['cores']} cores, {record['threads']} threads each; "
                  f"spf {record['spf_revision']}; SWIFT {build.get('Code Version', '?')} "
                  f"({build.get('Configuration options', '?')}, {build.get('Compiler Name', '')} "
                  f"{build.get('Compiler Version', '')}, CFLAGS {build.get('CFLAGS', '?')}), "
                  f"flags {' '.join(record['swift_flags'])}; "
                  f"{len(record['runs']['spf'])} repeats.", "",
                  "| | spf | SWIFT | spf / SWIFT |", "|---|---|---|---|"]
        rows = [("wall time [s]", "wall_s", ".1f"), ("CPU time [s]", "cpu_s", ".1f"),
                ("steps", "steps", "d"), ("particle updates", "particle_updates", ",d")]
        for label, key, fmt in rows:
            lines.append(f"| {label} | {s[key]:{fmt}} | {w[key]:{fmt}} | {s[key] / w[key]:.2f} |")
        for label, code in (("updates per CPU-second", None),):
            a, b = s["particle_updates"] / s["cpu_s"], w["particle_updates"] / w["cpu_s"]
            lines.append(f"| {label} | {a:.3g} | {b:.3g} | {a / b:.2f} |")
        lines.append(f"| load before -> after (fastest run) | {_load(s)} | {_load(w)} | |")
        spf_e, swift_e = headline_errors(record, "spf"), headline_errors(record, "swift")
        for name in HEADLINE[record["scene"]]:
            a, b = spf_e[name], swift_e[name]
            lines.append(f"| {name} | {a:.4g} | {b:.4g} | {a / b:.2f} |")
        if s.get("loop_wall_s"):
            lines += ["", f"spf's step loop alone (no Python start-up, numba cache loading or "
                          f"initial conditions): {s['loop_wall_s']:.1f} s wall."]
        lines += ["", targets(record)[1], ""]
    return "\n".join(lines) + "\n"


def _label(record):
    """The problem, with spf's settings when a record has any (sedov64 time_stepping=individual)."""
    sets = record.get("spf_sets") or {}
    return " ".join([record["problem"], *(f"{k}={v}" for k, v in sets.items())])


def _load(best_run):
    before, after = best_run["load_at_best"]
    return " -> ".join("/".join(f"{x:.2f}" for x in load) for load in (before, after))


def _problem_order(path):
    name = path.stem.removeprefix("side_by_side_").split("_", 1)[0]
    return (list(PROBLEMS).index(name) if name in PROBLEMS else len(PROBLEMS), path.stem)


def record_name(problem, sets):
    """side_by_side_PROBLEM[_KEY-VALUE...]: a record per problem and spf setting."""
    return "_".join([f"side_by_side_{problem}", *(f"{k}-{v}" for k, v in sets)])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--swift", type=Path, help="the SWIFT binary (e.g. swift-build/swift)")
    parser.add_argument("--problems", nargs="+", choices=list(PROBLEMS), default=["sod64"])
    parser.add_argument("--out", type=Path, default=Path("benchmarks/results"),
                        help="where side_by_side_PROBLEM.json and side_by_side.md go")
    parser.add_argument("--work", type=Path, default=Path("/tmp/spf_swift_side_by_side"),
                        help="scratch folder for the runs (snapshots are large)")
    parser.add_argument("--repeats", type=int, default=2, help="runs per code (minimum kept)")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="a parameter of spf's runs (e.g. time_stepping=individual); the "
                             "record is named after it")
    parser.add_argument("--markdown-only", action="store_true",
                        help="run nothing: rewrite side_by_side.md from the JSON files in --out")
    args = parser.parse_args(argv)
    if args.markdown_only:
        args.problems = []
    elif args.swift is None or not args.swift.is_file():
        parser.error(f"--swift {args.swift}: give the path of a SWIFT binary")
    print(f"{os.cpu_count()} cores; load average {load_average()}", flush=True)
    if args.problems:
        warm_up(sorted({PROBLEMS[q][0] for q in args.problems}), args.work.resolve(), args.threads)
    sets = []
    for text in args.set:
        key, equals, value = text.partition("=")
        if not equals or not key:
            parser.error(f"--set {text!r}: expected KEY=VALUE")
        sets.append((key, value))
    for problem in args.problems:
        record = side_by_side(problem, args.swift.resolve(), args.work.resolve(), args.repeats,
                              args.threads, sets)
        record = portable(record, ((str(args.work.resolve()), "WORK"),
                                   (str(args.swift.resolve().parent), "SWIFT_BUILD"),
                                   (sys.executable, "python")))
        write_json(args.out / f"{record_name(problem, sets)}.json", record)
        print(markdown([record]), flush=True)
    records = []
    for path in sorted(args.out.glob("side_by_side_*.json"), key=_problem_order):
        record = json.loads(path.read_text())
        if _scrub(record) != record:  # an older record's machine paths
            record = _scrub(record)
            write_json(path, record)
        records.append(record)
    write_atomic(args.out / "side_by_side.md", markdown(records))
    print(f"wrote {args.out / 'side_by_side.md'}")


if __name__ == "__main__":
    main()
