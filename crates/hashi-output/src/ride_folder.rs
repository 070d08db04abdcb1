//! The output folder of `hashi ride`: `summary.json` and one `histories_I_SPEEDkmh.csv` per
//! speed. What an earlier ride left there ([`RIDE_OWNED`]: its summary and every histories file
//! of that pattern, whatever its speeds) is removed first, so the folder never mixes two rides.

use std::path::{Path, PathBuf};

use hashi_engine::ride::{Ride, RideRunOutcome, RideSummary};

use crate::output_folder::{ClearError, OwnedFiles, clear_owned_files};
use crate::writers::write_atomically;

/// The files `hashi ride` writes.
pub const RIDE_OWNED: OwnedFiles = OwnedFiles { names: &["summary.json"], numbered: &[("histories_", "kmh.csv")] };

/// A ride folder that could not be written.
#[derive(Debug, thiserror::Error)]
pub enum RideFolderError {
    /// A file could not be written.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// What an earlier ride left could not be removed.
    #[error(transparent)]
    Clear(#[from] ClearError),
}

/// Removes what an earlier ride left in `directory` ([`RIDE_OWNED`]; other files are kept),
/// then writes one `histories_I_SPEEDkmh.csv` per speed of `outcomes` and `summary.json`;
/// returns the summary as written (pretty JSON). The caller holds the folder's lock
/// ([`crate::output_folder::FolderLock`]).
pub fn write_ride_folder(
    directory: &Path,
    ride: &Ride,
    summary: &RideSummary,
    outcomes: &[RideRunOutcome],
) -> Result<String, RideFolderError> {
    let write = |path: PathBuf, contents: &[u8]| {
        write_atomically(&path, contents).map_err(|source| RideFolderError::Write { path, source })
    };
    std::fs::create_dir_all(directory)
        .map_err(|source| RideFolderError::Write { path: directory.to_path_buf(), source })?;
    clear_owned_files(directory, &RIDE_OWNED)?;
    for (index, outcome) in outcomes.iter().enumerate() {
        let name = format!("histories_{index}_{:.2}kmh.csv", outcome.speed_kmh);
        let path = directory.join(name);
        let histories = crate::tables::ride_histories_csv(outcome, &ride.vehicle)
            .map_err(|source| RideFolderError::Write { path: path.clone(), source })?;
        write(path, &histories)?;
    }
    let text = serde_json::to_string_pretty(summary)
        .map_err(|error| RideFolderError::Write { path: directory.join("summary.json"), source: error.into() })?;
    write(directory.join("summary.json"), text.as_bytes())?;
    Ok(text)
}
