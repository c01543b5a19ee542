#!/usr/bin/env python3
"""Compares two summary.json files: the same status and case hash, and every number the same
(timings, thread counts and the run's own bookkeeping excepted). Usage: same_numbers.py A B"""
import json
import re
import sys


# Wall-clock measures of the run itself (time_<section>_s, *_wall_s, assembly/solve times,
# step rates) and its peak memory, which differ between any two runs.
WALL_CLOCK = re.compile(r"^time_.*_s$|(^|_)wall(_|$)|^(assembly|solve)_time_s$|steps_per_s$|"
                        r"^peak_memory")


def is_timing(key):
    return key == "threads" or WALL_CLOCK.search(key) is not None


def main(a_path, b_path):
    with open(a_path) as f:
        a = json.load(f)
    with open(b_path) as f:
        b = json.load(f)
    bad = []
    for key in ("status", "case_hash"):
        if a.get(key) != b.get(key):
            bad.append(f"{key}: {a.get(key)!r} != {b.get(key)!r}")
    for key, va in a.items():
        if is_timing(key) or isinstance(va, bool) or not isinstance(va, (int, float)):
            continue
        if key not in b:
            bad.append(f"{key}: missing in {b_path}")
        elif b[key] != va:
            bad.append(f"{key}: {va!r} != {b[key]!r}")
    for line in bad:
        print(f"resolved case differs: {line}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
