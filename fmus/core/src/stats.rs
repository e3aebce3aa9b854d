//! Statistics of sample sets: the one percentile of the project, Hyndman & Fan's type 7
//! (linear interpolation between closest ranks, numpy's default), for the units' tests and the
//! master's figures alike.

/// The `p`-quantile (0 ≤ p ≤ 1) of `samples` by linear interpolation between closest ranks
/// (Hyndman & Fan type 7, numpy's default): with the sorted x₀ ≤ … ≤ x_{n−1} and
/// h = (n − 1) p, the value x_⌊h⌋ + (h − ⌊h⌋)(x_⌊h⌋₊₁ − x_⌊h⌋). `None` for no samples; NaN if
/// any sample is NaN (an error must not hide).
///
/// # Panics
/// If `p` is outside [0, 1] (or NaN).
pub fn percentile(samples: &[f64], p: f64) -> Option<f64> {
    assert!((0.0..=1.0).contains(&p), "percentile: p = {p} outside [0, 1]");
    // an empty or NaN-holding copy sorts too: `percentile_sorted` then gives None or NaN
    let mut x = samples.to_vec();
    x.sort_by(f64::total_cmp);
    percentile_sorted(&x, p)
}

/// [`percentile`] of samples already sorted in ascending order, without the sort (and without
/// the check of `p`, which must lie in [0, 1]: above 1 it indexes out of bounds). `None` for no
/// samples, NaN if any sample is NaN.
pub fn percentile_sorted(sorted: &[f64], p: f64) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    if sorted.iter().any(|v| v.is_nan()) {
        return Some(f64::NAN);
    }
    let x = sorted;
    let h = (x.len() - 1) as f64 * p;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(x.len() - 1);
    Some(x[lo] + (h - lo as f64) * (x[hi] - x[lo]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Truth: numpy.percentile (type 7) by hand, h = (n − 1)p. [1, 2, 3, 4]: p = 0.5 gives
    /// h = 1.5, 2 + 0.5·1 = 2.5 (exact); p = 0.9973 gives h = 2.9919, 3 + 0.9919·1 = 3.9919
    /// (numpy 3.9919000000000002; 1e-12); p = 0 and 1 the extremes (exact). Unsorted
    /// [3, 1, 4, 1, 5] (sorted 1, 1, 3, 4, 5): p = 0.25 → 1, 0.5 → 3, 0.9 → h = 3.6,
    /// 4 + 0.6·1 = 4.6 (1e-12). [0, 10] at 0.9973 → 9.973; 0..=10000 at 0.9973 → 9973.
    #[test]
    fn type7_matches_numpy() {
        let x = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(percentile(&x, 0.5), Some(2.5));
        assert!((percentile(&x, 0.9973).unwrap() - 3.9919).abs() < 1e-12);
        assert_eq!(percentile(&x, 0.0), Some(1.0));
        assert_eq!(percentile(&x, 1.0), Some(4.0));
        let y = [3.0, 1.0, 4.0, 1.0, 5.0];
        assert_eq!(percentile(&y, 0.0), Some(1.0));
        assert_eq!(percentile(&y, 0.25), Some(1.0));
        assert_eq!(percentile(&y, 0.5), Some(3.0));
        assert!((percentile(&y, 0.9).unwrap() - 4.6).abs() < 1e-12);
        assert_eq!(percentile(&y, 1.0), Some(5.0));
        assert!((percentile(&[10.0, 0.0], 0.9973).unwrap() - 9.973).abs() < 1e-12);
        let z: Vec<f64> = (0..=10000).rev().map(f64::from).collect();
        assert!((percentile(&z, 0.9973).unwrap() - 9973.0).abs() < 1e-9);
    }

    /// Truth: the edge cases of the definition. One sample is every percentile (h = 0, exact);
    /// no samples → None; a NaN anywhere → NaN, sorted or not, whatever p.
    #[test]
    fn one_sample_empty_and_nan() {
        for p in [0.0, 0.5, 0.9973, 1.0] {
            assert_eq!(percentile(&[4.0], p), Some(4.0));
            assert_eq!(percentile_sorted(&[4.0], p), Some(4.0));
            assert_eq!(percentile(&[], p), None);
            assert_eq!(percentile_sorted(&[], p), None);
            assert!(percentile(&[1.0, f64::NAN], p).unwrap().is_nan());
            assert!(percentile(&[f64::NAN, 1.0, 2.0], p).unwrap().is_nan());
            assert!(percentile_sorted(&[1.0, 2.0, f64::NAN], p).unwrap().is_nan());
        }
    }

    /// Truth: `percentile` is `percentile_sorted` of the sorted copy, bit for bit, on samples
    /// where the interpolation rounds (p = 0.9973 on 0.1·k² with a sign flip).
    #[test]
    fn sorted_variant_is_the_same_without_the_sort() {
        let v: Vec<f64> = (0..37).map(|k| 0.1 * f64::from(k * k) * if k % 3 == 0 { -1.0 } else { 1.0 }).collect();
        let mut s = v.clone();
        s.sort_by(f64::total_cmp);
        for p in [0.0, 0.1, 0.5, 0.9973, 1.0] {
            assert_eq!(percentile(&v, p).unwrap().to_bits(), percentile_sorted(&s, p).unwrap().to_bits());
        }
        assert!((percentile_sorted(&[1.0, 2.0, 3.0, 4.0], 0.9973).unwrap() - 3.9919).abs() < 1e-12);
    }

    #[test]
    #[should_panic(expected = "outside [0, 1]")]
    fn p_above_one_is_refused() {
        percentile(&[1.0, 2.0], 1.5);
    }

    #[test]
    #[should_panic(expected = "outside [0, 1]")]
    fn p_nan_is_refused() {
        percentile(&[1.0, 2.0], f64::NAN);
    }
}
