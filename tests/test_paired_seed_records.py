"""The paired-seed records of benchmarks/ (medium_self_gravity.py, drag_time_stepping.py): each
committed markdown is its script's output of the committed data, and the rule keeps the reference
arm when the change shifts a judged quantity."""

import copy
import importlib.util
import json
from pathlib import Path

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"


def _tool(name="medium_self_gravity"):
    spec = importlib.util.spec_from_file_location(name, BENCHMARKS / f"{name}.py")
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    return tool


def test_committed_markdown_is_generated_from_the_committed_runs():
    tool = _tool()
    record = json.loads(tool.RECORD.read_text())
    assert tool.MARKDOWN.read_text() == tool.markdown(record)


def test_rule_keeps_self_gravity_when_leaving_it_out_shifts_a_judged_quantity():
    tool = _tool()
    record = json.loads(tool.RECORD.read_text())
    text = tool.markdown(record)
    assert "Verdict of the rule as fixed (R_eff and V_end / V_0): leave it out" in text
    assert "every quantity the tier judges" in text and text.rstrip().endswith(").")
    _, rows, _ = tool.paired(record)
    assert tool.holds(rows, tool.JUDGED) and not tool.holds(rows, tool.TIER_JUDGED)
    shifted = copy.deepcopy(record)
    for run in shifted["runs"]:  # a known-bad arm: R_eff off by one realisation scatter
        if not run["self_gravity"] and run["model"] == "M=1/3 x1":
            run["values"]["R_eff"] += rows["R_eff"]["scatter"]
    _, shifted_rows, _ = tool.paired(shifted)
    assert not tool.holds(shifted_rows, tool.JUDGED)
    assert "Verdict of the rule as fixed (R_eff and V_end / V_0): keep it" in tool.markdown(shifted)


def test_paired_shift_is_the_mean_of_the_per_seed_differences():
    tool = _tool()
    runs = [{"model": "M=1/3 x1", "seed": s, "self_gravity": g, "wall_s": 1.0, "git_revision": "r",
             "values": {q: (s + (0.5 if not g else 0.0)) for q in tool.QUANTITIES}}
            for s in range(4) for g in (True, False)]
    seeds, rows, _ = tool.paired({"runs": runs})
    assert seeds == [0, 1, 2, 3]
    assert rows["R_eff"]["shift"] == 0.5 and rows["R_eff"]["per_seed"] == [0.5] * 4


def test_time_stepping_record_is_generated_from_its_runs_and_judged_by_the_same_rule():
    tool = _tool("drag_time_stepping")
    record = json.loads(tool.RECORD.read_text())
    text = tool.markdown(record)
    assert tool.MARKDOWN.read_text() == text
    equal = copy.deepcopy(record)  # a known-good change: the individual arm equal to the global
    by_seed = {r["seed"]: r for r in equal["runs"] if r["time_stepping"] == "global"}
    for run in equal["runs"]:
        if run["time_stepping"] == "individual":
            run["values"] = dict(by_seed[run["seed"]]["values"])
    assert "the results are kept" in tool.markdown(equal)
