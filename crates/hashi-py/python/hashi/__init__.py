"""Hashi: vehicle-bridge interaction in Python.

The engine of the ``hashi`` command-line program as a library: load a scenario, compute its
modes, run a transit and get numpy arrays; run Monte Carlo studies on threads, split them into
picklable shard tasks, or run them on a Dask cluster (:mod:`hashi.dask`); describe a vehicle
(:func:`vehicle`) and generate or analyse road profiles (:mod:`hashi.road`).

Units are SI throughout: m, s, kg, N, Hz; speeds in the input files in km/h; vibration levels
in dB re 1e-5 m/s².

>>> import hashi
>>> scenario = hashi.Scenario.load("examples/kim2003-ch4-three-axle-transit.toml")
>>> result = hashi.run(scenario)
>>> result.histories["midspan"].max()          # m, up positive
>>> result.summary["outputs"]["midspan"]["dif"]

Long calls release the GIL, report to an optional ``progress(phase, done, total)`` callback
about every 0.1 s, and stop on Ctrl-C (KeyboardInterrupt).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Optional

from ._hashi import (
    HashiError,
    InputError,
    Model,
    ModelError,
    Modes,
    Scenario,
    SolverError,
    Spectrum,
    Study,
    StudyResult,
    TransitResult,
    Vehicle,
    __version__,
    modes,
    run,
    spectrum,
    vehicle,
)
from . import road

__all__ = [
    "HashiError",
    "InputError",
    "Model",
    "ModelError",
    "Modes",
    "Scenario",
    "ShardResult",
    "ShardTask",
    "SolverError",
    "Spectrum",
    "Study",
    "StudyResult",
    "TransitResult",
    "Vehicle",
    "__version__",
    "modes",
    "road",
    "run",
    "spectrum",
    "vehicle",
]


@dataclass(frozen=True)
class ShardResult:
    """The rows of one shard of a study (what ``hashi mcs --shard index/count`` writes).

    ``samples_text`` is the shard's samples.csv (header and rows); ``fingerprint`` is the
    study's (16 hex digits), checked by :meth:`Study.merge`.
    """

    study_path: str
    index: int
    count: int
    fingerprint: str
    samples_text: str


@dataclass(frozen=True)
class ShardTask:
    """One shard of a study as a picklable task: the study file's path and the shard's place
    (``index`` of ``count``, 1-based, the jobs ``hashi mcs --shard index/count`` runs).

    Calling it loads the study (the files must be at the same path where it runs), runs the
    shard's jobs on ``threads`` worker threads (None: one per core) and returns a
    :class:`ShardResult`. Made by :meth:`Study.shards`; the results go to :meth:`Study.merge`.
    """

    study_path: str
    index: int
    count: int
    threads: Optional[int] = 1

    def __call__(self) -> ShardResult:
        study = Study.load(os.fspath(self.study_path))
        fingerprint, text = study.run_shard(self.index, self.count, threads=self.threads)
        return ShardResult(self.study_path, self.index, self.count, fingerprint, text)
