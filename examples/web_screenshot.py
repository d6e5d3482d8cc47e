"""Take the screenshot of the labelling page that the documentation shows (docs/pictures/).

Starts ``adverbs label ball-throw --web`` in a scratch folder (seed 0, participant P01), opens
the page in headless Chromium (Debian's ``chromium``, driven by Playwright from the test extra),
types a phrase with the keyboard and saves the page once the grammar's reading is shown::

    python examples/web_screenshot.py [--out docs/pictures/web-label.png]

The PNG is kept with 128 colours, like the other pictures of the documentation.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sysconfig
import tempfile
from pathlib import Path

from PIL import Image
from playwright.sync_api import expect, sync_playwright

ADVERBS = shutil.which("adverbs", path=sysconfig.get_path("scripts")) or "adverbs"
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--no-first-run",
    "--disable-sync",
]
COMMAND = [
    "label",
    "ball-throw",
    "--pairs",
    "30",
    "--seed",
    "0",
    "--who",
    "P01",
    "--out",
    "P01.jsonl",
    "--web",
    "--port",
    "0",
]
TYPED = "much slower and much lower"  # what the pair of seed 0 shows P01 first


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="docs/pictures/web-label.png", type=Path)
    args = parser.parse_args()
    chromium = shutil.which("chromium")
    if chromium is None:
        parser.error("Debian's chromium is not installed (apt-get install -y chromium)")
    with tempfile.TemporaryDirectory() as scratch:
        print("$ adverbs " + " ".join(COMMAND), flush=True)
        server = subprocess.Popen(
            [ADVERBS, *COMMAND],
            cwd=scratch,
            stdout=subprocess.PIPE,
            stdin=subprocess.DEVNULL,
            text=True,
        )
        try:
            url = next(line.split()[1] for line in server.stdout if line.startswith("open "))
            with sync_playwright() as playwright:
                browser = playwright.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS)
                page = browser.new_page(viewport={"width": 1100, "height": 800})
                page.goto(url)
                page.wait_for_function("() => document.getElementById('picture').naturalWidth > 0")
                page.keyboard.type(TYPED, delay=20)
                expect(page.locator("#reading")).to_contain_text("reads as:")
                shot = Path(scratch) / "page.png"
                page.screenshot(path=str(shot), full_page=True)
                browser.close()
            args.out.parent.mkdir(parents=True, exist_ok=True)
            Image.open(shot).convert("RGB").quantize(128).save(args.out, optimize=True)
            print(f"wrote {args.out} ({args.out.stat().st_size // 1024} KB)")
        finally:
            server.terminate()
            server.wait()


if __name__ == "__main__":
    main()
