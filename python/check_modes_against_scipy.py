"""Cross-checks Hashi's eigen-solvers against SciPy on the same exported matrices.

For each shipped beam example, `hashi modes --export-matrices` writes K.mtx and M.mtx. The
reference eigenvalues are the Rayleigh quotients x'Kx / x'Mx of the eigenvectors of SciPy's dense
generalized symmetric solver (scipy.linalg.eigh, LAPACK sygvd): sygvd's own eigenvalues carry a
normwise error eps ||K|| ||M^-1|| that swamps the lowest modes of stiff-soft models (bearings
1e5 times softer than the girder), while the Rayleigh quotient is second-order accurate in the
vector error. Tolerance per mode: 1e-9 relative (the Lanczos tolerance is 1e-10 on the inverted
eigenvalues) plus 16 times the componentwise perturbation bound
eps (|x|'|K||x| + lambda |x|'|M||x|) / (x'Mx lambda), which is how far rounding the matrices'
entries alone can move that eigenvalue (2e-7 for the sliding mode on bearings, ~1e-13 for the
bending modes).

Then the large case (python/models/beam-25m-4000-elements.toml, 23,999 equations): Hashi's
lowest 200 modes by the restarted Lanczos against the eigenvalues of SciPy's sparse eigsh
(ARPACK shift-invert with SuperLU, same shift) on the exported matrices, with the same per-mode
tolerance (bound from eigsh's vectors, sparse |K| and |M|) plus four times the spread of two
eigsh runs from different fixed start vectors (ARPACK's own uncertainty: up to 1.3e-8 for the
13th mode, which made a check without it fail one CI run in three). With 6 mm elements the lowest modes
are ill-determined by the rounded matrix entries themselves: the bound reaches 2.8e-2 (16 x: 0.45), and both
solvers' first eigenvalue lies 1.3e-3 below the converged value that 50-400 elements give
(1309.178 rad^2/s^2, the Euler-Bernoulli closed form), Hashi's and eigsh's up to 1e-4 apart; the
higher modes are fixed to ~1e-13 and must agree to 1e-9.

Usage: python3 python/check_modes_against_scipy.py PATH/TO/hashi
"""
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import scipy.io
import scipy.linalg

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ["kim2003-ch4-girder-beam.toml", "two-span-beam-elastomeric.toml"]
TOLERANCE = 1e-9


def main():
    hashi = sys.argv[1]
    failures = 0
    checks = 0
    for name in EXAMPLES:
        with tempfile.TemporaryDirectory() as directory:
            for method in ["dense", "lanczos"]:
                command = [hashi, "modes", str(ROOT / "examples" / name), "--json", "--count", "12",
                           "--method", method, "--export-matrices", directory]
                result = subprocess.run(command, capture_output=True, text=True, check=True)
                hashi_values = (2 * np.pi * np.array(json.loads(result.stdout)["frequencies_hz"])) ** 2
                stiffness = scipy.io.mmread(Path(directory) / "K.mtx").toarray()
                mass = scipy.io.mmread(Path(directory) / "M.mtx").toarray()
                count = len(hashi_values)
                _, vectors = scipy.linalg.eigh(stiffness, mass)
                vectors = vectors[:, :count]
                norms = np.einsum("ij,ij->j", vectors, mass @ vectors)
                reference = np.einsum("ij,ij->j", vectors, stiffness @ vectors) / norms
                eps = np.finfo(float).eps
                absolute = np.abs(vectors)
                bound = eps * (np.einsum("ij,ij->j", absolute, np.abs(stiffness) @ absolute)
                               + reference * np.einsum("ij,ij->j", absolute, np.abs(mass) @ absolute)) / (norms * reference)
                relative = np.abs(hashi_values - reference) / np.abs(reference)
                allowed = TOLERANCE + 16.0 * bound
                error = float(np.max(relative))
                ok = bool(np.all(relative <= allowed))
                checks += 1
                failures += 0 if ok else 1
                print(f"{'ok  ' if ok else 'FAIL'} {name} ({method}, {stiffness.shape[0]} equations): "
                      f"largest relative eigenvalue difference to SciPy {error:.2e} "
                      f"(largest allowed {float(np.max(allowed)):.1e})")
    checks += 1
    failures += 0 if check_large(hashi) else 1
    print(f"scipy cross-check: {checks - failures} passed, {failures} failed")
    sys.exit(1 if failures else 0)


def check_large(hashi):
    import scipy.sparse.linalg
    name = "models/beam-25m-4000-elements.toml"
    with tempfile.TemporaryDirectory() as directory:
        command = [hashi, "modes", str(ROOT / "python" / name), "--json", "--count", "200", "--method", "lanczos",
                   "--export-matrices", directory]
        result = subprocess.run(command, capture_output=True, text=True, check=True)
        hashi_values = (2 * np.pi * np.array(json.loads(result.stdout)["frequencies_hz"])) ** 2
        stiffness = scipy.io.mmread(Path(directory) / "K.mtx").tocsc()
        mass = scipy.io.mmread(Path(directory) / "M.mtx").tocsc()
    # Two eigsh runs from fixed, different start vectors: ARPACK's own spread between them
    # (up to 1.3e-8 at mode 13, where the bound is 6e-10) is part of the reference's
    # uncertainty, so it is added to the allowance.
    count = len(hashi_values)
    runs = []
    for seed in (1, 2):
        start = np.random.default_rng(seed).uniform(-1.0, 1.0, stiffness.shape[0])
        values, vectors = scipy.sparse.linalg.eigsh(stiffness, count, mass, sigma=-1.0, which="LM", v0=start)
        order = np.argsort(values)
        runs.append((values[order], vectors[:, order]))
    (reference, vectors), (other, _) = runs
    spread = np.abs(other - reference) / np.abs(reference)
    norms = np.einsum("ij,ij->j", vectors, mass @ vectors)
    eps = np.finfo(float).eps
    absolute = np.abs(vectors)
    bound = eps * (np.einsum("ij,ij->j", absolute, abs(stiffness) @ absolute)
                   + reference * np.einsum("ij,ij->j", absolute, abs(mass) @ absolute)) / (norms * reference)
    relative = np.abs(hashi_values - reference) / np.abs(reference)
    allowed = TOLERANCE + 16.0 * bound + 4.0 * spread
    print(f"     {int(np.sum(bound > 1e-6))} of {len(bound)} modes are fixed by the rounded matrix entries only to more "
          f"than 1e-6 (bound up to {float(np.max(bound)):.1e}); each mode is checked to 1e-9 + 16 x bound + 4 x the "
          f"spread of two eigsh runs (largest spread {float(np.max(spread)):.1e})")
    ok = bool(len(hashi_values) == 200 and np.all(relative <= allowed))
    print(f"{'ok  ' if ok else 'FAIL'} {name} (lanczos, {stiffness.shape[0]} equations, {len(hashi_values)} modes "
          f"against eigsh): largest relative eigenvalue difference {float(np.max(relative)):.2e} "
          f"(largest allowed {float(np.max(allowed)):.1e})")
    return ok


if __name__ == "__main__":
    main()
