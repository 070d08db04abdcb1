"""Hashi's block Lanczos against SciPy's eigsh on the same matrices, in the same run, with both
sides' default threads and with both on one thread.

1. `cargo bench -p hashi-cli --bench eigen_grillage` builds a synthetic 36,000-DOF grillage,
   writes target/bench-eigen/{K,M}.mtx, times Hashi's lowest 200 modes (best of 3, wall and CPU
   time) and writes the eigenvalues and its peak memory to target/bench-eigen/hashi.json; run
   once with the default threads and once with RAYON_NUM_THREADS=1.
2. SciPy: scipy.sparse.linalg.eigsh(K, 200, M, sigma, which="LM") (ARPACK shift-invert mode with
   SuperLU), with the same shift sigma as Hashi, best of 3, in a child process per thread
   setting (default BLAS threads; OPENBLAS/OMP/MKL_NUM_THREADS=1), with its peak memory.
3. Prints both times (wall and CPU), the ratios, peak memories, the load average before and
   after (a result is only an idle-machine figure if the load stayed below ~0.3 besides the
   benchmark itself) and the largest relative eigenvalue difference.

Usage: python3 bench/eigen_vs_scipy.py   (from the repository root)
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
DIRECTORY = ROOT / "target" / "bench-eigen"
REPEATS = int(os.environ.get("HASHI_BENCH_REPEATS", "3"))
ONE_THREAD = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "RAYON_NUM_THREADS": "1"}


def child():
    import scipy
    import scipy.io
    import scipy.sparse.linalg
    hashi = json.loads((DIRECTORY / "hashi.json").read_text())
    stiffness = scipy.io.mmread(DIRECTORY / "K.mtx").tocsc()
    mass = scipy.io.mmread(DIRECTORY / "M.mtx").tocsc()
    best, best_cpu, values = float("inf"), float("inf"), None
    for _ in range(REPEATS):
        start, cpu = time.perf_counter(), time.process_time()
        values = scipy.sparse.linalg.eigsh(stiffness, hashi["modes"], mass, sigma=hashi["shift"], which="LM")[0]
        seconds, cpu = time.perf_counter() - start, time.process_time() - cpu
        if seconds < best:
            best, best_cpu = seconds, cpu
    values = np.sort(values)
    difference = float(np.max(np.abs(np.array(hashi["eigenvalues"]) - values) / np.abs(values)))
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    print(json.dumps({"seconds": best, "cpu": best_cpu, "peak_kb": peak, "difference": difference,
                      "version": scipy.__version__}))


def run_hashi(environment):
    subprocess.run(["cargo", "bench", "-p", "hashi-cli", "--bench", "eigen_grillage"], cwd=ROOT, check=True,
                   env=environment)
    return json.loads((DIRECTORY / "hashi.json").read_text())


def run_scipy(environment):
    output = subprocess.run([sys.executable, __file__, "--child"], cwd=ROOT, check=True, env=environment,
                            capture_output=True, text=True).stdout
    return json.loads(output.strip().splitlines()[-1])


def main():
    rows = []
    for label, extra in [("default threads", {}), ("one thread", ONE_THREAD)]:
        environment = dict(os.environ, **extra)
        load_before = os.getloadavg()[0]
        hashi = run_hashi(environment)
        scipy_figures = run_scipy(environment)
        load_after = os.getloadavg()[0]
        rows.append((label, hashi, scipy_figures, load_before, load_after))
    print(f"equations: {rows[0][1]['equations']}, modes: {rows[0][1]['modes']}, scipy {rows[0][2]['version']}")
    print(f"{'threads':<16} {'hashi s':>8} {'cpu':>7} {'scipy s':>8} {'cpu':>7} {'ratio':>6} {'hashi MB':>9} "
          f"{'scipy MB':>9} {'load':>11} {'max rel diff':>13}")
    for label, hashi, scipy_figures, before, after in rows:
        print(f"{label:<16} {hashi['best_seconds']:>8.3f} {hashi['best_cpu_seconds']:>7.2f} "
              f"{scipy_figures['seconds']:>8.3f} {scipy_figures['cpu']:>7.2f} "
              f"{scipy_figures['seconds'] / hashi['best_seconds']:>5.2f}x {hashi['peak_kb'] / 1024:>9.0f} "
              f"{scipy_figures['peak_kb'] / 1024:>9.0f} {before:>5.2f}/{after:<5.2f} {scipy_figures['difference']:>13.2e}")


if __name__ == "__main__":
    if "--child" in sys.argv:
        child()
    else:
        main()
