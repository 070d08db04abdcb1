"""Hashi's block Lanczos against SciPy's eigsh on the chapter-5 full shell model and a refined
copy of at least 50,000 equations, in the same run, with both sides' default threads and then
with both on one thread.

1. `cargo bench -p hashi-cli --bench eigen_girder` generates both models and, for each case and
   selection (the lowest 200 modes, all modes up to 100 Hz) in its own process, times the solve
   (wall and CPU) and records its peak memory; it writes target/bench-eigen-girder/<case>/
   {K,M}.mtx and hashi-<solve>.json. Run once with the default threads and once with
   RAYON_NUM_THREADS=1.
2. SciPy: scipy.sparse.linalg.eigsh(K, k, M, sigma, which="LM") (ARPACK shift-invert with
   SuperLU) with Hashi's shift, k = 200 and k = the number of modes Hashi found below 100 Hz;
   each solve in its own process (default BLAS threads, then OPENBLAS/OMP/MKL_NUM_THREADS=1),
   with its wall and CPU time and peak memory.
3. Prints a table: times, ratios (SciPy / Hashi), CPU times, peak memories, the load average
   before and after each thread setting, the largest eigenvalue difference.

Usage: python3 bench/eigen_girder_vs_scipy.py [--reuse]   (from the repository root; --reuse
keeps Hashi's figures of an earlier run and times SciPy only, default threads only;
HASHI_BENCH_CASES=ch5-full, a comma-separated list, runs only those cases on both sides;
HASHI_BENCH_THREADS=default or one runs only that thread setting). A SciPy solve that takes
longer than HASHI_BENCH_SCIPY_TIMEOUT seconds (default 1800) is reported as not finished.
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


ONE_THREAD = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "RAYON_NUM_THREADS": "1"}
SOLVES = [("200", "200 modes"), ("100hz", "up to 100 Hz")]


def child(case, solve):
    import scipy.io
    import scipy.sparse.linalg
    folder = DIRECTORY / case
    hashi = json.loads((folder / f"hashi-{solve}.json").read_text())
    stiffness = scipy.io.mmread(folder / "K.mtx").tocsc()
    mass = scipy.io.mmread(folder / "M.mtx").tocsc()
    ours = np.array(hashi["eigenvalues"])
    start, cpu = time.perf_counter(), time.process_time()
    values = scipy.sparse.linalg.eigsh(stiffness, len(ours), mass, sigma=hashi["shift"], which="LM")[0]
    seconds, cpu = time.perf_counter() - start, time.process_time() - cpu
    values = np.sort(values)
    difference = float(np.max(np.abs(ours - values) / np.abs(values)))
    peak_kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    print(json.dumps({"seconds": seconds, "cpu": cpu, "difference": difference, "modes": len(ours),
                      "peak_kb": peak_kb}))


def main(reuse):
    import scipy
    timeout = float(os.environ.get("HASHI_BENCH_SCIPY_TIMEOUT", "1800"))
    settings = [("default", {}), ("one", ONE_THREAD)]
    only = os.environ.get("HASHI_BENCH_THREADS")
    if reuse:
        settings = settings[:1]
    elif only:
        settings = [setting for setting in settings if setting[0] == only]
    rows, loads = [], []
    for threads, extra in settings:
        environment = dict(os.environ, **extra)
        load_before = os.getloadavg()[0]
        if not reuse:
            subprocess.run(["cargo", "bench", "-p", "hashi-cli", "--bench", "eigen_girder"], cwd=ROOT, check=True,
                           env=environment)
        for case in CASES:
            for solve, label in SOLVES:
                hashi = json.loads((DIRECTORY / case / f"hashi-{solve}.json").read_text())
                try:
                    process = subprocess.run([sys.executable, __file__, "--child", case, solve], capture_output=True,
                                             text=True, check=True, timeout=timeout, env=environment)
                except subprocess.TimeoutExpired:
                    print(f"{case} {label} ({threads} threads): scipy did not finish within {timeout:.0f} s "
                          f"(hashi {hashi['seconds']:.1f} s)")
                    continue
                result = json.loads(process.stdout.strip().splitlines()[-1])
                rows.append((case, hashi["equations"], label, threads, result["modes"], hashi["seconds"],
                             hashi.get("cpu_seconds", float("nan")), result["seconds"], result["cpu"],
                             result["seconds"] / hashi["seconds"], hashi["peak_memory_kb"] / 1024,
                             result["peak_kb"] / 1024, result["difference"]))
        loads.append((threads, load_before, os.getloadavg()[0]))
    print(f"scipy {scipy.__version__}")
    print(f"{'case':17} {'equations':>9} {'what':>13} {'threads':>7} {'modes':>5} {'hashi s':>8} {'cpu':>6} "
          f"{'scipy s':>8} {'cpu':>6} {'ratio':>6} {'hashi MB':>8} {'scipy MB':>8} {'max rel diff':>12}")
    for row in rows:
        print(f"{row[0]:17} {row[1]:9d} {row[2]:>13} {row[3]:>7} {row[4]:5d} {row[5]:8.2f} {row[6]:6.2f} "
              f"{row[7]:8.2f} {row[8]:6.2f} {row[9]:6.2f} {row[10]:8.0f} {row[11]:8.0f} {row[12]:12.1e}")
    for threads, before, after in loads:
        print(f"load average ({threads} threads): {before:.2f} before, {after:.2f} after")
    print("peak memory: each side's process per solve (hashi: generation, assembly and export included; "
          "scipy: reading the matrices included)")


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--child":
        child(sys.argv[2], sys.argv[3])
    else:
        main("--reuse" in sys.argv[1:])
