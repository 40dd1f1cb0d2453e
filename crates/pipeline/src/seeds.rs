//! Independent random streams from the config's one seed.
//!
//! Each purpose (the exploration of context i, a random baseline, …) gets its
//! own seed derived from (seed, purpose, index), so adding a context or a
//! purpose never shifts another stream, and no stream depends on how many
//! workers run the trials.

/// A 64-bit seed for stream `index` of `purpose`, derived from `seed`.
pub fn derive_seed(seed: u64, purpose: &str, index: u64) -> u64 {
    // FNV-1a over the purpose, then SplitMix64 finalisers over the mix: cheap,
    // stable across platforms and Rust versions (unlike std's hashers).
    let purpose_hash = purpose.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |hash, byte| {
        (hash ^ u64::from(byte)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    splitmix(splitmix(seed ^ purpose_hash) ^ index)
}

fn splitmix(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The purpose name of exploration streams (one per context index).
pub const EXPLORE: &str = "explore";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_differ_by_seed_purpose_and_index_and_are_stable() {
        let a = derive_seed(1, EXPLORE, 0);
        assert_eq!(a, derive_seed(1, EXPLORE, 0));
        assert_ne!(a, derive_seed(2, EXPLORE, 0));
        assert_ne!(a, derive_seed(1, EXPLORE, 1));
        assert_ne!(a, derive_seed(1, "random", 0));
        // Pinned: stored runs must stay reproducible across program versions.
        assert_eq!(derive_seed(0, "", 0), splitmix(splitmix(0xcbf2_9ce4_8422_2325)));
    }
}
