#!/usr/bin/env python3
"""clang-tidy over our translation units, checked in groups.

    scripts/tidy.py BUILD SOURCE_ROOT JOBS

clang-tidy spends most of its time parsing the DOLFINx, PETSc, Basix and
xtensor headers a unit includes and matching its checks against them, once
per unit. So the units of BUILD/compile_commands.json under SOURCE_ROOT/cpp
and SOURCE_ROOT/meshing that are compiled with the same flags (one CMake
target) are checked as one: BUILD/tidy/group_N.cpp includes them all, and
our sources are reached through .clang-tidy's HeaderFilterRegex, as our
headers always were. Every check runs on every line as before. A group whose
units do not compile together (two files with the same internal name) is
checked file by file instead, and the log says so.

Prints clang-tidy's findings; exits 1 if there were any (.clang-tidy makes
them errors), 0 otherwise.
"""
import concurrent.futures
import json
import os
import re
import shlex
import subprocess
import sys


def compile_args(entry):
    """The compiler command of a database entry without its -c/-o/source."""
    if "arguments" in entry:
        args = list(entry["arguments"])
    else:
        args = shlex.split(entry["command"])
    flags, skip = [], False
    for a in args:
        if skip:
            skip = False
        elif a == "-o":
            skip = True
        elif a != "-c" and os.path.normpath(
            os.path.join(entry["directory"], a)
        ) != os.path.normpath(entry["file"]):
            flags.append(a)
    return flags


def groups_of(database, root):
    """Our units keyed by (directory, flags), each list sorted."""
    ours = re.compile(re.escape(root) + r"/(cpp|meshing)/.*\.cpp$")
    groups = {}
    for entry in database:
        path = os.path.normpath(entry["file"])
        if ours.match(path):
            key = (entry["directory"], tuple(compile_args(entry)))
            groups.setdefault(key, set()).add(path)
    return {key: sorted(files) for key, files in sorted(groups.items())}


def write_group(tidy_dir, n, files):
    path = os.path.join(tidy_dir, "group_%d.cpp" % n)
    with open(path, "w") as f:
        f.write("// Written by scripts/tidy.py: these units checked as one.\n")
        for file in files:
            f.write('#include "%s" // NOLINT(bugprone-suspicious-include)\n' % file)
    return path


def clang_tidy(config, source, flags, directory):
    """clang-tidy's output for one source and its exit status."""
    command = ["clang-tidy", "--quiet", "--config-file=" + config, source, "--"]
    command += flags[1:]  # the compiler's arguments, not the compiler
    run = subprocess.run(
        command, cwd=directory, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
        text=True)
    noise = re.compile(r"^\d+ warnings?( and \d+ errors?)? generated\.$")
    out = "\n".join(l for l in run.stdout.splitlines() if not noise.match(l))
    return out, run.returncode


def check_group(config, tidy_dir, n, key, files):
    directory, flags = key[0], list(key[1])
    unity = write_group(tidy_dir, n, files)
    out, status = clang_tidy(config, unity, flags, directory)
    if "[clang-diagnostic-error]" not in out:
        return out, status
    # The units do not compile as one: check them one at a time.
    note = ("anxfsi: tidy: the %d units of group %d do not compile together "
            "(see below); checking them one by one\n" % (len(files), n))
    outs, worst = [note + out], 0
    for file in files:
        o, s = clang_tidy(config, file, flags, directory)
        outs.append(o)
        worst = max(worst, s)
    return "\n".join(o for o in outs if o), worst


def main():
    build, root, jobs = sys.argv[1], os.path.normpath(sys.argv[2]), int(sys.argv[3])
    with open(os.path.join(build, "compile_commands.json")) as f:
        groups = groups_of(json.load(f), root)
    config = os.path.join(root, ".clang-tidy")
    tidy_dir = os.path.join(build, "tidy")
    os.makedirs(tidy_dir, exist_ok=True)
    units = sum(len(files) for files in groups.values())
    print("anxfsi: tidy: %d units in %d groups" % (units, len(groups)), flush=True)
    status = 0
    # The biggest groups first, so the last one to finish is small.
    order = sorted(enumerate(groups.items()), key=lambda g: -len(g[1][1]))
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = [pool.submit(check_group, config, tidy_dir, n, key, files)
                   for n, (key, files) in order]
        for future in futures:
            out, s = future.result()
            if out:
                print(out, flush=True)
            status = status or (s != 0)
    return 1 if status else 0


if __name__ == "__main__":
    sys.exit(main())
