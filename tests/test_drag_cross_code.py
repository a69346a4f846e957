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
                           f"paper's {len(names) + 1} claims judged here")
    assert "misses 1 in every scheme" in text
    lines = {line.split(":")[0]: line for line in text.splitlines() if line.startswith("- ")}
    assert "spf-specific" in lines["- Table 1, Mach 1/3"]
    assert "missed by every scheme on the same side" in lines["- Table 1, Mach 1"]
    assert "scheme-dependent" in lines["- eq. 4"]  # minimal fits a = 2.4, SPHENIX does not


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
    assert "| Mach | paper R_eff/h_ij | spf arithmetic | SWIFT minimal | SWIFT SPHENIX |" in text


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
