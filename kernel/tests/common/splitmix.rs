//! splitmix64: a deterministic stream of uniform numbers in [-1, 1), so a
//! failing seeded test reproduces.

pub struct SplitMix(pub u64);

impl SplitMix {
    pub fn next(&mut self) -> f64 {
        (splitmix64(&mut self.0) >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    /// The next number rounded to f32.
    pub fn f32(&mut self) -> f32 {
        self.next() as f32
    }
}

/// One step of splitmix64: advances `state`, returns 64 mixed bits.
pub fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}
