#!/usr/bin/python3
"""Every module that a tracked *.py imports is installed by scripts/install-deps.sh.

usage: python_imports_test.py SOURCE_DIR

For each import statement (top level or inside a function) of every *.py that `git ls-files`
lists, the imported top-level module must be
  * of the standard library (sys.stdlib_module_names), or
  * a file or package of the repository (relative imports included), or
  * importable by this interpreter (Debian's /usr/bin/python3) from a file that `dpkg -S` assigns
    to a package that `scripts/install-deps.sh --list` names, or that such a package depends on
    directly (python3-h5py is the metapackage of python3-h5py-serial, which holds h5py/).
A module installed by hand (pip, a virtualenv, a copied folder) is not owned by a Debian package
and fails, as does a package that is installed but missing from install-deps.sh. Exit 1 with one
line per offending import, 0 with a line per module otherwise.
"""
import ast
import importlib.util
import os
import re
import subprocess
import sys


def tracked_python_files(root):
    out = subprocess.run(["git", "-C", root, "ls-files", "-z", "--", "*.py"],
                         capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"python_imports_test: git ls-files failed in {root}: {out.stderr.strip()} "
                 "(the test needs a git clone)")
    return [p for p in out.stdout.split("\0") if p]


def repo_module_names(files):
    """The names an import of a repository file may use: each file's stem and each folder."""
    names = set()
    for p in files:
        parts = p.split("/")
        names.add(os.path.splitext(parts[-1])[0])
        names.update(parts[:-1])
    return names


def imports_of(path):
    """(line, top-level module name) of every absolute import in the file."""
    with open(path, "rb") as f:
        tree = ast.parse(f.read(), filename=path)
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(node.lineno, a.name.split(".")[0]) for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            found.append((node.lineno, node.module.split(".")[0]))
    return found


def listed_packages(root):
    out = subprocess.run(["bash", os.path.join(root, "scripts", "install-deps.sh"), "--list"],
                         capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"python_imports_test: scripts/install-deps.sh --list failed: {out.stderr}")
    return {ln.strip() for ln in out.stdout.splitlines() if ln.strip()}


def direct_dependencies(pkg):
    out = subprocess.run(["dpkg-query", "-W", "-f=${Depends}, ${Pre-Depends}", pkg],
                         capture_output=True, text=True)
    if out.returncode != 0:
        return set()
    deps = set()
    for alt in re.split(r"[,|]", out.stdout):
        name = re.sub(r"\(.*?\)", "", alt).strip().split(":")[0]
        if name:
            deps.add(name)
    return deps


def owner_packages(path):
    """The Debian packages that own `path` (dpkg -S), empty if none does."""
    out = subprocess.run(["dpkg", "-S", path], capture_output=True, text=True)
    if out.returncode != 0:
        return set()
    owners = set()
    for line in out.stdout.splitlines():
        pkgs, _, _ = line.partition(": ")
        owners.update(p.strip().split(":")[0] for p in pkgs.split(","))
    return owners


def module_origin(name):
    """The file or folder the interpreter imports `name` from; 'built-in' / 'frozen'; None."""
    try:
        spec = importlib.util.find_spec(name)
    except (ImportError, ValueError):
        return None
    if spec is None:
        return None
    if spec.origin and spec.origin not in ("namespace",):
        return os.path.realpath(spec.origin) if os.path.sep in spec.origin else spec.origin
    locs = list(spec.submodule_search_locations or [])
    return os.path.realpath(locs[0]) if locs else None


def check_module(name, allowed):
    """None if `name` is provided by an allowed package, else the reason it is not."""
    origin = module_origin(name)
    if origin is None:
        return f"{name} is not importable by {sys.executable}"
    if origin in ("built-in", "frozen"):
        return None
    owners = owner_packages(origin)
    if not owners:
        return (f"{name} ({origin}) belongs to no Debian package (installed by hand?); use a "
                "python3-* package and list it in scripts/install-deps.sh")
    if owners & allowed:
        return None
    return (f"{name} ({origin}) comes from {', '.join(sorted(owners))}, which "
            "scripts/install-deps.sh does not install (add it to its package list)")


def main(argv):
    if len(argv) != 2:
        sys.exit("usage: python_imports_test.py SOURCE_DIR")
    root = os.path.realpath(argv[1])
    files = tracked_python_files(root)
    local = repo_module_names(files)
    listed = listed_packages(root)
    allowed = set(listed)
    for p in listed:
        allowed |= direct_dependencies(p)
    uses = {}
    for rel in files:
        for line, name in imports_of(os.path.join(root, rel)):
            if name in sys.stdlib_module_names or name in local:
                continue
            uses.setdefault(name, []).append(f"{rel}:{line}")
    failures = 0
    for name in sorted(uses):
        why = check_module(name, allowed)
        where = ", ".join(uses[name])
        if why:
            failures += 1
            print(f"FAIL {where}: {why}")
        else:
            print(f"ok   {name}: {', '.join(sorted(owner_packages(module_origin(name)) or {'built-in'}))}"
                  f" ({where})")
    print(f"{len(files)} tracked *.py files, {len(uses)} non-standard modules, {failures} not "
          "installed by scripts/install-deps.sh")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
