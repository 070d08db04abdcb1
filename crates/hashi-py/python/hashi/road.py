"""Road profiles on their own: the numbers of ``hashi road generate`` and ``hashi road analyse``.

>>> import hashi.road
>>> profile = hashi.road.generate(iso_class="C", length_m=200.0, seed=1)
>>> profile.x.shape, profile.tracks.shape           # (samples,), (2, samples); m
>>> analysis = hashi.road.analyse(profile.x, profile.tracks)
>>> [(t.name, t.iso_class, t.rms_m, t.iri_m_per_km) for t in analysis.tracks]

Lengths and elevations in m (up positive), spatial frequencies in cycles/m, Gd(n0) in m³
(n0 = 0.1 cycles/m), IRI in m/km.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, Optional, Sequence

import numpy as np

from ._hashi import road_analyse as _analyse
from ._hashi import road_generate as _generate

__all__ = ["Profile", "TrackAnalysis", "Analysis", "generate", "analyse"]


@dataclass(frozen=True)
class Profile:
    """A generated two-track profile: ``x`` (m, shape (samples,), from 0 at ``spacing_m``) and
    ``tracks`` (m, up positive, shape (2, samples): left then right)."""

    x: np.ndarray
    tracks: np.ndarray

    @property
    def left(self) -> np.ndarray:
        """The left track's elevations (m)."""
        return self.tracks[0]

    @property
    def right(self) -> np.ndarray:
        """The right track's elevations (m)."""
        return self.tracks[1]


@dataclass(frozen=True)
class TrackAnalysis:
    """The analysis of one track: RMS elevation about the mean (m), the ISO 8608 class of the
    fit and its displacement PSD Gd(n0) at n0 = 0.1 cycles/m (m³), the IRI (m/km)."""

    name: str
    iso_class: str
    gd_n0_m3: float
    rms_m: float
    iri_m_per_km: float


@dataclass(frozen=True)
class Analysis:
    """The analysis of a profile: samples per track and spacing (m) after resampling, and
    each track's :class:`TrackAnalysis`."""

    samples: int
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
    """A random two-track profile, as ``hashi road generate`` draws it (inverse FFT with
    Rayleigh amplitudes between 0.011 cycles/m and the lower of 2.83 cycles/m and the Nyquist
    frequency 0.5 / spacing_m).

    Give ``iso_class`` (``"A"`` to ``"H"``, the class centre) or ``power_law = (alpha, beta,
    n)``: the source's PSD S(W) = alpha / (W^n + beta^n) with alpha in cm²/(cycle/m) and beta in
    cycles/m. ``length_m`` and ``spacing_m`` in m; ``seed`` picks the draw; ``tracks`` makes
    the two tracks independent draws or one draw. Raises ValueError for bad parameters.
    """
    if (iso_class is None) == (power_law is None):
        raise ValueError("give iso_class or power_law (one of them)")
    law = None if power_law is None else tuple(float(v) for v in power_law)
    if law is not None and len(law) != 3:
        raise ValueError("power_law is (alpha_cm2_per_cycle_per_m, beta_cycles_per_m, n)")
    x, z = _generate(iso_class, law, float(length_m), float(spacing_m), int(seed), tracks)
    return Profile(x, z)


def analyse(
    x: Sequence[float],
    z,
    spacing_m: float = 0.05,
    names: Optional[Sequence[str]] = None,
    max_gap_m: float = 1.0,
) -> Analysis:
    """Analyses a profile as ``hashi road analyse`` does: ``x`` positions (m, strictly
    increasing, possibly non-uniform, consecutive ones at most ``max_gap_m`` apart (m, 1.0 as
    for a profile file), within ±1e6 m) and ``z`` elevations (m, up positive, within ±1e4 m),
    1-D (one track) or
    2-D with one row per track (shape (tracks, samples)); each track is resampled at
    ``spacing_m`` (m) by linear interpolation, then its RMS about the mean (m), ISO 8608 fit
    Gd(n0) (m³) and class, and IRI (m/km) are computed. ``names`` default to ``left_m``,
    ``right_m``, ``track_2_m``, ... (one track: ``z_m``). Raises ValueError for bad samples.
    """
    x = np.ascontiguousarray(x, dtype=np.float64)
    z = np.asarray(z, dtype=np.float64)
    if z.ndim == 1:
        z = z[np.newaxis, :]
        default = ["z_m"]
    elif z.ndim == 2:
        default = [["left_m", "right_m"][i] if i < 2 else f"track_{i}_m" for i in range(z.shape[0])]
    else:
        raise ValueError(f"z must be 1-D or 2-D (tracks, samples), not {z.ndim}-D")
    if x.ndim != 1 or z.shape[1] != x.shape[0]:
        raise ValueError(f"z has {z.shape[1]} samples per track, x has {x.shape}")
    names = list(default if names is None else names)
    if len(names) != z.shape[0]:
        raise ValueError(f"{len(names)} names for {z.shape[0]} tracks")
    samples, spacing, tracks = _analyse(
        x, [(n, np.ascontiguousarray(t)) for n, t in zip(names, z)], float(spacing_m), float(max_gap_m)
    )
    return Analysis(samples, spacing, [TrackAnalysis(**track) for track in tracks])
