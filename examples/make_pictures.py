"""Make the pictures and figures of the documentation (docs/pictures/) with the commands a user
runs.

Every picture comes from an ``adverbs`` command with a fixed seed (printed as it runs), so
anyone can make them again and get the same pictures::

    python examples/make_pictures.py [--out docs/pictures] [--jobs 2]

The commands run in a scratch folder; the PNGs they write are copied into ``--out`` with 128
colours (the pictures are flat colours and lines, so they look the same at a fraction of the
size). It takes about ten minutes on two idle cores, most of it the Fetch Slide experiment.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import sysconfig
import tempfile
from pathlib import Path

from PIL import Image

ADVERBS = shutil.which("adverbs", path=sysconfig.get_path("scripts")) or "adverbs"

# (picture in --out, the PNG a command writes (relative to the scratch folder), the command
# (after "adverbs"), what is typed into it)
PICTURES = [
    (
        "ball-throw-teach.png",
        "teach-ball-throw/step-01.png",
        ["teach", "ball-throw", "--seed", "3", "--out", "teach-ball-throw"],
        "much faster and lower\na little faster\na little lower\n",
    ),
    (
        "ball-throw-label.png",
        "ball-throw-pictures/pair-000.png",
        ["label", "ball-throw", "--pairs", "1", "--seed", "0", "--out", "ball-throw.jsonl"],
        "much faster and lower\n",
    ),
    (
        "fetch-slide-teach.png",
        "teach-fetch-slide/step-01.png",
        ["teach", "fetch-slide", "--seed", "2", "--out", "teach-fetch-slide"],
        "much lower and to the left\n",
    ),
    (
        "fetch-slide-label.png",
        "fetch-slide-pictures/pair-000.png",
        ["label", "fetch-slide", "--pairs", "1", "--seed", "0", "--out", "fetch-slide.jsonl"],
        "much lower and a little to the right\n",
    ),
]
FIGURES = [
    (
        ["experiment", "ball-throw", "--seed", "0", "--out", "ball-throw-run"],
        {
            "ball-throw-error-curves.png": "ball-throw-run/error_curves.png",
            "ball-throw-search.png": "ball-throw-run/search.png",
            "ball-throw-noise.png": "ball-throw-run/episodes_vs_noise.png",
        },
    ),
    (
        ["experiment", "fetch-slide", "--seed", "0", "--out", "fetch-slide-run"],
        {
            "fetch-slide-error-curves.png": "fetch-slide-run/error_curves.png",
            "fetch-slide-search-from-above.png": "fetch-slide-run/search_from_above.png",
        },
    ),
]
ACCURACY = [
    "-m",
    "adverbs.skills.fetch_slide.accuracy",
    "--goals",
    "100",
    "--seed",
    "1",
    "--out",
    "fetch-slide-accuracy",
]


def run(command: list[str], cwd: Path, typed: str = "") -> None:
    print("$", " ".join(command), flush=True)
    done = subprocess.run(command, cwd=cwd, input=typed, text=True, capture_output=True)
    # teach and label end with status 1 when the typed lines run out before the goal: expected
    if done.returncode not in (0, 1):
        sys.exit(f"{command[0]} failed ({done.returncode}):\n{done.stderr}")


def keep(source: Path, target: Path) -> None:
    """``source`` as a PNG of 128 colours at ``target``."""
    with Image.open(source) as image:
        image.convert("RGB").quantize(colors=128).save(target, optimize=True)
    print(f"  {target} ({target.stat().st_size // 1024} KB)")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("docs/pictures"))
    parser.add_argument("--jobs", default="2", help="trials run in parallel (2)")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    out = args.out.resolve()
    with tempfile.TemporaryDirectory() as scratch:
        work = Path(scratch)
        for name, written, command, typed in PICTURES:
            run([ADVERBS, *command], work, typed)
            keep(work / written, out / name)
        for command, written in FIGURES:
            run([ADVERBS, *command, "--jobs", args.jobs], work)
            for name, source in written.items():
                keep(work / source, out / name)
        run([sys.executable, *ACCURACY], work)
        keep(work / "fetch-slide-accuracy/accuracy_map.png", out / "fetch-slide-accuracy.png")
    total = sum(path.stat().st_size for path in out.glob("*.png"))
    print(f"{len(list(out.glob('*.png')))} pictures in {args.out}, {total // 1024} KB in all")
    return 0


if __name__ == "__main__":
    sys.exit(main())
