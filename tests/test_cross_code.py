"""The report's cross-code section (issue 13): spf beside SWIFT on the same problem, each peer
scored by the scene's own metrics, with ratio and closeness taken from the rows."""

import json

import pytest

from comparisons.harness import cross_code, report
from comparisons.harness.claims import VERIFICATION, Claim
from reference import peers

# reference/peers/README.md (3 significant figures; 1 % covers the rounding)
README_RELATIVE_TOLERANCE = 0.01
README_SOD_L1_DENSITY = {"SWIFT minimal": 0.0222, "SWIFT SPHENIX": 0.0232}
L1_DENSITY = "L1 density in 0.6 < x < 1.5"


def _as_spf_case(summary, case="res32"):
    """A peer's scored rows standing in for spf's case (the machinery, not spf, is tested)."""
    rows = [{**r, "scene": "sod", "case": case} for r in summary["checks"]]
    run = {"scene": "sod", "case": case, "revision": "abc123",
           "parameters": {"resolution": 32, "initial_particles": "peer"}}
    return [run], rows


def test_peers_are_scored_by_the_scene_with_the_readme_values():
    scored = dict(cross_code.peer_scores("sod", 32))
    assert set(scored) == set(README_SOD_L1_DENSITY)
    for label, summary in scored.items():
        row = next(r for r in summary["checks"] if r["check"] == L1_DENSITY)
        assert row["measured"] == pytest.approx(README_SOD_L1_DENSITY[label],
                                                rel=README_RELATIVE_TOLERANCE)
    assert cross_code.peer_scores("sod", 16) == ()


def test_build_sets_spf_beside_the_peers_with_ratio_and_closeness():
    sphenix = dict(cross_code.peer_scores("sod", 32))["SWIFT SPHENIX"]
    runs, rows = _as_spf_case(sphenix)
    [entry] = cross_code.build(runs, rows)
    assert (entry["scene"], entry["resolution"], entry["same_particles"]) == ("sod", 32, True)
    row = next(r for r in entry["rows"] if r["check"] == L1_DENSITY)
    assert row["exact"] == 0.0
    assert row["values"]["spf"] == row["values"]["SWIFT SPHENIX"]
    assert row["ratio"] == pytest.approx(row["values"]["spf"] / row["values"]["SWIFT minimal"])
    assert row["closer"] == "SWIFT minimal"  # SPHENIX's L1 is the larger (README)
    assert all(cross_code.RATIO_MARK not in r["check"] for r in entry["rows"])
    shock = next(r for r in entry["rows"] if r["check"] == "shock position")
    assert shock["exact"] == pytest.approx(1.3689, abs=1e-4)  # Toro's exact shock at t = 0.2
    assert entry["passed"]["spf"] == entry["passed"]["SWIFT SPHENIX"]


def test_no_section_without_an_spf_case_at_the_peer_resolution():
    sphenix = dict(cross_code.peer_scores("sod", 32))["SWIFT SPHENIX"]
    runs, rows = _as_spf_case(sphenix)
    runs[0]["parameters"]["resolution"] = 128  # no peer snapshot kept at 128 (reference/peers)
    assert peers.path("sod", 128) is None
    assert cross_code.build(runs, rows) == []
    assert cross_code.markdown([]) == ""


def test_runtime_points_come_from_the_side_by_side_timings(tmp_path):
    assert cross_code.runtime_points("sod", 32, tmp_path) == []
    record = {"scene": "sod", "resolution": 32,
              "best": {"spf": {"cpu_s": 20.0, "wall_s": 21.0, "load_at_best": [[1.0], [1.5]],
                               "errors": {L1_DENSITY: 0.0253}},
                       "swift": {"cpu_s": 4.0, "wall_s": 2.5, "load_at_best": [[1.0], [1.1]],
                                 "errors": {L1_DENSITY: 0.0222}}}}
    (tmp_path / "side_by_side_sod32.json").write_text(json.dumps(record))
    (tmp_path / "side_by_side_sod64.json").write_text(json.dumps({**record, "resolution": 64}))
    points = cross_code.runtime_points("sod", 32, tmp_path)
    assert [(p["code"], p["cpu_s"]) for p in points] == [("spf", 20.0), ("SWIFT", 4.0)]
    assert points[1]["errors"][L1_DENSITY] == 0.0222 and points[0]["load"] == "1.0, 1.5"


def test_the_report_renders_the_section_after_the_claims(monkeypatch, tmp_path):
    sphenix = dict(cross_code.peer_scores("sod", 32))["SWIFT SPHENIX"]
    runs, rows = _as_spf_case(sphenix)
    entries = cross_code.build(runs, rows)
    claim = Claim(VERIFICATION, "Sod: a claim", "reference", "measured", rows[:1], scene="sod")
    model = {"tier": "quick", "rows": rows, "runs": runs, "claims": [claim], "discussions": {},
             "tables": {}, "notices": {}, "provenance": [], "cross_code": entries}
    text = report.markdown(model)
    claims_at = text.index("## Verification scenes")
    section_at = text.index("## spf beside another code")
    assert claims_at < section_at < text.index("## Evidence")
    assert "| metric | exact | spf | SWIFT minimal | SWIFT SPHENIX |" in text
    assert "SWIFT 2026.04 (v2026.04-57-g8a8f0d79-dirty)" in text
    assert "no timing of the peer" in text
    assert "| nan" not in text and "nan |" not in text  # cells that do not apply are empty
