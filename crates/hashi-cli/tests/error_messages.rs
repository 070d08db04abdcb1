//! An error is printed once, with its causes once each.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;
use std::process::Command;

/// Goal: an error whose message already holds its cause (`cannot lock the output folder
/// DIR: Not a directory (os error 20)`) is printed with that cause once; before, the cause was
/// repeated after the message (`...: Not a directory (os error 20): Not a directory (os error
/// 20)`). A context added by the command (the model file) still comes first.
#[test]
fn a_cause_is_printed_once() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let scratch = std::env::temp_dir().join(format!("hashi-error-messages-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).unwrap();
    // A file where the command wants a folder: creating DIR/vtk fails with "Not a directory".
    let file = scratch.join("a-file");
    std::fs::write(&file, "not a folder").unwrap();
    let output = Command::new(env!("CARGO_BIN_EXE_hashi"))
        .args(["modes", "examples/kim2003-ch4-girder-beam.toml", "--count", "2", "--vtk"])
        .arg(file.join("vtk"))
        .current_dir(&root)
        .output()
        .expect("hashi runs");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success(), "{stderr}");
    assert!(stderr.starts_with("error: cannot lock the output folder "), "{stderr}");
    assert_eq!(stderr.matches("(os error").count(), 1, "{stderr}");
    // A located input error keeps its file, line and field, printed once too.
    let bad = scratch.join("bad-model.toml");
    std::fs::write(&bad, "[bridge]\nkind = \"beam\"\nspans_m = [-3.0]\n").unwrap();
    let output = Command::new(env!("CARGO_BIN_EXE_hashi")).arg("modes").arg(&bad).output().expect("hashi runs");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success(), "{stderr}");
    assert_eq!(stderr.matches(&*bad.display().to_string()).count(), 1, "{stderr}");
    let _ = std::fs::remove_dir_all(&scratch);
}
