"""``spf bench``: the sweep machinery (points, panels, Pareto front, SWIFT values) and a smoke run.

Timings are recorded, never asserted (CONVENTIONS.md): the smoke run checks the files and their
columns only.
"""

import csv
import json
import math

import pytest

from comparisons.harness import bench_figures
from comparisons.harness.bench import COLUMNS, Panel, Sweep, points, sweep_for
from comparisons.harness.cli import main


def test_pareto_front_keeps_only_points_no_other_beats_in_time_and_error():
    # (time, error): (3, 3) is beaten by (2, 1); (4, 0.5) is slower but more accurate.
    xy = [(1.0, 5.0), (2.0, 1.0), (3.0, 3.0), (4.0, 0.5), (5.0, float("nan"))]
    assert bench_figures.pareto_front(xy) == [0, 1, 3]


def test_force_evaluations_get_one_front_per_particle_number():
    def entry(n, theta):
        return {"timing": {"overrides": json.dumps({"n_particles": n, "thetas": [theta]})}}

    entries = {"a": entry(1000, 0.5), "b": entry(1000, 1.0), "c": entry(10000, 0.5),
               "d": entry(10000, 1.0)}
    cpu, errors = [2.0, 1.0, 20.0, 10.0], [1.0, 2.0, 1.0, 2.0]
    tree = Sweep("gravity_forces", "n_particles", timer="tree")
    assert bench_figures.fronts(tree, entries, cpu, errors) == [[1, 0], [3, 2]]
    run = Sweep("sod", "resolution")  # a scene run: one front over every resolution
    assert bench_figures.fronts(run, entries, cpu, errors) == [[1, 0]]


def test_panel_sums_rows_and_takes_relative_errors_and_deficits():
    metrics = {"a": (0.25, 0.0), "b": (0.5, 0.0), "drag": (4.0, 1.0),
               "peak density at 32": (3.0, 0.0)}
    assert bench_figures.panel_value(Panel("sum", ("a", "b")), metrics) == 0.75
    assert bench_figures.panel_value(Panel("rel", ("drag",), relative=True), metrics) == 0.25
    deficit = Panel("deficit", ("peak density*",), offset=4.0, scale=4.0)
    assert bench_figures.panel_value(deficit, metrics) == 0.25
    # "*...*": the first row containing it (Sedov's peer-judged "binned peak density vs SWIFT
    # at 16" before its ratio row, and the plain "peak density" where no peer is kept)
    within = Panel("deficit", ("*peak density*",), offset=4.0, scale=4.0)
    judged = {"binned peak density vs SWIFT at 16": (2.0, 1.5),
              "binned peak density: spf / SWIFT minimal": (1.1, float("nan"))}
    assert bench_figures.panel_value(within, judged) == 0.5
    assert bench_figures.panel_value(within, metrics) == 0.25
    assert math.isnan(bench_figures.panel_value(Panel("missing", ("a", "c")), metrics))
    templated = Panel("tree", ("theta = {thetas[0]:g}",))
    assert bench_figures.panel_value(templated, {"theta = 0.5": (2.0, 0.0)},
                                     {"thetas": (0.5,)}) == 2.0


def test_every_registered_scene_has_a_sweep():
    from comparisons.harness.bench import NOT_SWEPT, SWEEPS
    from comparisons.harness.registry import scene_names

    swept = {s.scene for s in SWEEPS}
    assert not swept & set(NOT_SWEPT)
    registered = set(scene_names())
    assert swept <= registered
    assert registered - swept == {name for name in NOT_SWEPT if name in registered}


def test_points_vary_one_knob_at_a_time_and_skip_knobs_the_scene_lacks():
    sweep = Sweep("sedov", "resolution", (16, 32), (16,), {"n_sph": (32, 52), "no_such": (1,)})
    messages = []
    found = points(sweep, quick=False, log=messages.append)
    assert [overrides for _, _, _, overrides in found] == [
        {"resolution": 16}, {"resolution": 16, "n_sph": 32},
        {"resolution": 32}, {"resolution": 32, "n_sph": 32}]  # n_sph = 52 is the default point
    assert len(messages) == 1 and "'no_such'" in messages[0]


def test_courant_axis_appears_once_the_scene_has_the_parameter():
    from dataclasses import fields

    from comparisons.scenes import sod

    messages = []
    found = points(sweep_for("sod"), quick=True, log=messages.append)
    has_courant = "courant" in {f.name for f in fields(sod.Params)}
    assert any("courant" in o for *_, o in found) == has_courant
    assert any("'courant'" in m for m in messages) == (not has_courant)


def test_peers_readme_parser_reads_the_tabulated_values(tmp_path):
    readme = tmp_path / "README.md"
    readme.write_text("| SWIFT minimal, Sod 32 | 0.0222 | 0.0553 | 0.0251 | +1.3e-3 |\n"
                      "| SWIFT SPHENIX, Sod 32 | 0.9 | 0.9 | 0.9 | 0 |\n"
                      "| SWIFT minimal, Sedov 32^3 | 0.935 | 2.35 | 0.444 | +5.1e-4 | - |\n"
                      "| SWIFT SPHENIX, Sedov 32^3 | 0.9 | 0.9 | 0.9 | 0 | - |\n")
    (label, sod_values), = bench_figures.swift_readme("sod", readme)
    assert "32" in label
    assert sod_values["L1 velocity in 0.6 < x < 1.5"][0] == 0.0553
    (_, sedov_values), = bench_figures.swift_readme("sedov", readme)
    assert sedov_values["peak density"][0] == 2.35
    # The committed README: SWIFT minimal's Sod L1 at both resolutions it lists.
    labels = [label for label, _ in bench_figures.swift_readme("sod")]
    assert any(" 32 " in f" {x} " for x in labels) and any(" 64 " in f" {x} " for x in labels)
    labels = [label for label, _ in bench_figures.swift_readme("sedov")]
    assert [x.split()[1] for x in labels] == ["16^3", "32^3", "64^3"]


def test_swift_points_come_from_the_side_by_side_records(tmp_path):
    record = {"scene": "sod", "resolution": 64, "n_particles": 73728, "threads": 2,
              "best": {"swift": {"cpu_s": 40.0, "particle_updates": 1000,
                                 "errors": {"L1 density in 0.6 < x < 1.5": 0.013}}}}
    (tmp_path / "side_by_side_sod64.json").write_text(json.dumps(record))
    (label, seconds, metrics, updates, n), = bench_figures.swift_measured("sod", tmp_path)
    assert (label, seconds, updates, n) == ("SWIFT 64, 2 threads", 40.0, 1000, 73728)
    assert metrics["L1 density in 0.6 < x < 1.5"][0] == 0.013
    assert bench_figures.swift_measured("sedov", tmp_path) == []


def test_bench_quick_smoke_writes_csv_figure_and_report_section(tmp_path, capsys):
    out = tmp_path / "bench"
    assert main(["bench", "--quick", "--only", "gravity_forces", "--out", str(out)]) == 0
    with open(out / "bench.csv", newline="") as f:
        reader = csv.DictReader(f)
        assert tuple(reader.fieldnames) == COLUMNS
        rows = list(reader)
    assert {r["scene"] for r in rows} == {"gravity_forces"}
    metrics = {r["metric"] for r in rows}
    assert "tree theta = 0.5: median relative error" in metrics
    assert "tree theta = 1: median relative error" in metrics
    assert all(float(r["cpu_s"]) >= 0.0 and int(r["particle_updates"]) > 0 for r in rows)
    assert (out / "bench_gravity_forces.png").stat().st_size > 0
    meta = json.loads((out / "bench.json").read_text())
    assert meta["figures"] == {"gravity_forces": "bench_gravity_forces.png"}
    assert (out / "bench.md").read_text() == bench_figures.bench_section(out)
    (out / "bench_gravity_forces.png").unlink()
    assert main(["bench", "--replot", "--out", str(out)]) == 0  # figures from the CSV alone
    assert (out / "bench_gravity_forces.png").stat().st_size > 0
    section = bench_figures.bench_section(out, relative_to=tmp_path)
    assert "bench/bench_gravity_forces.png" in section
    assert f"{meta['cores']} cores" in section and "| gravity_forces |" in section


def test_bench_rejects_an_unknown_scene(capsys):
    assert main(["bench", "--quick", "--only", "no_such_scene"]) == 2
    assert "no bench sweep" in capsys.readouterr().err


@pytest.mark.parametrize("name", [s.scene for s in __import__(
    "comparisons.harness.bench", fromlist=["SWEEPS"]).SWEEPS])
def test_every_sweep_names_real_parameters(name):
    """Ladders and base overrides resolve (a renamed parameter fails here, not after hours)."""
    from comparisons.harness.registry import get_scene
    from comparisons.harness.runner import resolve_params

    sweep = sweep_for(name)
    scene = get_scene(name)
    for _, _, _, overrides in points(sweep, quick=False, log=lambda message: None):
        resolve_params(scene, overrides)
    if sweep.warm_up:
        resolve_params(scene, {**sweep.base, **sweep.warm_up})
