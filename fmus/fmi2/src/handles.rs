//! Typed handles to the variables of the table, and the conversions between the values of a
//! handle in the store and the Rust values of the physics (`f64`, `Vector3`, `Matrix3`, arrays).
//!
//! A handle is the slot of its first scalar; vectors and matrices take contiguous slots, matrices
//! row-major. [`Values::get`] and [`Values::set`] read and write a handle as any Rust type that
//! implements [`VarValue`] for it; [`StartValue`] turns a Rust value into the start values of
//! the model description.
//!
//! A String ([`Str`]) is held as a Rust `String`; [`Values::str`] reads it without a copy.

use crate::vars::{Start, Values, VarType};
use nalgebra::{Matrix3, Vector3};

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
/// Handle to one String (held as a Rust `String`; start values `"…"` or a `String` field).
#[derive(Clone, Copy, Debug)]
pub struct Str(pub usize);

/// What a handle type declares: its FMI type and the names of its scalars.
pub trait Handle: Copy {
    const TYPE: VarType;
    /// The scalar names of variable `name`, in slot order (FMI structured naming, 1-based).
    fn scalar_names(name: &str) -> Vec<String>;
    /// The handle whose first scalar is at `slot`.
    fn at(slot: usize) -> Self;
}

/// A Rust value that gives the start values of a handle `H`, one per scalar in slot order.
pub trait StartValue<H: Handle> {
    fn starts(&self) -> Vec<Start>;
}

/// A Rust value that a handle `H` holds in the value store.
pub trait VarValue<H>: Sized {
    fn get(values: &Values, h: H) -> Self;
    fn put(&self, values: &mut Values, h: H);
}

impl Values {
    /// The value of handle `h` as a `T` (the type the caller needs: `f64`, `Vector3`, …).
    #[inline]
    pub fn get<H, T: VarValue<H>>(&self, h: H) -> T {
        T::get(self, h)
    }
    /// Writes `value` to handle `h`.
    #[inline]
    pub fn set<H, T: VarValue<H>>(&mut self, h: H, value: &T) {
        value.put(self, h)
    }
    /// The value of String handle `h`, borrowed (`get` gives a copy).
    #[inline]
    pub fn str(&self, h: Str) -> &str {
        &self.string[h.0]
    }
}

/// The handle `$h` to one scalar of Rust type `$t` in store `$store`: its declaration, start
/// value and value.
macro_rules! scalar {
    ($h:ident, $t:ty, $var_type:ident, $store:ident) => {
        impl Handle for $h {
            const TYPE: VarType = VarType::$var_type;
            fn scalar_names(name: &str) -> Vec<String> {
                vec![name.to_string()]
            }
            fn at(slot: usize) -> Self {
                $h(slot)
            }
        }
        impl StartValue<$h> for $t {
            fn starts(&self) -> Vec<Start> {
                vec![Start::$var_type(*self)]
            }
        }
        impl VarValue<$h> for $t {
            #[inline]
            fn get(values: &Values, h: $h) -> Self {
                values.$store[h.0]
            }
            #[inline]
            fn put(&self, values: &mut Values, h: $h) {
                values.$store[h.0] = *self;
            }
        }
    };
}
scalar!(Real, f64, Real, real);
scalar!(Int, i32, Integer, integer);
scalar!(Bool, bool, Boolean, boolean);

impl Handle for Str {
    const TYPE: VarType = VarType::String;
    fn scalar_names(name: &str) -> Vec<String> {
        vec![name.to_string()]
    }
    fn at(slot: usize) -> Self {
        Str(slot)
    }
}
/// A literal start value: `Input(start "")`.
impl StartValue<Str> for &'static str {
    fn starts(&self) -> Vec<Start> {
        vec![Start::String((*self).into())]
    }
}
/// The start value of a `Parameter(p.path)` row whose field is a `String`.
impl StartValue<Str> for String {
    fn starts(&self) -> Vec<Start> {
        vec![Start::String(self.as_str().into())]
    }
}
impl VarValue<Str> for String {
    #[inline]
    fn get(values: &Values, h: Str) -> Self {
        values.string[h.0].clone()
    }
    #[inline]
    fn put(&self, values: &mut Values, h: Str) {
        values.string[h.0].clone_from(self);
    }
}

/// The handle `$h<N>` to N scalars of Rust type `$t` in store `$store`, `x[1]..x[N]`, held as
/// `[$t; N]`.
macro_rules! vector {
    ($h:ident, $t:ty, $var_type:ident, $store:ident) => {
        impl<const N: usize> Handle for $h<N> {
            const TYPE: VarType = VarType::$var_type;
            fn scalar_names(name: &str) -> Vec<String> {
                (1..=N).map(|i| format!("{name}[{i}]")).collect()
            }
            fn at(slot: usize) -> Self {
                $h(slot)
            }
        }
        impl<const N: usize> StartValue<$h<N>> for [$t; N] {
            fn starts(&self) -> Vec<Start> {
                self.iter().map(|x| Start::$var_type(*x)).collect()
            }
        }
        impl<const N: usize> VarValue<$h<N>> for [$t; N] {
            #[inline]
            fn get(values: &Values, h: $h<N>) -> Self {
                std::array::from_fn(|k| values.$store[h.0 + k])
            }
            #[inline]
            fn put(&self, values: &mut Values, h: $h<N>) {
                values.$store[h.0..h.0 + N].copy_from_slice(self);
            }
        }
    };
}
vector!(RealVec, f64, Real, real);
vector!(IntVec, i32, Integer, integer);

impl<const R: usize, const C: usize> Handle for RealMat<R, C> {
    const TYPE: VarType = VarType::Real;
    fn scalar_names(name: &str) -> Vec<String> {
        (1..=R).flat_map(|i| (1..=C).map(move |j| format!("{name}[{i},{j}]"))).collect()
    }
    fn at(slot: usize) -> Self {
        RealMat(slot)
    }
}
/// Rows of the matrix.
impl<const R: usize, const C: usize> StartValue<RealMat<R, C>> for [[f64; C]; R] {
    fn starts(&self) -> Vec<Start> {
        self.iter().flatten().map(|x| Start::Real(*x)).collect()
    }
}
impl StartValue<RealVec<3>> for Vector3<f64> {
    fn starts(&self) -> Vec<Start> {
        self.iter().map(|x| Start::Real(*x)).collect()
    }
}
/// Row-major, like the slots.
impl StartValue<RealMat<3, 3>> for Matrix3<f64> {
    fn starts(&self) -> Vec<Start> {
        (0..3).flat_map(|r| (0..3).map(move |c| Start::Real(self[(r, c)]))).collect()
    }
}
impl VarValue<RealVec<3>> for Vector3<f64> {
    #[inline]
    fn get(values: &Values, h: RealVec<3>) -> Self {
        Vector3::new(values.real[h.0], values.real[h.0 + 1], values.real[h.0 + 2])
    }
    #[inline]
    fn put(&self, values: &mut Values, h: RealVec<3>) {
        values.real[h.0..h.0 + 3].copy_from_slice(self.as_slice());
    }
}
impl VarValue<RealMat<3, 3>> for Matrix3<f64> {
    #[inline]
    fn get(values: &Values, h: RealMat<3, 3>) -> Self {
        Matrix3::from_row_slice(&values.real[h.0..h.0 + 9])
    }
    #[inline]
    fn put(&self, values: &mut Values, h: RealMat<3, 3>) {
        for r in 0..3 {
            for c in 0..3 {
                values.real[h.0 + 3 * r + c] = self[(r, c)];
            }
        }
    }
}
/// Row k of the R×3 block is element k.
impl<const R: usize> VarValue<RealMat<R, 3>> for [Vector3<f64>; R] {
    #[inline]
    fn get(values: &Values, h: RealMat<R, 3>) -> Self {
        std::array::from_fn(|k| VarValue::get(values, RealVec::<3>(h.0 + 3 * k)))
    }
    #[inline]
    fn put(&self, values: &mut Values, h: RealMat<R, 3>) {
        for (k, row) in self.iter().enumerate() {
            row.put(values, RealVec::<3>(h.0 + 3 * k));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matrices_are_row_major_in_names_starts_and_values() {
        assert_eq!(RealMat::<2, 3>::scalar_names("A")[..4], ["A[1,1]", "A[1,2]", "A[1,3]", "A[2,1]"]);
        let m = Matrix3::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0);
        assert_eq!(StartValue::<RealMat<3, 3>>::starts(&m)[1], Start::Real(2.0));
        let mut values = Values { real: vec![0.0; 10], ..Default::default() };
        values.set(RealMat::<3, 3>(1), &m);
        assert_eq!(values.real[1..4], [1.0, 2.0, 3.0]);
        let rows: [Vector3<f64>; 3] = values.get(RealMat::<3, 3>(1));
        assert_eq!(rows[1], Vector3::new(4.0, 5.0, 6.0));
        assert_eq!(values.get::<_, Matrix3<f64>>(RealMat::<3, 3>(1)), m);
    }
}
