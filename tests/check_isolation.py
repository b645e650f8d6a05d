#!/usr/bin/python3
"""Every ctest test runs under tests/isolated.sh (its own TMPDIR and Open MPI
session folder), so tests that run at once never share a temporary file or an
Open MPI session folder. Reads the test files CMake and gtest_discover_tests
wrote under the build's tests folder and lists every test whose command does
not start with the wrapper (cmake -E housekeeping steps excepted).
usage: check_isolation.py BUILD_TESTS_DIR ISOLATED_SH"""
import os
import re
import sys

root, wrapper = sys.argv[1], os.path.realpath(sys.argv[2])
word = r'(\[(=*)\[.*?\]\2\]|"(?:[^"\\]|\\.)*"|[^\s()]+)'
add_test = re.compile(r'add_test\(\s*' + word + r'\s+' + word, re.S)


def unquote(w):
    m = re.fullmatch(r'\[(=*)\[(.*)\]\1\]', w, re.S)
    if m:
        return m.group(2)
    return w[1:-1] if w.startswith('"') else w


tests, bad = 0, []
for d, _, files in os.walk(root):
    for f in files:
        if f != "CTestTestfile.cmake" and not f.endswith("_tests.cmake"):
            continue
        for m in add_test.finditer(open(os.path.join(d, f)).read()):
            name, cmd = unquote(m.group(1)), unquote(m.group(3))
            if name.startswith("${"):  # the gtest template lines, not tests
                continue
            tests += 1
            if os.path.realpath(cmd) != wrapper and os.path.basename(cmd) != "cmake":
                bad.append(f"{name}: {cmd}")
print(f"{tests} tests, {len(bad)} not under {wrapper}")
for b in bad:
    print("FAIL: " + b)
sys.exit(1 if bad or tests < 50 else 0)
