"""The drag suite's cross-code section (comparisons.drag.cross_code, issue 25): the stored SWIFT
runs re-judge through spf's scorer, and the sentence about the paper's claims follows the
verdicts (a claim every code reproduces, one only spf misses, one every code misses)."""

from types import SimpleNamespace

import numpy as np
import pytest

from comparisons.drag import cross_code
from comparisons.scenes import drag_decelerating


def _column(passed_by_name, eq4=(np.nan, np.nan)):
    rows = {name: SimpleNamespace(judged=True, passed=passed, measured=1.0, expected=2.0)
            for name, passed in passed_by_name.items()}
    return {"points": {}, "rows": rows, "eq4": eq4}


def test_the_kind_of_a_miss_follows_the_verdicts():
    assert cross_code.kind_of_miss(True, [True, True]).startswith("reproduced")
    assert cross_code.kind_of_miss(False, [True, True]).startswith("spf-specific")
    assert cross_code.kind_of_miss(False, [False, False], [1, 1, 1]).startswith(
        "missed by every scheme on the same side")
    assert "both sides" in cross_code.kind_of_miss(False, [False, False], [-1, 1, 1])
    assert cross_code.kind_of_miss(True, [False, False]).startswith("SWIFT-specific")
    assert cross_code.kind_of_miss(False, [True, False]).startswith("scheme-dependent")
    assert cross_code.kind_of_miss(False, [None, None]).startswith("not decidable")


def test_the_sentence_counts_what_swift_reproduces_and_misses():
    names = [name for _, name in cross_code.CLAIMS]
    good = {names[0]: True, names[1]: False}  # SWIFT reproduces Mach 1/3, misses Mach 1
    cols = {"spf arithmetic": _column({names[0]: False, names[1]: False}, eq4=(2.4, 0.1)),
            "SWIFT minimal": _column(good, eq4=(2.4, 0.1)),
            "SWIFT SPHENIX": _column(good, eq4=(5.0, 0.1))}
    text = cross_code.sentences(cols)
    assert text.startswith("SWIFT (SWIFT minimal and SWIFT SPHENIX) reproduces 1 of the "
                           f"paper's {len(names) + 2} claims judged here")  # + eq. 4, media
    assert "misses 1 in every scheme" in text
    lines = {line.split(":")[0]: line for line in text.splitlines() if line.startswith("- ")}
    assert "spf-specific" in lines["- Table 1, Mach 1/3"]
    assert "missed by every scheme on the same side" in lines["- Table 1, Mach 1"]
    assert "scheme-dependent" in lines["- eq. 4"]  # minimal fits a = 2.4, SPHENIX does not
    assert "not decidable" in lines["- eq. 4's premise"]  # no code ran the other medium


def test_the_stored_swift_runs_rejudge_through_spf_s_scorer():
    peers = cross_code.peer_summaries()
    if not peers:
        pytest.skip("no SWIFT runs stored in reference/peers/drag")
    for label, summaries in peers.items():
        assert label in cross_code.SCHEMES.values()
        for summary in summaries:
            assert summary["case"].startswith(label)  # the scheme is in the code's name
            rows = {r["check"]: r for r in summary["checks"]}
            assert np.isfinite(rows["R_eff"]["measured"]) and rows["R_eff"]["measured"] > 0
            assert rows["remoras: sample interval / t_end"]["measured"] == pytest.approx(0.01)
    text = cross_code.markdown([], drag_decelerating.Params)
    assert "| model | paper R_eff/h_ij | spf arithmetic | SWIFT minimal | SWIFT SPHENIX |" in text


def test_spf_s_own_snapshots_give_spf_s_in_run_remoras_and_shell():
    """Known answer for the snapshot scorer on a real run: spf's M=1/3 x1 run with snapshots at
    its 100 neighbourhood times (reference/peers/drag/spf, reduced from them) re-judges to the
    remora count, window and stacked shell the run measured itself during the run."""
    import json

    from comparisons.harness.score_drag_reduced import score_reduced

    folder = cross_code.PEER_FOLDER / "spf"
    rows, summary = score_reduced(folder / "M=1_3_x1.hdf5")
    mine = {r.check: r.measured for r in rows}
    in_run = json.loads((folder / "M=1_3_x1.in_run.json").read_text())["rows"]
    for name in ("remoras", "remoras: window samples",
                 "hot particles captured at the last sample"):
        assert mine[name] == in_run[name], name
    for name in ("correlation shell: 1 + xi at the peak", "correlation shell: radius",
                 "correlation shell: width", "h_hot", "h_ij"):
        assert mine[name] == pytest.approx(in_run[name], rel=1e-9), name
    assert summary["case"].startswith("spf")


def test_the_figure_footer_names_few_revisions_and_counts_many():
    assert cross_code._revisions(set()) == "?"
    assert cross_code._revisions({"b", "a"}) == "a, b"
    assert cross_code._revisions({"a", "b", "c"}).startswith("3 revisions")


def _point(ratio, error=0.1):
    return {"ratio": ratio, "error": error}


def test_the_media_test_passes_one_mach_in_both_media_and_fails_a_mach_dependence():
    """Known good: the same R_eff/h_ij in both media agrees; known bad: the other medium 1.5x
    higher (a deliberately wrong medium dependence) differs; the control (Mach 1/3 against Mach
    1 where eq. 4 predicts sqrt(3)) must differ, and a flat Mach dependence breaks it."""
    paper, other = cross_code.PAPER_MEDIUM, cross_code.OTHER_MEDIUM
    good = {("1/3", paper["1/3"]): _point(4.0), ("1/3", other["1/3"]): _point(4.1),
            ("1", paper["1"]): _point(4.0 / 3 ** 0.5), ("1", other["1"]): _point(2.25)}
    found, control = cross_code.media(good)
    assert set(found) == {"1/3", "1"} and all(agreed for _, _, agreed in found.values())
    assert found["1/3"][1] == pytest.approx(0.1 / np.hypot(0.1, 0.1))
    assert control[2] is False and control[0] == pytest.approx(3 ** -0.5)
    assert cross_code.media_verdict({"media": found}) is True

    bad = {**good, ("1/3", other["1/3"]): _point(6.0)}
    assert cross_code.media(bad)[0]["1/3"][2] is False
    assert cross_code.media_verdict({"media": cross_code.media(bad)[0]}) is False

    flat = {**good, ("1", paper["1"]): _point(4.0)}
    assert cross_code.media(flat)[1][2] is True  # the control is broken
    assert "cannot tell a Mach dependence" in cross_code.control_sentence(
        {"a code": {"control": cross_code.media(flat)[1]}})
    assert cross_code.media_verdict({"media": {}}) is None


def test_the_other_medium_feeds_the_cross_code_section_not_table_1():
    """A Mach-1/3 x1 run in 1e7 K gas (the other medium) is left out of the tier's Table rows
    (ablation.claiming) and kept in the cross-code column under its own medium."""
    from comparisons.drag import ablation, cases, runs

    params = drag_decelerating.Params
    for label, temperature, velocity in cases.SET2_MODELS:
        assert cases.in_paper_medium({"velocity_kms": velocity, "temperature_k": temperature,
                                      "mu": params().mu, "gamma": params().gamma})
    for label, temperature, velocity in cases.OTHER_MEDIUM_MODELS:
        p = {"velocity_kms": velocity, "temperature_k": temperature, "mu": params().mu,
             "gamma": params().gamma}
        assert runs.mach_label(p) == label and not cases.in_paper_medium(p)
    fake = [runs.Run(case="c", params={**runs.resolved_parameters({"overrides": o}, params),
                             "compare_with_paper": True}, rows={})
            for o in ({"temperature_k": 1e8, "velocity_kms": 500.0},
                      {"temperature_k": 1e7, "velocity_kms": 158.1})]
    kept = ablation.claiming(fake, params)
    assert [r.params["temperature_k"] for r in kept] == [1e8]
    assert len(ablation.claiming(fake)) == 2  # the fixed scene's runs are not filtered


def test_the_record_s_tables_come_from_the_stored_files():
    """benchmarks/swift_drag.py --tables: one cost and one score row per stored run picked, the
    score row's R_eff/h_ij the scorer's R_eff over its h_ij."""
    import importlib.util

    from comparisons.harness.score_drag_reduced import score_reduced

    path = cross_code.PEER_FOLDER / "minimal" / "M=1_x1_T=1e+08.hdf5"
    assert path.exists(), f"{path} is committed with the repository (reference/peers/drag)"
    spec = importlib.util.spec_from_file_location(
        "swift_drag", cross_code.PEER_FOLDER.parents[2] / "benchmarks" / "swift_drag.py")
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    text = tool.run_tables(cross_code.PEER_FOLDER, {"M=1_x1_T=1e+08"})
    lines = [line for line in text.splitlines() if "M=1_x1_T=1e+08 |" in line]
    assert len(lines) == 4  # minimal and SPHENIX, a cost row and a score row each
    rows = {r.check: r.measured for r in score_reduced(path)[0]}
    assert f"| {rows['R_eff'] / rows['h_ij']:.2f} |" in lines[2]
