#!/usr/bin/python3
"""Validates files (JSON or YAML) against a JSON Schema (draft 2020-12); exit 1 listing every error."""
import json
import sys

import jsonschema
import yaml


def main(argv):
    if len(argv) < 3:
        print("usage: validate_json.py SCHEMA FILE...", file=sys.stderr)
        return 2
    with open(argv[1]) as f:
        schema = json.load(f)
    validator = jsonschema.Draft202012Validator(schema)
    failed = False
    for path in argv[2:]:
        with open(path) as f:
            document = json.load(f) if path.endswith(".json") else yaml.safe_load(f)
        for error in validator.iter_errors(document):
            failed = True
            print(f"{path}: {'/'.join(str(p) for p in error.absolute_path)}: {error.message}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
