//! `hashi`: the command-line program. A thin layer: arguments are parsed (clap), read and
//! validated into typed values by `hashi-input`, computed by `hashi-engine` (on `hashi-core`),
//! written by `hashi-output`; this crate draws progress bars and prints tables.

mod compare;
mod influence;
mod mcs;
mod modes;
mod progress;
mod report;
mod ride;
mod road;
mod run;
mod schema;
mod spectrum;
mod statics;
mod table;
mod vehicle;

use clap::{Parser, Subcommand};
use hashi_engine::threads::machine_threads;

/// Hashi: three-dimensional vehicle-bridge interaction.
#[derive(Parser, Debug)]
#[command(name = "hashi", version, about)]
struct Arguments {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Deterministic cases (the product of a comparison file's axes) run as one command and tabulated.
    Compare(compare::CompareArguments),
    /// The influence line of a transit output along the vehicles' tyre tracks (a unit load moved along the bridge).
    Influence(influence::InfluenceArguments),
    /// A Monte Carlo study of impact factors (`hashi mcs STUDY`), or `hashi mcs merge DIR...` of its shards.
    Mcs(mcs::McsArguments),
    /// Natural modes of a bridge model: frequencies, labels, damping and solver checks.
    Modes(modes::ModesArguments),
    /// Write DIR/report.html: a self-contained page of a run or study folder (tables, plots, inputs).
    Report(report::ReportArguments),
    /// One vehicle alone on a rigid road at several speeds: wheel loads, DLC, dominant frequencies.
    Ride(ride::RideArguments),
    /// Road profiles: `generate` a random one, `analyse` one (RMS, ISO 8608 class, IRI).
    Road(road::RoadArguments),
    /// A coupled vehicle-bridge transit: histories, DIF and impact factors, wheel loads, DLC.
    Run(run::RunArguments),
    /// The scenario format: an annotated reference scenario (every key, unit and alternative).
    Schema(schema::SchemaArguments),
    /// Linear statics of a model's `[[load_cases]]`: self-weight, pressure, line and nodal loads, settlements, combinations.
    Static(statics::StaticArguments),
    /// Spectrum of a signal in a time-history CSV: dominant frequency, RMS, VL, OAL, 1/3-octave levels.
    Spectrum(spectrum::SpectrumArguments),
    /// A vehicle model: natural frequencies with mode labels, damping, static wheel loads.
    Vehicle(vehicle::VehicleArguments),
}

/// The worker threads for `--threads requested` ([`machine_threads`], one job at a time),
/// printing the notices on stderr.
pub(crate) fn worker_threads(requested: usize) -> usize {
    worker_threads_for(requested, None)
}

/// [`machine_threads`] for jobs of `per_job` bytes (`None`: not estimated), printing the
/// notices on stderr.
pub(crate) fn worker_threads_for(requested: usize, per_job: Option<f64>) -> usize {
    let (threads, notices) = machine_threads(requested, per_job);
    for notice in notices {
        eprintln!("{notice}");
    }
    threads
}

/// Ends the process quietly (exit status 0) when standard output is a pipe that was closed
/// (`hashi spectrum ... | head`): `println!` then panics with "failed printing to stdout:
/// Broken pipe", which is not an error of the program. Every other panic goes to the default
/// hook.
fn end_quietly_on_a_closed_pipe() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let payload = info.payload();
        let message = payload
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| payload.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if message.contains("Broken pipe") || message.contains("os error 32") {
            std::process::exit(0);
        }
        default(info);
    }));
}

/// The error and its causes joined by ": ", each cause once: a message that already holds its
/// cause's text (`cannot write FILE: {source}`, the form of the library's errors) does not
/// repeat it, as `{error:#}` would.
fn causes_once(error: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in error.chain().map(ToString::to_string) {
        if text.is_empty() {
            text = cause;
        } else if !text.contains(&cause) {
            text = format!("{text}: {cause}");
        }
    }
    text
}

fn main() -> std::process::ExitCode {
    end_quietly_on_a_closed_pipe();
    let arguments = Arguments::parse();
    let result = match arguments.command {
        Command::Compare(arguments) => compare::run(&arguments),
        Command::Influence(arguments) => influence::run(&arguments),
        Command::Mcs(arguments) => mcs::run(&arguments),
        Command::Modes(arguments) => modes::run(&arguments),
        Command::Report(arguments) => report::run(&arguments),
        Command::Ride(arguments) => ride::run(&arguments),
        Command::Road(arguments) => road::run(&arguments),
        Command::Run(arguments) => run::run(&arguments),
        Command::Schema(arguments) => schema::run(&arguments),
        Command::Static(arguments) => statics::run(&arguments),
        Command::Spectrum(arguments) => spectrum::run(&arguments),
        Command::Vehicle(arguments) => vehicle::run(&arguments),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {}", causes_once(&error));
            std::process::ExitCode::FAILURE
        }
    }
}
