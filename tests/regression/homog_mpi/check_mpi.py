"""Run a homogenization deck serially and on several ranks; D_e must agree.

usage: check_mpi.py LINKFEM DECK OUTDIR NPS MPIEXEC [MPIEXEC ARGS...]
NPS is a comma-separated list of rank counts, e.g. "2,3"; "3:ptscotch" runs on
3 ranks with `-linkfem_partition ptscotch` (the distributed partitioner).
The serial run is the reference; each parallel D_e must match it to a
relative 1e-10 (Frobenius norm): the same linear systems are solved by the
same direct factorisation, only distributed, so only rounding may differ.
"""
import json
import os
import shutil
import subprocess
import sys

import numpy as np

TOL = 1e-10


def run(cmd):
    print("+", " ".join(cmd), flush=True)
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(p.stdout)
    if p.returncode != 0:
        sys.exit(f"FAIL: exit code {p.returncode}")


def load(outdir):
    with open(os.path.join(outdir, "homogenization.json")) as f:
        return json.load(f)


def main():
    exe, deck, outdir, nps = sys.argv[1:5]
    shutil.rmtree(outdir, ignore_errors=True)  # a fresh folder: linkfem refuses one holding a run
    mpiexec = sys.argv[5:]
    serial_dir = os.path.join(outdir, "np1")
    run([exe, deck, "-o", serial_dir])
    ref = load(serial_dir)
    D1 = np.array(ref["D"])
    ok = True
    for item in nps.split(","):
        np_, _, partitioner = item.partition(":")
        np_ = int(np_)
        extra = ["-linkfem_partition", partitioner] if partitioner else []
        d = os.path.join(outdir, f"np{np_}{'_' + partitioner if partitioner else ''}")
        run(mpiexec + ["-n", str(np_), exe, deck, "-o", d] + extra)
        res = load(d)
        Dn = np.array(res["D"])
        err = np.linalg.norm(Dn - D1) / np.linalg.norm(D1)
        print(f"np {item}: relative difference of D_e to serial {err:.3e} (tolerance {TOL:g})")
        for key in ("n_particles", "n_links", "n_rattlers", "zero_energy_modes"):
            if res[key] != ref[key]:
                print(f"FAIL: {key} {res[key]} on {np_} ranks, {ref[key]} serially")
                ok = False
        if not err < TOL:
            print("FAIL: D_e differs from the serial result")
            ok = False
        # Memory is reported for every rank: the reduction saw np ranks, and
        # the sum of their peaks lies between the largest and np times it.
        mem = res["memory"]
        if not (mem["ranks"] == np_ and 0 < mem["peak_rss_max_rank"] <= mem["peak_rss_sum"]
                <= np_ * mem["peak_rss_max_rank"] * (1 + 1e-12)):
            print(f"FAIL: implausible memory report on {np_} ranks: {mem}")
            ok = False
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
