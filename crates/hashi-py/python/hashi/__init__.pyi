"""Type stubs of the hashi package. Units: SI (m, s, kg, N, Hz); levels in dB re 1e-5 m/s²."""

import os
from dataclasses import dataclass
from typing import Any, Callable, Literal, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from . import road as road

__version__: str

PathLike = Union[str, os.PathLike[str]]
Phase = Literal["assembly", "eigen_analysis", "static_solutions", "transit", "samples", "cases"]
ProgressCallback = Callable[[Phase, int, Optional[int]], Any]
"""`progress(phase, done, total)`: called about every 0.1 s and at each phase's start and end;
raising from it (e.g. KeyboardInterrupt) stops the work and propagates."""

class HashiError(Exception):
    """The base of every error Hashi raises."""

class InputError(HashiError):
    """An error in an input file, located; str() is the command line's message."""

    file: str
    """The file."""
    line: Optional[int]
    """1-based line, when known."""
    column: Optional[int]
    """1-based column, when known."""
    field: Optional[str]
    """Dotted path of the field at fault (e.g. `bridge.continuous_beam.spans_m[1]`), when known."""
    message: str
    """What is wrong."""

class ModelError(HashiError):
    """The bridge or vehicle model cannot be analysed (not connected, unstable, no modes, ...)."""

class SolverError(HashiError):
    """A numerical failure: eigen-analysis, factorisation, time stepping, a non-finite result."""

class Scenario:
    """A validated scenario (the TOML file of `hashi run`)."""

    @staticmethod
    def load(path: PathLike) -> Scenario:
        """Reads and validates a scenario file; raises InputError with its location."""
    @staticmethod
    def from_toml(text: str, base_dir: Optional[PathLike] = None, name: str = "<string>.toml") -> Scenario:
        """Validates scenario text; `base_dir` (default ".") resolves relative paths, `base_dir/name`
        names it in errors."""
    @property
    def path(self) -> str: ...
    @property
    def title(self) -> str: ...
    @property
    def vehicles(self) -> list[str]:
        """The vehicles' names."""
    @property
    def outputs(self) -> list[str]:
        """The outputs' names."""

class Model:
    """A validated model file (the TOML file of `hashi modes`)."""

    @staticmethod
    def load(path: PathLike) -> Model:
        """Reads and validates a model file; raises InputError with its location."""
    @property
    def path(self) -> str: ...
    @property
    def title(self) -> str: ...

class Modes:
    """The modes of a model or a scenario's bridge."""

    frequencies_hz: npt.NDArray[np.float64]
    """Natural frequencies (Hz), increasing, shape (modes,)."""
    eigenvalues: npt.NDArray[np.float64]
    """λ = ω² (rad²/s²), shape (modes,)."""
    shapes: npt.NDArray[np.float64]
    """M-orthonormal mode shapes, shape (equations, modes)."""
    labels: list[str]
    """Each mode's motion in words (`vertical bending 1`, ...)."""
    damping_ratios: Optional[npt.NDArray[np.float64]]
    """Damping ratio of each mode (-), from the file's [damping]."""
    residuals: npt.NDArray[np.float64]
    """Each mode's relative residual |K φ - λ M φ| / |K φ| (Euclidean norms, λ in rad²/s², φ
    M-orthonormal; dimensionless), shape (modes,); its maximum is `max_relative_residual`."""
    max_relative_residual: float
    """Largest |K φ - λ M φ| / |K φ|."""
    max_orthonormality_error: float
    """Largest |(Φᵀ M Φ - I)ij|."""
    method: Literal["dense", "lanczos"]
    equations: int
    """Equations of the model (rows of `shapes`)."""
    sturm_check: tuple[float, int, int]
    """(shift in rad²/s², eigenvalues below it by inertia, modes computed below it)."""
    def __len__(self) -> int: ...

def modes(
    model_or_scenario: Union[Model, Scenario],
    count: Optional[int] = None,
    up_to_hz: Optional[float] = None,
    method: Optional[Literal["automatic", "dense", "lanczos"]] = None,
    progress: Optional[ProgressCallback] = None,
) -> Modes:
    """The lowest `count` modes, or all below `up_to_hz` (Hz); default: the file's [modes]
    (a model file without one: 10). Releases the GIL; Ctrl-C raises KeyboardInterrupt."""

class Vehicle:
    """A vehicle on its own, as `hashi vehicle` describes it (modes on a rigid road)."""

    name: str
    description: str
    dofs: list[str]
    """DOF names (bounce in m, roll/pitch in rad): the rows and columns of the matrices."""
    tyres: list[str]
    static_loads_n: npt.NDArray[np.float64]
    """Static load of each tyre (N, compression positive), shape (tyres,)."""
    gross_weight_n: float
    """Gross weight (N)."""
    frequencies_hz: npt.NDArray[np.float64]
    """Undamped natural frequencies on a rigid road (Hz), ascending, shape (dofs,)."""
    damping_ratios: npt.NDArray[np.float64]
    """Each mode's damping ratio (-)."""
    damped_frequencies_hz: npt.NDArray[np.float64]
    """Each mode's damped natural frequency (Hz; 0 when overdamped)."""
    mode_labels: list[str]
    """Each mode's motion in words (`bounce`, `pitch`, `front axle hop`, ...)."""
    mass: npt.NDArray[np.float64]
    """M (kg, kg m²), shape (dofs, dofs)."""
    stiffness: npt.NDArray[np.float64]
    """K on a rigid road, suspensions and tyres (N/m, N m/rad), shape (dofs, dofs)."""
    damping: npt.NDArray[np.float64]
    """C on a rigid road (N s/m, N m s/rad), shape (dofs, dofs)."""

def vehicle(preset_or_path: PathLike) -> Vehicle:
    """A preset (`hashi vehicle --list`, e.g. `kim2003-veh-ex`) or a vehicle file (TOML).
    Raises InputError (bad file), ValueError (neither a preset nor a file), ModelError."""

class TransitResult:
    """The results of a transit."""

    @property
    def time_s(self) -> npt.NDArray[np.float64]:
        """Times (s), read-only, shape (steps + 1,)."""
    @property
    def histories(self) -> dict[str, npt.NDArray[np.float64]]:
        """Column name of histories.csv -> read-only float64 history (m, m/s, m/s², N, N m)."""
    @property
    def summary(self) -> dict[str, Any]:
        """The same dict as summary.json of `hashi run`."""
    @property
    def wheels(self) -> list[dict[str, Any]]:
        """Per tyre: static load W (N), extreme loads (N), DLC (-), tension/airborne steps."""
    @property
    def warnings(self) -> list[str]: ...
    @property
    def modes(self) -> tuple[int, float]:
        """(retained modes, highest retained frequency in Hz)."""
    def to_pandas(self) -> Any:
        """The histories as a pandas DataFrame indexed by time_s."""
    def write(self, directory: PathLike, plots: bool = True) -> None:
        """Writes the folder of `hashi run --out DIR` (histories.csv, summary.json, inputs/, plots/)."""

def run(scenario: Scenario, progress: Optional[ProgressCallback] = None) -> TransitResult:
    """Runs the scenario's transit as `hashi run` does. Releases the GIL; Ctrl-C raises
    KeyboardInterrupt; errors: InputError, ModelError, SolverError."""

class Spectrum:
    """Spectrum and levels of a signal."""

    frequencies_hz: npt.NDArray[np.float64]
    """Periodogram bins (Hz)."""
    psd: npt.NDArray[np.float64]
    """Power spectral density (unit²/Hz)."""
    resolution_hz: float
    dominant_frequency_hz: Optional[float]
    rms: float
    """RMS of the weighted signal, mean removed (signal unit)."""
    vl_db: float
    """Vibration level (dB re 1e-5 m/s²)."""
    oal_db: float
    """Overall level of the 1/3-octave bands (dB)."""
    band_centres_hz: npt.NDArray[np.float64]
    """1/3-octave band centres, 1-100 Hz."""
    band_rms: npt.NDArray[np.float64]
    band_levels_db: npt.NDArray[np.float64]
    """Band levels (dB re 1e-5; NaN for an empty band)."""
    weighting: Literal["none", "wk", "wd", "jis_vertical"]

def spectrum(
    signal: Union[Sequence[float], npt.NDArray[np.float64]], dt: float, weighting: Literal["none", "wk", "wd", "jis_vertical"] = "none"
) -> Spectrum:
    """PSD, RMS, VL, 1/3-octave levels and OAL of `signal` sampled every `dt` s (as `hashi spectrum`)."""

class Study:
    """A validated Monte Carlo study (the TOML file of `hashi mcs`)."""

    @staticmethod
    def load(path: PathLike) -> Study:
        """Reads and validates a study file and its scenario; raises InputError."""
    @property
    def path(self) -> str:
        """The study file (absolute)."""
    @property
    def title(self) -> str: ...
    @property
    def job_count(self) -> int:
        """samples × variants."""
    @property
    def fingerprint(self) -> str:
        """16 hex digits: everything the rows depend on."""
    def csv_header(self) -> str: ...
    def run(
        self,
        threads: Optional[int] = None,
        progress: Optional[ProgressCallback] = None,
        resume_dir: Optional[PathLike] = None,
        plots: bool = True,
    ) -> StudyResult:
        """Runs every job on `threads` threads (default: one per core; rows do not depend on it).
        With `resume_dir`: continues that folder of `hashi mcs` / `StudyResult.write` as
        `hashi mcs --resume` does (fingerprint, kept rows checked and three run again, torn last
        line dropped, rows appended as jobs finish; then summary, tables and, with `plots`,
        plots); refused folders or rows raise HashiError."""
    def run_shard(
        self, index: int, count: int, threads: Optional[int] = None, progress: Optional[ProgressCallback] = None
    ) -> tuple[str, str]:
        """Runs shard index/count (1-based); returns (fingerprint, the shard's samples.csv text)."""
    def shards(self, count: int, threads: Optional[int] = 1) -> list[ShardTask]:
        """`count` picklable shard tasks (as `hashi mcs --shard i/count`)."""
    @staticmethod
    def merge(results: Sequence[ShardResult]) -> StudyResult:
        """Combines every shard's result once (as `hashi mcs merge`)."""

class StudyResult:
    """A study's samples.csv and what is computed from it."""

    def csv(self) -> str:
        """samples.csv, byte for byte that of `hashi mcs`."""
    @property
    def samples(self) -> dict[str, Union[npt.NDArray[Any], list[Any]]]:
        """Columns: sample (int64), variant (list[str]), road seeds (uint64), others float64 (NaN: empty)."""
    @property
    def summary(self) -> dict[str, Any]:
        """The same dict as summary.json of `hashi mcs`."""
    def to_pandas(self) -> Any: ...
    def write(self, directory: PathLike, plots: bool = True) -> None:
        """Writes the folder of `hashi mcs --out DIR`."""
    def __len__(self) -> int: ...

@dataclass(frozen=True)
class ShardResult:
    study_path: str
    index: int
    count: int
    fingerprint: str
    samples_text: str

@dataclass(frozen=True)
class ShardTask:
    study_path: str
    index: int
    count: int
    threads: Optional[int] = 1
    def __call__(self) -> ShardResult: ...
