"""Issue 10's command-line contract, row by row: bad input is exit 2 with one line per problem
and no traceback, and leaves nothing in the output folder; a numerical breakdown is exit 3; a
failed check is exit 1; nothing is lost or mixed; long work shows progress.

The CLI runs in-process (comparisons.harness.cli.main) where it can, and as a subprocess for
the traceback, broken-pipe and concurrency cases. Inputs are small: a run that is refused must
be refused before any work, so most rows take milliseconds.
"""

import json
import os
import subprocess
import sys

import h5py
import numpy as np
import pytest

from comparisons.harness import cli, progress, runner
from comparisons.harness.cli import main
from comparisons.harness.outputs import MARKER, RunFolder
from comparisons.harness.registry import get_scene, scene_names
from comparisons.harness.verify import scene_tiers
from spf.errors import NumericalBreakdown
from spf.particles import Box, Particles
from spf.snapshot import write_snapshot

# A small glass run that takes a second or two (it fails its checks: too short to relax).
TINY_GLASS = ["run", "glass", "--set", "n_per_side=8", "--set", "t_end=0.05",
              "--set", "n_sph=32"]
# The cost estimate must be within this factor of the measured step count: it guards against
# runs that are off by factors of thousands, and a factor 2 keeps it an estimate, not a guess.
ESTIMATE_FACTOR = 2.0


@pytest.fixture(autouse=True)
def isolated(tmp_path, monkeypatch):
    """Each test in its own folder (default outputs such as runs/SCENE land there)."""
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("SPF_CACHE_DIR", os.environ.get("SPF_CACHE_DIR")
                       or str(tmp_path / "cache"))


def run_cli(argv, capsys):
    code = main(argv)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def assert_one_line_errors(err, code, expected_code=2, match=None):
    """Exit code as expected; every stderr line an 'spf...: error' style line; no traceback."""
    assert code == expected_code, err
    lines = [line for line in err.splitlines() if line.strip()]
    assert lines, "no message"
    assert "Traceback" not in err
    assert all(line.startswith("spf") for line in lines), lines
    if match is not None:
        assert any(match in line for line in lines), (match, lines)


def assert_empty(folder):
    assert not folder.exists() or list(folder.iterdir()) == [], list(folder.iterdir())


def gas_snapshot(path, n_per_side=8, box=(1.0, 1.0, 1.0), u=0.9):
    """A valid gas snapshot: a jittered lattice in the box."""
    rng = np.random.default_rng(1)
    g = (np.arange(n_per_side) + 0.5) / n_per_side
    position = np.array(np.meshgrid(g, g, g, indexing="ij")).reshape(3, -1).T
    position = (position + rng.uniform(-0.1, 0.1, position.shape) / n_per_side) % 1.0
    position = position * np.asarray(box)
    n = len(position)
    particles = Particles(position, np.zeros((n, 3)), np.full(n, np.prod(box) / n),
                          np.full(n, u))
    return write_snapshot(path, particles, Box(box), 0.0)


def edit(path, action):
    with h5py.File(path, "r+") as f:
        action(f)
    return path


# --- parameters: validated before any work --------------------------------------------------

PARAMETER_ROWS = [
    (["run", "sod", "--set", "resolution=0"], "resolution = 0"),
    (["run", "sod", "--set", "resolution=-4"], "resolution = -4"),
    (["run", "sod", "--set", "resolution=100000"], "of memory"),
    (["run", "sod", "--set", "t_end=inf"], "t_end = inf"),
    (["run", "glass", "--set", "sound_speed=1e10"], "time steps"),
    (["run", "sod", "--set", "t_end=0"], "t_end = 0.0"),
    (["run", "glass", "--set", "sound_speed=-1"], "sound_speed = -1.0"),
    (["run", "glass", "--set", "t_end=nan"], "t_end = nan"),
    (["run", "sod", "--set", "resolution=30"], "multiple of 4 x glass_n_per_side"),
    (["run", "sod", "--set", "glass_n_per_side=4", "--set", "resolution=32"], "neighbours"),
    (["run", "glass", "--set", "n_per_side=4"], "neighbours need a search radius"),
    (["run", "sedov", "--set", "t_end=1"], "beyond half"),
    (["run", "soundwave", "--set", "amplitude=2"], "amplitude = 2.0"),
    (["run", "clump_relax", "--set", "temperature_k=-1e4"], "temperature_k = -10000.0"),
    (["run", "clump_relax", "--set", "n_sph=200"], "n_sph = 200 exceeds"),
    (["run", "drag_fixed", "--set", "velocity_kms=0"], "velocity_kms = 0.0"),
    (["run", "drag_fixed", "--set", "n_hot=10"], "at least 64 particles"),
    (["run", "gravity_orbits", "--set", "dt=0"], "dt = 0.0"),
    (["run", "gravity_forces", "--set", "t_end=1"], "t_end = 1.0"),
    (["run", "glass", "--set", "output_times=0.5,5", "--set", "t_end=1"], "beyond t_end"),
    (["run", "glass", "--set", "symmetrisation=median"], "unknown symmetrisation 'median'"),
    (["run", "glass", "--set", "n_per_side=many"], "expects int"),
    (["run", "glass", "--set", "bogus=1"], "has no parameter 'bogus'"),
    (["run", "glass", "--set", "seed"], "--set expects KEY=VALUE"),
    (["run", "no_such_scene"], "unknown scene 'no_such_scene'"),
    (["benchmark", "--tiles", "0"], "--tiles: must be >= 1"),
    (["benchmark", "--tiles", "100"], "of memory"),
]


@pytest.mark.parametrize("argv, match", PARAMETER_ROWS,
                         ids=[" ".join(a[1:]) for a, _ in PARAMETER_ROWS])
def test_bad_parameters_exit_2_in_one_line_and_write_nothing(tmp_path, capsys, argv, match):
    out = tmp_path / "out"
    extra = ["--out", str(out)] if argv[0] == "run" else []
    try:
        code, _, err = run_cli(argv + extra, capsys)
    except SystemExit as exit:  # argparse's own errors
        code, err = exit.code, capsys.readouterr().err
    assert_one_line_errors(err, code, match=match)
    assert_empty(out)


def test_every_problem_is_reported_at_once(capsys, tmp_path):
    code, _, err = run_cli(["run", "glass", "--set", "seed=-1", "--set", "kernel=foo",
                            "--set", "t_end=nan", "--out", str(tmp_path / "o")], capsys)
    assert_one_line_errors(err, code)
    assert len(err.strip().splitlines()) == 3


def test_every_scene_parameter_carries_metadata_and_its_defaults_are_valid():
    from comparisons.common.parameters import describe, spec_of
    import dataclasses

    for name in scene_names():
        scene = get_scene(name)
        for f in dataclasses.fields(scene.Params):
            assert spec_of(f) is not None, f"{name}.{f.name} has no parameter() metadata"
            assert spec_of(f).meaning
        runner.resolve_params(scene)  # the defaults pass every check
        for tier in (scene_tiers(scene) or {}).values():
            for overrides in tier.values():
                runner.resolve_params(scene, overrides)  # so does every case of every tier
        assert all(row["meaning"] != "(not documented)" for row in describe(scene.Params))


def test_scenes_scene_shows_meaning_and_units(capsys):
    code, out, _ = run_cli(["scenes", "sod"], capsys)
    assert code == 0
    assert "resolution = 64" in out and "1/code length" in out and "valid: >= 1" in out
    assert "left-state particles per unit length" in out
    assert "at the defaults, estimated cost: 73,728 particles" in out


def test_help_documents_the_exit_codes():
    result = subprocess.run([sys.executable, "-m", "comparisons.harness.cli", "--help"],
                            capture_output=True, text=True)
    assert result.returncode == 0
    for text in ("exit codes:", "0  every check passed", "1  a check failed",
                 "2  usage or input error", "3  the run was stopped because its numerics"):
        assert text in result.stdout


@pytest.mark.parametrize("scene, overrides", [
    ("soundwave", {"resolution": 16}),
    ("sod", {"resolution": 32}),
])
def test_cost_estimate_is_within_a_factor_two_of_the_measured_steps(scene, overrides):
    scene = get_scene(scene)
    estimate = runner.estimate_cost(scene, runner.resolve_params(scene, overrides))
    _, _, summary = runner.run_scene(scene, overrides, progress=False)
    assert summary["n_particles"] == estimate.particles
    ratio = estimate.steps / summary["steps"]
    assert 1.0 / ESTIMATE_FACTOR <= ratio <= ESTIMATE_FACTOR, (estimate.steps, summary["steps"])


def test_force_lets_a_run_beyond_the_limits_start(monkeypatch, capsys, tmp_path):
    from comparisons.common import cost

    monkeypatch.setattr(cost, "STEP_LIMIT", 1.0)  # the tiny glass now exceeds the step limit
    code, _, err = run_cli(TINY_GLASS + ["--out", str(tmp_path / "a")], capsys)
    assert_one_line_errors(err, code, match="time steps")
    code, _, _ = run_cli(TINY_GLASS + ["--out", str(tmp_path / "b"), "--force"], capsys)
    assert code in (0, 1)


# --- initial-condition files ----------------------------------------------------------------

def _truncated(path):
    size = path.stat().st_size
    with open(path, "r+b") as f:
        f.truncate(size // 2)


IC_ROWS = {
    "empty file": (lambda p: p.write_bytes(b""), "is empty"),
    "text file": (lambda p: p.write_text("x y z\n1 2 3\n"), "no HDF5 signature"),
    "truncated HDF5": (lambda p: (gas_snapshot(p), _truncated(p)), "cannot be opened as HDF5"),
    "missing file": (lambda p: None, "does not exist"),
    "no Coordinates": (lambda p: edit(gas_snapshot(p), lambda f: f["PartType0"].pop(
        "Coordinates")), "no Coordinates"),
    "no Header": (lambda p: edit(gas_snapshot(p), lambda f: f.pop("Header")), "no Header"),
    "no PartType0": (lambda p: edit(gas_snapshot(p), lambda f: f.pop("PartType0")),
                     "no particles"),
    "no Masses": (lambda p: edit(gas_snapshot(p), lambda f: f["PartType0"].pop("Masses")),
                  "has no Masses (nor a MassTable entry)"),
    "no InternalEnergy (sod states no default)": (
        lambda p: edit(gas_snapshot(p, box=(2.0, 0.5, 0.5)),
                       lambda f: f["PartType0"].pop("InternalEnergy")), "has no InternalEnergy"),
    "BoxSize = 0": (lambda p: edit(gas_snapshot(p), lambda f: f["Header"].attrs.modify(
        "BoxSize", 0.0)), "BoxSize = 0 gives no usable box"),
    "a unit-box glass for sod": (lambda p: gas_snapshot(p), "is not scene 'sod''s"),
    "negative mass": (lambda p: edit(gas_snapshot(p), lambda f: f["PartType0/Masses"].__setitem__(
        3, -1.0)), "Masses: 1 values are not > 0"),
    "NaN velocity": (lambda p: edit(gas_snapshot(p), lambda f: f["PartType0/Velocities"]
                                    .__setitem__((5, 1), np.nan)), "not finite"),
    "duplicate ids": (lambda p: edit(gas_snapshot(p), lambda f: f["PartType0/ParticleIDs"]
                                     .__setitem__(slice(0, 2), 7)), "ids occur more than once"),
    "a particle outside the box": (lambda p: edit(gas_snapshot(p), lambda f: f[
        "PartType0/Coordinates"].__setitem__((0, 0), 1.5)), "outside the periodic box"),
    "wrong shape": (lambda p: edit(gas_snapshot(p), lambda f: (f["PartType0"].pop("Masses"),
                    f["PartType0"].create_dataset("Masses", data=np.ones((512, 2))))),
                    "has shape (512, 2), expected (512,)"),
    "text masses": (lambda p: edit(gas_snapshot(p), lambda f: (f["PartType0"].pop("Masses"),
                    f["PartType0"].create_dataset("Masses", data=np.array(["1"] * 512, "S1")))),
                    "expected floating-point numbers"),
    "count mismatch": (lambda p: edit(gas_snapshot(p), lambda f: f["Header"].attrs.modify(
        "NumPart_ThisFile", np.array([511, 0, 0, 0, 0, 0], np.uint32))), "NumPart_ThisFile[0]"),
}


@pytest.mark.parametrize("name", list(IC_ROWS))
def test_bad_initial_conditions_exit_2_in_one_line_and_write_nothing(tmp_path, capsys, name):
    make, match = IC_ROWS[name]
    ic = tmp_path / "ic.hdf5"
    make(ic)
    out = tmp_path / "out"
    code, _, err = run_cli(["run", "sod", "--ic", str(ic), "--out", str(out)], capsys)
    assert_one_line_errors(err, code, match=match)
    assert str(ic) in err  # the file is named
    assert_empty(out)


def test_all_problems_of_a_file_are_listed(tmp_path, capsys):
    def damage(f):
        f["PartType0/Masses"][0] = -1.0
        f["PartType0/InternalEnergy"][1] = -2.0
        f["PartType0/ParticleIDs"][0:2] = 9
    ic = edit(gas_snapshot(tmp_path / "ic.hdf5"), damage)
    code, _, err = run_cli(TINY_GLASS + ["--ic", str(ic), "--out", str(tmp_path / "o")], capsys)
    assert_one_line_errors(err, code)
    assert len(err.strip().splitlines()) == 2  # masses, internal energy (ids: checked after)


def test_a_missing_field_with_a_scene_default_runs_and_the_log_says_so(tmp_path, capsys):
    ic = edit(gas_snapshot(tmp_path / "ic.hdf5"),
              lambda f: (f["PartType0"].pop("InternalEnergy"), f["PartType0"].pop("Velocities")))
    out = tmp_path / "o"
    code, _, err = run_cli(TINY_GLASS + ["--ic", str(ic), "--out", str(out)], capsys)
    assert code in (0, 1), err
    log = (out / "run.log").read_text()
    assert "no InternalEnergy; the scene's default internal_energy = 0.9" in log
    assert "no Velocities; the scene's default velocity = 0 was taken" in log
    assert "default internal_energy" in err  # and the terminal says so too


def test_spf_reads_its_own_snapshots_as_initial_conditions(tmp_path, capsys):
    out = tmp_path / "first"
    code, _, _ = run_cli(TINY_GLASS + ["--out", str(out)], capsys)
    assert code in (0, 1)
    code, _, err = run_cli(TINY_GLASS + ["--ic", str(out / "snapshot_0001.hdf5"),
                                         "--out", str(tmp_path / "second")], capsys)
    assert code in (0, 1), err


# --- output folders -------------------------------------------------------------------------

def test_unusable_output_paths_exit_2(tmp_path, capsys):
    regular = tmp_path / "file"
    regular.write_text("not a folder")
    for out, match in ((regular, "is an existing file"), ("/proc/x", "cannot be created"),
                       (regular / "sub", "is not a folder")):
        code, _, err = run_cli(TINY_GLASS + ["--out", str(out)], capsys)
        assert_one_line_errors(err, code, match=match)
    assert regular.read_text() == "not a folder"


def test_a_rerun_into_the_same_folder_is_refused_unless_overwrite(tmp_path, capsys):
    out = tmp_path / "o"
    code, _, _ = run_cli(TINY_GLASS + ["--out", str(out)], capsys)
    assert code in (0, 1)
    before = {p.name: p.stat().st_mtime_ns for p in out.iterdir()}
    assert {"params.json", "metrics.json", "run.log", "snapshot_0000.hdf5",
            "snapshot_0001.hdf5", "glass.png"} <= set(before)
    assert MARKER not in before  # the lock goes with its run
    code, _, err = run_cli(TINY_GLASS + ["--set", "seed=3", "--out", str(out)], capsys)
    assert_one_line_errors(err, code, match="holds another run's files")
    assert {p.name: p.stat().st_mtime_ns for p in out.iterdir()} == before  # untouched
    (out / "snapshot_0005.hdf5").write_bytes(b"an old run's snapshot")
    code, _, _ = run_cli(TINY_GLASS + ["--set", "seed=3", "--overwrite", "--out", str(out)],
                         capsys)
    assert code in (0, 1)
    assert not (out / "snapshot_0005.hdf5").exists()  # cleared first: nothing mixed
    assert json.loads((out / "params.json").read_text())["parameters"]["seed"] == 3


def test_overwrite_never_clears_a_folder_spf_did_not_write(tmp_path, capsys):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "thesis.tex").write_text("precious")
    code, _, err = run_cli(TINY_GLASS + ["--overwrite", "--out", str(out)], capsys)
    assert_one_line_errors(err, code, match="files that spf did not write")
    assert (out / "thesis.tex").read_text() == "precious"


def test_a_second_concurrent_run_exits_2_at_once(tmp_path, capsys):
    out = tmp_path / "busy"
    with RunFolder(out, {"scene": "glass"}, "refuse"):  # a run in progress holds the lock
        result = subprocess.run([sys.executable, "-m", "comparisons.harness.cli", *TINY_GLASS,
                                 "--overwrite", "--out", str(out)], capture_output=True,
                                text=True)
        assert [p.name for p in out.iterdir()] == [MARKER]  # the refused run wrote nothing
    assert_one_line_errors(result.stderr, result.returncode, match="is in use by another spf run")
    assert "pid" in result.stderr  # names the run that holds the folder


def test_a_killed_run_leaves_no_stale_lock(tmp_path, capsys):
    out = tmp_path / "o"
    out.mkdir()
    (out / MARKER).write_text(json.dumps({"scene": "glass", "pid": 999999}))  # lock not held
    code, _, err = run_cli(TINY_GLASS + ["--overwrite", "--out", str(out)], capsys)
    assert code in (0, 1), err


def test_outputs_are_world_readable_and_no_temporary_files_remain(tmp_path, capsys):
    out = tmp_path / "o"
    code, _, _ = run_cli(TINY_GLASS + ["--out", str(out)], capsys)
    assert code in (0, 1)
    for path in out.iterdir():
        assert path.stat().st_mode & 0o777 == 0o644, path
        assert not path.name.endswith(".tmp") and not path.name.startswith(".figure-")


# --- verify and compare ---------------------------------------------------------------------

@pytest.mark.parametrize("flag", ["--resume", "--stored-only"])
def test_corrupt_stored_metrics_exit_2_naming_the_file(tmp_path, capsys, flag):
    from comparisons.common.jsonio import write_json
    from comparisons.harness.provenance import code_hash

    scene = get_scene("glass")
    report = tmp_path / "report"
    case = report / "glass" / "default"
    write_json(case / "params.json", {"parameters": runner.params_dict(
        runner.resolve_params(scene)), "code": {"code_hash": code_hash(scene.__name__)}})
    (case / "metrics.json").write_text('{"checks": [')  # a write cut short
    where = (["--out", str(report)] if flag == "--resume"
             else ["--from", str(report), "--out", str(tmp_path / "rebuilt")])
    code, _, err = run_cli(["verify", "--only", "glass", flag, *where], capsys)
    assert_one_line_errors(err, code, match=str(case / "metrics.json"))


def test_compare_symmetrisation_exits_1_when_a_check_fails(tmp_path, capsys):
    out = tmp_path / "cmp"
    code, stdout, _ = run_cli(["compare-symmetrisation", "--scene", "glass", "--variants",
                               "kernel", "arithmetic", "--set", "n_per_side=8", "--set",
                               "t_end=0.02", "--set", "n_sph=32", "--out", str(out)], capsys)
    assert code == 1  # the glass has had no time to relax: its scatter check fails
    assert "SOME CHECKS FAILED" in stdout
    assert "some checks FAILED" in (out / "comparison.md").read_text()
    code, _, err = run_cli(["compare-symmetrisation", "--scene", "glass", "--set",
                            "n_per_side=8", "--out", str(out)], capsys)
    assert_one_line_errors(err, code, match="holds another run's files")


# --- numerics, bugs, tracebacks, pipes ------------------------------------------------------

def test_a_numerical_breakdown_exits_3_in_one_line(tmp_path, capsys, monkeypatch):
    def breaks_down(particles, box, physics, t_end, **kwargs):
        kwargs["on_output"](type("State", (), {"particles": particles, "box": box,
                                               "time": 0.0, "output_count": 0})())
        raise NumericalBreakdown("density of particle 7 is nan at step 12, t = 0.031",
                                 quantity="density", particle=7, step=12, time=0.031)

    monkeypatch.setattr(runner, "run", breaks_down)
    out = tmp_path / "o"
    code, _, err = run_cli(TINY_GLASS + ["--out", str(out)], capsys)
    assert_one_line_errors(err, code, expected_code=3, match="particle 7")
    assert not (out / "metrics.json").exists()  # unfinished: spf verify --resume reruns it
    assert "run failed: NumericalBreakdown" in (out / "run.log").read_text()


def test_an_internal_error_is_one_line_exit_4_and_debug_gives_the_traceback(tmp_path, capsys,
                                                                          monkeypatch):
    glass = get_scene("glass")

    def broken_metrics(result, p):
        return 1 / 0

    monkeypatch.setattr(glass, "metrics", broken_metrics)
    code, _, err = run_cli(TINY_GLASS + ["--out", str(tmp_path / "a")], capsys)
    assert_one_line_errors(err, code, expected_code=4, match="ZeroDivisionError")
    code, _, err = run_cli(TINY_GLASS + ["--out", str(tmp_path / "b"), "--debug"], capsys)
    assert code == 4 and "Traceback" in err


def test_no_traceback_from_a_subprocess_for_bad_input(tmp_path):
    result = subprocess.run([sys.executable, "-m", "comparisons.harness.cli", "run", "sod",
                             "--set", "resolution=0", "--out", str(tmp_path / "o")],
                            capture_output=True, text=True)
    assert_one_line_errors(result.stderr, result.returncode, match="resolution = 0")
    assert not (tmp_path / "o").exists()


def test_a_broken_pipe_prints_no_traceback():
    process = subprocess.Popen([sys.executable, "-m", "comparisons.harness.cli", "scenes"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    process.stdout.close()  # the reader goes away before spf writes (`spf scenes | head -0`)
    _, err = process.communicate(timeout=120)
    assert process.returncode == 0, err
    assert b"Traceback" not in err and b"BrokenPipeError" not in err, err


# --- progress -------------------------------------------------------------------------------

def test_progress_records_go_to_stderr_and_run_log_when_not_a_terminal(tmp_path, capsys,
                                                                       monkeypatch):
    monkeypatch.setattr(progress, "INTERVAL_S", 0.0)  # a record after every step
    out = tmp_path / "o"
    longer = [{"t_end=0.05": "t_end=0.2"}.get(a, a) for a in TINY_GLASS]  # ~20 steps
    code, _, err = run_cli(longer + ["--out", str(out)], capsys)
    assert code in (0, 1)
    records = [line for line in err.splitlines() if line.startswith("[spf] glass: t = ")]
    assert len(records) > 1 + progress.ESTIMATE_AFTER_STEPS, err
    assert ", step " in records[0] and ", wall " in records[0]
    # the time left only once enough steps after the first (which loads the kernels) are timed
    assert "left" not in records[0] and "left" in records[1 + progress.ESTIMATE_AFTER_STEPS]
    assert "(done)" in (out / "run.log").read_text()
    assert "[spf] glass: t = " in (out / "run.log").read_text()


def test_the_first_run_of_a_fresh_install_says_it_compiles(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(progress, "numba_cache_is_cold", lambda: True)
    monkeypatch.setattr(progress, "_noticed", [])
    code, _, err = run_cli(TINY_GLASS + ["--out", str(tmp_path / "o")], capsys)
    assert code in (0, 1)
    assert err.count("compiling the numba kernels") == 1
    assert "compiling the numba kernels" in (tmp_path / "o" / "run.log").read_text()


def test_the_first_estimate_leaves_out_the_kernel_loading():
    """The first step (kernels loading, 60 s here) used to be extrapolated over the whole run:
    '~9.2 min left' for a run with 9 s to go."""
    clock = iter([0.0, 60.0, 60.5]).__next__
    reporter = progress.ProgressReporter("sod", 0.2, show=False, clock=clock, interval=1e9)
    reporter(type("State", (), {"step": 1, "time": 0.001})())  # at 60 s: the first step done
    assert "left" not in reporter.record(0.0015, 5, now=60.5)  # 4 steps timed: too few
    line = reporter.record(0.02, 1 + progress.ESTIMATE_AFTER_STEPS, now=61.0)
    assert line.endswith("wall 61 s, ~9 s left"), line  # 1 s for 0.019, 0.18 to go


def test_the_reporter_estimates_the_remaining_time():
    clock = iter([0.0, 10.0]).__next__
    reporter = progress.ProgressReporter("sod res32", 0.2, show=False, clock=clock)
    assert not reporter  # shows no tqdm bar
    line = reporter.record(0.05, 40, now=10.0)
    assert line == "[spf] sod res32: t = 0.05/0.2 (25%), step 40, wall 10 s, ~30 s left"


def test_the_integrator_calls_a_progress_callable(monkeypatch):
    from spf.integrator import run
    from spf.physics import Hydro

    calls = []

    class Recorder:
        def __bool__(self):
            return False

        def __call__(self, state):
            calls.append((state.step, state.time))

    rng = np.random.default_rng(0)
    n = 216
    gas = Particles(rng.random((n, 3)), np.zeros((n, 3)), np.full(n, 1 / n), np.full(n, 1.0))
    result = run(gas, Box((1, 1, 1)), [Hydro(n_sph=32)], 0.01, progress=Recorder())
    assert [step for step, _ in calls] == list(range(1, result.steps + 1))
    assert calls[-1][1] == pytest.approx(0.01)


def test_cli_module_exposes_exit_codes():
    assert (cli.EXIT_PASSED, cli.EXIT_FAILED, cli.EXIT_USAGE, cli.EXIT_NUMERICS) == (0, 1, 2, 3)
