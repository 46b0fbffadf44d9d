#!/usr/bin/env python3
"""Checks the shipped JSON Schemas with a real JSON Schema validator (python3-jsonschema, optional): every shipped
clip and index conforms, and documents the C++ loader rejects (tests/animation/clip_test.cc) are rejected here too."""
import copy
import glob
import json
import os
import sys

import jsonschema

root = sys.argv[1]
anim = os.path.join(root, "animations")
clip_schema = json.load(open(os.path.join(anim, "clip.schema.json")))
library_schema = json.load(open(os.path.join(anim, "library.schema.json")))
failures = 0

for path in sorted(glob.glob(os.path.join(anim, "*.json"))):
    if path.endswith(".schema.json"):
        continue
    doc = json.load(open(path))
    schema = library_schema if doc.get("format") == "gesture-library/1" else clip_schema
    try:
        jsonschema.validate(doc, schema)
    except jsonschema.ValidationError as e:
        print(f"{path}: {e.message}")
        failures += 1

good = json.load(open(os.path.join(anim, "joy_high.json")))
bad_cases = {
    "missing sync.relax": lambda d: d["sync"].pop("relax"),
    "missing name": lambda d: d.pop("name"),
    "value is a string": lambda d: d["tracks"][0]["keys"][1].__setitem__("value", "high"),
    "unknown key field": lambda d: d["tracks"][0]["keys"][0].__setitem__("interp", "cubic"),
    "unknown interpolation": lambda d: d["tracks"][0]["keys"][0].__setitem__("interpolation", "bezier"),
    "colour out of range": lambda d: d["eyes"][0].__setitem__("rgb", [0, 2, 0]),
    "rgb and left": lambda d: d["eyes"][0].__setitem__("left", [0, 0, 0]),
    "empty tracks": lambda d: d.__setitem__("tracks", []),
    "zero duration": lambda d: d.__setitem__("duration_s", 0),
    "duration above 60 s": lambda d: d.__setitem__("duration_s", 1e308),
    "amplitude scale 0": lambda d: d["amplitude"].__setitem__("at_bin_min", 0),
    "amplitude without at_bin_max": lambda d: d["amplitude"].pop("at_bin_max"),
    "amplitude unknown field": lambda d: d["amplitude"].__setitem__("at_bin_mid", 1.0),
    "amplitude is a number": lambda d: d.__setitem__("amplitude", 1.1),
}
for name, mutate in bad_cases.items():
    doc = copy.deepcopy(good)
    mutate(doc)
    try:
        jsonschema.validate(doc, clip_schema)
        print(f"schema accepted a bad document: {name}")
        failures += 1
    except jsonschema.ValidationError:
        pass

# The index: a bin may not list one clip twice.
index = json.load(open(os.path.join(anim, "library.json")))
bad_index = copy.deepcopy(index)
bad_index["clips"]["joy"]["high"] = ["joy_high.json", "joy_high.json"]
try:
    jsonschema.validate(bad_index, library_schema)
    print("schema accepted a bad index: a clip listed twice in a bin")
    failures += 1
except jsonschema.ValidationError:
    pass

print("ok" if failures == 0 else f"{failures} failure(s)")
sys.exit(1 if failures else 0)
