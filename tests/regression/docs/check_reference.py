#!/usr/bin/python3
"""docs/deck-reference.md is what `linkfem --list --markdown` prints, every
real-valued key in it has a unit, and the options it lists are the ones the
sources read: every "-linkfem_*" name in src/ and every "--flag" literal of the
deck, pack, sweep, calibrate and --list parsers (their declared tables, and any
flag compared outside them) appears in the reference; each command's --help
lists the flags of its section.
usage: check_reference.py LINKFEM SOURCE_DIR"""
import difflib
import glob
import os
import re
import subprocess
import sys

exe, source = sys.argv[1:3]
failures = []
printed = subprocess.run([exe, "--list", "--markdown"], capture_output=True, text=True, check=True).stdout
committed = open(os.path.join(source, "docs", "deck-reference.md"), encoding="utf-8").read()
if printed != committed:
    diff = "".join(difflib.unified_diff(committed.splitlines(True), printed.splitlines(True),
                                        "docs/deck-reference.md", "linkfem --list --markdown", n=1))
    failures.append("docs/deck-reference.md differs from the binary's output; regenerate it with\n"
                    "  build/linkfem --list --markdown > docs/deck-reference.md\n" + diff[:6000])


for line in printed.splitlines():
    if line.startswith("| `") and "| ? |" in line:
        failures.append("a real-valued key has no unit (add it to kUnits in src/app/deck_reference.cpp): " + line)


def section(title):
    m = re.search(r"^### " + re.escape(title) + r".*?(?=^### |\Z)", printed, re.M | re.S)
    return m.group(0) if m else ""


def literals(pattern, files):
    found = set()
    for f in files:
        found |= set(re.findall(pattern, open(os.path.join(source, f), encoding="utf-8").read()))
    return found


src = [os.path.relpath(p, source) for p in glob.glob(os.path.join(source, "src", "**", "*.cpp"), recursive=True)]
for opt in sorted(literals(r'"(-linkfem_[a-z_]+)"', src)):
    if "`" + opt + "`" not in section("-linkfem_* options"):
        failures.append(f"{opt} is read in src/ but not listed under '-linkfem_* options'")
flag = r'"(--?[A-Za-z][A-Za-z-]*)"'
for name, files, help_args in [("linkfem DECK", ["src/app/run_deck.cpp"], ["deck.in", "--help"]),
                               ("linkfem pack", ["src/app/pack_command.cpp"], ["pack", "--help"]),
                               ("linkfem sweep", ["src/app/sweep_command.cpp"], ["sweep", "--help"]),
                               ("linkfem calibrate", ["src/app/calibrate_command.cpp"], ["calibrate", "--help"]),
                               ("linkfem --list", ["src/app/list_command.cpp"], ["--list", "--help"])]:
    text = section(name)
    if not text:
        failures.append(f"no section '{name}' in the reference")
    for f in sorted(literals(flag, files) - {"--help", "-h", "-"}):
        if not re.search(r"(^|[\s`,])" + re.escape(f) + r"([\s`,]|$)", text, re.M):
            failures.append(f"{f} is parsed in {files[0]} but not in the reference's '{name}' section")
    helped = subprocess.run([exe, *help_args], capture_output=True, text=True, timeout=30)
    listed = re.findall(r"^\| `(--?[A-Za-z][A-Za-z-]*)`", text, re.M)
    if helped.returncode != 0 or not listed:
        failures.append(f"'linkfem {' '.join(help_args)}' exits {helped.returncode}, section lists {len(listed)} flags")
    for f in listed:
        if not re.search(r"^  " + re.escape(f) + r"[ ,]", helped.stdout, re.M):
            failures.append(f"{f} is in the reference's '{name}' section but not in 'linkfem {' '.join(help_args)}'")
for f in failures:
    print("FAILED", f)
print(f"{len(failures)} failures")
sys.exit(1 if failures else 0)
