#!/usr/bin/python3
"""Run linkfem on an input that is accepted with a warning, and check the warning.

usage: expect_warning.py EXE OUTDIR EXPECT [ARG...]

Passes when the command `EXE ARG...` (OUTDIR is made empty first; the arguments
name it where the command writes) exits with status 0 and prints
"linkfem: warning: " followed by a message that contains EXPECT on stderr.
"""
import os
import shutil
import sys

from run_case import run_case


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    exe, outdir, expect, args = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
    shutil.rmtree(outdir, ignore_errors=True)
    os.makedirs(outdir)
    p = run_case([exe] + args, 120)
    failures = []
    if p.returncode != 0:
        failures.append("expected exit status 0 (accepted with a warning), got %d" % p.returncode)
    if "linkfem: warning: " + expect not in p.stderr:
        failures.append("stderr lacks the warning: linkfem: warning: " + expect)
    for f in failures:
        print("FAIL: " + f)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
