//! The distributions of the dispersed quantities (what `[dispersions.*]` says) and their draws
//! from a case's streams.

use super::rotation::{dcm_of_quaternion, row_major};
use super::streams::Stream;
use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use serde::Serialize;

/// How the GNC's onboard value of a dispersed plant quantity is set.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Knowledge {
    /// The GNC keeps its nominal value (the dispersion is a knowledge error).
    Nominal,
    /// The GNC is given the dispersed value.
    True,
}

/// A scalar dispersion.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "distribution", rename_all = "snake_case")]
pub enum ScalarDist {
    None,
    /// Uniform in [min, max).
    Uniform {
        min: f64,
        max: f64,
    },
    /// nominal × (1 + U(−percent, percent) / 100).
    UniformPercent {
        percent: f64,
    },
    /// nominal + sigma N(0, 1), redrawn until in [min, max].
    Normal {
        sigma: f64,
        min: f64,
        max: f64,
    },
    /// nominal × (1 + sigma_percent N(0, 1) / 100), redrawn until within ± percent.
    NormalPercent {
        sigma_percent: f64,
        percent: f64,
    },
}

/// A 3-vector dispersion.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "distribution", rename_all = "snake_case")]
pub enum VectorDist {
    None,
    /// Each axis uniform in [min[k], max[k]).
    Uniform {
        min: [f64; 3],
        max: [f64; 3],
    },
    /// A uniformly random direction, the magnitude uniform in [magnitude_min, magnitude_max).
    UniformDirection {
        magnitude_min: f64,
        magnitude_max: f64,
    },
}

#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "distribution", rename_all = "snake_case")]
pub enum SeedDist {
    None,
    Uniform {
        min: i64,
        max: i64,
    },
    /// first + i.
    Offset {
        first: i64,
    },
}

#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "distribution", rename_all = "snake_case")]
pub enum AttitudeDist {
    None,
    UniformRotation,
}

/// The inertia: principal moments dispersed (only the percent forms of [`ScalarDist`]), the
/// principal axes optionally rotated, kept physical by redrawing.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InertiaDist {
    pub moments: ScalarDist,
    pub axes_max_deg: f64,
    pub gnc: Knowledge,
    pub max_tries: u32,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LimitDist {
    pub value: ScalarDist,
    pub gnc: Knowledge,
}

/// Every dispersed quantity (`none` where not dispersed).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Dispersions {
    pub sensor_seed: SeedDist,
    pub initial_rate: VectorDist,
    pub initial_attitude: AttitudeDist,
    pub inertia: InertiaDist,
    pub residual_dipole: VectorDist,
    pub orbit_phase: ScalarDist,
    pub orbit_node: ScalarDist,
    pub mtq_max: LimitDist,
    pub rw_torque_max: LimitDist,
    pub rw_h_max: LimitDist,
}

/// The sections of `[dispersions]`, in the order they are drawn and reported.
pub const QUANTITIES: [&str; 10] = [
    "sensor_seed",
    "initial_rate",
    "initial_attitude",
    "inertia",
    "residual_dipole",
    "orbit_phase",
    "orbit_node",
    "mtq_max",
    "rw_torque_max",
    "rw_h_max",
];

/// A scalar draw: the nominal value when the quantity is not dispersed.
pub(super) fn draw_scalar(d: &ScalarDist, s: &mut Stream, nominal: f64) -> f64 {
    match *d {
        ScalarDist::None => nominal,
        ScalarDist::Uniform { min, max } => s.uniform(min, max),
        ScalarDist::UniformPercent { percent } => nominal * (1.0 + percent / 100.0 * s.symmetric()),
        ScalarDist::Normal { sigma, min, max } => {
            if sigma == 0.0 {
                return nominal.clamp(min, max);
            }
            loop {
                let x = nominal + sigma * s.normal();
                if (min..=max).contains(&x) {
                    return x;
                }
            }
        }
        ScalarDist::NormalPercent { sigma_percent, percent } => loop {
            let e = sigma_percent * s.normal();
            if e.abs() <= percent {
                return nominal * (1.0 + e / 100.0);
            }
        },
    }
}

/// A 3-vector draw: the nominal value when the quantity is not dispersed.
pub(super) fn draw_vector(d: &VectorDist, s: &mut Stream, nominal: [f64; 3]) -> [f64; 3] {
    match *d {
        VectorDist::None => nominal,
        VectorDist::Uniform { min, max } => {
            let mut v = [0.0; 3];
            for k in 0..3 {
                v[k] = s.uniform(min[k], max[k]);
            }
            v
        }
        VectorDist::UniformDirection { magnitude_min, magnitude_max } => {
            let u = s.direction();
            let m = s.uniform(magnitude_min, magnitude_max);
            [m * u[0], m * u[1], m * u[2]]
        }
    }
}

/// Strictly physical principal moments: all > 0 and each below the sum of the other two.
pub fn physical_moments(l: &[f64; 3]) -> bool {
    l.iter().all(|x| x.is_finite() && *x > 0.0) && l[0] + l[1] > l[2] && l[0] + l[2] > l[1] && l[1] + l[2] > l[0]
}

/// Disperses the principal moments (and optionally the axes) of `nominal` (row-major),
/// redrawing until the result is physical.
pub(super) fn draw_inertia(d: &InertiaDist, s: &mut Stream, nominal: &[f64; 9]) -> Result<[f64; 9], String> {
    if d.moments == ScalarDist::None && d.axes_max_deg == 0.0 {
        return Ok(*nominal);
    }
    let diagonal = [1, 2, 3, 5, 6, 7].iter().all(|&k| nominal[k] == 0.0);
    // principal moments λ and axes R (columns), J = R diag(λ) Rᵀ
    let (lambda, r) = if diagonal {
        ([nominal[0], nominal[4], nominal[8]], Matrix3::identity())
    } else {
        let m = Matrix3::from_row_slice(nominal);
        let e = SymmetricEigen::new(0.5 * (m + m.transpose()));
        ([e.eigenvalues[0], e.eigenvalues[1], e.eigenvalues[2]], e.eigenvectors)
    };
    if !physical_moments(&lambda) {
        return Err(format!("the nominal inertia's principal moments {lambda:?} kg m² are not physical"));
    }
    for _ in 0..d.max_tries {
        let l = [
            draw_scalar(&d.moments, s, lambda[0]),
            draw_scalar(&d.moments, s, lambda[1]),
            draw_scalar(&d.moments, s, lambda[2]),
        ];
        let r = if d.axes_max_deg > 0.0 {
            // a rotation by an angle uniform in [0, max] about a uniformly random axis
            let axis = s.direction();
            let half = 0.5 * s.uniform(0.0, d.axes_max_deg.to_radians());
            let (sn, cs) = half.sin_cos();
            dcm_of_quaternion(&[sn * axis[0], sn * axis[1], sn * axis[2], cs]) * r
        } else {
            r
        };
        if !physical_moments(&l) {
            continue;
        }
        if diagonal && d.axes_max_deg == 0.0 {
            return Ok([l[0], 0.0, 0.0, 0.0, l[1], 0.0, 0.0, 0.0, l[2]]);
        }
        // nalgebra's 3×3 products sum k = 0, 1, 2 in order, as a plain loop would
        let j = r * Matrix3::from_diagonal(&Vector3::from(l)) * r.transpose();
        // exactly symmetric (the diagonal unchanged: 0.5 (x + x) = x)
        return Ok(row_major(&(0.5 * (j + j.transpose()))));
    }
    Err(format!(
        "no physical inertia in {} draws (positive principal moments satisfying the triangle inequality): the dispersion is too wide",
        d.max_tries
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Truth: dispersed inertias are physical and within the bounds, also when a wide
    /// dispersion needs redraws; a general (non-diagonal) J keeps its symmetry.
    #[test]
    fn inertia_kept_physical() {
        let nominal = [62.46, 0.0, 0.0, 0.0, 81.04, 0.0, 0.0, 0.0, 62.45];
        let d = InertiaDist {
            moments: ScalarDist::UniformPercent { percent: 60.0 },
            axes_max_deg: 0.0,
            gnc: Knowledge::Nominal,
            max_tries: 1000,
        };
        for i in 0..500 {
            let j = draw_inertia(&d, &mut Stream::new(1, "inertia", i), &nominal).unwrap();
            let l = [j[0], j[4], j[8]];
            assert!(physical_moments(&l), "{l:?}");
            for k in 0..3 {
                let r = l[k] / nominal[4 * k];
                assert!((0.4..=1.6).contains(&r));
            }
            assert_eq!([j[1], j[2], j[3], j[5], j[6], j[7]], [0.0; 6]);
        }
        let d = InertiaDist {
            moments: ScalarDist::UniformPercent { percent: 10.0 },
            axes_max_deg: 5.0,
            gnc: Knowledge::Nominal,
            max_tries: 1000,
        };
        let j = draw_inertia(&d, &mut Stream::new(1, "inertia", 0), &nominal).unwrap();
        assert_eq!(j[1], j[3]);
        assert_eq!(j[2], j[6]);
        assert_eq!(j[5], j[7]);
        assert!(j[1] != 0.0);
        let m = Matrix3::from_row_slice(&j);
        let e = SymmetricEigen::new(m).eigenvalues;
        assert!(physical_moments(&[e[0], e[1], e[2]]));
        let never = InertiaDist { moments: ScalarDist::UniformPercent { percent: 0.0 }, ..d.clone() };
        let flat = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 2.0];
        assert!(draw_inertia(&never, &mut Stream::new(1, "inertia", 0), &flat).is_err());
    }

    /// Truth: uniform percent draws stay within their bounds; normal draws are truncated.
    #[test]
    fn scalar_draws() {
        let mut s = Stream::new(5, "mtq_max", 0);
        for _ in 0..1000 {
            let x = draw_scalar(&ScalarDist::UniformPercent { percent: 5.0 }, &mut s, 30.0);
            assert!((28.5..=31.5).contains(&x));
            let y = draw_scalar(&ScalarDist::NormalPercent { sigma_percent: 2.0, percent: 3.0 }, &mut s, 30.0);
            assert!((29.1..=30.9).contains(&y));
            let z = draw_scalar(&ScalarDist::Uniform { min: 0.0, max: 1.0 }, &mut s, 5.0);
            assert!((0.0..1.0).contains(&z));
        }
    }
}
