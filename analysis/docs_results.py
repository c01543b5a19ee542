#!/usr/bin/python3
"""Regenerate the parts of docs/ that change with the code, from the program and its runs.

Nothing in docs/results/ or in the key tables of docs/*.md is written by hand: each is the
output of one of these commands, and each generated file names the command that wrote it.

  python3 analysis/docs_results.py keys BUILD_DIR [--check]
      every row of the key tables of docs/*.md (under `| key | allowed | default | ... |`)
      rewritten from `BUILD_DIR/focusjet keys`, and docs/keys.md (every key of the program)
      written from it; --check changes nothing and exits 1 listing the stale rows and files.
      A row naming a key the program no longer has is an error in both modes.
  python3 analysis/docs_results.py main RUN_DIR [-o docs/results/main_job.md]
      the main job's results (`bash scripts/main.sh`, RUN_DIR = runs/main): the matched-window
      table, the DEM time-step error, the claims table of RUN_DIR/report.md, and the study's run
      time by medium from RUN_DIR/study/comparison_timing.csv.
  python3 analysis/docs_results.py table NAME TITLE COMMAND... [-o docs/results/NAME.md]
      runs COMMAND (a table script: liquid/cavitation/tube_impact_table.py, ...) and writes its
      standard output under a header naming the command, as docs/results/NAME.md.

Exit status: 0 done, 1 stale (--check), 2 bad input (a missing run directory or file, an
unknown key in docs).
"""
import csv
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOCS = os.path.join(ROOT, "docs")
RESULTS = os.path.join(DOCS, "results")
KEY_ROW = re.compile(r"^\| `([a-z_][a-z0-9_]*(?:\.[a-z_][a-z0-9_\[\]]*)+)` \|")
KEY_HEADER = re.compile(r"^\| key \| allowed \| default \| (meaning|description) \|$")


def fail(message):
    print("error: " + message, file=sys.stderr)
    sys.exit(2)


def program_keys(build_dir):
    """The output of `focusjet keys`: the Markdown table of every case key."""
    exe = os.path.join(build_dir, "focusjet")
    if not os.access(exe, os.X_OK):
        fail("%s: no focusjet executable (build first: cmake --build --preset ci)" % exe)
    return subprocess.run([exe, "keys"], check=True, capture_output=True, text=True).stdout


def key_rows(table):
    """(header line, {key: row}) of a `focusjet keys` table."""
    lines = table.splitlines()
    rows = {}
    for line in lines[2:]:
        m = KEY_ROW.match(line)
        if m:
            rows[m.group(1)] = line
    return lines[0], rows


def key_reference(table):
    """docs/keys.md: every key, grouped by its section."""
    lines = table.splitlines()
    out = ["# Case keys", "",
           "Every key of every run kind, with its allowed range, default and meaning. Written by",
           "`python3 analysis/docs_results.py keys BUILD_DIR` from `focusjet keys`; do not edit by",
           "hand. The model documents (docs/*.md) repeat the rows of their own keys."]
    current = None
    for line in lines[2:]:
        m = KEY_ROW.match(line)
        if not m:
            continue
        sect = m.group(1).split(".")[0]
        if sect != current:
            out += ["", "## [%s]" % sect, "", lines[0], lines[1]]
            current = sect
        out.append(line)
    return "\n".join(out) + "\n"


def regenerate_key_rows(text, header, rows, where):
    """Returns (new text, stale row descriptions). Only the rows of key tables (under the header
    `| key | allowed | default | ... |`) are rewritten; an unknown key there is fatal."""
    out, stale, in_table = [], [], False
    for n, line in enumerate(text.split("\n"), start=1):
        new = line
        if KEY_HEADER.match(line):
            new, in_table = header, True
        elif not line.startswith("|"):
            in_table = False
        elif in_table:
            m = KEY_ROW.match(line)
            if m:
                key = m.group(1)
                if key not in rows:
                    fail("%s:%d: key '%s' is not a key of the program (focusjet keys); remove or "
                         "rename the row" % (where, n, key))
                new = rows[key]
        if new != line:
            stale.append("%s:%d: %s" % (where, n, line[:60]))
        out.append(new)
    return "\n".join(out), stale


def cmd_keys(args):
    if not args or args[0].startswith("-"):
        fail("keys: give the build directory (e.g. build)")
    check = "--check" in args[1:]
    table = program_keys(args[0])
    header, rows = key_rows(table)
    reference_path = os.path.join(DOCS, "keys.md")
    all_stale = []
    reference = key_reference(table)
    current = open(reference_path).read() if os.path.isfile(reference_path) else ""
    if current != reference:
        all_stale.append("docs/keys.md")
        if not check:
            write(reference_path, reference)
    for name in sorted(os.listdir(DOCS)):
        path = os.path.join(DOCS, name)
        if not name.endswith(".md") or name == "keys.md" or not os.path.isfile(path):
            continue
        with open(path) as f:
            text = f.read()
        new, stale = regenerate_key_rows(text, header, rows, "docs/" + name)
        all_stale += stale
        if stale and not check:
            with open(path, "w") as f:
                f.write(new)
    if check and all_stale:
        print("stale key rows (python3 analysis/docs_results.py keys BUILD_DIR rewrites them):")
        print("\n".join(all_stale))
        return 1
    print("%d stale entries%s" % (len(all_stale), "" if check else ", rewritten"))
    return 0


def section(text, heading, path):
    """The body of the '## heading' section of a Markdown text, up to the next '## '."""
    m = re.search(r"^## %s\n(.*?)(?=^## |\Z)" % re.escape(heading), text, re.S | re.M)
    if not m:
        fail("%s: no section '## %s' (a report.md of focusjet figures?)" % (path, heading))
    return m.group(1).strip()


def run_time_by_medium(timing_csv):
    """Summed wall time [s] and run count per medium of a study's comparison_timing.csv."""
    sums = {}
    with open(timing_csv) as f:
        for row in csv.DictReader(f):
            total, count = sums.get(row["medium"], (0.0, 0))
            sums[row["medium"]] = (total + float(row["wall_time_s"]), count + 1)
    return sums


def study_provenance(report):
    m = re.search(r"focusjet ([0-9.]+), git sha `([0-9a-f]+)`", report)
    return ("focusjet %s, git sha `%s`" % m.groups()) if m else "focusjet (version not recorded)"


def cmd_main(args):
    if not args:
        fail("main: give the main job's run directory (runs/main)")
    run_dir, out = args[0], option(args[1:], "-o", os.path.join(RESULTS, "main_job.md"))
    report_path = os.path.join(run_dir, "report.md")
    timing_path = os.path.join(run_dir, "study", "comparison_timing.csv")
    for p in (report_path, timing_path):
        if not os.path.isfile(p):
            fail("%s: missing (run `bash scripts/main.sh` first)" % p)
    with open(report_path) as f:
        report = f.read()
    matched = section(report, "V_jet/U0 over the matched window", report_path)
    claims = section(report, "The paper's claims", report_path)
    lines = ["# Main job results", "",
             "Written by `python3 analysis/docs_results.py main %s` from the run directory of "
             "`bash scripts/main.sh` (%s); do not edit by hand." % (run_dir, study_provenance(report)),
             "", "## V_jet/U0 over the matched window", "", matched, "",
             "## The paper's claims", "", claims, "",
             "## Run time of the study's runs", "",
             "Summed wall time of the runs as the study recorded them (a reused run shows the time of "
             "its check, not of its first run).", "",
             "| medium | runs | wall time [s] |", "|---|---|---|"]
    for medium, (total, count) in sorted(run_time_by_medium(timing_path).items()):
        lines.append("| %s | %d | %.1f |" % (medium, count, total))
    write(out, "\n".join(lines) + "\n")
    return 0


def cmd_table(args):
    if len(args) < 3:
        fail("table: give NAME TITLE COMMAND...")
    name, title, rest = args[0], args[1], args[2:]
    out = os.path.join(RESULTS, name + ".md")
    if "-o" in rest:
        i = rest.index("-o")
        out, rest = rest[i + 1], rest[:i] + rest[i + 2:]
    shown = " ".join(rest)
    proc = subprocess.run(rest, cwd=ROOT, capture_output=True, text=True)
    if proc.returncode != 0:
        fail("table %s: `%s` exited %d:\n%s" % (name, shown, proc.returncode, proc.stderr))
    text = "# %s\n\nWritten by `python3 analysis/docs_results.py table %s '%s' %s`; do not edit " \
           "by hand.\n\n%s\n" % (title, name, title, shown, proc.stdout.strip())
    write(out, text)
    return 0


def option(args, flag, default):
    if flag in args:
        i = args.index(flag)
        if i + 1 >= len(args):
            fail("%s needs a value" % flag)
        return args[i + 1]
    return default


def write(path, text):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)
    print("wrote " + path)


def main(argv):
    commands = {"keys": cmd_keys, "main": cmd_main, "table": cmd_table}
    if len(argv) < 2 or argv[1] not in commands:
        print(__doc__)
        return 2
    return commands[argv[1]](argv[2:])


if __name__ == "__main__":
    sys.exit(main(sys.argv))
