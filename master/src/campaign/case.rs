//! The case: the shared plan of a campaign, the nominal values of the dispersed quantities,
//! the inputs of case i drawn from its streams, and the case applied to the plan.

use super::draws::{draw_inertia, draw_scalar, draw_vector, AttitudeDist, Knowledge, ScalarDist, SeedDist, VectorDist};
use super::rotation::{dcm_of_quaternion, quaternion_of_dcm, row_major};
use super::streams::Stream;
use super::{Campaign, CampaignError};
use crate::mission::MissionPlan;
use cosim::scenario::Scenario;
use cosim::ssp::{self, ParamValue};
use cosim::system::{self, BuildOptions, SystemPlan, ValueOrigin};
use nalgebra::Matrix3;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

impl Campaign {
    /// The texts that determine the runs besides the FMUs: the campaign, the scenario and the
    /// system (for the campaign's identity).
    pub fn identity_texts(&self) -> Result<Vec<(String, Vec<u8>)>, crate::Error> {
        let read =
            |p: &Path| std::fs::read(p).map_err(|e| crate::Error::Io(format!("cannot read {}: {e}", p.display())));
        let mut v = vec![("campaign".to_string(), self.text.clone().into_bytes())];
        v.push((
            "scenario".into(),
            match &self.scenario {
                Some(p) => read(p)?,
                None => crate::defaults::DEFAULT_SCENARIO.as_bytes().to_vec(),
            },
        ));
        v.push((
            "system".into(),
            match &self.system {
                Some(p) => read(p)?,
                None => crate::defaults::DEFAULT_SSD.as_bytes().to_vec(),
            },
        ));
        Ok(v)
    }

    /// The shared plan of every run: the system and scenario with the campaign's stop and
    /// settling times, checked once.
    pub fn base_plan(&self, fmu_dir: Option<PathBuf>) -> Result<MissionPlan, crate::Error> {
        let loaded = match &self.system {
            Some(p) => ssp::load(p)?,
            None => crate::defaults::load_default()?,
        };
        let mut scenario = match &self.scenario {
            Some(p) => {
                let text = std::fs::read_to_string(p)
                    .map_err(|e| crate::Error::Io(format!("cannot read the scenario {}: {e}", p.display())))?;
                Scenario::parse(&text, &p.display().to_string())?
            }
            None => crate::defaults::default_scenario(),
        };
        if let Some(s) = self.settling_time_s {
            scenario.metrics.insert("settling_time_s".into(), toml::Value::Float(s));
        }
        let opts = BuildOptions { fmu_dir, overrides: Vec::new(), stop_time_s: self.stop_time_s, seed: None };
        MissionPlan::new(system::build(&loaded, &scenario, &opts)?)
    }

    /// The nominal values of the dispersed quantities, from the plan (its parameter values,
    /// else the FMUs' start values). Refuses a plan that lacks a variable a dispersion sets.
    pub fn nominal(&self, mission: &MissionPlan) -> Result<Nominal, crate::Error> {
        let truth = mission.config.truth.clone();
        let gnc = mission.config.gnc.clone();
        let plan = &mission.system;
        let get = |comp: &str, var: &str| -> Option<f64> { plan_value(plan, comp, var) };
        let must = |var: &str, why: &str| -> Result<f64, crate::Error> {
            get(&truth, var).ok_or_else(|| {
                CampaignError(format!(
                    "the campaign needs the parameter `{truth}.{var}` ({why}), which the system does not have"
                ))
                .into()
            })
        };
        let vec = |base: &str, why: &str| -> Result<[f64; 3], crate::Error> {
            let n = system::vec3_names(base);
            Ok([must(&n[0], why)?, must(&n[1], why)?, must(&n[2], why)?])
        };
        let mat = |base: &str, why: &str| -> Result<[f64; 9], crate::Error> {
            let n = system::mat3_names(base);
            let mut m = [0.0; 9];
            for k in 0..9 {
                m[k] = must(&n[k], why)?;
            }
            Ok(m)
        };
        let seed = plan.scenario.seed.unwrap_or(0);
        let sensor_seed = plan
            .components
            .iter()
            .find_map(|c| {
                c.parameters.iter().find(|p| p.var.name == plan.scenario.seed_parameter).and_then(|p| match p.value {
                    ParamValue::Integer(x) => Some(x),
                    _ => None,
                })
            })
            .unwrap_or(seed);
        let gnc_has = |var: &str| plan.components.iter().any(|c| c.name == gnc && c.fmu.variable(var).is_some());
        let d = &self.dispersions;
        for (know, var, q) in [
            (d.inertia.gnc, "J[1,1]", "inertia"),
            (d.mtq_max.gnc, "mtq_max", "mtq_max"),
            (d.rw_torque_max.gnc, "rw_torque_max", "rw_torque_max"),
            (d.rw_h_max.gnc, "rw_h_max", "rw_h_max"),
        ] {
            if know == Knowledge::True && !gnc_has(var) {
                return Err(CampaignError(format!(
                    "[dispersions.{q}] gnc = \"true\": the GNC component `{gnc}` has no parameter `{var}`"
                ))
                .into());
            }
        }
        Ok(Nominal {
            truth: truth.clone(),
            gnc: gnc.clone(),
            sensor_seed,
            omega0_bn_b: vec("omega0_BN_B", "the initial rate")?,
            a0_bn: mat("A0_BN", "the initial attitude")?,
            j: mat("J", "the inertia")?,
            m_res_b: vec("m_res_B", "the residual dipole")?,
            orbit_nu0: must("orbit_nu0", "the orbit phase")?,
            orbit_raan: must("orbit_raan", "the orbit node")?,
            mtq_max: must("mtq_max", "the magnetorquer limit")?,
            rw_torque_max: must("rw_torque_max", "the wheel torque limit")?,
            rw_h_max: must("rw_h_max", "the wheel momentum limit")?,
        })
    }

    /// The inputs of case `i`: a pure function of (campaign seed, i) and the nominal values.
    pub fn case(&self, nominal: &Nominal, i: u64) -> Result<CaseInputs, String> {
        let d = &self.dispersions;
        let s = |q: &str| Stream::new(self.seed, q, i);
        let sensor_seed = match d.sensor_seed {
            SeedDist::None => nominal.sensor_seed,
            SeedDist::Uniform { min, max } => s("sensor_seed").integer(min, max),
            SeedDist::Offset { first } => {
                let x = first as i128 + i as i128;
                i32::try_from(x).map_err(|_| format!("sensor seed {first} + {i} does not fit an FMI Integer"))? as i64
            }
        };
        let omega0_bn_b = draw_vector(&d.initial_rate, &mut s("initial_rate"), nominal.omega0_bn_b);
        let a0_bn = match d.initial_attitude {
            AttitudeDist::None => nominal.a0_bn,
            AttitudeDist::UniformRotation => row_major(&dcm_of_quaternion(&s("initial_attitude").quaternion())),
        };
        let j = draw_inertia(&d.inertia, &mut s("inertia"), &nominal.j)?;
        let m_res_b = draw_vector(&d.residual_dipole, &mut s("residual_dipole"), nominal.m_res_b);
        let orbit_nu0 = draw_scalar(&d.orbit_phase, &mut s("orbit_phase"), nominal.orbit_nu0);
        let orbit_raan = draw_scalar(&d.orbit_node, &mut s("orbit_node"), nominal.orbit_raan);
        let mtq_max = draw_scalar(&d.mtq_max.value, &mut s("mtq_max"), nominal.mtq_max);
        let rw_torque_max = draw_scalar(&d.rw_torque_max.value, &mut s("rw_torque_max"), nominal.rw_torque_max);
        let rw_h_max = draw_scalar(&d.rw_h_max.value, &mut s("rw_h_max"), nominal.rw_h_max);
        Ok(CaseInputs {
            index: i,
            sensor_seed,
            omega0_bn_b,
            q0_bn: quaternion_of_dcm(&Matrix3::from_row_slice(&a0_bn)),
            a0_bn,
            j,
            m_res_b,
            orbit_nu0,
            orbit_raan,
            mtq_max,
            rw_torque_max,
            rw_h_max,
        })
    }

    /// The plan of a case: the shared plan with the case's values (only the dispersed
    /// quantities are written; the GNC's onboard values as the campaign says).
    pub fn apply(&self, base: &MissionPlan, n: &Nominal, c: &CaseInputs) -> Result<MissionPlan, crate::Error> {
        let d = &self.dispersions;
        let mut mission = base.clone();
        let p = &mut mission.system;
        let o = ValueOrigin::Campaign;
        let f = |x: f64| toml::Value::Float(x);
        let v3 = |v: &[f64; 3]| toml::Value::Array(v.iter().map(|x| f(*x)).collect());
        let m3 =
            |m: &[f64; 9]| toml::Value::Array((0..3).map(|r| v3(&[m[3 * r], m[3 * r + 1], m[3 * r + 2]])).collect());
        if d.sensor_seed != SeedDist::None {
            p.set_seed(c.sensor_seed)?;
        }
        if d.initial_rate != VectorDist::None {
            p.set_parameter(&n.truth, "omega0_BN_B", &v3(&c.omega0_bn_b), o.clone())?;
        }
        if d.initial_attitude != AttitudeDist::None {
            p.set_parameter(&n.truth, "A0_BN", &m3(&c.a0_bn), o.clone())?;
        }
        if d.inertia.moments != ScalarDist::None || d.inertia.axes_max_deg > 0.0 {
            p.set_parameter(&n.truth, "J", &m3(&c.j), o.clone())?;
            if d.inertia.gnc == Knowledge::True {
                p.set_parameter(&n.gnc, "J", &m3(&c.j), o.clone())?;
            }
        }
        if d.residual_dipole != VectorDist::None {
            p.set_parameter(&n.truth, "m_res_B", &v3(&c.m_res_b), o.clone())?;
        }
        if d.orbit_phase != ScalarDist::None {
            p.set_parameter(&n.truth, "orbit_nu0", &f(c.orbit_nu0), o.clone())?;
        }
        if d.orbit_node != ScalarDist::None {
            p.set_parameter(&n.truth, "orbit_raan", &f(c.orbit_raan), o.clone())?;
        }
        for (l, var, x) in [
            (&d.mtq_max, "mtq_max", c.mtq_max),
            (&d.rw_torque_max, "rw_torque_max", c.rw_torque_max),
            (&d.rw_h_max, "rw_h_max", c.rw_h_max),
        ] {
            if l.value != ScalarDist::None {
                p.set_parameter(&n.truth, var, &f(x), o.clone())?;
                if l.gnc == Knowledge::True {
                    p.set_parameter(&n.gnc, var, &f(x), o.clone())?;
                }
            }
        }
        Ok(mission)
    }
}

/// The value a plan gives a Real or Integer parameter: its last setting, else the FMU's start.
pub fn plan_value(plan: &SystemPlan, comp: &str, var: &str) -> Option<f64> {
    let c = plan.components.iter().find(|c| c.name == comp)?;
    let v = match c.parameters.iter().rev().find(|p| p.var.name == var) {
        Some(p) => Some(p.value.clone()),
        None => c.fmu.variable(var).and_then(|v| v.start.clone()),
    };
    match v? {
        ParamValue::Real(x) => Some(x),
        ParamValue::Integer(x) => Some(x as f64),
        _ => None,
    }
}

/// The nominal values of the dispersed quantities (the plan's).
#[derive(Clone, Debug, PartialEq)]
pub struct Nominal {
    pub truth: String,
    pub gnc: String,
    pub sensor_seed: i64,
    pub omega0_bn_b: [f64; 3],
    pub a0_bn: [f64; 9],
    pub j: [f64; 9],
    pub m_res_b: [f64; 3],
    pub orbit_nu0: f64,
    pub orbit_raan: f64,
    pub mtq_max: f64,
    pub rw_torque_max: f64,
    pub rw_h_max: f64,
}

/// The inputs of one case, as drawn (nominal values for quantities not dispersed).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CaseInputs {
    pub index: u64,
    pub sensor_seed: i64,
    pub omega0_bn_b: [f64; 3],
    /// A0_BN as a unit quaternion, scalar last `[x, y, z, w]` with w ≥ 0, for the tables.
    /// The files keep the order they have always had, scalar first: runs.jsonl and case.json
    /// write it `[w, x, y, z]`, campaign.csv in the columns `q0_s, q0_x, q0_y, q0_z`.
    #[serde(with = "scalar_first")]
    pub q0_bn: [f64; 4],
    pub a0_bn: [f64; 9],
    pub j: [f64; 9],
    pub m_res_b: [f64; 3],
    pub orbit_nu0: f64,
    pub orbit_raan: f64,
    pub mtq_max: f64,
    pub rw_torque_max: f64,
    pub rw_h_max: f64,
}

impl CaseInputs {
    /// Column names and values for campaign.csv.
    pub fn columns() -> Vec<&'static str> {
        vec![
            "sensor_seed",
            "omega0_1",
            "omega0_2",
            "omega0_3",
            "omega0_norm",
            "q0_s",
            "q0_x",
            "q0_y",
            "q0_z",
            "J11",
            "J22",
            "J33",
            "J12",
            "J13",
            "J23",
            "m_res_1",
            "m_res_2",
            "m_res_3",
            "orbit_nu0",
            "orbit_raan",
            "mtq_max",
            "rw_torque_max",
            "rw_h_max",
        ]
    }

    pub fn values(&self) -> Vec<String> {
        let w = &self.omega0_bn_b;
        let mut v = vec![self.sensor_seed.to_string()];
        v.extend(w.iter().map(|x| x.to_string()));
        v.push((w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt().to_string());
        // q0_s, q0_x, q0_y, q0_z
        v.extend(scalar_first::order(&self.q0_bn).iter().map(|x| x.to_string()));
        for k in [0, 4, 8, 1, 2, 5] {
            v.push(self.j[k].to_string());
        }
        v.extend(self.m_res_b.iter().map(|x| x.to_string()));
        for x in [self.orbit_nu0, self.orbit_raan, self.mtq_max, self.rw_torque_max, self.rw_h_max] {
            v.push(x.to_string());
        }
        v
    }
}

/// A scalar-last quaternion `[x, y, z, w]` written and read scalar first, `[w, x, y, z]`: the
/// order of `q0_bn` in the campaign's files.
mod scalar_first {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// `[w, x, y, z]` of `[x, y, z, w]`.
    pub fn order(q: &[f64; 4]) -> [f64; 4] {
        [q[3], q[0], q[1], q[2]]
    }

    pub fn serialize<S: Serializer>(q: &[f64; 4], s: S) -> Result<S::Ok, S::Error> {
        order(q).serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 4], D::Error> {
        let [w, x, y, z] = <[f64; 4]>::deserialize(d)?;
        Ok([x, y, z, w])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Truth: `q0_bn` is scalar last in memory and scalar first in the files: `[w, x, y, z]`
    /// in JSON (read back to `[x, y, z, w]`), the columns q0_s, q0_x, q0_y, q0_z in the CSV.
    #[test]
    fn q0_bn_files_scalar_first() {
        let c = CaseInputs {
            index: 0,
            sensor_seed: 1,
            omega0_bn_b: [0.0; 3],
            q0_bn: [0.5, -0.5, 0.25, 0.625],
            a0_bn: [0.0; 9],
            j: [0.0; 9],
            m_res_b: [0.0; 3],
            orbit_nu0: 0.0,
            orbit_raan: 0.0,
            mtq_max: 0.0,
            rw_torque_max: 0.0,
            rw_h_max: 0.0,
        };
        let json = serde_json::to_value(&c).unwrap();
        assert_eq!(json["q0_bn"], serde_json::json!([0.625, 0.5, -0.5, 0.25]));
        let back: CaseInputs = serde_json::from_value(json).unwrap();
        assert_eq!(back, c);
        let cols = CaseInputs::columns();
        let k = cols.iter().position(|&n| n == "q0_s").unwrap();
        assert_eq!(cols[k..k + 4], ["q0_s", "q0_x", "q0_y", "q0_z"]);
        assert_eq!(c.values()[k..k + 4], ["0.625", "0.5", "-0.5", "0.25"]);
    }
}
