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


def level_inconsistencies(document, where):
    """The acceleration outputs of every transit summary in `document` (a run's summary, or a
    comparison's / study's with its cases) whose running levels are missing or inconsistent
    with the whole-record figures: over a window that holds the whole record, the largest
    running level and the MTVV cannot be below the record's VL and RMS (the running RMS
    averages less than the whole record only where the signal is quieter than its peak part).
    A margin of 1e-9 relative covers the summation order."""
    problems = []
    outputs = document.get("outputs") if isinstance(document, dict) else None
    if isinstance(outputs, dict):
        for name, output in outputs.items():
            if not isinstance(output, dict) or output.get("quantity") != "acceleration":
                continue
            if output.get("rms") is None:
                continue  # no levels at all (a warning says why)
            keys = ("vl_db", "vl_max_db", "mtvv_m_per_s2", "level_window")
            missing = [key for key in keys if output.get(key) is None]
            if missing:
                problems.append(f"{where}: output {name}: missing {missing}")
                continue
            window = output["level_window"]
            if window.get("to_s", 0.0) - window.get("from_s", 0.0) < 2.0:
                continue  # a record shorter than 2 s: the meters have not settled, no bound holds
            if output["vl_max_db"] < output["vl_db"] - 1e-9 * abs(output["vl_db"]):
                problems.append(f"{where}: output {name}: vl_max_db {output['vl_max_db']} < vl_db {output['vl_db']}")
            if output["mtvv_m_per_s2"] < output["rms"] * (1 - 1e-9):
                problems.append(f"{where}: output {name}: MTVV {output['mtvv_m_per_s2']} < RMS {output['rms']}")
    return problems


def folder_summaries(arguments):
    """The summary.json files an example's run wrote (its --out folder and the cases in it)."""
    if "--out" not in arguments:
        return []
    folder = ROOT / arguments[arguments.index("--out") + 1]
    return sorted(folder.glob("summary.json")) + sorted(folder.glob("cases/*/summary.json"))


def main():
    hashi = sys.argv[1]
    listing = json.loads((ROOT / "examples" / "expected.json").read_text())
    kinds = {"verification", "calibration", "invariant", "regression"}
    unknown = [example["file"] for example in listing["examples"] if example.get("kind") not in kinds]
    if unknown:
        print(f"FAIL examples/expected.json: figures without a kind among {sorted(kinds)}: {unknown}")
        sys.exit(1)
    failures = 0
    # Several figures of one example share its command: it runs once, and each figure is read
    # from that run's JSON (the commands are deterministic, so a second run would print the same).
    runs = {}
    for example in listing["examples"]:
        command = [hashi, example["arguments"][0], str(ROOT / "examples" / example["file"]), *example["arguments"][1:]]
        key = tuple(command)
        if key not in runs:
            runs[key] = subprocess.run(command, capture_output=True, text=True, check=False)
        result = runs[key]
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
    # Issue 18's bar: every running-level key present and consistent in every summary written.
    checked, problems = 0, []
    for example in listing["examples"]:
        for path in folder_summaries(example["arguments"]):
            checked += 1
            problems += level_inconsistencies(json.loads(path.read_text()), path.relative_to(ROOT))
    for problem in problems:
        print(f"FAIL [invariant] running levels: {problem}")
    print(f"running levels: {checked} summaries checked (vl_max_db >= vl_db, MTVV >= RMS), {len(problems)} problems")
    total = len(listing["examples"])
    print(f"examples: {total - failures} passed, {failures} failed ({len(runs)} commands run)")
    sys.exit(1 if failures or problems else 0)


if __name__ == "__main__":
    main()
