//! Random streams for Monte Carlo samples, reproducible whatever the thread count, the order in
//! which samples are computed, or the way they are split across machines (`--shard i/N`).
//!
//! **Derivation.** Sample `i` of a study with seed `s` draws from
//! `ChaCha8Rng::seed_from_u64(s)` with `set_stream(i)`: the study seed expands (rand_core's PCG32
//! expansion) into the 256-bit ChaCha key, and the sample index is ChaCha's 64-bit nonce. The
//! numbers of a sample therefore depend only on (s, i): no sample's stream is a continuation of
//! another's, and 2⁶⁴ samples are available per seed, each with 2⁶⁸ words before its stream
//! wraps. This is the same construction as the road synthesis (`road::generate_roughness`, seed +
//! stream) and the one verified with 1 and 2 rayon threads, Dask and Ray
//! (`shared/notes/dependencies.md`).
//!
//! **Substreams.** Within a sample, [`sample_substream`] splits the stream into 2³² disjoint
//! blocks of [`SUBSTREAM_WORDS`] = 2³⁶ 32-bit words by ChaCha's word position, so that
//! consumers drawing many numbers (a road profile, a random traffic pattern) do not shift the
//! numbers drawn for the scalar variables. Substream 0 is [`sample_stream`] itself. Blocks do
//! not overlap as long as each consumer draws fewer than 2³⁶ words (2³⁵ f64 draws).
//!
//! **Other generators seeded from the same study seed.** `road::generate_roughness(.., seed, stream)`
//! builds the same ChaCha8 stream as `sample_stream(seed, stream)`; a runner that uses both must
//! give them different seeds, e.g. [`derived_seed`]`(study_seed, purpose)`, or the road phases
//! would repeat the variables' numbers.
//!
//! The first numbers of a stream are pinned by a golden-value test (`tests/stats.rs`), so a change
//! in rand_chacha, rand_core's seed expansion or [`open_unit_uniform`] shows up as a failure.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::distributions::Distribution;

#[cfg(doc)]
use super::distributions::open_unit_uniform;

/// The generator of one Monte Carlo sample (ChaCha with 8 rounds).
pub type SampleRng = ChaCha8Rng;

/// Length of one substream of a sample, in 32-bit words (2³⁶).
pub const SUBSTREAM_WORDS: u128 = 1 << 36;

/// The random stream of sample `sample_index` of the study seeded by `study_seed`:
/// `ChaCha8Rng::seed_from_u64(study_seed)` with `set_stream(sample_index)`, at word 0.
pub fn sample_stream(study_seed: u64, sample_index: u64) -> SampleRng {
    let mut rng = ChaCha8Rng::seed_from_u64(study_seed);
    rng.set_stream(sample_index);
    rng
}

/// Substream `substream` of sample `sample_index`: [`sample_stream`] positioned at word
/// `substream × 2³⁶` (see the module documentation).
pub fn sample_substream(study_seed: u64, sample_index: u64, substream: u32) -> SampleRng {
    let mut rng = sample_stream(study_seed, sample_index);
    rng.set_word_pos(u128::from(substream) * SUBSTREAM_WORDS);
    rng
}

/// A seed for another purpose (another generator, another study phase) derived from a study
/// seed: the SplitMix64 finalizer (Steele, Lea & Flood, OOPSLA 2014) applied to
/// `study_seed + (purpose + 1) × 0x9E3779B97F4A7C15`. Different purposes give unrelated seeds;
/// the map is fixed, so derived seeds are as reproducible as the study seed.
pub fn derived_seed(study_seed: u64, purpose: u64) -> u64 {
    let mut z = study_seed.wrapping_add(purpose.wrapping_add(1).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// One draw of each variable for sample `sample_index`, in order, from substream 0 of
/// [`sample_stream`]: variable k uses the k-th 64-bit word, whatever the distributions (each
/// draw is by inversion of one uniform, and a deterministic variable consumes and ignores its
/// word). The
/// distributions should have been validated; an invalid one gives NaN.
pub fn draw_variables(distributions: &[Distribution], study_seed: u64, sample_index: u64) -> Vec<f64> {
    let mut rng = sample_stream(study_seed, sample_index);
    distributions.iter().map(|distribution| distribution.sample(&mut rng)).collect()
}
