"""The verification report's cross-code section: spf beside the peer codes on the same problem.

For each scene and resolution where a peer snapshot is kept (reference/peers: SWIFT 2026.04,
minimal SPH and SPHENIX, Sod and Sedov at 32), and where the tier ran spf's case at that
resolution, the peers' snapshots are scored by harness/score.py (the scene's own metrics, so
the rows are the ones spf's case has) and set beside spf's rows: each judged metric, the exact
value, every code's value and verdict under the scene's ceilings, the ratio spf / SWIFT minimal
(the peer of the peer rule), and which of spf and SWIFT minimal is closer to the exact value.
Where a peer's run time is known (benchmarks/results/side_by_side_*.json, written by
benchmarks/swift_side_by_side.py on the same particles), the run-time-against-error points of
both codes follow; where none is stored, ``runtime_points`` returns nothing and the section
says so.

Interface: ``build(runs, rows)`` makes the model's ``cross_code`` entry (a list of dicts, one
per scene and resolution) from verify's run summaries and result rows; ``markdown(entries)``
renders it for report.py.
"""

import functools
import json
import math
from pathlib import Path

from reference import peers

from .formatting import number, table
from .score import NEEDS_INITIAL, code_label, score_snapshots

SCHEME_LABELS = {"minimal": "SWIFT minimal", "sphenix": "SWIFT SPHENIX"}
PEER = "SWIFT minimal"  # the peer of the peer rule (docs/design.md)
RATIO_MARK = "spf / SWIFT minimal"  # the scenes' own ratio rows, not metrics of their own
BENCH_RESULTS = Path(__file__).resolve().parents[2] / "benchmarks" / "results"


@functools.lru_cache(maxsize=None)
def peer_scores(scene_name, resolution):
    """((label, summary), ...) of the peer snapshots of a scene at a resolution, each scored by
    the scene's own metrics (harness/score.py); () when none are kept."""
    out = []
    for scheme, label in SCHEME_LABELS.items():
        path = peers.path(scene_name, resolution, scheme)
        if path is None:
            return ()
        initial = peers.initial_path(scene_name, resolution) if scene_name in NEEDS_INITIAL \
            else None
        *_, summary = score_snapshots(scene_name, [path], resolution=resolution,
                                      initial=initial)
        out.append((label, summary))
    return tuple(out)


def _spf_case(runs, scene_name, resolution):
    """spf's judged run of the scene at the resolution (the one on the peer's particles first)."""
    found = [s for s in runs if s["scene"] == scene_name and s.get("judged", True) is not False
             and s.get("parameters", {}).get("resolution") == resolution]
    found.sort(key=lambda s: s["parameters"].get("initial_particles") != "peer")
    return found[0] if found else None


def _exact(row):
    """The exact (ideal) value a row is compared with, or None: a judged row's expected value;
    0 for an L1 norm against the exact solution (a measured value since the layered judge)."""
    if row["kind"] == "info":
        return 0.0 if row["check"].startswith("L1 ") and " / " not in row["check"] else None
    expected = row.get("expected")
    if expected is None or not math.isfinite(float(expected)):
        return None
    return float(expected)


def compare_rows(spf_rows, peer_summaries):
    """One dict per judged metric that spf and every peer have: exact, values, verdicts,
    ratio spf / SWIFT minimal, and which of the two is closer to the exact value."""
    peer_rows = {label: {r["check"]: r for r in summary["checks"]}
                 for label, summary in peer_summaries}
    out = []
    for row in spf_rows:
        name = row["check"]
        if RATIO_MARK in name or (row["kind"] == "info" and _exact(row) is None):
            continue  # a ratio, or a measured value with nothing to be closer to
        if not all(name in rows for rows in peer_rows.values()):
            continue
        values = {"spf": float(row["measured"]),
                  **{label: float(rows[name]["measured"]) for label, rows in peer_rows.items()}}
        verdicts = {"spf": row["passed"],
                    **{label: rows[name]["passed"] for label, rows in peer_rows.items()}}
        exact = _exact(row)
        peer = values.get(PEER)
        ratio = values["spf"] / peer if peer not in (None, 0.0) else float("nan")
        closer = ""
        if exact is not None and peer is not None:
            ours, theirs = abs(values["spf"] - exact), abs(peer - exact)
            closer = "spf" if ours < theirs else PEER if theirs < ours else "equal"
        out.append({"check": name, "units": row.get("units") or "", "exact": exact,
                    "values": values, "verdicts": verdicts, "ratio": ratio, "closer": closer})
    return out


def runtime_points(scene_name, resolution, results=BENCH_RESULTS):
    """[{code, cpu_s, wall_s, errors}] of spf and the peer at a scene and resolution, from the
    side-by-side timings on the same particles (benchmarks/swift_side_by_side.py's JSON:
    scene, resolution, best.{spf,swift}.{cpu_s, wall_s, errors}); [] when none are stored."""
    points = []
    for path in sorted(Path(results).glob("side_by_side_*.json")):
        try:
            record = json.loads(path.read_text())
        except (OSError, ValueError):
            continue
        if record.get("scene") != scene_name or record.get("resolution") != resolution:
            continue
        for code, best in record.get("best", {}).items():
            load = best.get("load_at_best") or []
            points.append({"code": "SWIFT" if code == "swift" else code,
                           "cpu_s": best.get("cpu_s"), "wall_s": best.get("wall_s"),
                           "load": ", ".join(str(x[0] if isinstance(x, (list, tuple)) else x)
                                             for x in load),
                           "errors": best.get("errors", {}), "source": path.name})
    return points


def build(runs, rows):
    """The model's ``cross_code`` entry: one dict per scene and resolution with a kept peer
    snapshot and a judged spf case (see the module docstring)."""
    entries = []
    for scene_name, resolution in sorted(peers.SNAPSHOTS):
        case = _spf_case(runs, scene_name, resolution)
        if case is None:
            continue
        scored = peer_scores(scene_name, resolution)
        if not scored:
            continue
        spf_rows = [r for r in rows if r["scene"] == scene_name and r["case"] == case["case"]]
        compared = compare_rows(spf_rows, scored)
        verdicts = {label: _tally(summary["checks"]) for label, summary in scored}
        verdicts["spf"] = _tally(spf_rows)
        entries.append({
            "scene": scene_name, "resolution": resolution, "case": case["case"],
            "same_particles": case["parameters"].get("initial_particles") == "peer",
            "codes": {"spf": f"spf {case.get('revision') or case.get('git_revision', '')}".strip(),
                      **{label: f"{code_label(summary['code'])} "
                                f"({summary['code']['revision']})"
                         for label, summary in scored}},
            "rows": compared, "passed": verdicts,
            "timings": runtime_points(scene_name, resolution)})
    return entries


def _tally(rows):
    """(passed, judged) of a list of rows."""
    judged = [r for r in rows if r["kind"] != "info"]
    return sum(r["passed"] is True for r in judged), len(judged)


def _value(value, passed):
    text = number(value)
    return f"**{text} FAIL**" if passed is False else text


def markdown(entries):
    """The section as markdown ('' when there is nothing to compare)."""
    if not entries:
        return ""
    out = ["## spf beside another code: SWIFT on the same problem", "",
           "Each peer snapshot is judged here by the scene's own metrics and ceilings "
           "(`spf score`), so every code's value below is measured by the same function and "
           "held to the same limit. A **FAIL** marks a value beyond the scene's ceiling.", ""]
    for e in entries:
        labels = [label for label in e["codes"] if label != "spf"]
        closer = [r["closer"] for r in e["rows"] if r["closer"]]
        particles = ("the very particles SWIFT ran from" if e["same_particles"]
                     else "spf's own glass (not SWIFT's particles)")
        codes = "; ".join([e["codes"]["spf"]] + [f"{label}: {e['codes'][label]}"
                                                for label in labels])
        passes = ", ".join(f"{label} {e['passed'][label][0]} of {e['passed'][label][1]}"
                           for label in ["spf", *labels])
        ranking = (f" spf is closer to the exact value than {PEER} in {closer.count('spf')} of "
                   f"{len(closer)} metrics, {PEER} in {closer.count(PEER)}"
                   + (f", the two equal in {closer.count('equal')}" if "equal" in closer
                      else "") + "." if closer else "")
        out += [f"### {e['scene']} at resolution {e['resolution']}", "",
                f"spf's case `{e['case']}` ran from {particles}. Codes: {codes}. Checks of the "
                f"scene passed: {passes}.{ranking}", ""]
        body = [[r["check"], number(r["exact"]) if r["exact"] is not None else "",
                 *[_value(r["values"][c], r["verdicts"][c]) for c in ["spf", *labels]],
                 number(r["ratio"], 3), r["closer"], r["units"]] for r in e["rows"]]
        out += [table(["metric", "exact", "spf", *labels, RATIO_MARK, "closer to exact",
                       "units"], body), ""]
        if e["timings"]:
            points = e["timings"]
            names = [r["check"] for r in e["rows"] if any(r["check"] in p["errors"]
                                                          for p in points)]
            out += ["Run time against error (same particles; the least-CPU repeat, with the "
                    "machine's load beside it):", "",
                    table(["", *[p["code"] for p in points]],
                          [["CPU s", *[number(p["cpu_s"], 3) for p in points]],
                           ["wall s", *[number(p["wall_s"], 3) for p in points]],
                           ["load (1 min) before, after", *[p["load"] for p in points]],
                           *[[name, *[number(_plain(p["errors"].get(name))) for p in points]]
                             for name in names]]), ""]
        else:
            out += ["Run time against error: no timing of the peer on these particles is "
                    "stored (benchmarks/results/side_by_side_*.json).", ""]
    return "\n".join(out) + "\n"


def _plain(value):
    """A side-by-side error as a number (the JSON may hold a number or {"value": ...})."""
    if isinstance(value, dict):
        value = value.get("value", value.get("measured"))
    try:
        return float(value)
    except (TypeError, ValueError):
        return None
