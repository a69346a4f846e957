"""Claims: the first page of a report, one row per statement a reader wants answered.

A claim names what the paper (or a reference solution) says, what spf measures, and the verdict,
which is never typed by hand: it follows from the check rows the claim rests on (FAIL if any of
them failed, PASS if all passed, INFO when the rows are measurements only, NOT RUN when the tier
ran none of them). A scene contributes claims through its optional hook
``claims(summaries, rows) -> [Claim]``; a scene without one gets a single claim made of all its
judged rows.
"""

from dataclasses import dataclass, field

from .formatting import anchor, number, value_with_error

PAPER, VERIFICATION, CONTROL = "paper", "verification", "control"
VERDICTS = ("PASS", "FAIL", "INFO", "NOT RUN")


@dataclass
class Claim:
    section: str  # PAPER (Tittley et al. 2001), VERIFICATION (analytic solutions, peers) or
    # CONTROL (a negative control: a configuration known to be wrong, which must FAIL)
    title: str  # what is claimed, e.g. "eq. 4: R_eff/h_ij = 2.4 M^-1/2"
    reference: str  # the paper's or the reference's value, with its citation
    measured: str  # spf's value with its error
    rows: list = field(default_factory=list)  # the result rows (dicts) the verdict rests on
    figure: str = None  # a figure file, relative to the report folder
    caption: str = ""  # the figure's caption, filled from the data
    scene: str = ""
    note: str = ""  # one line of context (e.g. why a row is not judged)

    @property
    def verdict(self):
        judged = [r for r in self.rows if r["kind"] != "info"]
        if not self.rows:
            return "NOT RUN"
        if not judged:
            return "INFO"
        return "PASS" if all(r["passed"] is True for r in judged) else "FAIL"

    @property
    def anchor(self):
        return anchor("claim", self.scene, self.title)[:64].rstrip("-")


def select(rows, check=None, prefix=None, case=None, contains=None):
    """Rows whose check name equals ``check``, starts with ``prefix`` or contains ``contains``,
    optionally of one case."""
    out = []
    for row in rows:
        name = row["check"]
        if check is not None and name != check:
            continue
        if prefix is not None and not name.startswith(prefix):
            continue
        if contains is not None and contains not in name:
            continue
        if case is not None and row["case"] != case:
            continue
        out.append(row)
    return out


def row_value(row):
    """A row's measured value as the report prints it: with its error for an info row."""
    if row["kind"] == "info":
        return value_with_error(row["measured"], row["tolerance"])
    return number(row["measured"])


def row_reference(row):
    """What a judged row was compared with, in words (empty for info rows)."""
    kind, expected, tolerance = row["kind"], row["expected"], row["tolerance"]
    if kind == "upper_bound":
        return f"≤ {number(tolerance)}"
    if kind == "lower_bound":
        return f"≥ {number(tolerance)}"
    if kind == "absolute":
        return f"{number(expected)} ± {number(tolerance)}"
    if kind == "relative":
        return f"{number(expected)} ± {number(100 * float(tolerance), 3)} %"
    return ""


def from_rows(section, title, rows, scene, reference=None, measured=None, figure=None,
              caption="", note=""):
    """A claim resting on ``rows``; reference and measured default to the first row's."""
    first = rows[0] if rows else None
    if reference is None:
        reference = row_reference(first) if first else ""
        if first:
            reference = f"{reference} ({first['reference']})" if reference else first["reference"]
    if measured is None:
        measured = row_value(first) if first else ""
    return Claim(section, title, reference, measured, list(rows), figure, caption, scene, note)


def default_claims(scene, rows):
    """One claim of all the judged rows of a scene without a claims hook."""
    judged = [r for r in rows if r["kind"] != "info"]
    if not judged:
        return []
    passed = sum(r["passed"] is True for r in judged)
    return [Claim(VERIFICATION, f"{scene.NAME}: every check", scene.DESCRIPTION,
                  f"{passed} of {len(judged)} checks pass", judged, scene=scene.NAME)]


def figure_of(summaries, case):
    """(figure path relative to the report folder, caption) of a case's run figure, or
    (None, "") when the case did not run or made no figure. The caption is filled from the run:
    particles, steps, the revision and code hash that made it."""
    for s in summaries:
        if s["case"] == case and s.get("figure"):
            caption = (f"{s['scene']} / {case}: {number(s.get('n_particles'))} particles, "
                       f"{number(s.get('steps'))} steps; spf revision "
                       f"{s.get('revision', s.get('git_revision', '?'))}, code hash "
                       f"{s.get('code_hash', 'not recorded')}")
            return f"{s['out_dir']}/{s['figure']}", caption
    return None, ""


def ratio_text(rows, names):
    """'name value (ratio x)' for each of ``names`` ({label: (value row, ratio row)})."""
    parts = []
    for label, (value_row, ratio_row) in names.items():
        if value_row is None:
            continue
        text = f"{label} {row_value(value_row)}"
        if ratio_row is not None:
            text += f" ({number(ratio_row['measured'], 3)}x)"
        parts.append(text)
    return ", ".join(parts)
