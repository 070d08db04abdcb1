//! Output folders that one process writes at a time and that never mix two runs.
//!
//! [`FolderLock::acquire`] creates the folder and takes an advisory exclusive lock on its
//! `.hashi.lock` file (`flock` through `fs4`), held until the [`FolderLock`] is dropped: a
//! second Hashi process writing the same folder is refused with [`LockError::Held`], naming the
//! folder, instead of interleaving its files. The lock file itself is left in place (removing
//! it would let a third process lock a new file while the second still holds the old one).
//!
//! [`clear_owned`] removes the files and sub-folders a command writes (and nothing else) before
//! it writes them again, so a folder never holds a stale plot or input of an earlier run;
//! [`clear_owned_files`] does so for numbered families of files too ([`OwnedFiles`]), and
//! [`ClaimedFolders`] locks and clears each of a command's several folders once.

use std::fs::File;
use std::path::{Path, PathBuf};

use fs4::FileExt;

/// The name of the lock file inside a locked output folder.
pub const LOCK_FILE: &str = ".hashi.lock";

/// The default output folder of a command run on the file `input`: `out/<its file stem>`
/// (`out/<fallback>` for a path without one), with `suffix` appended to the name
/// (`-shard-1-of-4` for a shard of a study, else empty); relative to the working directory.
pub fn default_folder(input: &Path, fallback: &str, suffix: &str) -> PathBuf {
    let stem = input.file_stem().map_or_else(|| fallback.into(), |stem| stem.to_string_lossy().into_owned());
    PathBuf::from("out").join(format!("{stem}{suffix}"))
}

/// An output folder that could not be locked.
#[derive(Debug, thiserror::Error)]
pub enum LockError {
    /// Another process holds the folder's lock.
    #[error(
        "{folder} is being written by another hashi process (it holds {folder}/{LOCK_FILE}); wait for it to \
         finish or give another --out",
        folder = folder.display()
    )]
    Held {
        /// The output folder.
        folder: PathBuf,
    },
    /// The folder to lock without creating it ([`FolderLock::acquire_existing`]) is not there.
    #[error("{folder} is not an existing folder", folder = folder.display())]
    Missing {
        /// The folder.
        folder: PathBuf,
    },
    /// The folder or its lock file could not be created or locked.
    #[error("cannot lock the output folder {folder}: {source}", folder = folder.display())]
    Io {
        /// The output folder.
        folder: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
}

/// An output folder that could not be cleared.
#[derive(Debug, thiserror::Error)]
#[error("cannot remove {path} (left by an earlier run): {source}", path = path.display())]
pub struct ClearError {
    /// The file or folder that could not be removed.
    pub path: PathBuf,
    /// The cause.
    pub source: std::io::Error,
}

/// The exclusive lock of an output folder, released when dropped.
#[derive(Debug)]
pub struct FolderLock {
    folder: PathBuf,
    // Held open for the lock; closing the file releases it.
    _file: File,
}

impl FolderLock {
    /// Creates `folder` (and its parents) if needed and locks it without waiting: a folder
    /// locked by another process (or by another `FolderLock` of this one) is
    /// [`LockError::Held`].
    pub fn acquire(folder: &Path) -> Result<FolderLock, LockError> {
        let failed = |source| LockError::Io { folder: folder.to_path_buf(), source };
        std::fs::create_dir_all(folder).map_err(failed)?;
        let file = std::fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(folder.join(LOCK_FILE))
            .map_err(failed)?;
        // Through the trait: newer standard libraries have an inherent `File::try_lock` of their own.
        match FileExt::try_lock(&file) {
            Ok(()) => Ok(FolderLock { folder: folder.to_path_buf(), _file: file }),
            Err(fs4::TryLockError::WouldBlock) => Err(LockError::Held { folder: folder.to_path_buf() }),
            Err(fs4::TryLockError::Error(source)) => Err(failed(source)),
        }
    }

    /// Locks `folder` as [`FolderLock::acquire`] does, but only if it exists already (a command
    /// that adds a file to a folder written before, as `hashi report` does): a missing folder is
    /// [`LockError::Missing`] and nothing is created.
    pub fn acquire_existing(folder: &Path) -> Result<FolderLock, LockError> {
        if !folder.is_dir() {
            return Err(LockError::Missing { folder: folder.to_path_buf() });
        }
        FolderLock::acquire(folder)
    }

    /// The locked folder.
    pub fn folder(&self) -> &Path {
        &self.folder
    }
}

/// What a command writes into a folder whose names vary from run to run: fixed names, and
/// numbered families `PREFIX` + number + `SUFFIX` (`mode_0003.vtu`, `histories_1_80.00kmh.csv`),
/// the number being one or more ASCII digits, `.`, `_` or `-` (so `mode_notes.png` is not one).
#[derive(Clone, Copy, Debug)]
pub struct OwnedFiles {
    /// Files and folders of fixed names.
    pub names: &'static [&'static str],
    /// `(prefix, suffix)` of the numbered families.
    pub numbered: &'static [(&'static str, &'static str)],
}

impl OwnedFiles {
    /// Whether `name` is one of these files.
    pub fn owns(&self, name: &str) -> bool {
        self.names.contains(&name)
            || self.numbered.iter().any(|(prefix, suffix)| {
                name.strip_prefix(prefix).and_then(|rest| rest.strip_suffix(suffix)).is_some_and(|number| {
                    !number.is_empty() && number.bytes().all(|b| b.is_ascii_digit() || matches!(b, b'.' | b'_' | b'-'))
                })
            })
    }
}

/// The files `hashi modes` writes into each folder it is given (`--export-matrices`, `--vtk`,
/// `--plots`): the matrices, the ParaView collection, its legend and grids, the mode plots.
pub const MODES_OWNED: OwnedFiles = OwnedFiles {
    names: &["K.mtx", "M.mtx", "modes.pvd", "groups.json"],
    numbered: &[("mode_", ".vtu"), ("mode_", ".png"), ("mode_", ".svg")],
};

/// Removes every entry of `folder` that `owned` owns ([`OwnedFiles::owns`]), as
/// [`clear_owned`] does; other entries are kept. A missing folder has nothing to clear.
pub fn clear_owned_files(folder: &Path, owned: &OwnedFiles) -> Result<(), ClearError> {
    clear_owned(folder, owned.names)?;
    if owned.numbered.is_empty() {
        return Ok(());
    }
    let entries = match std::fs::read_dir(folder) {
        Ok(entries) => entries,
        Err(error) if error.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(source) => return Err(ClearError { path: folder.to_path_buf(), source }),
    };
    let mut numbered = Vec::new();
    for entry in entries {
        let entry = entry.map_err(|source| ClearError { path: folder.to_path_buf(), source })?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if owned.owns(&name) {
            numbered.push(name);
        }
    }
    let numbered: Vec<&str> = numbered.iter().map(String::as_str).collect();
    clear_owned(folder, &numbered)
}

/// A folder that could not be claimed.
#[derive(Debug, thiserror::Error)]
pub enum ClaimError {
    /// It could not be locked.
    #[error(transparent)]
    Lock(#[from] LockError),
    /// What an earlier run left could not be removed.
    #[error(transparent)]
    Clear(#[from] ClearError),
}

/// The output folders of one command that writes into several (`hashi modes`' `--vtk`,
/// `--export-matrices` and `--plots`), each locked and cleared of the command's files once,
/// however many of its outputs go there; the locks are held until this is dropped.
#[derive(Debug)]
pub struct ClaimedFolders {
    owned: OwnedFiles,
    held: Vec<(PathBuf, FolderLock)>,
}

impl ClaimedFolders {
    /// No folder claimed yet; each folder claimed is cleared of `owned`.
    pub fn new(owned: OwnedFiles) -> ClaimedFolders {
        ClaimedFolders { owned, held: Vec::new() }
    }

    /// Creates `folder` if needed, locks it ([`FolderLock::acquire`]) and removes the files an
    /// earlier run left there ([`clear_owned_files`]), unless this command has claimed it
    /// already (the same folder by another path included).
    pub fn claim(&mut self, folder: &Path) -> Result<(), ClaimError> {
        let failed = |source| LockError::Io { folder: folder.to_path_buf(), source };
        std::fs::create_dir_all(folder).map_err(failed)?;
        let canonical = std::fs::canonicalize(folder).map_err(failed)?;
        if self.held.iter().any(|(held, _)| held == &canonical) {
            return Ok(());
        }
        let lock = FolderLock::acquire(folder)?;
        clear_owned_files(folder, &self.owned)?;
        self.held.push((canonical, lock));
        Ok(())
    }
}

/// Removes `folder/NAME` for every name of `owned` that exists: a file (or a symbolic link,
/// not what it points to) is removed, a folder with everything in it. Other entries of
/// `folder` are kept.
pub fn clear_owned(folder: &Path, owned: &[&str]) -> Result<(), ClearError> {
    for name in owned {
        let path = folder.join(name);
        let removed = match std::fs::symlink_metadata(&path) {
            Ok(metadata) if metadata.is_dir() => std::fs::remove_dir_all(&path),
            Ok(_) => std::fs::remove_file(&path),
            Err(error) if error.kind() == std::io::ErrorKind::NotFound => Ok(()),
            Err(error) => Err(error),
        };
        removed.map_err(|source| ClearError { path, source })?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let folder = std::env::temp_dir().join(format!("hashi-output-folder-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&folder);
        folder
    }

    /// The folder is named after the input's file stem, in `out/`, with the suffix.
    #[test]
    fn the_default_folder_is_out_and_the_file_stem() {
        assert_eq!(default_folder(Path::new("examples/a.b.toml"), "run", ""), PathBuf::from("out/a.b"));
        assert_eq!(default_folder(Path::new("s.toml"), "study", "-shard-2-of-3"), PathBuf::from("out/s-shard-2-of-3"));
        assert_eq!(default_folder(Path::new(".."), "ride", ""), PathBuf::from("out/ride"));
    }

    #[test]
    fn a_second_lock_of_a_locked_folder_is_refused_naming_the_folder_until_the_first_is_dropped() {
        let folder = scratch("lock");
        let first = FolderLock::acquire(&folder).unwrap();
        assert_eq!(first.folder(), folder.as_path());
        let error = FolderLock::acquire(&folder).unwrap_err();
        assert!(matches!(&error, LockError::Held { folder: held } if held == &folder), "{error:?}");
        assert!(error.to_string().contains(&folder.display().to_string()), "{error}");
        drop(first);
        FolderLock::acquire(&folder).unwrap();
        std::fs::remove_dir_all(&folder).unwrap();
    }

    #[test]
    fn numbered_files_are_cleared_but_names_that_only_look_alike_are_kept() {
        let folder = scratch("numbered");
        std::fs::create_dir_all(&folder).unwrap();
        for name in ["K.mtx", "mode_0001.vtu", "mode_12.png", "mode_12.svg", "mode_notes.png", "mode_.vtu", "mine.vtu"]
        {
            std::fs::write(folder.join(name), "x").unwrap();
        }
        clear_owned_files(&folder, &MODES_OWNED).unwrap();
        let mut left: Vec<String> =
            std::fs::read_dir(&folder).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into()).collect();
        left.sort();
        assert_eq!(left, ["mine.vtu", "mode_.vtu", "mode_notes.png"]);
        clear_owned_files(&folder.join("absent"), &MODES_OWNED).unwrap();
        std::fs::remove_dir_all(&folder).unwrap();
    }

    #[test]
    fn a_folder_claimed_twice_by_one_command_is_locked_once_and_refused_to_another() {
        let folder = scratch("claimed");
        let mut claimed = ClaimedFolders::new(MODES_OWNED);
        claimed.claim(&folder).unwrap();
        std::fs::write(folder.join("K.mtx"), "this run's").unwrap();
        // The same folder by another path: neither refused nor cleared again.
        claimed.claim(&folder.join(".")).unwrap();
        assert!(folder.join("K.mtx").exists());
        assert!(matches!(FolderLock::acquire(&folder), Err(LockError::Held { .. })));
        assert!(matches!(
            ClaimedFolders::new(MODES_OWNED).claim(&folder),
            Err(ClaimError::Lock(LockError::Held { .. }))
        ));
        drop(claimed);
        let missing = folder.join("missing");
        assert!(matches!(FolderLock::acquire_existing(&missing), Err(LockError::Missing { .. })));
        assert!(!missing.exists());
        FolderLock::acquire_existing(&folder).unwrap();
        std::fs::remove_dir_all(&folder).unwrap();
    }

    #[test]
    fn clearing_removes_only_the_owned_files_and_folders() {
        let folder = scratch("clear");
        std::fs::create_dir_all(folder.join("plots/deep")).unwrap();
        std::fs::write(folder.join("plots/deep/old.png"), "old").unwrap();
        std::fs::write(folder.join("summary.json"), "{}").unwrap();
        std::fs::write(folder.join("notes.txt"), "mine").unwrap();
        clear_owned(&folder, &["plots", "summary.json", "histories.csv"]).unwrap();
        assert!(!folder.join("plots").exists());
        assert!(!folder.join("summary.json").exists());
        assert_eq!(std::fs::read_to_string(folder.join("notes.txt")).unwrap(), "mine");
        std::fs::remove_dir_all(&folder).unwrap();
    }
}
