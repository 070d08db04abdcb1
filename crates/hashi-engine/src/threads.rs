//! How many worker threads a command uses: at most one per core, and no more parallel
//! transits than the free memory holds. Pure functions of the request and the machine's
//! figures, so they are tested without the machine; the notices are for the user.

/// Why fewer worker threads are used than were asked for; `Display` is the notice printed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ThreadNotice {
    /// More threads were asked for than the machine has cores.
    Cores {
        /// Threads asked for.
        requested: usize,
        /// The machine's cores, the threads used.
        cores: usize,
    },
    /// The free memory holds fewer parallel transits than threads.
    Memory {
        /// Threads that would have run.
        threads: usize,
        /// Estimated bytes of one transit.
        per_job: f64,
        /// Free bytes.
        free: u64,
        /// Transits run at a time.
        fit: usize,
    },
}

impl std::fmt::Display for ThreadNotice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use hashi_input::limits::human_bytes;
        match *self {
            ThreadNotice::Cores { requested, cores } => {
                write!(f, "notice: --threads {requested} lowered to {cores}, the number of cores of this machine")
            }
            ThreadNotice::Memory { threads, per_job, free, fit } => write!(
                f,
                "notice: {threads} transits at once would need about {} of memory ({} each), more than the {} \
                 free: running {fit} at a time",
                human_bytes(per_job * threads as f64),
                human_bytes(per_job),
                human_bytes(free as f64)
            ),
        }
    }
}

/// The worker threads to use for `--threads requested` (0: one per core) on a machine with
/// `cores` cores: at most one per core (more only compete for the same cores and, in the
/// hundreds of thousands, exhaust the system), with a notice when the request was lowered.
pub fn capped_threads(requested: usize, cores: usize) -> (usize, Option<ThreadNotice>) {
    let cores = cores.max(1);
    if requested > cores { (cores, Some(ThreadNotice::Cores { requested, cores })) } else { (requested, None) }
}

/// The worker threads for `threads` (0: one per core) parallel jobs of `per_job` bytes each
/// when `free` bytes are free: at most as many as the free memory holds (at least one; a job
/// that does not fit alone is refused by the run itself), with a notice when lowered.
pub fn memory_capped_threads(
    threads: usize,
    cores: usize,
    per_job: f64,
    free: Option<u64>,
) -> (usize, Option<ThreadNotice>) {
    let effective = if threads == 0 { cores.max(1) } else { threads };
    let Some(free) = free else { return (threads, None) };
    if per_job.is_nan() || per_job <= 0.0 {
        return (threads, None);
    }
    let fit = ((free as f64 / per_job).floor() as usize).max(1);
    if fit < effective {
        (fit, Some(ThreadNotice::Memory { threads: effective, per_job, free, fit }))
    } else {
        (threads, None)
    }
}

/// The worker threads for `--threads requested` (0: one per core) on this machine: at most
/// one per core (`std::thread::available_parallelism`, [`capped_threads`]) and, for jobs of
/// `per_job` bytes each (`None`: not estimated), no more than its free memory holds
/// ([`memory_capped_threads`]). Returns the notices of what was lowered, in order.
pub fn machine_threads(requested: usize, per_job: Option<f64>) -> (usize, Vec<ThreadNotice>) {
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get);
    let (threads, notice) = capped_threads(requested, cores);
    let mut notices: Vec<ThreadNotice> = notice.into_iter().collect();
    let Some(per_job) = per_job else { return (threads, notices) };
    let free = hashi_input::limits::available_memory_bytes();
    let (threads, notice) = memory_capped_threads(threads, cores, per_job, free);
    notices.extend(notice);
    (threads, notices)
}

#[cfg(test)]
mod tests {
    use super::capped_threads;

    /// `--threads` above the core count is lowered to it with a notice; 0 (one per core) and
    /// counts within it are kept silently.
    #[test]
    fn threads_are_capped_at_the_core_count() {
        let (threads, notice) = capped_threads(100_000, 2);
        assert_eq!(threads, 2);
        assert!(notice.is_some_and(|notice| notice.to_string().contains("--threads 100000 lowered to 2")));
        assert_eq!(capped_threads(2, 2), (2, None));
        assert_eq!(capped_threads(0, 2), (0, None));
        assert_eq!(capped_threads(3, 0).0, 1);
    }

    /// Parallel transits are limited to as many as the free memory holds, with a notice; one
    /// always runs (the run refuses it alone if it does not fit), and unknown memory limits
    /// nothing.
    #[test]
    fn parallel_transits_are_limited_by_the_free_memory() {
        use super::memory_capped_threads;
        let (threads, notice) = memory_capped_threads(8, 8, 3.0e9, Some(10_000_000_000));
        assert_eq!(threads, 3);
        assert!(notice.is_some_and(|notice| notice.to_string().contains("running 3 at a time")));
        assert_eq!(memory_capped_threads(0, 2, 3.0e9, Some(10_000_000_000)), (0, None));
        assert_eq!(memory_capped_threads(0, 4, 3.0e9, Some(10_000_000_000)).0, 3);
        assert_eq!(memory_capped_threads(4, 4, 3.0e12, Some(10_000_000_000)).0, 1);
        assert_eq!(memory_capped_threads(4, 4, 3.0e12, None), (4, None));
    }
}

/// Why a pool of worker threads could not be started.
#[derive(Debug, thiserror::Error)]
#[error("the {threads} worker threads could not be started: {message}")]
pub struct ThreadPoolError {
    /// Threads asked for.
    pub threads: usize,
    /// The system's reason.
    pub message: String,
}

/// Runs `work` with `threads` worker threads for every parallel kernel it reaches (the
/// eigen-analysis's operator pieces and row chunks, parallel transits): a rayon pool of that
/// size, installed for the call. The eigen-analysis's results do not depend on the count, bit
/// for bit (`hashi_core::eigen`), so neither does anything computed from them.
pub fn on_threads<T: Send>(threads: usize, work: impl FnOnce() -> T + Send) -> Result<T, ThreadPoolError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()
        .map_err(|error| ThreadPoolError { threads, message: error.to_string() })?;
    Ok(pool.install(work))
}
