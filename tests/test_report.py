"""The report as a reader sees it: claims first, headings in order, every image loads, no 'nan'
text, no preformatted blocks, markdown and HTML saying the same; and, where a Chromium is
installed (CI installs Debian's), the page rendered in a real browser."""

import base64
import io
import re
from html.parser import HTMLParser

import pytest
from PIL import Image

from comparisons.harness import browser
from comparisons.harness import report as report_module
from comparisons.harness.verify import verify

SCENES = ["gravity_forces", "gravity_periodic"]  # cheap, with figures and info rows


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report") / "quick"
    verify("quick", SCENES, out, log=lambda *_: None)
    return out


class Page(HTMLParser):
    def __init__(self):
        super().__init__()
        self.headings, self.images, self.tags, self.text = [], [], [], []
        self._heading = None

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)
        if tag in ("h1", "h2", "h3"):
            self._heading = [tag, ""]
        if tag == "img":
            self.images.append(dict(attrs)["src"])

    def handle_endtag(self, tag):
        if self._heading and tag == self._heading[0]:
            self.headings.append(tuple(self._heading))
            self._heading = None

    def handle_data(self, data):
        self.text.append(data)
        if self._heading:
            self._heading[1] += data


def parse(path):
    page = Page()
    page.feed(path.read_text())
    return page


def test_claims_come_first_and_headings_are_in_order(report):
    page = parse(report / "report.html")
    assert page.headings[0][0] == "h1"
    titles = [text for tag, text in page.headings if tag == "h2"]
    assert titles[0].startswith("Verification scenes")
    assert titles[1] == "Evidence"
    assert titles[2:2 + len(SCENES)] == SCENES  # then one section per scene, in run order


def test_no_nan_and_no_preformatted_blocks(report):
    page = parse(report / "report.html")
    text = " ".join(page.text)
    assert not re.search(r"\bnan\b", text, re.IGNORECASE)
    assert "pre" not in page.tags  # the report has no code, so no preformatted block at all
    assert not re.search(r"\bnan\b", (report / "report.md").read_text(), re.IGNORECASE)


def test_every_image_loads(report):
    page = parse(report / "report.html")
    assert page.images
    for source in page.images:
        if source.startswith("data:"):
            data = base64.b64decode(source.split(",", 1)[1])
            with Image.open(io.BytesIO(data)) as image:
                assert image.width > 100 and image.height > 100
        else:
            assert (report / source).exists(), source


def test_markdown_and_html_say_the_same(report):
    markdown = (report / "report.md").read_text()
    html = " ".join(parse(report / "report.html").text)
    for line in markdown.splitlines():
        if line.startswith("### "):
            assert line[4:] in html


def test_the_page_stays_small(report):
    assert (report / "report.html").stat().st_size < 3_000_000  # issue 15: a few MB at most


CHECK_IMAGES = """<script>window.addEventListener('load', function () {
  var broken = 0; document.querySelectorAll('img').forEach(function (i) {
    if (!(i.complete && i.naturalWidth > 0)) broken++; });
  var p = document.createElement('p'); p.id = 'image-check';
  p.textContent = 'broken=' + broken + ' of ' + document.images.length;
  document.body.appendChild(p); });</script>"""


@pytest.mark.skipif(browser.find_chromium() is None,
                    reason="no Chromium on this machine (.ci/run installs Debian's chromium)")
def test_a_real_browser_loads_every_image_and_draws_the_first_screen(report, tmp_path):
    page = tmp_path / "page.html"
    page.write_text((report / "report.html").read_text().replace("</body>",
                                                                CHECK_IMAGES + "</body>"))
    dom = browser.dump_dom(page)
    found = re.search(r"broken=(\d+) of (\d+)", dom)
    assert found, dom[-500:]
    assert found.group(1) == "0" and int(found.group(2)) > 0
    png = browser.screenshot(report / "report.html", tmp_path / "first.png")
    with Image.open(png) as image:
        assert image.size == browser.FIRST_SCREEN
        colours = image.convert("L").getextrema()
        assert colours[0] < 100 < colours[1]  # text on a page, not a blank screen


# --- the report's text, from a model made by hand (nothing run) -------------------------------

def _row(check, case="res32", kind="upper_bound", measured=0.1, passed=True, scene="sod"):
    return {"scene": scene, "case": case, "check": check, "kind": kind, "measured": measured,
            "expected": float("nan") if kind == "lower_bound" else 0.0, "tolerance": 0.2,
            "units": "fraction", "passed": None if kind == "info" else passed,
            "reference": "a reason"}


def _model(rows, claims=(), **extra):
    model = {"tier": "quick", "rows": rows, "claims": list(claims), "runs": [], "figures": [],
             "discussions": {"sod": "text"}, "tables": {}, "notices": {}, "provenance": [],
             "cross_code": []}
    model.update(extra)
    return model


def _html(model, tmp_path):
    return report_module.render_html(report_module.markdown(model), tmp_path, "t")


def test_text_that_looks_like_a_tag_is_printed_not_parsed(tmp_path):
    page = _html(_model([_row("L1 (rho - <rho>) / (rho0 A)")]), tmp_path)
    assert "L1 (rho - &lt;rho&gt;) / (rho0 A)" in page and "<rho>" not in page
    assert "<details>" in page or "<a id=" in page  # the report's own HTML still renders


def test_a_one_sided_bound_prints_the_bound_that_applies(tmp_path, capsys):
    from comparisons.common import checks
    from comparisons.harness.cli import _print_checks

    _print_checks([checks.lower_bound("order", 0.7, 0.4, "order", "why"),
                   checks.upper_bound("error", 0.1, 0.2, "fraction", "why")])
    out = capsys.readouterr().out
    assert "nan" not in out and ">= 0.4 order" in out and "<= 0.2 fraction" in out
    page = _html(_model([_row("order", kind="lower_bound", measured=0.7)]), tmp_path)
    assert "nan" not in page.lower() and "≥ 0.2" in page


def test_each_row_is_listed_once(tmp_path):
    from comparisons.harness.claims import VERIFICATION, Claim

    rows = [_row("L1 density"), _row("shock position"), _row("momentum", measured=1e-16)]
    claim = Claim(VERIFICATION, "Sod: the L1", "SWIFT", "0.1", rows[:2], scene="sod")
    text = report_module.markdown(_model(rows, [claim]))
    for row in rows:
        assert text.count(f"| {row['check']} |") == 1, row["check"]


def test_long_tables_are_folded_and_wide_ones_scroll_in_their_box(tmp_path):
    rows = [_row(f"check {i}") for i in range(report_module.FOLD_ROWS + 1)]
    page = _html(_model(rows), tmp_path)
    assert re.search(r"<details><summary>sod: judged rows \(\d+ rows\)</summary>", page)
    assert re.search(r"table\{[^}]*overflow-x:auto", page)
    short = _html(_model(rows[:3]), tmp_path)
    assert "judged rows (" not in short


def test_a_figure_without_a_caption_leaves_no_stray_markup(tmp_path):
    from comparisons.harness.claims import VERIFICATION, Claim

    claim = Claim(VERIFICATION, "set 5", "paper", "spf", [_row("drag")], figure="f.png",
                  caption="", scene="sod")
    text = report_module.markdown(_model([_row("drag")], [claim]))
    assert "\n**\n" not in text and "![figure](f.png)" in text


def test_no_label_refers_to_an_issue_number(report):
    """A reader of the report has no issue tracker: a reference says what the rule is."""
    text = (report / "report.md").read_text()
    assert not re.search(r"\bissue \d", text), re.search(r".{40}\bissue \d.{20}", text).group()
