#!/usr/bin/python3
"""No tracked file outside bench/ reaches outside the clone.

usage: no_outside_paths_test.py SOURCE_DIR

Fails (exit 1, one line per hit: file:line and the text) when a tracked file outside bench/ names
  * the folder beside the clone (a "shared" directory one or more levels up), or
  * an absolute path into a user's, a scratch or a temporary area (home, work, scratch, tmp, mnt,
    data, srv, media, root, Users at the start of an absolute path).
Cases, tests, scripts, sources and docs must use paths inside the repository (relative to the
case file, FOCUSJET_SOURCE_DIR / FOCUSJET_BINARY_DIR, mktemp, runs/). The optional LIGGGHTS
baseline packings are given to the benchmark and to the `anchor` tests by FOCUSJET_DEM_BASELINE
or an argument, never by a path written into a file. bench/ is exempt: its side-by-side scripts
take the baseline as an argument whose example value may name a path.
"""
import os
import re
import subprocess
import sys

UP = r"\.\./"
PATTERNS = (
    ("a folder beside the clone", re.compile(r"(?:" + UP + r")+shared\b")),
    ("an absolute path outside the repository",
     re.compile(r"(?<![\w.~$}/-])/(?:home|work|scratch|tmp|mnt|data|srv|media|root|Users)/")),
)


def tracked_files(root):
    out = subprocess.run(["git", "-C", root, "ls-files", "-z"], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"no_outside_paths_test: git ls-files failed in {root}: {out.stderr.strip()} "
                 "(the test needs a git clone)")
    return [p for p in out.stdout.split("\0") if p and not p.startswith("bench/")]


def hits_in(path):
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        return [(0, f"unreadable ({e.strerror})", "")]
    if b"\0" in data[:8192]:
        return []  # binary (compressed packings, images)
    found = []
    for n, line in enumerate(data.decode("utf-8", "replace").splitlines(), 1):
        for what, rx in PATTERNS:
            if rx.search(line):
                found.append((n, what, line.strip()))
    return found


def main(argv):
    if len(argv) != 2:
        sys.exit("usage: no_outside_paths_test.py SOURCE_DIR")
    root = os.path.realpath(argv[1])
    files = tracked_files(root)
    bad = 0
    for rel in files:
        for n, what, text in hits_in(os.path.join(root, rel)):
            bad += 1
            print(f"FAIL {rel}:{n}: names {what}: {text[:160]}")
    print(f"{len(files)} tracked files outside bench/, {bad} lines reaching outside the clone")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
