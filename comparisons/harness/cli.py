"""The ``spf`` command line: list scenes, run one, run the verification report."""

import argparse
import dataclasses
import sys

EXIT_USAGE = 2


def _scenes(args):
    from .registry import get_scene, scene_names

    for name in scene_names():
        scene = get_scene(name)
        print(f"{name}: {scene.DESCRIPTION}")
        for f in dataclasses.fields(scene.Params):
            default = f.default if f.default is not dataclasses.MISSING else f.default_factory()
            print(f"    {f.name} = {default!r}")
    return 0


def _parse_sets(pairs):
    from .runner import SceneError

    overrides = {}
    for pair in pairs or []:
        if "=" not in pair:
            raise SceneError(f"--set expects KEY=VALUE, got {pair!r}")
        key, value = pair.split("=", 1)
        overrides[key.strip()] = value.strip()
    return overrides


def _run(args):
    from pathlib import Path

    from .registry import get_scene
    from .runner import run_scene

    scene = get_scene(args.scene)
    out = Path(args.out) if args.out else Path("runs") / args.scene
    _, checks, summary = run_scene(scene, _parse_sets(args.set), out, ic=args.ic)
    for c in checks:
        if c.judged:
            print(f"{c.status()}  {c.check}: {c.measured:.6g} "
                  f"(expected {c.expected:.6g}, tolerance {c.tolerance:.6g} {c.units})")
        else:
            print(f"INFO  {c.check}: {c.measured:.6g} {c.units}"
                  + (f" (+- {c.tolerance:.3g})" if c.tolerance == c.tolerance else ""))
    print(f"{summary['steps']} steps, {summary['wall_s']:.1f} s, "
          f"{summary['n_particles']} particles -> {out}")
    return 0 if summary["passed"] else 1


def _verify(args):
    from .verify import verify

    ok, out = verify(args.tier, args.only, args.out, resume=args.resume,
                     stored_only=args.stored_only)
    print(f"report: {out / 'report.md'}  results: {out / 'results.csv'}  "
          f"{'ALL PASSED' if ok else 'SOME CHECKS FAILED'}")
    return 0 if ok else 1


def _compare(args):
    from .compare import compare_symmetrisations

    out = compare_symmetrisations(args.scene, args.variants, _parse_sets(args.set), args.out)
    print(f"comparison: {out / 'comparison.md'}")
    return 0


def _benchmark(args):
    from .benchmark import main as benchmark

    benchmark(tiles=args.tiles, startup=args.startup, out=args.json)
    return 0


def _bench(args):
    from .bench import bench, default_out, replot

    if args.replot:
        out, meta = replot(args.out or default_out(args.quick))
    else:
        out, meta = bench(quick=args.quick, out=args.out, only=args.only, repeats=args.repeats)
    print(f"bench: {out / 'bench.csv'}  figures: {', '.join(meta['figures'].values())}  "
          f"({meta['duration_s']:.0f} s, {meta['cores']} cores)")
    return 0


def build_parser():
    parser = argparse.ArgumentParser(
        prog="spf",
        description="spf: cross-code verification of smoothed particle hydrodynamics. "
                    "A hydra-style SPH engine checked against analytic solutions and the "
                    "cold-clump drag tests of Tittley, Pearce & Couchman 2001.")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("scenes", help="list the scenes and their parameters with defaults",
                       description="List every scene with a one-line description and its "
                                   "parameters (name = default). Any of them can be changed "
                                   "with 'spf run SCENE --set KEY=VALUE'.")
    p.set_defaults(func=_scenes)
    p = sub.add_parser("run", help="run one scene",
                       description="Run one scene; writes snapshot_NNNN.hdf5 (GADGET/SWIFT "
                                   "HDF5 layout) at the scene's output times, params.json and "
                                   "metrics.json to --out. Exit code 0 if all of its checks "
                                   "pass, 1 if any fails, 2 on a usage error.")
    p.add_argument("scene", help="scene name (see 'spf scenes')")
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override a scene parameter (repeatable), e.g. --set symmetrisation=harmonic")
    p.add_argument("--ic", metavar="SNAPSHOT", help="take the initial particles from a snapshot")
    p.add_argument("--out", metavar="DIR", help="output folder (default runs/SCENE)")
    p.set_defaults(func=_run)
    p = sub.add_parser("verify", help="run the verification report",
                       description="Run every scene of a tier and write DIR/results.csv (one row "
                                   "per check) and DIR/report.md. Exit code 0 only if every "
                                   "check passed.")
    p.add_argument("--tier", choices=("quick", "full"), default="quick",
                   help="quick: low resolution, minutes; full: resolution ladders, hours")
    p.add_argument("--only", nargs="+", metavar="SCENE", help="run only these scenes")
    p.add_argument("--out", metavar="DIR", help="output folder (default reports/TIER)")
    p.add_argument("--resume", action="store_true",
                   help="reuse finished cases in DIR whose stored parameters match (the full "
                        "tier takes hours; an interrupted run picks up where it stopped)")
    p.add_argument("--stored-only", action="store_true",
                   help="run nothing: build the report from the stored cases in DIR and list "
                        "the cases not yet run")
    p.set_defaults(func=_verify)
    p = sub.add_parser("compare-symmetrisation",
                       help="run one scene under several force symmetrisations, side by side",
                       description="Run SCENE once per symmetrisation (kernel, arithmetic, "
                                   "harmonic, geometric by default) and write comparison.csv, "
                                   "comparison.md (checks x variants) and comparison.png.")
    p.add_argument("--scene", required=True, help="scene name (see 'spf scenes')")
    p.add_argument("--variants", nargs="+", metavar="NAME",
                   help="symmetrisations to run (default: all four)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override a scene parameter for every variant (repeatable)")
    p.add_argument("--out", metavar="DIR", help="output folder (default runs/compare_SCENE)")
    p.set_defaults(func=_compare)
    p = sub.add_parser("benchmark", help="time the engine's neighbour, density and force loops",
                       description="Time the neighbour search, density and force loops on a "
                                   "tiled 16^3 glass (tiles^3 copies; 3 gives 110,592 particles) "
                                   "and print ns per stored neighbour pair. Set NUMBA_NUM_THREADS "
                                   "to choose the thread count.")
    p.add_argument("--tiles", type=int, default=3, help="glass tiles per side (default 3)")
    p.add_argument("--startup", action="store_true",
                   help="also time a tiny 'spf run glass' in a fresh process, twice")
    p.add_argument("--json", metavar="FILE", help="write the numbers to a JSON file")
    p.set_defaults(func=_benchmark)
    p = sub.add_parser("bench", help="run time against error for every scene",
                       description="Sweep each scene over resolution and the knobs that trade "
                                   "speed for accuracy (N_SPH, Courant factor, opening angle, "
                                   "mesh, step); write DIR/bench.csv (timings, particle updates "
                                   "and the scene's metric rows per point) and "
                                   "DIR/bench_SCENE.png (CPU time against error, Pareto front "
                                   "and SWIFT's points).")
    p.add_argument("--quick", action="store_true",
                   help="small resolutions and few knobs, the cheap scenes only (minutes)")
    p.add_argument("--out", metavar="DIR",
                   help="output folder (default reports/full/bench; --quick reports/quick/bench)")
    p.add_argument("--only", nargs="+", metavar="SCENE", help="sweep only these scenes")
    p.add_argument("--repeats", type=int, metavar="N",
                   help="runs per point, the least CPU time kept (default 1 quick, 2 full)")
    p.add_argument("--replot", action="store_true",
                   help="run nothing: redraw the figures from DIR/bench.csv")
    p.set_defaults(func=_bench)
    return parser


def main(argv=None):
    from .runner import SceneError

    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except SceneError as error:
        print(f"spf: error: {error}", file=sys.stderr)
        return EXIT_USAGE


if __name__ == "__main__":
    sys.exit(main())
