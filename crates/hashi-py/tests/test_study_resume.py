"""Study.run(resume_dir=...): continuing a `hashi mcs` folder as `hashi mcs --resume` does."""

from __future__ import annotations

import json
import shutil

import pytest

import hashi
from conftest import cli, small_study


@pytest.fixture(scope="module")
def study_file(tmp_path_factory):
    return small_study(tmp_path_factory.mktemp("resume-study"), samples=3)


@pytest.fixture(scope="module")
def complete(hashi_bin, study_file, tmp_path_factory):
    """The uninterrupted `hashi mcs` folder of the small study (12 jobs)."""
    out = tmp_path_factory.mktemp("resume-cli") / "mcs"
    cli(hashi_bin, "mcs", str(study_file), "--out", str(out), "--no-plots", "--threads", "2")
    return out


def interrupted(complete, directory, rows, torn=""):
    """A copy of the complete folder whose samples.csv keeps the header and `rows` rows, then
    `torn` (a line without its line break, as a kill leaves it)."""
    shutil.copytree(complete, directory)
    lines = (complete / "samples.csv").read_text().splitlines(keepends=True)
    (directory / "samples.csv").write_text("".join(lines[: 1 + rows]) + torn)
    return lines


def test_resume_completes_the_cli_folder_byte_for_byte(study_file, complete, tmp_path):
    lines = interrupted(complete, tmp_path / "mcs", rows=4, torn="1,random,12")
    result = hashi.Study.load(study_file).run(threads=2, resume_dir=tmp_path / "mcs", plots=False)
    expected = (complete / "samples.csv").read_bytes()
    assert (tmp_path / "mcs" / "samples.csv").read_bytes() == expected
    assert result.csv().encode() == expected and len(result) == len(lines) - 1 == 12
    for name in ["summary.json", "convergence.csv", "probability_papers.csv", "shard.json"]:
        assert (tmp_path / "mcs" / name).read_bytes() == (complete / name).read_bytes(), name


def test_an_edited_kept_row_is_refused(study_file, complete, tmp_path):
    lines = interrupted(complete, tmp_path / "mcs", rows=5)
    fields = lines[1].rstrip("\n").split(",")
    fields[-1] = repr(float(fields[-1]) + 1e-3) if fields[-1] else "1.0"
    kept = "".join([lines[0], ",".join(fields) + "\n", *lines[2:6]])
    (tmp_path / "mcs" / "samples.csv").write_text(kept)
    with pytest.raises(hashi.HashiError, match="edited or damaged"):
        hashi.Study.load(study_file).run(threads=2, resume_dir=tmp_path / "mcs", plots=False)
    # Nothing was appended to the refused folder.
    assert (tmp_path / "mcs" / "samples.csv").read_text() == kept


def test_another_studys_folder_is_refused(study_file, complete, tmp_path):
    interrupted(complete, tmp_path / "mcs", rows=2)
    record = json.loads((tmp_path / "mcs" / "shard.json").read_text())
    record["fingerprint"] = "0" * 16
    (tmp_path / "mcs" / "shard.json").write_text(json.dumps(record))
    with pytest.raises(hashi.HashiError, match="other inputs"):
        hashi.Study.load(study_file).run(resume_dir=tmp_path / "mcs", plots=False)


def test_rows_are_kept_as_they_finish(study_file, complete, tmp_path):
    """A run stopped after its first new row leaves that row in samples.csv; resuming again
    completes the folder as the CLI's."""
    interrupted(complete, tmp_path / "mcs", rows=3)

    class Stop(Exception):
        pass

    def stop_after_a_row(phase, done, total):
        if phase == "samples" and done > 3:
            raise Stop

    study = hashi.Study.load(study_file)
    with pytest.raises(Stop):
        study.run(threads=1, resume_dir=tmp_path / "mcs", progress=stop_after_a_row, plots=False)
    rows = len((tmp_path / "mcs" / "samples.csv").read_text().splitlines()) - 1
    assert 3 < rows < 12
    study.run(threads=2, resume_dir=tmp_path / "mcs", plots=False)
    assert (tmp_path / "mcs" / "samples.csv").read_bytes() == (complete / "samples.csv").read_bytes()


def test_an_empty_folder_starts_afresh(study_file, complete, tmp_path):
    result = hashi.Study.load(study_file).run(resume_dir=tmp_path / "fresh", plots=False)
    assert (tmp_path / "fresh" / "samples.csv").read_bytes() == (complete / "samples.csv").read_bytes()
    assert result.csv() == (complete / "samples.csv").read_text()
