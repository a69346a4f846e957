"""Pass/fail checks: one row of metrics.json and results.csv each.

Every check states how it passes:
- ``upper_bound``: measured <= tolerance (expected is the ideal value, usually 0);
- ``absolute``: |measured - expected| <= tolerance;
- ``relative``: |measured - expected| <= tolerance * |expected|;
- ``lower_bound``: measured >= tolerance;
- ``info``: a measured number reported for tables and figures, not a pass/fail criterion:
  its ``passed`` is None (an empty cell in results.csv, null in JSON), and its ``tolerance``
  column holds the measurement's 1-sigma error.
A check whose measured value is NaN FAILS; an info row keeps its NaN, printed as NaN.

Every row also has a ``role``, which says what its verdict is evidence of (counted apart in the
report and summary.json):
- ``physics``: a claim about the solution (an error against a reference, a conservation law the
  equations imply, a feature in units of h);
- ``precondition``: the run is long or resolved enough to measure (shock travel in h, run
  length): a FAIL means "not measured", not "wrong";
- ``scheme``: a property of spf's own scheme (round-off momentum under a global step): a
  precondition of spf's runs, not applicable to another code (``spf score`` does not judge it);
- ``control``: a row of a negative-control case (a configuration known to be wrong, kept to show
  that the judge fails it); it is expected to FAIL, and its verdict is never counted against the
  engine (harness/verify.py: a control that passes is a wrong judge).
"""

import math
from dataclasses import asdict, dataclass, replace

KINDS = ("upper_bound", "absolute", "relative", "lower_bound", "info")
ROLES = ("physics", "precondition", "scheme", "control")


@dataclass(frozen=True)
class Check:
    check: str
    measured: float
    expected: float
    tolerance: float
    units: str
    reference: str
    kind: str = "upper_bound"
    case: str = ""
    role: str = "physics"

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"unknown check kind {self.kind!r}; valid: {', '.join(KINDS)}")
        if self.role not in ROLES:
            raise ValueError(f"unknown check role {self.role!r}; valid: {', '.join(ROLES)}")

    @property
    def judged(self):
        """True for a pass/fail check, False for an info row."""
        return self.kind != "info"

    @property
    def passed(self):
        """True or False for a check; None for an info row (it is not a verdict)."""
        m = float(self.measured)
        if self.kind == "info":
            return None
        if math.isnan(m):
            return False
        if self.kind == "upper_bound":
            return m <= self.tolerance
        if self.kind == "lower_bound":
            return m >= self.tolerance
        if self.kind == "absolute":
            return abs(m - self.expected) <= self.tolerance
        return abs(m - self.expected) <= self.tolerance * abs(self.expected)

    def row(self):
        row = asdict(self)
        row["measured"] = float(self.measured)
        row["passed"] = self.passed
        return row

    def status(self):
        """"PASS", "FAIL" or "INFO", as the CLI and the report print it."""
        if not self.judged:
            return "INFO"
        return "PASS" if self.passed else "FAIL"


def all_passed(checks):
    """True when every judged check passed (info rows are not verdicts)."""
    return all(c.passed for c in checks if c.judged)


def from_row(row):
    """A Check back from a stored row (metrics.json, results.csv): ``passed`` is recomputed."""
    fields = {k: row[k] for k in ("check", "measured", "expected", "tolerance", "units",
                                  "reference", "kind", "case", "role") if k in row}
    if not fields.get("role"):  # rows stored before roles existed
        fields.pop("role", None)
    for key in ("measured", "expected", "tolerance"):
        fields[key] = float("nan") if fields.get(key) is None else float(fields[key])
    return Check(**fields)


def upper_bound(check, measured, limit, units, reference, expected=0.0, role="physics"):
    return Check(check, float(measured), expected, limit, units, reference, "upper_bound",
                 role=role)


def lower_bound(check, measured, limit, units, reference, expected=float("nan"),
                role="physics"):
    return Check(check, float(measured), expected, limit, units, reference, "lower_bound",
                 role=role)


def absolute(check, measured, expected, tolerance, units, reference, role="physics"):
    return Check(check, float(measured), float(expected), tolerance, units, reference, "absolute",
                 role=role)


def relative(check, measured, expected, tolerance, units, reference, role="physics"):
    return Check(check, float(measured), float(expected), tolerance, units, reference, "relative",
                 role=role)


def info(check, measured, units, reference, error=float("nan"), expected=float("nan")):
    """A measured value for the record (not a verdict); error goes in the tolerance column."""
    return Check(check, float(measured), expected, error, units, reference, "info")


def unjudged(check, why):
    """The same row kept for the record as 'info' (it no longer passes or fails), with why."""
    if check.kind == "info":
        return check
    return replace(check, kind="info", reference=f"{check.reference}; not judged: {why}")
