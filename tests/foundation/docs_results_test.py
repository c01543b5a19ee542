#!/usr/bin/python3
"""analysis/docs_results.py: the generator of docs/results/*.md and of the key tables.

usage: docs_results_test.py SOURCE_DIR

Checks, on a fixture run directory in a temporary folder:
  * `main` copies the matched-window and claims sections of report.md and sums the study's run
    time by medium (numbers checked), under a header that names the command and the git sha;
  * `main` on a run directory without report.md exits 2 naming the file, and writes nothing;
  * the key-table rewriter replaces a stale row of a key table, leaves rows outside key tables
    alone, and refuses a row that names a key the program does not have.
"""
import os
import subprocess
import sys
import tempfile

SRC = sys.argv[1]
SCRIPT = os.path.join(SRC, "analysis", "docs_results.py")
sys.path.insert(0, os.path.join(SRC, "analysis"))
import docs_results  # noqa: E402

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


REPORT = """# focusjet figures (quick)

Study: `x`; focusjet 0.1.0, git sha `abc123def456`; study wall time 0.2 s.

## V_jet/U0 over the matched window

| L_G [mm] | liquid H = 30 mm |
|---|---|
| 25 | 1.984 |

## The paper's claims

| claim | focusjet | verdict |
|---|---|---|
| liquid alpha ~ 1.95 | 1.984 | pass |
"""
TIMING = """run,medium,status,wall_time_s,threads
a,liquid,ok,1.5,1
b,liquid,ok,2.25,1
c,granular,ok,10,1
"""

with tempfile.TemporaryDirectory() as d:
    run = os.path.join(d, "run")
    os.makedirs(os.path.join(run, "study"))
    with open(os.path.join(run, "report.md"), "w") as f:
        f.write(REPORT)
    with open(os.path.join(run, "study", "comparison_timing.csv"), "w") as f:
        f.write(TIMING)
    out = os.path.join(d, "main_job.md")
    p = subprocess.run(["/usr/bin/python3", SCRIPT, "main", run, "-o", out], capture_output=True,
                       text=True)
    check(p.returncode == 0, "main: exit %d: %s" % (p.returncode, p.stderr))
    text = open(out).read() if os.path.isfile(out) else ""
    check("| 25 | 1.984 |" in text, "main: the matched-window table is not copied")
    check("| liquid alpha ~ 1.95 | 1.984 | pass |" in text, "main: the claims table is not copied")
    check("| liquid | 2 | 3.8 |" in text, "main: liquid run time is not 2 runs, 3.8 s:\n" + text)
    check("| granular | 1 | 10.0 |" in text, "main: granular run time is not 1 run, 10.0 s")
    check("docs_results.py main" in text and "abc123def456" in text,
          "main: the header does not name the command and the git sha")

    os.remove(os.path.join(run, "report.md"))
    out2 = os.path.join(d, "other.md")
    p = subprocess.run(["/usr/bin/python3", SCRIPT, "main", run, "-o", out2], capture_output=True,
                       text=True)
    check(p.returncode == 2 and "report.md" in p.stderr and not os.path.exists(out2),
          "main without report.md: exit %d, stderr %r" % (p.returncode, p.stderr))

header = "| key | allowed | default | description |"
rows = {"a.b": "| `a.b` | a number | `1` | new text |"}
doc = "\n".join(["intro", "| key | allowed | default | meaning |", "|---|---|---|---|",
                 "| `a.b` | a number | 1 | old text |", "", "| case | scene |", "|---|---|",
                 "| `a.b` | kept as it is |"])
new, stale = docs_results.regenerate_key_rows(doc, header, rows, "doc.md")
lines = new.split("\n")
check(lines[1] == header and lines[3] == rows["a.b"], "keys: the key table is not rewritten")
check(lines[7] == "| `a.b` | kept as it is |", "keys: a row outside a key table was rewritten")
check(len(stale) == 2, "keys: %d stale rows reported, expected 2 (header and row)" % len(stale))
try:
    docs_results.regenerate_key_rows(doc.replace("`a.b` | a number", "`a.c` | a number"), header,
                                     rows, "doc.md")
    failures.append("keys: a row naming an unknown key was accepted")
except SystemExit as e:
    check(e.code == 2, "keys: unknown key exits %r, expected 2" % e.code)

for f in failures:
    print("FAIL: " + f)
sys.exit(1 if failures else 0)
