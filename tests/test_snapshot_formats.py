"""The reader's formats (issue 13): SWIFT's plural names, SWIFT's and GADGET's Units groups, box
sizes scalar or per axis, snapshots split over several files, and Phantom dumps recognised."""

import shutil

import h5py
import numpy as np
import pytest

from reference import peers
from spf.errors import InputError
from spf.particles import Box, Particles
from spf.phantom_reader import code_of, is_phantom_dump
from spf.snapshot import read_initial_conditions, write_snapshot
from spf.snapshot_reader import snapshot_problems
from spf.units import UnitSystem


def test_swift_plural_names_are_read_as_the_gadget_fields():
    particles, box, time, info = read_initial_conditions(peers.path("sod", 32))
    swift = peers.load(peers.path("sod", 32))
    assert np.array_equal(particles.density, swift["density"])
    assert np.array_equal(particles.pressure, swift["pressure"])
    assert np.array_equal(particles.smoothing_length, swift["smoothing_length"])
    assert np.array_equal(particles.internal_energy, swift["internal_energy"])
    assert {"density", "pressure", "smoothing_length"} <= set(info["present"][0])
    assert box == Box((2.0, 0.5, 0.5)) and time == pytest.approx(0.2)
    assert info["units_stated"] and info["units"].velocity_cm_s == 1.0  # U_L / U_t


def _small(path, box):
    n = 8
    rng = np.random.default_rng(1)
    particles = Particles(rng.uniform(0, 1, (n, 3)), np.zeros((n, 3)), np.full(n, 0.1),
                          np.ones(n), ids=np.arange(n))
    write_snapshot(path, particles, box, 0.5,
                   units=UnitSystem(3.0, 5.0, 7.0, "test"))
    return particles


def test_box_size_scalar_or_per_axis(tmp_path):
    _small(tmp_path / "cube.hdf5", Box((1.0, 1.0, 1.0)))  # spf writes a cubic box as a scalar
    with h5py.File(tmp_path / "cube.hdf5", "r") as f:
        assert np.ndim(f["Header"].attrs["BoxSize"]) == 0
    assert read_initial_conditions(tmp_path / "cube.hdf5")[1] == Box((1.0, 1.0, 1.0))
    _small(tmp_path / "slab.hdf5", Box((2.0, 1.0, 1.5)))
    assert read_initial_conditions(tmp_path / "slab.hdf5")[1] == Box((2.0, 1.0, 1.5))


def test_gadget_units_are_read_and_swift_units_win_only_without_them(tmp_path):
    _small(tmp_path / "u.hdf5", Box((1.0, 1.0, 1.0)))
    units = read_initial_conditions(tmp_path / "u.hdf5")[3]["units"]
    assert (units.length_cm, units.mass_g, units.velocity_cm_s) == (3.0, 5.0, 7.0)
    with h5py.File(tmp_path / "u.hdf5", "r+") as f:
        for name in ("UnitLength_in_cm", "UnitMass_in_g", "UnitVelocity_in_cm_per_s"):
            del f["Units"].attrs[name]
        f["Units"].attrs["Unit time in cgs (U_t)"] = 2.0
    units = read_initial_conditions(tmp_path / "u.hdf5")[3]["units"]
    assert (units.length_cm, units.mass_g, units.velocity_cm_s) == (3.0, 5.0, 1.5)
    with h5py.File(tmp_path / "u.hdf5", "r+") as f:
        f["Units"].attrs["Unit mass in cgs (U_M)"] = -1.0
    assert any("must be positive finite" in line
               for line in snapshot_problems(tmp_path / "u.hdf5"))
    with h5py.File(tmp_path / "u.hdf5", "r+") as f:
        del f["Units"]
    info = read_initial_conditions(tmp_path / "u.hdf5")[3]
    assert not info["units_stated"]


def _parts(tmp_path, parts=2):
    source = tmp_path / "whole.hdf5"
    written = _small(source, Box((1.0, 1.0, 1.0)))
    with h5py.File(source, "r") as f:
        for i, rows in enumerate(np.array_split(np.arange(written.n), parts)):
            with h5py.File(tmp_path / f"snap.{i}.hdf5", "w") as g:
                f.copy(f["Header"], g, "Header")
                f.copy(f["Units"], g, "Units")
                g["Header"].attrs["NumFilesPerSnapshot"] = parts
                g["Header"].attrs["ThisFile"] = i
                counts = np.zeros(6, dtype=np.uint32)
                counts[0] = len(rows)
                g["Header"].attrs["NumPart_ThisFile"] = counts
                for name, data in f["PartType0"].items():
                    g.create_dataset(f"PartType0/{name}", data=data[rows])
    return written


def test_a_split_snapshot_reads_as_one_from_any_part(tmp_path):
    written = _parts(tmp_path, 3)
    for name in ("snap.0.hdf5", "snap.2.hdf5", "snap.hdf5", "snap"):
        particles, _, time, info = read_initial_conditions(tmp_path / name)
        assert np.array_equal(particles.ids, written.ids) and time == 0.5
        assert info["files"] == [str(tmp_path / f"snap.{i}.hdf5") for i in range(3)]


@pytest.mark.parametrize("defect, words", [
    (lambda f: f["Header"].attrs.__setitem__("Time", 0.7), "not parts of one snapshot"),
    (lambda f: f["Header"].attrs.__setitem__("ThisFile", 0), "ThisFile = 0"),
    (lambda f: f["Header"].attrs.__setitem__("BoxSize", 2.0), "differs from part 0"),
    (lambda f: f["PartType0"].__delitem__("ParticleIDs"), "do not carry the same fields"),
])
def test_parts_that_disagree_are_refused(tmp_path, defect, words):
    _parts(tmp_path, 2)
    with h5py.File(tmp_path / "snap.1.hdf5", "r+") as f:
        defect(f)
    with pytest.raises(InputError) as error:
        read_initial_conditions(tmp_path / "snap.0.hdf5")
    assert any(words in line for line in error.value.problems), error.value.problems


def test_parts_whose_counts_do_not_add_up_are_refused(tmp_path):
    _parts(tmp_path, 3)  # 3 + 3 + 2 particles; part 2 replaced by a copy of part 0 (3)
    shutil.copy(tmp_path / "snap.0.hdf5", tmp_path / "snap.2.hdf5")
    with h5py.File(tmp_path / "snap.2.hdf5", "r+") as f:
        f["Header"].attrs["ThisFile"] = 2
        f["PartType0/ParticleIDs"][...] += 100
    with pytest.raises(InputError) as error:
        read_initial_conditions(tmp_path / "snap.0.hdf5")
    assert any("NumPart_Total[0] = 8 but the 3 parts hold 9" in line
               for line in error.value.problems)


def test_phantom_dumps_are_recognised_by_their_capture_pattern(tmp_path):
    assert not is_phantom_dump(peers.path("sod", 32))
    fake = tmp_path / "dump_00000"
    fake.write_bytes(np.array([24, 60769], dtype="<i4").tobytes() + b"\0" * 20)
    assert is_phantom_dump(fake)
    fake.write_bytes(b"\0" * 3)
    assert not is_phantom_dump(fake)


def test_phantom_file_identifier_names_the_code():
    assert code_of("FT:Phantom:2024.0.0:4d6e5a8 (hydro): 01/01/2025") == {
        "Code": "Phantom", "Code Version": "2024.0.0", "Git Revision": "4d6e5a8",
        "file_identifier": "FT:Phantom:2024.0.0:4d6e5a8 (hydro): 01/01/2025"}
    assert code_of("FT:Phantom:Sarracen: 15/12/2026")["Code"] == "Phantom (written by sarracen)"
