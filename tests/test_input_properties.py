"""Property-based tests (hypothesis): malformed arrays and files fed to the Particles constructor
and the snapshot reader end in a clean error (ValueError / spf.errors.InputError naming the
problem), never in a crash or a silent acceptance; well-formed ones are accepted unchanged.

Each example applies at most one defect to a valid input, so the oracle is exact: an input with a
defect must be refused, an input without one must be read back as written.
"""

import tempfile
from pathlib import Path

import h5py
import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from spf.errors import InputError
from spf.particles import Box, Particles
from spf.snapshot import read_initial_conditions, write_snapshot
from spf.snapshot_reader import snapshot_problems

SETTINGS = settings(max_examples=80, deadline=None, derandomize=True,  # CI sees the same examples
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])

FLOAT_FIELDS = ("position", "velocity", "mass", "internal_energy", "smoothing_length",
                "density", "pressure")
# The sign each field must have (Particles.validate); density and pressure need only be finite.
SIGN = {"mass": "positive", "internal_energy": "non_negative", "smoothing_length": "non_negative"}
DEFECTS = ("shape", "rows", "text", "boolean", "complex", "nan", "inf", "sign",
           "duplicate_ids", "float_ids", "wide_ids", "wide_group", "bad_type", "wide_type",
           "group_names")


def valid_arrays(draw, n):
    rng = np.random.default_rng(draw(st.integers(0, 2 ** 32 - 1)))
    return {
        "position": rng.uniform(-5, 5, (n, 3)),
        "velocity": rng.normal(size=(n, 3)),
        "mass": rng.uniform(0.1, 2.0, n),
        "internal_energy": rng.uniform(0.0, 3.0, n),
        "smoothing_length": draw(st.sampled_from([None, "array"])),
        "density": rng.uniform(0.0, 2.0, n) if draw(st.booleans()) else None,
        "pressure": rng.normal(size=n) if draw(st.booleans()) else None,
        "ids": rng.permutation(n).astype(np.int64) * 3 + 11 if draw(st.booleans()) else None,
        "group": rng.integers(0, 3, n).astype(np.int32) if draw(st.booleans()) else None,
        "particle_type": rng.integers(0, 2, n).astype(np.int32) if draw(st.booleans()) else None,
        "group_names": {0: "medium", 1: "clump"} if draw(st.booleans()) else {},
    }


@st.composite
def particle_inputs(draw):
    """(kwargs, defect or None)."""
    n = draw(st.integers(0, 12))
    kwargs = valid_arrays(draw, n)
    if kwargs["smoothing_length"] == "array":
        kwargs["smoothing_length"] = np.linspace(0.0, 1.0, n)
    if draw(st.booleans()):
        kwargs["mass"] = float(draw(st.floats(0.01, 10.0)))  # a scalar broadcasts
    defect = draw(st.sampled_from((None,) + DEFECTS))
    field = draw(st.sampled_from(FLOAT_FIELDS))
    index = draw(st.integers(0, max(n - 1, 0)))
    value = kwargs[field]
    if value is None or np.ndim(value) == 0:
        value = np.ones((n, 3) if field in ("position", "velocity") else n)
    value = np.array(value, dtype=np.float64)
    if defect == "shape":
        value = np.ones((n, 2))  # (N, 2): neither a vector (N, 3) nor a scalar (N,)
    elif defect == "rows":
        value = np.concatenate([value, value[:1] if n else np.ones((1,) + value.shape[1:])])
    elif defect == "text":
        value = value.astype(str)
    elif defect == "boolean":
        value = value > 0
    elif defect == "complex":
        value = value + 1j
    elif defect in ("nan", "inf", "sign"):
        if n == 0:
            return kwargs, None
        if defect == "sign":
            if field not in SIGN:
                return kwargs, None
            value.reshape(n, -1)[index] = -1.0 if SIGN[field] == "non_negative" else 0.0
        else:
            value.reshape(n, -1)[index] = np.nan if defect == "nan" else -np.inf
    if defect in (None, "duplicate_ids", "float_ids", "wide_ids", "wide_group", "bad_type",
                  "wide_type", "group_names"):
        value = kwargs[field]
    kwargs[field] = value
    if defect == "duplicate_ids":
        if n < 2:
            return kwargs, None
        ids = np.arange(n, dtype=np.int64)
        ids[index if index > 0 else 1] = 0
        kwargs["ids"] = ids
    elif defect == "float_ids":
        kwargs["ids"] = np.arange(n, dtype=np.float64)
    elif defect == "wide_ids":
        kwargs["ids"] = np.arange(n, dtype=np.uint64) + np.uint64(2 ** 63)
        if n == 0:
            return kwargs, None
    elif defect == "wide_group":
        kwargs["group"] = np.full(n, 2 ** 40, dtype=np.int64)
        if n == 0:
            return kwargs, None
    elif defect == "bad_type":
        kwargs["particle_type"] = np.full(n, 2, dtype=np.int32)
        if n == 0:
            return kwargs, None
    elif defect == "wide_type":
        kwargs["particle_type"] = np.full(n, 2 ** 32, dtype=np.int64)  # would wrap to 0 (gas)
        if n == 0:
            return kwargs, None
    elif defect == "group_names":
        kwargs["group_names"] = draw(st.sampled_from([["medium"], {"0": "medium"}, {0: 5}]))
    return kwargs, defect


@SETTINGS
@given(particle_inputs())
def test_particles_refuse_every_defect_cleanly_and_accept_the_rest(case):
    kwargs, defect = case
    if defect is None:
        particles = Particles(**kwargs)
        assert np.array_equal(particles.position, np.asarray(kwargs["position"], float))
        assert particles.position.dtype == np.float64 and particles.ids.dtype == np.int64
        assert len(np.unique(particles.ids)) == particles.n
    else:
        with pytest.raises(ValueError, match=r"Particles\."):
            Particles(**kwargs)


# --- the snapshot reader --------------------------------------------------------------------

def base_snapshot(path, n_gas, n_dm, seed):
    rng = np.random.default_rng(seed)
    n = n_gas + n_dm
    ptype = np.r_[np.zeros(n_gas, np.int32), np.ones(n_dm, np.int32)]
    particles = Particles(rng.uniform(0, 1, (n, 3)) * [2.0, 1.0, 1.0],
                          rng.normal(size=(n, 3)), rng.uniform(0.5, 1.0, n),
                          np.where(ptype == 0, rng.uniform(0.1, 1.0, n), 0.0),
                          smoothing_length=rng.uniform(0.1, 0.2, n), ids=np.arange(n) + 100,
                          particle_type=ptype, group_names={0: "medium"})
    write_snapshot(path, particles, Box((2.0, 1.0, 1.0)), 0.5)
    return particles


def _set(attrs, name, value):
    attrs[name] = value  # replaces the attribute whatever its old shape


def _replace(group, name, data):
    del group[name]
    group.create_dataset(name, data=data)


FILE_DEFECTS = {
    # name: (action on the open file(rng, f, n_gas), still valid?)
    "nothing": (lambda r, f, n: None, True),
    "drop SmoothingLength": (lambda r, f, n: f["PartType0"].pop("SmoothingLength"), True),
    "drop Density and Pressure": (lambda r, f, n: (f["PartType0"].pop("Density"),
                                                   f["PartType0"].pop("Pressure")), True),
    "drop GroupIDs": (lambda r, f, n: f["PartType0"].pop("GroupIDs"), True),
    "drop Coordinates": (lambda r, f, n: f["PartType0"].pop("Coordinates"), False),
    "drop Velocities": (lambda r, f, n: f["PartType0"].pop("Velocities"), False),
    "drop Masses": (lambda r, f, n: f["PartType0"].pop("Masses"), False),
    "drop InternalEnergy": (lambda r, f, n: f["PartType0"].pop("InternalEnergy"), False),
    "drop Header": (lambda r, f, n: f.pop("Header"), False),
    "drop BoxSize": (lambda r, f, n: f["Header"].attrs.__delitem__("BoxSize"), False),
    "drop PartType0": (lambda r, f, n: f.pop("PartType0"), None),  # valid if PartType1 remains
    "BoxSize 0": (lambda r, f, n: _set(f["Header"].attrs, "BoxSize", 0.0), False),
    "BoxSize negative": (lambda r, f, n: _set(f["Header"].attrs, "BoxSize", [-2.0, 1, 1]),
                         False),
    "BoxSize two values": (lambda r, f, n: _set(f["Header"].attrs, "BoxSize", [2.0, 1.0]),
                           False),
    "NaN mass": (lambda r, f, n: f["PartType0/Masses"].__setitem__(int(r.integers(n)), np.nan),
                 False),
    "zero mass": (lambda r, f, n: f["PartType0/Masses"].__setitem__(int(r.integers(n)), 0.0),
                  False),
    "negative u": (lambda r, f, n: f["PartType0/InternalEnergy"].__setitem__(
        int(r.integers(n)), -r.uniform(1e-9, 1.0)), False),
    "negative h": (lambda r, f, n: f["PartType0/SmoothingLength"].__setitem__(
        int(r.integers(n)), -0.1), False),
    "inf position": (lambda r, f, n: f["PartType0/Coordinates"].__setitem__(
        (int(r.integers(n)), int(r.integers(3))), np.inf), False),
    "outside the box": (lambda r, f, n: f["PartType0/Coordinates"].__setitem__(
        (int(r.integers(n)), int(r.integers(3))), r.choice([-0.5, 2.5])), False),
    "duplicate id": (lambda r, f, n: f["PartType0/ParticleIDs"].__setitem__(0, 100 + n - 1)
                     if n > 1 else f["PartType0/ParticleIDs"].__setitem__(0, 100 + n), False),
    "masses 2-d": (lambda r, f, n: _replace(f["PartType0"], "Masses", np.ones((n, 2))), False),
    "coordinates (n, 2)": (lambda r, f, n: _replace(f["PartType0"], "Coordinates",
                                                    np.ones((n, 2))), False),
    "one mass short": (lambda r, f, n: _replace(f["PartType0"], "Masses", np.ones(n - 1)),
                       False),
    "text ids": (lambda r, f, n: _replace(f["PartType0"], "ParticleIDs",
                                          np.array([b"x"] * n)), False),
    "float ids": (lambda r, f, n: _replace(f["PartType0"], "ParticleIDs",
                                           np.arange(n, dtype=float)), False),
    "Masses a group": (lambda r, f, n: (f["PartType0"].pop("Masses"),
                                        f["PartType0"].create_group("Masses")), False),
    "PartType4": (lambda r, f, n: f.create_group("PartType4").create_dataset(
        "Coordinates", data=np.zeros((1, 3))), False),
    "count mismatch": (lambda r, f, n: _set(
        f["Header"].attrs, "NumPart_ThisFile", np.array([n + 1, 0, 0, 0, 0, 0], np.uint32)), False),
    "two files": (lambda r, f, n: _set(f["Header"].attrs, "NumFilesPerSnapshot", 2), False),
}


@SETTINGS
@given(defect=st.sampled_from(sorted(FILE_DEFECTS)), n_gas=st.integers(1, 6),
       n_dm=st.integers(0, 3), seed=st.integers(0, 1000))
def test_the_reader_refuses_every_defective_file_cleanly_and_reads_the_rest(defect, n_gas,
                                                                         n_dm, seed):
    # one gas particle and no dark matter leave no second id to duplicate
    assume(not (defect == "duplicate id" and n_gas == 1 and n_dm == 0))
    action, valid = FILE_DEFECTS[defect]
    if valid is None:
        valid = n_dm > 0
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "ic.hdf5"
        written = base_snapshot(path, n_gas, n_dm, seed)
        with h5py.File(path, "r+") as f:
            action(np.random.default_rng(seed), f, n_gas)
        problems = snapshot_problems(path)
        if valid:
            assert problems == []
            particles, box, time, _ = read_initial_conditions(path)
            assert time == 0.5 and box == Box((2.0, 1.0, 1.0))
            kept = np.isin(written.ids, particles.ids)
            assert np.array_equal(np.sort(particles.ids), np.sort(written.ids[kept]))
        else:
            assert problems and all(str(path) in line for line in problems)
            with pytest.raises(InputError) as error:
                read_initial_conditions(path)
            assert error.value.problems == problems


@SETTINGS
@given(content=st.binary(max_size=2048), signature=st.booleans())
def test_arbitrary_bytes_are_refused_cleanly(content, signature):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "junk.hdf5"
        path.write_bytes((b"\x89HDF\r\n\x1a\n" if signature else b"") + content)
        with pytest.raises(InputError) as error:
            read_initial_conditions(path)
        assert all(str(path) in line for line in error.value.problems)


@SETTINGS
@given(fraction=st.floats(0.0, 0.999), n_gas=st.integers(1, 50))
def test_a_truncated_snapshot_is_refused_cleanly(fraction, n_gas):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "cut.hdf5"
        base_snapshot(path, n_gas, 0, 1)
        size = path.stat().st_size
        with open(path, "r+b") as f:
            f.truncate(int(fraction * size))
        with pytest.raises(InputError):
            read_initial_conditions(path)
