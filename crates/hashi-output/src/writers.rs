//! Writers. Every file is written to a temporary name in the same folder, then renamed, so a
//! crash never leaves a half-written result.

use std::io::Write;
use std::path::Path;

use faer::sparse::SparseColMatRef;

/// Writes `contents` to `path` atomically: to a temporary file of a unique name in the same
/// folder (`.NAME.XXXXXX.partial`, so two processes or threads writing one path never share a
/// temporary file), synced, then renamed over `path`. Readers see the old file or the new one.
pub fn write_atomically(path: &Path, contents: &[u8]) -> std::io::Result<()> {
    let file_name = path.file_name().map(|name| name.to_string_lossy().into_owned()).unwrap_or_default();
    let folder = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    };
    let prefix = format!(".{file_name}.");
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".partial");
    // As `File::create` would (0o666 less the umask), not the temporary file's default 0o600.
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    let mut temporary = builder.tempfile_in(folder)?;
    temporary.write_all(contents)?;
    temporary.as_file().sync_all()?;
    temporary.persist(path).map_err(|error| error.error)?;
    Ok(())
}

/// Matrix Market text (`coordinate real symmetric`, lower triangle, 1-based indices) of a
/// symmetric sparse matrix stored in full.
pub fn matrix_market(matrix: SparseColMatRef<'_, usize, f64>, comment: &str) -> String {
    let col_ptr = matrix.col_ptr();
    let row_idx = matrix.row_idx();
    let values = matrix.val();
    let mut entries = Vec::new();
    for column in 0..matrix.ncols() {
        for entry in col_ptr[column]..col_ptr[column + 1] {
            if row_idx[entry] >= column && values[entry] != 0.0 {
                entries.push((row_idx[entry], column, values[entry]));
            }
        }
    }
    let mut text = String::with_capacity(entries.len() * 48 + 128);
    text.push_str("%%MatrixMarket matrix coordinate real symmetric\n");
    for line in comment.lines() {
        text.push_str("% ");
        text.push_str(line);
        text.push('\n');
    }
    text.push_str(&format!("{} {} {}\n", matrix.nrows(), matrix.ncols(), entries.len()));
    for (row, column, value) in entries {
        text.push_str(&format!("{} {} {:.17e}\n", row + 1, column + 1, value));
    }
    text
}

/// Writes a symmetric sparse matrix as Matrix Market, atomically.
pub fn write_matrix_market(path: &Path, matrix: SparseColMatRef<'_, usize, f64>, comment: &str) -> std::io::Result<()> {
    write_atomically(path, matrix_market(matrix, comment).as_bytes())
}

/// Writes a model's constrained stiffness and mass as `directory/K.mtx` and `directory/M.mtx`
/// (Matrix Market, the lower triangle; units N/m, N, N m and kg, kg m, kg m²), each with a
/// comment naming Hashi's version, the model's `title` and its equations.
pub fn write_system_matrices(
    directory: &Path,
    system: &hashi_engine::core::fem::AssembledSystem,
    title: &str,
) -> std::io::Result<()> {
    let comment = format!("Hashi {}: {title} ({} equations)", env!("CARGO_PKG_VERSION"), system.dofs.equation_count());
    write_matrix_market(
        &directory.join("K.mtx"),
        system.stiffness.as_ref(),
        &format!("stiffness (N/m, N, N m) of {comment}"),
    )?;
    write_matrix_market(
        &directory.join("M.mtx"),
        system.mass.as_ref(),
        &format!("mass (kg, kg m, kg m^2) of {comment}"),
    )
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn scratch(name: &str) -> std::path::PathBuf {
        let folder = std::env::temp_dir().join(format!("hashi-writers-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&folder);
        std::fs::create_dir_all(&folder).unwrap();
        folder
    }

    /// A temporary file of the old fixed name (`.summary.json.partial`) being written by another
    /// process is neither truncated nor renamed into place.
    #[test]
    fn the_temporary_name_is_unique_so_another_writers_temporary_file_is_untouched() {
        let folder = scratch("unique");
        let others = folder.join(".summary.json.partial");
        std::fs::write(&others, "another process's half-written file").unwrap();
        write_atomically(&folder.join("summary.json"), b"{}").unwrap();
        assert_eq!(std::fs::read_to_string(folder.join("summary.json")).unwrap(), "{}");
        assert_eq!(std::fs::read_to_string(&others).unwrap(), "another process's half-written file");
        let names: Vec<String> = std::fs::read_dir(&folder)
            .unwrap()
            .map(|entry| entry.unwrap().file_name().to_string_lossy().into())
            .collect();
        assert_eq!(names.len(), 2, "no temporary file left behind: {names:?}");
        std::fs::remove_dir_all(&folder).unwrap();
    }

    /// Threads writing one path at once all succeed and the file is one of their contents whole.
    #[test]
    fn concurrent_writers_of_one_path_all_succeed_and_leave_one_whole_file() {
        let folder = scratch("concurrent");
        let path = folder.join("histories.csv");
        let contents: Vec<Vec<u8>> = (0..8u8).map(|writer| vec![b'a' + writer; 200_000]).collect();
        std::thread::scope(|scope| {
            for content in &contents {
                let path = &path;
                scope.spawn(move || {
                    for _ in 0..20 {
                        write_atomically(path, content).unwrap();
                    }
                });
            }
        });
        let written = std::fs::read(&path).unwrap();
        assert!(contents.contains(&written), "the file mixes two writers");
        std::fs::remove_dir_all(&folder).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn written_files_are_readable_by_others_as_file_create_makes_them() {
        use std::os::unix::fs::PermissionsExt;
        let folder = scratch("mode");
        let path = folder.join("summary.json");
        std::fs::write(folder.join("reference"), "x").unwrap();
        write_atomically(&path, b"{}").unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&path), mode(&folder.join("reference")));
        std::fs::remove_dir_all(&folder).unwrap();
    }
}
