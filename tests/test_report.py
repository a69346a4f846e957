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
