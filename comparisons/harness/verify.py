"""``spf verify``: run every case of a tier, judge it, write results.csv, summary.json and the
report (report.md, report.html).

Each scene lists its cases per tier in ``TIERS`` ({"quick": {case: overrides}, "full": ...}), or
returns them from a ``tiers()`` hook (the drag scenes: their case lists live outside the hashed
run code, harness/provenance.py); a scene with neither runs its defaults in the quick and full
tiers.

Stored runs: with ``resume`` (or ``stored_only``) a finished case in the run folder is reused
only when its recorded parameters AND the content hash of the code that made it
(harness/provenance.py) equal the current ones; otherwise it is run again (``resume``) or listed
as stale and left out of the verdicts (``stored_only``). ``stored_only`` reads the runs from
``source`` (default reports/TIER) and writes the report to a new folder (default
reports/TIER-rebuilt), so that a rebuild never overwrites the committed report unless ``out``
names it.

Cases are independent: ``jobs`` > 1 runs them in that many processes (one numba thread each),
and ``executor="dask"`` sends them to a dask.distributed scheduler; the rows are the same
whichever way they ran.

Several tiers make one report (``tier=("full", "ablation")``, ``spf verify --tier full --tier
ablation``): the cases of each, in order, where a case whose resolved parameters repeat one
already listed for its scene is left out (it would be the same run twice: the same model and
seed counted as two realisations). The report and its default folder are named
"full+ablation".
"""

import json
import os
import re
import time
from dataclasses import dataclass, field
from datetime import datetime
from pathlib import Path

import pandas as pd

from ..common.checks import from_row, unjudged
from ..common.jsonio import dumps, plain, write_atomic
from . import cross_code, report
from .claims import default_claims
from .provenance import code_hash, revision
from .registry import get_scene, scene_names
from .runner import params_dict, resolve_params

# kind: upper_bound | absolute | relative | lower_bound | info (comparisons.common.checks);
# passed is empty for info rows, which are measured values, not verdicts.
RESULT_COLUMNS = ["scene", "case", "check", "kind", "measured", "expected", "tolerance", "units",
                  "passed", "reference"]
TIERS = ("quick", "full", "stress", "ablation")
EXECUTORS = ("local", "dask")
# Exit statuses of a verify (the CLI returns them).
ALL_PASSED, SOME_FAILED, NO_CHECKS = 0, 1, 2


@dataclass
class Outcome:
    status: int  # ALL_PASSED, SOME_FAILED or NO_CHECKS
    out: Path
    judged: int = 0
    passed: int = 0
    message: str = ""
    runs: list = field(default_factory=list)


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


def stored_summary(scene, overrides, run_dir):
    """(summary, reason): the stored summary of this case when its parameters and code hash
    match the current ones, else (None, why not)."""
    metrics, params = run_dir / "metrics.json", run_dir / "params.json"
    if not (metrics.exists() and params.exists()):
        return None, "no stored run"
    stored = _read_json(params)
    wanted = plain(params_dict(resolve_params(scene, overrides)))
    if stored.get("parameters") != wanted:
        keys = sorted(k for k in set(wanted) | set(stored.get("parameters", {}))
                      if stored.get("parameters", {}).get(k, "<absent>") != wanted.get(k,
                                                                                  "<absent>"))
        return None, "parameters differ: " + ", ".join(keys)
    stored_hash = stored.get("code", {}).get("code_hash")
    current = code_hash(scene.__name__)
    if stored_hash != current:
        return None, f"code differs (stored {stored_hash or 'none recorded'}, current {current})"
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
    with ProcessPoolExecutor(max_workers=jobs, mp_context=context) as pool:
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


def verify(tier="quick", only=None, out_dir=None, progress=None, log=print, resume=False,
           stored_only=False, source=None, jobs=1, executor="local", scheduler=None):
    """Run (or reuse) every case of the tier (or tiers) and judge it and write the report; an
    Outcome."""
    tier = tier_label(tier)  # fails on an unknown name
    if executor not in EXECUTORS:
        raise ValueError(f"unknown executor {executor!r}; valid: {', '.join(EXECUTORS)}")
    default = Path("reports") / tier
    if stored_only:
        source = Path(source or out_dir or default)
        out = Path(out_dir or Path("reports") / f"{tier}-rebuilt")
    else:
        source = out = Path(out_dir or default)
    planned, scenes = plan(tier, only, source)
    start = time.perf_counter()
    for case in planned:
        if resume or stored_only:
            case.summary, case.status = stored_summary(case.scene, case.overrides, case.run_dir)
            if case.summary is not None:
                log(f"[spf verify] {case.scene.NAME} / {case.name}: stored result reused")
            elif stored_only:
                log(f"[spf verify] {case.scene.NAME} / {case.name}: not used ({case.status})")
    out.mkdir(parents=True, exist_ok=True)
    execute([c for c in planned if c.summary is None and not stored_only], jobs, executor,
            scheduler, log)
    model = judge(tier, planned, scenes, out, time.perf_counter() - start)
    write(model, out)
    judged = [r for r in model["rows"] if r["kind"] != "info"]
    passed = sum(r["passed"] is True for r in judged)
    missing = [c for c in planned if c.summary is None]
    if not judged:
        message = (f"verify ran no checks: the tier {tier!r} has no cases for "
                   f"{', '.join(s.NAME for s in scenes)}" if not planned else
                   "verify ran no checks: no case of the tier has a usable result"
                   if all(c.summary is None for c in planned) else
                   "verify ran no checks: its cases measured values only (info rows), none "
                   "is judged alone")
        return Outcome(NO_CHECKS, out, 0, 0, message, model["runs"])
    ok = passed == len(judged) and not missing
    message = (f"{passed} of {len(judged)} checks passed"
               + (f"; {len(missing)} cases not run" if missing else ""))
    return Outcome(ALL_PASSED if ok else SOME_FAILED, out, len(judged), passed, message,
                   model["runs"])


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
            summary["checks"] = [c.row() for c in checks]
            summary["out_dir"] = report.relative_link(case.run_dir, out)
            summary["overrides"] = case.overrides
            summary["status"] = case.status
            summaries.append(summary)
            rows += [result_row(scene, c, case.name) for c in checks]
        runs += summaries
        if summaries and hasattr(scene, "tier_checks"):
            rows += [result_row(scene, c, "tier") for c in scene.tier_checks(summaries)]
        if summaries and hasattr(scene, "tier_figure"):
            path = scene.tier_figure(summaries, out)
            if path is not None:
                runs.append({"scene": scene.NAME, "case": "tier", "figure_only": True,
                             "out_dir": ".", "figure": Path(path).name})
        if summaries and hasattr(scene, "tier_markdown"):
            tables.setdefault(scene.NAME, []).append(scene.tier_markdown(summaries))
        scene_rows = [r for r in rows if r["scene"] == scene.NAME]
        if summaries:
            text = scene.discussion(summaries, scene_rows) if hasattr(scene, "discussion") else ""
            discussions[scene.NAME] = text or ""
            figures = [s for s in summaries if s.get("figure")]
            if figures:
                tables.setdefault(scene.NAME, []).append(
                    "Figures of the runs: " + ", ".join(
                        f"[{s['case']}]({s['out_dir']}/{s['figure']})" for s in figures) + ".")
            # a case judged only across its sweep (summary "judged": False) is evidence for the
            # sweep's tier rows, not a claim of its own
            judged_runs = [s for s in summaries if s.get("judged", True)]
            made = (scene.claims(judged_runs, scene_rows) if hasattr(scene, "claims")
                    else default_claims(scene, scene_rows))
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
            "cross_code": cross_code.build(real_runs, rows), "bench": _bench_section(out)}


def _bench_section(out):
    """The report's run-time-against-error section when ``spf bench --out OUT/bench`` stored
    its results beside this report (timings only: no verdict depends on them)."""
    from .bench_figures import bench_section

    bench_dir = Path(out) / "bench"
    return bench_section(bench_dir, relative_to=out) if (bench_dir / "bench.csv").exists() else ""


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
    write_atomic(out / "summary.json", dumps(
        {"tier": model["tier"], "provenance": model["provenance"],
         "checks": len(judged), "passed": sum(r["passed"] is True for r in judged),
         "headline": report.headline(model["claims"], judged),
         "claims": [{"section": c.section, "scene": c.scene, "title": c.title,
                     "reference": c.reference, "measured": c.measured, "verdict": c.verdict}
                    for c in model["claims"]],
         "runs": model["figures"]}))
    text = report.markdown(model)
    write_atomic(out / "report.md", text)
    link_only = {f"{s['out_dir']}/{s['figure']}" for s in model["runs"]
                 if s.get("figure") and s.get("judged") is False}
    write_atomic(out / "report.html", report.render_html(
        text, out, f"spf {model['tier']} report", link_only))
