//! The files `hashi modes` writes besides its table, each into the folder it is given: the
//! constrained matrices (`K.mtx`, `M.mtx`), the mode shapes for ParaView (`modes.pvd`, one
//! `mode_NNNN.vtu` per mode, `groups.json`) and the mode plots (`mode_01.png`, `mode_01.svg`,
//! ...). Each folder is locked and cleared of an earlier `hashi modes`' files
//! ([`MODES_OWNED`]) when it is first written, once however many of these go there.

use std::path::{Path, PathBuf};

use hashi_engine::core::fem::AssembledSystem;
use hashi_engine::input::model_file::ValidatedModel;
use hashi_engine::modes::ModesResult;

use crate::output_folder::{ClaimError, ClaimedFolders, MODES_OWNED};
use crate::plots::{PlotError, PlotFormat, write_mode_shape_plots};
use crate::vtk::{VtkError, WrittenModes, write_modes};

/// A file of `hashi modes` that could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ModesFilesError {
    /// The folder could not be locked or cleared.
    #[error(transparent)]
    Claim(#[from] ClaimError),
    /// A matrix could not be written.
    #[error(transparent)]
    Matrices(#[from] std::io::Error),
    /// The ParaView files could not be written.
    #[error(transparent)]
    Vtk(#[from] VtkError),
    /// A plot could not be drawn.
    #[error(transparent)]
    Plot(#[from] PlotError),
}

/// The folders of one `hashi modes`, held (locked) until this is dropped.
#[derive(Debug)]
pub struct ModesFolders {
    claimed: ClaimedFolders,
}

impl Default for ModesFolders {
    fn default() -> Self {
        ModesFolders::new()
    }
}

impl ModesFolders {
    /// No folder claimed yet.
    pub fn new() -> ModesFolders {
        ModesFolders { claimed: ClaimedFolders::new(MODES_OWNED) }
    }

    /// Writes the constrained stiffness and mass of `system` (the model titled `title`) as
    /// `directory/K.mtx` and `M.mtx` ([`crate::writers::write_system_matrices`]).
    pub fn write_matrices(
        &mut self,
        directory: &Path,
        system: &AssembledSystem,
        title: &str,
    ) -> Result<(), ModesFilesError> {
        self.claimed.claim(directory)?;
        Ok(crate::writers::write_system_matrices(directory, system, title)?)
    }

    /// Writes the modes of `result` (of `model`, assembled as `system`) for ParaView into
    /// `directory` ([`write_modes`]).
    pub fn write_vtk(
        &mut self,
        directory: &Path,
        model: &ValidatedModel,
        system: &AssembledSystem,
        result: &ModesResult,
    ) -> Result<WrittenModes, ModesFilesError> {
        self.claimed.claim(directory)?;
        let (shapes, frequencies) = (result.solution.shapes.as_ref(), result.solution.frequencies_hz());
        Ok(write_modes(directory, &model.bridge, &model.title, &system.dofs, shapes, &frequencies)?)
    }

    /// Draws the lowest `count` modes of `result` as axonometric views of the mesh into
    /// `directory` ([`write_mode_shape_plots`], PNG and SVG, labelled); returns the files.
    pub fn write_plots(
        &mut self,
        directory: &Path,
        model: &ValidatedModel,
        system: &AssembledSystem,
        result: &ModesResult,
        count: usize,
    ) -> Result<Vec<PathBuf>, ModesFilesError> {
        self.claimed.claim(directory)?;
        let (shapes, frequencies) = (result.solution.shapes.as_ref(), result.solution.frequencies_hz());
        let formats = [PlotFormat::Png, PlotFormat::Svg];
        let (bridge, dofs, labels) = (&model.bridge, &system.dofs, &result.labels);
        Ok(write_mode_shape_plots(bridge, dofs, shapes, &frequencies, labels, count, directory, &formats)?)
    }
}
