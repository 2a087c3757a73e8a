"""Shared by the Python test scripts: expect() records a failed check (printing what failed) and finish()
prints "ok" or "FAILED" and exits with the matching status, so every check of a script runs and reports."""
import sys

_failed = []


def expect(cond, what):
    if not cond:
        _failed.append(what)
        print("FAIL:", what)


def finish():
    print("ok" if not _failed else "FAILED")
    sys.exit(0 if not _failed else 1)
