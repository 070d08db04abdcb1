from dataclasses import dataclass
from typing import Literal, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

@dataclass(frozen=True)
class Profile:
    """x (m, shape (samples,)) and tracks (m, up positive, shape (2, samples): left, right)."""

    x: npt.NDArray[np.float64]
    tracks: npt.NDArray[np.float64]
    @property
    def left(self) -> npt.NDArray[np.float64]: ...
    @property
    def right(self) -> npt.NDArray[np.float64]: ...

@dataclass(frozen=True)
class TrackAnalysis:
    name: str
    iso_class: str
    """ISO 8608 class of the fit, A to H."""
    gd_n0_m3: float
    """Fitted displacement PSD at n0 = 0.1 cycles/m (m³)."""
    rms_m: float
    """RMS elevation about the mean (m)."""
    iri_m_per_km: float
    """International Roughness Index (m/km)."""

@dataclass(frozen=True)
class Analysis:
    samples: int
    """Samples per track after resampling."""
    spacing_m: float
    tracks: list[TrackAnalysis]

def generate(
    iso_class: Optional[str] = None,
    power_law: Optional[tuple[float, float, float]] = None,
    length_m: float = 100.0,
    spacing_m: float = 0.05,
    seed: int = 0,
    tracks: Literal["independent", "identical"] = "independent",
) -> Profile:
    """A two-track profile as `hashi road generate` draws it: ISO class A-H, or power_law
    (alpha cm²/(cycle/m), beta cycles/m, n); lengths in m."""

def analyse(
    x: Union[Sequence[float], npt.NDArray[np.float64]],
    z: npt.ArrayLike,
    spacing_m: float = 0.05,
    names: Optional[Sequence[str]] = None,
    max_gap_m: float = 1.0,
) -> Analysis:
    """RMS (m), ISO 8608 class and Gd(n0) (m³), IRI (m/km) per track of z (m; 1-D or
    (tracks, samples)), resampled at spacing_m (m), as `hashi road analyse`; ValueError for
    positions more than max_gap_m (m) apart or values beyond ±1e6 m (x) / ±1e4 m (z)."""
