//! Writers. Every file is written to a temporary name in the same folder, then renamed, so a
//! crash never leaves a half-written result.

use std::io::Write;
use std::path::Path;

use faer::sparse::SparseColMatRef;

/// Writes `contents` to `path` atomically.
pub fn write_atomically(path: &Path, contents: &[u8]) -> std::io::Result<()> {
    let file_name = path.file_name().map(|name| name.to_string_lossy().into_owned()).unwrap_or_default();
    let temporary = path.with_file_name(format!(".{file_name}.partial"));
    {
        let mut file = std::fs::File::create(&temporary)?;
        file.write_all(contents)?;
        file.sync_all()?;
    }
    std::fs::rename(&temporary, path)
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
