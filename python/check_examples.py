"""Runs every shipped example listed in examples/expected.json and checks its key figure.

Usage: python3 python/check_examples.py PATH/TO/hashi
"""
import json
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def lookup(document, path):
    value = document
    # Keys may hold digits after the first character (outputs named P1-P5); a key with other
    # characters (a comparison's column `G1_mid.static_extreme`) is written ["..."].
    for key, index, quoted in re.findall(r'([A-Za-z_][A-Za-z0-9_]*)|\[(\d+)\]|\["([^"]+)"\]', path):
        if quoted:
            value = value[quoted]
        else:
            value = value[key] if key else value[int(index)]
    return value


def main():
    hashi = sys.argv[1]
    listing = json.loads((ROOT / "examples" / "expected.json").read_text())
    kinds = {"verification", "calibration", "invariant", "regression"}
    unknown = [example["file"] for example in listing["examples"] if example.get("kind") not in kinds]
    if unknown:
        print(f"FAIL examples/expected.json: figures without a kind among {sorted(kinds)}: {unknown}")
        sys.exit(1)
    failures = 0
    for example in listing["examples"]:
        command = [hashi, example["arguments"][0], str(ROOT / "examples" / example["file"]), *example["arguments"][1:]]
        result = subprocess.run(command, capture_output=True, text=True, check=False)
        if result.returncode != 0:
            print(f"FAIL [{example['kind']}] {example['file']}: exit {result.returncode}\n{result.stderr}")
            failures += 1
            continue
        output = json.loads(result.stdout)
        value = lookup(output, example["value"])
        if "expected_from" in example:
            expected = lookup(output, example["expected_from"])
            ok = value == expected
        else:
            expected = example["expected"]
            ok = abs(value - expected) <= example["relative_tolerance"] * abs(expected)
        print(f"{'ok  ' if ok else 'FAIL'} [{example['kind']}] {example['file']}: {example['value']} = {value} "
              f"(expected {expected}; {example['source']})")
        failures += 0 if ok else 1
    total = len(listing["examples"])
    print(f"examples: {total - failures} passed, {failures} failed")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
