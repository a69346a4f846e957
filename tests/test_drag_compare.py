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
