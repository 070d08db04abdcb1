"""Hashi's block Lanczos against SciPy's eigsh on the same matrices, in the same run.

1. `cargo bench -p hashi-cli --bench eigen_grillage` builds a synthetic 36,000-DOF grillage,
   writes target/bench-eigen/{K,M}.mtx, times Hashi's lowest 200 modes (best of 3) and writes
   the eigenvalues to target/bench-eigen/hashi.json.
2. SciPy: scipy.sparse.linalg.eigsh(K, 200, M, sigma, which="LM") (ARPACK shift-invert mode with
   SuperLU), with the same shift sigma as Hashi, best of 3.
3. Prints both times, the ratio and the largest relative eigenvalue difference.

Usage: python3 bench/eigen_vs_scipy.py   (from the repository root)
"""
import json
import os
import subprocess
import time
from pathlib import Path

import numpy as np
import scipy
import scipy.io
import scipy.sparse.linalg

ROOT = Path(__file__).resolve().parent.parent
DIRECTORY = ROOT / "target" / "bench-eigen"
REPEATS = int(os.environ.get("HASHI_BENCH_REPEATS", "3"))


def main():
    subprocess.run(["cargo", "bench", "-p", "hashi-cli", "--bench", "eigen_grillage"], cwd=ROOT, check=True)
    hashi = json.loads((DIRECTORY / "hashi.json").read_text())
    stiffness = scipy.io.mmread(DIRECTORY / "K.mtx").tocsc()
    mass = scipy.io.mmread(DIRECTORY / "M.mtx").tocsc()
    modes = hashi["modes"]
    best = float("inf")
    values = None
    for repeat in range(REPEATS):
        start = time.perf_counter()
        values = scipy.sparse.linalg.eigsh(stiffness, modes, mass, sigma=hashi["shift"], which="LM",
                                           return_eigenvectors=True)[0]
        seconds = time.perf_counter() - start
        best = min(best, seconds)
        print(f"scipy {scipy.__version__} eigsh run {repeat + 1}: {seconds:.3f} s")
    values = np.sort(values)
    ours = np.array(hashi["eigenvalues"])
    difference = float(np.max(np.abs(ours - values) / np.abs(values)))
    print(f"equations: {hashi['equations']}, modes: {modes}")
    print(f"hashi block Lanczos best: {hashi['best_seconds']:.3f} s")
    print(f"scipy eigsh best:         {best:.3f} s")
    print(f"speed-up (scipy / hashi): {best / hashi['best_seconds']:.2f}")
    print(f"largest relative eigenvalue difference: {difference:.2e}")


if __name__ == "__main__":
    main()
