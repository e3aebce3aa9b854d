//! The random streams of a campaign: one ChaCha20 stream per (campaign seed, quantity, case),
//! and the samplers drawn from it (see "Determinism" in the module above).

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha20Rng;

/// One quantity's random stream of one case.
pub struct Stream(ChaCha20Rng);

impl Stream {
    /// The stream of `quantity` (at most 24 bytes) for case `case` of a campaign `seed`.
    pub fn new(seed: u64, quantity: &str, case: u64) -> Stream {
        let tag = quantity.as_bytes();
        assert!(tag.len() <= 24, "stream tag {quantity:?} longer than 24 bytes");
        let mut key = [0u8; 32];
        key[..8].copy_from_slice(&seed.to_le_bytes());
        key[8..8 + tag.len()].copy_from_slice(tag);
        let mut rng = ChaCha20Rng::from_seed(key);
        rng.set_stream(case);
        rng.set_word_pos(0);
        Stream(rng)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }

    /// Uniform in [0, 1), a multiple of 2⁻⁵³.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
    }

    /// Uniform in [a, b).
    pub fn uniform(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }

    /// Uniform in (−1, 1).
    pub(super) fn symmetric(&mut self) -> f64 {
        loop {
            let x = 2.0 * self.unit() - 1.0;
            if x > -1.0 {
                return x;
            }
        }
    }

    /// An integer uniform in [lo, hi] (rejection: no modulo bias).
    pub fn integer(&mut self, lo: i64, hi: i64) -> i64 {
        assert!(lo <= hi);
        let span = (hi as i128 - lo as i128 + 1) as u128;
        if span > u64::MAX as u128 {
            return self.next_u64() as i64;
        }
        let span = span as u64;
        let zone = u64::MAX - (u64::MAX % span + 1) % span; // largest multiple of span, minus 1
        loop {
            let x = self.next_u64();
            if x <= zone {
                return (lo as i128 + (x % span) as i128) as i64;
            }
        }
    }

    /// A standard normal value (Marsaglia's polar method).
    pub fn normal(&mut self) -> f64 {
        loop {
            let (u, v) = (self.symmetric(), self.symmetric());
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                return u * (-2.0 * s.ln() / s).sqrt();
            }
        }
    }

    /// A point uniform in the open unit disc, (x, y, x² + y²) with x² + y² > 0.
    fn disc(&mut self) -> (f64, f64, f64) {
        loop {
            let (x, y) = (self.symmetric(), self.symmetric());
            let s = x * x + y * y;
            if s > 0.0 && s < 1.0 {
                return (x, y, s);
            }
        }
    }

    /// A direction uniform on the unit sphere (Marsaglia 1972).
    pub fn direction(&mut self) -> [f64; 3] {
        let (x, y, s) = self.disc();
        let r = 2.0 * (1.0 - s).sqrt();
        normalized3([x * r, y * r, 1.0 - 2.0 * s])
    }

    /// A unit quaternion uniform on S³, i.e. a rotation uniform over SO(3) (Haar measure),
    /// scalar-last `[x, y, z, w]` (Marsaglia 1972: two points in the unit disc).
    pub fn quaternion(&mut self) -> [f64; 4] {
        let (x1, x2, s1) = self.disc();
        let (x3, x4, s2) = self.disc();
        let f = ((1.0 - s1) / s2).sqrt();
        // Marsaglia's point (x1, x2, x3 f, x4 f): its first coordinate is the scalar part and
        // the norm is summed in this order, so that every campaign draws the attitudes it
        // always drew, bit for bit (any coordinate would do for the distribution).
        let (w, x, y, z) = (x1, x2, x3 * f, x4 * f);
        let n = (w * w + x * x + y * y + z * z).sqrt();
        [x / n, y / n, z / n, w / n]
    }
}

fn normalized3(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}

/// The Kolmogorov–Smirnov distance between the samples `x` and the CDF `cdf`.
#[cfg(test)]
pub(super) fn ks_distance(mut x: Vec<f64>, cdf: impl Fn(f64) -> f64) -> f64 {
    x.sort_by(f64::total_cmp);
    let n = x.len() as f64;
    x.iter()
        .enumerate()
        .map(|(k, &t)| {
            let f = cdf(t);
            (f - k as f64 / n).abs().max((f - (k + 1) as f64 / n).abs())
        })
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Truth: the streams are a function of (seed, quantity, case) only, and differ when any
    /// of them changes.
    #[test]
    fn streams_are_keyed() {
        let a: Vec<u64> = (0..4).map(|_| Stream::new(7, "inertia", 3).next_u64()).collect();
        assert!(a.windows(2).all(|w| w[0] == w[1]));
        let x = Stream::new(7, "inertia", 3).next_u64();
        assert_ne!(x, Stream::new(8, "inertia", 3).next_u64());
        assert_ne!(x, Stream::new(7, "inertia", 4).next_u64());
        assert_ne!(x, Stream::new(7, "orbit_node", 3).next_u64());
        // a known value: ChaCha20 is a fixed algorithm, so this never changes with the machine
        let mut s = Stream::new(0, "", 0);
        let first = s.next_u64();
        let mut r = ChaCha20Rng::from_seed([0u8; 32]);
        assert_eq!(first, r.next_u64());
    }

    /// Truth: integer draws stay in their bounds and reach both ends.
    #[test]
    fn integers_in_bounds() {
        let mut s = Stream::new(1, "t", 0);
        let v: Vec<i64> = (0..2000).map(|_| s.integer(-2, 3)).collect();
        assert!(v.iter().all(|x| (-2..=3).contains(x)));
        assert!(v.contains(&-2) && v.contains(&3));
        assert_eq!(s.integer(5, 5), 5);
        let big = s.integer(1, 2147483647);
        assert!((1..=2147483647).contains(&big));
    }

    /// Truth: uniform directions have uniform z (Archimedes) and zero mean.
    #[test]
    fn directions_are_uniform() {
        let n = 20_000;
        let mut s = Stream::new(3, "initial_rate", 9);
        let mut z: Vec<f64> = Vec::with_capacity(n);
        let mut m = [0.0; 3];
        for _ in 0..n {
            let d = s.direction();
            assert!(((d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() - 1.0).abs() < 1e-15);
            for k in 0..3 {
                m[k] += d[k] / n as f64;
            }
            z.push(d[2]);
        }
        let ks = ks_distance(z, |x| (x + 1.0) / 2.0);
        assert!(ks < 0.0138, "{ks}");
        assert!(m.iter().all(|x| x.abs() < 0.02));
    }
}
