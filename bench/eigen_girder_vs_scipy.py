"""Hashi's block Lanczos against SciPy's eigsh on the chapter-5 full shell model and a refined
copy of at least 50,000 equations, in the same run.

1. `cargo bench -p hashi-cli --bench eigen_girder` generates both models, times generation,
   assembly, the lowest 200 modes and all modes up to 100 Hz (each case in its own process, with
   its peak memory), and writes target/bench-eigen-girder/<case>/{K,M}.mtx and hashi.json.
2. SciPy: scipy.sparse.linalg.eigsh(K, k, M, sigma, which="LM") (ARPACK shift-invert with
   SuperLU) with Hashi's shift, k = 200 and k = the number of modes Hashi found below 100 Hz;
   each solve in its own process, with its peak memory.
3. Prints a table: times, ratios (SciPy / Hashi), peak memories, largest eigenvalue difference.

Usage: python3 bench/eigen_girder_vs_scipy.py [--reuse]   (from the repository root; --reuse
keeps Hashi's figures of an earlier run and times SciPy only; HASHI_BENCH_CASES=ch5-full, a
comma-separated list, runs only those cases on both sides). A SciPy solve that takes longer
than HASHI_BENCH_SCIPY_TIMEOUT seconds (default 1800) is reported as not finished.
"""
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
DIRECTORY = ROOT / "target" / "bench-eigen-girder"
CASES = [case for case in ["ch5-full", "ch5-full-refined"]
         if case in os.environ.get("HASHI_BENCH_CASES", "ch5-full,ch5-full-refined").split(",")]


def child(case, key):
    import scipy.io
    import scipy.sparse.linalg
    folder = DIRECTORY / case
    hashi = json.loads((folder / "hashi.json").read_text())
    stiffness = scipy.io.mmread(folder / "K.mtx").tocsc()
    mass = scipy.io.mmread(folder / "M.mtx").tocsc()
    ours = np.array(hashi[key])
    start = time.perf_counter()
    values = scipy.sparse.linalg.eigsh(stiffness, len(ours), mass, sigma=hashi["shift"], which="LM")[0]
    seconds = time.perf_counter() - start
    values = np.sort(values)
    difference = float(np.max(np.abs(ours - values) / np.abs(values)))
    peak_kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    print(json.dumps({"seconds": seconds, "difference": difference, "modes": len(ours), "peak_kb": peak_kb}))


def main(reuse):
    if not reuse:
        subprocess.run(["cargo", "bench", "-p", "hashi-cli", "--bench", "eigen_girder"], cwd=ROOT, check=True)
    timeout = float(os.environ.get("HASHI_BENCH_SCIPY_TIMEOUT", "1800"))
    import scipy
    rows = []
    for case in CASES:
        hashi = json.loads((DIRECTORY / case / "hashi.json").read_text())
        for key, label in [("eigenvalues_200", "200 modes"), ("eigenvalues_100hz", "up to 100 Hz")]:
            ours = hashi["seconds_200"] if key == "eigenvalues_200" else hashi["seconds_100hz"]
            try:
                process = subprocess.run([sys.executable, __file__, "--child", case, key], capture_output=True,
                                         text=True, check=True, timeout=timeout)
            except subprocess.TimeoutExpired:
                print(f"{case} {label}: scipy did not finish within {timeout:.0f} s (hashi {ours:.1f} s)")
                continue
            result = json.loads(process.stdout.strip().splitlines()[-1])
            rows.append((case, hashi["equations"], label, result["modes"], ours, result["seconds"],
                         result["seconds"] / ours, hashi["peak_memory_kb"] / 1024,
                         result["peak_kb"] / 1024, result["difference"]))
        print(f"{case}: {hashi['equations']} equations; generation {hashi['generation_seconds']:.3f} s, "
              f"assembly {hashi['assembly_seconds']:.3f} s")
    print(f"scipy {scipy.__version__}")
    print(f"{'case':18} {'equations':>9} {'what':>13} {'modes':>5} {'hashi s':>8} {'scipy s':>8} {'ratio':>6} "
          f"{'hashi MB':>8} {'scipy MB':>8} {'max rel diff':>12}")
    for row in rows:
        print(f"{row[0]:18} {row[1]:9d} {row[2]:>13} {row[3]:5d} {row[4]:8.2f} {row[5]:8.2f} {row[6]:6.2f} "
              f"{row[7]:8.0f} {row[8]:8.0f} {row[9]:12.1e}")
    print("peak memory: hashi's case process (generation, assembly and both solves); scipy's process per solve "
          "(reading the matrices included)")


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--child":
        child(sys.argv[2], sys.argv[3])
    else:
        main("--reuse" in sys.argv[1:])
