"""Reads the VTK files of `hashi modes --vtk` with meshio (an independent reader) and checks them.

Usage: python3 python/check_vtk_with_meshio.py PATH/TO/hashi

For the Gmsh deck slab example (examples/gmsh-plate-deck-modes.toml) and a girder bridge
(examples/kim2003-ch4-three-girder.toml): every mode file listed in modes.pvd opens, has the same
points and cells, a (points x 3) `displacement` array and a `group` id per cell within the legend;
the .pvd's frequencies are those printed by `hashi modes --json`; and mode 1 of the simply
supported slab has its largest vertical displacement at the centre (5 m, 0 m), as the Navier
mode sin(pi x / a) sin(pi y / b) does.
"""
import json
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import meshio
import numpy as np

ROOT = Path(__file__).resolve().parent.parent


def check(hashi, example, centre=None):
    with tempfile.TemporaryDirectory() as directory:
        result = subprocess.run(
            [hashi, "modes", str(ROOT / "examples" / example), "--json", "--vtk", directory],
            capture_output=True, text=True, check=True)
        printed = json.loads(result.stdout)["frequencies_hz"]
        collection = (Path(directory) / "modes.pvd").read_text()
        entries = re.findall(r'timestep="(\d+)".*?file="([^"]+)".*?name="mode \d+: ([0-9.eE+-]+) Hz"', collection)
        assert len(entries) == len(printed), (len(entries), len(printed))
        legend = json.loads((Path(directory) / "groups.json").read_text())
        group_count = len(legend["groups"])
        reference = None
        for (timestep, file, frequency), expected in zip(entries, printed):
            assert abs(float(frequency) - expected) <= 5e-7 * expected + 1e-6, (frequency, expected)
            mesh = meshio.read(Path(directory) / file)
            shape = (len(mesh.points), {c.type: len(c.data) for c in mesh.cells})
            reference = reference or shape
            assert shape == reference, (shape, reference)
            displacement = mesh.point_data["displacement"]
            assert displacement.shape == (len(mesh.points), 3)
            groups = np.concatenate(mesh.cell_data["group"])
            assert groups.min() >= 0 and groups.max() < group_count
            if centre is not None and timestep == "1":
                peak = mesh.points[np.argmax(np.abs(displacement[:, 2]))]
                assert np.hypot(peak[0] - centre[0], peak[1] - centre[1]) < 1e-9, peak
        print(f"ok   {example}: {len(entries)} modes, {reference[0]} points, cells {reference[1]}")


def main():
    hashi = sys.argv[1]
    check(hashi, "gmsh-plate-deck-modes.toml", centre=(5.0, 0.0))
    check(hashi, "kim2003-ch4-three-girder.toml")


if __name__ == "__main__":
    main()
