//! The one random number generator of hexopt: ChaCha8, seeded from the scenario's seed, so a
//! seeded result is the same on every platform and with every `rand` release.

use rand::SeedableRng;

/// The portable, seedable generator every optimizer draws from.
pub type Rng = rand_chacha::ChaCha8Rng;

/// A generator seeded from `seed`.
pub fn seeded(seed: u64) -> Rng {
    Rng::seed_from_u64(seed)
}
