"""Running the crates' example programs that the truth tests drive (fmus/core/examples,
fmus/adcs_plant/examples): commands on standard input, results on standard output."""

import pathlib
import subprocess

ROOT = pathlib.Path(__file__).resolve().parents[1]


def run_example(package, example, stdin, timeout=1200):
    """`cargo run --release -q -p PACKAGE --example EXAMPLE` from the repository root with
    `stdin`; the finished process (its return code, stdout and stderr are the caller's to check).
    cargo builds the example the first time (the release build of the units is shared)."""
    return subprocess.run(
        ["cargo", "run", "--release", "-q", "-p", package, "--example", example],
        input=stdin,
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=timeout,
    )
