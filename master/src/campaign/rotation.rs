//! Quaternions and DCMs of the campaign, in the project's convention (README "Conventions",
//! `adcs_core::quaternion`): a quaternion is scalar-last, `q = [x, y, z, w]`, with the
//! attitude matrix `A(q) = (w² − ‖v‖²) I − 2 w [v×] + 2 v vᵀ` (v = [x, y, z]), which maps N
//! components to B components like `A_BN` (`v_B = A v_N`), and `A(q ⊗ p) = A(q) A(p)`.
//! The DCMs are nalgebra matrices; [`row_major`] gives the row-major array of the plan's
//! `A0_BN[i,j]` and `J[i,j]` parameters.

use nalgebra::Matrix3;

/// The DCM `A(q)` of a unit quaternion `q = [x, y, z, w]` (scalar last).
#[rustfmt::skip] // the matrix's rows
pub fn dcm_of_quaternion(q: &[f64; 4]) -> Matrix3<f64> {
    let [x, y, z, w] = *q;
    Matrix3::new(
        w * w + x * x - y * y - z * z, 2.0 * (x * y + w * z),         2.0 * (x * z - w * y),
        2.0 * (x * y - w * z),         w * w - x * x + y * y - z * z, 2.0 * (y * z + w * x),
        2.0 * (x * z + w * y),         2.0 * (y * z - w * x),         w * w - x * x - y * y + z * z,
    )
}

/// The quaternion `[x, y, z, w]` (scalar last, w ≥ 0) of a rotation DCM (Shepperd's method:
/// from the largest of the trace and the diagonal, no normalisation).
pub fn quaternion_of_dcm(a: &Matrix3<f64>) -> [f64; 4] {
    let (a11, a22, a33) = (a[(0, 0)], a[(1, 1)], a[(2, 2)]);
    let t = a11 + a22 + a33;
    // a[(i, j)] ± a[(j, i)]
    let sum = |i: usize, j: usize| a[(i, j)] + a[(j, i)];
    let diff = |i: usize, j: usize| a[(i, j)] - a[(j, i)];
    let q = if t >= a11 && t >= a22 && t >= a33 {
        let w = 0.5 * (1.0 + t).sqrt();
        [diff(1, 2) / (4.0 * w), diff(2, 0) / (4.0 * w), diff(0, 1) / (4.0 * w), w]
    } else if a11 >= a22 && a11 >= a33 {
        let x = 0.5 * (1.0 + 2.0 * a11 - t).sqrt();
        [x, sum(0, 1) / (4.0 * x), sum(0, 2) / (4.0 * x), diff(1, 2) / (4.0 * x)]
    } else if a22 >= a33 {
        let y = 0.5 * (1.0 + 2.0 * a22 - t).sqrt();
        [sum(0, 1) / (4.0 * y), y, sum(1, 2) / (4.0 * y), diff(2, 0) / (4.0 * y)]
    } else {
        let z = 0.5 * (1.0 + 2.0 * a33 - t).sqrt();
        [sum(0, 2) / (4.0 * z), sum(1, 2) / (4.0 * z), z, diff(0, 1) / (4.0 * z)]
    };
    if q[3] < 0.0 {
        [-q[0], -q[1], -q[2], -q[3]]
    } else {
        q
    }
}

/// The row-major array of a matrix: `[a11, a12, a13, a21, …, a33]`.
pub(super) fn row_major(a: &Matrix3<f64>) -> [f64; 9] {
    std::array::from_fn(|k| a[(k / 3, k % 3)])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::streams::{ks_distance, Stream};

    /// Truth: the convention of `adcs_core::quaternion`: q = [0, 0, sin(θ/2), cos(θ/2)] turns
    /// the frame by θ about z, A = [[c, s, 0], [−s, c, 0], [0, 0, 1]], and back; `row_major`
    /// reads the rows.
    #[test]
    fn scalar_last() {
        let th: f64 = 0.3;
        let q = [0.0, 0.0, (th / 2.0).sin(), (th / 2.0).cos()];
        let a = dcm_of_quaternion(&q);
        let want = Matrix3::new(th.cos(), th.sin(), 0.0, -th.sin(), th.cos(), 0.0, 0.0, 0.0, 1.0);
        assert!((a - want).abs().max() < 1e-15, "{a}");
        let back = quaternion_of_dcm(&a);
        assert!(back.iter().zip(q).all(|(b, q)| (b - q).abs() < 1e-15), "{back:?}");
        let minus = quaternion_of_dcm(&dcm_of_quaternion(&q.map(|c| -c)));
        assert!(minus[3] > 0.0, "w ≥ 0: {minus:?}");
        let m = Matrix3::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0);
        assert_eq!(row_major(&m), [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
    }

    /// Truth: for rotations uniform over SO(3), the rotation angle θ has the CDF
    /// (θ − sin θ)/π, and the mean DCM is 0. Kolmogorov–Smirnov on 20 000 draws (critical
    /// value at 0.1 %: 1.95/√n = 0.0138), and every DCM orthonormal with det +1.
    #[test]
    fn rotations_are_uniform() {
        let n = 20_000;
        let mut s = Stream::new(42, "initial_attitude", 0);
        let mut angles = Vec::with_capacity(n);
        let mut mean = Matrix3::zeros();
        for _ in 0..n {
            let q = s.quaternion();
            let a = dcm_of_quaternion(&q);
            assert!((a * a.transpose() - Matrix3::identity()).abs().max() < 1e-14);
            mean += a / n as f64;
            assert!((a.determinant() - 1.0).abs() < 1e-14);
            angles.push(((a.trace() - 1.0) / 2.0).clamp(-1.0, 1.0).acos());
            let back = quaternion_of_dcm(&a);
            let sgn = if q[3] < 0.0 { -1.0 } else { 1.0 };
            for k in 0..4 {
                assert!((back[k] - sgn * q[k]).abs() < 1e-12, "{q:?} {back:?}");
            }
        }
        let ks = ks_distance(angles, |t| (t - t.sin()) / std::f64::consts::PI);
        assert!(ks < 0.0138, "KS distance {ks}");
        assert!(mean.iter().all(|m| m.abs() < 0.02), "{mean:?}");
    }
}
