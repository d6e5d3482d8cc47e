"""How the time of ``adverbs teach`` grows with the number of lines a person types.

Every line typed is kept in the session's transcript the moment it is typed. The session is
driven through a pipe, as a script would drive it: ``--no-target --no-pictures``, the
simulated grounding, N rejected phrases and then ``quit``. A session of 0 lines is timed too,
so the figure per line leaves out the start-up (imports, the grounding's fit)::

    OMP_NUM_THREADS=1 python benchmarks/teach_lines.py [--lines 500 4000]

Prints, per number of lines, the wall time of the whole command, the time beyond the empty
session and that time per line, in milliseconds.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import sysconfig
import tempfile
import time
from pathlib import Path


def _session(command: str, lines: int, folder: Path) -> float:
    text = "fastr\n" * lines + "quit\n"
    env = {**os.environ, "OMP_NUM_THREADS": "1", "ADVERBS_HISTORY": ""}
    started = time.perf_counter()
    done = subprocess.run(
        [command, "teach", "ball-throw", "--no-target", "--no-pictures", "--out", str(folder)],
        input=text,
        text=True,
        capture_output=True,
        env=env,
    )
    elapsed = time.perf_counter() - started
    if done.returncode != 1:
        sys.exit(f"adverbs teach ended with status {done.returncode}:\n{done.stderr}")
    return elapsed


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--lines",
        type=int,
        nargs="+",
        default=[500, 4000],
        help="rejected lines typed per session (500 4000)",
    )
    args = parser.parse_args(argv)
    command = shutil.which("adverbs", path=sysconfig.get_path("scripts"))
    if command is None:
        sys.exit(f"no adverbs command in {sysconfig.get_path('scripts')}; install the package")
    with tempfile.TemporaryDirectory() as scratch:
        base = _session(command, 0, Path(scratch) / "empty")
        print(f"empty session: {base:.2f} s")
        print(f"{'lines':>6}  {'wall s':>7}  {'beyond empty s':>14}  {'ms per line':>11}")
        for count in args.lines:
            wall = _session(command, count, Path(scratch) / f"lines-{count}")
            extra = max(wall - base, 0.0)
            print(f"{count:>6}  {wall:>7.2f}  {extra:>14.2f}  {1000 * extra / count:>11.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
