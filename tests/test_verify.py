"""spf verify: rows a script can read, verdicts that agree in every file, stored runs reused only
by the code that made them, rebuilds that never overwrite their source, and the same rows
whichever way the cases ran."""

import json

import pandas as pd
import pytest

from comparisons.harness import verify as verify_module
from comparisons.harness.verify import (ALL_PASSED, NO_CHECKS, SOME_FAILED, stored_summary,
                                        verify)
from comparisons.harness.registry import get_scene

QUIET = {"log": lambda *_: None}
SMALL = ["gravity_forces"]  # two cases of ~1 s each: the cheapest tier with judged rows


@pytest.fixture(scope="module")
def small_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("verify") / "quick"
    outcome = verify("quick", SMALL, out, **QUIET)
    return outcome, out


def test_results_csv_says_which_rows_are_verdicts(small_report):
    _, out = small_report
    table = pd.read_csv(out / "results.csv", keep_default_na=False)
    assert list(table.columns) == verify_module.RESULT_COLUMNS
    info = table[table["kind"] == "info"]
    assert len(info) and (info["passed"] == "").all()  # an info row is not a verdict
    judged = table[table["kind"] != "info"]
    assert set(judged["passed"]) <= {"True", "False"}


def test_pass_counts_agree_row_for_row(small_report):
    outcome, out = small_report
    table = pd.read_csv(out / "results.csv", keep_default_na=False)
    judged = table[table["kind"] != "info"]
    passed = int((judged["passed"] == "True").sum())
    summary = json.loads((out / "summary.json").read_text())
    assert (summary["checks"], summary["passed"]) == (len(judged), passed)
    assert (outcome.judged, outcome.passed) == (len(judged), passed)
    headline = (out / "report.md").read_text().split("\n")[2]
    physics = judged[judged["role"] == "physics"]
    assert (f"{int((physics['passed'] == 'True').sum())} of {len(physics)} physics checks"
            in headline)
    assert summary["counts"]["physics"] == {"checks": len(physics),
                                            "passed": int((physics["passed"] == "True").sum())}
    assert outcome.status == (ALL_PASSED if passed == len(judged) else SOME_FAILED)


def test_json_files_are_strict(small_report):
    _, out = small_report
    for path in [out / "summary.json", *out.rglob("metrics.json"), *out.rglob("params.json")]:
        json.loads(path.read_text(), parse_constant=lambda name: pytest.fail(f"{path}: {name}"))


def test_every_run_records_the_code_that_made_it(small_report):
    _, out = small_report
    for path in out.rglob("params.json"):
        code = json.loads(path.read_text())["code"]
        assert len(code["code_hash"]) == 16 and code["revision"] and "clean" in code


def test_stored_run_reused_only_with_the_same_code_hash(small_report, tmp_path):
    _, out = small_report
    scene = get_scene("gravity_forces")
    run_dir = out / "gravity_forces" / "plummer_1000"
    summary, reason = stored_summary(scene, {}, run_dir)
    assert summary is not None and reason == "reused"
    copy = tmp_path / "copy"
    (copy / "gravity_forces").mkdir(parents=True)
    for case in ("plummer_1000", "hernquist_1000"):
        target = copy / "gravity_forces" / case
        target.mkdir()
        for name in ("params.json", "metrics.json"):
            (target / name).write_text((out / "gravity_forces" / case / name).read_text())
    params = json.loads((copy / "gravity_forces" / "plummer_1000" / "params.json").read_text())
    params["code"]["code_hash"] = "0" * 16  # as if older engine code had made it
    (copy / "gravity_forces" / "plummer_1000" / "params.json").write_text(json.dumps(params))
    summary, reason = stored_summary(scene, {}, copy / "gravity_forces" / "plummer_1000")
    assert summary is None and reason.startswith("code differs")
    # --stored-only leaves it out of the verdicts and lists it, reusing the other case
    rebuilt = tmp_path / "rebuilt"
    outcome = verify("quick", SMALL, rebuilt, stored_only=True, source=copy, **QUIET)
    assert outcome.status == SOME_FAILED and "1 cases not run" in outcome.message
    text = (rebuilt / "report.md").read_text()
    assert "gravity_forces / plummer_1000: code differs" in text
    table = pd.read_csv(rebuilt / "results.csv")
    assert set(table["case"]) == {"hernquist_1000"}
    # the first lines say the report is incomplete, and so does summary.json (the README block)
    incomplete = ("INCOMPLETE: 1 of 2 cases of the tier have no usable run here "
                  "(gravity_forces (1))")
    assert incomplete in "\n".join(text.split("\n")[:6])
    assert json.loads((rebuilt / "summary.json").read_text())["incomplete"].startswith(
        incomplete)


def test_stored_only_writes_a_new_folder_and_keeps_its_source(small_report, tmp_path,
                                                              monkeypatch):
    _, out = small_report
    before = {p: p.stat().st_mtime_ns for p in out.iterdir() if p.is_file()}
    monkeypatch.chdir(tmp_path)
    outcome = verify("quick", SMALL, stored_only=True, source=out, **QUIET)
    assert outcome.out.resolve() == tmp_path / "runs" / "verify" / "quick-rebuilt"
    assert (outcome.out / "report.html").exists()
    assert before == {p: p.stat().st_mtime_ns for p in out.iterdir() if p.is_file()}


def test_a_verify_that_ran_no_checks_says_so(tmp_path):
    outcome = verify("quick", ["clump_relax"], tmp_path / "none", **QUIET)  # no quick cases
    assert outcome.status == NO_CHECKS and "ran no checks" in outcome.message


def test_a_report_of_nothing_prints_no_discussions(tmp_path):
    from comparisons.harness import report

    planned, scenes = verify_module.plan("quick", ["clump_relax"], tmp_path)  # no quick cases
    text = report.markdown(verify_module.judge("quick", planned, scenes, tmp_path, 0.0))
    assert "## clump_relax" not in text and "Discussion" not in text


@pytest.mark.parametrize("existing", [False, True])
def test_a_verify_that_ran_no_checks_leaves_nothing_in_out(tmp_path, existing):
    out = tmp_path / "none"
    if existing:
        out.mkdir()
        (out / "notes.txt").write_text("mine")
    outcome = verify("quick", ["clump_relax"], out, **QUIET)
    assert outcome.status == NO_CHECKS
    if existing:
        assert sorted(p.name for p in out.iterdir()) == ["notes.txt"]
    else:
        assert not out.exists()
    # a stored-only rebuild whose every run is unusable, likewise
    rebuilt = tmp_path / "rebuilt"
    outcome = verify("quick", SMALL, rebuilt, stored_only=True, source=tmp_path / "empty",
                     **QUIET)
    assert outcome.status == NO_CHECKS and not rebuilt.exists()


def test_jobs_give_the_same_rows_as_a_serial_run(small_report, tmp_path):
    _, out = small_report
    outcome = verify("quick", SMALL, tmp_path / "parallel", jobs=2, **QUIET)
    assert outcome.status in (ALL_PASSED, SOME_FAILED)
    serial = (out / "results.csv").read_text()
    assert (tmp_path / "parallel" / "results.csv").read_text() == serial


def test_dask_executor_gives_the_same_rows(small_report, tmp_path):
    distributed = pytest.importorskip("dask.distributed", reason="dask.distributed is in the "
                                      "test extra; without it the executor cannot be tested")
    _, out = small_report
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        verify("quick", SMALL, tmp_path / "dask", executor="dask", scheduler=cluster.scheduler_address,
               **QUIET)
    assert (tmp_path / "dask" / "results.csv").read_text() == (out / "results.csv").read_text()
    assert (tmp_path / "dask" / "gravity_forces" / "plummer_1000" / "metrics.json").exists()


def test_several_tiers_make_one_plan_without_running_a_model_twice(tmp_path):
    quick, _ = verify_module.plan("quick", SMALL, tmp_path)
    full, _ = verify_module.plan("full", SMALL, tmp_path)
    both, _ = verify_module.plan(("quick", "full"), SMALL, tmp_path)
    # gravity_forces' quick cases are two of its four full ones (the same parameters)
    assert [c.name for c in both] == [c.name for c in quick] + [
        c.name for c in full if c.name not in {q.name for q in quick}]
    assert len(both) == len(full) < len(quick) + len(full)
    assert verify_module.plan("quick+full", SMALL, tmp_path)[0] == both
    assert verify_module.tier_label(["quick", "full"]) == "quick+full"
    with pytest.raises(ValueError, match="'fast'"):
        verify_module.tier_list("quick+fast")


def test_a_report_of_two_tiers_reuses_the_runs_they_share(small_report, tmp_path):
    _, out = small_report
    outcome = verify(("quick", "full"), SMALL, stored_only=True, source=out,
                     out_dir=tmp_path / "both", **QUIET)
    table = pd.read_csv(tmp_path / "both" / "results.csv")
    assert set(table["case"]) == {"plummer_1000", "hernquist_1000"}  # full's others: not run
    assert outcome.status == SOME_FAILED and "2 cases not run" in outcome.message
    assert json.loads((tmp_path / "both" / "summary.json").read_text())["tier"] == "quick+full"


# --- where a verify reads and writes, and what its end says ---------------------------------

def _copy_runs(source, target, cases=("plummer_1000", "hernquist_1000")):
    for case in cases:
        folder = target / "gravity_forces" / case
        folder.mkdir(parents=True)
        for name in ("params.json", "metrics.json"):
            (folder / name).write_text((source / "gravity_forces" / case / name).read_text())


def test_stored_only_finds_the_committed_report_of_several_tiers(small_report, tmp_path):
    _, out = small_report
    reports = tmp_path / "reports"
    _copy_runs(out, reports / "full")  # the report of two tiers lives in reports/full
    (reports / "full" / "summary.json").write_text(json.dumps({"tier": "quick+full"}))
    _copy_runs(out, reports / "other")
    (reports / "other" / "summary.json").write_text(json.dumps({"tier": "stress"}))
    found = verify_module.committed_source(("quick", "full"), ["gravity_forces"], reports)
    assert found == reports / "full"
    assert verify_module.committed_source("stress", ["gravity_forces"], reports) == (
        reports / "other")
    with pytest.raises(verify_module.StoredRunError, match="--from DIR"):
        verify_module.committed_source("ablation", ["gravity_forces"], reports)


def test_stored_only_of_two_tiers_with_no_report_of_them_asks_for_from(tmp_path, capsys,
                                                                       monkeypatch):
    from comparisons.harness.cli import main

    monkeypatch.chdir(tmp_path)
    code = main(["verify", "--tier", "full", "--tier", "ablation", "--stored-only",
                 "--only", "gravity_forces"])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1 and "--from" in err


def test_keep_stale_judges_old_runs_and_the_first_line_says_they_are_stale(small_report,
                                                                           tmp_path):
    _, out = small_report
    copy = tmp_path / "copy"
    _copy_runs(out, copy)
    params_path = copy / "gravity_forces" / "plummer_1000" / "params.json"
    params = json.loads(params_path.read_text())
    params["code"]["code_hash"] = "0" * 16  # as if older engine code had made it
    params_path.write_text(json.dumps(params))
    left_out = verify("quick", SMALL, tmp_path / "a", stored_only=True, source=copy, **QUIET)
    kept = verify("quick", SMALL, tmp_path / "b", stored_only=True, source=copy,
                  keep_stale=True, **QUIET)
    assert "1 cases not run" in left_out.message and "not run" not in kept.message
    for folder, ending in ((tmp_path / "a", "left out of the verdicts"),
                           (tmp_path / "b", "rebuild the runs to judge it")):
        first = (folder / "report.md").read_text().split("\n")[2]
        assert first.startswith("**STALE: 1 of 2 runs") and "gravity_forces (1)" in first
        assert ending in first
        assert json.loads((folder / "summary.json").read_text())["stale"] == first.strip("*")
    fresh = verify("quick", SMALL, tmp_path / "c", stored_only=True, source=out, **QUIET)
    assert "STALE" not in (fresh.out / "report.md").read_text()
    assert "INCOMPLETE" not in (fresh.out / "report.md").read_text()
    assert "INCOMPLETE" not in (tmp_path / "b" / "report.md").read_text()  # stale, but judged


def test_keep_stale_takes_a_parameter_added_since_the_run_at_its_default(small_report,
                                                                         tmp_path):
    """An older run lacks a parameter the scene gained later: --keep-stale still judges it
    when the case leaves that parameter at its default, and not when the case sets it."""
    from comparisons.harness.registry import get_scene

    _, out = small_report
    run_dir = tmp_path / "copy" / "gravity_forces" / "plummer_1000"
    _copy_runs(out, tmp_path / "copy")
    params = json.loads((run_dir / "params.json").read_text())
    name, value = next(iter(params["parameters"].items()))
    del params["parameters"][name]  # as if the scene had no such parameter then
    params["code"]["code_hash"] = "0" * 16
    (run_dir / "params.json").write_text(json.dumps(params))
    scene = get_scene("gravity_forces")
    default = getattr(scene.Params(), name)
    overrides = {k: tuple(v) if isinstance(v, list) else v
                 for k, v in params["parameters"].items()}
    summary, reason = verify_module.stored_summary(scene, {**overrides, name: default}, run_dir,
                                                   keep_stale=True)
    assert summary is not None and reason.startswith("stale")
    assert verify_module.stored_summary(scene, {**overrides, name: default}, run_dir)[0] is None
    if isinstance(default, (int, float)) and not isinstance(default, bool):
        other = {**overrides, name: default + 1}
        assert verify_module.stored_summary(scene, other, run_dir, keep_stale=True)[0] is None


def test_the_end_of_verify_names_the_failures_and_the_report(tmp_path):
    outcome = verify_module.Outcome(
        SOME_FAILED, tmp_path / "quick", 49, 47, "47 of 49 checks passed",
        failing_claims=["Sod, resolution 32: L1 no worse than SWIFT's"],
        failing_checks=["sod / res32: L1 density", "sod / res32: L1 pressure"])
    lines = verify_module.closing_lines(outcome)
    assert lines[0] == "SOME CHECKS FAILED (47 of 49 checks passed)"
    assert "  FAIL  Sod, resolution 32: L1 no worse than SWIFT's" in lines
    assert any(str(tmp_path / "quick" / "report.html") in line for line in lines)
    many = verify_module.Outcome(SOME_FAILED, tmp_path, 99, 0, "0 of 99 checks passed",
                                 failing_checks=[f"s / c: check {i}" for i in range(99)])
    lines = verify_module.closing_lines(many)
    assert len(lines) <= verify_module.CLOSING_LINES + 5 and "79 more" in " ".join(lines)


def test_the_end_of_verify_compares_its_verdicts_with_the_committed_report(small_report,
                                                                           tmp_path, capsys):
    from comparisons.harness.cli import main

    _, out = small_report
    committed = tmp_path / "reports" / "quick"
    committed.mkdir(parents=True)
    table = pd.read_csv(out / "results.csv", keep_default_na=False, dtype=str)
    flipped = table.index[table["kind"] != "info"][0]
    table.loc[flipped, "passed"] = "False" if table.loc[flipped, "passed"] == "True" else "True"
    table.to_csv(committed / "results.csv", index=False)
    outcome = verify("quick", SMALL, tmp_path / "mine", stored_only=True, source=out,
                     compare_with=tmp_path / "reports", **QUIET)
    assert outcome.committed == committed and len(outcome.changed_verdicts) == 1
    assert table.loc[flipped, "check"] in outcome.changed_verdicts[0]
    # through the command line: the report's path and the committed one's comparison
    code = main(["verify", "--only", *SMALL, "--stored-only", "--from", str(out), "--out",
                 str(tmp_path / "cli")])
    printed = capsys.readouterr().out
    assert code in (0, 1) and str(tmp_path / "cli" / "report.html") in printed


def test_verify_compares_with_the_committed_report_that_holds_its_scenes(small_report,
                                                                        tmp_path):
    """Of reports/quick (rows only, none of these scenes' runs) and another report of the same
    tier that holds their run folders (as reports/set4 beside reports/full), the second."""
    import shutil

    _, out = small_report
    reports = tmp_path / "reports"
    (reports / "quick").mkdir(parents=True)
    shutil.copy(out / "results.csv", reports / "quick" / "results.csv")
    holder = reports / "other"
    shutil.copytree(out, holder)
    outcome = verify("quick", SMALL, tmp_path / "mine", stored_only=True, source=out,
                     compare_with=reports, **QUIET)
    assert outcome.committed == holder


def test_a_bench_of_another_revision_is_left_out_of_the_report(tmp_path):
    (tmp_path / "bench").mkdir()
    (tmp_path / "bench" / "bench.csv").write_text("scene\n")
    (tmp_path / "bench" / "bench.json").write_text(json.dumps({"git_revision": "aaaa"}))
    assert verify_module._bench_section(tmp_path, [{"revision": "bbbb"}]) == ""
