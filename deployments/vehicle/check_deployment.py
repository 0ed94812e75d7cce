#!/usr/bin/python3
"""Checks the vehicle graph's deployment before install.sh installs it: valid against
schemas/deployment.schema.json, and naming what the kit sets up, so the units do not start a
graph that waits on devices nobody creates:
  io.gps.tractor / io.gps.trailer   the names the kit's udev rules give the receivers
  io.can                            socketcan on the interface, bitrate, restart and queue length
                                    of 80-can0.network / 80-can0.link
  preflight.dbc, preflight.log_dir  where install.sh puts the DBC and the logs
Errors read FILE:LINE: key: message (exit 2); without python3-jsonschema the schema is not
checked and it says so.

Usage: check_deployment.py DEPLOYMENT SCHEMA
"""
import json
import sys

import yaml

# What deployments/vehicle/ sets up (99-hitch-gps.rules.in, 80-can0.network, 80-can0.link,
# install.sh).
EXPECTED = {
    ("io", "gps", "tractor"): "/dev/gps-tractor",
    ("io", "gps", "trailer"): "/dev/gps-trailer",
    ("io", "can", "backend"): "socketcan",
    ("io", "can", "interface"): "can0",
    ("io", "can", "bitrate"): 500000,
    ("io", "can", "restart_ms"): 20,
    ("io", "can", "txqueuelen"): 16,
    ("preflight", "dbc"): "/usr/local/share/hitch/hitch.dbc",
    ("preflight", "log_dir"): "/var/log/hitch",
}
# The keys the kit needs present (the rest of EXPECTED is checked when given).
REQUIRED = {("io", "gps", "tractor"), ("io", "gps", "trailer"), ("io", "can", "backend"), ("io", "can", "interface")}


def node_at(root, path):
    """The YAML node at path (mapping keys), or None; also the deepest node found, for its line."""
    node, deepest = root, root
    for key in path:
        if not isinstance(node, yaml.MappingNode):
            return None, deepest
        found = None
        for k, v in node.value:
            if k.value == key:
                found = v
                break
        if found is None:
            return None, deepest
        node = deepest = found
    return node, deepest


def line_of(root, path):
    node, deepest = node_at(root, path)
    return (node or deepest).start_mark.line + 1


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    path, schema_path = argv[1], argv[2]
    errors = []
    try:
        with open(path) as f:
            text = f.read()
        root = yaml.compose(text)
        document = yaml.safe_load(text)
    except (OSError, yaml.YAMLError) as e:
        print(f"{path}: {e}".replace("\n", " "), file=sys.stderr)
        return 2
    if root is None or not isinstance(document, dict):
        print(f"{path}:1: the deployment is not a mapping", file=sys.stderr)
        return 2
    try:
        import jsonschema
    except ImportError:
        jsonschema = None
        print(f"{path}: not checked against {schema_path}: python3-jsonschema is missing", file=sys.stderr)
    if jsonschema is not None:
        with open(schema_path) as f:
            schema = json.load(f)
        for error in jsonschema.Draft7Validator(schema).iter_errors(document):
            keys = [str(p) for p in error.absolute_path]
            errors.append((line_of(root, [p for p in error.absolute_path if isinstance(p, str)]),
                           ".".join(keys) or "(top)", error.message))
    for key_path, want in EXPECTED.items():
        node, _ = node_at(root, key_path)
        key = ".".join(key_path)
        if node is None:
            if key_path in REQUIRED:
                errors.append((line_of(root, key_path), key, f"missing; the kit sets up {want}"))
            continue
        value = document
        for k in key_path:
            value = value[k]
        if value != want:
            errors.append((node.start_mark.line + 1, key,
                           f"{value!r} is not what the kit sets up ({want!r}; deployments/vehicle/)"))
    for line, key, message in sorted(errors):
        print(f"{path}:{line}: {key}: {message}", file=sys.stderr)
    return 2 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
