#!/usr/bin/python3
"""Every relative link and every file path named in README.md and docs/*.md
exists in the source tree: Markdown links [text](target) relative to the
document, and paths such as `scripts/plot_steps.py` or src/output/hdf5_results.{hpp,cpp}
relative to the repository root ({a,b} and * are expanded); and no file cites
the model, style or design notes kept outside the tree by their file names. Paths under an
output folder (out/, OUTDIR) or bench/data/ are made by runs and not checked.
A path may also name a program of the build folder (tests/test_nonfinite).
usage: check_links.py SOURCE_DIR [BUILD_DIR]"""
import glob
import itertools
import os
import re
import sys

ROOTS = "docs|scripts|inputs|src|tests|bench|examples|elements|materials|cmake|fuzz"
PATH = re.compile(r"(?<![\w/.$-])((?:%s)/[\w.{},*/+-]*[\w}*])" % ROOTS)
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
GENERATED = re.compile(r"(^|/)(out|build[\w-]*|bench/data|bench/results)(/|$)|OUTDIR|NNNNNN")


def expand(p):
    m = re.search(r"\{([^{}]*)\}", p)
    if not m:
        return [p]
    return list(itertools.chain.from_iterable(
        expand(p[:m.start()] + alt + p[m.end():]) for alt in m.group(1).split(",")))


def exists(path, build):
    """In the tree, as a prefix of files (an --out stem), or a program in the build folder."""
    if glob.glob(path) or glob.glob(path + ".*"):
        return True
    return bool(build) and os.path.exists(os.path.join(build, os.path.relpath(path, SOURCE)))


SOURCE = "."


def main(source, build):
    global SOURCE
    SOURCE = source
    docs = [os.path.join(source, "README.md")] + sorted(glob.glob(os.path.join(source, "docs", "*.md")))
    bad = []
    for doc in docs:
        text = open(doc, encoding="utf-8").read()
        rel = os.path.relpath(doc, source)
        for n, line in enumerate(text.split("\n"), 1):
            for target in LINK.findall(line):
                if re.match(r"[a-z]+:", target) or target.startswith("#"):
                    continue
                path = os.path.normpath(os.path.join(os.path.dirname(doc), target.split("#")[0]))
                if not os.path.exists(path):
                    bad.append(f"{rel}:{n}: link to '{target}', which does not exist")
            for p in PATH.findall(line):
                p = p.rstrip(".,;:")
                if GENERATED.search(p):
                    continue
                for q in expand(p):
                    if not exists(os.path.join(source, q), build):
                        bad.append(f"{rel}:{n}: '{q}' is not in the source tree")
    # Files of the project cite documents in the tree, never notes kept outside it.
    outside = re.compile(r"\b(" + "|".join(["MODEL", "STYLE", "DESIGN"]) + r")\.md\b")
    for top in ("src", "elements", "materials", "docs", "inputs", "tests", "scripts", "examples", "bench"):
        for path in glob.glob(os.path.join(source, top, "**", "*"), recursive=True):
            if not os.path.isfile(path) or path.endswith((".png", ".h5", ".txt", ".csv")):
                continue
            try:
                lines = open(path, encoding="utf-8").read().split("\n")
            except UnicodeDecodeError:
                continue
            for n, line in enumerate(lines, 1):
                if outside.search(line):
                    bad.append(f"{os.path.relpath(path, source)}:{n}: cites {outside.search(line).group(0)}, "
                               "which is not in the tree (docs/model.md, docs/architecture.md are)")
    for b in bad:
        print(b)
    print(f"{len(docs)} documents, {len(bad)} broken references")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else ""))
