//! Named, independent, deterministic random streams derived from the run seed.
//!
//! Construction: the 64-bit run seed is expanded to the 256-bit ChaCha key with
//! SplitMix64 (four successive outputs, little-endian), and the [`Stream`] selects the
//! ChaCha 64-bit stream id (nonce) through `ChaCha8Rng::set_stream` (available on
//! `chacha20` 0.10's `ChaCha8Rng`, re-exported as `rand::rngs::ChaCha8Rng`). Distinct
//! stream ids under the same key are distinct, non-overlapping keystreams, so how many
//! numbers one stream consumes never shifts another.
//!
//! The key expansion is our own (not `SeedableRng::seed_from_u64`) so that the mapping
//! seed → numbers is fixed by this file alone, whatever `rand_core` does in a later
//! release. Stream ids are written out explicitly in [`Stream::id`]; reordering or
//! adding enum variants never changes an existing id. `StdRng` and `thread_rng` are
//! never used: both are unspecified across releases or non-deterministic.

use super::heterogeneity::HeterogeneousProperty;
use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;

/// One consumer of randomness. Each has its own ChaCha stream under the run seed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Stream {
    /// Random fissure geometry (RFGM, Sec. 2.5) with `generator: chacha`.
    Fissures,
    /// Weibull field of one property (Eq. 14); one sub-stream per property so that
    /// listing another property does not change this one's field.
    Heterogeneity(HeterogeneousProperty),
    /// Design sampling (Monte Carlo / Latin hypercube parameter draws).
    Sampling,
    /// Seed of replicate `k` of a design point (see [`derive_seed`]).
    Replicate(u32),
}

/// High 32 bits of a stream id: the kind; low 32 bits: the index within the kind.
const KIND_SHIFT: u32 = 32;

impl Stream {
    /// The ChaCha stream id (nonce). Fixed forever: changing one changes results.
    pub fn id(self) -> u64 {
        let (kind, index): (u64, u64) = match self {
            Stream::Fissures => (1, 0),
            Stream::Heterogeneity(p) => (
                2,
                match p {
                    HeterogeneousProperty::YoungsModulus => 0,
                    HeterogeneousProperty::Cohesion => 1,
                    HeterogeneousProperty::TensileStrength => 2,
                    HeterogeneousProperty::FrictionAngle => 3,
                },
            ),
            Stream::Sampling => (3, 0),
            Stream::Replicate(k) => (4, u64::from(k)),
        };
        (kind << KIND_SHIFT) | index
    }
}

/// SplitMix64 step (Steele, Lea & Flood 2014): advances `state` and returns a
/// well-mixed 64-bit word.
pub fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The 256-bit ChaCha key of a run seed: four SplitMix64 outputs, little-endian.
fn key_of(seed: u64) -> [u8; 32] {
    let mut state = seed;
    let mut key = [0u8; 32];
    for chunk in key.chunks_exact_mut(8) {
        chunk.copy_from_slice(&splitmix64(&mut state).to_le_bytes());
    }
    key
}

/// The generator of `stream` under run seed `seed`: key from the seed, stream id from
/// the stream, word position 0.
pub fn rng_for(seed: u64, stream: Stream) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::from_seed(key_of(seed));
    rng.set_stream(stream.id());
    rng
}

/// A derived 64-bit seed: the first `u64` of `stream` under `seed`. Used e.g. for the
/// seed of replicate `k` (`Stream::Replicate(k)`), so replicates draw new fissures and
/// heterogeneity while staying reproducible from the study seed.
pub fn derive_seed(seed: u64, stream: Stream) -> u64 {
    use rand::Rng;
    rng_for(seed, stream).next_u64()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    fn first(seed: u64, s: Stream, n: usize) -> Vec<u64> {
        let mut r = rng_for(seed, s);
        (0..n).map(|_| r.next_u64()).collect()
    }

    #[test]
    fn same_seed_same_stream_is_reproducible() {
        assert_eq!(first(42, Stream::Fissures, 16), first(42, Stream::Fissures, 16));
    }

    #[test]
    fn streams_and_seeds_differ() {
        let all = [
            Stream::Fissures,
            Stream::Sampling,
            Stream::Replicate(0),
            Stream::Replicate(1),
            Stream::Heterogeneity(HeterogeneousProperty::YoungsModulus),
            Stream::Heterogeneity(HeterogeneousProperty::Cohesion),
            Stream::Heterogeneity(HeterogeneousProperty::TensileStrength),
            Stream::Heterogeneity(HeterogeneousProperty::FrictionAngle),
        ];
        let ids: std::collections::BTreeSet<u64> = all.iter().map(|s| s.id()).collect();
        assert_eq!(ids.len(), all.len());
        let draws: std::collections::BTreeSet<Vec<u64>> = all.iter().map(|&s| first(7, s, 4)).collect();
        assert_eq!(draws.len(), all.len());
        assert_ne!(first(7, Stream::Fissures, 4), first(8, Stream::Fissures, 4));
    }

    /// Golden values: the seed → numbers mapping must never change silently (it would
    /// change every stored result). Update only on a deliberate, documented change.
    #[test]
    fn golden_first_values() {
        assert_eq!(rng_for(0, Stream::Fissures).get_stream(), 1 << 32);
        assert_eq!(first(0, Stream::Fissures, 2), GOLDEN_FISSURES_0);
    }

    const GOLDEN_FISSURES_0: [u64; 2] = [18_304_104_846_013_696_453, 10_984_705_267_607_150_657];

    #[test]
    fn derived_seeds_are_stable_and_distinct() {
        let a = derive_seed(1, Stream::Replicate(0));
        assert_eq!(a, derive_seed(1, Stream::Replicate(0)));
        assert_ne!(a, derive_seed(1, Stream::Replicate(1)));
        assert_ne!(a, derive_seed(2, Stream::Replicate(0)));
    }
}
