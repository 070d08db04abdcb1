//! The corpus (seeds, saved inputs, regressions), running one case with its panic caught, the
//! minimiser, and the time-bounded campaign.

use std::cell::RefCell;
use std::collections::HashSet;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, Once};
use std::time::{Duration, Instant};

use crate::mutate::mutate;
use crate::targets::{Format, Outcome, model_tables, root, run};

/// A case taking longer than this is reported as slow (and saved).
pub const SLOW: Duration = Duration::from_secs(1);
/// A case taking longer than this stops the campaign (the input is saved first).
pub const HANG: Duration = Duration::from_secs(30);
/// A resident set above this stops the campaign (the input is saved first): an accepted input
/// may legitimately ask for a model of many GB, but not on a fuzzing machine.
pub const MEMORY_CAP_BYTES: u64 = 4 << 30;

/// One input of the corpus and where it came from.
#[derive(Clone, Debug)]
pub struct Entry {
    /// A file path or a description.
    pub origin: String,
    /// The bytes.
    pub bytes: Vec<u8>,
}

/// `fuzz/` in the repository.
pub fn fuzz_dir() -> PathBuf {
    root().join("fuzz")
}

fn files_in(folder: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(folder)
        .map(|entries| entries.filter_map(Result::ok).map(|entry| entry.path()).filter(|path| path.is_file()).collect())
        .unwrap_or_default();
    files.retain(|path| path.file_name().is_none_or(|name| name != "README.md"));
    files.sort();
    files
}

/// The seeds of a format: the shipped files named in `fuzz/seeds/<format>.txt` (one path a
/// line from the repository root; `#` starts a comment) and the files in
/// `fuzz/corpus/<format>/`. Every seed is a valid input. A model seed keeps a scenario's model
/// tables only.
pub fn seeds(format: Format) -> Vec<Entry> {
    let list = fuzz_dir().join("seeds").join(format!("{}.txt", format.name()));
    let text = std::fs::read_to_string(&list).unwrap_or_default();
    let mut paths: Vec<PathBuf> = text
        .lines()
        .map(|line| line.split('#').next().unwrap_or("").trim())
        .filter(|line| !line.is_empty())
        .map(|line| root().join(line))
        .collect();
    paths.extend(files_in(&fuzz_dir().join("corpus").join(format.name())));
    paths
        .into_iter()
        .map(|path| {
            let bytes = std::fs::read(&path).unwrap_or_else(|error| panic!("seed {}: {error}", path.display()));
            let bytes = if format == Format::Model {
                model_tables(&String::from_utf8_lossy(&bytes)).into_bytes()
            } else {
                bytes
            };
            Entry { origin: path.display().to_string(), bytes }
        })
        .collect()
}

/// The inputs of a format that once failed (minimised): `fuzz/regressions/<format>/`.
pub fn regressions(format: Format) -> Vec<Entry> {
    files_in(&fuzz_dir().join("regressions").join(format.name()))
        .into_iter()
        .filter_map(|path| Some(Entry { origin: path.display().to_string(), bytes: std::fs::read(&path).ok()? }))
        .collect()
}

thread_local! {
    static FUZZING: RefCell<bool> = const { RefCell::new(false) };
    static LAST_PANIC: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// Installs (once) a panic hook that records the panic of a fuzz case (message and place) in
/// the thread instead of printing it; panics elsewhere print as usual.
fn install_hook() {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if FUZZING.with(|flag| *flag.borrow()) {
                let place = info.location().map(|l| format!("{}:{}", l.file(), l.line())).unwrap_or_default();
                let message = info
                    .payload()
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| info.payload().downcast_ref::<String>().cloned())
                    .unwrap_or_default();
                LAST_PANIC.with(|last| *last.borrow_mut() = Some(format!("{place}: {message}")));
            } else {
                default(info);
            }
        }));
    });
}

/// A case that failed: a panic (its place and message) or a broken invariant.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Failure {
    /// `panic` or `invariant`.
    pub kind: &'static str,
    /// `file:line: message` of a panic, the invariant's message otherwise.
    pub message: String,
}

impl Failure {
    /// What identifies the failure while minimising: the panic's place (the message may
    /// quote the input), or the invariant's message up to its first colon.
    fn key(&self) -> String {
        let cut = if self.kind == "panic" { 2 } else { 1 };
        self.message.splitn(cut + 1, ':').take(cut).collect::<Vec<_>>().join(":")
    }
}

/// Runs one case with its panic caught.
pub fn execute(format: Format, bytes: &[u8]) -> Result<Outcome, Failure> {
    install_hook();
    FUZZING.with(|flag| *flag.borrow_mut() = true);
    let result = catch_unwind(AssertUnwindSafe(|| run(format, bytes)));
    FUZZING.with(|flag| *flag.borrow_mut() = false);
    match result {
        Ok(Outcome::Broken(message)) => Err(Failure { kind: "invariant", message }),
        Ok(outcome) => Ok(outcome),
        Err(_) => Err(Failure {
            kind: "panic",
            message: LAST_PANIC.with(|last| last.borrow_mut().take()).unwrap_or_else(|| "a panic".into()),
        }),
    }
}

/// Removes chunks of `input` (halves down to single bytes) while the same failure remains,
/// for at most `budget`.
pub fn minimise(format: Format, input: &[u8], failure: &Failure, budget: Duration) -> Vec<u8> {
    let started = Instant::now();
    let key = failure.key();
    let same = |candidate: &[u8]| matches!(execute(format, candidate), Err(f) if f.key() == key);
    let mut best = input.to_vec();
    let mut chunk = (best.len() / 2).max(1);
    while started.elapsed() < budget {
        let mut progressed = false;
        let mut start = 0;
        while start < best.len() && started.elapsed() < budget {
            let end = (start + chunk).min(best.len());
            let mut candidate = best[..start].to_vec();
            candidate.extend_from_slice(&best[end..]);
            if same(&candidate) {
                best = candidate;
                progressed = true;
            } else {
                start += chunk;
            }
        }
        if !progressed {
            if chunk == 1 {
                break;
            }
            chunk /= 2;
        }
    }
    best
}

/// A small deterministic generator (SplitMix64) for the decision bytes.
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    /// The next 64 bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// `count` bytes.
    pub fn bytes(&mut self, count: usize) -> Vec<u8> {
        (0..count.div_ceil(8)).flat_map(|_| self.next_u64().to_le_bytes()).take(count).collect()
    }
}

/// FNV-1a (64-bit) of bytes, to name saved inputs.
pub fn fnv(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |hash, byte| (hash ^ u64::from(*byte)).wrapping_mul(0x0100_0000_01b3))
}

/// Where failing and slow inputs are written: `HASHI_FUZZ_OUT`, else `target/fuzz-failures`.
pub fn out_dir() -> PathBuf {
    std::env::var_os("HASHI_FUZZ_OUT").map(PathBuf::from).unwrap_or_else(|| root().join("target/fuzz-failures"))
}

fn save(kind: &str, format: Format, bytes: &[u8]) -> PathBuf {
    save_as(&format!("{kind}-{:016x}", fnv(bytes)), format, bytes)
}

fn save_as(name: &str, format: Format, bytes: &[u8]) -> PathBuf {
    let dir = out_dir().join(format.name());
    let path = dir.join(name);
    if let Err(error) = std::fs::create_dir_all(&dir).and_then(|()| std::fs::write(&path, bytes)) {
        eprintln!("!! could not save {}: {error}", path.display());
    }
    path
}

/// What a campaign of one format did.
#[derive(Debug, Default)]
pub struct Report {
    /// Cases run.
    pub cases: u64,
    /// Cases accepted by the parser.
    pub accepted: u64,
    /// Distinct outcomes seen (accepted, or a refusal's message with numbers masked).
    pub outcomes: usize,
    /// Failures (one per distinct place), with the saved minimised input.
    pub failures: Vec<(Failure, PathBuf)>,
    /// Slow cases (above [`SLOW`]), with their time and saved input.
    pub slow: Vec<(Duration, PathBuf)>,
}

/// The outcome's signature: inputs with a new one join the pool of bases (a cheap stand-in
/// for coverage: the campaign is mutation-based, guided by distinct outcomes, not by coverage).
fn signature(outcome: &Outcome) -> String {
    match outcome {
        Outcome::Accepted => "accepted".into(),
        Outcome::Refused(message) | Outcome::Broken(message) => {
            let message = message.split_once(": ").map_or(message.as_str(), |(_, rest)| rest);
            let mut out = String::new();
            let mut quoted = false;
            for c in message.chars().take(160) {
                match c {
                    '`' => {
                        quoted = !quoted;
                        out.push('`');
                    }
                    _ if quoted => {}
                    '0'..='9' => {
                        if !out.ends_with('#') {
                            out.push('#');
                        }
                    }
                    _ => out.push(c),
                }
            }
            out
        }
    }
}

/// The input being run now, for the watchdog.
struct Current {
    format: Format,
    bytes: Vec<u8>,
    started: Instant,
    done: bool,
}

fn resident_bytes() -> Option<u64> {
    let statm = std::fs::read_to_string("/proc/self/statm").ok()?;
    let pages: u64 = statm.split_whitespace().nth(1)?.parse().ok()?;
    Some(pages * 4096)
}

/// A thread that saves the running input and ends the process when a case hangs (above
/// [`HANG`]) or the process grows above [`MEMORY_CAP_BYTES`]: neither can be caught.
fn watchdog(current: Arc<Mutex<Current>>) {
    std::thread::spawn(move || {
        loop {
            std::thread::sleep(Duration::from_millis(100));
            let Ok(current) = current.lock() else { return };
            if current.done {
                return;
            }
            let elapsed = current.started.elapsed();
            let memory = resident_bytes().unwrap_or(0);
            if elapsed > HANG || memory > MEMORY_CAP_BYTES {
                let kind = if elapsed > HANG { "hang" } else { "memory" };
                let path = save(kind, current.format, &current.bytes);
                eprintln!(
                    "!! fuzz {}: a case ran {:.1} s with {:.2} GB resident ({kind}); input saved to {}",
                    current.format.name(),
                    elapsed.as_secs_f64(),
                    memory as f64 / 1e9,
                    path.display()
                );
                std::process::exit(1);
            }
        }
    });
}

/// Fuzzes `format` for `budget` from `seed`: each case mutates an input of the pool (the seeds,
/// the regressions, and inputs that gave a new outcome) with decisions drawn from the seed's
/// stream. Failures are minimised and saved; slow cases are saved.
pub fn fuzz_format(format: Format, seed: u64, budget: Duration) -> Report {
    let started = Instant::now();
    let mut pool: Vec<Vec<u8>> =
        seeds(format).into_iter().chain(regressions(format)).map(|entry| entry.bytes).collect();
    let seed_count = pool.len();
    let mut rng = Rng::new(seed ^ (fnv(format.name().as_bytes())));
    let mut seen: HashSet<String> = HashSet::new();
    let mut failed: HashSet<String> = HashSet::new();
    let mut report = Report::default();
    let current = Arc::new(Mutex::new(Current { format, bytes: Vec::new(), started, done: false }));
    watchdog(Arc::clone(&current));
    let save_each = std::env::var_os("HASHI_FUZZ_SAVE_EACH").is_some();
    while started.elapsed() < budget {
        let base = &pool[(rng.next_u64() % pool.len() as u64) as usize];
        let count = 16 + (rng.next_u64() % 240) as usize;
        let decisions = rng.bytes(count);
        let input = mutate(base, &pool, &decisions);
        if let Ok(mut current) = current.lock() {
            current.bytes.clone_from(&input);
            current.started = Instant::now();
        }
        if save_each {
            // An allocation failure aborts the process: with HASHI_FUZZ_SAVE_EACH=1 the input
            // of every case is written first, so the one that aborted is on disk.
            save_as("current", format, &input);
        }
        let case_started = Instant::now();
        let result = execute(format, &input);
        let elapsed = case_started.elapsed();
        report.cases += 1;
        if elapsed > SLOW {
            let path = save("slow", format, &input);
            eprintln!(
                "!! fuzz {}: a case took {:.2} s; saved to {}",
                format.name(),
                elapsed.as_secs_f64(),
                path.display()
            );
            report.slow.push((elapsed, path));
        }
        match result {
            Ok(outcome) => {
                if matches!(outcome, Outcome::Accepted) {
                    report.accepted += 1;
                }
                if seen.insert(signature(&outcome)) && pool.len() < seed_count + 2000 && input.len() < 1 << 18 {
                    pool.push(input);
                }
            }
            Err(failure) => {
                if failed.insert(failure.key()) {
                    let small = minimise(format, &input, &failure, Duration::from_secs(10));
                    save("original", format, &input);
                    let path = save(failure.kind, format, &small);
                    eprintln!(
                        "!! fuzz {}: {} {} (case {}); minimised input ({} bytes) saved to {}",
                        format.name(),
                        failure.kind,
                        failure.message,
                        report.cases,
                        small.len(),
                        path.display()
                    );
                    report.failures.push((failure, path));
                }
            }
        }
    }
    if let Ok(mut current) = current.lock() {
        current.done = true;
    }
    report.outcomes = seen.len();
    report
}
