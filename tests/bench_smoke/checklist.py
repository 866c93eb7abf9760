"""The bench tests' check list (tests/bench_smoke/test_*.py): bench/ on the import path, check()
prints each check as ok or FAIL, finish() prints the verdict ctest matches ("all checks passed")
and exits 1 if any check failed."""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "bench"))

failures = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what)
    if not condition:
        failures.append(what)


def finish(name):
    if failures:
        sys.exit("%s: %d check(s) failed" % (name, len(failures)))
    print("%s: all checks passed" % name)
