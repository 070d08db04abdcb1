//! A closed standard output (`hashi ... | head` after head has exited) ends the program quietly
//! instead of a panic (issue 14).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::{Command, Stdio};

/// Goal: with its standard output a pipe whose reading end is already closed (so the first
/// write fails with EPIPE, deterministically), `hashi vehicle --list` and `hashi schema` exit
/// with status 0 and print nothing on standard error (before: status 101 and "failed printing
/// to stdout: Broken pipe").
#[test]
fn a_closed_standard_output_ends_the_program_quietly() {
    for arguments in [vec!["vehicle", "--list"], vec!["schema"]] {
        let (reader, writer) = std::io::pipe().expect("a pipe");
        drop(reader);
        let output = Command::new(env!("CARGO_BIN_EXE_hashi"))
            .args(&arguments)
            .stdout(Stdio::from(writer))
            .stderr(Stdio::piped())
            .output()
            .expect("hashi runs");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(output.status.success(), "{arguments:?}: {:?}, {stderr}", output.status);
        assert!(stderr.is_empty(), "{arguments:?}: {stderr}");
    }
}
