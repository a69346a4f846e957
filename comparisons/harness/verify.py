"""``spf verify``: run every scene of a tier, write results.csv and report.md.

Each scene lists its cases per tier in ``TIERS`` ({"quick": {case: overrides}, "full": ...});
a scene without TIERS runs its defaults in both tiers.
"""

import base64
import re
import html
import json
import time
from pathlib import Path

import pandas as pd

from ..common.checks import from_row, unjudged
from ..common.jsonio import dumps, plain, write_atomic
from .registry import get_scene, scene_names
from .runner import params_dict, resolve_params, run_scene
from spf.snapshot import git_revision

# kind: upper_bound | absolute | relative | lower_bound | info (comparisons.common.checks);
# passed is empty for info rows, which are measured values, not verdicts.
RESULT_COLUMNS = ["scene", "case", "check", "kind", "measured", "expected", "tolerance", "units",
                  "passed", "reference"]
TIERS = ("quick", "full")


def cases(scene, tier):
    tiers = getattr(scene, "TIERS", None)
    if tiers is None:
        return {"default": {}}
    return tiers[tier]


def case_folder(case):
    """A folder name for a case: its name with anything but letters, digits and ._=- as '_'."""
    return re.sub(r"[^A-Za-z0-9._=-]+", "_", case).strip("_") or "case"


def stored_summary(scene, overrides, run_dir):
    """The summary of a finished run of this case with the same resolved parameters, or None.

    A parameter the stored run does not list (one added to the scene since) must be at its
    default, which by the scenes' convention reproduces the earlier behaviour."""
    metrics, params = run_dir / "metrics.json", run_dir / "params.json"
    if not (metrics.exists() and params.exists()):
        return None
    p = resolve_params(scene, overrides)
    wanted = plain(params_dict(p))
    defaults = plain(params_dict(scene.Params()))
    stored = json.loads(params.read_text()).get("parameters", {})
    for key, value in wanted.items():
        if key in stored:
            if stored[key] != value:
                return None
        elif value != defaults[key]:
            return None
    if set(stored) - set(wanted):
        return None
    return json.loads(metrics.read_text())


def stored_metrics_version(run_dir):
    """The METRICS_VERSION a stored run was measured with (0 before versions were recorded)."""
    return int(json.loads((run_dir / "params.json").read_text()).get("metrics_version", 0))


def verify(tier="quick", only=None, out_dir=None, progress=None, log=print, resume=False,
           stored_only=False):
    """Run every case of the tier; with ``resume``, reuse finished runs whose stored parameters
    match (the report is then built from stored metrics, not re-runs); with ``stored_only``,
    run nothing and report the stored cases, listing the missing ones as not run."""
    resume = resume or stored_only
    not_run, stale = [], []
    if tier not in TIERS:
        raise ValueError(f"unknown tier {tier!r}; tiers: {', '.join(TIERS)}")
    names = list(only) if only else scene_names()
    scenes = [get_scene(name) for name in names]  # fail on a bad name before running anything
    out = Path(out_dir or Path("reports") / tier)
    out.mkdir(parents=True, exist_ok=True)
    rows, summaries, markdown = [], [], {}
    start = time.perf_counter()
    for scene in scenes:
        scene_summaries = []
        for case, overrides in cases(scene, tier).items():
            run_dir = out / scene.NAME / case_folder(case)
            summary = stored_summary(scene, overrides, run_dir) if resume else None
            if summary is not None:
                log(f"[spf verify] {scene.NAME} / {case}: stored result reused")
                if stored_metrics_version(run_dir) < getattr(scene, "METRICS_VERSION", 0):
                    stale.append(f"{scene.NAME} / {case}")
                checks = [from_row(row) for row in summary["checks"]]
            elif stored_only:
                not_run.append(f"{scene.NAME} / {case}")
                continue
            else:
                log(f"[spf verify] {scene.NAME} / {case} ...")
                _, checks, summary = run_scene(scene, overrides, run_dir, progress=progress,
                                               case=case, write_snapshots=False)
            # Optional hook: a case that only feeds the tier checks (e.g. an extra realisation)
            # keeps its rows for the record but does not judge them on its own.
            if hasattr(scene, "case_is_judged") and not scene.case_is_judged(overrides):
                checks = [unjudged(c, "one realisation of several, judged in the tier checks")
                          for c in checks]
                summary["passed"] = None
                summary["judged"] = False
            summary["out_dir"] = str(run_dir.relative_to(out))
            summary["overrides"] = dict(overrides)
            summaries.append(summary)
            scene_summaries.append(summary)
            rows += [_row(scene, c) for c in checks]
            status = {True: "PASS", False: "FAIL", None: "INFO"}[summary["passed"]]
            log(f"[spf verify] {scene.NAME} / {case}: {status} "
                f"({summary['wall_s']:.1f} s, {summary['steps']} steps)")
        # Optional hook: checks across a scene's cases (e.g. convergence orders over a ladder).
        if hasattr(scene, "tier_checks") and scene_summaries:
            tier_rows = [_row(scene, c, default_case="tier") for c in
                         scene.tier_checks(scene_summaries)]
            rows += tier_rows
            log(f"[spf verify] {scene.NAME} / tier checks: "
                f"{sum(r['passed'] is True for r in tier_rows)}/"
                f"{sum(r['kind'] != 'info' for r in tier_rows)} passed")
        if hasattr(scene, "tier_markdown") and scene_summaries:
            markdown[scene.NAME] = scene.tier_markdown(scene_summaries)
        if hasattr(scene, "tier_figure") and scene_summaries:
            path = scene.tier_figure(scene_summaries, out)
            if path is not None:
                summaries.append({"scene": scene.NAME, "case": "tier", "figure_only": True,
                                  "out_dir": ".", "figure": Path(path).name})
    table = pd.DataFrame(rows, columns=RESULT_COLUMNS)
    write_atomic(out / "results.csv", table.to_csv(index=False))
    total = time.perf_counter() - start
    discussions = {scene.NAME: scene.DISCUSSION for scene in scenes if hasattr(scene, "DISCUSSION")}
    for name, text in markdown.items():
        discussions[f"{name}: tables"] = text
    if stale:
        discussions["stored runs with older metrics"] = (
            "These stored runs were measured before their scene's current METRICS_VERSION, so "
            "rows added since are missing from them (rerun a case by deleting its folder and "
            "using --resume): " + "; ".join(stale) + ".")
    if not_run:
        discussions["cases not run"] = ("These cases of the tier have no stored result yet "
                                        "(run `spf verify --tier " + tier + " --resume`): "
                                        + "; ".join(not_run) + ".")
    (out / "report.md").write_text(_report(tier, table, summaries, total, discussions))
    (out / "report.html").write_text(_report_html(tier, table, summaries, total, discussions, out))
    write_atomic(out / "summary.json", dumps(
        {"tier": tier, "wall_s": total, "git_revision": git_revision(), "runs": summaries}))
    judged = table[table["kind"] != "info"]
    return (bool(judged["passed"].astype(bool).all()) and not not_run) if len(judged) else False, out


def _status(row):
    if row.kind == "info":
        return "info"
    return "PASS" if row.passed else "**FAIL**"


def _row(scene, check, default_case=""):
    row = check.row()
    row["case"] = row["case"] or default_case
    return {"scene": scene.NAME, **{k: row[k] for k in RESULT_COLUMNS[1:]}}


def _timing(summaries, total):
    """Run time of the tier: the runs' own wall times summed (stored runs keep theirs, so a
    report rebuilt with --resume or --stored-only still says what the tier cost) and this call's."""
    runs = [s["wall_s"] for s in summaries if not s.get("figure_only")]
    return (f"run time of the tier: {sum(runs):.0f} s ({sum(runs) / 3600:.2f} h) over "
            f"{len(runs)} runs, the sum of each run's wall time; this invocation: {total:.1f} s")


def _by_scene(table):
    """[(scene, judged checks, passed)] in the table's order of scenes."""
    judged = table[table["kind"] != "info"]
    return [(scene, int((judged["scene"] == scene).sum()),
             int(judged.loc[judged["scene"] == scene, "passed"].astype(bool).sum()))
            for scene in dict.fromkeys(table["scene"])]


def _report(tier, table, summaries, total, discussions=None):
    judged = table[table["kind"] != "info"]
    n_pass = int(judged["passed"].astype(bool).sum())
    lines = [f"# spf verification report ({tier} tier)", "",
             f"- git revision: `{git_revision()}`",
             f"- checks passed: {n_pass} / {len(judged)} (plus {len(table) - len(judged)} "
             "measured values marked 'info', whose tolerance column holds their error)",
             f"- {_timing(summaries, total)}", "",
             "| scene | judged checks | PASS | FAIL |", "|---|---|---|---|"]
    for scene, n, passed in _by_scene(table):
        lines.append(f"| {scene} | {n} | {passed} | {n - passed} |")
    header = ["| scene | case | check | measured | expected | tolerance | units | result | "
              "reference |", "|---|---|---|---|---|---|---|---|---|"]

    def table_lines(rows):
        return [f"| {row.scene} | {row.case} | {row.check} | {row.measured:.6g} | "
                f"{row.expected:.6g} | {row.tolerance:.6g} | {row.units} | "
                f"{_status(row)} | {row.reference} |" for row in rows.itertuples(index=False)]

    tier_rows = table[table["case"] == "tier"]
    if len(tier_rows):
        lines += ["", "## Checks across cases", "", *header, *table_lines(tier_rows)]
    for scene, text in (discussions or {}).items():  # read before the long table
        lines += ["", f"## Discussion: {scene}", "", text.strip()]
    lines += ["", "## Every check", "", *header, *table_lines(table)]
    runs = [s for s in summaries if not s.get("figure_only")]
    lines += ["", "## Runs", "",
              "| scene | case | particles | steps | wall s | neighbour pairs |", "|---|---|---|---|---|---|"]
    for s in runs:
        lines.append(f"| {s['scene']} | {s['case']} | {s['n_particles']} | {s['steps']} | "
                     f"{s['wall_s']:.1f} | {s['neighbour_pairs']} |")
    figures = [s for s in summaries if s.get("figure")]
    if figures:
        lines += ["", "## Figures", ""]
        for s in figures:
            lines += [f"### {s['scene']} / {s['case']}", "",
                      f"![{s['scene']} {s['case']}]({s['out_dir']}/{s['figure']})", ""]
    return "\n".join(lines) + "\n"


def _embedded_image(path, width=900, quality=75):
    """A figure as base64 for the HTML page: re-encoded as a JPEG at most ``width`` pixels wide
    (~70 kB for a six-panel figure, so a full-tier page with dozens of figures stays small)."""
    import io

    from PIL import Image

    with Image.open(path) as image:
        image = image.convert("RGB")
        if image.width > width:
            image = image.resize((width, round(image.height * width / image.width)))
        buffer = io.BytesIO()
        image.save(buffer, format="JPEG", quality=quality)
    return "image/jpeg", base64.b64encode(buffer.getvalue()).decode()


def _report_html(tier, table, summaries, total, discussions, out):
    """A self-contained HTML page: the same table, discussions and figures (embedded PNGs)."""
    esc = html.escape
    judged = table[table["kind"] != "info"]
    parts = [f"<!doctype html><html><head><meta charset='utf-8'><title>spf {esc(tier)} report"
             "</title><style>body{font-family:sans-serif;max-width:1200px;margin:auto}"
             "table{border-collapse:collapse;font-size:12px}td,th{border:1px solid #ccc;"
             "padding:2px 5px}.FAIL{background:#fdd}.PASS{background:#dfd}.info{color:#555}"
             "img{max-width:100%}</style></head><body>",
             f"<h1>spf verification report ({esc(tier)} tier)</h1>",
             f"<p>git revision <code>{esc(git_revision())}</code>; checks passed "
             f"{int(judged['passed'].astype(bool).sum())} / {len(judged)}; {esc(_timing(summaries, total))}</p>",
             "<table><tr><th>scene</th><th>judged checks</th><th>PASS</th><th>FAIL</th></tr>"]
    parts += [f"<tr><td>{esc(scene)}</td><td>{n}</td><td>{passed}</td><td>{n - passed}</td></tr>"
              for scene, n, passed in _by_scene(table)]
    parts.append("</table>")

    def html_table(rows):
        out = ["<table><tr>" + "".join(f"<th>{c}</th>" for c in
                                       ("scene", "case", "check", "measured", "expected",
                                        "tolerance", "units", "result", "reference")) + "</tr>"]
        for row in rows.itertuples(index=False):
            status = _status(row).strip("*")
            out.append(f"<tr class='{status}'><td>{esc(str(row.scene))}</td>"
                       f"<td>{esc(str(row.case))}</td><td>{esc(str(row.check))}</td>"
                       f"<td>{row.measured:.6g}</td><td>{row.expected:.6g}</td>"
                       f"<td>{row.tolerance:.6g}</td><td>{esc(str(row.units))}</td>"
                       f"<td>{status}</td><td>{esc(str(row.reference))}</td></tr>")
        return out + ["</table>"]

    tier_rows = table[table["case"] == "tier"]
    if len(tier_rows):
        parts += ["<h2>Checks across cases</h2>", *html_table(tier_rows)]
    for scene, text in (discussions or {}).items():
        parts.append(f"<h2>Discussion: {esc(scene)}</h2>")
        parts += [f"<pre>{esc(p.strip())}</pre>" if "|" in p or p.lstrip().startswith("#")
                  else f"<p>{esc(p.strip())}</p>" for p in text.strip().split("\n\n")]
    parts += ["<h2>Every check</h2>", *html_table(table)]
    for s in summaries:
        if not s.get("figure"):
            continue
        path = Path(out) / s["out_dir"] / s["figure"]
        title = f"<h3>{esc(s['scene'])} / {esc(s['case'])}</h3>"
        if not s.get("judged", True):
            # an extra realisation repeats a judged case's figure: linked (the PNG sits beside
            # the page), not embedded, which keeps the page to a few MB
            link = esc(f"{s['out_dir']}/{s['figure']}")
            parts.append(f"{title}<p>extra realisation: <a href='{link}'>{link}</a></p>")
        elif path.exists():
            mime, data = _embedded_image(path)
            parts.append(f"{title}<img src='data:{mime};base64,{data}'>")
    parts.append("</body></html>")
    return "\n".join(parts)
