#!/usr/bin/python3
"""Run linkfem on a case that must fail (or warn) in one clear message.

usage: expect_exit.py EXE STATUS EXPECT [ARG...]

Passes when `EXE ARG...` exits with STATUS, its output (stdout and stderr)
holds EXPECT, and stderr holds no PETSc traceback ("PETSC ERROR", the
configure line) and at most a few lines: the message, not a dump.
"""
import os
import subprocess
import sys


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    exe, status, expect, args = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4:]
    env = dict(os.environ)
    env.setdefault("OMPI_MCA_ess_singleton_isolated", "1")
    cmd = [exe] + args
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, errors="replace", timeout=120, env=env)
    except subprocess.TimeoutExpired:
        sys.exit("FAIL: linkfem did not stop within 120 s: " + " ".join(cmd))
    print("$ " + " ".join(cmd))
    print(p.stdout[-3000:] + p.stderr, end="")
    print("exit status", p.returncode)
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
