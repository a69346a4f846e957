"""Issue 23's command-line rows: Ctrl-C is always exit 130 and one line; no command destroys a
run it did not make; the cost estimate follows the step controls; exit 2 leaves nothing behind.

The interrupt rows start the CLI as a subprocess (it owns its SIGINT only as the program) and
send SIGINT at points found by watching the output folder, not by the clock alone, so that the
point is reached on a loaded machine too.
"""

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from comparisons.harness import interrupts, progress
from comparisons.harness.cli import main

# isolated: the contract tests' autouse fixture (each test in its own folder), used here too
from test_cli_contract import (TINY_GLASS, assert_empty, assert_one_line_errors,  # noqa: F401
                               isolated, run_cli)

REPOSITORY = Path(__file__).resolve().parents[1]
SOD_32 = ["run", "sod", "--set", "resolution=32"]
# Long enough for any point to be reached on a loaded 2-core machine; the rows stop far sooner.
WAIT_S = 120.0


def _start(argv, out, env=None):
    return subprocess.Popen([sys.executable, "-m", "comparisons.harness.cli", *argv,
                             "--out", str(out)], cwd=REPOSITORY, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env)


def _wait_for(condition, process):
    deadline = time.monotonic() + WAIT_S
    while not condition():
        assert process.poll() is None, process.communicate()
        assert time.monotonic() < deadline, "the point to interrupt at was never reached"
        time.sleep(0.02)


def _interrupt(process):
    process.send_signal(signal.SIGINT)
    try:
        _, err = process.communicate(timeout=WAIT_S)
    except subprocess.TimeoutExpired:
        process.kill()
        raise
    # progress records and the once-per-install compile notice (a fresh clone's first run) are
    # not messages about the interrupt
    lines = [line for line in err.splitlines() if line.strip() and not line.startswith("[spf]")
             and line != progress.COMPILE_NOTICE]
    assert (process.returncode, lines) == (130, [interrupts.MESSAGE]), err


def _imports_started(process):
    """spf's code runs (and holds SIGINT): numpy, which only spf's imports bring in, is mapped.
    Before that, the interpreter is still starting (its site imports took > 0.8 s on the loaded
    machine) and Ctrl-C is Python's own."""
    try:
        return "_multiarray_umath" in Path(f"/proc/{process.pid}/maps").read_text()
    except OSError:
        return False


# points of a run: (name, the condition on the process and its output folder, then a delay)
POINTS = {
    "imports": (lambda process, out: _imports_started(process), 0.0),  # numba, scipy to come
    # the folder is claimed: the glass, the initial conditions and the kernels load next
    "loading": (lambda process, out: (out / "run.log").exists(), 0.0),
    "loading+0.5s": (lambda process, out: (out / "run.log").exists(), 0.5),
    "first steps": (lambda process, out: (out / "snapshot_0000.hdf5").exists(), 0.0),
    "mid-run": (lambda process, out: (out / "snapshot_0000.hdf5").exists(), 1.5),
}


@pytest.mark.skipif(not Path("/proc/self/maps").exists(), reason="needs Linux's /proc")
@pytest.mark.parametrize("point", POINTS)
def test_an_interrupt_at_any_point_of_a_run_exits_130_in_one_line(tmp_path, point):
    condition, delay = POINTS[point]
    out = tmp_path / "o"
    process = _start(SOD_32, out)
    _wait_for(lambda: condition(process, out), process)
    time.sleep(delay)
    _interrupt(process)
    assert not list(out.glob(".figure-*")) and not list(out.glob("*.tmp"))


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/maps").exists(), reason="needs Linux's /proc")
@pytest.mark.parametrize("delay", [0.3, 0.8, 1.4, 2.0, 2.4, 2.8, 3.2, 4.0])
def test_an_interrupt_by_the_clock_exits_130_in_one_line(tmp_path, delay):
    """The issue's timings (SIGINT 2 s in ended in a segmentation fault), on a bigger run,
    counted from when spf's code starts."""
    process = _start(["run", "sod", "--set", "resolution=64"], tmp_path / "o")
    _wait_for(lambda: _imports_started(process), process)
    time.sleep(delay)
    _interrupt(process)


@pytest.mark.slow
def test_an_interrupt_of_a_compare_exits_130_in_one_line(tmp_path):
    out = tmp_path / "c"
    process = _start(["compare", "--scene", "sod", "--set", "resolution=32",
                      "--vary", "n_sph=40,52"], out)
    _wait_for(lambda: any(out.glob("*/params.json")), process)  # a point runs
    time.sleep(1.0)
    _interrupt(process)


def test_a_run_interrupted_while_unwinding_safely_logs_that_it_stopped(tmp_path):
    out = tmp_path / "o"
    process = _start(SOD_32, out)
    _wait_for(lambda: (out / "snapshot_0000.hdf5").exists(), process)
    time.sleep(1.0)
    _interrupt(process)
    assert "run stopped" in (out / "run.log").read_text()


def test_an_interrupt_raised_inside_numba_dispatch_is_an_interrupt(monkeypatch, capsys):
    """numba turns a KeyboardInterrupt in its dispatcher into SystemError(... returned a
    result with an exception set), its __context__ the KeyboardInterrupt: exit 130, not 4."""
    from comparisons.harness import runner

    def dispatch(*args, **kwargs):
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt:
            raise SystemError("CPUDispatcher(<function _symmetric_completion>) returned a "
                              "result with an exception set")

    monkeypatch.setattr(runner, "run_scene", dispatch)
    code, _, err = run_cli(TINY_GLASS, capsys)
    assert (code, err.splitlines()) == (130, [interrupts.MESSAGE])


def test_a_plain_internal_error_stays_exit_4(monkeypatch, capsys):
    from comparisons.harness import runner

    def broken(*args, **kwargs):
        raise SystemError("a real bug")

    monkeypatch.setattr(runner, "run_scene", broken)
    code, _, err = run_cli(TINY_GLASS, capsys)
    assert code == 4 and "internal error: SystemError: a real bug" in err


def test_unwinding_is_unsafe_in_a_finalizer_in_numba_or_beside_a_busy_thread():
    import sys as sys_module

    here = sys_module._getframe()
    assert interrupts.unwinding_is_safe(here)

    class Finalized:
        def __del__(self):
            seen.append(interrupts.unwinding_is_safe(sys_module._getframe()))

    seen = []
    Finalized()
    assert seen == [False]
    code = compile("frame = sys_module._getframe()", "/x/numba/core/dispatcher.py", "exec")
    scope = {"sys_module": sys_module}
    exec(code, scope)
    assert not interrupts.unwinding_is_safe(scope["frame"])
    release = threading.Event()
    worker = threading.Thread(target=release.wait, daemon=True)
    worker.start()
    try:
        assert not interrupts.unwinding_is_safe(here)
    finally:
        release.set()
        worker.join()
    assert interrupts.unwinding_is_safe(here)


# --- exit 2: usage errors, and nothing left in --out ----------------------------------------

EMPTY_OUT_ROWS = [
    TINY_GLASS + ["--out", ""],
    ["score", "snapshot.hdf5", "--scene", "sod", "--out", ""],
    ["compare", "--scene", "glass", "--vary", "seed=0,1", "--out", ""],
    ["compare-symmetrisation", "--scene", "glass", "--out", ""],
    ["verify", "--only", "glass", "--out", ""],
]


@pytest.mark.parametrize("argv", EMPTY_OUT_ROWS, ids=[a[0] for a in EMPTY_OUT_ROWS])
def test_an_empty_out_is_a_usage_error(tmp_path, capsys, argv):
    """--out '' used to fall back to the default folder (runs/glass) and run there."""
    with pytest.raises(SystemExit) as stop:
        main(argv)
    err = capsys.readouterr().err
    assert stop.value.code == 2
    assert "--out: expects a folder name, got ''" in err and len(err.splitlines()) == 1
    assert list(tmp_path.iterdir()) == []  # no runs/ folder, nothing anywhere


REPEATED_SET_ROWS = [
    TINY_GLASS + ["--set", "seed=1", "--set", "seed=2"],
    ["compare", "--scene", "glass", "--vary", "n_sph=32,40", "--set", "seed=1", "--set",
     "seed=2"],
    ["score", "snapshot.hdf5", "--scene", "soundwave", "--set", "alpha=0.8", "--set",
     "alpha=1"],
]


@pytest.mark.parametrize("argv", REPEATED_SET_ROWS, ids=[a[0] for a in REPEATED_SET_ROWS])
def test_a_repeated_set_of_one_key_is_a_usage_error(tmp_path, capsys, argv):
    """--set seed=1 --set seed=2 used to take the last silently."""
    out = tmp_path / "o"
    code, _, err = run_cli(argv + ["--out", str(out)], capsys)
    key = argv[-1].split("=")[0]
    assert_one_line_errors(err, code, match=f"--set gives {key} twice")
    assert_empty(out)


EXIT_2_ROWS = [
    TINY_GLASS + ["--set", "n_sph=3000"],
    TINY_GLASS + ["--checkpoint-every", "0x"],
    TINY_GLASS + ["--ic", "missing.hdf5"],
    ["score", "missing.hdf5", "--scene", "sod"],
    ["compare", "--scene", "glass", "--vary", "bogus=1,2"],
    ["compare", "--scene", "glass", "--vary", "n_per_side=8,4"],
    ["compare-symmetrisation", "--scene", "glass", "--variants", "median"],
]


@pytest.mark.parametrize("argv", EXIT_2_ROWS, ids=[" ".join(a[:2]) + " " + a[-1]
                                                     for a in EXIT_2_ROWS])
@pytest.mark.parametrize("existing", [False, True], ids=["new folder", "empty folder"])
def test_exit_2_leaves_nothing_in_out(tmp_path, capsys, argv, existing):
    out = tmp_path / "o"
    if existing:
        out.mkdir()
    code, _, err = run_cli(argv + ["--out", str(out)], capsys)
    assert_one_line_errors(err, code)
    assert_empty(out)
    assert not (tmp_path / "runs").exists()


def test_compare_and_compare_symmetrisation_have_distinct_default_folders(monkeypatch, capsys):
    """They shared runs/compare_SCENE, so the second refused the first's folder."""
    from comparisons.harness import compare as compare_module
    from spf.errors import InputError

    claimed = []

    def claim(path, owner, existing):
        claimed.append(str(path))
        raise InputError("stop here")

    monkeypatch.setattr(compare_module, "RunFolder", claim)
    for argv in (["compare", "--scene", "glass", "--vary", "seed=0,1"],
                 ["compare-symmetrisation", "--scene", "glass"]):
        code, _, _ = run_cli(argv, capsys)
        assert code == 2
    assert claimed == ["runs/compare_glass", "runs/compare_symmetrisation_glass"]


# --- --resume never destroys a run it did not make -----------------------------------------

def _snapshot_of(folder):
    return {p.name: p.stat().st_mtime_ns for p in folder.iterdir()}


@pytest.fixture
def finished_glass(tmp_path, capsys):
    out = tmp_path / "glass"
    code, _, err = run_cli(TINY_GLASS + ["--out", str(out)], capsys)
    assert code in (0, 1), err
    assert not (out / "checkpoints").exists()
    return out


def test_resume_without_a_checkpoint_refuses_another_runs_folder(finished_glass, capsys):
    """It used to say 'starting glass from the beginning' and replace the finished run."""
    before = _snapshot_of(finished_glass)
    code, _, err = run_cli(TINY_GLASS + ["--set", "seed=3", "--resume", "--out",
                                         str(finished_glass)], capsys)
    assert_one_line_errors(err, code, match=f"output folder {finished_glass} holds another "
                           "glass run (finished; seed 0 there, 3 asked)")
    assert "--overwrite" in err and "from the beginning" not in err
    assert _snapshot_of(finished_glass) == before


def test_resume_without_a_checkpoint_of_the_same_finished_run_says_it_is_finished(
        finished_glass, capsys):
    before = _snapshot_of(finished_glass)
    code, _, err = run_cli(TINY_GLASS + ["--resume", "--out", str(finished_glass)], capsys)
    assert_one_line_errors(err, code, match="this glass run already finished")
    assert "--overwrite" in err
    assert _snapshot_of(finished_glass) == before


def test_resume_without_a_checkpoint_starts_over_only_where_nothing_is_lost(finished_glass,
                                                                           capsys):
    (finished_glass / "metrics.json").unlink()  # killed before its first checkpoint
    code, _, err = run_cli(TINY_GLASS + ["--resume", "--out", str(finished_glass)], capsys)
    assert code in (0, 1), err
    assert "starting glass from the beginning" in err
    assert (finished_glass / "metrics.json").exists()
    fresh = finished_glass.parent / "fresh"
    code, _, err = run_cli(TINY_GLASS + ["--resume", "--out", str(fresh)], capsys)
    assert code in (0, 1) and "starting glass from the beginning" in err, err


def test_resume_with_overwrite_replaces_another_run(finished_glass, capsys):
    code, _, err = run_cli(TINY_GLASS + ["--set", "seed=3", "--resume", "--overwrite",
                                         "--out", str(finished_glass)], capsys)
    assert code in (0, 1), err
    stored = json.loads((finished_glass / "params.json").read_text())
    assert stored["parameters"]["seed"] == 3


# --- the cost estimate follows the step controls; compare counts its points -----------------

@pytest.mark.parametrize("overrides, factor", [
    ({"courant": 0.15}, 2.0),  # dt is proportional to C
    ({"courant": 1e-9}, 0.3e9),
    ({"energy_factor": 0.05}, 10.0),  # a limit idle at the default, tightened 10x
    ({"acceleration_factor": 0.025}, 10.0),
    ({"courant_only": True, "energy_factor": 0.05}, 1.0),  # the energy limit is off
    ({"courant": 0.6}, 1.0),  # loosened: the idle limits may take over, not counted
])
def test_the_cost_estimate_scales_with_the_step_controls(overrides, factor):
    from comparisons.harness import runner
    from comparisons.harness.registry import get_scene

    scene = get_scene("sod")
    base = runner.estimate_cost(scene, runner.resolve_params(scene, {}))
    estimate = runner.estimate_cost(scene, runner.resolve_params(scene, overrides))
    assert estimate.steps == pytest.approx(base.steps * factor, rel=1e-12)


def test_a_run_with_a_tiny_courant_factor_is_refused_by_the_cost_limit(monkeypatch, capsys,
                                                                       tmp_path):
    """--set courant=1e-9 was estimated at ~63 steps and started ('~111130 h left')."""
    from comparisons.harness import runner

    def started(*args, **kwargs):
        raise AssertionError("the run started")

    monkeypatch.setattr(runner, "_run", started)
    code, _, err = run_cli(["run", "sod", "--set", "resolution=32", "--set", "courant=1e-9",
                            "--out", str(tmp_path / "o")], capsys)
    assert_one_line_errors(err, code, match="time steps, more than the limit")
    assert_empty(tmp_path / "o")


def test_compare_says_how_many_points_are_done_and_left(tmp_path):
    from comparisons.harness.compare import compare, parse_axis

    lines = []
    compare("glass", [parse_axis("seed=0,1")], {"n_per_side": "8", "t_end": "0.05",
                                                "n_sph": "32"}, tmp_path / "c", log=lines.append)
    assert "(point 1 of 2)" in lines[0] and "(point 2 of 2)" in lines[2], lines
    assert "1 of 2 points done, 1 left, ~" in lines[1] and lines[1].endswith(" left"), lines
    assert lines[3].endswith("2 of 2 points done, 0 left"), lines


# --- the compile notice ---------------------------------------------------------------------

def _cold_environment(tmp_path):
    numba_cache = tmp_path / "numba-cache"
    numba_cache.mkdir(exist_ok=True)
    return {**os.environ, "NUMBA_CACHE_DIR": str(numba_cache),
            "SPF_CACHE_DIR": str(tmp_path / "spf-cache")}


def test_the_first_run_with_an_empty_numba_cache_says_it_compiles(tmp_path):
    """The check behind the notice looked for numba's cache on plain functions and was always
    False; stopped once the notice is out (compiling everything takes ~30 s)."""
    process = _start(TINY_GLASS, tmp_path / "o", env=_cold_environment(tmp_path))
    seen = []
    for line in process.stderr:
        seen.append(line)
        if "compiling the numba kernels" in line:
            break
    else:
        process.wait()
        pytest.fail(f"no compile notice: {''.join(seen)}")
    _interrupt(process)


@pytest.mark.slow
def test_the_compile_notice_is_said_on_the_first_run_only(tmp_path):
    environment = _cold_environment(tmp_path)
    runs = [subprocess.run([sys.executable, "-m", "comparisons.harness.cli", *TINY_GLASS,
                            "--out", str(tmp_path / name)], cwd=REPOSITORY, env=environment,
                           capture_output=True, text=True) for name in ("first", "second")]
    assert [run.returncode in (0, 1) for run in runs] == [True, True], runs[0].stderr
    assert ["compiling the numba kernels" in run.stderr for run in runs] == [True, False]


# --- parameter help states the real constraint ----------------------------------------------

CONSTRAINT_ROWS = [  # (scene, words in 'spf scenes', overrides refused, overrides accepted)
    ("sod", "a multiple of 4 x glass_n_per_side (32 at the default glass_n_per_side = 8)",
     {"resolution": 48}, {"resolution": 96}),
    ("sedov", "a multiple of glass_n_per_side (default 16)", {"resolution": 24},
     {"resolution": 48}),
    ("soundwave", "with initial=glass, a multiple of transverse_particles",
     {"initial": "glass", "resolution": 12}, {"initial": "glass", "resolution": 16}),
]


@pytest.mark.parametrize("scene, words, refused, accepted", CONSTRAINT_ROWS,
                         ids=[row[0] for row in CONSTRAINT_ROWS])
def test_scene_help_states_the_constraint_the_scene_checks(capsys, scene, words, refused,
                                                           accepted):
    """'spf scenes sod' said 'resolution: valid >= 1' where it must be a multiple of 32."""
    from comparisons.harness import runner
    from comparisons.harness.registry import get_scene

    code, out, _ = run_cli(["scenes", scene], capsys)
    line = next(line for line in out.splitlines() if line.strip().startswith("resolution ="))
    assert code == 0 and words in line, line
    module = get_scene(scene)
    with pytest.raises(runner.SceneError, match="must be a multiple of"):
        runner.resolve_params(module, refused)
    runner.resolve_params(module, accepted)
