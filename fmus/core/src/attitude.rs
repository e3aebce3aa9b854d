//! Direction cosine matrix helpers: skew matrices, orthonormality, error angles.

use nalgebra::{Matrix3, Vector3};

/// `[v×]`, the cross-product matrix: `skew(a) * b == a.cross(&b)`.
#[inline]
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// Frobenius norm of `A Aᵀ − I`.
pub fn orthonormality_error(a: &Matrix3<f64>) -> f64 {
    (a * a.transpose() - Matrix3::identity()).norm()
}

/// `‖A Aᵀ − I‖_F²` from the six distinct entries of the symmetric `A Aᵀ` (the square of
/// [`orthonormality_error`], to rounding, for checks made on every step).
#[inline]
pub fn orthonormality_error_sq(a: &Matrix3<f64>) -> f64 {
    let row = |i: usize| Vector3::new(a[(i, 0)], a[(i, 1)], a[(i, 2)]);
    let (r0, r1, r2) = (row(0), row(1), row(2));
    let (d0, d1, d2) = (r0.dot(&r0) - 1.0, r1.dot(&r1) - 1.0, r2.dot(&r2) - 1.0);
    let (o01, o02, o12) = (r0.dot(&r1), r0.dot(&r2), r1.dot(&r2));
    d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * (o01 * o01 + o02 * o02 + o12 * o12)
}

/// One step of the symmetric orthonormalisation `A ← 1.5 A − 0.5 A Aᵀ A`
/// (seed report eq. 3); it converges quadratically to the nearest rotation.
pub fn orthonormalise_step(a: &Matrix3<f64>) -> Matrix3<f64> {
    1.5 * a - 0.5 * a * a.transpose() * a
}

/// Whether `a` is a proper rotation within `tol` (Frobenius norm of `AAᵀ − I`, and |det − 1|).
pub fn is_rotation(a: &Matrix3<f64>, tol: f64) -> bool {
    a.iter().all(|x| x.is_finite()) && orthonormality_error(a) <= tol && (a.determinant() - 1.0).abs() <= tol
}

/// Principal rotation angle of `A1 A2ᵀ` [rad], robust near 0 and π:
/// atan2(‖skew part‖, (tr − 1)/2) instead of a bare arccos.
pub fn principal_angle(a1: &Matrix3<f64>, a2: &Matrix3<f64>) -> f64 {
    principal_angle_of(&(a1 * a2.transpose()))
}

/// Principal rotation angle of a rotation matrix `a` [rad].
pub fn principal_angle_of(a: &Matrix3<f64>) -> f64 {
    let sin_vec = Vector3::new(a[(1, 2)] - a[(2, 1)], a[(2, 0)] - a[(0, 2)], a[(0, 1)] - a[(1, 0)]);
    let s = 0.5 * sin_vec.norm();
    let c = 0.5 * (a.trace() - 1.0);
    s.atan2(c)
}

/// Small-angle error vector θ of an error DCM `A_err ≈ I − [θ×]` [rad]:
/// θ = ½ (A₂₃ − A₃₂, A₃₁ − A₁₃, A₁₂ − A₂₁).
pub fn small_angle_vector(a_err: &Matrix3<f64>) -> Vector3<f64> {
    0.5 * Vector3::new(a_err[(1, 2)] - a_err[(2, 1)], a_err[(2, 0)] - a_err[(0, 2)], a_err[(0, 1)] - a_err[(1, 0)])
}

/// The coordinate axis least aligned with `u` (the smallest |uᵢ|, the first on ties): crossed
/// with `u` it gives a vector orthogonal to `u` of norm ≥ √(2/3)‖u‖.
#[inline]
pub fn least_aligned_axis(u: &Vector3<f64>) -> Vector3<f64> {
    let a = u.abs();
    if a.x <= a.y && a.x <= a.z {
        Vector3::x()
    } else if a.y <= a.z {
        Vector3::y()
    } else {
        Vector3::z()
    }
}

/// Rotation vector φ (‖φ‖ ≤ π) of a rotation matrix `a = exp(−[φ×])`, the inverse of
/// [`dcm_from_rotation_vector`]; for small angles it is [`small_angle_vector`] (which gives
/// sin‖φ‖ φ̂ and so vanishes again towards 180°). Near π the axis comes from the symmetric part,
/// (A + Aᵀ)/2 − cos φ I = (1 − cos φ) φ̂φ̂ᵀ, with the sign of the skew part.
pub fn rotation_vector_of(a: &Matrix3<f64>) -> Vector3<f64> {
    let v = small_angle_vector(a);
    let s = v.norm();
    let c = 0.5 * (a.trace() - 1.0);
    let angle = s.atan2(c);
    if angle < 1e-6 {
        // φ/sin φ = 1 + φ²/6: below 1e-12 relative
        return v;
    }
    if c > -0.5 {
        return v * (angle / s);
    }
    let m = 0.5 * (a + a.transpose()) - c * Matrix3::identity();
    let k = (0..3).max_by(|&i, &j| m[(i, i)].total_cmp(&m[(j, j)])).unwrap_or(0);
    let mut axis = m.column(k).into_owned();
    let n = axis.norm();
    if n.is_nan() || n <= 0.0 {
        return v * (angle / s.max(f64::MIN_POSITIVE));
    }
    axis /= n;
    if axis.dot(&v) < 0.0 {
        axis = -axis;
    }
    axis * angle
}

/// DCM of a rotation by the rotation vector `phi` in the passive (frame) sense used for
/// `A_BN`: `A = exp(−[φ×])` (Rodrigues). For small φ, `A ≈ I − [φ×]`.
pub fn dcm_from_rotation_vector(phi: &Vector3<f64>) -> Matrix3<f64> {
    let angle = phi.norm();
    let k = skew(phi);
    if angle < 1e-8 {
        return Matrix3::identity() - k + 0.5 * k * k;
    }
    let (s, c) = angle.sin_cos();
    Matrix3::identity() - (s / angle) * k + ((1.0 - c) / (angle * angle)) * k * k
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Truth: the full product A Aᵀ − I. The symmetric form gives its square to 1e-15
    /// (absolute, near rotations) and 1e-12 relative, on rotations, scaled and sheared matrices.
    #[test]
    fn orthonormality_error_sq_equals_full_product() {
        for i in 0..200 {
            let f = i as f64;
            let a = dcm_from_rotation_vector(&Vector3::new((0.3 * f).sin(), (0.7 * f).cos(), 0.1 * f));
            let mut b = a * (1.0 + 1e-7 * f);
            b[(i % 3, (i / 3) % 3)] += 1e-9 * f;
            for m in [a, b, a * 2.0] {
                let (x, y) = (orthonormality_error_sq(&m).sqrt(), orthonormality_error(&m));
                assert!((x - y).abs() <= 1e-15 + 1e-12 * y, "{x:e} vs {y:e}");
            }
        }
    }

    /// Truth: Rodrigues' formula (`dcm_from_rotation_vector`) is inverted, to 1e-12 rad, for
    /// angles from 1e-9 to π − 1e-9 about random axes (including the branch near π).
    #[test]
    fn rotation_vector_inverts_rodrigues() {
        for i in 0..400 {
            let f = i as f64;
            let axis = Vector3::new((0.37 * f).sin(), (0.71 * f).cos(), (1.3 * f + 0.2).sin()).normalize();
            let angle =
                [1e-9, 1e-4, 0.3, 1.5, 2.2, 3.0, std::f64::consts::PI - 1e-6, std::f64::consts::PI - 1e-9][i % 8];
            let phi = axis * angle;
            let back = rotation_vector_of(&dcm_from_rotation_vector(&phi));
            assert!((back - phi).norm() < 1e-12 + 1e-9 * (angle > 3.1) as u8 as f64, "{phi:?} -> {back:?}");
        }
        // exactly π: either sign of the axis is the same rotation
        let phi = Vector3::new(0.0, 0.6, 0.8) * std::f64::consts::PI;
        let back = rotation_vector_of(&dcm_from_rotation_vector(&phi));
        assert!((back - phi).norm() < 1e-7 || (back + phi).norm() < 1e-7, "{back:?}");
    }

    /// Truth: a rotation by θ about a unit axis has principal angle θ (definition).
    #[test]
    fn principal_angle_recovers_rotation_angle() {
        for &theta in &[0.0, 1e-9, 1e-6, 0.3, 1.5, 3.0] {
            let axis = Vector3::new(1.0, -2.0, 0.5).normalize();
            let a = dcm_from_rotation_vector(&(axis * theta));
            let got = principal_angle(&a, &Matrix3::identity());
            assert!((got - theta).abs() < 1e-12, "θ={theta} got {got}");
        }
    }

    /// Truth: for small φ, A ≈ I − [φ×], so the small-angle vector gives back φ to O(φ³).
    #[test]
    fn small_angle_vector_inverts_rodrigues() {
        let phi = Vector3::new(1e-4, -2e-4, 3e-4);
        let got = small_angle_vector(&dcm_from_rotation_vector(&phi));
        assert!((got - phi).norm() < 1e-11);
    }

    /// Truth: the fixed-point iteration converges to an orthonormal matrix (Bar-Itzhack).
    #[test]
    fn orthonormalisation_restores_rotation() {
        let mut a = dcm_from_rotation_vector(&Vector3::new(0.3, 0.2, -0.1));
        a[(0, 1)] += 1e-6;
        for _ in 0..3 {
            a = orthonormalise_step(&a);
        }
        assert!(orthonormality_error(&a) < 1e-14);
        assert!((a.determinant() - 1.0).abs() < 1e-14);
    }
}
