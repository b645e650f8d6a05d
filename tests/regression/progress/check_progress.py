#!/usr/bin/python3
"""The progress lines of `linkfem pack`, `sweep` and `calibrate` (util/progress_line.hpp).

Usage: check_progress.py LINKFEM_EXE TEST_DATA
Output to a pipe: plain lines "WHAT[, P %], M:SS[, ETA M:SS]", no carriage
return, at most one per LINKFEM_PROGRESS_INTERVAL seconds (the first state and
the last always); on a terminal (a pty) the line is rewritten in place;
--quiet prints none. The percentages of a sweep are recomputed from its runs.
"""
import os
import pty
import re
import subprocess
import sys
import tempfile

exe, data = sys.argv[1], sys.argv[2]
work = tempfile.mkdtemp()
packing = os.path.join(data, "yade_N100_s1.txt")
failures = []
TAIL = r", \d+:\d\d(:\d\d)?(, ETA \d+:\d\d(:\d\d)?)?$"


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def run(args, interval=None):
    env = dict(os.environ)
    env.pop("LINKFEM_PROGRESS_INTERVAL", None)
    if interval is not None:
        env["LINKFEM_PROGRESS_INTERVAL"] = interval
    r = subprocess.run([exe, *args], capture_output=True, text=True, timeout=60, env=env)
    check(r.returncode == 0, f"linkfem {args[0]} exits with 0 (stderr: {r.stderr.strip()[-300:]})")
    return r


def pack(name, *extra, interval=None):
    return run(["pack", "--n", "200", "--seed", "1", "--out", os.path.join(work, name), *extra], interval)


# pack, every state (interval 0): plain lines, each with the elapsed time.
every = pack("a.txt", interval="0").stderr
lines = every.splitlines()
check("\r" not in every and "\033" not in every, "pack to a pipe: no carriage return or escape sequence")
check(len(lines) >= 3, f"pack, interval 0: a line per stage and more ({len(lines)} lines)")
check(all(re.match(r"pack: stage \d+ .*" + TAIL, l) for l in lines),
      "pack: every line is 'pack: stage K ..., M:SS'" + "".join("\n     " + l for l in lines[:3]))
# The same run with a long interval: only its first and last state.
sparse = pack("b.txt", interval="1000").stderr.splitlines()
check(len(sparse) == 2 and sparse[0].split(",")[0] == lines[0].split(",")[0]
      and sparse[1].split(",")[0] == lines[-1].split(",")[0],
      f"pack, interval 1000 s: the first and the last state only ({len(sparse)} lines)")
check(pack("c.txt", "--quiet", interval="0").stderr == "", "pack --quiet: nothing on stderr")
bad = subprocess.run([exe, "pack", "--n", "200", "--seed", "1", "--out", os.path.join(work, "d.txt")],
                     capture_output=True, text=True, timeout=60,
                     env=dict(os.environ, LINKFEM_PROGRESS_INTERVAL="soon"))
check(bad.returncode == 1 and "LINKFEM_PROGRESS_INTERVAL expects a number of seconds >= 0, got 'soon'" in bad.stderr,
      "a malformed LINKFEM_PROGRESS_INTERVAL: exit 1 and a message")

# pack on a terminal: one live line, rewritten in place.
master, slave = pty.openpty()
p = subprocess.Popen([exe, "pack", "--n", "200", "--seed", "1", "--out", os.path.join(work, "e.txt")],
                     stdout=subprocess.DEVNULL, stderr=slave, env=dict(os.environ, LINKFEM_PROGRESS_INTERVAL="1000"))
os.close(slave)
tty = b""
while True:
    try:
        chunk = os.read(master, 65536)
    except OSError:  # the child closed the terminal
        break
    if not chunk:
        break
    tty += chunk
p.wait(timeout=60)
os.close(master)
text = tty.decode()
live = [s for s in text.split("\r\033[K") if s]
check(p.returncode == 0 and text.startswith("\r\033[Kpack: stage"), "pack on a terminal: the line starts in place")
check(text.count("\n") == 1 and text.rstrip("\r\n").endswith(live[-1].rstrip("\r\n")),
      f"pack on a terminal: one line rewritten {len(live)} times, the last one stays (the interval is for logs only)")

# sweep: the fraction of runs done, and the time left after the first run.
ksr = ["0.1", "0.5", "1"]
csv = os.path.join(work, "s.csv")
sweep = run(["sweep", "--packings", packing, "--ratio", "1.3", "--ksr", ",".join(ksr), "--out", csv], "0")
lines = sweep.stderr.splitlines()
check("\r" not in sweep.stderr, "sweep to a pipe: no carriage return")
runs = [l for l in lines if "runs done" in l]
check(len(runs) == len(ksr), f"sweep, interval 0: one line per run ({len(runs)} of {len(ksr)})")
for k, l in enumerate(runs, 1):
    pct = f"{100 * k / len(ksr):.1f} %"
    eta = k < len(ksr)
    check(re.match(rf"sweep: {k}/{len(ksr)} runs done \(.*k_S/k_N={ksr[k - 1]}: .*\), {re.escape(pct)}" + TAIL, l)
          and ("ETA" in l) == eta, f"sweep run {k}: '{pct}'{', an ETA' if eta else ', no ETA at the end'}: {l}")
quiet = run(["sweep", "--packings", packing, "--ratio", "1.3", "--ksr", "2", "--out", csv, "--quiet"], "0")
check(quiet.stderr == "", "sweep --quiet: nothing on stderr")

# calibrate on one file: a line per evaluation, with the same tail.
cal = run(["calibrate", "--E", "1", "--nu", "0.2", "--ratio", "1.3", "--packings", packing, "--check-packing",
           packing, "--tol", "1e-2"], "0")
lines = cal.stderr.splitlines()
evals = [l for l in lines if re.match(r"calibrate: evaluation \d+: k_S/k_N = \S+: nu = \S+, E/k_N = \S+" + TAIL, l)]
check(len(evals) >= 2 and "\r" not in cal.stderr, f"calibrate: a plain line per evaluation ({len(evals)})")
check([int(l.split()[2].rstrip(":")) for l in evals] == list(range(1, len(evals) + 1)),
      "calibrate: the evaluations counted 1, 2, ...")

print("FAILED: %d" % len(failures) if failures else "all checks passed")
sys.exit(1 if failures else 0)
