"""``spf compare``: the grid of --vary axes (keys varied together), the files it writes, the
seed-axis summary and the exit code (1 when a judged row failed)."""

import pandas as pd
import pytest

from comparisons.harness.cli import main
from comparisons.harness.compare import Axis, grid, parse_axis
from comparisons.harness.runner import SceneError


def test_axes_and_grid():
    seeds = parse_axis("glass_seed,clump_seed=0,1,2")
    assert seeds == Axis(("glass_seed", "clump_seed"), ("0", "1", "2")) and seeds.is_seed
    points = grid([parse_axis("symmetrisation=kernel,harmonic"), seeds])
    assert len(points) == 6
    label, overrides = points[1]
    assert overrides == {"symmetrisation": "kernel", "glass_seed": "1", "clump_seed": "1"}
    assert label == "symmetrisation=kernel glass_seed,clump_seed=1"
    for bad in ("symmetrisation", "=1,2", "seed="):
        with pytest.raises(SceneError):
            parse_axis(bad)


def test_compare_runs_the_grid_writes_its_files_and_exits_1_on_a_failed_row(tmp_path):
    out = tmp_path / "cmp"
    # a glass barely relaxed (t_end 0.02) fails its density-scatter check
    code = main(["compare", "--scene", "glass", "--vary", "n_per_side=8,9", "--vary",
                 "seed=0,1", "--set", "t_end=0.02", "--set", "n_sph=32", "--out", str(out)])
    assert code == 1
    table = pd.read_csv(out / "comparison.csv")
    assert set(table["point"]) == {f"n_per_side={n} seed={s}" for n in (8, 9) for s in (0, 1)}
    text = (out / "comparison.md").read_text()
    assert "## Over the realisations (seed = 0, 1)" in text and "**FAIL**" in text
    assert "some checks FAILED" in text
    # the folder now belongs to this comparison: another one is refused unless --overwrite
    assert main(["compare", "--scene", "glass", "--vary", "seed=0", "--set", "n_per_side=8",
                 "--out", str(out)]) == 2
    assert (out / "comparison.png").exists()
    # a malformed axis is a usage error (exit 2) before anything runs
    assert main(["compare", "--scene", "glass", "--vary", "seed", "--out",
                 str(tmp_path / "bad")]) == 2
    assert not (tmp_path / "bad").exists()


def test_compare_judges_the_grid_across_its_runs_when_the_scene_can(tmp_path, monkeypatch):
    """A scene with tier_checks (the drag suite's ratios over realisations, say) gets them over
    all the grid's runs: point "across the grid" in comparison.csv, a section of
    comparison.md, and their verdicts in the exit status."""
    from types import SimpleNamespace

    from comparisons.common import checks
    from comparisons.harness import compare as compare_module

    seen = []

    def tier_checks(summaries):
        seen.append([int(s["overrides"]["x"]) for s in summaries])  # (the axis gives text)
        mean = sum(seen[-1]) / len(summaries)
        return [checks.upper_bound("mean x over the grid", mean, 1.4, "", "test")]

    scene = SimpleNamespace(NAME="fake", tier_checks=tier_checks,
                            tier_markdown=lambda summaries: f"{len(summaries)} runs seen")

    def run_scene(scene, overrides, out, case=None, write_snapshots=False):
        row = checks.upper_bound("x small", int(overrides["x"]), 5, "", "test")
        return None, [row], {"case": case, "wall_s": 0.0, "checks": [row.row()]}

    monkeypatch.setattr(compare_module, "get_scene", lambda name: scene)
    monkeypatch.setattr(compare_module, "resolve_params", lambda scene, o: o)
    monkeypatch.setattr(compare_module, "estimate_cost", lambda scene, p: None)
    monkeypatch.setattr(compare_module, "run_scene", run_scene)
    ok, out = compare_module.compare("fake", [parse_axis("x=1,2")], out_dir=tmp_path / "c",
                                     log=lambda *_: None)
    assert seen == [[1, 2]] and not ok  # every run passes; the mean 1.5 > 1.4 fails
    table = pd.read_csv(out / "comparison.csv")
    across = table[table["point"] == compare_module.ACROSS]
    assert list(across["check"]) == ["mean x over the grid"] and not across["passed"].iloc[0]
    text = (out / "comparison.md").read_text()
    assert "## Across the grid" in text and "2 runs seen" in text and "**FAIL**" in text
