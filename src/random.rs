//! The random stream for initial states: ChaCha20 seeded by a u64, with uniform and
//! Gaussian variates written here (on `libm`), so the same seed gives the same
//! bits on every platform and with every version of `rand`'s distributions.

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha20Rng;

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Random(ChaCha20Rng);

impl Random {
    pub fn new(seed: u64) -> Random {
        Random(ChaCha20Rng::seed_from_u64(seed))
    }

    /// The stream's position, for checkpoints: its seed and the number of 32-bit
    /// words consumed.
    pub fn position(&self) -> ([u8; 32], u128) {
        (self.0.get_seed(), self.0.get_word_pos())
    }

    /// The stream at a position that [`position`](Self::position) returned.
    pub fn at_position(seed: [u8; 32], word: u128) -> Random {
        let mut r = ChaCha20Rng::from_seed(seed);
        r.set_word_pos(word);
        Random(r)
    }

    /// A disk index uniform on 0..n (multiply-shift: no modulo bias worth a bit).
    pub fn below(&mut self, n: usize) -> usize {
        ((self.next_u64() as u128 * n as u128) >> 64) as usize
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }

    /// Uniform on (0, 1]: 53 random bits, never 0 (safe under a logarithm).
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 * (1.0 / 9_007_199_254_740_992.0)
    }

    /// Two independent standard normal variates (Box–Muller).
    pub fn gaussian_pair(&mut self) -> (f64, f64) {
        let u1 = self.uniform();
        let u2 = self.uniform();
        let r = crate::math::sqrt(-2.0 * libm::log(u1));
        let phi = 2.0 * core::f64::consts::PI * u2;
        let (s, c) = sin_cos(phi);
        (r * c, r * s)
    }
}

/// `(sin φ, cos φ)` with the bits of `libm::sin` and `libm::cos`, for φ in (0, 2π]:
/// above π/4 both reduce the argument as `libm::sincos` does, once (and `sincos` is
/// those two functions' branches side by side); below 1 the two functions are called
/// as they are, since their thresholds for tiny arguments differ from `sincos`'s.
#[inline]
fn sin_cos(phi: f64) -> (f64, f64) {
    if phi > 1.0 {
        libm::sincos(phi)
    } else {
        (libm::sin(phi), libm::cos(phi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sin_cos_has_the_bits_of_sin_and_cos() {
        let mut rng = Random::new(99);
        let tau = 2.0 * core::f64::consts::PI;
        let edges = [
            1.0,
            1.0 + f64::EPSILON,
            core::f64::consts::FRAC_PI_4,
            tau,
            tau * (1.0 - f64::EPSILON),
        ];
        let draws = (0..2_000_000).map(|_| tau * rng.uniform());
        for phi in edges.into_iter().chain(draws) {
            let (s, c) = sin_cos(phi);
            assert_eq!(s.to_bits(), libm::sin(phi).to_bits(), "sin {phi}");
            assert_eq!(c.to_bits(), libm::cos(phi).to_bits(), "cos {phi}");
        }
    }

    /// Pins the stream: an upgrade of rand_chacha that changes values must fail here.
    #[test]
    fn stream_is_pinned() {
        let mut r = Random::new(42);
        let first: [u64; 3] = [r.next_u64(), r.next_u64(), r.next_u64()];
        assert_eq!(
            first,
            [
                0x8398_bc11_d7b5_4878,
                0x6902_c9f9_a317_6399,
                0x190a_545d_0071_67d5
            ],
            "{first:x?}"
        );
    }
}
