"""spf score --scene drag_decelerating: the clump found by its ids in a snapshot series, V(t)
measured, R_eff fitted and held to the paper's Tables (issue 13). Known answer: a synthetic
series whose clump slows exactly by eq. 1 with a chosen R_eff must give that R_eff back."""

import json

import h5py
import numpy as np
import pytest

from comparisons.drag import setup
from comparisons.harness import cli
from comparisons.harness.runner import resolve_params
from comparisons.scenes import drag_decelerating
from reference import drag as drag_law
from spf.particles import Box, Particles
from spf.snapshot import write_snapshot

R_TRUE_MPC = 0.15  # the synthetic clump's effective radius
SNAPSHOTS = 12
# the series is eq. 1 integrated at rtol 1e-11: the fit returns R_eff to its own tolerance
FIT_RELATIVE_TOLERANCE = 1e-3


def _series(folder, groups_in_first_only=True, velocity_kms=None):
    """A run of the scene's default model as another code would write it: hot particles at
    rest, the clump (GroupIDs only in the t = 0 file, as SWIFT keeps none) moving at the V(t)
    of eq. 1 for R_eff = R_TRUE_MPC with the printed a0 = 1e-9 cm."""
    p = resolve_params(drag_decelerating, {})
    rng = np.random.default_rng(3)
    n_hot, n_clump, length = setup.hot_particle_count(p), p.n_clump, p.box_mpc
    units = setup.UNITS
    times = np.linspace(0.0, p.t_end, SNAPSHOTS)
    fine = np.linspace(0.0, p.t_end, 4001)
    v_fine = drag_law.decelerating_velocity(
        fine * units.time_s, R_TRUE_MPC * drag_law.MEGAPARSEC,
        (velocity_kms or p.velocity_kms) * units.velocity_cm_s,
        p.clump_mass_msun * drag_law.SOLAR_MASS, p.hot_density_gcc, p.temperature_k,
        particle_diameter=drag_law.A0_PRINTED) / units.velocity_cm_s
    travelled = np.concatenate([[0.0], np.cumsum(0.5 * (v_fine[1:] + v_fine[:-1])
                                                 * np.diff(fine))])
    hot = rng.uniform(0.0, length, (n_hot, 3))
    ball = rng.normal(0.0, 0.003, (n_clump, 3))
    rho_hot = p.hot_density_gcc / units.density_g_cm3
    mass = np.concatenate([np.full(n_hot, rho_hot * length ** 3 / n_hot),
                           np.full(n_clump, p.clump_mass_msun / 1e10 / n_clump)])
    paths = []
    for k, t in enumerate(times):
        centre = np.array([p.start_fraction * length + np.interp(t, fine, travelled),
                           0.5 * length, 0.5 * length])
        velocity = np.zeros((n_hot + n_clump, 3))
        velocity[n_hot:, 0] = np.interp(t, fine, v_fine)
        particles = Particles(np.vstack([hot, centre + ball]) % length, velocity, mass,
                              np.ones(n_hot + n_clump),
                              smoothing_length=np.concatenate([np.full(n_hot, 0.09),
                                                               np.full(n_clump, 0.036)]),
                              density=np.concatenate([np.full(n_hot, rho_hot),
                                                      np.full(n_clump, 1e3 * rho_hot)]),
                              ids=np.arange(n_hot + n_clump) + 1,
                              group=np.r_[np.zeros(n_hot), np.ones(n_clump)].astype(np.int32))
        path = folder / f"out_{k:04d}.hdf5"
        write_snapshot(path, particles, Box((length,) * 3), t, units=units)
        with h5py.File(path, "r+") as f:
            del f["Code"]
            f.create_group("Code").attrs.update({"Code": "TestCode", "Code Version": "0.1",
                                                 "Git Revision": "abc"})
            if groups_in_first_only and k:
                del f["PartType0/GroupIDs"]
        paths.append(path)
    return paths, p


def _score(argv, capsys):
    code = cli.main(["score", "--scene", "drag_decelerating", *map(str, argv)])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_a_clump_slowing_by_eq1_gives_its_r_eff_back(tmp_path, capsys):
    paths, p = _series(tmp_path)
    code, out, err = _score([*paths, "--out", tmp_path / "s"], capsys)
    assert code in (0, 1), err
    assert "TestCode 0.1" in out
    summary = json.loads((tmp_path / "s" / "metrics.json").read_text())
    rows = {r["check"]: r for r in summary["checks"]}
    assert rows["R_eff"]["measured"] == pytest.approx(R_TRUE_MPC, rel=FIT_RELATIVE_TOLERANCE)
    assert rows["clump slows down (V_end / V_0)"]["passed"] is True
    tables = [r for r in summary["checks"] if " vs Table " in r["check"]]
    judged = [r for r in tables if r["kind"] != "info"]
    # the x1 Mach 1 model is in Tables 1 and 2, four columns each, judged as the tier judges a
    # model; the run's own Table rows and the alternative reading's are info
    assert [r["check"] for r in judged][:2] == ["R_eff [Mpc] vs Table 1, Mach 1, x1",
                                                "R_eff / h_clump vs Table 1, Mach 1, x1"]
    assert len(judged) == 8
    model = rows["R_eff [Mpc] vs Table 1, Mach 1, x1"]
    assert model["measured"] == pytest.approx(R_TRUE_MPC, rel=FIT_RELATIVE_TOLERANCE)
    assert model["expected"] == 0.19  # Tittley et al. 2001 Table 1, Mach 1, x1
    assert rows["run length: clump travel after the transient / h_ij"]["kind"] == "lower_bound"
    assert "clump: half-mass radius at the end" in rows
    # not spf's file: h from the density with the scene's N_SPH, floored at h_min as spf's is
    assert rows["h_clump"]["measured"] == pytest.approx(p.h_min_kpc * setup.KPC)
    assert summary["code"]["name"] == "TestCode"
    assert "GroupIDs = 1" in summary["clump_ids"]
    assert (tmp_path / "s" / "drag_score.png").stat().st_size > 0


def test_an_external_files_h_is_floored_per_group_as_spf_floors_it(tmp_path, capsys):
    # the hot medium has its own floor (setup.medium_h_floor, a multiple of h_min); raised
    # above the medium's density h, the hot h must be that floor while the clump keeps h_min,
    # and the note must say so; floored at h_min for both, h_hot would be the density h
    paths, p = _series(tmp_path)
    floor = 3.0
    code, _, err = _score([*paths, "--set", f"medium_h_floor={floor:g}", "--out", tmp_path / "s"],
                          capsys)
    assert code in (0, 1), err
    summary = json.loads((tmp_path / "s" / "metrics.json").read_text())
    rows = {r["check"]: r for r in summary["checks"]}
    assert rows["h_hot"]["measured"] == pytest.approx(floor * p.h_min_kpc * setup.KPC)
    assert rows["h_clump"]["measured"] == pytest.approx(p.h_min_kpc * setup.KPC)
    assert any(f"the hot medium's floor {floor * p.h_min_kpc:g} kpc" in note
               for note in summary["notes"])


def test_the_clump_can_be_named_by_an_ids_file(tmp_path, capsys):
    paths, p = _series(tmp_path)
    with h5py.File(paths[0], "r+") as f:
        del f["PartType0/GroupIDs"]
    code, _, err = _score([*paths, "--out", tmp_path / "a"], capsys)
    assert code == 2 and "--ids FILE" in err
    n_hot = setup.hot_particle_count(p)
    (tmp_path / "clump.txt").write_text(" ".join(map(str, range(n_hot + 1, n_hot + 101))))
    code, _, err = _score([*paths, "--ids", tmp_path / "clump.txt", "--out", tmp_path / "b"],
                          capsys)
    assert code in (0, 1), err


def test_a_series_that_is_not_the_model_is_refused(tmp_path, capsys):
    paths, p = _series(tmp_path, velocity_kms=600.0)
    code, _, err = _score([*paths, "--out", tmp_path / "a"], capsys)
    assert code == 2 and "launches it at (484, 0, 0)" in err
    code, _, err = _score([paths[0], paths[-1], "--set", "velocity_kms=600", "--out",
                           tmp_path / "b"], capsys)
    assert code == 2 and "t = 0.00247934, but scene drag_decelerating is judged at t = 0.002" in err  # travel / V
    code, _, err = _score([*paths[-3:], paths[0], "--out", tmp_path / "c"], capsys)
    assert code == 2 and "the fit of R_eff needs at least 5" in err
    code, _, err = _score([*paths, "--set", "n_hot=12000", "--out", tmp_path / "d"], capsys)
    assert code == 2 and "holds 13,100 particles, but scene drag_decelerating" in err
