"""Validates a JSON document against a JSON Schema (draft 2020-12) with python3-jsonschema.

Usage: validate_schema.py SCHEMA DOCUMENT
Exit code 0 when the document is valid, 1 when it is not (each violation printed on stdout), 2 on bad usage
or an unreadable file, 3 when the schema itself is not a valid draft 2020-12 schema or jsonschema is missing.
"""
import json
import sys


def main(argv):
    if len(argv) != 3:
        print(__doc__)
        return 2
    try:
        import jsonschema
    except ImportError:
        print("python3-jsonschema is not installed (Debian: apt-get install python3-jsonschema)")
        return 3
    try:
        with open(argv[1], encoding="utf-8") as f:
            schema = json.load(f)
        with open(argv[2], encoding="utf-8") as f:
            document = json.load(f)
    except (OSError, ValueError) as e:
        print(f"cannot read: {e}")
        return 2
    try:
        jsonschema.Draft202012Validator.check_schema(schema)
    except jsonschema.exceptions.SchemaError as e:
        print(f"invalid schema: {e.message}")
        return 3
    validator = jsonschema.Draft202012Validator(schema)
    errors = sorted(validator.iter_errors(document), key=lambda e: list(e.absolute_path))
    for e in errors:
        where = "/".join(str(p) for p in e.absolute_path) or "(top level)"
        print(f"{where}: {e.message}")
    if errors:
        return 1
    print("valid")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
