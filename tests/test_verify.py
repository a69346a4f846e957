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
    assert f"{passed} of {len(judged)} checks pass" in headline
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


def test_stored_only_writes_a_new_folder_and_keeps_its_source(small_report, tmp_path,
                                                              monkeypatch):
    _, out = small_report
    before = {p: p.stat().st_mtime_ns for p in out.iterdir() if p.is_file()}
    monkeypatch.chdir(tmp_path)
    outcome = verify("quick", SMALL, stored_only=True, source=out, **QUIET)
    assert outcome.out.resolve() == tmp_path / "reports" / "quick-rebuilt"
    assert (outcome.out / "report.html").exists()
    assert before == {p: p.stat().st_mtime_ns for p in out.iterdir() if p.is_file()}


def test_a_verify_that_ran_no_checks_says_so(tmp_path):
    outcome = verify("quick", ["clump_relax"], tmp_path / "none", **QUIET)  # no quick cases
    assert outcome.status == NO_CHECKS and "ran no checks" in outcome.message


def test_a_report_of_nothing_prints_no_discussions(tmp_path):
    verify("quick", ["clump_relax"], tmp_path / "none", **QUIET)
    text = (tmp_path / "none" / "report.md").read_text()
    assert "## clump_relax" not in text and "Discussion" not in text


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
