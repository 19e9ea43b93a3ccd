"""The protocol's JSON Schemas against the C++ codec: every message the codec writes validates
against the schema of its type, and every malformed frame of the shared table that the schemas
can judge is rejected by them too. Usage: schema_test.py <protocol_samples binary> <source dir>"""
import json
import pathlib
import subprocess
import sys

import jsonschema

samples_binary, source = sys.argv[1], pathlib.Path(sys.argv[2])
schemas = {}
store = {}
for path in sorted((source / "protocol" / "schema").glob("*.json")):
    schema = json.loads(path.read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    store[schema["$id"]] = schema
    schemas[path.stem] = schema


def validator(name):
    schema = schemas[name]
    resolver = jsonschema.RefResolver(base_uri=schema["$id"], referrer=schema, store=store)
    return jsonschema.Draft202012Validator(schema, resolver=resolver)


failures = 0
lines = subprocess.run([samples_binary], check=True, capture_output=True, text=True).stdout
seen = set()
for line in lines.splitlines():
    message = json.loads(line)
    seen.add(message["type"])
    errors = list(validator(message["type"]).iter_errors(message))
    if errors:
        failures += 1
        print(f"FAIL: {message['type']} does not match its schema: {errors[0].message}")
missing = set(schemas) - seen - {"common"}
if missing:
    failures += 1
    print(f"FAIL: no sample of {sorted(missing)}")

for row in json.loads((source / "tests" / "protocol" / "malformed.json").read_text()):
    if not row["schema_rejects"]:
        continue
    try:
        frame = json.loads(row["frame"])
    except ValueError:
        continue
    kind = frame.get("type") if isinstance(frame, dict) else None
    if kind not in schemas or kind == "common":
        continue  # no schema to judge an unknown type or a non-object; the codec does
    if row["code"] == "too_large":
        continue  # a transport limit, not a schema rule
    if validator(kind).is_valid(frame):
        failures += 1
        print(f"FAIL: the schema accepts '{row['label']}'")

print(f"{len(seen)} message types checked, {failures} failures")
sys.exit(1 if failures else 0)
