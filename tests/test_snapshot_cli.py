"""Snapshots (round trip, other readers, restart), the glass cache and the CLI contract."""

import json
import subprocess
import sys

import h5py
import numpy as np
import pytest

from comparisons.scenes import glass
from comparisons.harness.cli import main
from comparisons.harness.runner import run_scene
from spf.integrator import run
from spf.particles import Box, Particles
from spf.physics import Hydro
from spf.snapshot import read_snapshot, write_snapshot
from spf.units import MPC_1E10MSUN_KMS

GLASS_SCATTER_TOLERANCE = 0.01  # issue 2: rms density scatter of a 16^3 glass below 1 %
GLASS_DENSITY_RMS_TOLERANCE = 0.02  # issue 2: SPH density of a relaxed glass within 2 % rms

FIELDS = ("position", "velocity", "mass", "internal_energy", "smoothing_length", "density",
          "pressure", "ids", "group", "particle_type")


def sample_particles(n=300, seed=5):
    rng = np.random.default_rng(seed)
    ptype = np.zeros(n, np.int32)
    ptype[-20:] = 1
    return Particles(rng.random((n, 3)), rng.standard_normal((n, 3)), rng.uniform(1, 2, n),
                     rng.uniform(0, 1, n), smoothing_length=rng.uniform(0.1, 0.2, n),
                     density=rng.uniform(1, 2, n), pressure=rng.uniform(1, 2, n),
                     ids=np.arange(n) + 1000, group=(np.arange(n) % 3).astype(np.int32),
                     particle_type=ptype, group_names={0: "medium", 1: "clump", 2: "other"})


def test_snapshot_round_trip_is_bit_identical(tmp_path):
    particles = sample_particles()
    box = Box((2.0, 0.5, 0.5))
    particles.position *= box.lengths  # inside the box, which the reader checks
    path = write_snapshot(tmp_path / "s.hdf5", particles, box, 0.25,
                          units=MPC_1E10MSUN_KMS, parameters={"alpha": 1.0, "tag": "x"},
                          code={"symmetrisation": "arithmetic"})
    back, box_back, time, info = read_snapshot(path)
    order = np.argsort(back.ids)
    back = back.take(order)
    for name in FIELDS:
        if name in ("internal_energy", "smoothing_length", "density", "pressure"):
            gas = particles.particle_type == 0
            assert np.array_equal(getattr(back, name)[gas], getattr(particles, name)[gas]), name
        else:
            assert np.array_equal(getattr(back, name), getattr(particles, name)), name
    assert box_back == box and time == 0.25
    assert back.group_names == particles.group_names
    assert info["units"].length_cm == MPC_1E10MSUN_KMS.length_cm
    assert info["parameters"]["alpha"] == 1.0
    assert info["code"]["symmetrisation"] == "arithmetic"
    with h5py.File(path) as f:
        assert list(f["Header"].attrs["NumPart_Total"]) == [280, 20, 0, 0, 0, 0]
        assert f["Header"].attrs["BoxSize"].shape == (3,)  # non-cubic: SWIFT's three floats
        assert "Units" in f and "Parameters" in f and "Code" in f
    assert not list(tmp_path.glob("*.tmp"))


def test_cubic_box_size_is_a_scalar_as_gadget_writes_it(tmp_path):
    path = write_snapshot(tmp_path / "c.hdf5", sample_particles(), Box((1.0, 1.0, 1.0)), 0.0)
    with h5py.File(path) as f:
        assert np.ndim(f["Header"].attrs["BoxSize"]) == 0


def test_pynbody_reads_a_snapshot(tmp_path):
    pynbody = pytest.importorskip("pynbody")
    particles = sample_particles()
    path = write_snapshot(tmp_path / "snap.hdf5", particles, Box((1.0, 1.0, 1.0)), 0.5)
    snap = pynbody.load(str(path))
    gas = particles.particle_type == 0
    assert len(snap.gas) == gas.sum() and len(snap.dm) == (~gas).sum()
    assert np.allclose(np.sort(np.asarray(snap.gas["mass"])), np.sort(particles.mass[gas]))
    x = np.asarray(snap.gas["pos"])[:, 0]
    assert np.allclose(np.sort(x), np.sort(particles.position[gas, 0]))


def test_failed_write_leaves_no_file(tmp_path, monkeypatch):
    def disk_full(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(h5py.Group, "create_dataset", disk_full)
    with pytest.raises(OSError, match="disk full"):
        write_snapshot(tmp_path / "bad.hdf5", sample_particles(), Box((1.0, 1.0, 1.0)), 0.0)
    assert list(tmp_path.iterdir()) == []


def test_invalid_particles_write_no_file(tmp_path):
    particles = sample_particles()
    particles.mass[7] = -1.0
    with pytest.raises(ValueError, match=r"mass\[7\]"):
        write_snapshot(tmp_path / "bad.hdf5", particles, Box((1.0, 1.0, 1.0)), 0.0)
    assert list(tmp_path.iterdir()) == []


def test_snapshot_as_initial_conditions_reproduces_the_run(tmp_path):
    rng = np.random.default_rng(2)
    n = 800
    particles = Particles(rng.random((n, 3)), 0.1 * rng.standard_normal((n, 3)),
                          np.full(n, 1.0 / n), np.full(n, 1.0))
    box = Box((1.0, 1.0, 1.0))
    physics = [Hydro(smoothing="exact")]
    first = run(particles, box, physics, 0.02, progress=False)
    path = write_snapshot(tmp_path / "ic.hdf5", particles, box, 0.0)
    ic, box2, _, _ = read_snapshot(path)
    second = run(ic, box2, physics, 0.02, progress=False)
    a = first.particles.take(np.argsort(first.particles.ids))
    b = second.particles.take(np.argsort(second.particles.ids))
    assert first.steps == second.steps
    assert np.array_equal(a.position, b.position) and np.array_equal(a.velocity, b.velocity)


@pytest.fixture
def glass_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("SPF_CACHE_DIR", str(tmp_path / "cache"))
    return tmp_path / "cache"


def test_glass_is_uniform_and_cached(glass_cache):
    particles, hit = glass.cached_glass(n_per_side=16)
    assert not hit
    assert glass.density_scatter(particles) < GLASS_SCATTER_TOLERANCE
    assert np.sqrt(np.mean((particles.density - 1.0) ** 2)) < GLASS_DENSITY_RMS_TOLERANCE
    again, hit = glass.cached_glass(n_per_side=16)
    assert hit
    assert np.array_equal(again.position, particles.position)
    other, hit = glass.cached_glass(n_per_side=16, seed=1, t_end=0.1)
    assert not hit  # a different key is a different glass


def test_cli_run_writes_outputs(tmp_path, capsys):
    out = tmp_path / "run"
    code = main(["run", "glass", "--set", "n_per_side=8", "--set", "t_end=0.2",
                 "--set", "n_sph=32", "--out", str(out)])
    assert code in (0, 1)
    metrics = json.loads((out / "metrics.json").read_text())
    for key in ("checks", "wall_s", "steps", "n_particles", "git_revision"):
        assert key in metrics
    for row in metrics["checks"]:
        assert set(row) >= {"check", "measured", "expected", "tolerance", "units", "passed",
                            "reference"}
    params = json.loads((out / "params.json").read_text())
    assert params["parameters"]["n_per_side"] == 8
    snapshots = sorted(out.glob("snapshot_*.hdf5"))
    assert len(snapshots) == 2  # the initial and the final state
    # The final snapshot as initial conditions of a new run.
    code = main(["run", "glass", "--ic", str(snapshots[-1]), "--set", "t_end=0.01",
                 "--set", "n_sph=32", "--out", str(tmp_path / "again")])
    assert code in (0, 1)


@pytest.mark.parametrize("argv, message", [
    (["run", "glass", "--set", "bogus=1"], "has no parameter 'bogus'"),
    (["run", "glass", "--set", "symmetrisation=median"], "unknown symmetrisation 'median'"),
    (["run", "no_such_scene"], "unknown scene 'no_such_scene'"),
    (["run", "glass", "--set", "n_per_side=many"], "expects int"),
])
def test_cli_usage_errors_exit_2_and_write_nothing(tmp_path, capsys, argv, message):
    out = tmp_path / "out"
    assert main(argv + ["--out", str(out)]) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


def test_console_script_help():
    for command in ([], ["scenes"], ["run"], ["verify"]):
        result = subprocess.run([sys.executable, "-m", "comparisons.harness.cli", *command, "--help"],
                                capture_output=True, text=True)
        assert result.returncode == 0 and "usage" in result.stdout
