"""hashi.run, hashi.modes, hashi.spectrum and the errors, against the command-line program."""

from __future__ import annotations

import json

import numpy as np
import pytest

import hashi
from conftest import TRANSIT, cli


@pytest.fixture(scope="module")
def cli_run(hashi_bin, tmp_path_factory):
    """`hashi run` of the chapter-4 transit: (folder, summary printed by --json)."""
    out = tmp_path_factory.mktemp("cli-run")
    done = cli(hashi_bin, "run", TRANSIT, "--out", str(out), "--json", "--no-plots")
    return out, json.loads(done.stdout)


@pytest.fixture(scope="module")
def result(request):
    import os

    from conftest import ROOT

    here = os.getcwd()
    os.chdir(ROOT)
    try:
        return hashi.run(hashi.Scenario.load(TRANSIT))
    finally:
        os.chdir(here)


def test_summary_equals_the_cli(cli_run, result):
    out, printed = cli_run
    assert result.summary == printed
    assert result.summary == json.loads((out / "summary.json").read_text())
    assert result.wheels == printed["wheels"]
    assert result.warnings == [warning["message"] for warning in printed["warnings"]]


def test_written_folder_equals_the_cli(cli_run, result, tmp_path, in_root):
    out, _ = cli_run
    result.write(tmp_path / "run", plots=False)
    for name in ["histories.csv", "summary.json", "inputs/kim2003-ch4-three-axle-transit.toml"]:
        assert (tmp_path / "run" / name).read_bytes() == (out / name).read_bytes(), name


def test_histories_are_numpy_and_match_the_csv(cli_run, result):
    out, _ = cli_run
    t = result.time_s
    assert isinstance(t, np.ndarray) and t.dtype == np.float64 and t.ndim == 1
    assert t.shape == (result.summary["steps"] + 1,)
    assert not t.flags.writeable
    lines = (out / "histories.csv").read_text().splitlines()
    header = lines[0].split(",")
    assert header[0] == "time_s" and header[1:] == list(result.histories)
    table = np.loadtxt(out / "histories.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(table[:, 0], t, rtol=0, atol=1e-9)
    for column, (name, values) in enumerate(result.histories.items(), start=1):
        assert values.dtype == np.float64 and values.shape == t.shape, name
        assert not values.flags.writeable, name
        # The CSV holds 10 significant digits.
        np.testing.assert_allclose(values, table[:, column], rtol=1e-9, atol=1e-300, err_msg=name)
    midspan = result.histories["midspan"]
    assert midspan.min() == result.summary["outputs"]["midspan"]["min_dynamic"]
    assert midspan.max() == result.summary["outputs"]["midspan"]["max_dynamic"]


def test_cli_npy_histories_are_the_python_histories_bit_for_bit(hashi_bin, result, tmp_path):
    """`hashi run --npy` writes histories/NAME.npy per column of histories.csv (float64,
    exact, unlike the CSV's 10 digits): the same bits as hashi.run's arrays (one engine call)."""
    out = tmp_path / "npy-run"
    cli(hashi_bin, "run", TRANSIT, "--out", str(out), "--no-plots", "--npy")
    folder = out / "histories"
    names = ["time_s", *result.histories]
    assert sorted(path.stem for path in folder.glob("*.npy")) == sorted(names)
    time_s = np.load(folder / "time_s.npy")
    assert time_s.dtype == np.float64 and time_s.tobytes() == result.time_s.tobytes()
    for name, values in result.histories.items():
        loaded = np.load(folder / f"{name}.npy")
        assert loaded.dtype == np.float64 and loaded.shape == values.shape, name
        assert loaded.tobytes() == values.tobytes(), name


def test_to_pandas(result):
    pandas = pytest.importorskip("pandas")
    frame = result.to_pandas()
    assert isinstance(frame, pandas.DataFrame)
    assert frame.index.name == "time_s" and list(frame.columns) == list(result.histories)
    assert frame["midspan"].to_numpy().tobytes() == result.histories["midspan"].tobytes()


def test_progress_is_reported(in_root):
    reports = []
    hashi.run(hashi.Scenario.load(TRANSIT), progress=lambda *report: reports.append(report))
    phases = [phase for phase, _, _ in reports]
    assert phases[0] == "assembly" and "transit" in phases
    assert reports[-1][0] == "transit" and reports[-1][1] == reports[-1][2]
    # Rarely: at most about every 0.1 s and at the phases' ends, not every step.
    assert len(reports) < 100


def test_an_exception_in_the_callback_stops_the_run(in_root):
    def callback(phase, done, total):
        if phase == "transit":
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        hashi.run(hashi.Scenario.load(TRANSIT), progress=callback)


def test_modes_equal_the_cli(hashi_bin, in_root):
    model_file = "examples/kim2003-ch4-girder-beam.toml"
    printed = json.loads(cli(hashi_bin, "modes", model_file, "--json").stdout)
    modes = hashi.modes(hashi.Model.load(model_file))
    assert modes.frequencies_hz.dtype == np.float64
    assert modes.frequencies_hz.tolist() == printed["frequencies_hz"]
    assert modes.labels == printed["mode_labels"]
    assert modes.damping_ratios.tolist() == printed["damping_ratios"]
    assert modes.max_relative_residual == printed["max_relative_residual"]
    assert modes.method == printed["method"]
    assert modes.shapes.shape == (printed["equations"], printed["count"])
    assert len(modes) == printed["count"]
    fewer = hashi.modes(hashi.Model.load(model_file), count=3)
    assert fewer.frequencies_hz.tolist() == printed["frequencies_hz"][:3]
    below = hashi.modes(hashi.Model.load(model_file), up_to_hz=10.0)
    assert (below.frequencies_hz <= 10.0).all() and len(below) >= 1


def test_modes_of_a_scenario_are_the_runs(in_root, result):
    modes = hashi.modes(hashi.Scenario.load(TRANSIT))
    assert len(modes) == result.summary["modes"]
    assert modes.frequencies_hz.max() == result.summary["highest_mode_hz"]
    assert modes.shapes.shape[1] == len(modes)


def test_spectrum_equals_the_cli(cli_run, result, hashi_bin):
    out, _ = cli_run
    printed = json.loads(
        cli(hashi_bin, "spectrum", str(out / "histories.csv"), "--column", "midspan_acceleration", "--json").stdout
    )
    dt = result.summary["time_step_s"]
    spectrum = hashi.spectrum(result.histories["midspan_acceleration"], dt)
    assert spectrum.psd.dtype == np.float64 and spectrum.psd.shape == spectrum.frequencies_hz.shape
    # The CLI reads the CSV (10 significant digits), so the levels agree closely, not bitwise.
    assert spectrum.vl_db == pytest.approx(printed["vl_db"], abs=1e-6)
    assert spectrum.oal_db == pytest.approx(printed["oal_db"], abs=1e-6)
    assert spectrum.rms == pytest.approx(printed["rms"], rel=1e-7)
    assert spectrum.dominant_frequency_hz == pytest.approx(printed["dominant_frequency_hz"], rel=1e-9)
    levels = [band["level_db"] for band in printed["third_octave"]]
    assert len(spectrum.band_levels_db) == len(levels)
    for ours, theirs in zip(spectrum.band_levels_db, levels):
        assert (np.isnan(ours) and theirs is None) or ours == pytest.approx(theirs, abs=1e-6)
    weighted = hashi.spectrum(result.histories["midspan_acceleration"], dt, weighting="wk")
    assert weighted.vl_db != spectrum.vl_db
    with pytest.raises(ValueError):
        hashi.spectrum([0.0, 1.0], dt, weighting="xx")


def test_jis_vertical_weighting_attenuates_a_63_hz_sine_by_the_standards_18_db():
    # JIS C 1510 vertical characteristic: -18 dB at 63 Hz (whole dB; see
    # crates/hashi-core/tests/data/jis-c-1510-vertical-octaves.json for the source). A 10 s sine
    # of whole periods at 1 kHz puts all its power in one bin, so the weighted level is the
    # unweighted one plus the weighting's gain there, within the table's rounding (0.5 dB).
    dt = 1e-3
    t = np.arange(10000) * dt
    signal = 0.1 * np.sin(2 * np.pi * 63.0 * t)
    plain = hashi.spectrum(signal, dt)
    weighted = hashi.spectrum(signal, dt, weighting="jis_vertical")
    assert weighted.vl_db - plain.vl_db == pytest.approx(-18.0, abs=0.5)


def test_input_error_has_its_location(tmp_path, hashi_bin):
    bad = tmp_path / "bad.toml"
    bad.write_text("title = 'x'\n[bridge]\nbogus = 1\n")
    with pytest.raises(hashi.InputError) as caught:
        hashi.Scenario.load(bad)
    error = caught.value
    assert isinstance(error, hashi.HashiError)
    assert error.file == str(bad) and error.line == 3 and error.column == 1
    assert "unknown field `bogus`" in error.message
    printed = cli(hashi_bin, "run", str(bad), check=False)
    assert printed.returncode != 0
    assert printed.stderr.strip() == f"error: {error}"


def test_input_error_names_the_field(tmp_path):
    from conftest import ROOT

    source = (ROOT / TRANSIT).read_text()
    broken = source.replace("spans_m = [40.4]", "spans_m = [-40.4]", 1)
    assert broken != source, "the example changed: update this test"
    with pytest.raises(hashi.InputError) as caught:
        hashi.Scenario.from_toml(broken, base_dir=ROOT / "examples", name="broken.toml")
    error = caught.value
    assert error.file == str(ROOT / "examples" / "broken.toml")
    assert error.field is not None and "spans_m" in error.field
    assert error.line is not None


def test_from_toml_equals_load(in_root):
    from conftest import ROOT

    text = (ROOT / TRANSIT).read_text()
    scenario = hashi.Scenario.from_toml(text, base_dir="examples", name="kim2003-ch4-three-axle-transit.toml")
    ours = hashi.run(scenario).summary
    theirs = hashi.run(hashi.Scenario.load(TRANSIT)).summary
    assert ours == theirs


def test_with_values_is_a_modified_copy(in_root):
    scenario = hashi.Scenario.load(TRANSIT)
    base = hashi.run(scenario).summary
    faster = scenario.with_values({"vehicles[0].speed_kmh": 80})
    changed = hashi.run(faster).summary
    assert changed["outputs"]["midspan"]["dif"] != base["outputs"]["midspan"]["dif"]
    assert hashi.run(scenario).summary == base, "the original is unchanged"
    with pytest.raises(hashi.InputError) as caught:
        scenario.with_values({"vehicles[0].speed_kmh": -5.0})
    assert caught.value.line is None and "speed_kmh" in str(caught.value)
