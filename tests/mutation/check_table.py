#!/usr/bin/env python3
"""Checks the mutation table tests/mutation/mutations.txt against the tree (the ctest
mutation_table, a second or two): every mutation's file exists, its sed expression changes
at most one line of it (a line may be added after it) (so the mutation still applies where the code moved), and every listed
test exists: its executable's --gtest_list_tests names at least one test its filter selects.

Usage: check_table.py --source DIR --build DIR [--table FILE]
Exit 0 when every entry is current, 1 otherwise (each problem named on stderr).
"""

import argparse
import difflib
import fnmatch
import os
import subprocess
import sys

SEPARATOR = " | "
SETS = {"short", "full"}


def read_table(path):
    """The table's entries as (line number, name, sets, file, expression, tests)."""
    entries = []
    with open(path, encoding="utf-8") as table:
        for number, line in enumerate(table, start=1):
            line = line.rstrip("\n")
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            fields = line.split(SEPARATOR)
            if len(fields) != 5:
                raise ValueError(f"{path}:{number}: {len(fields)} fields, expected 5")
            name, sets, file, expression, tests = (field.strip() for field in fields)
            entries.append((number, name, sets, file, expression, tests.split()))
    return entries


def listed_tests(executable):
    """The full names Suite.Test of an executable's tests (gtest --gtest_list_tests)."""
    output = subprocess.run([executable, "--gtest_list_tests"], check=True, capture_output=True,
                            text=True, timeout=60).stdout
    names = []
    suite = ""
    for line in output.splitlines():
        if not line.strip():
            continue
        text = line.split("#")[0].rstrip()
        if not line.startswith(" "):
            suite = text.strip()
        else:
            names.append(suite + text.strip())
    return names


def selected(names, gtest_filter):
    """The names a gtest filter selects (positive patterns, then '-' negative ones)."""
    positive, _, negative = gtest_filter.partition("-")
    include = [p for p in positive.split(":") if p] or ["*"]
    exclude = [p for p in negative.split(":") if p]
    return [n for n in names if any(fnmatch.fnmatchcase(n, p) for p in include)
            and not any(fnmatch.fnmatchcase(n, p) for p in exclude)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--source", required=True)
    parser.add_argument("--build", required=True)
    parser.add_argument("--table")
    args = parser.parse_args()
    table = args.table or os.path.join(args.source, "tests", "mutation", "mutations.txt")
    problems = []
    try:
        entries = read_table(table)
    except ValueError as error:
        print(f"mutation table: {error}", file=sys.stderr)
        return 1
    names_seen = set()
    lists = {}
    for number, name, sets, file, expression, tests in entries:
        where = f"{table}:{number} ({name})"
        if name in names_seen:
            problems.append(f"{where}: the name is used twice")
        names_seen.add(name)
        if not set(sets.split(",")) <= SETS:
            problems.append(f"{where}: sets '{sets}' must be a list of {sorted(SETS)}")
        if not tests:
            problems.append(f"{where}: no test listed")
        path = os.path.join(args.source, file)
        if not os.path.isfile(path):
            problems.append(f"{where}: {file} does not exist")
        else:
            with open(path, encoding="utf-8") as source:
                original = source.read().splitlines()
            mutated = subprocess.run(["sed", "-e", expression, path], check=True,
                                     capture_output=True, text=True).stdout.splitlines()
            changed = [line for line in difflib.ndiff(original, mutated) if line.startswith("- ")]
            if mutated == original:
                problems.append(f"{where}: the sed expression no longer changes {file} "
                                "(the pattern is gone: update the mutation with the code)")
            elif len(changed) > 1:
                problems.append(f"{where}: the sed expression changes {len(changed)} lines of "
                                f"{file}, not one")
        for test in tests:
            executable, _, gtest_filter = test.partition(":")
            binary = os.path.join(args.build, "tests", executable)
            if not gtest_filter:
                problems.append(f"{where}: '{test}' has no gtest filter (executable:filter)")
                continue
            if executable not in lists:
                if not os.path.isfile(binary):
                    lists[executable] = None
                else:
                    lists[executable] = listed_tests(binary)
            if lists[executable] is None:
                problems.append(f"{where}: the test executable {executable} does not exist "
                                f"(no {binary})")
            elif not selected(lists[executable], gtest_filter):
                problems.append(f"{where}: {executable} has no test matching '{gtest_filter}'")
    for problem in problems:
        print(f"mutation table: {problem}", file=sys.stderr)
    short = sum(1 for entry in entries if "short" in entry[2].split(","))
    print(f"mutation table: {len(entries)} mutations ({short} in the short set), "
          f"{len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
