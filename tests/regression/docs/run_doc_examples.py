#!/usr/bin/python3
"""Runs the examples of README.md and docs/*.md, so a broken example fails the suite.

Fenced blocks tagged sh or bash run in bash (-e, pipefail), python blocks in
/usr/bin/python3; text, cpp, cmake and the like are not run, and a fence
without a tag is an error (say ```text for what is not to be run). The blocks of
one document run in order in one fresh folder that looks like the source tree
(build/ is the build folder, inputs/ a copy, the rest links), so a later block
may use what an earlier one wrote. An HTML comment right before a block adjusts
it:
  <!-- doc-test: skip REASON -->            not run (REASON says what runs it instead)
  <!-- doc-test: replace "OLD" "NEW" -->    run with OLD replaced by NEW (a smaller size)
  <!-- doc-test: setup COMMAND -->          run COMMAND first (a block that reads a file)
usage: run_doc_examples.py SOURCE_DIR BUILD_DIR WORK_DIR [DOC ...]"""
import glob
import os
import re
import shlex
import shutil
import subprocess
import sys
import time

RUN = {"sh": ["bash", "-e", "-o", "pipefail"], "bash": ["bash", "-e", "-o", "pipefail"],
       "python": ["/usr/bin/python3"]}
FENCE = re.compile(r"^(\s*)```(.*)$")
DIRECTIVE = re.compile(r"<!--\s*doc-test:\s*(skip|replace|setup)\b(.*?)-->")


def blocks(text):
    """(line, language, body, directives) of each fenced block."""
    lines = text.split("\n")
    out, i = [], 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        start, indent, lang = i + 1, len(m.group(1)), m.group(2).strip()
        body = []
        i += 1
        while i < len(lines) and not FENCE.match(lines[i]):
            body.append(lines[i][indent:] if lines[i][:indent].strip() == "" else lines[i])
            i += 1
        i += 1
        directives, j = [], start - 2
        while j >= 0 and DIRECTIVE.search(lines[j]):
            directives = DIRECTIVE.findall(lines[j]) + directives
            j -= 1
        out.append((start, lang, "\n".join(body) + "\n", directives))
    return out


def prepare(work, source, build):
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(os.path.join(work, "home"))
    os.makedirs(os.path.join(work, "tmp"))
    os.makedirs(os.path.join(work, "bin"))
    os.symlink(os.path.abspath(build), os.path.join(work, "build"))
    os.symlink(os.path.join(os.path.abspath(build), "linkfem"), os.path.join(work, "bin", "linkfem"))
    shutil.copytree(os.path.join(source, "inputs"), os.path.join(work, "inputs"), symlinks=True,
                    ignore=shutil.ignore_patterns("out"))
    for name in os.listdir(source):
        if name not in ("inputs", "build", ".git") and not name.startswith(("build", "out")):
            os.symlink(os.path.join(os.path.abspath(source), name), os.path.join(work, name))


def main(source, build, work_root, only):
    docs = [os.path.join(source, "README.md")] + sorted(glob.glob(os.path.join(source, "docs", "*.md")))
    if only:
        docs = [d for d in docs if os.path.relpath(d, source) in only]
    env = dict(os.environ)
    failures, ran = [], 0
    for doc in docs:
        rel = os.path.relpath(doc, source)
        work = os.path.join(work_root, re.sub(r"\W", "_", rel))
        prepared = False
        for line, lang, body, directives in blocks(open(doc, encoding="utf-8").read()):
            where = f"{rel}:{line}"
            if not lang:
                failures.append(f"{where}: a fence without a language (```text for a block not to be run)")
                continue
            if lang not in RUN or any(d[0] == "skip" for d in directives):
                continue
            if not prepared:
                prepare(work, source, build)
                env.update(HOME=os.path.join(work, "home"), TMPDIR=os.path.join(work, "tmp"),
                           PATH=os.path.join(work, "bin") + os.pathsep + os.environ.get("PATH", ""),
                           OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
                           OMPI_MCA_rmaps_base_oversubscribe="1")
                prepared = True
            for kind, arg in directives:
                if kind == "replace":
                    old, new = shlex.split(arg)
                    if old not in body:
                        failures.append(f"{where}: doc-test replace: '{old}' is not in the block")
                    body = body.replace(old, new)
            setup = [arg.strip() for kind, arg in directives if kind == "setup"]
            script = "\n".join(setup) + "\n" if setup else ""
            t = time.time()
            if setup:
                r = subprocess.run(RUN["sh"] + ["-c", script], cwd=work, env=env, capture_output=True, text=True,
                                   timeout=600)
                if r.returncode != 0:
                    failures.append(f"{where}: setup failed (exit {r.returncode}):\n{script}{r.stdout[-2000:]}{r.stderr[-2000:]}")
                    continue
            cmd = RUN[lang] + (["-c", body] if lang != "python" else ["-c", body])
            r = subprocess.run(cmd, cwd=work, env=env, capture_output=True, text=True, timeout=600)
            ran += 1
            print(f"{where}: {lang}, exit {r.returncode}, {time.time() - t:.1f} s")
            if r.returncode != 0:
                failures.append(f"{where}: exit {r.returncode}:\n{body}--- stdout:\n{r.stdout[-3000:]}"
                                f"--- stderr:\n{r.stderr[-3000:]}")
    for f in failures:
        print("FAILED", f)
    print(f"{ran} examples run, {len(failures)} failures")
    return 1 if failures or ran == 0 else 0


if __name__ == "__main__":
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]))
