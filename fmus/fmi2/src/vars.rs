//! Variables, declared once: the table that drives get/set checks, the model description and
//! the GUID, plus typed handles the models use to read and write their values.
//!
//! Arrays follow the FMI *structured* naming convention, 1-based: `x[1]`, `A[2,3]`
//! (row 2, column 3); matrix slots are stored row-major.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
}

impl VarType {
    pub fn name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
    Local,
}

impl Causality {
    pub fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

impl Variability {
    pub fn name(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// A start value, in the variable's own type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Start {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// One scalar variable as it appears in the model description.
#[derive(Clone, Debug)]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: u32,
    pub var_type: VarType,
    /// Index into the value store of this type.
    pub slot: usize,
    pub causality: Causality,
    pub variability: Variability,
    /// `None` for outputs (initial = "calculated") — they have no start value.
    pub start: Option<Start>,
    pub unit: Option<&'static str>,
    pub display_unit: Option<&'static str>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: String,
}

impl ScalarVariable {
    /// The `initial` attribute written to the model description.
    pub fn initial(&self) -> Option<&'static str> {
        match self.causality {
            Causality::Parameter => Some("exact"),
            Causality::Output => Some("calculated"),
            Causality::Local => Some(if self.start.is_some() { "exact" } else { "calculated" }),
            Causality::Input => None,
        }
    }
}

/// The values of all variables of one instance, one vector per type, indexed by slot.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Values {
    pub real: Vec<f64>,
    pub integer: Vec<i32>,
    pub boolean: Vec<bool>,
}

/// Handle to one Real.
#[derive(Clone, Copy, Debug)]
pub struct Real(pub usize);
/// Handle to N contiguous Reals `x[1]..x[N]`.
#[derive(Clone, Copy, Debug)]
pub struct RealVec<const N: usize>(pub usize);
/// Handle to a row-major R×C block of Reals `A[1,1]..A[R,C]`.
#[derive(Clone, Copy, Debug)]
pub struct RealMat<const R: usize, const C: usize>(pub usize);
/// Handle to one Integer.
#[derive(Clone, Copy, Debug)]
pub struct Int(pub usize);
/// Handle to N contiguous Integers.
#[derive(Clone, Copy, Debug)]
pub struct IntVec<const N: usize>(pub usize);
/// Handle to one Boolean.
#[derive(Clone, Copy, Debug)]
pub struct Bool(pub usize);

impl Values {
    #[inline]
    pub fn real(&self, h: Real) -> f64 {
        self.real[h.0]
    }
    #[inline]
    pub fn set_real(&mut self, h: Real, v: f64) {
        self.real[h.0] = v;
    }
    #[inline]
    pub fn vec3(&self, h: RealVec<3>) -> Vector3<f64> {
        Vector3::new(self.real[h.0], self.real[h.0 + 1], self.real[h.0 + 2])
    }
    #[inline]
    pub fn set_vec3(&mut self, h: RealVec<3>, v: &Vector3<f64>) {
        self.real[h.0..h.0 + 3].copy_from_slice(v.as_slice());
    }
    #[inline]
    pub fn array<const N: usize>(&self, h: RealVec<N>) -> [f64; N] {
        let mut out = [0.0; N];
        out.copy_from_slice(&self.real[h.0..h.0 + N]);
        out
    }
    #[inline]
    pub fn mat3(&self, h: RealMat<3, 3>) -> Matrix3<f64> {
        Matrix3::from_row_slice(&self.real[h.0..h.0 + 9])
    }
    #[inline]
    pub fn set_mat3(&mut self, h: RealMat<3, 3>, m: &Matrix3<f64>) {
        for r in 0..3 {
            for c in 0..3 {
                self.real[h.0 + 3 * r + c] = m[(r, c)];
            }
        }
    }
    /// Row `row` (0-based) of an R×3 block as a vector.
    #[inline]
    pub fn row3<const R: usize>(&self, h: RealMat<R, 3>, row: usize) -> Vector3<f64> {
        let b = h.0 + 3 * row;
        Vector3::new(self.real[b], self.real[b + 1], self.real[b + 2])
    }
    #[inline]
    pub fn set_row3<const R: usize>(&mut self, h: RealMat<R, 3>, row: usize, v: &Vector3<f64>) {
        let b = h.0 + 3 * row;
        self.real[b..b + 3].copy_from_slice(v.as_slice());
    }
    #[inline]
    pub fn int(&self, h: Int) -> i32 {
        self.integer[h.0]
    }
    #[inline]
    pub fn set_int(&mut self, h: Int, v: i32) {
        self.integer[h.0] = v;
    }
    #[inline]
    pub fn int_at<const N: usize>(&self, h: IntVec<N>, i: usize) -> i32 {
        self.integer[h.0 + i]
    }
    #[inline]
    pub fn set_int_at<const N: usize>(&mut self, h: IntVec<N>, i: usize, v: i32) {
        self.integer[h.0 + i] = v;
    }
    #[inline]
    pub fn bool(&self, h: Bool) -> bool {
        self.boolean[h.0]
    }
    #[inline]
    pub fn set_bool(&mut self, h: Bool, v: bool) {
        self.boolean[h.0] = v;
    }
}

/// Optional attributes of a declaration.
#[derive(Clone, Copy, Debug, Default)]
pub struct Attr {
    pub unit: Option<&'static str>,
    pub display_unit: Option<&'static str>,
    pub min: Option<f64>,
    pub max: Option<f64>,
}

impl Attr {
    pub fn unit(unit: &'static str) -> Self {
        Attr { unit: Some(unit), ..Default::default() }
    }
    pub fn display(mut self, display_unit: &'static str) -> Self {
        self.display_unit = Some(display_unit);
        self
    }
    pub fn min(mut self, min: f64) -> Self {
        self.min = Some(min);
        self
    }
    pub fn max(mut self, max: f64) -> Self {
        self.max = Some(max);
        self
    }
    pub fn range(self, min: f64, max: f64) -> Self {
        self.min(min).max(max)
    }
}

/// The variable table under construction; `Model::declare` fills it once.
#[derive(Clone, Debug, Default)]
pub struct Declarations {
    pub vars: Vec<ScalarVariable>,
    n_real: usize,
    n_int: usize,
    n_bool: usize,
}

impl Declarations {
    fn push(
        &mut self,
        name: String,
        var_type: VarType,
        causality: Causality,
        start: Option<Start>,
        attr: Attr,
        description: &str,
    ) -> usize {
        let counter = match var_type {
            VarType::Real => &mut self.n_real,
            VarType::Integer => &mut self.n_int,
            VarType::Boolean => &mut self.n_bool,
        };
        let slot = *counter;
        *counter += 1;
        let variability = match (causality, var_type) {
            (Causality::Parameter, _) => Variability::Fixed,
            (_, VarType::Real) => Variability::Continuous,
            _ => Variability::Discrete,
        };
        assert!(!self.vars.iter().any(|v| v.name == name), "variable {name} declared twice");
        let value_reference = self.vars.len() as u32;
        self.vars.push(ScalarVariable {
            name,
            value_reference,
            var_type,
            slot,
            causality,
            variability,
            start,
            unit: attr.unit,
            display_unit: attr.display_unit,
            min: attr.min,
            max: attr.max,
            description: description.to_string(),
        });
        slot
    }

    fn reals(&mut self, names: Vec<String>, c: Causality, start: &[f64], a: Attr, d: &str) -> usize {
        let mut first = None;
        for (k, n) in names.into_iter().enumerate() {
            let s = (c != Causality::Output).then(|| Start::Real(start[k]));
            let slot = self.push(n, VarType::Real, c, s, a, d);
            first.get_or_insert(slot);
        }
        first.expect("at least one element")
    }

    fn vec_names(name: &str, n: usize) -> Vec<String> {
        (1..=n).map(|i| format!("{name}[{i}]")).collect()
    }

    fn mat_names(name: &str, r: usize, c: usize) -> Vec<String> {
        (1..=r).flat_map(|i| (1..=c).map(move |j| format!("{name}[{i},{j}]"))).collect()
    }

    // ---- Real
    pub fn real(&mut self, name: &str, c: Causality, start: f64, a: Attr, d: &str) -> Real {
        Real(self.reals(vec![name.to_string()], c, &[start], a, d))
    }
    pub fn real_vec<const N: usize>(
        &mut self,
        name: &str,
        c: Causality,
        start: [f64; N],
        a: Attr,
        d: &str,
    ) -> RealVec<N> {
        RealVec(self.reals(Self::vec_names(name, N), c, &start, a, d))
    }
    /// `start` is row-major.
    pub fn real_mat<const R: usize, const C: usize>(
        &mut self,
        name: &str,
        c: Causality,
        start: &[f64],
        a: Attr,
        d: &str,
    ) -> RealMat<R, C> {
        let start = if start.is_empty() { vec![0.0; R * C] } else { start.to_vec() };
        assert_eq!(start.len(), R * C, "{name}: start needs {} values", R * C);
        RealMat(self.reals(Self::mat_names(name, R, C), c, &start, a, d))
    }
    /// Convenience for 3×3 matrices given as nalgebra matrices.
    pub fn real_mat3(&mut self, name: &str, c: Causality, start: &Matrix3<f64>, a: Attr, d: &str) -> RealMat<3, 3> {
        let rows: Vec<f64> = (0..3).flat_map(|r| (0..3).map(move |cc| start[(r, cc)])).collect();
        self.real_mat::<3, 3>(name, c, &rows, a, d)
    }

    // ---- Integer
    pub fn int(&mut self, name: &str, c: Causality, start: i32, a: Attr, d: &str) -> Int {
        let s = (c != Causality::Output).then_some(Start::Integer(start));
        Int(self.push(name.to_string(), VarType::Integer, c, s, a, d))
    }
    pub fn int_vec<const N: usize>(&mut self, name: &str, c: Causality, start: i32, a: Attr, d: &str) -> IntVec<N> {
        let mut first = None;
        for n in Self::vec_names(name, N) {
            let s = (c != Causality::Output).then_some(Start::Integer(start));
            let slot = self.push(n, VarType::Integer, c, s, a, d);
            first.get_or_insert(slot);
        }
        IntVec(first.expect("N > 0"))
    }

    // ---- Boolean
    pub fn boolean(&mut self, name: &str, c: Causality, start: bool, d: &str) -> Bool {
        let s = (c != Causality::Output).then_some(Start::Boolean(start));
        Bool(self.push(name.to_string(), VarType::Boolean, c, s, Attr::default(), d))
    }

    /// The value store with every start value in place (outputs start at zero/false).
    pub fn initial_values(&self) -> Values {
        let mut v =
            Values { real: vec![0.0; self.n_real], integer: vec![0; self.n_int], boolean: vec![false; self.n_bool] };
        for sv in &self.vars {
            match sv.start {
                Some(Start::Real(x)) => v.real[sv.slot] = x,
                Some(Start::Integer(x)) => v.integer[sv.slot] = x,
                Some(Start::Boolean(x)) => v.boolean[sv.slot] = x,
                None => {}
            }
        }
        v
    }

    /// The variable of a value reference, if any.
    pub fn by_vr(&self, vr: u32) -> Option<&ScalarVariable> {
        self.vars.get(vr as usize)
    }

    /// The variable of a name, if any.
    pub fn by_name(&self, name: &str) -> Option<&ScalarVariable> {
        self.vars.iter().find(|v| v.name == name)
    }
}
