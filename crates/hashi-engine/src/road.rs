//! Road profiles on their own (`hashi road generate`, `hashi road analyse`, `hashi.road` in
//! Python): a random two-track profile from a spectrum, and the analysis of a measured one
//! (RMS, ISO 8608 fit and class, IRI). Lengths in m, elevations in m (positive up), spatial
//! frequencies in cycles/m.

use std::path::Path;

use hashi_core::road::{
    Amplitudes, AnalysisOptions, FrequencyBand, IsoClass, MeasuredProfile, Profile, RoadError, RoadSpectrum,
    RoughnessParameters, SpectralAlpha, SynthesisMethod, TrackCorrelation, analyse_profile, generate_roughness,
};
use hashi_input::limits::{MAX_COORDINATE_M, MAX_ROAD_ELEVATION_M};
use hashi_input::road_profile_file::{CsvProfileOptions, ElevationUnit, RoadProfileError, load_road_profile};
use serde::Serialize;

/// The lowest spatial frequency (cycles/m) of a generated profile: wavelengths up to 91 m, as
/// the transits' roughness uses.
pub const LOWEST_CYCLES_PER_M: f64 = 0.011;
/// The highest spatial frequency (cycles/m) of a generated profile when the spacing allows it
/// (wavelengths down to 0.35 m); at most the Nyquist frequency 0.5 / spacing.
pub const HIGHEST_CYCLES_PER_M: f64 = 2.83;

/// The spectrum a profile is drawn from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ProfileSpectrum {
    /// An ISO 8608 class at its class centre.
    Iso(IsoClass),
    /// The source's S(Ω) = α / (Ωⁿ + βⁿ), α in cm²/(cycle/m), β in cycles/m.
    PowerLaw {
        /// α (cm²/(cycle/m)).
        alpha_cm2_per_cycle_per_m: f64,
        /// β (cycles/m).
        beta_cycles_per_m: f64,
        /// n (-).
        exponent: f64,
    },
}

/// Why a text is not a power law `alpha,beta,n` ([`ProfileSpectrum::parse_power_law`]).
#[derive(Debug, thiserror::Error)]
pub enum PowerLawTextError {
    /// Not three comma-separated fields.
    #[error("expected three numbers alpha,beta,n")]
    Count,
    /// A field is not a number.
    #[error("expected three numbers alpha,beta,n")]
    Number(#[source] std::num::ParseFloatError),
}

impl ProfileSpectrum {
    /// The source's power law from the text `alpha,beta,n` (α in cm²/(cycle/m), β in
    /// cycles/m, n; spaces around a number are allowed), as `hashi road generate --power-law`
    /// takes it. The values are checked when the spectrum is made ([`generate`]).
    pub fn parse_power_law(text: &str) -> Result<ProfileSpectrum, PowerLawTextError> {
        let values: Vec<f64> = text
            .split(',')
            .map(|v| v.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(PowerLawTextError::Number)?;
        let [alpha_cm2_per_cycle_per_m, beta_cycles_per_m, exponent] = values[..] else {
            return Err(PowerLawTextError::Count);
        };
        Ok(ProfileSpectrum::PowerLaw { alpha_cm2_per_cycle_per_m, beta_cycles_per_m, exponent })
    }
}

/// What `hashi road generate` draws.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GenerateRequest {
    /// The spectrum.
    pub spectrum: ProfileSpectrum,
    /// Length (m), from x = 0.
    pub length_m: f64,
    /// Sample spacing (m).
    pub spacing_m: f64,
    /// Seed of the random phases (and Rayleigh amplitudes).
    pub seed: u64,
    /// Whether the two tracks are independent draws or one.
    pub tracks: TrackCorrelation,
}

/// Draws a two-track profile (inverse FFT with Rayleigh amplitudes) between
/// [`LOWEST_CYCLES_PER_M`] and the lower of [`HIGHEST_CYCLES_PER_M`] and 0.5 / spacing.
pub fn generate(request: &GenerateRequest) -> Result<Profile, RoadError> {
    let spectrum = match request.spectrum {
        ProfileSpectrum::Iso(class) => RoadSpectrum::iso_class(class),
        ProfileSpectrum::PowerLaw { alpha_cm2_per_cycle_per_m, beta_cycles_per_m, exponent } => {
            RoadSpectrum::source_power_law(
                SpectralAlpha::SquareCentimetresPerCyclePerMetre(alpha_cm2_per_cycle_per_m),
                beta_cycles_per_m,
                exponent,
            )?
        }
    };
    let parameters = RoughnessParameters {
        spectrum,
        band: FrequencyBand::new(LOWEST_CYCLES_PER_M, HIGHEST_CYCLES_PER_M.min(0.5 / request.spacing_m))?,
        method: SynthesisMethod::InverseFft { amplitudes: Amplitudes::Rayleigh },
        tracks: request.tracks,
        length_m: request.length_m,
        approach_length_m: 0.0,
        spacing_m: request.spacing_m,
    };
    generate_roughness(&parameters, request.seed, 0)
}

/// The analysis of one track, as `hashi road analyse --json` prints it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TrackRecord {
    /// The track's column name.
    pub name: String,
    /// The ISO 8608 class of the fit.
    pub iso_class: String,
    /// Gd(n0), the fitted displacement PSD at n0 = 0.1 cycles/m (m³).
    pub gd_n0_m3: f64,
    /// RMS elevation about the mean (m).
    pub rms_m: f64,
    /// International Roughness Index (m/km).
    pub iri_m_per_km: f64,
}

/// The analysis of a profile file.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ProfileAnalysis {
    /// The file, as given.
    pub file: String,
    /// Samples per track after resampling.
    #[serde(skip)]
    pub samples: usize,
    /// The resampled spacing (m).
    #[serde(skip)]
    pub spacing_m: f64,
    /// Per track.
    pub tracks: Vec<TrackRecord>,
}

/// Why a profile file could not be analysed.
#[derive(Debug, thiserror::Error)]
pub enum AnalyseError {
    /// The file could not be read, or is not a profile file (its line, column and field).
    #[error(transparent)]
    File(#[from] RoadProfileError),
    /// The profile is not analysable (too short, a gap, a bad spacing).
    #[error("{file}: {source}")]
    Road {
        /// The file.
        file: String,
        /// The reason.
        source: RoadError,
    },
}

/// The analysis of a profile given as samples: every track resampled, then analysed.
#[derive(Clone, Debug, PartialEq)]
pub struct SamplesAnalysis {
    /// Samples per track after resampling.
    pub samples: usize,
    /// The resampled spacing (m).
    pub spacing_m: f64,
    /// Per track.
    pub tracks: Vec<TrackRecord>,
}

/// The largest gap (m) between consecutive positions of a measured profile, in a file as in
/// arrays, unless the caller gives another.
pub const DEFAULT_MAX_GAP_M: f64 = 1.0;

/// Analyses a profile given as samples: positions `x_m` (m, strictly increasing, possibly
/// non-uniform, consecutive ones at most `max_gap_m` apart, each within ±1e6 m) and named
/// tracks of elevations (m, positive up, one per position, each within ±1e4 m: the limits of
/// a profile file, see `docs/guarantees.md`), resampled at `spacing_m` (m) by linear
/// interpolation; per track its RMS about the mean, ISO 8608 fit (Gd(n0)) and class, and IRI.
/// What `analyse_file` does after reading a file. Errors name the sample (0-based) at fault.
pub fn analyse_samples(
    x_m: Vec<f64>,
    tracks: Vec<(String, Vec<f64>)>,
    spacing_m: f64,
    max_gap_m: f64,
) -> Result<SamplesAnalysis, RoadError> {
    let beyond = |array: &str, index: usize, value_m: f64, limit_m: f64, hint: &'static str| {
        RoadError::SampleOutOfRange { array: array.to_string(), index, value_m, limit_m, hint }
    };
    if let Some((index, x)) = x_m.iter().enumerate().find(|(_, x)| x.abs() > MAX_COORDINATE_M) {
        return Err(beyond("x_m", index, *x, MAX_COORDINATE_M, ""));
    }
    for (name, elevations) in &tracks {
        if let Some((index, z)) = elevations.iter().enumerate().find(|(_, z)| z.abs() > MAX_ROAD_ELEVATION_M) {
            return Err(beyond(name, index, *z, MAX_ROAD_ELEVATION_M, " (are the units right? elevations are in m)"));
        }
    }
    let (names, elevations) = tracks.into_iter().unzip();
    let measured = MeasuredProfile::new(x_m, names, elevations)?;
    measured.check_largest_gap(max_gap_m)?;
    let profile = measured.resample(spacing_m)?;
    let tracks = analyse_profile(&profile, &AnalysisOptions::default())?;
    Ok(SamplesAnalysis {
        samples: profile.sample_count(),
        spacing_m: profile.spacing_m(),
        tracks: tracks
            .into_iter()
            .map(|track| TrackRecord {
                name: track.track_name,
                iso_class: track.iso_fit.class.letter().to_string(),
                gd_n0_m3: track.iso_fit.displacement_psd_at_reference_m3,
                rms_m: track.rms_m,
                iri_m_per_km: track.iri.iri_m_per_km,
            })
            .collect(),
    })
}

/// Reads a profile CSV (a header, then x (m) and one elevation column per track, in `unit`:
/// `hashi_input::road_profile_file`, with at most [`DEFAULT_MAX_GAP_M`] between positions),
/// resamples it at `spacing_m` and analyses every track ([`analyse_samples`]).
pub fn analyse_file(path: &Path, spacing_m: f64, unit: ElevationUnit) -> Result<ProfileAnalysis, AnalyseError> {
    let file = path.display().to_string();
    let road = |source: RoadError| AnalyseError::Road { file: file.clone(), source };
    let measured = load_road_profile(path, &CsvProfileOptions { max_gap_m: DEFAULT_MAX_GAP_M, elevation_unit: unit })?;
    let mut tracks = Vec::with_capacity(measured.track_names().len());
    for (index, name) in measured.track_names().iter().enumerate() {
        tracks.push((name.clone(), measured.track(index).map_err(road)?.to_vec()));
    }
    let analysis =
        analyse_samples(measured.positions_m().to_vec(), tracks, spacing_m, DEFAULT_MAX_GAP_M).map_err(road)?;
    Ok(ProfileAnalysis {
        file: file.clone(),
        samples: analysis.samples,
        spacing_m: analysis.spacing_m,
        tracks: analysis.tracks,
    })
}

#[cfg(test)]
mod tests {
    use super::{PowerLawTextError, ProfileSpectrum};

    /// Three numbers, with spaces around them or not, are α, β and n in that order; two
    /// numbers, four, or a word are refused.
    #[test]
    fn a_power_law_is_three_comma_separated_numbers() {
        let expected =
            ProfileSpectrum::PowerLaw { alpha_cm2_per_cycle_per_m: 0.001, beta_cycles_per_m: 0.05, exponent: 2.0 };
        assert_eq!(ProfileSpectrum::parse_power_law("0.001,0.05,2").ok(), Some(expected));
        assert_eq!(ProfileSpectrum::parse_power_law(" 0.001, 0.05 ,2 ").ok(), Some(expected));
        assert!(matches!(ProfileSpectrum::parse_power_law("0.001,0.05"), Err(PowerLawTextError::Count)));
        assert!(matches!(ProfileSpectrum::parse_power_law("1,2,3,4"), Err(PowerLawTextError::Count)));
        assert!(matches!(ProfileSpectrum::parse_power_law("a,0.05,2"), Err(PowerLawTextError::Number(_))));
        assert!(matches!(ProfileSpectrum::parse_power_law(""), Err(PowerLawTextError::Number(_))));
    }
}
