"""hashi.vehicle, hashi.road and the per-mode residuals of hashi.modes, against the CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest

import hashi
import hashi.road
from conftest import EXAMPLES, cli


def cli_vehicle(hashi_bin, *arguments):
    return json.loads(cli(hashi_bin, "vehicle", *arguments, "--json").stdout)


@pytest.mark.parametrize("name", ["kim2003-veh-ex", "kim2003-two-axle", "tractor-semitrailer-3s2"])
def test_preset_vehicle_equals_the_cli(hashi_bin, name):
    printed = cli_vehicle(hashi_bin, "--preset", name)
    vehicle = hashi.vehicle(name)
    assert vehicle.name == printed["name"]
    assert vehicle.description == printed["description"]
    assert vehicle.dofs == printed["dofs"]
    assert vehicle.tyres == printed["tyres"]
    assert vehicle.mode_labels == printed["mode_labels"]
    assert vehicle.frequencies_hz.tolist() == printed["frequencies_hz"]
    assert vehicle.damping_ratios.tolist() == printed["damping_ratios"]
    assert vehicle.damped_frequencies_hz.tolist() == printed["damped_frequencies_hz"]
    assert vehicle.static_loads_n.tolist() == printed["static_wheel_loads_n"]
    assert vehicle.gross_weight_n == printed["gross_weight_n"]


def test_vehicle_matrices_give_its_frequencies():
    vehicle = hashi.vehicle("kim2003-veh-ex")
    n = len(vehicle.dofs)
    for matrix in (vehicle.mass, vehicle.stiffness, vehicle.damping):
        assert matrix.shape == (n, n) and matrix.dtype == np.float64
        np.testing.assert_allclose(matrix, matrix.T, rtol=0, atol=1e-9 * np.abs(matrix).max())
    # The undamped modes on a rigid road are those of (K, M): omega^2 = eig(M^-1 K).
    omega2 = np.sort(np.linalg.eigvals(np.linalg.solve(vehicle.mass, vehicle.stiffness)).real)
    np.testing.assert_allclose(np.sqrt(omega2) / (2 * np.pi), vehicle.frequencies_hz, rtol=1e-9)
    # Statics: the tyres carry the gross weight.
    assert vehicle.static_loads_n.sum() == pytest.approx(vehicle.gross_weight_n, rel=1e-12)


def test_vehicle_file_equals_the_cli(hashi_bin):
    path = EXAMPLES / "vehicles" / "kim2003-two-axle.toml"
    printed = cli_vehicle(hashi_bin, str(path))
    vehicle = hashi.vehicle(path)
    assert vehicle.frequencies_hz.tolist() == printed["frequencies_hz"]
    assert vehicle.static_loads_n.tolist() == printed["static_wheel_loads_n"]
    assert hashi.vehicle(str(path)).dofs == printed["dofs"]


def test_bad_vehicles_raise(tmp_path):
    with pytest.raises(ValueError, match="kim2003-two-axle"):
        hashi.vehicle("no-such-truck")
    bad = tmp_path / "bad.toml"
    bad.write_text((EXAMPLES / "vehicles" / "kim2003-two-axle.toml").read_text().replace("mass_kg = ", "mass_kg = -", 1))
    with pytest.raises(hashi.InputError) as raised:
        hashi.vehicle(bad)
    assert raised.value.file.endswith("bad.toml") and "mass_kg" in (raised.value.field or "")


def read_profile_csv(path):
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    return data[:, 0], data[:, 1:].T


@pytest.mark.parametrize(
    "python_arguments, cli_arguments",
    [
        ({"iso_class": "C", "seed": 3}, ["--class", "C", "--seed", "3"]),
        ({"power_law": (0.3, 0.05, 2.0), "seed": 7, "tracks": "identical"},
         ["--power-law", "0.3,0.05,2.0", "--seed", "7", "--tracks", "identical"]),
    ],
)
def test_generated_profile_equals_the_cli(hashi_bin, tmp_path, python_arguments, cli_arguments):
    out = tmp_path / "road.csv"
    cli(hashi_bin, "road", "generate", *cli_arguments, "--length", "60", "--spacing", "0.1", "--out", str(out))
    x_cli, z_cli = read_profile_csv(out)
    profile = hashi.road.generate(length_m=60.0, spacing_m=0.1, **python_arguments)
    assert profile.tracks.shape == (2, len(profile.x)) == z_cli.shape
    # The CSV holds x to 6 decimals and elevations to 10 significant digits.
    np.testing.assert_allclose(profile.x, x_cli, rtol=0, atol=5e-7)
    np.testing.assert_allclose(profile.tracks, z_cli, rtol=6e-10, atol=0)
    assert np.array_equal(profile.left, profile.tracks[0]) and np.array_equal(profile.right, profile.tracks[1])
    if python_arguments.get("tracks") == "identical":
        assert np.array_equal(profile.left, profile.right)
    else:
        assert not np.array_equal(profile.left, profile.right)


def test_analysis_equals_the_cli(hashi_bin, tmp_path):
    out = tmp_path / "road.csv"
    cli(hashi_bin, "road", "generate", "--class", "D", "--seed", "11", "--length", "150", "--out", str(out))
    printed = json.loads(cli(hashi_bin, "road", "analyse", str(out), "--spacing", "0.1", "--json").stdout)
    x, z = read_profile_csv(out)
    analysis = hashi.road.analyse(x, z, spacing_m=0.1)
    assert analysis.spacing_m == 0.1 and abs((analysis.samples - 1) * 0.1 - (x[-1] - x[0])) < 0.1
    records = [
        {"name": t.name, "iso_class": t.iso_class, "gd_n0_m3": t.gd_n0_m3, "rms_m": t.rms_m, "iri_m_per_km": t.iri_m_per_km}
        for t in analysis.tracks
    ]
    assert records == printed["tracks"]
    assert [t.iso_class for t in analysis.tracks] == ["D", "D"]
    # One track as a 1-D array is the same analysis as that row of a 2-D one.
    (single,) = hashi.road.analyse(x, z[1], spacing_m=0.1).tracks
    assert (single.name, single.rms_m, single.iri_m_per_km) == ("z_m", records[1]["rms_m"], records[1]["iri_m_per_km"])


def test_bad_samples_raise():
    x = np.linspace(0.0, 10.0, 101)
    with pytest.raises(ValueError, match="strictly increasing"):
        hashi.road.analyse(x[::-1], np.zeros(101))
    with pytest.raises(ValueError, match="samples per track"):
        hashi.road.analyse(x, np.zeros(100))
    gap = np.concatenate([x[:50], x[50:] + 2.0])  # 2.1 m between samples 49 and 50
    with pytest.raises(ValueError, match=r"sample 50: gap of 2\.\d+ m before x = 7 m exceeds the allowed 1 m"):
        hashi.road.analyse(gap, np.zeros(101))
    assert hashi.road.analyse(gap, 0.001 * np.sin(3.0 * gap), max_gap_m=2.5).tracks[0].rms_m > 0.0
    with pytest.raises(ValueError, match="sample 3 of `x_m`: 10000000 m is beyond ±1e6 m"):
        hashi.road.analyse(np.array([0.0, 1.0, 2.0, 1e7]), np.zeros(4), max_gap_m=2e7)
    wrong_units = np.zeros(101)
    wrong_units[7] = 2.0e6  # micrometres taken as metres
    with pytest.raises(ValueError, match="sample 7 of `z_m`: 2000000 m is beyond .*are the units right"):
        hashi.road.analyse(x, wrong_units)
    with pytest.raises(ValueError, match="iso_class"):
        hashi.road.generate(iso_class="Z", length_m=10.0)
    with pytest.raises(ValueError):
        hashi.road.generate(iso_class="A", power_law=(1.0, 0.05, 2.0), length_m=10.0)


def test_per_mode_residuals(in_root):
    modes = hashi.modes(hashi.Model.load("examples/kim2003-ch4-girder-beam.toml"))
    residuals = modes.residuals
    assert residuals.dtype == np.float64 and residuals.shape == (len(modes),)
    assert residuals.max() == pytest.approx(modes.max_relative_residual, rel=1e-12, abs=0)
    assert (residuals > 0).all() and (residuals < 1e-6).all()
