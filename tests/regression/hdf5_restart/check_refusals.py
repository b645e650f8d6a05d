"""--restart refuses what it cannot continue, with a message that says why:
a missing file, a file that is not a checkpoint (results.h5), a checkpoint of
another model (other link rule, so other link count), and a deck whose analysis
is not quasistatic. Each must exit with code 1 and print its message.
usage: check_refusals.py LINKFEM DATA_DIR OUT_DIR"""
import os
import shutil
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "qs_common"))
from qs_tools import check, run, write_deck  # noqa: E402

exe, data, out = sys.argv[1:4]
packing = os.path.join(data, "yade_N100_s1.txt")
shutil.rmtree(os.path.join(out, "one"), ignore_errors=True)


def deck(name, ratio=1.05, analysis="quasistatic"):
    path = os.path.join(out, name)
    write_deck(path, f"""Analysis {analysis}
Packing file "{packing}"
Links ratio {ratio} material 1
Material 1 LinkElastic kn 1.0 ks 0.25
{'Load uniaxial direction 1 0 0 strain 1e-4 steps 1' if analysis == 'quasistatic' else ''}
Output dir "{out}/one"
""")
    return path


run([exe, deck("one.in")])
ckpt = os.path.join(out, "one", "checkpoint.h5")
ok = check("checkpoint written", os.path.exists(ckpt), ckpt)
cases = [
    ("missing file", [deck("one.in"), "--restart", os.path.join(out, "nothing.h5")], "cannot open"),
    ("not a checkpoint", [deck("one.in"), "--restart", os.path.join(out, "one", "results.h5")],
     "is not a linkfem checkpoint"),
    ("other model", [deck("other.in", ratio=1.3), "-o", os.path.join(out, "other"), "--restart", ckpt],
     "this deck gives"),
    ("not quasistatic", [deck("homog.in", analysis="homogenization"), "--restart", ckpt],
     "--restart continues a quasistatic analysis"),
]
for name, args, message in cases:
    text = run([exe] + args, expect_rc=1)
    ok &= check(name, message in text, text.strip().splitlines()[-1] if text.strip() else "(no output)")
sys.exit(0 if ok else 1)
