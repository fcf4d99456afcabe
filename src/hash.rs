//! A 64-bit hash over exact bit patterns, for golden-trajectory tests.
//!
//! Word-wise FNV-1a with a final avalanche (the splitmix64 finaliser). Stable by
//! contract: the same words give the same hash in every build, on every platform.

pub(crate) struct StateHasher(u64);

impl StateHasher {
    pub fn new() -> Self {
        StateHasher(0xcbf2_9ce4_8422_2325)
    }
    #[inline]
    pub fn u64(&mut self, w: u64) {
        self.0 = (self.0 ^ w).wrapping_mul(0x0000_0100_0000_01b3);
        self.0 ^= self.0 >> 29;
    }
    #[inline]
    pub fn f64(&mut self, x: f64) {
        self.u64(x.to_bits())
    }
    pub fn finish(&self) -> u64 {
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
}
