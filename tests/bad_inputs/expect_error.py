#!/usr/bin/python3
"""Run linkfem on one bad input and check that it is refused properly.

usage: expect_error.py EXE OUTDIR EXPECT [--after-setup] [ARG...]

Passes when linkfem
  - exits with status 1 (an input error; 2 would be an unexpected exception,
    a negative status a crash, 124 a hang),
  - prints "linkfem: error: " followed by a message that contains EXPECT
    (the catalogue writes file:line:col into EXPECT where the input has one),
  - and has not created OUTDIR (it stopped before any work that writes);
    with --after-setup (a refusal that only the analysis can make, e.g. a
    link network that carries no load) OUTDIR may exist but must hold no
    result file (.json, .csv, .h5, .vtu).
The command is `EXE ARG... -o OUTDIR`; run it from tests/bad_inputs/ so the
paths in the messages are the short relative ones written in EXPECT.
"""
import os
import shutil
import sys

from run_case import run_case


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    exe, outdir, expect, args = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
    after_setup = bool(args) and args[0] == "--after-setup"
    if after_setup:
        args = args[1:]
    shutil.rmtree(outdir, ignore_errors=True)
    p = run_case([exe] + args + ["-o", outdir], 60)
    failures = []
    if p.returncode != 1:
        failures.append("expected exit status 1 (input error), got %d" % p.returncode)
    if "linkfem: error: " not in p.stderr:
        failures.append("no 'linkfem: error: ' line on stderr")
    if expect not in p.stderr:
        failures.append("stderr lacks the expected message: " + expect)
    if after_setup:
        results = [f for f in (os.listdir(outdir) if os.path.isdir(outdir) else [])
                   if f.endswith((".json", ".csv", ".h5", ".vtu"))]
        if results:
            failures.append("a refused run wrote results: " + ", ".join(sorted(results)))
    elif os.path.exists(outdir):
        failures.append("the output folder was created: the error came after work had started")
    for f in failures:
        print("FAIL: " + f)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
