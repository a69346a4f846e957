"""Checkpoint and resume: a run killed with SIGKILL and resumed ends bit for bit where an
uninterrupted run ends (REBOUND's standard: bitwise identical results after a restart)."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

from comparisons.harness.registry import get_scene
from comparisons.harness.runner import run_scene
from spf.checkpoint import Checkpointing, checkpoint_files, parse_interval, read_checkpoint
from spf.errors import CheckpointError
from spf.integrator import run
from spf.particles import Box, Particles
from spf.physics import Conservation, Hydro

# Sedov at 16^3 (4,096 particles, 73 steps, a few seconds): the hydra h update, the Verlet pair
# list (reused between rebuilds), re-sorting every 20 steps, an adiabatic energy equation and a
# Conservation record all cross the restart. Checkpoints every 7 steps, so they fall between
# re-sorts and carry a live pair list.
SCENE = ["sedov", "--set", "resolution=16", "--set", "output_times=0.01,0.02,0.03"]
OVERRIDES = {"resolution": 16, "output_times": (0.01, 0.02, 0.03)}
CHECKPOINT_EVERY = "7"
KILL_WAIT_S = 300  # generous: the machine is shared; the run itself takes seconds


def _datasets(path):
    """{group/name: array} of every dataset in an HDF5 snapshot."""
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda name, obj: out.__setitem__(name, obj[...])
                     if isinstance(obj, h5py.Dataset) else None)
        out["Header/Time"] = np.array(f["Header"].attrs["Time"])
    return out


def _spf(args, **kwargs):
    return [sys.executable, "-m", "comparisons.harness.cli", *args]


def test_sigkill_then_resume_gives_the_uninterrupted_snapshots(tmp_path):
    uninterrupted = tmp_path / "uninterrupted"
    run_scene(get_scene("sedov"), OVERRIDES, uninterrupted)
    killed = tmp_path / "killed"
    env = dict(os.environ)
    process = subprocess.Popen(_spf(["run", *SCENE, "--out", str(killed),
                                     "--checkpoint-every", CHECKPOINT_EVERY]), env=env,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + KILL_WAIT_S
    while not checkpoint_files(killed / "checkpoints"):
        assert process.poll() is None, "the run ended before writing a checkpoint"
        assert time.monotonic() < deadline, "no checkpoint appeared"
        time.sleep(0.01)
    process.send_signal(signal.SIGKILL)
    process.wait()
    assert process.returncode == -signal.SIGKILL
    assert not (killed / "metrics.json").exists(), "the run finished before it was killed"
    final = sorted(uninterrupted.glob("snapshot_*.hdf5"))[-1].name
    assert not (killed / final).exists()

    resumed = subprocess.run(_spf(["run", *SCENE, "--out", str(killed), "--resume",
                                   "--checkpoint-every", CHECKPOINT_EVERY]), env=env,
                             capture_output=True, text=True)
    assert resumed.returncode in (0, 1), resumed.stderr  # 1: a Sedov-16 check fails (known)
    assert "resuming sedov from" in resumed.stderr
    names = sorted(p.name for p in uninterrupted.glob("snapshot_*.hdf5"))
    assert names == sorted(p.name for p in killed.glob("snapshot_*.hdf5"))
    for name in names:
        a, b = _datasets(uninterrupted / name), _datasets(killed / name)
        assert a.keys() == b.keys()
        for key in a:
            assert np.array_equal(a[key], b[key]), f"{name}: {key} differs after the restart"


def _noisy_box(n=600, seed=3):
    rng = np.random.default_rng(seed)
    return Particles(rng.random((n, 3)), 0.2 * rng.standard_normal((n, 3)), np.full(n, 1.0 / n),
                     rng.uniform(0.5, 1.5, n))


def test_resume_from_every_checkpoint_is_bit_identical(tmp_path):
    """In-process: resuming from any checkpoint reproduces the final particles and the
    Conservation record of the uninterrupted run exactly."""
    physics = [Hydro(), Conservation()]
    box = Box((1.0, 1.0, 1.0))
    reference = run(_noisy_box(), box, physics, 0.1, progress=False)
    checkpoint = Checkpointing(tmp_path, every_steps=9, keep=100)
    again = run(_noisy_box(), box, physics, 0.1, progress=False, checkpoint=checkpoint)
    files = checkpoint_files(tmp_path)
    assert len(files) == (reference.steps - 1) // 9  # none after the final output
    for path in files:
        resumed = run(_noisy_box(), box, physics, 0.1, progress=False, resume=path)
        assert resumed.resumed_from_step == int(path.stem.split("_")[1])
        for name in ("position", "velocity", "internal_energy", "density", "smoothing_length"):
            assert np.array_equal(getattr(resumed.particles, name),
                                  getattr(reference.particles, name)), (path.name, name)
        for key, value in reference.records["conservation"].items():
            assert np.array_equal(resumed.records["conservation"][key], value), (path.name, key)
        assert np.array_equal(resumed.dt_history, reference.dt_history)
    assert np.array_equal(again.particles.position, reference.particles.position)


def test_resume_refuses_a_checkpoint_of_another_run(tmp_path):
    box = Box((1.0, 1.0, 1.0))
    run(_noisy_box(), box, [Hydro()], 0.05, progress=False,
        checkpoint=Checkpointing(tmp_path, every_steps=3))
    path = checkpoint_files(tmp_path)[-1]
    with pytest.raises(CheckpointError, match="courant"):
        run(_noisy_box(), box, [Hydro(courant=0.2)], 0.05, progress=False, resume=path)
    with pytest.raises(CheckpointError, match="t_end"):
        run(_noisy_box(), box, [Hydro()], 0.06, progress=False, resume=path)
    state, terms, attrs = read_checkpoint(path)
    assert attrs["format"] == "spf-checkpoint" and state["step"] == attrs["step"]
    assert terms[0]["state"]["pairs"] is not None or state["cell_order"] is None


def test_checkpoints_keep_the_two_newest(tmp_path):
    run(_noisy_box(), Box((1.0, 1.0, 1.0)), [Hydro()], 0.05, progress=False,
        checkpoint=Checkpointing(tmp_path, every_steps=2))
    files = checkpoint_files(tmp_path)
    assert len(files) == 2
    assert not list(tmp_path.glob("*.tmp"))


@pytest.mark.parametrize("text, expected", [("500", (500, None)), ("600s", (None, 600.0)),
                                            ("10m", (None, 600.0)), ("1h", (None, 3600.0))])
def test_checkpoint_interval_parses(text, expected):
    assert parse_interval(text) == expected


@pytest.mark.parametrize("text", ["0", "-5", "abc", "10x", "0s", "infs", ""])
def test_bad_checkpoint_interval_names_the_value(text):
    with pytest.raises(ValueError, match="--checkpoint-every"):
        parse_interval(text)


def test_a_bad_checkpoint_interval_is_a_usage_error_before_any_work(tmp_path):
    out = tmp_path / "run"
    result = subprocess.run(_spf(["run", *SCENE, "--out", str(out), "--checkpoint-every",
                                  "soon"]), capture_output=True, text=True)
    assert result.returncode == 2
    assert "--checkpoint-every expects" in result.stderr and "'soon'" in result.stderr
    assert not out.exists()


def test_resume_with_other_parameters_is_a_usage_error_naming_them(tmp_path):
    from comparisons.harness.runner import SceneError

    scene = get_scene("sedov")
    run_scene(scene, {"resolution": 16, "t_end": 0.004}, tmp_path, checkpoint_every="2")
    with pytest.raises(SceneError, match=r"parameters.t_end: stored 0.004, now 0.005"):
        run_scene(scene, {"resolution": 16, "t_end": 0.005}, tmp_path, resume=True)
