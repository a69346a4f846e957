"""benchmarks/medium_self_gravity.py: the committed record is the script's output of its data,
and its rule keeps the medium's gravity when leaving it out shifts a judged quantity."""

import copy
import importlib.util
import json
from pathlib import Path

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"


def _tool():
    spec = importlib.util.spec_from_file_location("medium_self_gravity",
                                                  BENCHMARKS / "medium_self_gravity.py")
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    return tool


def test_committed_markdown_is_generated_from_the_committed_runs():
    tool = _tool()
    record = json.loads(tool.RECORD.read_text())
    assert tool.MARKDOWN.read_text() == tool.markdown(record)


def test_rule_keeps_self_gravity_when_leaving_it_out_shifts_r_eff_by_the_scatter():
    tool = _tool()
    record = json.loads(tool.RECORD.read_text())
    assert "Verdict: leave it out" in tool.markdown(record)
    shifted = copy.deepcopy(record)
    _, rows, _ = tool.paired(record)
    for run in shifted["runs"]:  # a known-bad arm: R_eff off by one realisation scatter
        if not run["self_gravity"]:
            run["values"]["R_eff"] += rows["R_eff"]["scatter"]
    assert "Verdict: keep it" in tool.markdown(shifted)


def test_paired_shift_is_the_mean_of_the_per_seed_differences():
    tool = _tool()
    runs = [{"seed": s, "self_gravity": g, "wall_s": 1.0, "git_revision": "r",
             "values": {q: (s + (0.5 if not g else 0.0)) for q in tool.QUANTITIES}}
            for s in range(4) for g in (True, False)]
    seeds, rows, _ = tool.paired({"runs": runs})
    assert seeds == [0, 1, 2, 3]
    assert rows["R_eff"]["shift"] == 0.5 and rows["R_eff"]["per_seed"] == [0.5] * 4
