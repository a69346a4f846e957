"""The verification report: report.md, and report.html rendered from it by one markdown renderer
(markdown-it-py), so that the two say the same.

Reading order (issue 15): a headline generated from the claims; the claims tables (the paper's,
then the verification scenes'), each row linking to its evidence; the evidence, each claim with
its figure (captioned from the data) and the rows it rests on; the scenes' discussions with
their checks and, collapsed, their measured-only rows; then, collapsed, the runs; every row
once more, one a line, is results.csv beside the report.
Cells that do not apply are empty, never "nan"; numbers carry the precision their errors justify.
"""

import base64
import html
import io
import math
import os
import re
from pathlib import Path

from . import cross_code
from .claims import CONTROL, PAPER, VERIFICATION
from .formatting import anchor, cell, number, table, value_with_error

ALTERNATIVE_PREFIX = "alternative reading"
EMBED_WIDTH, EMBED_QUALITY = 900, 75  # px and JPEG quality of figures embedded in report.html
SECTION_TITLES = {PAPER: "Tittley, Pearce & Couchman 2001: what the paper claims and what spf "
                         "measures",
                  VERIFICATION: "Verification scenes: analytic solutions, REBOUND and a peer code",
                  CONTROL: "Negative controls: configurations known to be wrong, which the judge "
                           "must FAIL (not counted against the engine)"}


def status(row):
    if row["kind"] == "info":
        return "INFO"
    return "PASS" if row["passed"] is True else "FAIL"


def _verdict_text(verdict, control=False):
    if control:  # a control must fail: its FAIL is the expected outcome, a PASS the alarm
        return {"FAIL": "FAIL (as it must)", "PASS": "**PASS: the judge misses a known "
                "fault**"}.get(verdict, verdict)
    return f"**{verdict}**" if verdict == "FAIL" else verdict


HEADLINE_FAILURES_NAMED = 3  # more failing claims than this are named in the table, not here


def headline(claims, judged_rows):
    """One generated paragraph: how many claims of each section hold, which do not; the checks
    counted by role (physics, preconditions, spf's scheme) and the negative controls apart."""
    sentences = []
    for section, noun in ((PAPER, "of the paper's claims"), (VERIFICATION, "verification claims")):
        group = [c for c in claims if c.section == section and c.verdict in ("PASS", "FAIL")]
        if not group:
            continue
        failed = [c.title for c in group if c.verdict == "FAIL"]
        passed = len(group) - len(failed)
        text = f"{passed} of {len(group)} {noun} hold"
        if 0 < len(failed) <= HEADLINE_FAILURES_NAMED:
            text += " (not: " + "; ".join(failed) + ")"
        elif failed:
            text += f" ({len(failed)} do not: marked FAIL in the table below)"
        sentences.append(text)
    controls = [c for c in claims if c.section == CONTROL and c.verdict in ("PASS", "FAIL")]
    if controls:
        wrong = [c.title for c in controls if c.verdict == "PASS"]
        text = (f"{len(controls) - len(wrong)} of {len(controls)} negative controls fail, as "
                "they must")
        if wrong:
            text += " (PASSED, so the judge misses their fault: " + "; ".join(wrong) + ")"
        sentences.append(text)
    parts = []
    for role, noun in (("physics", "physics checks"), ("precondition", "preconditions"),
                       ("scheme", "checks of spf's own scheme")):
        group = [r for r in judged_rows if r.get("role", "physics") == role]
        if group:
            parts.append(f"{sum(r['passed'] is True for r in group)} of {len(group)} {noun}")
    sentences.append(", ".join(parts) + " pass" if parts else "no checks")
    return "; ".join(sentences) + "."


def _rows_table(rows, case_column=True):
    header = (["case"] if case_column else []) + ["check", "spf", "compared with", "units",
                                                  "result", "reference"]
    from .claims import row_reference, row_value

    body = [([r["case"]] if case_column else []) +
            [r["check"], row_value(r), row_reference(r), r["units"] or "",
             _verdict_text(status(r)), r["reference"]] for r in rows]
    return table(header, body)


def _info_table(rows):
    body = [[r["case"], r["check"], value_with_error(r["measured"], r["tolerance"]),
             number(r["expected"]), r["units"] or "", r["reference"]] for r in rows]
    return table(["case", "quantity", "spf (± error)", "paper or reference", "units", "how"],
                 body)


def _details(summary, body):
    return f"<details><summary>{html.escape(summary)}</summary>\n\n{body}\n\n</details>"


def _figure(path, caption):
    if not path:
        return ""
    return f"![{caption or 'figure'}]({path})" + (f"\n\n*{caption}*" if caption else "")


FOLD_ROWS = 25  # a table longer than this is folded (<details>): the page stays scannable


def _folded(markdown_text, summary):
    """``markdown_text`` as it is, or folded under ``summary`` when its tables hold more than
    FOLD_ROWS rows."""
    rows = sum(line.startswith("|") for line in markdown_text.splitlines()) - 2
    if rows <= FOLD_ROWS:
        return markdown_text
    return _details(f"{summary} ({rows} rows)", markdown_text)


def markdown(model):
    """The report as markdown. ``model`` is a dict built by harness.verify (see there)."""
    claims, rows = model["claims"], model["rows"]
    judged = [r for r in rows if r["kind"] != "info"]
    out = [f"# spf verification report ({model['tier']} tier)", ""]
    if model.get("stale"):  # runs made by other code (harness/staleness.py): said first
        out += [f"**{model['stale']}**", ""]
    if model.get("incomplete"):  # cases without a run: their claims are missing
        out += [f"**{model['incomplete']}**", ""]
    out += [headline(claims, judged), ""]
    out += [f"- {line}" for line in model["provenance"]] + [""]
    for section in (PAPER, VERIFICATION, CONTROL):
        group = [c for c in claims if c.section == section]
        if not group:
            continue
        out += [f"## {SECTION_TITLES[section]}", "",
                table(["claim", "paper or reference" if section == PAPER else "reference",
                       "spf", "verdict", "evidence"],
                      [[c.title, c.reference, c.measured,
                        _verdict_text(c.verdict, section == CONTROL),
                        f"[evidence](#{c.anchor})"] for c in group]), ""]
    section = cross_code.markdown(model.get("cross_code", []))  # harness/cross_code.py
    if section:
        out += [section]
    if model.get("bench"):  # spf bench's stored timings beside the report (harness/bench.py)
        out += [model["bench"]]
    if claims:
        out += ["## Evidence", ""]
        for c in claims:
            out += [f'<a id="{c.anchor}"></a>', "", f"### {c.title}", ""]
            if c.note:
                out += [c.note, ""]
            if c.figure:
                out += [_figure(c.figure, c.caption), ""]
            if c.rows:
                out += [_folded(_rows_table(c.rows), "the rows of this claim"), ""]
    evidence = {_row_key(r) for c in claims for r in c.rows}
    alternative = [r for r in rows if r["check"].startswith(ALTERNATIVE_PREFIX)]
    if alternative:
        out += ['<a id="alternative-reading"></a>', "",
                "## The alternative reading of the drag law (not counted in the verdicts)", "",
                alternative_text(), "",
                _folded(table(["case", "comparison", "spf", "paper", "combined error", "apart"],
                              [[r["case"], r["check"].split(": ", 1)[-1],
                                number(r["measured"]), number(r["expected"]),
                                number(r["tolerance"]), _apart(r)] for r in alternative]),
                        "every comparison of the alternative reading"), ""]
    for scene, text in model["discussions"].items():
        scene_rows = [r for r in rows if r["scene"] == scene and r not in alternative]
        out += [f'<a id="{anchor("scene", scene)}"></a>', "", f"## {scene}", ""]
        if text:
            out += [text.strip(), ""]
        shown = {c.figure for c in claims if c.figure}
        for entry in model.get("figures", []):  # the tier's own figures (tier_figure)
            if (entry.get("figure_only") and entry["scene"] == scene
                    and entry["figure"] not in shown):
                out += [_figure(entry["figure"], entry.get("caption") or
                                f"{scene}: the tier's figure across its cases"), ""]
        for markdown_text in model["tables"].get(scene, []):
            out += [_folded(markdown_text.strip(), f"{scene}: a table across the cases"), ""]
        scene_judged = [r for r in scene_rows if r["kind"] != "info"]
        # a row already under its claim's evidence is not listed again: each row once
        elsewhere = [r for r in scene_judged if _row_key(r) in evidence]
        scene_judged = [r for r in scene_judged if _row_key(r) not in evidence]
        if elsewhere:
            out += [f"{len(elsewhere)} of this scene's judged rows stand under their claims' "
                    "evidence above" + ("; the others:" if scene_judged else "."), ""]
        if scene_judged:
            out += [_folded(_rows_table(scene_judged), f"{scene}: judged rows"), ""]
        scene_info = [r for r in scene_rows if r["kind"] == "info"]
        if scene_info:
            out += [_details(f"{scene}: {len(scene_info)} measured values (info rows)",
                             _info_table(scene_info)), ""]
    for title, text in model["notices"].items():
        out += [f"## {title}", "", text, ""]
    out += [_details(f"Runs ({len(model['runs'])})", table(
        ["scene", "case", "particles", "steps", "wall s", "revision", "code hash"],
        [[s["scene"], s["case"], number(s.get("n_particles")), number(s.get("steps")),
          number(s.get("wall_s"), 3), s.get("revision", s.get("git_revision", "")),
          s.get("code_hash", "")] for s in model["runs"]])), ""]
    # every row stands once above, in its scene's tables (or the alternative reading's);
    # listing them all again doubled the report (a tier of 232 runs: 1.3 MB of markdown)
    out += [f"Every row ({len(rows)}), one a line with its reference: [results.csv]"
            "(results.csv).", ""]
    return "\n".join(out) + "\n"


def _row_key(row):
    return (row["scene"], row["case"], row["check"])


def alternative_text():
    """What the alternative-reading rows are, with the two values of a0 from the reference."""
    from reference.drag import A0_ALTERNATIVE, A0_PRINTED

    return (f"The same measured drags inverted through eq. 1 with a0 = {A0_ALTERNATIVE:g} cm "
            f"instead of the printed a0 = {A0_PRINTED:g} cm, the primary reading "
            "(reference/drag.py and docs/design.md give the evidence for each from the "
            "paper's own numbers). These rows are measured values set beside the paper's, not "
            "verdicts: no pass count or headline includes them. \"apart\" is |spf - paper| in "
            "units of the combined error, where the paper gives a value.")


def _apart(row):
    """|measured - expected| in units of the combined error (alternative-reading rows)."""
    try:
        apart = abs(float(row["measured"]) - float(row["expected"])) / float(row["tolerance"])
    except (TypeError, ValueError, ZeroDivisionError):
        return ""
    return f"{apart:.1f} σ" if math.isfinite(apart) else ""


CSS = ("body{font-family:system-ui,sans-serif;max-width:1250px;margin:auto;padding:0 1em;"
       "line-height:1.45}table{border-collapse:collapse;font-size:13px;margin:0.5em 0;"
       "display:block;max-width:100%;overflow-x:auto}"
       "td,th{border:1px solid #ccc;padding:3px 6px;vertical-align:top}th{background:#f3f3f3}"
       "td strong{color:#a00}img{max-width:100%;border:1px solid #ddd}"
       "details{margin:0.6em 0}summary{cursor:pointer;font-weight:600}"
       "em{color:#444}code{background:#f5f5f5;padding:0 2px}")


# The report's own HTML (anchors and folds); any other "<...>" in the text is text, e.g. the
# mean in "L1 (rho - <rho>) / (rho0 A)", and is escaped rather than parsed as a tag.
OWN_TAG = re.compile(r"</?(a|details|summary)(\s[^<>]*)?>")
ANY_TAG = re.compile(r"</?[A-Za-z][^<>]*>")


def _own_html(content):
    return all(OWN_TAG.fullmatch(tag) for tag in ANY_TAG.findall(content))


def renderer():
    """markdown-it with the report's own tags passed through and any other HTML escaped."""
    from markdown_it import MarkdownIt

    md = MarkdownIt("commonmark", {"html": True}).enable("table")

    def raw_html(self, tokens, index, options, env):
        content = tokens[index].content
        return content if _own_html(content) else html.escape(content, quote=False)

    md.add_render_rule("html_inline", raw_html)
    md.add_render_rule("html_block", raw_html)
    return md


def render_html(markdown_text, folder, title, link_only=()):
    """report.html from report.md: rendered by markdown-it-py, figures embedded as JPEG (at most
    EMBED_WIDTH px) so the page is self-contained; figures listed in ``link_only`` (extra
    realisations) stay links to the PNGs beside the page, which keeps it to a few MB."""
    md = renderer()
    default_image = md.renderer.rules.get("image")

    def image(self, tokens, index, options, env):
        token = tokens[index]
        source = token.attrGet("src")
        path = Path(folder) / source
        if source not in link_only and path.exists():
            token.attrSet("src", _data_uri(path))
        return default_image(tokens, index, options, env)

    md.add_render_rule("image", image)
    body = md.render(markdown_text)
    return (f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(title)}"
            f"</title><style>{CSS}</style></head><body>\n{body}\n</body></html>\n")


def _data_uri(path):
    from PIL import Image

    with Image.open(path) as picture:
        picture = picture.convert("RGB")
        if picture.width > EMBED_WIDTH:
            picture = picture.resize((EMBED_WIDTH, round(picture.height * EMBED_WIDTH
                                                         / picture.width)))
        buffer = io.BytesIO()
        picture.save(buffer, format="JPEG", quality=EMBED_QUALITY)
    return "data:image/jpeg;base64," + base64.b64encode(buffer.getvalue()).decode()


def relative_link(path, folder):
    """A path relative to the report folder, with forward slashes."""
    return Path(os.path.relpath(Path(path).resolve(), Path(folder).resolve())).as_posix()


__all__ = ["markdown", "render_html", "headline", "status", "relative_link", "cell"]
