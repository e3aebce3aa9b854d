//! Attitude quaternions, scalar-last (Markley & Crassidis, ch. 2.9).
//!
//! `q = [q₁₃; q₄]`, attitude matrix `A(q) = (q₄² − ‖q₁₃‖²) I − 2 q₄ [q₁₃×] + 2 q₁₃ q₁₃ᵀ`,
//! which maps N components to B components like `A_BN`. The product `⊗` is the one with
//! `A(q ⊗ p) = A(q) A(p)`.

use crate::attitude::skew;
use nalgebra::{Matrix3, Vector3, Vector4};
use serde::{Deserialize, Serialize};

/// A unit quaternion, scalar-last: `[x, y, z, w]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Quat(pub Vector4<f64>);

impl Quat {
    pub fn identity() -> Self {
        Quat(Vector4::new(0.0, 0.0, 0.0, 1.0))
    }

    pub fn vec(&self) -> Vector3<f64> {
        Vector3::new(self.0[0], self.0[1], self.0[2])
    }

    pub fn scalar(&self) -> f64 {
        self.0[3]
    }

    pub fn from_parts(v: Vector3<f64>, s: f64) -> Self {
        Quat(Vector4::new(v.x, v.y, v.z, s))
    }

    pub fn normalized(&self) -> Self {
        Quat(self.0 / self.0.norm())
    }

    /// `A(q)`, the DCM this quaternion represents.
    pub fn to_dcm(&self) -> Matrix3<f64> {
        let v = self.vec();
        let s = self.scalar();
        (s * s - v.norm_squared()) * Matrix3::identity() - 2.0 * s * skew(&v) + 2.0 * v * v.transpose()
    }

    /// The quaternion of a proper rotation matrix (Shepperd's method), with q₄ ≥ 0.
    pub fn from_dcm(a: &Matrix3<f64>) -> Self {
        let tr = a.trace();
        let candidates = [a[(0, 0)], a[(1, 1)], a[(2, 2)], tr];
        let (i_max, _) =
            candidates.iter().enumerate().fold((0, f64::MIN), |acc, (i, &x)| if x > acc.1 { (i, x) } else { acc });
        let q = match i_max {
            0 => Vector4::new(
                1.0 + 2.0 * a[(0, 0)] - tr,
                a[(0, 1)] + a[(1, 0)],
                a[(0, 2)] + a[(2, 0)],
                a[(1, 2)] - a[(2, 1)],
            ),
            1 => Vector4::new(
                a[(1, 0)] + a[(0, 1)],
                1.0 + 2.0 * a[(1, 1)] - tr,
                a[(1, 2)] + a[(2, 1)],
                a[(2, 0)] - a[(0, 2)],
            ),
            2 => Vector4::new(
                a[(2, 0)] + a[(0, 2)],
                a[(2, 1)] + a[(1, 2)],
                1.0 + 2.0 * a[(2, 2)] - tr,
                a[(0, 1)] - a[(1, 0)],
            ),
            _ => Vector4::new(a[(1, 2)] - a[(2, 1)], a[(2, 0)] - a[(0, 2)], a[(0, 1)] - a[(1, 0)], 1.0 + tr),
        };
        let q = Quat(q).normalized();
        if q.scalar() < 0.0 {
            Quat(-q.0)
        } else {
            q
        }
    }

    /// `self ⊗ p`, with `A(self ⊗ p) = A(self) A(p)` (Markley & Crassidis eq. 2.82).
    pub fn mul(&self, p: &Quat) -> Quat {
        let (qv, qs) = (self.vec(), self.scalar());
        let (pv, ps) = (p.vec(), p.scalar());
        Quat::from_parts(ps * qv + qs * pv - qv.cross(&pv), qs * ps - qv.dot(&pv))
    }

    /// The error quaternion of a small rotation vector δα with the Gibbs-like
    /// normalisation of the MEKF reset: `δq = [δα/2; 1] / ‖·‖`.
    pub fn from_small_angle(delta_alpha: &Vector3<f64>) -> Quat {
        Quat::from_parts(0.5 * delta_alpha, 1.0).normalized()
    }

    /// Quaternion of the kinematics over one step with constant ω:
    /// `q(t+h) = Φ(ω, h) q(t)` written as `exp(ω h) ⊗ q`.
    pub fn propagate(&self, omega: &Vector3<f64>, h: f64) -> Quat {
        let angle = omega.norm() * h;
        let dq = if angle < 1e-12 {
            Quat::from_parts(0.5 * h * omega, 1.0).normalized()
        } else {
            let axis = omega / omega.norm();
            Quat::from_parts(axis * (0.5 * angle).sin(), (0.5 * angle).cos())
        };
        dq.mul(self).normalized()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::attitude::dcm_from_rotation_vector;

    fn sample(i: u32) -> Matrix3<f64> {
        let f = i as f64;
        dcm_from_rotation_vector(&Vector3::new((f * 0.7).sin() * 3.0, (f * 1.3).cos() * 2.0, f * 0.37 % 3.1))
    }

    /// Truth: the round trip DCM → q → DCM is the identity map on rotations.
    #[test]
    fn dcm_round_trip() {
        for i in 0..50 {
            let a = sample(i);
            let back = Quat::from_dcm(&a).to_dcm();
            assert!((a - back).norm() < 1e-13, "case {i}");
        }
    }

    /// Truth: the defining property of the product, A(q ⊗ p) = A(q) A(p).
    #[test]
    fn product_composes_dcms() {
        for i in 0..20 {
            let (a, b) = (sample(i), sample(i + 100));
            let q = Quat::from_dcm(&a).mul(&Quat::from_dcm(&b));
            assert!((q.to_dcm() - a * b).norm() < 1e-13);
        }
    }

    /// Truth: for constant ω the kinematics dA/dt = −[ω×]A integrate to A(h) = exp(−[ωh×]) A(0).
    #[test]
    fn propagate_matches_exponential() {
        let a0 = sample(7);
        let w = Vector3::new(0.01, -0.02, 0.03);
        let q = Quat::from_dcm(&a0).propagate(&w, 2.0);
        let expected = dcm_from_rotation_vector(&(w * 2.0)) * a0;
        assert!((q.to_dcm() - expected).norm() < 1e-13);
    }
}
