#!/usr/bin/python3
"""A strict checker of udev rules files (udev(7) of systemd 252), for the kit's tests.

Debian 12's udev 252 has no `udevadm verify` (it arrived in 253), and `udevadm test` needs a
running udev and a device. This reads each rule as udev's rules parser does: comma-separated
KEY[{attribute}] OPERATOR "value" tokens, continuation lines ending in a backslash, comments
from a leading '#'. It refuses what udev would refuse or silently ignore: unknown keys, an
operator a key does not take, a key that needs an {attribute} without one (or one that takes
none with one), an unquoted or unterminated value, a missing or trailing comma, a rule with no
key. It also refuses unfilled @PLACEHOLDER@s. Exit 0 when every file is clean, 1 naming
file:line: reason for each fault.

Usage: check_udev_rules.py FILE...
"""
import re
import sys

MATCH = {"==", "!="}
ASSIGN = {"=", "+=", "-=", ":="}
# key: (operators it takes, attribute: required / none / optional)
KEYS = {
    "ACTION": (MATCH, "none"), "DEVPATH": (MATCH, "none"), "KERNEL": (MATCH, "none"),
    "SUBSYSTEM": (MATCH, "none"), "DRIVER": (MATCH, "none"), "KERNELS": (MATCH, "none"),
    "SUBSYSTEMS": (MATCH, "none"), "DRIVERS": (MATCH, "none"), "ATTRS": (MATCH, "required"),
    "TAGS": (MATCH, "none"), "TEST": (MATCH, "optional"), "PROGRAM": (MATCH, "none"),
    "RESULT": (MATCH, "none"), "CONST": (MATCH, "required"),
    "NAME": (MATCH | {"=", ":="}, "none"), "SYMLINK": (MATCH | ASSIGN, "none"),
    "ATTR": (MATCH | {"=", ":="}, "required"), "SYSCTL": (MATCH | {"=", ":="}, "required"),
    "ENV": (MATCH | ASSIGN, "required"), "TAG": (MATCH | ASSIGN, "none"),
    "OWNER": ({"=", ":="}, "none"), "GROUP": ({"=", ":="}, "none"), "MODE": ({"=", ":="}, "none"),
    "SECLABEL": ({"=", "+=", ":="}, "required"), "RUN": ({"=", "+=", "-=", ":="}, "optional"),
    "LABEL": ({"="}, "none"), "GOTO": ({"="}, "none"), "IMPORT": (MATCH | {"="}, "required"),
    "OPTIONS": ({"=", "+=", ":="}, "none"),
}
TOKEN = re.compile(r'\s*([A-Z]+)(\{([^}]*)\})?\s*(==|!=|\+=|-=|:=|=)\s*"((?:[^"\\]|\\.)*)"\s*')


def check_rule(text):
    """Faults of one logical rule line, as strings."""
    faults, at, keys = [], 0, 0
    while at < len(text):
        m = TOKEN.match(text, at)
        if not m:
            rest = text[at:].strip()
            return faults + [f"cannot read a KEY OP \"value\" at: {rest[:40]!r}"]
        key, _, attribute, op, value = m.groups()
        keys += 1
        if key not in KEYS:
            faults.append(f"unknown key {key}")
        else:
            ops, attr_rule = KEYS[key]
            if op not in ops:
                faults.append(f"{key} does not take {op}")
            if attr_rule == "required" and not attribute:
                faults.append(f"{key} needs an {{attribute}}")
            if attr_rule == "none" and attribute is not None:
                faults.append(f"{key} takes no {{attribute}}")
            if key == "MODE" and not re.fullmatch(r"0?[0-7]{3}", value):
                faults.append(f"MODE {value!r} is not an octal mode")
        if re.search(r"@[A-Z_]+@", value):
            faults.append(f"unfilled placeholder in {value!r}")
        at = m.end()
        if at == len(text):
            break
        if text[at] != ",":
            return faults + [f"expected ',' after {key}, found {text[at]!r}"]
        at += 1
        if text[at:].strip() == "":
            faults.append("trailing ','")
            break
    if keys == 0:
        faults.append("a rule without a key")
    return faults


def check_file(path):
    faults = []
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    logical, start = "", 0
    for number, line in enumerate(lines, 1):
        if not logical:
            start = number
        stripped = line.strip()
        if not logical and (not stripped or stripped.startswith("#")):
            continue
        if line.endswith("\\"):
            logical += line[:-1]
            continue
        logical += line
        faults += [f"{path}:{start}: {fault}" for fault in check_rule(logical)]
        logical = ""
    if logical:
        faults.append(f"{path}:{start}: the file ends inside a continued line")
    return faults


def main(paths):
    faults = [fault for path in paths for fault in check_file(path)]
    for fault in faults:
        print(fault)
    return 1 if faults else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]) if len(sys.argv) > 1 else 2)
