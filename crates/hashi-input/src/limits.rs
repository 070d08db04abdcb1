//! Limits checked before work starts (see `docs/guarantees.md`): the kind and size of every
//! input file before it is read, the magnitude of every number of a TOML input, and the
//! memory a model or a transit would need against the memory the machine has free.

use std::io::Read;
use std::path::Path;

use crate::error::InputError;

/// The largest TOML input file read (bytes, 16 MiB; the shipped examples are a few KiB).
pub const MAX_TOML_BYTES: u64 = 16 << 20;
/// The largest data file read: a Gmsh mesh, a road-profile or history CSV (bytes, 1 GiB).
pub const MAX_DATA_BYTES: u64 = 1 << 30;
/// The largest magnitude of a number in a TOML input (SI units): 1e16. Products and squares of a
/// few such numbers stay far below f64's 1.8e308, and every integer a float holds exactly
/// (2^53 ≈ 9.0e15, e.g. a seed given as a float) is inside.
pub const MAX_MAGNITUDE: f64 = 1e16;
/// The smallest magnitude of a non-zero number in a TOML input (SI units): 1e-30, so that a
/// ratio of an accepted number to another stays below 1e46.
pub const MIN_MAGNITUDE: f64 = 1e-30;
/// The largest magnitude of a coordinate in a mesh or a road profile (m, 1000 km): beyond it a
/// position's last bit is coarser than 1e-10 m and element geometry loses its digits. A road
/// profile file's x is checked by [`crate::road_profile_file`], a mesh's nodes by
/// [`crate::gmsh`].
pub const MAX_COORDINATE_M: f64 = 1e6;

/// The largest magnitude of a road elevation (m): 1e4, above any altitude on Earth, so that a
/// profile given in absolute altitude still passes and one in wrong units (1e6 for micrometres
/// taken as metres) does not. Checked by [`crate::road_profile_file`] after the unit conversion.
pub const MAX_ROAD_ELEVATION_M: f64 = 1e4;

fn file_error(path: &Path, message: String) -> InputError {
    InputError { file: path.to_path_buf(), line: None, column: None, field: None, message }
}

/// Reads a file's bytes after checking that it is a regular file (not a directory, device,
/// FIFO or socket: `/dev/zero` is refused) of at most `limit` bytes; errors name the file.
/// The read itself is bounded too, so a file growing after the check is refused as well.
pub fn read_bytes_checked(path: &Path, limit: u64) -> Result<Vec<u8>, InputError> {
    let metadata =
        std::fs::metadata(path).map_err(|error| file_error(path, format!("cannot read the file: {error}")))?;
    if !metadata.is_file() {
        let kind = if metadata.is_dir() { "a directory" } else { "not a regular file (a device, FIFO or socket)" };
        return Err(file_error(path, format!("cannot read the file: it is {kind}; Hashi reads regular files only")));
    }
    let too_large = |size: u64| {
        format!("the file has {size} bytes, more than the {limit} bytes Hashi reads from a file of this kind")
    };
    if metadata.len() > limit {
        return Err(file_error(path, too_large(metadata.len())));
    }
    let file = std::fs::File::open(path).map_err(|error| file_error(path, format!("cannot read the file: {error}")))?;
    let mut bytes = Vec::with_capacity(usize::try_from(metadata.len()).unwrap_or(0));
    file.take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(|error| file_error(path, format!("cannot read the file: {error}")))?;
    if bytes.len() as u64 > limit {
        return Err(file_error(path, too_large(bytes.len() as u64)));
    }
    Ok(bytes)
}

/// [`read_bytes_checked`] as UTF-8 text.
pub fn read_text_checked(path: &Path, limit: u64) -> Result<String, InputError> {
    let bytes = read_bytes_checked(path, limit)?;
    String::from_utf8(bytes).map_err(|_| file_error(path, "cannot read the file: it is not UTF-8 text".into()))
}

/// Checks every float of a TOML document: finite (TOML allows `inf` and `nan`), and zero or of a
/// magnitude in [[`MIN_MAGNITUDE`], [`MAX_MAGNITUDE`]]; the error names the file, line and
/// field. Integers are bounded by their fields (counts by the resource estimates).
pub fn check_magnitudes(path: &Path, source: &str, document: &toml::Table) -> Result<(), InputError> {
    fn walk(value: &toml::Value, field: &str, found: &mut Option<(String, f64)>) {
        if found.is_some() {
            return;
        }
        match value {
            toml::Value::Float(number) => {
                let magnitude = number.abs();
                if !(magnitude == 0.0 || (MIN_MAGNITUDE..=MAX_MAGNITUDE).contains(&magnitude)) {
                    *found = Some((field.to_string(), *number));
                }
            }
            toml::Value::Array(items) => {
                for (index, item) in items.iter().enumerate() {
                    walk(item, &format!("{field}[{index}]"), found);
                }
            }
            toml::Value::Table(table) => walk_table(table, field, found),
            _ => {}
        }
    }
    fn walk_table(table: &toml::Table, prefix: &str, found: &mut Option<(String, f64)>) {
        for (key, value) in table {
            let field = if prefix.is_empty() { key.clone() } else { format!("{prefix}.{key}") };
            walk(value, &field, found);
        }
    }
    let mut found = None;
    walk_table(document, "", &mut found);
    match found {
        None => Ok(()),
        Some((field, value)) => {
            let position = crate::locate::locate(source, &field);
            Err(InputError {
                file: path.to_path_buf(),
                line: position.map(|p| p.0),
                column: position.map(|p| p.1),
                field: Some(field),
                message: format!(
                    "{value:e} is outside the range Hashi accepts: a number must be finite and zero or of magnitude \
                     {MIN_MAGNITUDE:e} to {MAX_MAGNITUDE:e} in SI units (beyond it f64 arithmetic can overflow to \
                     infinity or lose every digit)"
                ),
            })
        }
    }
}

/// The memory the machine has free for a new allocation (bytes): `MemAvailable` of
/// `/proc/meminfo`; `None` where that is not known (other systems), and then no estimate is
/// refused.
pub fn available_memory_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|line| line.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kib.checked_mul(1024)
}

/// A piece of work that would need more memory than the machine has free.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error(
    "{what} would need about {} of memory, more than the {} this machine has free",
    human_bytes(*.estimate_bytes),
    human_bytes(*.free_bytes as f64)
)]
pub struct MemoryShortfall {
    /// What needs it (`about 1e9 shell elements`, `a run of 2e8 steps of 1e-5 s`).
    pub what: String,
    /// The estimate (bytes; NaN or infinite when it overflowed).
    pub estimate_bytes: f64,
    /// Free memory (bytes, `MemAvailable`).
    pub free_bytes: u64,
}

/// Refuses `estimate` bytes beyond the memory the machine has free ([`MemoryShortfall`] gives
/// the estimate, the free memory and what `what` needs it).
pub fn check_memory(estimate: f64, what: &str) -> Result<(), MemoryShortfall> {
    check_memory_against(estimate, available_memory_bytes(), what)
}

/// [`check_memory`] against a given free memory (bytes; `None`: unknown, nothing refused).
pub fn check_memory_against(estimate: f64, available: Option<u64>, what: &str) -> Result<(), MemoryShortfall> {
    match available {
        Some(free) if estimate.is_nan() || estimate > free as f64 => {
            Err(MemoryShortfall { what: what.to_string(), estimate_bytes: estimate, free_bytes: free })
        }
        _ => Ok(()),
    }
}

/// Bytes in kB, MB, GB, TB (powers of 1000, 3 significant digits).
pub fn human_bytes(bytes: f64) -> String {
    let units = ["bytes", "kB", "MB", "GB", "TB", "PB", "EB"];
    let mut value = bytes;
    let mut unit = 0;
    while value >= 1000.0 && unit + 1 < units.len() {
        value /= 1000.0;
        unit += 1;
    }
    if unit == 0 { format!("{value:.0} bytes") } else { format!("{value:.3} {}", units[unit]) }
}

/// Estimated bytes to assemble a model: each element's stiffness and mass triplets (row,
/// column, value: 24 bytes) before duplicates are summed, twice (K and M), plus the nodes.
pub fn assembly_bytes(nodes: f64, element_dofs: &[(f64, usize)]) -> f64 {
    let triplets: f64 = element_dofs.iter().map(|(count, dofs)| count * (*dofs as f64).powi(2)).sum();
    2.0 * 24.0 * triplets + nodes * (24.0 + 6.0 * 48.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn memory_estimates_above_the_free_memory_are_refused() {
        assert!(check_memory_against(2.0e9, Some(1_000_000_000), "the model").is_err());
        assert!(check_memory_against(5.0e8, Some(1_000_000_000), "the model").is_ok());
        assert!(check_memory_against(f64::INFINITY, Some(1_000_000_000), "the model").is_err());
        assert!(check_memory_against(f64::NAN, Some(1_000_000_000), "the model").is_err());
        assert!(check_memory_against(1e30, None, "the model").is_ok());
        assert_eq!(human_bytes(6.9e12), "6.900 TB");
    }
}
