"""spf score: another code's snapshots judged by the scenes' own metrics (issue 13).

The SWIFT snapshots of reference/peers are scored through the command line and must give the
values reference/peers/README.md publishes; spf's own snapshots scored must repeat ``spf run``'s
rows exactly; split files, other units and Phantom dumps of the same state must score the same;
a file that is not the scene's is exit 2 with a message saying what was found and expected.
"""

import json
import math
import shutil

import h5py
import numpy as np
import pandas as pd
import pytest

from comparisons.harness import cli
from comparisons.harness.score import scene_smoothing_length, score_snapshots
from reference import peers

# The README prints three significant figures; 1 % covers its rounding (issue 13).
README_RELATIVE_TOLERANCE = 0.01
# reference/peers/README.md, "Measured on the same particles" (L1 per particle, 0.6 < x < 1.5).
README_SOD_L1 = {
    ("minimal", 32): {"density": 0.0222, "velocity": 0.0553, "pressure": 0.0251},
    ("sphenix", 32): {"density": 0.0232, "velocity": 0.0579, "pressure": 0.0254},
    ("minimal", 64): {"density": 0.0133, "velocity": 0.0368, "pressure": 0.0162},
    ("sphenix", 64): {"density": 0.0142, "velocity": 0.0409, "pressure": 0.0162}}
# reference/peers/README.md, Sedov: peak radius / R, binned peak, |energy change| (two figures:
# README_ENERGY_RELATIVE_TOLERANCE covers their rounding).
README_SEDOV = {("minimal", 16): (0.907, 1.56, 1.2e-3), ("sphenix", 16): (0.935, 1.44, 2.6e-3),
                ("minimal", 32): (0.935, 2.35, 5.1e-4), ("sphenix", 32): (0.964, 1.95, 3.6e-4)}
README_ENERGY_RELATIVE_TOLERANCE = 0.05
# The SWIFT revision each resolution's files carry (reference/peers/README.md)
SWIFT_REVISION = {32: "v2026.04-57-g8a8f0d79-dirty", 16: "v2026.04-57-g8a8f0d79",
                  64: "v2026.04-57-g8a8f0d79"}
SOD_L1_ROWS = {f: f"L1 {f} in 0.6 < x < 1.5" for f in ("density", "velocity", "pressure")}
# float32 fields written and read back, and split or rescaled copies: the same L1 to 1e-6.
SAME_STATE_RELATIVE = 1e-6


def _rows(summary):
    return {r["check"]: r for r in summary["checks"]}


def _score(argv, capsys):
    code = cli.main(["score", *map(str, argv)])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


@pytest.mark.parametrize("scheme, resolution", list(README_SOD_L1))
def test_spf_score_reports_the_swift_sod_l1_of_the_readme(tmp_path, capsys, scheme, resolution):
    snapshot = peers.path("sod", resolution, scheme)
    code, out, err = _score([snapshot, "--scene", "sod", "--out", tmp_path / "s"], capsys)
    assert code == 0, err  # a correct code passes every check it is scored on
    assert "spf / SWIFT" not in out  # the scored code is not called spf
    assert "SWIFT 2026.04" in out and f"resolution {resolution}" in out
    summary = json.loads((tmp_path / "s" / "metrics.json").read_text())
    rows = _rows(summary)
    for field, name in SOD_L1_ROWS.items():
        assert rows[name]["measured"] == pytest.approx(README_SOD_L1[scheme, resolution][field],
                                                       rel=README_RELATIVE_TOLERANCE)
        assert f"{name}:" in out and rows[name]["passed"] is None  # measured: a ranking
    assert summary["code"] == {"name": "SWIFT", "version": "2026.04",
                               "revision": SWIFT_REVISION[resolution], "source": "the file"}
    table = pd.read_csv(tmp_path / "s" / "results.csv")
    assert list(table["check"]) == [r["check"] for r in summary["checks"]]
    assert (tmp_path / "s" / "sod.png").stat().st_size > 0


@pytest.mark.parametrize("scheme, resolution", list(README_SEDOV))
def test_spf_score_reports_the_swift_sedov_blast_of_the_readme(tmp_path, capsys, scheme,
                                                               resolution):
    code, _, err = _score([peers.path("sedov", resolution, scheme), "--scene", "sedov",
                           "--initial", peers.initial_path("sedov", resolution), "--out",
                           tmp_path / "s"], capsys)
    assert code == 0, err  # a correct code passes every check it is scored on
    rows = _rows(json.loads((tmp_path / "s" / "metrics.json").read_text()))
    radius, peak, energy = README_SEDOV[scheme, resolution]
    assert (rows["shock radius r_peak/R"]["measured"],
            rows["binned peak density"]["measured"]) == pytest.approx(
        (radius, peak), rel=README_RELATIVE_TOLERANCE)
    assert rows["total energy drift"]["measured"] == pytest.approx(
        energy, rel=README_ENERGY_RELATIVE_TOLERANCE)


def test_the_code_name_can_be_given(tmp_path, capsys):
    _score([peers.path("sod", 32), "--scene", "sod", "--code", "MyCode", "--code-version",
            "1.2", "--out", tmp_path / "s"], capsys)
    summary = json.loads((tmp_path / "s" / "metrics.json").read_text())
    assert summary["code"]["name"] == "MyCode" and summary["code"]["version"] == "1.2"
    assert summary["case"] == "MyCode 1.2"


def test_spf_scoring_its_own_snapshots_repeats_spf_run(tmp_path, capsys):
    run = tmp_path / "run"
    assert cli.main(["run", "sedov", "--set", "resolution=16", "--out", str(run)]) in (0, 1)
    capsys.readouterr()
    _score([run / "snapshot_0001.hdf5", run / "snapshot_0000.hdf5", "--scene", "sedov",
            "--out", tmp_path / "s"], capsys)
    ran = json.loads((run / "metrics.json").read_text())["checks"]
    scored = json.loads((tmp_path / "s" / "metrics.json").read_text())["checks"]
    assert [r["check"] for r in scored] == [r["check"] for r in ran]
    for a, b in zip(ran, scored):
        assert b["measured"] == pytest.approx(a["measured"], rel=1e-12, abs=1e-15), a["check"]
        assert (b["tolerance"], b["passed"]) == (a["tolerance"], a["passed"]), a["check"]


def _split(source, folder, parts):
    """The snapshot written again as ``parts`` files BASE.i.hdf5, as GADGET/SWIFT split it."""
    with h5py.File(source, "r") as f:
        n = int(f["Header"].attrs["NumPart_Total"][0])
        edges = np.linspace(0, n, parts + 1).astype(int)
        for i in range(parts):
            with h5py.File(folder / f"snap.{i}.hdf5", "w") as g:
                for name in f:
                    if name != "PartType0":
                        f.copy(f[name], g, name)
                counts = np.zeros_like(f["Header"].attrs["NumPart_ThisFile"])
                counts[0] = edges[i + 1] - edges[i]
                g["Header"].attrs["NumPart_ThisFile"] = counts
                g["Header"].attrs["NumFilesPerSnapshot"] = parts
                g["Header"].attrs["ThisFile"] = i
                gas = g.create_group("PartType0")
                for name, dataset in f["PartType0"].items():
                    gas.create_dataset(name, data=dataset[edges[i]:edges[i + 1]])
    return folder / "snap.0.hdf5"


def test_a_snapshot_split_over_several_files_scores_as_one(tmp_path):
    whole = _rows(score_snapshots("sod", [peers.path("sod", 32)])[4])
    first = _split(peers.path("sod", 32), tmp_path, 3)
    for named in (first, tmp_path / "snap.2.hdf5", tmp_path / "snap.hdf5"):
        split = _rows(score_snapshots("sod", [named])[4])
        for name in SOD_L1_ROWS.values():
            assert split[name]["measured"] == pytest.approx(whole[name]["measured"],
                                                            rel=SAME_STATE_RELATIVE)


def test_a_missing_part_is_an_input_error(tmp_path, capsys):
    _split(peers.path("sod", 32), tmp_path, 3)
    (tmp_path / "snap.1.hdf5").unlink()
    code, _, err = _score([tmp_path / "snap.0.hdf5", "--scene", "sod", "--out",
                           tmp_path / "s"], capsys)
    assert code == 2 and "snap.1.hdf5" in err and "NumFilesPerSnapshot = 3" in err


def _rescaled(source, target, length, mass, time):
    """The snapshot in code units of (length cm, mass g, time s), as SWIFT states them."""
    shutil.copy(source, target)
    velocity = length / time
    factors = {"Coordinates": 1 / length, "SmoothingLengths": 1 / length,
               "Velocities": 1 / velocity, "Masses": 1 / mass,
               "InternalEnergies": 1 / velocity ** 2, "Densities": length ** 3 / mass,
               "Pressures": length * time ** 2 / mass}
    with h5py.File(target, "r+") as f:
        for name, factor in factors.items():
            data = f["PartType0"][name][...].astype(np.float64) * factor
            del f["PartType0"][name]
            f["PartType0"].create_dataset(name, data=data)
        f["Header"].attrs["BoxSize"] = f["Header"].attrs["BoxSize"] / length
        f["Header"].attrs["Time"] = f["Header"].attrs["Time"] / time
        f["Units"].attrs["Unit length in cgs (U_L)"] = length
        f["Units"].attrs["Unit mass in cgs (U_M)"] = mass
        f["Units"].attrs["Unit time in cgs (U_t)"] = time
    return target


def test_units_come_from_the_file_and_can_be_overridden(tmp_path, capsys):
    whole = _rows(score_snapshots("sod", [peers.path("sod", 32)])[4])
    other = _rescaled(peers.path("sod", 32), tmp_path / "cgs.hdf5", 3.0, 5.0, 7.0)
    rescaled = _rows(score_snapshots("sod", [other])[4])
    for name in SOD_L1_ROWS.values():
        assert rescaled[name]["measured"] == pytest.approx(whole[name]["measured"],
                                                           rel=SAME_STATE_RELATIVE)
    # told that the values are in the scene's units, the box is 3x too small: not the scene's
    code, _, err = _score([other, "--scene", "sod", "--units", "scene", "--time", repr(0.2 / 7.0),
                           "--out", tmp_path / "s"], capsys)
    assert code == 2 and "the box is periodic 0.666667 x 0.166667 x 0.166667" in err
    assert "has periodic 2 x 0.5 x 0.5" in err
    explicit = _rows(score_snapshots("sod", [other], units=f"3,5,{3 / 7!r}")[4])
    assert explicit[SOD_L1_ROWS["density"]]["measured"] == pytest.approx(
        whole[SOD_L1_ROWS["density"]]["measured"], rel=SAME_STATE_RELATIVE)


def test_a_snapshot_of_another_scene_is_refused_saying_what_was_found(tmp_path, capsys):
    code, _, err = _score([peers.path("sod", 32), "--scene", "sedov", "--out", tmp_path / "a"],
                          capsys)
    assert code == 2 and "9,216 particles" in err and "no resolution" in err
    assert "has periodic 1 x 1 x 1 (at its default resolution)" in err
    assert "t = 0.2, but scene sedov is judged at t = 0.05" in err
    code, _, err = _score([peers.path("sod", 32), "--scene", "sedov", "--resolution", "32",
                           "--out", tmp_path / "b"], capsys)
    assert code == 2
    assert "the box is periodic 2 x 0.5 x 0.5" in err and "has periodic 1 x 1 x 1" in err
    assert "holds 9,216 particles, but scene sedov at resolution 32 has 32,768" in err
    assert "t = 0.2, but scene sedov is judged at t = 0.05" in err
    code, _, err = _score([peers.path("sod", 32), "--scene", "sedov", "--time", "0.2", "--out",
                           tmp_path / "c"], capsys)  # the similarity solution's own limit
    assert code == 2 and "t_end = 0.2 puts the shell r < 1.2 R beyond half the unit box" in err
    assert not any((tmp_path / name).exists() for name in "abc")


def test_a_wrong_time_or_resolution_is_refused(tmp_path, capsys):
    code, _, err = _score([peers.path("sod", 32), "--scene", "sod", "--time", "0.1", "--out",
                           tmp_path / "a"], capsys)
    assert code == 2 and "t = 0.2, but scene sod is judged at t = 0.1" in err
    code, _, err = _score([peers.path("sod", 32), peers.initial_path("sod", 32), "--scene", "sod",
                           "--time", "0.1", "--out", tmp_path / "a"], capsys)
    assert code == 2 and "no snapshot at the judged time t = 0.1" in err and "t = 0.2" in err
    code, _, err = _score([peers.path("sod", 32), "--scene", "sod", "--resolution", "64",
                           "--out", tmp_path / "b"], capsys)
    assert code == 2 and "holds 9,216 particles, but scene sod at resolution 64 has 73,728" in err


def test_missing_fields_and_a_missing_initial_state_are_refused(tmp_path, capsys):
    copy = tmp_path / "nodensity.hdf5"
    shutil.copy(peers.path("sod", 32), copy)
    with h5py.File(copy, "r+") as f:
        del f["PartType0/Densities"]
    code, _, err = _score([copy, "--scene", "sod", "--out", tmp_path / "a"], capsys)
    assert code == 2 and "has no density" in err
    code, _, err = _score([peers.path("sedov", 32), "--scene", "sedov", "--out",
                           tmp_path / "b"], capsys)
    assert code == 2 and "--initial" in err


def test_a_file_without_pressures_gets_them_from_the_equation_of_state(tmp_path):
    copy = tmp_path / "nopressure.hdf5"
    shutil.copy(peers.path("sod", 32), copy)
    with h5py.File(copy, "r+") as f:
        del f["PartType0/Pressures"]
    summary = score_snapshots("sod", [copy])[4]
    assert any("P = (gamma - 1) rho u" in note for note in summary["notes"])
    # SWIFT minimal's pressure is (gamma - 1) rho u: the same L1 to float32 precision
    assert _rows(summary)[SOD_L1_ROWS["pressure"]]["measured"] == pytest.approx(
        README_SOD_L1["minimal", 32]["pressure"], rel=README_RELATIVE_TOLERANCE)


def test_scene_smoothing_length_holds_n_sph_neighbours_at_the_density():
    class P:  # N_SPH particles of mass m inside the sphere of radius 2h at density rho
        mass = np.array([2.0])
        density = np.array([5.0])
    h = scene_smoothing_length(P, 52)[0]
    assert 4.0 / 3.0 * math.pi * (2 * h) ** 3 * P.density[0] / P.mass[0] == pytest.approx(52)


def _phantom_dump(sarracen, snapshot, path, hfact=1.2):
    """A Phantom dump of a SWIFT state, h chosen so that Phantom's rho = m (hfact/h)^3 is
    SWIFT's density, the box given by its bounds (shifted, to test the shift back)."""
    s = peers.load(snapshot)
    m = float(s["mass"][0])
    shift = np.array([-1.0, -0.25, -0.25])
    x = s["position"] + shift
    frame = pd.DataFrame({"x": x[:, 0], "y": x[:, 1], "z": x[:, 2],
                          "vx": s["velocity"][:, 0], "vy": s["velocity"][:, 1],
                          "vz": s["velocity"][:, 2], "h": hfact * (m / s["density"]) ** (1 / 3),
                          "u": s["internal_energy"]})
    bounds = dict(zip(("xmin", "ymin", "zmin"), shift)) | dict(
        zip(("xmax", "ymax", "zmax"), shift + s["box"]))
    params = {"massoftype": m, "hfact": hfact, "time": s["time"], "gamma": 5.0 / 3.0,
              "udist": 1.0, "umass": 1.0, "utime": 1.0, "umagfd": 1.0, "ieos": 2,
              **{k: float(v) for k, v in bounds.items()}}
    sdf = sarracen.SarracenDataFrame(frame, params={k: (np.int32(v) if isinstance(v, int)
                                                        else np.float64(v))
                                                    for k, v in params.items()})
    sarracen.write_phantom(str(path), sdf)
    return path


def test_a_phantom_dump_scores_through_sarracen(tmp_path, capsys):
    sarracen = pytest.importorskip(
        "sarracen", reason="the optional Phantom reader needs sarracen: pip install -e "
                           "'.[phantom]'")
    dump = _phantom_dump(sarracen, peers.path("sod", 32), tmp_path / "sod_00020")
    code, out, err = _score([dump, "--scene", "sod", "--out", tmp_path / "s"], capsys)
    assert code in (0, 1), err
    assert "Phantom (written by sarracen)" in out
    rows = _rows(json.loads((tmp_path / "s" / "metrics.json").read_text()))
    for field, name in SOD_L1_ROWS.items():
        assert rows[name]["measured"] == pytest.approx(README_SOD_L1["minimal", 32][field],
                                                       rel=README_RELATIVE_TOLERANCE)


def test_without_sarracen_a_phantom_dump_is_an_input_error_that_says_how(tmp_path, monkeypatch,
                                                                        capsys):
    sarracen = pytest.importorskip("sarracen", reason="writing the dump needs sarracen")
    dump = _phantom_dump(sarracen, peers.path("sod", 32), tmp_path / "sod_00020")
    import builtins

    real_import = builtins.__import__

    def no_sarracen(name, *args, **kwargs):
        if name == "sarracen":
            raise ImportError("No module named 'sarracen'")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_sarracen)
    code, _, err = _score([dump, "--scene", "sod", "--out", tmp_path / "s"], capsys)
    assert code == 2 and 'pip install -e ".[phantom]"' in err


def test_a_file_that_is_no_snapshot_is_an_input_error(tmp_path, capsys):
    junk = tmp_path / "junk.hdf5"
    junk.write_bytes(b"not a snapshot at all")
    code, _, err = _score([junk, "--scene", "sod", "--out", tmp_path / "s"], capsys)
    assert code == 2 and "junk.hdf5" in err and "not an HDF5 file" in err


def test_the_command_line_offers_exactly_the_scorable_scenes():
    from comparisons.harness.score import SCORABLE

    assert cli.SCORABLE_SCENES == SCORABLE


def test_an_exact_sound_wave_scores_as_exact(tmp_path, capsys):
    """The wave after one period is the initial wave (reference.soundwave): the scene's own
    initial state, written as another code's snapshot at t = 1 with the exact density, must
    pass every check of an inviscid run with L1 and phase at the discretisation's level."""
    from comparisons.harness.runner import resolve_params
    from comparisons.scenes import soundwave
    from reference.soundwave import soundwave as exact
    from spf.snapshot import write_snapshot

    p = resolve_params(soundwave, {"alpha": 0.0, "beta": 0.0})
    particles, box, _ = soundwave.initial_conditions(p)
    x = particles.position[:, 0]
    rho, _, pressure = exact(x, 0.0, soundwave.DENSITY, soundwave.SOUND_SPEED, p.amplitude,
                             soundwave.WAVELENGTH, soundwave.GAMMA)
    particles.density, particles.pressure = rho, pressure
    path = tmp_path / "wave.hdf5"
    write_snapshot(path, particles, box, 1.0)
    with h5py.File(path, "r+") as f:
        del f["Code"]
    code, out, err = _score([path, "--scene", "soundwave", "--set", "alpha=0", "--set",
                             "beta=0", "--out", tmp_path / "s"], capsys)
    assert code == 0, out + err
    rows = _rows(json.loads((tmp_path / "s" / "metrics.json").read_text()))
    assert rows["L1 v_x / (c_s A)"]["measured"] < 1e-6
    assert abs(rows["fitted v_x phase error"]["measured"]) < 1e-6
    assert "unknown code" in out
