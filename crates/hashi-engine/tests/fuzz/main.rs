//! Fuzzing every input format on stable Rust (issue 15): the targets (`targets.rs`), the
//! mutations (`mutate.rs`, decided through `arbitrary`), and the corpus and campaign
//! (`campaign.rs`). `cargo test` replays the corpus: every seed is accepted, every regression
//! (an input that once panicked) runs without a panic, and a fixed-seed run of mutations
//! passes. The time-bounded campaign is an ignored test:
//!
//! ```text
//! HASHI_FUZZ_SECONDS=60 cargo test -p hashi-engine --test fuzz -- --ignored fuzz_campaign
//! ```
//!
//! (`HASHI_FUZZ_SEED` reruns a campaign; `HASHI_FUZZ_FORMATS=scenario,gmsh` picks formats.)
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod campaign;
mod mutate;
mod targets;

use std::time::{Duration, Instant};

use campaign::{Rng, execute, fuzz_format, regressions, seeds};
use targets::{Format, Outcome};

/// Every seed is a valid input of its format: the targets reach the parsers' checks, and the
/// seed lists name files of the right kind.
#[test]
fn every_seed_is_accepted() {
    let mut problems = Vec::new();
    for format in Format::ALL {
        let seeds = seeds(format);
        if seeds.is_empty() {
            problems.push(format!("{}: no seeds", format.name()));
        }
        for seed in seeds {
            match execute(format, &seed.bytes) {
                Ok(Outcome::Accepted) => {}
                other => problems.push(format!("{} seed {}: {other:?}", format.name(), seed.origin)),
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// Every input that once failed (`fuzz/regressions/<format>/`) now runs without a panic or a
/// broken invariant, in under 10 s.
#[test]
fn regressions_run_without_a_panic() {
    let mut problems = Vec::new();
    for format in Format::ALL {
        for entry in regressions(format) {
            let started = Instant::now();
            if let Err(failure) = execute(format, &entry.bytes) {
                problems.push(format!("{} {}: {} {}", format.name(), entry.origin, failure.kind, failure.message));
            }
            // Some regressions once hung (a model meshed for minutes): each must be quick now.
            if started.elapsed() > Duration::from_secs(10) {
                problems.push(format!(
                    "{} {}: took {:.1} s",
                    format.name(),
                    entry.origin,
                    started.elapsed().as_secs_f64()
                ));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// A fixed run of 150 mutated seeds per format (the same inputs every time) runs without a
/// panic or a broken invariant.
#[test]
fn mutated_seeds_run_without_a_panic() {
    let mut problems = Vec::new();
    for format in Format::ALL {
        let pool: Vec<Vec<u8>> = seeds(format).into_iter().map(|entry| entry.bytes).collect();
        let mut rng = Rng::new(15);
        for case in 0..150 {
            let base = &pool[case % pool.len()];
            let decisions = rng.bytes(64);
            let input = mutate::mutate(base, &pool, &decisions);
            if let Err(failure) = execute(format, &input) {
                let path = campaign::out_dir().join(format!("{}-replay-{case}", format.name()));
                std::fs::create_dir_all(campaign::out_dir()).ok();
                std::fs::write(&path, &input).ok();
                problems.push(format!(
                    "{} case {case} ({}): {} {}",
                    format.name(),
                    path.display(),
                    failure.kind,
                    failure.message
                ));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// The bounded campaign: `HASHI_FUZZ_SECONDS` (default 60) spread over the formats, from
/// `HASHI_FUZZ_SEED` (default: the clock, printed). Fails when any case panicked or broke an
/// invariant; each such input is minimised and saved under `target/fuzz-failures/<format>/`.
#[test]
#[ignore = "a time-bounded fuzz campaign: HASHI_FUZZ_SECONDS=60 cargo test -p hashi-engine --test fuzz -- --ignored"]
fn fuzz_campaign() {
    let seconds: f64 = std::env::var("HASHI_FUZZ_SECONDS").ok().and_then(|s| s.parse().ok()).unwrap_or(60.0);
    let seed: u64 = std::env::var("HASHI_FUZZ_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or_else(|| {
        std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(1, |d| d.as_nanos() as u64)
    });
    let wanted = std::env::var("HASHI_FUZZ_FORMATS").unwrap_or_default();
    let formats: Vec<Format> = Format::ALL
        .into_iter()
        .filter(|f| wanted.is_empty() || wanted.split(',').any(|w| w.trim() == f.name()))
        .collect();
    assert!(!formats.is_empty(), "HASHI_FUZZ_FORMATS={wanted} names no format");
    let budget = Duration::from_secs_f64(seconds / formats.len() as f64);
    println!(
        "fuzz campaign: HASHI_FUZZ_SEED={seed} HASHI_FUZZ_SECONDS={seconds} ({:.1} s per format)",
        budget.as_secs_f64()
    );
    let started = Instant::now();
    let mut failures = Vec::new();
    for format in formats {
        let report = fuzz_format(format, seed, budget);
        println!(
            "  {:<12} {:>7} cases, {:>6} accepted, {:>4} distinct outcomes, {} failures, {} slow (> 1 s)",
            format.name(),
            report.cases,
            report.accepted,
            report.outcomes,
            report.failures.len(),
            report.slow.len()
        );
        for (failure, path) in report.failures {
            failures.push(format!(
                "{} {}: {} (input: {})",
                format.name(),
                failure.kind,
                failure.message,
                path.display()
            ));
        }
        for (time, path) in report.slow {
            println!("    slow: {:.2} s, input {}", time.as_secs_f64(), path.display());
        }
    }
    println!("fuzz campaign: {:.1} s", started.elapsed().as_secs_f64());
    assert!(
        failures.is_empty(),
        "fuzz failures (rerun with HASHI_FUZZ_SEED={seed}; keep each minimised input in fuzz/regressions/<format>/):\n{}",
        failures.join("\n")
    );
}
