#!/usr/bin/python3
"""No run destroys or mixes an earlier run's results (docs/robustness.md,
"Output folders"), on a quasi-static tension of the N = 100 cell, 12 steps
(elastic links: the runs take a fraction of a second):
  1. the complete run in the deck's Output dir is the reference; every later
     case checks its files byte for byte;
  2. a second run into that folder is refused (exit 1) naming the earlier
     run's files; so is a run of a failing deck;
  3. a run stopped after step 5 in another folder (-o) prints "continue with:
     CMD"; CMD run as printed, through the shell, continues in that folder
     (not the deck's Output dir) and gives the complete run's rows;
  4. --overwrite into a folder that held a run with VTK files and a
     checkpoint, by a run that writes neither: the folder then holds none of
     the earlier run's files;
  5. the lock: a folder locked by a running process (this script's pid) is
     refused naming that pid, the lock left as it was; a lock whose process is
     gone is taken over; two runs at once (the first held with SIGSTOP once it
     has its lock): the second is refused, the first ends with exactly its own
     rows;
  6. an output folder that cannot be made is refused before the model is built
     (the deck's own error would come from the model).
usage: check_output_folder.py LINKFEM DATA_DIR OUT_DIR"""
import csv
import hashlib
import os
import shutil
import signal
import subprocess
import sys
import time

exe, data, out = sys.argv[1], os.path.abspath(sys.argv[2]), os.path.abspath(sys.argv[3])
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
os.chdir(out)
env = dict(os.environ, OMPI_MCA_ess_singleton_isolated="1")
fails = []


def check(name, ok, detail=""):
    print(("ok   " if ok else "FAIL ") + name + (": " + detail if detail else ""), flush=True)
    if not ok:
        fails.append(name)
    return ok


def run(args, shell=False):
    p = subprocess.run(args, shell=shell, capture_output=True, text=True, env=env)
    return p.returncode, p.stdout + p.stderr


def snapshot(folder):
    """{relative path: sha256} of every file under folder."""
    files = {}
    for d, _, names in os.walk(folder):
        for n in names:
            path = os.path.join(d, n)
            with open(path, "rb") as f:
                files[os.path.relpath(path, folder)] = hashlib.sha256(f.read()).hexdigest()
    return files


def rows(folder):
    with open(os.path.join(folder, "steps.csv")) as f:
        return list(csv.DictReader(f))


def deck(name, vtk="vtk_every 4", output="ref", load_steps=12):
    with open(name, "w") as f:
        f.write(f'Analysis quasistatic {vtk}\n'
                f'Packing file "{data}/yade_N100_s1.txt"\n'
                'Links ratio 1.05 material 1\n'
                'Material 1 LinkElastic kn 1.0 ks 0.25\n'
                f'Load uniaxial direction 1 0 0 strain 6e-4 steps {load_steps}\n'
                f'Output dir "{output}"\n')
    return name


# 1. The reference run.
rc, text = run([exe, deck("tension.in")])
check("reference run", rc == 0 and len(rows("ref")) == 12, f"exit {rc}, {len(rows('ref'))} rows")
ref = snapshot("ref")
check("reference has VTK and a checkpoint", "checkpoint.h5" in ref and any(k.startswith("vtk/") for k in ref))

# 2. A second run, and a failing one, into the folder of the first.
rc, text = run([exe, "tension.in"])
check("second run refused", rc == 1 and "holds the results of an earlier run" in text, text.strip()[-300:])
check("  ... it names the way on", "--overwrite" in text and "--restart ref/checkpoint.h5" in text)
with open("broken.in", "w") as f:  # fails only when the model is built: its links carry no load
    f.write('Analysis quasistatic\nCell 100\nParticle 0 coords 1 1 1 radius 1\nParticle 1 coords 3 1 1 radius 1\n'
            'Link 0 particles 0 1 material 1\nMaterial 1 LinkElastic kn 1 ks 1\n'
            'Load uniaxial direction 1 0 0 strain 1e-4 steps 2\nOutput dir "ref"\n')
rc, text = run([exe, "broken.in"])
check("failing run refused", rc == 1 and "holds the results of an earlier run" in text, text.strip()[-200:])
check("earlier run intact byte for byte", snapshot("ref") == ref)

# 3. Stop after step 5 in another folder; paste the printed command.
rc, text = run([exe, "tension.in", "-o", "stop here", "-linkfem_stop_after_step", "5"])
hint = [l for l in text.splitlines() if "continue with: " in l]
check("stopped run prints a command", rc == 0 and len(hint) == 1, text.strip()[-300:])
if hint:
    cmd = hint[0].split("continue with: ", 1)[1].rsplit(")", 1)[0]
    print("pasting:", cmd)
    rc, text = run(cmd, shell=True)
    check("pasted command runs", rc == 0, text.strip()[-300:])
    check("it continued in the checkpoint's folder", len(rows("stop here")) == 12, f"{len(rows('stop here'))} rows")
    same = [abs(float(a[k]) - float(b[k])) <= 1e-10 * abs(float(a[k])) for a, b in zip(rows("ref"), rows("stop here"))
            for k in ("E_load", "S_load", "dissipated")]
    check("  ... with the complete run's rows", all(same) and len(same) == 36)
check("deck's Output dir untouched", snapshot("ref") == ref)

# 4. --overwrite: the earlier run (VTK, checkpoint) is removed first.
shutil.copytree("ref", "over")
rc, text = run([exe, deck("plain.in", "vtk_every -1 checkpoint_every 0", output="over"), "--overwrite"])
now = snapshot("over")
check("--overwrite run", rc == 0 and "removed the earlier run's" in text, text.strip()[-300:])
check("  ... no file of the earlier run left", not any(k.startswith("vtk/") or k in ("checkpoint.h5", "particles.pvd")
                                                    for k in now), ", ".join(sorted(now)))
shutil.rmtree("over")
shutil.copytree("ref", "over")
rc, text = run([exe, "broken.in", "-o", "over", "--overwrite"])
check("a failing --overwrite run leaves no mixed folder", rc == 1 and snapshot("over") == {}, ", ".join(snapshot("over")))

# 5. The lock.
os.makedirs("locked")
lock = os.path.join("locked", ".linkfem.lock")
with open(lock, "w") as f:
    f.write(f"pid {os.getpid()}\nhost {os.uname().nodename}\nstarted now\n")
before = open(lock).read()
rc, text = run([exe, "tension.in", "-o", "locked"])
check("locked folder refused", rc == 1 and f"in use by another linkfem run (pid {os.getpid()}" in text, text.strip()[-300:])
check("  ... the lock left as it was", open(lock).read() == before and sorted(os.listdir("locked")) == [".linkfem.lock"])
gone = subprocess.Popen(["true"])
gone.wait()
with open(lock, "w") as f:
    f.write(f"pid {gone.pid}\nhost {os.uname().nodename}\nstarted then\n")
rc, text = run([exe, "plain.in", "-o", "locked"])
check("stale lock taken over", rc == 0 and "no longer running" in text and not os.path.exists(lock), text.strip()[-300:])

a = subprocess.Popen([exe, deck("long.in", "vtk_every -1", output="both")], stdout=subprocess.PIPE,
                     stderr=subprocess.STDOUT, text=True, env=env)
t0 = time.time()
while not os.path.exists(os.path.join("both", ".linkfem.lock")) and time.time() - t0 < 60:
    time.sleep(0.001)
a.send_signal(signal.SIGSTOP)  # still running, whatever the machine's load
rc, text = run([exe, "long.in"])
a.send_signal(signal.SIGCONT)
first = a.communicate()[0]
check("second of two runs at once refused", rc == 1 and f"(pid {a.pid} " in text, text.strip()[-300:])
check("  ... the first ends with its own rows", a.returncode == 0 and rows("both") == rows("ref"),
      f"exit {a.returncode}")

# 6. An output folder that cannot be made: refused before the model (which would fail too).
open("a_file", "w").close()
rc, text = run([exe, "broken.in", "-o", "a_file/sub"])
check("unusable output folder first", rc == 1 and "cannot create output folder 'a_file/sub'" in text, text.strip())
rc, text = run([exe, "broken.in", "-o", "a_file"])
check("output folder that is a file", rc == 1 and "output folder 'a_file' is a file" in text, text.strip())
sys.exit(1 if fails else 0)
