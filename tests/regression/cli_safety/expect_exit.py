#!/usr/bin/python3
"""Run linkfem on a case that must fail (or warn) in one clear message.

usage: expect_exit.py EXE STATUS EXPECT [ARG...]

Passes when `EXE ARG...` exits with STATUS, its output (stdout and stderr)
holds EXPECT, and stderr holds no PETSc traceback ("PETSC ERROR", the
configure line) and at most a few lines: the message, not a dump.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "bad_inputs"))
from run_case import run_case  # noqa: E402


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    exe, status, expect, args = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4:]
    p = run_case([exe] + args, 120, stdout_chars=3000)
    failures = []
    if p.returncode != status:
        failures.append("expected exit status %d, got %d" % (status, p.returncode))
    if expect not in p.stdout + p.stderr:
        failures.append("the output lacks the expected message: " + expect)
    if "PETSC ERROR" in p.stderr or "Configure options" in p.stderr:
        failures.append("a PETSc traceback instead of one message")
    if len(p.stderr.splitlines()) > 6:
        failures.append("%d lines on stderr, expected one message" % len(p.stderr.splitlines()))
    for f in failures:
        print("FAIL: " + f)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
