"""``spf verify``: run every case of a tier, judge it, write results.csv, summary.json and the
report (report.md, report.html).

Each scene lists its cases per tier in ``TIERS`` ({"quick": {case: overrides}, "full": ...}), or
returns them from a ``tiers()`` hook (the drag scenes: their case lists live outside the hashed
run code, harness/provenance.py); a scene with neither runs its defaults in the quick and full
tiers.

Stored runs: with ``resume`` (or ``stored_only``) a finished case in the run folder is reused
only when its recorded parameters AND the content hash of the code that made it
(harness/provenance.py) equal the current ones; otherwise it is run again (``resume``) or listed
as stale and left out of the verdicts (``stored_only``; with ``keep_stale`` too they are judged,
and the report's first line says they are stale and since which revision).

Where it writes: a verify writes by default to runs/verify/TIER (untracked: /runs/ is in
.gitignore), so that a user's run never rewrites a committed report; the committed reports
(reports/TIER) are made with an explicit ``out``. ``stored_only`` reads the runs from ``source``
(default: the committed report of the tiers, ``committed_source``) and writes the report to
runs/verify/TIER-rebuilt unless ``out`` names a folder. A verify that ran no checks leaves no
report behind (and removes the folder it made, when nothing ran into it).

Cases are independent: ``jobs`` > 1 runs them in that many processes (one numba thread each),
and ``executor="dask"`` sends them to a dask.distributed scheduler; the rows are the same
whichever way they ran.

Several tiers make one report (``tier=("full", "ablation")``, ``spf verify --tier full --tier
ablation``): the cases of each, in order, where a case whose resolved parameters repeat one
already listed for its scene is left out (it would be the same run twice: the same model and
seed counted as two realisations). The report and its default folder are named
"full+ablation".
"""

import functools
import json
import os
import re
import time
from dataclasses import dataclass, field
from datetime import datetime
from pathlib import Path

import pandas as pd

from dataclasses import replace

from ..common.checks import ROLES, from_row, unjudged
from ..common.jsonio import dumps, plain, write_atomic
from . import cross_code, report
from .claims import CONTROL, default_claims
from .contract import report_hook
from .provenance import code_hash, revision
from .registry import get_scene, scene_names
from .runner import params_dict, resolve_params

# kind: upper_bound | absolute | relative | lower_bound | info (comparisons.common.checks);
# passed is empty for info rows, which are measured values, not verdicts.
RESULT_COLUMNS = ["scene", "case", "check", "kind", "role", "measured", "expected", "tolerance",
                  "units", "passed", "reference"]
TIERS = ("quick", "full", "stress", "ablation")
EXECUTORS = ("local", "dask")
# Exit statuses of a verify (the CLI returns them).
ALL_PASSED, SOME_FAILED, NO_CHECKS = 0, 1, 2
RUNS_FOLDER = Path("runs") / "verify"  # a verify's default output: untracked (.gitignore /runs/)
COMMITTED_FOLDER = Path("reports")  # the committed reports, one folder each (reports/TIER)
CLOSING_LINES = 20  # the failures the end of a verify names, one a line: at most a screen


@dataclass
class Outcome:
    status: int  # ALL_PASSED, SOME_FAILED or NO_CHECKS
    out: Path
    judged: int = 0
    passed: int = 0
    message: str = ""
    runs: list = field(default_factory=list)
    failing_claims: list = field(default_factory=list)  # titles of the claims that FAIL
    failing_checks: list = field(default_factory=list)  # "scene / case: check" of FAIL rows
    changed_verdicts: list = field(default_factory=list)  # against the committed report
    committed: Path = None  # the committed report compared with (None: none or the same)


def scene_tiers(scene):
    """{tier: {case: overrides}} from the scene's ``tiers()`` hook (case lists kept outside the
    hashed run code) or its ``TIERS``; None when it has neither."""
    if hasattr(scene, "tiers"):
        return scene.tiers()
    return getattr(scene, "TIERS", None)


def cases(scene, tier):
    tiers = scene_tiers(scene)
    if tiers is None:
        return {"default": {}} if tier in ("quick", "full") else {}
    return tiers.get(tier, {})


def case_folder(case):
    """A folder name for a case: its name with anything but letters, digits and ._=- as '_'."""
    return re.sub(r"[^A-Za-z0-9._=-]+", "_", case).strip("_") or "case"


def _read_json(path):
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError) as error:
        raise StoredRunError(f"{path}: unreadable stored run ({error}); delete the file or "
                             "its folder to run the case again") from None


class StoredRunError(ValueError):
    """A stored run's files are unreadable (the CLI reports it as an input error, exit 2)."""


def stored_summary(scene, overrides, run_dir, keep_stale=False):
    """(summary, reason): the stored summary of this case when its parameters and code hash
    match the current ones, else (None, why not); with ``keep_stale`` also when only the code
    hash differs (the reason then starts "stale"), a parameter the older code did not have
    counting as matching when the case leaves it at its default."""
    metrics, params = run_dir / "metrics.json", run_dir / "params.json"
    if not (metrics.exists() and params.exists()):
        return None, "no stored run"
    stored = _read_json(params)
    wanted = plain(params_dict(resolve_params(scene, overrides)))
    if keep_stale:  # parameters added since the run, at their defaults, are what it ran
        default = plain(params_dict(resolve_params(scene, {})))
        recorded = stored.get("parameters", {})
        wanted = {k: v for k, v in wanted.items() if k in recorded or v != default.get(k)}
    if stored.get("parameters") != wanted:
        keys = sorted(k for k in set(wanted) | set(stored.get("parameters", {}))
                      if stored.get("parameters", {}).get(k, "<absent>") != wanted.get(k,
                                                                                  "<absent>"))
        return None, "parameters differ: " + ", ".join(keys)
    stored_hash = stored.get("code", {}).get("code_hash")
    current = code_hash(scene.__name__)
    if stored_hash != current:
        reason = f"code differs (stored {stored_hash or 'none recorded'}, current {current})"
        return (_read_json(metrics), f"stale: {reason}") if keep_stale else (None, reason)
    return _read_json(metrics), "reused"


@dataclass
class Case:
    scene: object
    name: str
    overrides: dict
    run_dir: Path
    summary: dict = None
    status: str = ""  # "ran", "reused", or why it was not run


def tier_list(tier):
    """The tiers of a report, a tuple: ``tier`` is a name, names joined by "+", or a sequence
    of names."""
    tiers = tuple(tier.split("+")) if isinstance(tier, str) else tuple(tier)
    for name in tiers:
        if name not in TIERS:
            raise ValueError(f"unknown tier {name!r}; tiers: {', '.join(TIERS)}")
    if not tiers:
        raise ValueError(f"no tier given; tiers: {', '.join(TIERS)}")
    return tuple(dict.fromkeys(tiers))


def tier_label(tier):
    """One name for the report of one or several tiers: "full", "full+ablation"."""
    return "+".join(tier_list(tier))


def plan(tier, only, folder):
    """The cases of the tier (or tiers, in order, a repeated model left out) of the scenes."""
    names = list(only) if only else scene_names()
    scenes = [get_scene(name) for name in names]  # fail on a bad name before any work
    planned, seen = [], {}
    for scene in scenes:
        for name in tier_list(tier):
            for case, overrides in cases(scene, name).items():
                run_dir = folder / scene.NAME / case_folder(case)
                key = (scene.NAME, json.dumps(plain(params_dict(resolve_params(scene, overrides))),
                                              sort_keys=True))
                if key in seen:
                    continue  # the same model again (another tier's name for it)
                if run_dir in seen.values():
                    raise ValueError(f"{scene.NAME}: two cases of the tiers {tier_label(tier)} "
                                     f"share the folder {run_dir.name} with different parameters")
                seen[key] = run_dir
                planned.append(Case(scene, case, dict(overrides), run_dir))
    return planned, scenes


def _run_case(scene_name, case, overrides, run_dir, threads=None):
    """Run one case into run_dir and return its summary (also in a worker process)."""
    if threads:
        import numba

        numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
    from spf.errors import NumericalBreakdown

    from .runner import run_scene

    scene = get_scene(scene_name)
    start = time.perf_counter()
    try:
        _, _, summary = run_scene(scene, overrides, run_dir, case=case, write_snapshots=False)
    except NumericalBreakdown as error:
        summary = breakdown_summary(scene, overrides, run_dir, case, error,
                                    time.perf_counter() - start)
    return summary


def breakdown_summary(scene, overrides, run_dir, case, error, wall):
    """The summary of a case stopped by NumericalBreakdown, stored as its metrics.json (so
    --resume reuses it like any other): the scene's ``breakdown_checks(error, p)`` rows if it
    has the hook (e.g. info rows for a Courant-sweep case, which explores where runs break),
    else one FAIL row with the fraction of t_end reached and the breakdown's message; and
    "breakdown" with the step, time, quantity, particle and message."""
    from dataclasses import replace

    from ..common.checks import all_passed
    from ..common.stress import breakdown_rows
    from .runner import code_info

    p = resolve_params(scene, overrides)
    checks = [replace(c, case=case) for c in
              getattr(scene, "breakdown_checks", breakdown_rows)(error, p)]
    info = code_info(scene.physics(p), scene)
    particles, _, _ = scene.initial_conditions(p)
    summary = {"scene": scene.NAME, "case": case, "checks": [c.row() for c in checks],
               "wall_s": wall, "steps": int(error.step or 0), "n_particles": particles.n,
               "neighbour_pairs": 0, "git_revision": info["git_revision"],
               "revision": info["revision"], "clean": info["clean"],
               "code_hash": info["code_hash"], "parameters": params_dict(p), "t_end": p.t_end,
               "judged_checks": sum(c.judged for c in checks),
               "passed": all_passed(checks) if any(c.judged for c in checks) else None,
               "breakdown": {"step": error.step, "time": error.time, "quantity": error.quantity,
                             "particle": error.particle,
                             "particle_id": getattr(error, "particle_id", None),
                             "message": str(error)}}
    write_atomic(Path(run_dir) / "metrics.json", dumps(summary))
    return summary


def _run_remote(scene_name, case, overrides):
    """A dask task: run in a private folder and send back the summary and the files."""
    import tempfile

    with tempfile.TemporaryDirectory() as folder:
        summary = _run_case(scene_name, case, overrides, Path(folder), threads=1)
        files = {p.name: p.read_bytes() for p in Path(folder).iterdir() if p.is_file()}
    return summary, files


def execute(pending, jobs=1, executor="local", scheduler=None, log=print):
    """Run the pending cases (serially, in ``jobs`` processes, or on a dask scheduler)."""
    if not pending:
        return
    if executor == "dask":
        from dask.distributed import Client

        with Client(scheduler) as client:
            futures = {client.submit(_run_remote, c.scene.NAME, c.name, c.overrides,
                                     pure=False): c for c in pending}
            for future, case in futures.items():
                summary, files = future.result()
                case.run_dir.mkdir(parents=True, exist_ok=True)
                for name, data in files.items():
                    (case.run_dir / name).write_bytes(data)
                _finished(case, summary, log)
        return
    if jobs <= 1:
        for case in pending:
            log(f"[spf verify] {case.scene.NAME} / {case.name} ...")
            _finished(case, _run_case(case.scene.NAME, case.name, case.overrides,
                                      case.run_dir), log)
        return
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    context = multiprocessing.get_context("spawn")
    from .interrupts import quiet_worker  # Ctrl-C: the parent stops them (one line, no traces)

    with ProcessPoolExecutor(max_workers=jobs, mp_context=context,
                             initializer=quiet_worker) as pool:
        futures = {pool.submit(_run_case, c.scene.NAME, c.name, c.overrides, c.run_dir, 1): c
                   for c in pending}
        for future in as_completed(futures):
            _finished(futures[future], future.result(), log)


def _finished(case, summary, log):
    case.summary, case.status = summary, "ran"
    judged = [c for c in summary.get("checks", []) if c.get("kind") != "info"]
    verdict = ({True: "PASS", False: "FAIL", None: "INFO"}[summary["passed"]] if judged
               else "INFO (measured values only)")
    log(f"[spf verify] {case.scene.NAME} / {case.name}: {verdict} "
        f"({summary['wall_s']:.1f} s, {summary['steps']} steps)")


def result_row(scene, check, default_case=""):
    """One results.csv row of a check (its case, else ``default_case``)."""
    row = check.row()
    row["case"] = row["case"] or default_case
    return {"scene": scene.NAME, **{k: row[k] for k in RESULT_COLUMNS[1:]}}


def committed_source(tier, scenes, reports=COMMITTED_FOLDER):
    """The committed report folder that holds the stored runs of ``tier`` for ``scenes`` (the
    scene names that have cases in it): reports/TIER, or a report under ``reports`` whose
    summary.json names these tiers (reports/full holds "full+ablation"); among them the first
    with a run folder for the most of the scenes. A StoredRunError, one line naming the
    ``--from`` it needs, when none holds any."""
    label = tier_label(tier)
    candidates = [Path(reports) / label] if (Path(reports) / label).is_dir() else []
    for summary in sorted(Path(reports).glob("*/summary.json")):
        try:
            made_of = json.loads(summary.read_text()).get("tier")
        except (OSError, ValueError):
            continue
        if made_of == label and summary.parent not in candidates:
            candidates.append(summary.parent)
    held = [(sum((folder / name).is_dir() for name in scenes), -i, folder)
            for i, folder in enumerate(candidates)]
    if not held or max(held)[0] == 0:
        raise StoredRunError(f"--stored-only: no report under {reports}/ holds stored runs of "
                             f"the tiers {label} for {', '.join(scenes) or 'these scenes'}; "
                             "name the folder that does with --from DIR")
    return max(held)[2]


def verify(tier="quick", only=None, out_dir=None, progress=None, log=print, resume=False,
           stored_only=False, source=None, jobs=1, executor="local", scheduler=None,
           keep_stale=False, compare_with=COMMITTED_FOLDER):
    """Run (or reuse) every case of the tier (or tiers) and judge it and write the report; an
    Outcome. ``compare_with``: the folder of committed reports whose verdicts the Outcome
    compares with (None: no comparison)."""
    tier = tier_label(tier)  # fails on an unknown name
    if executor not in EXECUTORS:
        raise ValueError(f"unknown executor {executor!r}; valid: {', '.join(EXECUTORS)}")
    if keep_stale and not stored_only:
        raise ValueError("keep_stale (--keep-stale) only applies to a stored-only rebuild")
    if stored_only:
        if source is None:
            with_cases = [name for name in (only or scene_names())
                          if any(cases(get_scene(name), t) for t in tier_list(tier))]
            source = committed_source(tier, with_cases)
            log(f"[spf verify] reading the stored runs in {source}")
        source = Path(source)
        out = Path(out_dir or RUNS_FOLDER / f"{tier}-rebuilt")
    else:
        source = out = Path(out_dir or RUNS_FOLDER / tier)
    planned, scenes = plan(tier, only, source)
    start = time.perf_counter()
    for case in planned:
        if resume or stored_only:
            case.summary, case.status = stored_summary(case.scene, case.overrides, case.run_dir,
                                                       keep_stale)
            if case.summary is not None:
                log(f"[spf verify] {case.scene.NAME} / {case.name}: stored result "
                    + ("reused" if case.status == "reused" else f"used, {case.status}"))
            elif stored_only:
                log(f"[spf verify] {case.scene.NAME} / {case.name}: not used ({case.status})")
    existed = out.exists()
    before = set(out.iterdir()) if existed else set()
    out.mkdir(parents=True, exist_ok=True)
    execute([c for c in planned if c.summary is None and not stored_only], jobs, executor,
            scheduler, log)
    model = judge(tier, planned, scenes, out, time.perf_counter() - start)
    model["stale"] = stale_line(planned, keep_stale)
    model["incomplete"] = incomplete_line(planned)
    judged = [r for r in model["rows"] if r["kind"] != "info"]
    engine_rows = [r for r in judged if r.get("role", "physics") != "control"]
    passed = sum(r["passed"] is True for r in engine_rows)
    missing = [c for c in planned if c.summary is None]
    if not judged:
        _remove_new(out, existed, before)  # exit 2 leaves no report (the runs made stay)
        message = (f"verify ran no checks: the tier {tier!r} has no cases for "
                   f"{', '.join(s.NAME for s in scenes)}" if not planned else
                   "verify ran no checks: no case of the tier has a usable result"
                   if all(c.summary is None for c in planned) else
                   "verify ran no checks: its cases measured values only (info rows), none "
                   "is judged alone")
        return Outcome(NO_CHECKS, out, 0, 0, message, model["runs"])
    write(model, out)
    tally = counts(model["rows"])
    ok = verdict_holds(model["rows"]) and not missing
    message = (f"{passed} of {len(engine_rows)} checks passed"
               + (f"; {tally['controls']['failed']} of {tally['controls']['cases']} negative "
                  "controls failed, as they must" if tally["controls"]["cases"] else "")
               + (f"; negative controls that PASSED (a judge that cannot see their fault): "
                  + ", ".join(tally["controls"]["passed_wrongly"])
                  if tally["controls"]["passed_wrongly"] else "")
               + (f"; {len(missing)} cases not run" if missing else ""))
    committed = None
    if compare_with is not None:  # the committed report of these tiers and scenes, as
        # --stored-only finds it (reports/full; reports/set4 for the cluster scenes)
        try:
            committed = committed_source(tier, sorted({c.scene.NAME for c in planned}),
                                         compare_with)
        except StoredRunError:  # no committed run folders: reports/TIER's rows alone
            committed = Path(compare_with) / tier
    if committed is not None and (not (committed / "results.csv").exists()
                                  or committed.resolve() == out.resolve()):
        committed = None
    return Outcome(ALL_PASSED if ok else SOME_FAILED, out, len(judged), passed, message,
                   model["runs"],
                   failing_claims=[c.title for c in model["claims"] if c.verdict == "FAIL"
                                   and c.section != CONTROL]
                   + [f"negative control PASSED (the judge misses its fault): {c.title}"
                      for c in model["claims"] if c.section == CONTROL and c.verdict == "PASS"],
                   failing_checks=[f"{r['scene']} / {r['case']}: {r['check']}"
                                   for r in engine_rows if r["passed"] is not True],
                   changed_verdicts=(verdict_changes(committed / "results.csv", model["rows"])
                                     if committed else []),
                   committed=committed)


def incomplete_line(planned):
    """The report's first line when cases of the tier have no usable run (not run, or left out
    as stale): how many, per scene, and what that does to the claims; "" if none."""
    missing = [c for c in planned if c.summary is None]
    if not missing:
        return ""
    per_scene = {}
    for c in missing:
        per_scene[c.scene.NAME] = per_scene.get(c.scene.NAME, 0) + 1
    scenes = ", ".join(f"{name} ({n})" for name, n in per_scene.items())
    return (f"INCOMPLETE: {len(missing)} of {len(planned)} cases of the tier have no usable run "
            f"here ({scenes}): claims resting on them alone are absent, and rows across cases "
            "are judged on the runs present (the cases are listed at the end of the report).")


def stale_line(planned, kept):
    """The report's first line when stored runs were made by other code (staleness.py): which,
    since which revision, and whether they were judged (``kept``) or left out; "" if none."""
    from .staleness import StoredRun, stale, stale_line as line

    runs = []
    for c in planned:
        if c.status.startswith(("stale", "code differs")):
            code = _read_json(c.run_dir / "params.json").get("code", {})
            runs.append(StoredRun(c.scene.NAME, c.name, code.get("code_hash") or "",
                                  code.get("revision") or code.get("git_revision") or ""))
    stored = [c for c in planned if c.summary is not None or c.status.startswith("code differs")]
    return line(stale(runs), len(stored), kept)


def _remove_new(out, existed, before):
    """Remove the report files and figures a verify wrote into ``out`` (entries that were not
    there before it), but no run folder; and ``out`` itself when it made it and it is empty."""
    import shutil

    if not out.exists():
        return
    for entry in set(out.iterdir()) - before:
        if entry.is_dir():
            if not any(entry.rglob("metrics.json")):  # figures or empty folders, no run
                shutil.rmtree(entry)
        else:
            entry.unlink()
    if not existed and not any(out.iterdir()):
        out.rmdir()


def verdict_changes(committed_csv, rows):
    """Lines naming each judged row whose verdict differs from the committed report's
    (results.csv) for the same scene, case and check; rows in only one of them are not
    compared (an --only, a new check)."""
    try:
        table = pd.read_csv(committed_csv, keep_default_na=False, dtype=str)
    except (OSError, ValueError):
        return []
    before = {(r["scene"], r["case"], r["check"]): r["passed"] for r in table.to_dict("records")
              if r["kind"] != "info"}
    changes = []
    for r in rows:
        key = (r["scene"], r["case"], r["check"])
        if r["kind"] == "info" or key not in before:
            continue
        now = "True" if r["passed"] is True else "False"
        if before[key] != now:
            changes.append(f"{r['scene']} / {r['case']}: {r['check']}: "
                           f"{'PASS' if before[key] == 'True' else 'FAIL'} in the committed "
                           f"report, {'PASS' if now == 'True' else 'FAIL'} here")
    return changes


def closing_lines(outcome):
    """What the end of ``spf verify`` prints: the verdict, the failing claims (or, without
    claims, the failing checks) a line each, at most CLOSING_LINES of them, where report.html
    is, and how this report compares with the committed one."""
    verdict = "ALL PASSED" if outcome.status == ALL_PASSED else "SOME CHECKS FAILED"
    lines = [f"{verdict} ({outcome.message})"]
    named, noun = ((outcome.failing_claims, "claims") if outcome.failing_claims
                   else (outcome.failing_checks, "checks"))
    if named:
        lines.append(f"failing {noun} ({len(named)}):")
        lines += [f"  FAIL  {name}" for name in named[:CLOSING_LINES]]
        if len(named) > CLOSING_LINES:
            lines.append(f"  ... and {len(named) - CLOSING_LINES} more (in report.html)")
    lines.append(f"report: {outcome.out / 'report.html'} (open it in a browser; the rows, one a "
                 f"line: {outcome.out / 'results.csv'})")
    if outcome.committed is not None:
        if outcome.changed_verdicts:
            lines.append(f"{len(outcome.changed_verdicts)} verdicts differ from the committed "
                         f"report {outcome.committed}:")
            lines += [f"  {line}" for line in outcome.changed_verdicts[:CLOSING_LINES]]
        else:
            lines.append(f"every verdict the committed report {outcome.committed} also has "
                         "is the same here")
        lines.append(f"the values against it: git diff --no-index --word-diff "
                     f"{outcome.committed / 'results.csv'} {outcome.out / 'results.csv'}")
    return lines


def negative_control(scene, overrides):
    """Why a run is a negative control (a configuration known to be wrong, which the judge must
    FAIL), from the scene's ``negative_control(p)`` hook on its resolved parameters; "" if not."""
    if not hasattr(scene, "negative_control"):
        return ""
    try:
        p = resolve_params(scene, overrides or {})
    except (TypeError, ValueError):
        return ""
    return scene.negative_control(p) or ""


def control_claims(scene, summaries, rows):
    """One CONTROL claim per negative-control case: its judged rows, which must FAIL."""
    from .claims import CONTROL, from_rows

    out = []
    for s in summaries:
        judged = [r for r in rows if r["case"] == s["case"] and r["kind"] != "info"]
        failing = [r for r in judged if r["passed"] is not True]
        out.append(from_rows(
            CONTROL, f"{scene.NAME} / {s['case']}: a known-bad configuration", judged,
            scene.NAME, reference=s["control"],
            measured=("fails " + ", ".join(f"{r['check']} ({r['measured']:.3g})"
                                           for r in failing[:3])) if failing
            else "every check passes"))
    return out


def tier_control_claims(scene, rows):
    """One CONTROL claim per negative-control row of the checks across runs (a tier row built
    from a known-bad input, e.g. the wrong run in a comparison's place), which must FAIL."""
    from .claims import CONTROL, from_rows

    return [from_rows(CONTROL, f"{scene.NAME}: {r['check']}", [r], scene.NAME,
                      measured=f"{r['measured']:.3g}")
            for r in rows if r["case"] == "tier" and r.get("role") == "control"
            and r["kind"] != "info"]


def control_key(row):
    """What one negative control is: a control case, or one control row of the tier checks."""
    if row["case"] == "tier":
        return (row["scene"], f"tier: {row['check']}")
    return (row["scene"], row["case"])


def counts(rows):
    """{role: {"checks": judged rows, "passed": ...}} and the negative controls: {"cases":
    control cases, "failed": those with a FAILing judged row (as they must)}."""
    judged = [r for r in rows if r["kind"] != "info"]
    out = {role: {"checks": sum(r.get("role", "physics") == role for r in judged),
                  "passed": sum(r.get("role", "physics") == role and r["passed"] is True
                                for r in judged)}
           for role in ROLES if role != "control"}
    controls = {}
    for r in judged:
        if r.get("role") == "control":
            key = control_key(r)
            controls[key] = controls.get(key, False) or r["passed"] is not True
    out["controls"] = {"cases": len(controls), "failed": sum(controls.values()),
                       "passed_wrongly": sorted(f"{scene} / {case}" for (scene, case), failed
                                                in controls.items() if not failed)}
    return out


def verdict_holds(rows):
    """True when every judged row that is evidence about the engine passed and every negative
    control failed (a control that passes is a judge that cannot see the fault)."""
    tally = counts(rows)
    engine = all(r["passed"] is True for r in rows
                 if r["kind"] != "info" and r.get("role", "physics") != "control")
    return engine and not tally["controls"]["passed_wrongly"]


def tier_figures(scene, drawn):
    """[(path, caption or None)] of what a scene's tier_figure returned: None, a path, or a list
    of paths and (path, caption) pairs (harness/contract.py); anything else is a TypeError."""
    items = drawn if isinstance(drawn, list) else [drawn]
    out = []
    for item in items:
        if isinstance(item, tuple) and len(item) == 2 and isinstance(item[1], str):
            path, caption = item
        elif item is None or isinstance(item, (str, os.PathLike)):
            path, caption = item, None
        else:
            raise TypeError(f"{scene.NAME}'s tier_figure returned {item!r}: expected None, a "
                            "path, or a list of paths and (path, caption) pairs")
        if path is not None:
            out.append((path, caption))
    return out


def judge(tier, planned, scenes, out, wall):
    """The report model: rows (per case and across cases), claims, discussions, provenance."""
    rows, runs, discussions, tables, notices, claims = [], [], {}, {}, {}, []
    for scene in scenes:
        done = [c for c in planned if c.scene is scene and c.summary is not None]
        summaries = []
        for case in done:
            summary = dict(case.summary)
            checks = [from_row(r) for r in summary["checks"]]
            # A case that only feeds the tier checks (e.g. an extra realisation) keeps its rows
            # for the record but does not judge them on its own.
            if hasattr(scene, "case_is_judged") and not scene.case_is_judged(case.overrides):
                checks = [unjudged(c, "one realisation of several, judged in the tier checks")
                          for c in checks]
                summary["judged"] = False
            control = negative_control(scene, case.overrides)
            if control:
                # a configuration known to be wrong: its rows must FAIL (a control), and never
                # count against the engine
                checks = [replace(c, role="control") for c in checks]
                summary["control"] = control
            summary["checks"] = [c.row() for c in checks]
            summary["out_dir"] = report.relative_link(case.run_dir, out)
            summary["overrides"] = case.overrides
            summary["status"] = case.status
            summaries.append(summary)
            rows += [result_row(scene, c, case.name) for c in checks]
        runs += summaries
        hook = functools.partial(report_hook, scene)  # the scene's or its companion's
        if summaries and hook("tier_checks"):
            rows += [result_row(scene, c, "tier") for c in hook("tier_checks")(summaries)]
        if summaries and hook("tier_figure"):
            for path, caption in tier_figures(scene, hook("tier_figure")(summaries, out)):
                runs.append({"scene": scene.NAME, "case": "tier", "figure_only": True,
                             "out_dir": ".", "figure": Path(path).name, "caption": caption})
        if summaries and hook("tier_markdown"):
            tables.setdefault(scene.NAME, []).append(hook("tier_markdown")(summaries))
        scene_rows = [r for r in rows if r["scene"] == scene.NAME]
        if summaries:
            text = hook("discussion")(summaries, scene_rows) if hook("discussion") else ""
            discussions[scene.NAME] = text or ""
            figures = [s for s in summaries if s.get("figure")]
            if figures:
                tables.setdefault(scene.NAME, []).append(
                    "Figures of the runs: " + ", ".join(
                        f"[{s['case']}]({s['out_dir']}/{s['figure']})" for s in figures) + ".")
            # a case judged only across its sweep (summary "judged": False) is evidence for the
            # sweep's tier rows, not a claim of its own
            judged_runs = [s for s in summaries if s.get("judged", True)
                           and not s.get("control")]
            engine_rows = [r for r in scene_rows if r.get("role") != "control"]
            made = (hook("claims")(judged_runs, engine_rows) if hook("claims")
                    else default_claims(scene, engine_rows))
            made += control_claims(scene, [s for s in summaries if s.get("control")],
                                   scene_rows)
            made += tier_control_claims(scene, scene_rows)
            for claim in made:  # a figure the tier did not draw is not shown
                if claim.figure and not (out / claim.figure).exists():
                    claim.figure, claim.caption = None, ""
            claims += made
    not_used = [c for c in planned if c.summary is None]
    if not_used:
        notices["Cases without a usable result (left out of the verdicts)"] = "\n".join(
            f"- {c.scene.NAME} / {c.name}: {c.status}" for c in not_used)
    real_runs = [s for s in runs if not s.get("figure_only")]
    return {"tier": tier, "rows": rows, "runs": real_runs, "figures": runs, "claims": claims,
            "discussions": discussions, "tables": tables, "notices": notices,
            "provenance": provenance_lines(real_runs, wall, tier, scenes,
                                           run_span(real_runs, out)),
            "cross_code": cross_code.build(real_runs, rows),
            "bench": _bench_section(out, real_runs)}


def _bench_section(out, runs):
    """The report's run-time-against-error section when ``spf bench --out OUT/bench`` stored
    its results beside this report (timings only: no verdict depends on them), and only when
    the bench ran at the revision the runs were made at: timings of other code are left out."""
    from .bench_figures import bench_section

    bench_dir = Path(out) / "bench"
    if not (bench_dir / "bench.csv").exists():
        return ""
    try:
        made_at = json.loads((bench_dir / "bench.json").read_text()).get("git_revision")
    except (OSError, ValueError):
        return ""
    revisions = {s.get("revision") or s.get("git_revision") for s in runs}
    if made_at not in revisions or len(revisions) != 1:
        return ""
    return bench_section(bench_dir, relative_to=out)


# the stamp opening each run.log line (outputs.RunFolder.log; that module is run code, hashed)
LOG_TIME_FORMAT = "%Y-%m-%d %H:%M:%S"
STAMP_LENGTH = len(datetime(2000, 1, 1).strftime(LOG_TIME_FORMAT))


def run_span(runs, out):
    """(first start, last end) of the runs from their run.log time stamps, or None."""
    stamps = []
    for s in runs:
        log_path = Path(out) / s.get("out_dir", "") / "run.log"
        try:
            lines = [line for line in log_path.read_text().splitlines() if line.strip()]
        except OSError:
            continue
        for line in (lines[0], lines[-1]) if lines else ():
            try:
                stamps.append(datetime.strptime(line[:STAMP_LENGTH], LOG_TIME_FORMAT))
            except ValueError:
                pass
    return (min(stamps), max(stamps)) if stamps else None


def provenance_lines(runs, wall, tier=None, scenes=None, span=None):
    """Which code made the runs (stated once when they share it), what the tier cost, and the
    tier's scenes this report leaves out (``--only``)."""
    revisions = sorted({s.get("revision") or s.get("git_revision", "unknown") for s in runs})
    unclean = sum(1 for s in runs if s.get("clean") is not True)
    hashes = {}
    for s in runs:
        hashes.setdefault(s["scene"], set()).add(s.get("code_hash") or "none recorded")
    lines = []
    if runs:
        state = ("all from a clean tree" if not unclean else
                 f"{unclean} of {len(runs)} from a modified tree or without a record")
        lines.append(f"runs: {len(runs)}, made at revision "
                     + ", ".join(f"`{r}`" for r in revisions) + f" ({state})")
        lines.append("code hash of each scene's run code (harness/provenance.py): "
                     + "; ".join(f"{scene} `{', '.join(sorted(h))}`"
                                 for scene, h in hashes.items()))
        total = sum(s.get("wall_s", 0.0) for s in runs)
        lines.append(f"run time of the tier: {total:.0f} s ({total / 3600:.2f} h), the sum of "
                     f"each run's wall time on {os.cpu_count()} cores; this invocation "
                     f"{wall:.1f} s")
    if span is not None:
        first, last = span
        elapsed = (last - first).total_seconds()
        lines.append(f"the runs took place from {first:%Y-%m-%d %H:%M} to {last:%Y-%m-%d %H:%M} "
                     f"(run.log time stamps): {elapsed:.0f} s ({elapsed / 3600:.2f} h) end to end")
    if scenes is not None and tier is not None:
        chosen = {scene.NAME for scene in scenes}
        left_out = [name for name in scene_names() if name not in chosen
                    and any(cases(get_scene(name), t) for t in tier_list(tier))]
        if left_out:
            lines.append(f"scenes of the {tier} tier not in this report (`--only`): "
                         + ", ".join(left_out))
    lines.append(f"report built by revision `{revision()}`")
    return lines


def results_csv(rows):
    """results.csv's text: one row per check in RESULT_COLUMNS (spf verify, spf score)."""
    return pd.DataFrame(rows, columns=RESULT_COLUMNS).to_csv(index=False)


def write(model, out):
    """results.csv, summary.json, report.md and report.html into ``out``."""
    write_atomic(out / "results.csv", results_csv(model["rows"]))
    judged = [r for r in model["rows"] if r["kind"] != "info"]
    engine_rows = [r for r in judged if r.get("role", "physics") != "control"]
    write_atomic(out / "summary.json", dumps(
        {"tier": model["tier"], "stale": model.get("stale", ""),
         "incomplete": model.get("incomplete", ""),
         "provenance": model["provenance"],
         "checks": len(engine_rows), "passed": sum(r["passed"] is True for r in engine_rows),
         "counts": counts(model["rows"]),
         "headline": report.headline(model["claims"], judged),
         "claims": [{"section": c.section, "scene": c.scene, "title": c.title,
                     "reference": c.reference, "measured": c.measured, "verdict": c.verdict}
                    for c in model["claims"]],
         # each run's rows are in results.csv and its own metrics.json: not a third time here
         "runs": [{k: v for k, v in s.items() if k != "checks"} for s in model["figures"]]}))
    text = report.markdown(model)
    write_atomic(out / "report.md", text)
    link_only = {f"{s['out_dir']}/{s['figure']}" for s in model["runs"]
                 if s.get("figure") and s.get("judged") is False}
    write_atomic(out / "report.html", report.render_html(
        text, out, f"spf {model['tier']} report", link_only))
