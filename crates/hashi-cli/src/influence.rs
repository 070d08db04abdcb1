//! `hashi influence SCENARIO --output NAME [--spacing M] [--out DIR] [--json]`: the influence
//! line of a transit output along each tyre track of the scenario's vehicles (a unit downward
//! force moved along the bridge), and its influence surface over the carriageway (a unit force
//! at every (x, y) of a grid), from the static solutions the DIF uses. Writes
//! `DIR/influence_NAME.csv`/`.npy`/`.png`/`.svg` and `DIR/influence_surface_NAME.csv`/`.npy`,
//! `influence_surface_NAME_y_m.npy`, `.png`/`.svg` (`hashi_output::design_loads`).
//!
//! With `--code hl93|lm1|jshb` (repeatable): the code live loads placed on the output's
//! influence surface over the carriageway for the worst effect (the scenario's
//! `[design_loads]`), the design static effect (maximum and minimum, with and without the
//! code's dynamic allowance) and the governing placement, printed and written to
//! `DIR/design_loads_NAME.json`; `--json` then prints the
//! JSON report. With `--transit` the scenario's transit runs too, and its dynamic extremes and
//! DIF stand beside the design effects and the codes' allowances.

use std::path::PathBuf;

use anyhow::{Context, Result};
use hashi_engine::influence::{DesignCodeChoice, design_loads, influence_lines, influence_surface};
use hashi_engine::input::scenario::load_scenario;
use hashi_engine::transit_run::{Recording, RunError, prepare_bridge_observed, run_transit_recorded};
use hashi_output::design_loads::{design_loads_json, write_influence};
use hashi_output::output_folder::FolderLock;
use hashi_output::terminal::influence_text;

/// A code live-load model.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum CodeArgument {
    /// AASHTO LRFD HL-93: design truck (rear gap 4.3-9.0 m) or tandem plus lane load, IM 33 %.
    Hl93,
    /// EN 1991-2 Load Model 1: tandems and UDL per notional lane, α factors.
    Lm1,
    /// JSHB L loading (B live load unless `[design_loads] jshb.live_load = "A"`), i = 20/(50+L).
    Jshb,
}

impl From<CodeArgument> for DesignCodeChoice {
    fn from(code: CodeArgument) -> DesignCodeChoice {
        match code {
            CodeArgument::Hl93 => DesignCodeChoice::Hl93,
            CodeArgument::Lm1 => DesignCodeChoice::Lm1,
            CodeArgument::Jshb => DesignCodeChoice::Jshb,
        }
    }
}

/// Arguments of `hashi influence`.
#[derive(clap::Args, Debug)]
pub struct InfluenceArguments {
    /// The scenario file (TOML).
    scenario: PathBuf,
    /// The output whose influence line is drawn (a displacement, reaction, section force or deck
    /// resultant; velocities and accelerations have none).
    #[arg(long)]
    output: String,
    /// The largest spacing of the line's points (m).
    #[arg(long, default_value_t = 0.1)]
    spacing: f64,
    /// Output folder (default: out/<scenario name>-influence).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the lines as JSON on standard output (with --code: the design-loads report).
    #[arg(long)]
    json: bool,
    /// Place a code's live loads on the output's influence surface for the worst effect
    /// (repeat for several codes; lanes and factors from the scenario's [design_loads]).
    #[arg(long = "code", value_enum)]
    codes: Vec<CodeArgument>,
    /// With --code: run the scenario's transit too and set its dynamic extremes beside the
    /// design effects.
    #[arg(long, requires = "codes")]
    transit: bool,
}

/// Runs `hashi influence`.
pub fn run(arguments: &InfluenceArguments) -> Result<()> {
    let scenario = load_scenario(&arguments.scenario)?;
    let file = arguments.scenario.display().to_string();
    let mut bars = crate::progress::Bars::new();
    let bridge = prepare_bridge_observed(&scenario, &mut bars).with_context(|| file.clone());
    bars.finish();
    let bridge = bridge?;
    let lines =
        influence_lines(&bridge, &scenario, &arguments.output, arguments.spacing).with_context(|| file.clone())?;
    let transit = if arguments.transit {
        let outcome = match run_transit_recorded(&bridge, &scenario, Recording::Outputs, &mut bars) {
            Ok(outcome) => outcome,
            Err(RunError::Input(error)) => return Err(error.into()),
            Err(error) => return Err(anyhow::Error::new(error).context(file.clone())),
        };
        bars.finish();
        outcome.summary.outputs.get(&arguments.output).cloned()
    } else {
        None
    };
    let design = if arguments.codes.is_empty() {
        None
    } else {
        let codes: Vec<DesignCodeChoice> = arguments.codes.iter().map(|code| (*code).into()).collect();
        Some(
            design_loads(&bridge, &scenario, &arguments.output, arguments.spacing, &codes, transit.as_ref())
                .with_context(|| file.clone())?,
        )
    };
    let stem = arguments.scenario.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "run".into());
    let directory = arguments.out.clone().unwrap_or_else(|| PathBuf::from("out").join(format!("{stem}-influence")));
    let _lock = FolderLock::acquire(&directory)?;
    let surface = match &design {
        Some(outcome) => outcome.surface.clone(),
        None => {
            influence_surface(&bridge, &scenario, &arguments.output, arguments.spacing).with_context(|| file.clone())?
        }
    };
    let written = write_influence(&directory, &lines, &surface, design.as_ref().map(|outcome| &outcome.report))?;
    match (&design, arguments.json) {
        (Some(outcome), true) => println!("{}", design_loads_json(&outcome.report)?),
        (None, true) => println!("{}", serde_json::to_string_pretty(&lines)?),
        (design, false) => {
            print!("{}", influence_text(&lines, design.as_ref().map(|outcome| &outcome.report)));
            println!(
                "wrote {}, {} and {} plot files",
                written.csv.display(),
                written.npy.display(),
                written.plots.len()
            );
            for path in written.surface.iter().chain(&written.design) {
                println!("wrote {}", path.display());
            }
        }
    }
    Ok(())
}
