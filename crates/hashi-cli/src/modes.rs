//! `hashi modes FILE [--count N | --up-to HZ] [--json] [--export-matrices DIR] [--vtk DIR]
//! [--plots DIR [--plot-count N]] [--reduce MASTERS]`.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use hashi_engine::core::eigen::{EigenMethod, ModeSelection};
use hashi_engine::input::model_file::load_model_file;
use hashi_engine::modes::{MasterDofs, ModesRequest, assemble_model, solve_modes};
use hashi_output::modes_folder::ModesFolders;

use crate::progress::with_bars;

/// `--method`: the eigen-solver.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum MethodArgument {
    /// Dense below the file's size limit, Lanczos above.
    Automatic,
    /// Dense (LAPACK-style) solve of the whole problem.
    Dense,
    /// Restarted block Lanczos with shift-invert.
    Lanczos,
}

impl From<MethodArgument> for EigenMethod {
    fn from(method: MethodArgument) -> Self {
        match method {
            MethodArgument::Automatic => EigenMethod::Automatic,
            MethodArgument::Dense => EigenMethod::Dense,
            MethodArgument::Lanczos => EigenMethod::Lanczos,
        }
    }
}

/// `--reduce`: the master DOFs of a Guyan reduction.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum MastersArgument {
    /// uz of every node.
    Vertical,
    /// uz of the deck nodes.
    DeckVertical,
    /// ux, uy, uz of the deck nodes.
    DeckTranslations,
}

impl From<MastersArgument> for MasterDofs {
    fn from(masters: MastersArgument) -> Self {
        match masters {
            MastersArgument::Vertical => MasterDofs::Vertical,
            MastersArgument::DeckVertical => MasterDofs::DeckVertical,
            MastersArgument::DeckTranslations => MasterDofs::DeckTranslations,
        }
    }
}

/// Arguments of `hashi modes`.
#[derive(clap::Args, Debug)]
pub struct ModesArguments {
    /// The model file (TOML).
    file: PathBuf,
    /// Compute the lowest N modes (overrides the file's `[modes]`).
    #[arg(long, conflicts_with = "up_to")]
    count: Option<usize>,
    /// Compute all modes below this frequency in Hz (overrides the file's `[modes]`).
    #[arg(long = "up-to", value_name = "HZ")]
    up_to: Option<f64>,
    /// Eigen method (overrides the file).
    #[arg(long, value_enum)]
    method: Option<MethodArgument>,
    /// Worker threads of the eigen-analysis (default 0: one per core, at most the core count).
    /// The modes do not depend on it, bit for bit.
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Print one JSON object on standard output instead of a table.
    #[arg(long)]
    json: bool,
    /// Also write the constrained stiffness and mass as DIR/K.mtx and DIR/M.mtx (Matrix Market).
    #[arg(long, value_name = "DIR")]
    export_matrices: Option<PathBuf>,
    /// Also write the mode shapes for ParaView: DIR/modes.pvd, one DIR/mode_NNNN.vtu per mode,
    /// DIR/groups.json (the element groups of the `group` cell data).
    #[arg(long, value_name = "DIR")]
    vtk: Option<PathBuf>,
    /// Also draw the lowest modes as axonometric views of the mesh (undeformed in grey, the mode
    /// in colour, its largest displacement 8 % of the model's largest dimension): DIR/mode_01.png
    /// and DIR/mode_01.svg, ...
    #[arg(long, value_name = "DIR")]
    plots: Option<PathBuf>,
    /// How many modes --plots draws (at most the modes computed).
    #[arg(long = "plot-count", value_name = "N", default_value_t = 6, requires = "plots")]
    plot_count: usize,
    /// Guyan-reduce K and M onto master DOFs before the eigen-analysis (the source's approach;
    /// frequencies are upper bounds of the full model's): `vertical` (uz of every node),
    /// `deck-vertical` (uz of the deck nodes), `deck-translations` (ux, uy, uz of the deck nodes).
    /// Mode shapes are expanded back to the whole model.
    #[arg(long, value_name = "MASTERS", value_enum)]
    reduce: Option<MastersArgument>,
}

/// Runs `hashi modes`.
pub fn run(arguments: &ModesArguments) -> Result<()> {
    let model = load_model_file(&arguments.file)?;
    let selection = match (arguments.count, arguments.up_to) {
        (Some(0), _) => bail!("--count must be at least 1"),
        (Some(count), _) => ModeSelection::Lowest(count),
        (None, Some(frequency)) if !(frequency.is_finite() && frequency > 0.0) => {
            bail!("--up-to must be a positive frequency in Hz")
        }
        (None, Some(frequency)) => ModeSelection::UpToFrequency(frequency),
        (None, None) => model.selection.unwrap_or(ModeSelection::Lowest(10)),
    };
    let method = arguments.method.map_or(model.method, EigenMethod::from);
    let file = arguments.file.display();
    let system = assemble_model(&model).with_context(|| file.to_string())?;
    let mut folders = ModesFolders::new();
    if let Some(directory) = &arguments.export_matrices {
        folders.write_matrices(directory, &system, &model.title)?;
    }
    let threads = match crate::worker_threads(arguments.threads) {
        0 => None,
        threads => Some(threads),
    };
    let request = ModesRequest { selection, method, threads, reduce: arguments.reduce.map(MasterDofs::from) };
    let result = with_bars(|bars| solve_modes(&model, &system, &request, bars)).with_context(|| file.to_string())?;
    if let Some(directory) = &arguments.vtk {
        let written = folders.write_vtk(directory, &model, &system, &result)?;
        eprintln!("wrote {} mode shapes: {}", written.grids.len(), written.collection.display());
    }
    if let Some(directory) = &arguments.plots {
        let written = folders.write_plots(directory, &model, &system, &result, arguments.plot_count)?;
        eprintln!("wrote {} mode shape plots into {}", written.len() / 2, directory.display());
    }
    let summary = result.summary(&model.title, system.dofs.equation_count());
    if arguments.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        print!("{}", hashi_output::terminal::modes_table(&summary, &arguments.file.display().to_string()));
    }
    Ok(())
}
