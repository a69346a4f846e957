"""The ``spf`` command line: list scenes, run one, score another code's snapshots, run the
verification report.

Exit codes (one meaning each, also in ``spf --help`` and the README): 0 every check passed;
1 a check failed; 2 usage or input error; 3 the numerics broke down; 4 an internal error (a bug).
No traceback unless ``--debug``; every message is one line naming what is wrong.
"""

import argparse
import os
import sys
import traceback

EXIT_PASSED = 0
EXIT_FAILED = 1
EXIT_USAGE = 2
EXIT_NUMERICS = 3
EXIT_INTERNAL = 4
SCORABLE_SCENES = ("sod", "sedov", "soundwave", "drag_decelerating")  # harness.score.SCORABLE

EXIT_CODES = """exit codes:
  0  every check passed
  1  a check failed (the engine ran, and a result missed its tolerance)
  2  usage or input error: a bad parameter value or range, an unreadable or inconsistent
     input file, an unusable or busy output folder, a run beyond the cost limits without
     --force, a verify that ran no checks; nothing is left in the output folder
  3  the run was stopped because its numerics broke down (NaN or inf in the state, time
     step collapsed, energy negative, step budget spent)
  4  internal error: a bug in spf (rerun with --debug for the traceback, and report it)
Messages are one line each; --debug adds the traceback."""


class _Formatter(argparse.HelpFormatter):
    """Descriptions wrapped as usual; the exit-code table kept as written."""

    def _fill_text(self, text, width, indent):
        if text.startswith("exit codes:"):
            return text
        return super()._fill_text(text, width, indent)


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (argparse prints the usage block too)."""

    def error(self, message):
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


def _out(text=""):
    print(text, flush=True)


def _scenes(args):
    from ..common import cost as cost_module
    from ..common.parameters import describe
    from .registry import get_scene, scene_names

    if args.scene:
        scene = get_scene(args.scene)
        _out(f"{scene.NAME}: {scene.DESCRIPTION}")
        _out(f"parameters (change with: spf run {scene.NAME} --set NAME=VALUE):")
        for row in describe(scene.Params):
            units = f"{row['units']}; " if row["units"] else ""
            _out(f"  {row['name']} = {row['default']!r}  [{row['type']}, {units}valid: "
                 f"{row['valid']}]")
            _out(f"      {row['meaning']}")
        if hasattr(scene, "cost"):
            _out(f"at the defaults, {cost_module.summary(scene.cost(scene.Params()))}")
        return EXIT_PASSED
    for name in scene_names():
        scene = get_scene(name)
        _out(f"{name}: {scene.DESCRIPTION}")
        defaults = ", ".join(f"{row['name']}={row['default']!r}" for row in describe(scene.Params))
        _out(f"    {defaults}")
    _out("'spf scenes SCENE' shows each parameter of a scene with its meaning, units and range.")
    return EXIT_PASSED


def _parse_sets(pairs):
    from .runner import SceneError

    overrides, bad = {}, []
    for pair in pairs or []:
        if "=" not in pair:
            bad.append(f"--set expects KEY=VALUE, got {pair!r}")
            continue
        key, value = (part.strip() for part in pair.split("=", 1))
        if key in overrides:  # the last one used to win silently
            bad.append(f"--set gives {key} twice ({key}={overrides[key]}, {key}={value}); "
                       "give each parameter once")
            continue
        overrides[key] = value
    if bad:
        raise SceneError(bad)
    return overrides


def _run(args):
    from pathlib import Path

    from .registry import get_scene
    from .runner import run_scene

    scene = get_scene(args.scene)
    out = Path(args.out) if args.out else Path("runs") / args.scene
    _, checks, summary = run_scene(scene, _parse_sets(args.set), out, ic=args.ic,
                                   existing="clear" if args.overwrite else "refuse",
                                   checkpoint_every=args.checkpoint_every, resume=args.resume,
                                   force=args.force)
    _print_checks(checks)
    _out(f"{summary['steps']} steps, {summary['wall_s']:.1f} s, "
         f"{summary['n_particles']} particles -> {out}")
    return EXIT_PASSED if summary["passed"] else EXIT_FAILED


def _print_checks(checks):
    from .formatting import bound_text

    for c in checks:
        if c.judged:
            _out(f"{c.status()}  {c.check}: {c.measured:.6g} ({bound_text(c)})")
        else:
            _out(f"INFO  {c.check}: {c.measured:.6g} {c.units}"
                 + (f" (+- {c.tolerance:.3g})" if c.tolerance == c.tolerance else ""))


def _score(args):
    from pathlib import Path

    from .score import score

    options = dict(resolution=args.resolution, time=args.time, code=args.code,
                   code_version=args.code_version, units=args.units, initial=args.initial,
                   overrides=_parse_sets(args.set))
    if args.scene == "drag_decelerating":
        from .score_drag import score_drag

        options.pop("initial")  # a series: its t = 0 member is the initial state
        series = args.snapshots + ([args.initial] if args.initial else [])
        checks, summary = score_drag(series, args.out, overwrite=args.overwrite,
                                     ids=args.ids, group=args.group, **options)
    else:
        checks, summary = score(args.scene, args.snapshots, args.out, overwrite=args.overwrite,
                                **options)
    code = summary["code"]
    _out(f"{args.scene}: {code['name']} {code['version']}".rstrip()
         + (f" ({code['revision']})" if code.get("revision") else "")
         + f", named by {code['source']}; "
         + (f"resolution {resolution}, " if (resolution := summary["parameters"].get(
             "resolution")) is not None else "")
         + f"t = {summary['time']:.6g}, {summary['n_particles']:,} particles")
    _print_checks(checks)
    out = Path(args.out) if args.out else Path("runs") / f"score_{args.scene}"
    _out(f"{summary['judged_checks']} checks judged -> {out}")
    return EXIT_PASSED if summary["passed"] else EXIT_FAILED


def _verify(args):
    from spf.errors import InputError

    from .verify import StoredRunError, closing_lines, verify

    if args.keep_stale and not args.stored_only:
        raise InputError("--keep-stale applies only with --stored-only (a rebuild from stored "
                         "runs); a verify that runs cases judges only runs of this code")
    try:
        outcome = verify(args.tier or ["quick"], args.only, args.out, resume=args.resume,
                         stored_only=args.stored_only, source=args.source, jobs=args.jobs,
                         executor=args.executor, scheduler=args.scheduler,
                         keep_stale=args.keep_stale)
    except StoredRunError as error:
        raise InputError(str(error)) from None
    if outcome.status == EXIT_USAGE:
        raise InputError(outcome.message)
    for line in closing_lines(outcome):
        _out(line)
    return outcome.status


def _compare(args):
    from .compare import compare_symmetrisations

    out, passed = compare_symmetrisations(args.scene, args.variants, _parse_sets(args.set),
                                          args.out, overwrite=args.overwrite, force=args.force)
    _out(f"comparison: {out / 'comparison.md'}  "
         f"{'ALL PASSED' if passed else 'SOME CHECKS FAILED'}")
    return EXIT_PASSED if passed else EXIT_FAILED


def _compare_grid(args):
    from .compare import compare, parse_axis

    passed, out = compare(args.scene, [parse_axis(text) for text in args.vary or []],
                          _parse_sets(args.set), args.out, overwrite=args.overwrite,
                          force=args.force)
    _out(f"comparison: {out / 'comparison.md'}  "
         f"{'ALL PASSED' if passed else 'SOME CHECKS FAILED'}")
    return EXIT_PASSED if passed else EXIT_FAILED


def _benchmark(args):
    from ..common import cost as cost_module
    from .benchmark import GLASS_SIDE, main as benchmark
    from .runner import SceneError

    estimate = cost_module.Cost(GLASS_SIDE ** 3 * args.tiles ** 3, 0)
    refusals = cost_module.refusals(estimate, "benchmark")
    if refusals and not args.force:
        raise SceneError(refusals)
    benchmark(tiles=args.tiles, startup=args.startup, out=args.json, scaling=args.scaling)
    return EXIT_PASSED


def _positive_int(text):
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expects a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {value}")
    return value


def _folder_name(text):
    """--out DIR: an empty name is a usage error (it used to fall back to the default folder)."""
    if not text.strip():
        raise argparse.ArgumentTypeError(f"expects a folder name, got {text!r}")
    return text


def _common(parser):
    parser.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                        help="print the traceback of an error")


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
    parser = _Parser(
        prog="spf", formatter_class=_Formatter, epilog=EXIT_CODES,
        description="spf: cross-code verification of smoothed particle hydrodynamics. "
                    "A hydra-style SPH engine checked against analytic solutions and the "
                    "cold-clump drag tests of Tittley, Pearce & Couchman 2001.")
    parser.add_argument("--debug", action="store_true", help="print the traceback of an error")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def command(name, **kwargs):
        p = sub.add_parser(name, formatter_class=_Formatter,
                           epilog=EXIT_CODES, **kwargs)
        _common(p)
        return p

    p = command("scenes", help="list the scenes, or one scene's parameters",
                description="List every scene with a one-line description and its parameters "
                            "(name=default); 'spf scenes SCENE' shows each parameter of one "
                            "scene with its meaning, units and valid range. Any of them can be "
                            "changed with 'spf run SCENE --set KEY=VALUE'.")
    p.add_argument("scene", nargs="?", help="a scene name: show its parameters in full")
    p.set_defaults(func=_scenes)
    p = command("run", help="run one scene",
                description="Run one scene; writes snapshot_NNNN.hdf5 (GADGET/SWIFT HDF5 "
                            "layout) at the scene's output times, params.json, metrics.json, "
                            "its figure and run.log to --out. Parameters, the initial-condition "
                            "file, the output folder and the cost are checked before any work. "
                            "An output folder belongs to one run: a folder holding another "
                            "run's files is refused unless --overwrite, and a folder in use by "
                            "a running spf is refused at once.")
    p.add_argument("scene", help="scene name (see 'spf scenes')")
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override a scene parameter (repeatable), e.g. --set symmetrisation=harmonic")
    p.add_argument("--ic", metavar="SNAPSHOT", help="take the initial particles from a snapshot "
                   "(checked as a whole first; its box must be the scene's)")
    p.add_argument("--out", metavar="DIR", type=_folder_name,
                   help="output folder (default runs/SCENE)")
    p.add_argument("--overwrite", action="store_true",
                   help="clear an output folder that holds another run's files first")
    p.add_argument("--force", action="store_true",
                   help="run even if the estimated memory, steps or work exceed the limits")
    p.add_argument("--checkpoint-every", metavar="SECONDS|STEPS",
                   help="write a restart file to DIR/checkpoints every this many steps (500) "
                        "or this much wall time (600s, 10m, 1h); the two newest are kept")
    p.add_argument("--resume", action="store_true",
                   help="continue the run in DIR from its newest restart file (same scene and "
                        "parameters; the result is identical to an uninterrupted run at the "
                        "same thread count); with none, start from the beginning, in an "
                        "empty folder or one holding this run unfinished only (another run, "
                        "or this one finished, is refused; --overwrite replaces it)")
    p.set_defaults(func=_run)
    p = command("score", help="judge another code's snapshots by a scene's own checks",
                description="Read another SPH code's snapshot of a scene (GADGET/SWIFT HDF5 in "
                            "either naming convention, one file or split over several, or a "
                            "Phantom dump with the [phantom] extra), check that its box, "
                            "particle count and time are the scene's, and judge it by the "
                            "scene's own metrics, ceilings and verdicts, the rows 'spf run' "
                            "gives spf. Writes metrics.json, results.csv and the scene's "
                            "figure to --out. Sedov also needs the initial state (--initial). "
                            "drag_decelerating takes the series of snapshots of one run.")
    p.add_argument("snapshots", nargs="+", metavar="SNAPSHOT",
                   help="the snapshot to judge (the one at the judged time is picked; one at "
                        "t = 0 among them is the initial state)")
    p.add_argument("--scene", required=True, choices=SCORABLE_SCENES,
                   help="the scene the snapshot is of")
    p.add_argument("--resolution", type=_positive_int, metavar="N",
                   help="the scene's resolution (default: inferred from the particle count)")
    p.add_argument("--time", type=float, metavar="T",
                   help="judge at this time (default: the scene's t_end)")
    p.add_argument("--initial", metavar="SNAPSHOT",
                   help="the initial state the code started from (Sedov's energy change)")
    p.add_argument("--code", metavar="NAME",
                   help="the code's name (default: from the file's Code group)")
    p.add_argument("--code-version", metavar="VERSION", help="the code's version")
    p.add_argument("--units", metavar="UNITS",
                   help="the snapshot's units: 'file' (its Units group; the default), 'scene' "
                        "(the values are in the scene's units) or L_cm,M_g,V_cm_s")
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="a scene parameter the judgement depends on (repeatable), e.g. "
                        "--set alpha=0.8 for the sound wave's predicted damping")
    p.add_argument("--ids", metavar="FILE",
                   help="drag_decelerating: a text or .npy file of the clump's ParticleIDs "
                        "(default: the particles with GroupIDs = 1)")
    p.add_argument("--group", type=int, default=None, metavar="TAG",
                   help="drag_decelerating: the GroupIDs tag of the clump (default 1)")
    p.add_argument("--out", metavar="DIR", type=_folder_name,
                   help="output folder (default runs/score_SCENE)")
    p.add_argument("--overwrite", action="store_true",
                   help="clear an output folder that holds another run's files first")
    p.set_defaults(func=_score)
    p = command("verify", help="run the verification report",
                description="Run every scene of a tier and write DIR/results.csv (one row "
                            "per check), DIR/report.md and DIR/report.html. A stored run "
                            "is reused (--resume, --stored-only) only when its parameters "
                            "and the hash of the code that made it match. Exit code 0 if "
                            "every check passed, 1 if one failed or a case is missing, "
                            "2 if the tier ran no checks.")
    p.add_argument("--tier", choices=("quick", "full", "stress", "ablation"), action="append",
                   help="quick (default): low resolution, minutes; full: resolution ladders "
                        "and the paper's models, hours; stress: numerical stability; "
                        "ablation: the drag suite's unstated choices. Repeat it for one "
                        "report of several tiers (--tier full --tier ablation: "
                        "runs/verify/full+ablation; a model two tiers share runs once)")
    p.add_argument("--only", nargs="+", metavar="SCENE", help="run only these scenes")
    p.add_argument("--out", metavar="DIR", type=_folder_name,
                   help="output folder (default runs/verify/TIER, untracked, or "
                   "runs/verify/TIER+TIER for several; the committed reports are made with "
                   "--out reports/TIER). The end of the run names the verdicts that differ "
                   "from the committed report's")
    p.add_argument("--resume", action="store_true",
                   help="reuse finished cases in DIR whose stored parameters match (the full "
                        "tier takes hours; an interrupted run picks up where it stopped)")
    p.add_argument("--stored-only", action="store_true",
                   help="run nothing: build the report from the stored cases in --from (default "
                        "the committed report of the tiers: reports/TIER, or the report under "
                        "reports/ made of them, e.g. reports/full for --tier full --tier "
                        "ablation) into --out (default runs/verify/TIER-rebuilt, never the "
                        "committed report unless --out names it); cases whose parameters or "
                        "code hash differ are listed as stale and left out of the verdicts")
    p.add_argument("--from", dest="source", metavar="DIR",
                   help="with --stored-only: the folder holding the stored runs")
    p.add_argument("--keep-stale", action="store_true",
                   help="with --stored-only: judge stored runs made by other code too (their "
                        "parameters must match); the report's first line says which are "
                        "stale and since which revision")
    p.add_argument("--jobs", type=_positive_int, default=1, metavar="N",
                   help="run N cases at once in separate processes, one numba thread each "
                        "(default 1)")
    p.add_argument("--executor", choices=("local", "dask"), default="local",
                   help="local processes (default) or a dask.distributed cluster")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="with --executor dask: the scheduler's address (tcp://host:8786)")
    p.set_defaults(func=_verify)
    p = command("compare-symmetrisation",
                help="run one scene under several force symmetrisations, side by side",
                description="Run SCENE once per symmetrisation (kernel, arithmetic, "
                            "harmonic, geometric by default) and write comparison.csv, "
                            "comparison.md (checks x variants) and comparison.png.")
    p.add_argument("--scene", required=True, help="scene name (see 'spf scenes')")
    p.add_argument("--variants", nargs="+", metavar="NAME",
                   help="symmetrisations to run (default: all four)")
    _comparison_options(p, "variant", "runs/compare_symmetrisation_SCENE")
    p.set_defaults(func=_compare)
    p = command("compare", help="run one scene over a grid of parameter values",
                description="Run SCENE at every point of the grid the --vary axes span (their "
                            "product) and write DIR/comparison.csv (one row per check and "
                            "point), comparison.md (checks x points, and the mean and standard "
                            "error over a seed axis) and comparison.png.")
    p.add_argument("--scene", required=True, help="scene name (see 'spf scenes')")
    p.add_argument("--vary", action="append", metavar="KEY=V1,V2,...",
                   help="an axis of the grid (repeatable); KEY1,KEY2=V1,V2 varies the keys "
                        "together, e.g. --vary glass_seed,clump_seed=0,1,2")
    _comparison_options(p, "point", "runs/compare_SCENE")
    p.set_defaults(func=_compare_grid)
    p = command("benchmark", help="time the engine's neighbour, density and force loops",
                description="Time the neighbour search, density and force loops on a "
                            "tiled 16^3 glass (tiles^3 copies; 3 gives 110,592 particles) "
                            "and print ns per stored neighbour pair. Set NUMBA_NUM_THREADS "
                            "to choose the thread count.")
    p.add_argument("--tiles", type=_positive_int, default=3,
                   help="glass tiles per side, >= 1 (default 3)")
    p.add_argument("--startup", action="store_true",
                   help="also time a tiny 'spf run glass' in a fresh process, twice")
    p.add_argument("--scaling", action="store_true",
                   help="also time a step from ~1e4 to ~1e6 particles and fit its power-law "
                        "index in N (minutes)")
    p.add_argument("--json", metavar="FILE", help="write the numbers to a JSON file")
    p.add_argument("--force", action="store_true",
                   help="run even if the estimated memory exceeds the limit")
    p.set_defaults(func=_benchmark)
    p = command("bench", help="run time against error for every scene",
                       description="Sweep each scene over resolution and the knobs that trade "
                                   "speed for accuracy (N_SPH, Courant factor, opening angle, "
                                   "mesh, step); write DIR/bench.csv (timings, particle updates "
                                   "and the scene's metric rows per point) and "
                                   "DIR/bench_SCENE.png (CPU time against error, Pareto front "
                                   "and SWIFT's points).")
    p.add_argument("--quick", action="store_true",
                   help="small resolutions and few knobs, the cheap scenes only (minutes)")
    p.add_argument("--out", metavar="DIR", type=_folder_name,
                   help="output folder (default runs/verify/full/bench, --quick "
                        "runs/verify/quick/bench: beside the untracked report of 'spf verify', "
                        "which then shows them; the committed ones: --out reports/TIER/bench)")
    p.add_argument("--only", nargs="+", metavar="SCENE", help="sweep only these scenes")
    p.add_argument("--repeats", type=_positive_int, metavar="N",
                   help="runs per point, the least CPU time kept (default 1 quick, 2 full)")
    p.add_argument("--replot", action="store_true",
                   help="run nothing: redraw the figures from DIR/bench.csv")
    p.set_defaults(func=_bench)
    return parser


class _PipeSafe:
    """stdout that, once its reader has gone (``spf scenes | head``), discards the rest instead
    of raising BrokenPipeError; the run and its exit code are unaffected."""

    def __init__(self, stream):
        self._stream = stream
        self._broken = False

    def write(self, text):
        if not self._broken:
            try:
                return self._stream.write(text)
            except BrokenPipeError:
                self._break()
        return len(text)

    def flush(self):
        if not self._broken:
            try:
                self._stream.flush()
            except BrokenPipeError:
                self._break()

    def _break(self):
        self._broken = True
        try:  # so that the interpreter's own flush at exit finds a sink, not a broken pipe
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, self._stream.fileno())
            os.close(devnull)
        except (OSError, ValueError, AttributeError):
            pass

    def __getattr__(self, name):
        return getattr(self._stream, name)


def _classify(error, InputError, NumericalBreakdown):
    """(exit code, one-line message) of an error that ended a command."""
    from . import interrupts

    # first: anything raised because of Ctrl-C (a KeyboardInterrupt inside numba's dispatch
    # surfaces as SystemError) is an interrupt, whatever its type
    if interrupts.is_interrupt(error):
        return interrupts.EXIT_INTERRUPTED, interrupts.MESSAGE
    if isinstance(error, InputError):
        return EXIT_USAGE, None
    if isinstance(error, NumericalBreakdown):
        return EXIT_NUMERICS, f"spf: stopped, the numerics broke down: {_first_line(error)}"
    if isinstance(error, MemoryError):
        return EXIT_USAGE, ("spf: error: out of memory; use fewer particles (see the estimate "
                            "in run.log)")
    if isinstance(error, OSError):
        where = f": {error.filename}" if error.filename else ""
        return EXIT_USAGE, f"spf: error: {error.strerror or _first_line(error)}{where}"
    if not isinstance(error, Exception):  # GeneratorExit and the like: not ours to swallow
        raise error
    # a bug: say so in one line; --debug gives the traceback
    return EXIT_INTERNAL, (f"spf: internal error: {type(error).__name__}: {_first_line(error)} "
                           "(a bug in spf; rerun with --debug for the traceback)")


def _first_line(error):
    text = str(error).strip()
    return text.splitlines()[0] if text else type(error).__name__



def _comparison_options(p, unit, default_out):
    """The options 'compare' and 'compare-symmetrisation' share (unit: what one run is;
    default_out: the command's own default folder, so that one does not refuse the other's)."""
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help=f"override a scene parameter for every {unit} (repeatable)")
    p.add_argument("--out", metavar="DIR", type=_folder_name,
                   help=f"output folder (default {default_out})")
    p.add_argument("--overwrite", action="store_true",
                   help="clear an output folder that holds another comparison's files first")
    p.add_argument("--force", action="store_true",
                   help=f"run even if the estimated cost of a {unit} exceeds the limits")


def main(argv=None):
    """Run the command line; returns the exit code. Called with no argv, as the program
    (the ``spf`` script, ``python -m comparisons.harness.cli``), it also owns the process's
    Ctrl-C (harness/interrupts.py) and leaves an interrupted command at once with exit 130;
    called with argv (tests, in-process) it returns 130."""
    from . import interrupts

    program = argv is None
    if program:
        interrupts.install()
    code = _main(argv)
    if program and code == interrupts.EXIT_INTERRUPTED:
        interrupts.exit_now(code)
    return code


def _main(argv):
    from . import interrupts

    try:
        from spf.errors import InputError, NumericalBreakdown

        parser = build_parser()
        args = parser.parse_args(argv)
    except KeyboardInterrupt:
        print(interrupts.MESSAGE, file=sys.stderr)
        return interrupts.EXIT_INTERRUPTED
    debug = getattr(args, "debug", False)
    stdout = sys.stdout
    sys.stdout = _PipeSafe(stdout)

    def fail(code, lines):
        for line in lines:
            print(line, file=sys.stderr)
        if debug:
            traceback.print_exc()
        return code

    try:
        return args.func(args)
    except SystemExit:
        raise
    except BaseException as error:
        code, line = _classify(error, InputError, NumericalBreakdown)
        if code == EXIT_USAGE and isinstance(error, InputError):
            return fail(code, [f"spf: error: {problem}" for problem in error.problems])
        return fail(code, [line])
    finally:
        try:
            sys.stdout.flush()
        finally:
            sys.stdout = stdout


if __name__ == "__main__":
    sys.exit(main())
