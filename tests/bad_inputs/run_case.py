"""One linkfem command of a checked case (expect_error.py, expect_warning.py,
tests/regression/cli_safety/expect_exit.py): run bounded in time, its output shown."""
import os
import subprocess
import sys


def run_case(cmd, timeout, stdout_chars=None):
    """Run cmd; print it, its output (the last stdout_chars of stdout, if given)
    and its exit status; return the CompletedProcess. A hang fails the case."""
    # A serial run need not start Open MPI's runtime daemon: half the start-up
    # time, which is most of the time of a case.
    env = dict(os.environ)
    env.setdefault("OMPI_MCA_ess_singleton_isolated", "1")
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, errors="replace", timeout=timeout, env=env)
    except subprocess.TimeoutExpired:
        sys.exit("FAIL: linkfem did not stop within %d s: %s" % (timeout, " ".join(cmd)))
    print("$ " + " ".join(cmd))
    shown = p.stdout if stdout_chars is None else p.stdout[-stdout_chars:]
    print(shown + p.stderr, end="")
    print("exit status", p.returncode)
    return p
