"""SWIFT on the drag suite's decelerating clump, from spf's own initial files (issue 25).

    python benchmarks/swift_drag.py --swift-minimal /work/swift-build/minimal/swift \
        --swift-sphenix /work/swift-build/sphenix/swift --out /work/swiftdrag-runs \
        --cases "M=1/3 x1" "M=1 x1" "M=2 x1" "M=1/3 x1 T=1e+07" "M=1 x1 T=1e+08" \
        "M=2 x1 T=1e+08" --threads 1 --nice 10

A developer's tool, not part of CI (CI does not build SWIFT). For each case of
comparisons.drag.cases.decelerating_full_cases it writes spf's initial file exactly as ``spf run
drag_decelerating`` writes snapshot_0000.hdf5 (the scene's initial_conditions and the runner's
write_snapshot, with the resolved parameters and the code's provenance), a SWIFT parameter file
(``swift_parameters``: every setting with its reason), and runs SWIFT on it with
``--hydro --self-gravity``; the snapshots land beside it for ``spf score --scene
drag_decelerating`` (comparisons.harness.score_drag). It records the wall and CPU time of each
run and the time-bin populations of SWIFT's timesteps.txt (``bin_populations``).

What sets SWIFT's step here (measured, issue 25 step 1; benchmarks/results/swift_drag.md): the
Courant condition alone. SWIFT's internal time unit with Mpc and km/s is 3.086e19 s = 977.8 Gyr,
so a step of 2e-5 units is 19.6 Myr (not ~20 kyr); the hot medium sits at 4.7-9.4e-6 units
(v_sig ~ 2 c_s at h_hot) and the clump at 2.3e-6 (h at the 36 kpc floor, v_sig ~ c_hot plus the
inflow), the same global step as spf's.
"""

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from comparisons.drag import cases as drag_cases  # noqa: E402
from comparisons.drag import setup as drag_setup  # noqa: E402
from comparisons.harness.registry import get_scene  # noqa: E402
from comparisons.harness.runner import code_info, params_dict, resolve_params  # noqa: E402
from spf.gravity.softening import SPLINE_CONVENTIONS  # noqa: E402
from spf.snapshot import write_snapshot  # noqa: E402

SCENE = "drag_decelerating"
DEFAULT_CASE = "M=1/3 x1"  # the paper's remora and shell model
SCHEMES = ("minimal", "sphenix")
# SWIFT's cubic spline: kernel support H = gamma_K h_SWIFT (Dehnen & Aly 2012 Table 1, 3D).
SWIFT_KERNEL_GAMMA = 1.825742
# SWIFT's Wendland-C2 gravity softening has support 3 eps_Plummer (src/kernel_gravity.h);
# its h_min = h_min_ratio x 3 eps / gamma_K (src/hydro_properties.c), so the support floor is
# h_min_ratio x 3 eps.
SWIFT_SOFTENING_SUPPORT_PER_EPS = 3.0
# SWIFT's CFL: dt = 2 CFL gamma_K h_SWIFT / v_sig = 2 CFL H / v_sig; spf's: courant h / v_sig
# = (courant / 2) H / v_sig (spf.terms.HydroTerm), so CFL = courant / 4 (0.075 for 0.3).
CFL_PER_COURANT = 0.25
# SWIFT's Gadget-2 type-0 gravity criterion dt = (2 eta eps / |a|)^(1/2): its default.
SWIFT_GRAVITY_ETA = 0.025
SNAPSHOT_INTERVALS = 100  # snapshots at t_end k/100: spf's neighbourhood cadence (DragParams)
DT_MAX = 1e-4  # internal units (97.8 Myr): never binding (the longest bin measured is 9.4e-6)
DT_MIN = 1e-12  # never binding: SWIFT stops with an error below it


def case_parameters(case):
    """The scene's resolved Params of one case of the full tier."""
    scene = get_scene(SCENE)
    full = drag_cases.decelerating_full_cases(scene.Params)
    if case not in full:
        raise SystemExit(f"no case {case!r} in drag_decelerating's full tier; cases: "
                         + ", ".join(full))
    return scene, resolve_params(scene, full[case])


def write_initial(case, path):
    """spf's snapshot_0000.hdf5 of the case, as the runner writes it (comparisons.harness
    .runner._run): the scene's initial_conditions, its parameters and provenance."""
    scene, p = case_parameters(case)
    particles, box, units = scene.initial_conditions(p)
    write_snapshot(path, particles, box, 0.0, units=units, parameters=params_dict(p),
                   code=code_info(scene.physics(p), scene))
    return p


def swift_eta(n_sph):
    """SWIFT's resolution_eta for n_sph neighbours inside the support: N = (4 pi/3)(gamma_K
    eta)^3 (SWIFT's definition, src/hydro_properties.c)."""
    return (n_sph / (4.0 * np.pi / 3.0)) ** (1.0 / 3.0) / SWIFT_KERNEL_GAMMA


def swift_parameters(p, scheme, initial_file="ic.hdf5"):
    """SWIFT's parameter file (YAML text) for the run of ``p``, every choice with its reason."""
    units = drag_setup.UNITS
    eps_mpc = p.softening_kpc * drag_setup.KPC  # spf: eps Plummer-equivalent (gadget spline)
    h_min_support = 2.0 * p.h_min_kpc * drag_setup.KPC  # spf's h_min is half the support
    h_min_ratio = h_min_support / (SWIFT_SOFTENING_SUPPORT_PER_EPS * eps_mpc)
    viscosity = ("  viscosity_alpha: %.3f  # spf's and the paper's alpha (minimal: Monaghan "
                 "viscosity, beta = 3 and the Balsara switch built in)\n" % p.alpha
                 if scheme == "minimal" else
                 "  # SPHENIX: its own variable viscosity and conduction (defaults, "
                 "Borrow et al. 2022)\n")
    return f"""# SWIFT on spf's drag_decelerating initial file (benchmarks/swift_drag.py; issue 25)
InternalUnitSystem:  # spf's drag units (comparisons.drag.setup.UNITS): Mpc, 1e10 Msun, km/s;
  # time unit 3.0857e19 s = 977.8 Gyr
  UnitMass_in_cgs: {units.mass_g!r}
  UnitLength_in_cgs: {units.length_cm!r}
  UnitVelocity_in_cgs: {units.velocity_cm_s!r}
  UnitCurrent_in_cgs: 1
  UnitTemp_in_cgs: 1
TimeIntegration:
  time_begin: 0.
  time_end: {p.t_end!r}  # spf's t_end = travel_mpc / velocity_kms
  dt_min: {DT_MIN:g}  # never binding
  dt_max: {DT_MAX:g}  # never binding (97.8 Myr)
Gravity:  # the paper's periodic gravity: SWIFT's FMM tree + PM mesh (spf: P3M, 32^3 mesh)
  MAC: adaptive
  epsilon_fmm: 0.001
  theta_cr: 0.7
  eta: {SWIFT_GRAVITY_ETA:g}  # SWIFT's default Gadget-2 criterion (never binding, measured)
  # Plummer-equivalent softening = spf's eps = {p.softening_kpc:g} kpc (spf's spline has
  # support {SPLINE_CONVENTIONS['gadget']:g} eps, SWIFT's Wendland C2 3 eps; both give
  # -G m/eps at r = 0)
  max_physical_baryon_softening: {eps_mpc!r}
  comoving_baryon_softening: {eps_mpc!r}
  max_physical_DM_softening: {eps_mpc!r}
  comoving_DM_softening: {eps_mpc!r}
  mesh_side_length: 32
Snapshots:
  basename: drag
  time_first: 0.
  delta_time: {p.t_end / SNAPSHOT_INTERVALS!r}  # spf's neighbourhood cadence, t_end/100
Statistics:
  time_first: 0.
  delta_time: {p.t_end / SNAPSHOT_INTERVALS!r}
SPH:
  # {p.n_sph} neighbours in the support, as spf and the paper
  resolution_eta: {swift_eta(p.n_sph):.6f}
  CFL_condition: {CFL_PER_COURANT * p.courant:g}  # = spf's courant {p.courant:g} (h/v_sig)
  # h floor: support {h_min_support * 1e3:g} kpc = spf's 2 h_min ({p.h_min_kpc:g} kpc)
  h_min_ratio: {h_min_ratio!r}
  minimal_temperature: 0
  H_mass_fraction: 0.752
{viscosity}InitialConditions:
  file_name: ./{initial_file}
  periodic: 1
  # spf's h is half the support; SWIFT's is support / gamma_K: a first guess only (SWIFT
  # solves h for the neighbour number before the first step)
  smoothing_length_scaling: {2.0 / SWIFT_KERNEL_GAMMA:.6f}
Scheduler:
  max_top_level_cells: 8
"""


def bin_populations(timesteps_path, t_end, t_from=0.0):
    """{bin: particles in it} from SWIFT's timesteps.txt: a step whose largest active bin is b
    updates every particle in bins <= b (hierarchical steps), so N(<= b) is that step's update
    count (median over the steps after ``t_from``); bin b has dt = t_end 2^(b - 56)."""
    rows = np.loadtxt(timesteps_path, comments="#", usecols=(0, 1, 5, 6, 7), ndmin=2)
    rows = rows[(rows[:, 0] > 0) & (rows[:, 1] >= t_from)]
    below = {}
    for top in np.unique(rows[:, 3].astype(int)):
        below[int(top)] = int(np.median(rows[rows[:, 3] == top, 4]))
    out, previous = {}, 0
    for b in sorted(below):
        out[b] = (t_end * 2.0 ** (b - 56), below[b] - previous)
        previous = below[b]
    return out, len(rows)


def run_swift(binary, folder, threads, nice):
    """Run SWIFT in ``folder``; (wall s, CPU s of the child, steps)."""
    command = ([] if not nice else ["nice", "-n", str(nice)]) + [
        str(binary), "--hydro", "--self-gravity", f"--threads={threads}", "params.yml"]
    before, start = os.times(), time.perf_counter()
    with open(folder / "swift.log", "w") as log:
        code = subprocess.call(command, cwd=folder, stdout=log, stderr=subprocess.STDOUT)
    wall, after = time.perf_counter() - start, os.times()
    if code != 0:
        raise SystemExit(f"SWIFT exited {code} in {folder} (see swift.log)")
    cpu = (after.children_user - before.children_user) + (after.children_system
                                                          - before.children_system)
    steps = int(np.loadtxt(folder / "timesteps.txt", comments="#", usecols=0, ndmin=1)[-1])
    return wall, cpu, steps


SCHEME_LABELS = {"minimal": "SWIFT minimal", "sphenix": "SWIFT SPHENIX"}


def stated_revision(code, revision):
    """The code record with ``revision`` where the binary recorded none (SWIFT built outside a
    git checkout writes "unknown"), saying where it came from."""
    if not revision or code.get("revision") not in (None, "", "unknown"):
        return code
    return {**code, "revision": revision,
            "revision_source": "--swift-revision: git describe of the source tree the binary "
                               "was built from (the binary recorded none)"}


def reduce_run(folder, case, scheme, destination, swift_revision=None):
    """Score the run's series (spf's initial file first: its GroupIDs name the clump) and store
    the reduced series, SWIFT's used parameters and the run's cost beside it."""
    from comparisons.harness.score_drag import score_drag_series
    from comparisons.harness.score_drag_reduced import write_reduced

    scene = get_scene(SCENE)
    overrides = drag_cases.decelerating_full_cases(scene.Params)[case]
    paths = [folder / "ic.hdf5", *sorted(folder.glob("drag_[0-9][0-9][0-9][0-9].hdf5"))]
    _, p, _, rows, summary, measured = score_drag_series(paths, overrides=overrides,
                                                         code=SCHEME_LABELS[scheme])
    destination.mkdir(parents=True, exist_ok=True)
    stem = folder_name(case)
    cost = dict(line.split(" ", 1) for line in (folder / "cost.txt").read_text().splitlines()
                if line and not line.startswith(("case", "bin")))
    provenance = {"case": case, "scheme": scheme, "snapshots": len(paths) - 1,
                  "swift_parameters": f"{stem}.used_parameters.yml",
                  "cost": {k: float(v) for k, v in cost.items()},
                  "made_by": "benchmarks/swift_drag.py"}
    write_reduced(destination / f"{stem}.hdf5", measured, p,
                  stated_revision(summary["code"], swift_revision), provenance)
    (destination / f"{stem}.used_parameters.yml").write_text(
        (folder / "used_parameters.yml").read_text())
    return rows


def reduce_spf_run(folder, destination):
    """spf's own run (``spf run drag_decelerating --set output_times=...``) scored from its
    snapshots and stored reduced, with the run's in-run rows beside it (the known answer the
    snapshot scorer must give at the run's cadence: tests/test_drag_cross_code.py)."""
    import json

    from comparisons.harness.score_drag import score_drag_series
    from comparisons.harness.score_drag_reduced import write_reduced

    run = json.loads((folder / "metrics.json").read_text())
    overrides = {k: v for k, v in run["parameters"].items() if k != "output_times"}
    paths = sorted(folder.glob("snapshot_[0-9][0-9][0-9][0-9].hdf5"))
    _, p, _, rows, summary, measured = score_drag_series(paths, overrides=overrides)
    destination.mkdir(parents=True, exist_ok=True)
    write_reduced(destination / "M=1_3_x1.hdf5", measured, p, summary["code"],
                  {"snapshots": len(paths), "made_by": "benchmarks/swift_drag.py --reduce-spf"})
    keep = ("remoras", "remoras: window samples", "hot particles captured at the last sample",
            "correlation shell: 1 + xi at the peak", "correlation shell: radius",
            "correlation shell: width", "h_clump", "h_hot", "h_ij")
    (destination / "M=1_3_x1.in_run.json").write_text(json.dumps(
        {"code_hash": run.get("code_hash", ""), "steps": run["steps"],
         "rows": {r["check"]: r["measured"] for r in run["checks"] if r["check"] in keep}},
        indent=1) + "\n")
    return rows


def run_tables(folder, stems=None):
    """Markdown: each stored SWIFT run's cost (its provenance) and its rows as spf's scorer
    gives them (re-judged from the reduced series), one row per run; ``stems`` picks runs."""
    from comparisons.harness.score_drag_reduced import score_reduced

    cost = ["| scheme | run | steps | CPU s | wall s |", "|---|---|---|---|---|"]
    scores = ["| code | run | R_eff [Mpc] | h_clump, h_hot, h_ij [kpc] | R_eff/h_ij | V_end/V_0 "
              "| remoras | remora window samples | captured at last sample |",
              "|---|---|---|---|---|---|---|---|---|"]
    for scheme in SCHEMES:
        for path in sorted((Path(folder) / scheme).glob("*.hdf5")):
            if stems is not None and path.stem not in stems:
                continue
            rows, summary = score_reduced(path)
            c = summary["provenance"]["cost"]
            cost.append(f"| {scheme} | {path.stem} | {c['steps']:.0f} | {c['cpu_s']:.0f} | "
                        f"{c['wall_s']:.0f} |")
            r = {row.check: row for row in rows}
            r_eff = r["R_eff"]  # an info row: its tolerance column holds the fit's error
            h = ", ".join(f"{r[k].measured * 1e3:.1f}" for k in ("h_clump", "h_hot", "h_ij"))
            scores.append(
                f"| {SCHEME_LABELS[scheme]} | {path.stem} | {r_eff.measured:.3f} +- "
                f"{r_eff.tolerance:.3f} | {h} | "
                f"{r_eff.measured / r['h_ij'].measured:.2f} | {r['V_end / V_0'].measured:.3f} | "
                f"{r['remoras'].measured:.0f} | {r['remoras: window samples'].measured:.0f} | "
                f"{r['hot particles captured at the last sample'].measured:.0f} |")
    return "\n".join(cost) + "\n\n" + "\n".join(scores) + "\n"


def folder_name(case):
    return case.replace("/", "_").replace(" ", "_")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--swift-minimal", type=Path, help="SWIFT built --with-hydro=minimal")
    parser.add_argument("--swift-sphenix", type=Path, help="SWIFT built with SPHENIX")
    parser.add_argument("--cases", nargs="+",
                        help="cases of drag_decelerating's full tier (runs: default "
                             f"{DEFAULT_CASE!r}; --tables: every stored run)")
    parser.add_argument("--schemes", nargs="+", default=list(SCHEMES), choices=SCHEMES)
    parser.add_argument("--out", type=Path, help="folder of the runs (required but with --figure)")
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--nice", type=int, default=10, help="nice level (0: none)")
    parser.add_argument("--write-only", action="store_true",
                        help="write the initial and parameter files, run nothing")
    parser.add_argument("--figure", type=Path, metavar="PNG",
                        help="draw comparisons.drag.cross_code.figure from the stored SWIFT "
                             "runs and spf's runs in --spf-runs, then stop")
    parser.add_argument("--spf-runs", type=Path, default=Path("reports/full/drag_decelerating"),
                        help="spf's drag_decelerating run folders (their metrics.json)")
    parser.add_argument("--reduce-spf", type=Path, nargs=2, metavar=("RUN", "DIR"),
                        help="store spf's own run RUN (with snapshots at the neighbourhood "
                             "times) reduced in DIR, with its in-run rows, then stop")
    parser.add_argument("--swift-revision", metavar="REV",
                        help="with --reduce: the SWIFT revision to record where the binary "
                             "recorded none (git -C SWIFT_SOURCE describe --tags --abbrev=8, "
                             "SWIFT's own form)")
    parser.add_argument("--reduce", type=Path, metavar="DIR",
                        help="score each finished run and store its reduced series in "
                             "DIR/SCHEME/ (reference/peers/drag)")
    parser.add_argument("--tables", type=Path, metavar="DIR",
                        help="print each stored run's cost and scored rows in DIR "
                             "(reference/peers/drag) as markdown, then stop; --cases picks runs")
    args = parser.parse_args(argv)
    if args.tables is not None:
        picked = {folder_name(case) for case in args.cases} if args.cases else None
        print(run_tables(args.tables, picked), end="")
        return
    if args.figure is not None:
        import json

        from comparisons.drag import cross_code

        summaries = [json.loads(path.read_text())
                     for path in sorted(args.spf_runs.glob("*/metrics.json"))]
        path = cross_code.figure(summaries, get_scene(SCENE).Params, args.figure.parent)
        if path is not None and Path(path) != args.figure:
            Path(path).replace(args.figure)
        print(f"figure: {args.figure if path else 'nothing to plot'}")
        return
    if args.reduce_spf is not None:
        rows = {r.check: r.measured for r in reduce_spf_run(*args.reduce_spf)}
        print(f"spf run: remoras {rows['remoras']}, shell "
              f"{rows['correlation shell: 1 + xi at the peak']:.4g}")
        return
    if args.out is None:
        parser.error("--out is required (the folder of the runs)")
    binaries = {"minimal": args.swift_minimal, "sphenix": args.swift_sphenix}
    for case in args.cases or [DEFAULT_CASE]:
        for scheme in args.schemes:
            folder = args.out / scheme / folder_name(case)
            if args.reduce is not None:
                rows = {r.check: r for r in reduce_run(folder, case, scheme,
                                                       args.reduce / scheme,
                                                       args.swift_revision)}
                print(f"{scheme} {case}: R_eff/h_ij {rows['R_eff / h_ij vs Table 1'].measured:.3g}"
                      if "R_eff / h_ij vs Table 1" in rows else f"{scheme} {case}: reduced")
                continue
            if (folder / "cost.txt").exists():
                print(f"{scheme} {case}: done already ({folder})")
                continue
            folder.mkdir(parents=True, exist_ok=True)
            p = write_initial(case, folder / "ic.hdf5")
            (folder / "params.yml").write_text(swift_parameters(p, scheme))
            if args.write_only:
                continue
            if binaries[scheme] is None:
                raise SystemExit(f"--swift-{scheme} is needed to run {scheme}")
            wall, cpu, steps = run_swift(binaries[scheme], folder, args.threads, args.nice)
            bins, _ = bin_populations(folder / "timesteps.txt", p.t_end, 0.1 * p.t_end)
            text = (f"case {case}; scheme {scheme}; threads {args.threads}; nice {args.nice}; "
                    f"load {os.getloadavg()[0]:.2f}\nwall_s {wall:.1f}\ncpu_s {cpu:.1f}\n"
                    f"steps {steps}\n" + "".join(
                        f"bin {b} dt {dt:.4e} particles {n}\n" for b, (dt, n) in bins.items()))
            (folder / "cost.txt").write_text(text)
            print(f"{scheme} {case}: {steps} steps, wall {wall:.1f} s, CPU {cpu:.1f} s",
                  flush=True)


if __name__ == "__main__":
    main()
