#!/usr/bin/python3
"""Round trip of `linkfem calibrate --json`: the object has the promised keys, ν at
the root is the target, and the check on the packing the calibration did not use
lands within 3 standard deviations of the seeds.  usage: check.py result.json"""
import json
import sys

r = json.load(open(sys.argv[1]))
for k in ["kn", "ks", "E", "nu", "E_std", "nu_std", "check"]:
    assert k in r, f"missing key {k}"
assert r["ok"] is True
E, nu = r["target"]["E"], r["target"]["nu"]
assert abs(r["nu"] - nu) <= 1e-4, r["nu"]
assert abs(r["ks"] / r["kn"] - r["ks_over_kn"]) <= 1e-12 * r["ks_over_kn"]
assert r["E_std"] > 0 and r["nu_std"] > 0
c = r["check"]
assert abs(c["E"] - E) <= 3 * r["E_std"], (c["E"], E, r["E_std"])
assert abs(c["nu"] - nu) <= 3 * r["nu_std"] + 1e-4, (c["nu"], nu, r["nu_std"])
print(f"k_N = {r['kn']:.6g}, k_S = {r['ks']:.6g}; check E error {100 * c['E_error']:+.2f}%, nu {c['nu']:.4f}")
