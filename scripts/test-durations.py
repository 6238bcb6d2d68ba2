#!/usr/bin/env python3
"""Prints each test's duration, the ten slowest of the Rust tests and of the page's tests, as the
tables of docs/testing.md. A measurement, not a test: run it after scripts/test.sh (which builds
everything it runs), on an otherwise idle machine.

    scripts/test-durations.py [--rust-only | --web-only]

The Rust test binaries run one after another with libtest's per-test times (`--report-time`, an
unstable libtest flag: RUSTC_BOOTSTRAP is set for the test binaries only, nothing is rebuilt);
the page's tests with node's TAP reporter, which gives every test's duration_ms.
"""

import json
import os
import re
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
WEB_FILES = "wasm plane webgl2 samples surface recovery embed panel view student bump".split()


def rust_durations():
    built = subprocess.run(
        ["cargo", "test", "--lib", "--test", "it", "--test", "fuzz", "--test", "desktop",
         "--no-run", "--message-format=json"],
        cwd=ROOT, capture_output=True, text=True, check=True)
    binaries = []
    for line in built.stdout.splitlines():
        message = json.loads(line)
        if message.get("reason") == "compiler-artifact" and message.get("executable") \
                and message["profile"]["test"]:
            binaries.append((message["target"]["name"], message["executable"]))
    env = dict(os.environ, RUSTC_BOOTSTRAP="1")
    rows, binary_times = [], []
    for name, executable in binaries:
        started = time.monotonic()
        run = subprocess.run([executable, "-Z", "unstable-options", "--report-time"],
                             cwd=ROOT, env=env, capture_output=True, text=True)
        binary_times.append((name, time.monotonic() - started, run.returncode))
        for test, verdict, seconds in re.findall(r"^test (\S+) \.\.\. (\w+) <([\d.]+)s>",
                                                 run.stdout, re.M):
            rows.append((float(seconds), f"{name}: {test}", verdict))
    return rows, binary_times


def web_durations():
    run = subprocess.run(["node", "--test", "--test-reporter=tap"]
                         + [f"{f}.test.mjs" for f in WEB_FILES],
                         cwd=os.path.join(ROOT, "web"), capture_output=True, text=True)
    rows, current = [], None
    for line in run.stdout.splitlines():
        # Top-level tests only (subtests are indented further).
        match = re.match(r"^(ok|not ok) \d+ - (.*)", line)
        if match:
            current = (match.group(1), match.group(2))
            continue
        match = re.match(r"^  duration_ms: ([\d.]+)", line)
        if match and current:
            rows.append((float(match.group(1)) / 1000, current[1], current[0]))
            current = None
    return rows, run.returncode


def table(title, rows):
    print(f"\n{title}: {len(rows)} tests, {sum(r[0] for r in rows):.0f} s in all\n")
    print("| s | test | verdict |\n| ---: | --- | --- |")
    for seconds, name, verdict in sorted(rows, reverse=True)[:10]:
        print(f"| {seconds:.1f} | {name} | {verdict} |")


def main():
    mode = sys.argv[1] if len(sys.argv) > 1 else ""
    if mode not in ("", "--rust-only", "--web-only"):
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    if mode != "--web-only":
        rows, binaries = rust_durations()
        table("Rust tests", rows)
        print("\n" + ", ".join(f"{n} {s:.0f} s (exit {rc})" for n, s, rc in binaries))
    if mode != "--rust-only":
        rows, returncode = web_durations()
        table("Page tests", rows)
        print(f"\nnode --test exit {returncode}")


if __name__ == "__main__":
    main()
