"""Check rows: info rows are not verdicts, NaN never passes, JSON is strict."""

import json
import math

from comparisons.common import checks
from comparisons.common.jsonio import dumps


def test_info_row_is_not_a_verdict():
    row = checks.info("drag", 1.0, "dyne", "measured", error=0.1)
    assert row.passed is None and not row.judged
    assert row.row()["passed"] is None
    assert row.status() == "INFO"


def test_nan_check_fails_and_nan_info_stays_nan():
    assert checks.upper_bound("L1", float("nan"), 1.0, "", "x").passed is False
    assert checks.lower_bound("order", float("nan"), 0.5, "", "x").status() == "FAIL"
    row = checks.info("peak", float("nan"), "", "x")
    assert math.isnan(row.measured) and row.passed is None


def test_each_kind_passes_and_fails():
    assert checks.upper_bound("a", 1.0, 1.0, "", "").passed
    assert not checks.upper_bound("a", 1.0 + 1e-12, 1.0, "", "").passed
    assert checks.lower_bound("a", 2.0, 2.0, "", "").passed
    assert not checks.lower_bound("a", 1.9, 2.0, "", "").passed
    assert checks.absolute("a", 2.1, 2.0, 0.1 + 1e-12, "", "").passed
    assert not checks.absolute("a", 2.2, 2.0, 0.1, "", "").passed
    assert checks.relative("a", 11.0, 10.0, 0.1, "", "").passed
    assert not checks.relative("a", 11.5, 10.0, 0.1, "", "").passed


def test_all_passed_ignores_info_rows():
    rows = [checks.info("x", float("nan"), "", ""), checks.upper_bound("a", 0.0, 1.0, "", "")]
    assert checks.all_passed(rows)
    assert not checks.all_passed(rows + [checks.upper_bound("b", 2.0, 1.0, "", "")])


def test_row_round_trip_recomputes_the_verdict():
    row = checks.absolute("a", 2.5, 2.0, 0.1, "", "").row()
    row["passed"] = True  # a tampered or stale verdict is not trusted
    assert checks.from_row(json.loads(dumps(row))).passed is False


def test_json_is_strict():
    text = dumps({"a": float("nan"), "b": float("inf"), "c": [1.0, float("-inf")]})
    assert json.loads(text) == {"a": None, "b": None, "c": [1.0, None]}
    assert "NaN" not in text and "Infinity" not in text
