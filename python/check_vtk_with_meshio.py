"""Reads the VTK files of `hashi modes --vtk` and `hashi run --vtk` with meshio (an independent
reader) and checks them.

Usage: python3 python/check_vtk_with_meshio.py PATH/TO/hashi

For the Gmsh deck slab example (examples/gmsh-plate-deck-modes.toml) and a girder bridge
(examples/kim2003-ch4-three-girder.toml): every mode file listed in modes.pvd opens, has the same
points and cells, a (points x 3) `displacement` array and a `group` id per cell within the legend;
the .pvd's frequencies are those printed by `hashi modes --json`; and mode 1 of the simply
supported slab has its largest vertical displacement at the centre (5 m, 0 m), as the Navier
mode sin(pi x / a) sin(pi y / b) does.

For the transit animation of the teaching sprung mass (examples/teaching-sprung-mass-beam.toml):
transit.pvd lists frames at increasing simulated times, part 0 the bridge and part 1 the
vehicles; its first and last frames and the frame nearest mid-transit open; the bridge has the
beam's 31 nodes and 30 lines in every frame, the vehicles one point per marker of transit.json
(the tyre and the mass); `displacement` is a finite (points x 3) array, zero at t = 0 (the
bridge starts at rest) and non-zero mid-transit; the tyre's x is where it was at t = 0 plus
v t (20 m/s) and its wheel load is finite.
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


def check_transit(hashi, example, bridge_points, bridge_lines, speed):
    with tempfile.TemporaryDirectory() as directory:
        subprocess.run(
            [hashi, "run", str(ROOT / "examples" / example), "--out", directory, "--no-plots", "--vtk"],
            capture_output=True, text=True, check=True)
        paraview = Path(directory) / "paraview"
        collection = (paraview / "transit.pvd").read_text()
        entries = re.findall(r'<DataSet timestep="([^"]+)" group="" part="(\d)" file="([^"]+)"/>', collection)
        assert entries and len(entries) % 2 == 0, len(entries)
        frames = []
        for (time, part, bridge), (time_vehicles, part_vehicles, vehicles) in zip(entries[::2], entries[1::2]):
            assert (part, part_vehicles) == ("0", "1") and time == time_vehicles, (part, part_vehicles)
            frames.append((float(time), bridge, vehicles))
        times = [frame[0] for frame in frames]
        assert all(b > a for a, b in zip(times, times[1:])), "frame times increase"
        legend = json.loads((paraview / "transit.json").read_text())
        markers = legend["vehicles"]["markers"]
        middle = min(range(len(frames)), key=lambda i: abs(times[i] - times[-1] / 2))
        start_x = None
        for index in sorted({0, middle, len(frames) - 1}):
            time, bridge_file, vehicles_file = frames[index]
            bridge = meshio.read(paraview / bridge_file)
            assert len(bridge.points) == bridge_points, len(bridge.points)
            assert {c.type: len(c.data) for c in bridge.cells} == {"line": bridge_lines}
            displacement = bridge.point_data["displacement"]
            assert displacement.shape == (bridge_points, 3) and np.isfinite(displacement).all()
            largest = np.abs(displacement).max()
            if index == 0:
                assert time == 0.0 and largest == 0.0, (time, largest)
            if index == middle:
                assert largest > 1e-4, f"mid-transit (t = {time} s) displacement {largest} m"
                mid_transit = largest
            vehicles = meshio.read(paraview / vehicles_file)
            assert len(vehicles.points) == len(markers), (len(vehicles.points), len(markers))
            assert np.isfinite(vehicles.points).all()
            kind = vehicles.point_data["kind"]
            assert set(kind.tolist()) <= {0, 1}
            tyre = int(np.flatnonzero(kind == 0)[0])
            assert np.isfinite(vehicles.point_data["wheel_load"]).all()
            x = vehicles.points[tyre, 0]
            start_x = x if start_x is None else start_x
            assert abs(x - (start_x + speed * time)) < 1e-9, (x, start_x, time)
        print(f"ok   {example}: {len(frames)} frames to t = {times[-1]} s, {bridge_points} bridge points, "
              f"{len(markers)} vehicle markers, mid-transit |D| max {mid_transit:.3e} m")


def main():
    hashi = sys.argv[1]
    check(hashi, "gmsh-plate-deck-modes.toml", centre=(5.0, 0.0))
    check(hashi, "kim2003-ch4-three-girder.toml")
    check_transit(hashi, "teaching-sprung-mass-beam.toml", bridge_points=31, bridge_lines=30, speed=20.0)


if __name__ == "__main__":
    main()
