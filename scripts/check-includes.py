#!/usr/bin/python3
"""Checks the include directions between hitch's parts (docs/architecture.md, "Include rules").

Every `#include "part/..."` in a C++ file of the repository is checked against the table
RULES below; a forbidden include is reported as `file:line: includes "x": reason` and the
script exits 1. Includes without a folder (`"operator_command.h"`, generated from
schemas/*.idl) and angle-bracket includes are not parts of hitch and are not checked.

The same rules hold for linking: every hitch library a target of a CMakeLists.txt links
(`DEPS` of hitch_add_library, hitch_add_test and hitch_add_fuzz_target, and
target_link_libraries) must live in a folder that the target's own code may include; a
forbidden link is reported as `CMakeLists.txt:line: target links dep (folder): reason`.
Dependencies that are not hitch's libraries (Eigen3::Eigen, yaml-cpp, ...) are not checked.

Usage: scripts/check-includes.py [REPO_ROOT]
"""
import os
import pathlib
import re
import sys

# The part a path belongs to: the longest matching prefix wins.
PARTS = [
    "contracts/",
    "framework/",
    "components/",
    "supervisor/standby/",
    "supervisor/",
    "hil/",
    "app/",
    "tools/",
    "tests/",
    "bench/",
]

# What each part's own code may include (prefixes). A part's tests (files under a `test/` or
# `fuzz/` folder) may also include its TEST_EXTRAS.
RULES = {
    "contracts/": ["contracts/"],
    "framework/": ["framework/"],
    # The supervisor depends on the shared contracts (its own published types among them,
    # contracts/supervisor/) and the framework only: never on what it supervises.
    "supervisor/": ["contracts/", "framework/", "supervisor/"],
    # The standby process runs beside the graph on its own CAN channel and DDS participant: it
    # needs the vehicle's CAN receivers and the operator command check as well as the supervisor.
    "supervisor/standby/": ["contracts/", "framework/", "supervisor/",
                            "components/can_bus/", "components/operator/"],
    "components/": ["contracts/", "framework/", "components/", "supervisor/"],
    # The HIL sees the vehicle only as a vehicle: through the contracts (the DBC, the path, the
    # supervisor's published output and events, the shared enums), the framework and its own
    # code; it includes no vehicle component, so a bug in one shows up against the HIL.
    "hil/": ["contracts/", "framework/", "hil/"],
    # The composition layer wires everything but the CLI; it reaches the HIL only in its tests
    # (the emulated devices are their fixture) and in app/hil_run/, the process that steps the
    # HIL and the vehicle graph in lockstep.
    "app/": ["contracts/", "framework/", "components/", "supervisor/", "app/"],
    "tools/": None,  # anything
    "tests/": None,  # cross-part tests and their support
    "bench/": None,
}
SUBTREE_RULES = {
    "app/hil_run/": ["contracts/", "framework/", "components/", "supervisor/", "app/", "hil/"],
}
# What a part's tests may include beyond the part's own rule.
TEST_EXTRAS = {
    "contracts/": ["tests/support/"],
    "framework/": ["tests/support/"],
    "supervisor/": ["tests/support/"],
    "supervisor/standby/": ["tests/support/"],
    # The emulated devices stand in for the vehicle's hardware in a driver's tests.
    "components/": ["tests/support/", "hil/pxi/"],
    # The emulated devices are cross-checked against the vehicle's drivers.
    "hil/": ["tests/support/", "components/"],
    "app/": ["tests/support/", "hil/"],
}

# Exceptions to the rules, as (including file, included prefix), each with its reason. Empty:
# every part follows its rule. An entry that matches no include is reported, so it cannot
# outlive its reason.
ALLOWED = []

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
SOURCES = (".cpp", ".hpp", ".h", ".cc", ".hpp.in", ".inc")


def part_of(path, table):
    best = None
    for prefix in table:
        if path.startswith(prefix) and (best is None or len(prefix) > len(best)):
            best = prefix
    return best


def is_test(path):
    return "/test/" in path or "/fuzz/" in path


def allowed_prefixes(path):
    part = part_of(path, PARTS)
    if part is None:
        return None
    subtree = part_of(path, SUBTREE_RULES)
    rule = SUBTREE_RULES[subtree] if subtree else RULES[part]
    if rule is None:
        return None
    return rule + (TEST_EXTRAS[part] if is_test(path) else [])


def tree(root):
    """(folder, file names) of the tree, leaving out build, hidden and npm folders."""
    for folder, children, files in os.walk(root):
        children[:] = sorted(c for c in children
                             if not c.startswith((".", "build")) and c != "node_modules")
        yield pathlib.Path(folder), sorted(files)


def sources(root):
    """The C++ files of the tree."""
    for folder, files in tree(root):
        for name in files:
            if name.endswith(SOURCES):
                yield folder / name


def check(root):
    errors = []
    used = set()
    for file in sources(root):
        rel = file.relative_to(root).as_posix()
        allowed = allowed_prefixes(rel)
        if allowed is None:
            continue
        for number, line in enumerate(file.read_text(errors="replace").splitlines(), 1):
            match = INCLUDE.match(line)
            if not match:
                continue
            target = match.group(1)
            target_part = part_of(target, PARTS)
            if target_part is None or any(target.startswith(p) for p in allowed):
                continue
            exception = next((entry for entry in ALLOWED
                              if entry[0] == rel and target.startswith(entry[1])), None)
            if exception:
                used.add(exception)
                continue
            errors.append(f'{rel}:{number}: includes "{target}": {part_of(rel, PARTS)} may '
                          f'include only {", ".join(allowed)}')
    stale = [entry for entry in ALLOWED if entry not in used]
    return errors, stale


CMAKE_CALL = re.compile(r"\b(hitch_add_library|hitch_add_test|hitch_add_fuzz_target|add_library|"
                        r"add_executable|target_link_libraries)\s*\(")
CMAKE_KEYWORDS = {"SOURCES", "DEPS", "AGGREGATE", "HEADER_ONLY", "LABELS", "TIMEOUT", "CORPUS",
                  "PUBLIC", "PRIVATE", "INTERFACE", "STATIC", "SHARED", "OBJECT"}


def cmake_calls(root):
    """(CMakeLists path, line, command, arguments) of the target-defining and linking calls."""
    for folder, files in tree(root):
        if "CMakeLists.txt" not in files:
            continue
        file = folder / "CMakeLists.txt"
        text = "\n".join(line.split("#", 1)[0] for line in file.read_text(errors="replace").splitlines())
        for match in CMAKE_CALL.finditer(text):
            end = text.find(")", match.end())
            if end < 0:
                continue
            line = text.count("\n", 0, match.start()) + 1
            yield file, line, match.group(1), text[match.end():end].split()


def check_links(root):
    """Links between hitch's targets that the include rules forbid."""
    folder_of = {}   # library -> folder it is declared in, relative, with a trailing slash
    path_of = {}     # target -> a path of its code the rules apply to
    links = []       # (CMakeLists, line, target, dependency)
    for file, line, command, args in cmake_calls(root):
        if not args:
            continue
        folder = file.parent.relative_to(root).as_posix()
        folder = "" if folder == "." else folder + "/"
        name, rest = args[0], args[1:]
        if command == "target_link_libraries":
            deps = [a for a in rest if a not in CMAKE_KEYWORDS]
        else:
            section, sources, deps = None, [], []
            for a in rest:
                if a in CMAKE_KEYWORDS:
                    section = a
                elif section == "DEPS":
                    deps.append(a)
                elif section == "SOURCES" or command in ("add_library", "add_executable"):
                    sources.append(a)
            # A target's code is where its first source is (tests/'s support library is
            # tests/support/); a header-only library's is its folder.
            path = folder + (sources[0] if sources else "library.hpp")
            if command in ("hitch_add_library", "add_library"):
                folder_of[name] = path.rsplit("/", 1)[0] + "/" if "/" in path else ""
            path_of.setdefault(name, path)
        links += [(file, line, name, dep) for dep in deps]
    errors = []
    for file, line, target, dep in links:
        if dep not in folder_of or target not in path_of:
            continue
        allowed = allowed_prefixes(path_of[target])
        dep_folder = folder_of[dep]
        if allowed is None or part_of(dep_folder, PARTS) is None:
            continue
        if any(dep_folder.startswith(p) for p in allowed):
            continue
        rel = file.relative_to(root).as_posix()
        errors.append(f"{rel}:{line}: {target} links {dep} ({dep_folder}): "
                      f"{part_of(path_of[target], PARTS)} may include only {', '.join(allowed)}")
    return errors


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).parent.parent)
    errors, stale = check(root.resolve())
    errors += check_links(root.resolve())
    for entry in stale:
        print(f"check-includes: warning: allow-list entry {entry} matches no include: remove it",
              file=sys.stderr)
    for error in errors:
        print(error, file=sys.stderr)
    if errors:
        print(f"check-includes: {len(errors)} forbidden include(s) or link(s)", file=sys.stderr)
        return 1
    print("check-includes: every include and every link follows the rules of docs/architecture.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
