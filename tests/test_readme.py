"""The README's generated blocks are the committed reports' own words (tools/update_readme.py)."""

import importlib.util
import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
spec = importlib.util.spec_from_file_location("update_readme", ROOT / "tools" / "update_readme.py")
update_readme = importlib.util.module_from_spec(spec)
spec.loader.exec_module(update_readme)


def test_the_readme_holds_a_block_for_each_committed_tier_report():
    readme = (ROOT / "README.md").read_text()
    tiers = {m.group("tier") for m in update_readme.BLOCK.finditer(readme)}
    committed = {p.parent.name for p in (ROOT / "reports").glob("*/summary.json")}
    assert {"quick", "full"} <= tiers and committed <= tiers


@pytest.mark.parametrize("name", update_readme.FILES)
def test_the_readme_blocks_match_the_committed_reports(name):
    text = (ROOT / name).read_text()
    assert update_readme.updated(text) == text, "run python tools/update_readme.py"


def test_a_headline_block_leaves_the_claims_table_out(tmp_path):
    summary = {"headline": "3 of 4 checks passed", "provenance": ["runs: 2"],
               "claims": [{"title": "Sod", "reference": "SWIFT", "measured": "0.02",
                           "verdict": "FAIL"}]}
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "summary.json").write_text(json.dumps(summary))
    style = update_readme.HEADLINE_ONLY
    text = (update_readme.MARKER.format(tier="full", style=style, edge="begin") + "\n"
            + update_readme.MARKER.format(tier="full", style=style, edge="end"))
    new = update_readme.updated(text, tmp_path)
    assert "**3 of 4 checks passed**" in new and "| Sod |" not in new
    assert update_readme.BLOCK.fullmatch(new)


def test_a_changed_report_changes_the_block(tmp_path):
    summary = {"headline": "3 of 4 checks passed", "provenance": ["runs: 2"],
               "claims": [{"title": "Sod | L1", "reference": "SWIFT", "measured": "0.02",
                           "verdict": "FAIL"}]}
    (tmp_path / "quick").mkdir()
    (tmp_path / "quick" / "summary.json").write_text(json.dumps(summary))
    begin = update_readme.MARKER.format(tier="quick", style="", edge="begin")
    end = update_readme.MARKER.format(tier="quick", style="", edge="end")
    readme = f"intro\n{begin}\nold text\n{end}\nrest\n"
    new = update_readme.updated(readme, tmp_path)
    assert "old text" not in new and "**3 of 4 checks passed**" in new
    assert "| Sod \\| L1 | SWIFT | 0.02 | FAIL |" in new
    assert new.startswith("intro\n") and new.endswith("rest\n")
    summary["headline"] = "4 of 4 checks passed"
    (tmp_path / "quick" / "summary.json").write_text(json.dumps(summary))
    assert update_readme.updated(new, tmp_path) != new


# --- the committed reports describe the code checked out ------------------------------------

def _store_run(folder, scene, case, code_hash, revision="0" * 12):
    run = folder / scene / case
    run.mkdir(parents=True)
    (run / "params.json").write_text(json.dumps({"code": {"code_hash": code_hash,
                                                          "revision": revision}}))


def test_the_quick_report_was_made_by_this_code():
    """Each run stored in reports/quick was made by the code checked out: its recorded code hash
    is the scene's current one (nothing is run). An engine change lands with its rebuilt quick
    report (spf verify --tier quick --out reports/quick, then python tools/update_readme.py)."""
    from comparisons.harness.staleness import current_hash, stored_runs

    runs = stored_runs(ROOT / "reports" / "quick")
    assert runs, "reports/quick holds no stored runs"
    stale = [f"{r.scene}/{r.case} (stored {r.code_hash or 'none'}, current "
             f"{current_hash(r.scene)})" for r in runs if r.code_hash != current_hash(r.scene)]
    assert not stale, (f"{len(stale)} of {len(runs)} runs in reports/quick were made by other "
                       "code; rebuild it: spf verify --tier quick --out reports/quick && "
                       "python tools/update_readme.py. Stale: " + "; ".join(stale))


def test_staleness_is_read_from_the_stored_hashes(tmp_path):
    from comparisons.harness.staleness import current_hash, folder_stale_line

    _store_run(tmp_path, "sod", "res32", current_hash("sod"))
    _store_run(tmp_path, "glass", "default", current_hash("glass"))
    assert folder_stale_line(tmp_path) == ""  # fresh: nothing said
    _store_run(tmp_path, "sedov", "res32", "0" * 16)  # as if older code had made it
    line = folder_stale_line(tmp_path)
    assert line.startswith("STALE: 1 of 3 runs") and "sedov (1)" in line and "sod" not in line


def test_a_staged_rebuild_is_counted_from_its_finished_runs(tmp_path):
    from comparisons.harness.staleness import current_hash, staged_line

    (tmp_path / "full").mkdir()
    assert staged_line(tmp_path / "full") == ""  # no rebuild under way
    staged = tmp_path / ".rebuild" / "full"
    for case, code_hash, finished in (("res32", current_hash("sod"), True),
                                      ("res64", "0" * 16, True), ("res128", current_hash("sod"),
                                                                  False)):
        _store_run(staged, "sod", case, code_hash)
        if finished:
            (staged / "sod" / case / "metrics.json").write_text("{}")
    line = staged_line(tmp_path / "full")
    assert line.startswith("A rebuild is under way: 1 of the 2 finished runs staged in "
                           "reports/.rebuild/full were made by this code")


def test_a_removed_scene_s_runs_are_stale(tmp_path):
    from comparisons.harness.staleness import folder_stale_line

    _store_run(tmp_path, "no_longer_a_scene", "case", "1" * 16)
    line = folder_stale_line(tmp_path)
    assert line.startswith("STALE: 1 of 1 runs")
    assert "no_longer_a_scene (1) (the scene no longer exists)" in line


@pytest.mark.parametrize("history, since", [
    ([{"a.py": 2}], "c1"),                                   # changed, still changed
    ([{"a.py": 2}, {}], ""),                                 # changed, then undone byte for byte
    ([{"a.py": 2}, {}, {"a.py": 3}], "c3"),                  # undone, changed again
    ([{"comparisons/new.py": 1}], ""),                       # a new file nothing imported yet
    ([{"spf/new.py": 1}], "c1"),                             # a new engine file is hashed
])
def test_stale_since_is_the_start_of_the_last_change(monkeypatch, history, since):
    """first_change walks the commits after the runs' revision; a change later undone byte for
    byte does not make them stale, and a comparisons file the revision lacked counts only through
    the file that imports it."""
    from comparisons.harness import provenance, staleness

    files = ["a.py", "comparisons/new.py", "spf/new.py"]
    base = {"a.py": 1}
    trees = {"c0": base, **{f"c{k + 1}": {**base, **change} for k, change in enumerate(history)}}
    commits = [f"c{k + 1}" for k in range(len(history))]

    def git(*arguments):
        if arguments[0] == "rev-list":
            return "\n".join(commits)
        return "0"  # commit times

    monkeypatch.setattr(provenance, "scene_files", lambda module: files)
    monkeypatch.setattr(provenance, "_git", git)
    monkeypatch.setattr(provenance, "clean", lambda module: True)
    monkeypatch.setattr(staleness, "_tree", lambda commit: trees.get(commit))
    assert staleness.first_change("sod", ["c0"]) == since


def test_a_stale_report_opens_its_readme_block_saying_so(tmp_path):
    from comparisons.harness.staleness import current_hash

    summary = {"headline": "1 of 1 checks passed", "provenance": ["runs: 1"], "claims": [],
               "runs": [{"scene": "sod", "case": "res32", "out_dir": "sod/res32"}]}
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "summary.json").write_text(json.dumps(summary))
    _store_run(tmp_path / "full", "sod", "res32", current_hash("sod"))
    begin = update_readme.MARKER.format(tier="full", style="", edge="begin")
    end = update_readme.MARKER.format(tier="full", style="", edge="end")
    fresh = update_readme.updated(f"{begin}\n{end}\n", tmp_path)
    assert "STALE" not in fresh
    _store_run(tmp_path / "full", "sod", "res64", "0" * 16)
    summary["runs"].append({"scene": "sod", "case": "res64", "out_dir": "sod/res64"})
    (tmp_path / "full" / "summary.json").write_text(json.dumps(summary))
    stale = update_readme.updated(f"{begin}\n{end}\n", tmp_path)
    first = stale.split("\n")[2]
    assert first.startswith("**STALE: 1 of 2 runs") and "sod (1)" in first


# --- a user's run never rewrites a committed file ---------------------------------------------

def _ignored_by_git(path):
    import subprocess

    result = subprocess.run(["git", "check-ignore", "-q", str(path)], cwd=ROOT)
    if result.returncode == 128:
        pytest.skip("not a git checkout")
    return result.returncode == 0


def test_verify_and_bench_write_untracked_folders_by_default(tmp_path, monkeypatch):
    """The README's first command (spf verify --tier quick) and spf bench write where git does
    not look, so the test command after them finds the committed reports as committed."""
    from comparisons.harness import bench, verify

    monkeypatch.chdir(tmp_path)  # the defaults are relative to the working folder
    outcome = verify.verify("quick", ["clump_relax"], log=lambda *_: None)  # no cases: no run
    default = outcome.out
    assert not str(default).startswith("reports") and _ignored_by_git(default / "results.csv")
    for quick in (True, False):
        assert _ignored_by_git(bench.default_out(quick) / "bench.csv")
    assert _ignored_by_git(".venv/bin/python")  # the README's virtual environment


def test_an_incomplete_report_opens_its_readme_block_saying_so(tmp_path):
    line = "INCOMPLETE: 3 of 9 cases of the tier have no usable run here (drag_decelerating (3))"
    for incomplete, shown in ((line, True), ("", False)):
        summary = {"headline": "3 of 4 checks passed", "provenance": ["runs: 6"], "claims": [],
                   "incomplete": incomplete}
        block = update_readme.block(summary, "full")
        assert (f"**{line}**" in block) is shown
        assert block.index("3 of 4 checks passed") > (block.find("INCOMPLETE") if shown else -1)
