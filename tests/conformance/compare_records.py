#!/usr/bin/env python3
"""Checks that every record of the C conformance runner (the hits of a ray batch, the
RGBA plane of a render, illuminance values, a light's flux) was recorded byte for byte
the same by each binding's runner.

usage: compare_records.py OUT_DIR c [binding_python] [binding_rust]
"""
import os
import sys


def main():
    out = sys.argv[1]
    runners = ["c"] + [name.replace("binding_", "") for name in sys.argv[3:]]
    reference_dir = os.path.join(out, "c")
    if not os.path.isdir(reference_dir) or not os.listdir(reference_dir):
        print(f"no records from the C runner in {reference_dir}")
        return 1
    failures = 0
    names = sorted(os.listdir(reference_dir))
    for name in names:
        with open(os.path.join(reference_dir, name), "rb") as f:
            reference = f.read()
        for runner in runners[1:]:
            path = os.path.join(out, runner, name)
            if not os.path.exists(path):
                print(f"{runner}: missing record {name}")
                failures += 1
                continue
            with open(path, "rb") as f:
                data = f.read()
            if data != reference:
                diff = next((i for i in range(min(len(data), len(reference))) if data[i] != reference[i]), None)
                print(f"{runner}: {name} differs from C (sizes {len(data)} / {len(reference)}, first byte {diff})")
                failures += 1
    print(f"{len(names)} records x {len(runners)} runners ({', '.join(runners)}): "
          f"{len(names) * (len(runners) - 1) - failures} passed, {failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
