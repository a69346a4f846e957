"""A headless Chromium for looking at reports as a reader does (Debian's ``chromium`` package).

``screenshot(html, png)`` takes a picture of the first screen; ``dump_dom(html)`` returns the
page after it has loaded and run its scripts (a test uses it to count images that failed to
load). The flags keep Chromium off the network this machine does not have.
"""

import shutil
import subprocess
import tempfile
from pathlib import Path

CANDIDATES = ("chromium", "chromium-browser", "google-chrome", "chrome")
FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--hide-scrollbars", "--allow-file-access-from-files")
FIRST_SCREEN = (1400, 900)  # px: the 1400 px wide first screen


def find_chromium():
    """The path of a Chromium-family browser, or None."""
    for name in CANDIDATES:
        path = shutil.which(name)
        if path:
            return path
    return None


def _run(arguments, timeout=120):
    browser = find_chromium()
    if browser is None:
        raise FileNotFoundError("no Chromium found (Debian: apt-get install chromium)")
    with tempfile.TemporaryDirectory() as profile:
        return subprocess.run([browser, *FLAGS, f"--user-data-dir={profile}", *arguments],
                              capture_output=True, text=True, timeout=timeout)


def screenshot(html_path, png_path, size=FIRST_SCREEN):
    """A PNG of the first screen of a page, ``size`` (width, height) pixels."""
    png_path = Path(png_path).resolve()
    result = _run([f"--window-size={size[0]},{size[1]}", f"--screenshot={png_path}",
                   Path(html_path).resolve().as_uri()])
    if not png_path.exists():
        raise RuntimeError(f"Chromium made no screenshot: {result.stderr.strip()[-300:]}")
    return png_path


def dump_dom(html_path, budget_ms=10000):
    """The page's DOM after load (its scripts have run), as text."""
    result = _run([f"--virtual-time-budget={budget_ms}", "--dump-dom",
                   Path(html_path).resolve().as_uri()])
    return result.stdout
