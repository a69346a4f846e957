"""Take a headless-browser screenshot of a report's first screen (1400 px wide).

    python tools/screenshot_report.py reports/full/report.html reports/full/report_first_screen.png

Needs a Chromium (Debian: apt-get install chromium). A developer's tool: look at what a reader
sees before committing a report.
"""

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from comparisons.harness.browser import FIRST_SCREEN, screenshot  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("html", help="the report.html to look at")
    parser.add_argument("png", help="where to write the screenshot")
    parser.add_argument("--width", type=int, default=FIRST_SCREEN[0])
    parser.add_argument("--height", type=int, default=FIRST_SCREEN[1])
    args = parser.parse_args()
    print(screenshot(args.html, args.png, (args.width, args.height)))


if __name__ == "__main__":
    main()
