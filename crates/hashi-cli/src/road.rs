//! `hashi road generate` and `hashi road analyse`: random road profiles and their analysis.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use hashi_engine::core::road::{IsoClass, TrackCorrelation};
use hashi_engine::input::road_profile_file::ElevationUnit;
use hashi_engine::road::{GenerateRequest, ProfileSpectrum, analyse_file};
use hashi_output::tables::road_profile_csv;
use hashi_output::writers::write_atomically;

/// Arguments of `hashi road`.
#[derive(clap::Args, Debug)]
pub struct RoadArguments {
    #[command(subcommand)]
    command: RoadCommand,
}

#[derive(clap::Subcommand, Debug)]
enum RoadCommand {
    /// Generates a two-track random profile and writes it as CSV (x_m, left_m, right_m).
    Generate(GenerateArguments),
    /// Analyses a profile CSV (x then one column per track): RMS, ISO 8608 fit and class, IRI.
    Analyse(AnalyseArguments),
}

/// `--class`: an ISO 8608 road class.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
enum ClassArgument {
    A,
    B,
    C,
    D,
    E,
    F,
    G,
    H,
}

impl From<ClassArgument> for IsoClass {
    fn from(class: ClassArgument) -> Self {
        IsoClass::ALL[class as usize]
    }
}

/// `--tracks`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum TracksArgument {
    /// Two independent draws.
    Independent,
    /// One draw for both tracks.
    Identical,
}

#[derive(clap::Args, Debug)]
struct GenerateArguments {
    /// ISO 8608 class, A to H (class centre).
    #[arg(long, conflicts_with = "power_law", value_enum, ignore_case = true)]
    class: Option<ClassArgument>,
    /// The source's PSD S(W) = alpha / (W^n + beta^n): "alpha_cm2_per_cycle_per_m,beta_cycles_per_m,n".
    #[arg(long)]
    power_law: Option<String>,
    /// Length (m).
    #[arg(long)]
    length: f64,
    /// Sample spacing (m).
    #[arg(long, default_value_t = 0.05)]
    spacing: f64,
    /// Seed.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Whether the two tracks are independent draws or identical.
    #[arg(long, value_enum, default_value = "independent")]
    tracks: TracksArgument,
    /// Output CSV file.
    #[arg(long)]
    out: PathBuf,
}

#[derive(clap::Args, Debug)]
struct AnalyseArguments {
    /// Profile CSV: header, then x (m) and one elevation column (m) per track.
    file: PathBuf,
    /// Resampling spacing (m) before the analysis.
    #[arg(long, default_value_t = 0.05)]
    spacing: f64,
    /// Elevations in millimetres.
    #[arg(long)]
    millimetres: bool,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// Runs `hashi road`.
pub fn run(arguments: &RoadArguments) -> Result<()> {
    match &arguments.command {
        RoadCommand::Generate(arguments) => generate(arguments),
        RoadCommand::Analyse(arguments) => analyse(arguments),
    }
}

fn generate(arguments: &GenerateArguments) -> Result<()> {
    let spectrum = match (arguments.class, &arguments.power_law) {
        (Some(class), None) => ProfileSpectrum::Iso(class.into()),
        (None, Some(text)) => ProfileSpectrum::parse_power_law(text).with_context(|| format!("--power-law {text}"))?,
        _ => bail!("give --class or --power-law"),
    };
    let request = GenerateRequest {
        spectrum,
        length_m: arguments.length,
        spacing_m: arguments.spacing,
        seed: arguments.seed,
        tracks: match arguments.tracks {
            TracksArgument::Independent => TrackCorrelation::Independent,
            TracksArgument::Identical => TrackCorrelation::Identical,
        },
    };
    let profile = hashi_engine::road::generate(&request)?;
    write_atomically(&arguments.out, &road_profile_csv(&profile)?)?;
    println!("wrote {} ({} samples per track)", arguments.out.display(), profile.sample_count());
    Ok(())
}

fn analyse(arguments: &AnalyseArguments) -> Result<()> {
    let unit = if arguments.millimetres { ElevationUnit::Millimetre } else { ElevationUnit::Metre };
    let analysis = analyse_file(&arguments.file, arguments.spacing, unit)?;
    if arguments.json {
        println!("{}", serde_json::to_string_pretty(&analysis)?);
        return Ok(());
    }
    print!("{}", hashi_output::terminal::road_table(&analysis));
    Ok(())
}
