"""hashi.Study: threaded runs, picklable shards and their merge, and Dask, against `hashi mcs`."""

from __future__ import annotations

import json
import os
import pickle
import re
import signal
import threading
import time

import numpy as np
import pytest

import hashi
from conftest import EXAMPLES, STUDY, cli, small_study


@pytest.fixture(scope="module")
def study_file(tmp_path_factory):
    return small_study(tmp_path_factory.mktemp("study"), samples=3)


@pytest.fixture(scope="module")
def cli_study(hashi_bin, study_file, tmp_path_factory):
    """`hashi mcs` of the small study on one machine: its output folder."""
    out = tmp_path_factory.mktemp("cli-mcs")
    cli(hashi_bin, "mcs", str(study_file), "--out", str(out), "--no-plots", "--overwrite")
    return out


def test_run_equals_the_cli_byte_for_byte(study_file, cli_study):
    expected = (cli_study / "samples.csv").read_text()
    study = hashi.Study.load(study_file)
    assert study.job_count == 12
    for threads in (1, 2):
        result = study.run(threads=threads)
        assert result.csv() == expected, f"threads={threads}"
    assert len(result) == 12
    assert result.summary == json.loads((cli_study / "summary.json").read_text())


def test_written_folder_equals_the_cli(study_file, cli_study, tmp_path):
    result = hashi.Study.load(study_file).run(threads=2)
    result.write(tmp_path / "mcs", plots=False)
    for name in ["samples.csv", "summary.json", "convergence.csv", "probability_papers.csv", "shard.json"]:
        assert (tmp_path / "mcs" / name).read_bytes() == (cli_study / name).read_bytes(), name


def test_samples_are_numpy_columns(study_file):
    result = hashi.Study.load(study_file).run()
    samples = result.samples
    header = result.csv().splitlines()[0].split(",")
    assert list(samples) == header
    assert samples["sample"].dtype == np.int64 and samples["sample"].tolist() == [0] * 4 + [1] * 4 + [2] * 4
    assert samples["variant"][:4] == ["random", "40 kmh", "80 kmh", "no bump"]
    assert samples["road_seed"].dtype == np.uint64
    assert samples["speed_kmh"].dtype == np.float64 and samples["speed_kmh"][1] == 40.0
    # `no bump` does not use the bump height: an empty field, NaN.
    assert np.isnan(samples["bump_height_m"][3]) and not np.isnan(samples["bump_height_m"][0])
    assert samples["P1_impact_factor"].shape == (12,)
    pandas = pytest.importorskip("pandas")
    frame = result.to_pandas()
    assert isinstance(frame, pandas.DataFrame) and frame.shape == (12, len(header))


def test_shards_are_picklable_and_merge_to_the_whole(study_file, cli_study):
    study = hashi.Study.load(study_file)
    tasks = study.shards(5)
    assert [task.index for task in tasks] == [1, 2, 3, 4, 5]
    tasks = [pickle.loads(pickle.dumps(task)) for task in tasks]
    results = [pickle.loads(pickle.dumps(task())) for task in reversed(tasks)]
    merged = hashi.Study.merge(results)
    assert merged.csv() == (cli_study / "samples.csv").read_text()
    with pytest.raises(hashi.HashiError, match="every shard 1 to 5"):
        hashi.Study.merge(results[1:])
    with pytest.raises(hashi.HashiError, match="every shard 1 to 5"):
        hashi.Study.merge(results + results[:1])


def test_a_shard_equals_the_cli_shard(hashi_bin, study_file, tmp_path):
    out = tmp_path / "shard"
    cli(hashi_bin, "mcs", str(study_file), "--shard", "2/3", "--out", str(out), "--no-plots")
    fingerprint, text = hashi.Study.load(study_file).run_shard(2, 3)
    assert text == (out / "samples.csv").read_text()
    assert fingerprint == json.loads((out / "shard.json").read_text())["fingerprint"]


def test_merge_refuses_a_changed_study(study_file, tmp_path):
    copy = tmp_path / "study.toml"
    copy.write_text(study_file.read_text())
    results = [task() for task in hashi.Study.load(copy).shards(2)]
    copy.write_text(copy.read_text().replace("seed = 2003", "seed = 2004"))
    with pytest.raises(hashi.HashiError, match="not a shard of"):
        hashi.Study.merge(results)


def test_ctrl_c_stops_a_study_within_a_second():
    """SIGINT during a study (the whole 100-sample example on one thread, several seconds)
    raises KeyboardInterrupt promptly."""
    study = hashi.Study.load(STUDY)
    # A process started in the background by a non-interactive shell inherits SIGINT ignored,
    # and Python then installs no handler (the SIGINT would be lost): install Python's own.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    started = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        study.run(threads=1)
    elapsed = time.monotonic() - started
    timer.join()
    signal.signal(signal.SIGINT, previous)
    assert elapsed < 1.5, elapsed


def test_study_input_error(tmp_path):
    bad = tmp_path / "study.toml"
    bad.write_text('scenario = "missing.toml"\nsamples = 3\nseed = 1\n')
    with pytest.raises(hashi.InputError) as caught:
        hashi.Study.load(bad)
    assert "missing.toml" in str(caught.value)


def test_design_loads_study_equals_the_cli(hashi_bin, tmp_path):
    """A study file with [design_loads] (examples/kim2003-ch4-design-loads-mcs.toml, 3
    samples): the design effects and each variant's ratios in Study.run's summary, in
    Study.merge's and in a resumed folder's are those of `hashi mcs`'s summary.json."""
    text = (EXAMPLES / "kim2003-ch4-design-loads-mcs.toml").read_text()
    text = re.sub(r"(?m)^samples = \d+", "samples = 3", text)
    text = re.sub(r'(?m)^scenario = "', f'scenario = "{EXAMPLES}/', text)
    study_file = tmp_path / "study.toml"
    study_file.write_text(text)
    out = tmp_path / "cli"
    cli(hashi_bin, "mcs", str(study_file), "--out", str(out), "--no-plots")
    expected = json.loads((out / "summary.json").read_text())
    assert expected["design_loads"]["outputs"]["midspan_moment"]["codes"][0]["code"] == "hl93"
    ratios = expected["variants"][0]["outputs"]["midspan_moment"]["design_loads"][0]
    assert ratios["maximum"]["samples"] == 3 and ratios["minimum"] is None
    study = hashi.Study.load(study_file)
    assert study.run(threads=2).summary == expected
    merged = hashi.Study.merge([task() for task in study.shards(2)])
    assert merged.summary == expected
    assert study.run(resume_dir=out, plots=False).summary == expected
