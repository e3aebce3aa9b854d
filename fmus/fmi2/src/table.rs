//! A unit's variables, declared once: the [`variables!`](crate::variables) table macro and the
//! [`VarTable`] trait it implements.
//!
//! One row per variable gives its handle, type, name, causality, start value (or, for a
//! parameter, the field of the physics' parameter struct it fills and takes its start from; for
//! an output, the expression it is written from), unit, display unit, min, max and description.
//! From the table follow the model description, the value references (table order), the GUID,
//! the handles struct, the checked get/set, `read_params` and `write_outputs`.

use crate::field_paths::field_paths;
use crate::model::{check_scalar, check_string_value, Model};
use crate::vars::{shown_text, Causality, Declarations, Values, VarType};
use serde::Serialize;
use std::fmt::{self, Debug};

/// What [`variables!`](crate::variables) implements for a unit's handles struct.
pub trait VarTable: Sized {
    /// The physics' parameters the `Parameter` rows fill.
    type Params;
    /// Declares every variable, in table order; returns the handles.
    fn declare(d: &mut Declarations) -> Self;
    /// The parameters from the values of the `Parameter` rows, converted where a row says so;
    /// a refused conversion answers `"<name> = <value> refused: <why>"`.
    fn read_params(&self, values: &Values) -> Result<Self::Params, String>;
    /// The fields of `Params` the rows fill (`orbit.a_m`), in table order.
    fn param_fields() -> Vec<&'static str>;
}

/// The value an Integer code selects, code k being `options[k]`; otherwise the reason of the
/// refusal, which lists the codes allowed: "allowed are 0 (label 0) and 1 (label 1)".
pub fn choose<T: Copy>(code: i32, options: &[(T, &str)]) -> Result<T, String> {
    usize::try_from(code).ok().and_then(|k| options.get(k)).map(|o| o.0).ok_or_else(|| {
        let codes: Vec<String> = options.iter().enumerate().map(|(k, (_, label))| format!("{k} ({label})")).collect();
        match codes.split_last() {
            Some((last, [])) => format!("allowed is {last}"),
            Some((last, rest)) => format!("allowed are {} and {last}", rest.join(", ")),
            None => "no value is allowed".to_string(),
        }
    })
}

/// A value given for a variable by name, in the type of the FMI setter it goes through
/// (`fmi2SetReal`, `fmi2SetInteger`, `fmi2SetBoolean`, `fmi2SetString`): an importer picks the
/// setter by the variable's declared type.
#[derive(Clone, Debug, PartialEq)]
pub enum NamedValue {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

impl NamedValue {
    fn var_type(&self) -> VarType {
        match self {
            NamedValue::Real(_) => VarType::Real,
            NamedValue::Integer(_) => VarType::Integer,
            NamedValue::Boolean(_) => VarType::Boolean,
            NamedValue::String(_) => VarType::String,
        }
    }
}

/// As messages show the value: numbers and booleans plain, a String quoted and cut short when
/// long ([`shown_text`]).
impl fmt::Display for NamedValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NamedValue::Real(x) => write!(f, "{x}"),
            NamedValue::Integer(x) => write!(f, "{x}"),
            NamedValue::Boolean(x) => write!(f, "{x}"),
            NamedValue::String(text) => f.write_str(&shown_text(text.as_bytes())),
        }
    }
}

/// The parameters of unit `M` that its FMU would build from these values, without an FMU: the
/// table's start values, then each `(name, value)` in order, as if set by name before
/// initialisation, then the table's `read_params` (with its conversions, e.g. `field_model` to
/// its enum). Names are scalar names (`kp[2]`, `J[1,3]`). A setting is refused, with a message
/// naming the variable, the value and what is allowed, when the setter would refuse it (no
/// such variable, a value of another type, not finite, outside the declared min/max, refused by
/// [`Model::check_value`]; a String longer than [`crate::vars::MAX_STRING_BYTES`] bytes, with a
/// NUL, or refused by [`Model::check_string`]) and when the variable is not a parameter (inputs
/// and outputs fill no parameter).
pub fn params_from_named<M: Model>(settings: &[(&str, NamedValue)]) -> Result<<M::Vars as VarTable>::Params, String> {
    let unit = M::info().model_identifier;
    let mut d = Declarations::default();
    let vars = M::Vars::declare(&mut d);
    let mut values = d.initial_values();
    for (name, value) in settings {
        let name = *name;
        let Some(v) = d.by_name(name) else {
            let hint = match d.vars.iter().find(|v| v.name.starts_with(&format!("{name}["))) {
                Some(first) => format!(" (\"{name}\" is an array: give its elements, \"{}\" and on)", first.name),
                None => " (see its modelDescription.xml for the names)".to_string(),
            };
            return Err(format!("\"{name}\" = {value} refused: {unit} has no variable of that name{hint}"));
        };
        if v.causality != Causality::Parameter {
            return Err(format!(
                "\"{name}\" = {value} refused: it has causality {}; only parameters can be given",
                v.causality.name()
            ));
        }
        if v.var_type != value.var_type() {
            return Err(format!(
                "\"{name}\" = {value} refused: the variable is {}, the value {}",
                v.var_type.name(),
                value.var_type().name()
            ));
        }
        match value {
            NamedValue::Real(x) => {
                check_scalar::<M>(&vars, v, *x)?;
                values.real[v.slot] = *x;
            }
            NamedValue::Integer(x) => {
                check_scalar::<M>(&vars, v, *x as f64)?;
                values.integer[v.slot] = *x;
            }
            NamedValue::Boolean(x) => values.boolean[v.slot] = *x,
            NamedValue::String(text) => {
                check_string_value::<M>(&vars, v, text.as_bytes())?;
                values.string[v.slot].clone_from(text);
            }
        }
    }
    vars.read_params(&values)
}

/// For a unit's tests: the `Parameter` rows fill every field of the parameter struct once, their
/// start values give its `Default` (the physics' defaults are the declared starts), and every
/// `depends [...]` names an input.
/// Panics with what differs.
pub fn check_table<V: VarTable>()
where
    V::Params: Default + PartialEq + Debug + Serialize,
{
    let mut d = Declarations::default();
    let vars = V::declare(&mut d);
    if let Err(e) = crate::model_description::check_dependencies(&d) {
        panic!("the table's depends [...]: {e}");
    }
    let mut rows = V::param_fields();
    rows.sort_unstable();
    let mut once = rows.clone();
    once.dedup();
    assert_eq!(rows, once, "a field is filled by more than one row");
    let mut fields = field_paths(&V::Params::default());
    fields.sort_unstable();
    assert_eq!(rows, fields, "the fields the Parameter rows fill (left) and those of the parameter struct (right)");
    assert_eq!(vars.read_params(&d.initial_values()), Ok(V::Params::default()), "the start values");
}

/// Declares a unit's variables once, as a table with one row per variable, and generates from it
/// the handles struct, its [`VarTable`] implementation (declaration, `read_params`) and
/// `write_outputs`. The `Model::Vars` of the unit is the struct it defines.
///
/// ```ignore
/// adcs_fmi2::variables! {
///     /// Handles to every variable of the unit.
///     pub struct Vars;
///     params p: PlantParams;         // what read_params fills, from PlantParams::default()
///     outputs o: &PlantOutputs;      // what write_outputs(values, o) writes from
///     // handle: type = "name", causality(binding) attributes, "description";
///     rw_torque_cmd: Real = "rw_torque_cmd", Input(start 0.0) unit "N.m" display "mN.m", "Commanded torque";
///     a_bn: RealMat<3, 3> = "A_BN", Output(o.a_bn) unit "1", "Attitude DCM";
///     orbit_a: Real = "orbit_a", Parameter(p.orbit.a_m) unit "m" display "km" min 0.0, "Semi-major axis";
///     field_model: Int = "field_model", Parameter(p.field_model via field_model, start 1) min 0 max 1, "0 or 1";
/// }
/// ```
///
/// - The handle type (`Real`, `RealVec<N>`, `RealMat<R, C>`, `Int`, `IntVec<N>`, `Bool`, `Str`)
///   is the FMI type and the shape: `x[1]..x[N]`, `A[1,1]..A[R,C]` row-major. The value
///   references and slots follow the table order. A `Str` row fills a `String` field
///   (`tle1: Str = "orbit_tle_line1", Parameter(p.orbit.tle_line1), "…";`) or takes a literal
///   start (`Input(start "")`); it has no unit, display, min or max, and no `via` conversion.
/// - `Input(start V)`, `Local(start V)`, `Parameter(start V)`: the start value `V`, any Rust
///   value [`StartValue`](crate::StartValue) converts (`f64`, arrays, `Vector3`, `Matrix3`, …).
/// - `Parameter(p.path)`: fills `p.path` of the parameters (nested fields allowed); its start
///   value is `p.path` of `Params::default()`, so the physics' defaults are the declared starts.
/// - `Parameter(p.path via f, start V)`: fills `p.path` with `f(value)`, `f: fn(X) ->
///   Result<T, String>` (e.g. an Integer code to an enum, with [`choose`]); start `V` is given.
/// - `Output(expr)`: written by `write_outputs` from `expr` (in terms of the `outputs` binding;
///   `as` casts allowed); outputs have no start value.
/// - Attributes, each optional, in this order: `unit "…"`, `display "…"`, `min x`, `max x`,
///   and for an output `depends ["input", …]`: the inputs its initial value may depend on (the
///   model description's `<InitialUnknowns>`; none when not given).
///   The variability follows from causality and type (parameter: fixed, Real: continuous, else
///   discrete): the export layer supports fixed parameters only.
///
/// [`check_table`] is the test that every field of the parameter struct has its row.
///
/// Why a `macro_rules!` table and not a derive macro (like rust-fmi's `#[derive(FmuModel)]`):
/// the table is data, one row per variable, which a declarative macro reads as it is; it costs
/// no proc-macro crate (nor `syn`/`quote` compiled before every unit), it expands in the unit's
/// own crate where the physics' types are, and the physics' structs keep their own shape
/// instead of having to carry FMI attributes. What a derive would add, arbitrary attribute
/// syntax and its own error messages, the table does not need.
#[macro_export]
macro_rules! variables {
    (
        $(#[$meta:meta])*
        $vis:vis struct $Vars:ident;
        params $p:ident: $P:ty;
        outputs $o:ident: $O:ty;
        $(
            $field:ident: $H:ty = $name:literal, $caus:ident($($bind:tt)*)
            $(unit $unit:literal)? $(display $display:literal)? $(min $min:literal)? $(max $max:literal)?
            $(depends [$($dep:literal),+ $(,)?])?,
            $desc:literal;
        )*
    ) => {
        $(#[$meta])*
        $vis struct $Vars {
            $(#[doc = $desc] $field: $H,)*
        }

        impl $crate::VarTable for $Vars {
            type Params = $P;

            fn declare(d: &mut $crate::Declarations) -> Self {
                // the defaults the Parameter rows take their start values from
                #[allow(unused_variables)]
                let $p = <$P as ::core::default::Default>::default();
                $Vars {
                    $($field: $crate::__variables_declare!(
                        d, $H, $name, $desc,
                        $crate::Attr::default() $(.unit($unit))? $(.display($display))? $(.min($min))? $(.max($max))?
                            $(.depends(&[$($dep),+]))?;
                        $caus($($bind)*)
                    ),)*
                }
            }

            #[allow(clippy::field_reassign_with_default)]
            fn read_params(&self, values: &$crate::Values) -> ::core::result::Result<$P, ::std::string::String> {
                #[allow(unused_mut)]
                let mut $p = <$P as ::core::default::Default>::default();
                $($crate::__variables_fill!(values, self.$field, $name; $caus($($bind)*));)*
                ::core::result::Result::Ok($p)
            }

            fn param_fields() -> ::std::vec::Vec<&'static str> {
                #[allow(unused_mut)]
                let mut fields = ::std::vec::Vec::new();
                $($crate::__variables_field!(fields; $caus($($bind)*));)*
                fields
            }
        }

        impl $Vars {
            /// Writes every output from what the physics computed.
            #[allow(dead_code)]
            $vis fn write_outputs(&self, values: &mut $crate::Values, $o: $O) {
                $($crate::__variables_put!(values, self.$field; $caus($($bind)*));)*
            }
        }
    };
}

/// One row's declaration (see [`variables!`](crate::variables)).
#[doc(hidden)]
#[macro_export]
macro_rules! __variables_declare {
    (@start $d:ident, $H:ty, $name:literal, $desc:literal, $attr:expr, $caus:ident, $start:expr) => {
        $d.declare::<$H>(
            $name,
            $crate::Causality::$caus,
            ::core::option::Option::Some($crate::StartValue::<$H>::starts($start)),
            $attr,
            $desc,
        )
    };
    ($d:ident, $H:ty, $name:literal, $desc:literal, $attr:expr; Output($e:expr)) => {
        $d.declare::<$H>($name, $crate::Causality::Output, ::core::option::Option::None, $attr, $desc)
    };
    ($d:ident, $H:ty, $name:literal, $desc:literal, $attr:expr; $caus:ident(start $s:expr)) => {
        $crate::__variables_declare!(@start $d, $H, $name, $desc, $attr, $caus, &$s)
    };
    ($d:ident, $H:ty, $name:literal, $desc:literal, $attr:expr;
        Parameter($q:ident $(. $path:ident)+ via $conv:ident, start $s:expr)) => {
        $crate::__variables_declare!(@start $d, $H, $name, $desc, $attr, Parameter, &$s)
    };
    ($d:ident, $H:ty, $name:literal, $desc:literal, $attr:expr; Parameter($q:ident $(. $path:ident)+)) => {
        $crate::__variables_declare!(@start $d, $H, $name, $desc, $attr, Parameter, &$q $(.$path)+)
    };
}

/// One row's part of `read_params`: nothing unless it is a parameter with a field.
#[doc(hidden)]
#[macro_export]
macro_rules! __variables_fill {
    ($values:ident, $h:expr, $name:literal; Parameter($q:ident $(. $path:ident)+ via $conv:ident, start $s:expr)) => {
        let raw = $values.get($h);
        $q $(.$path)+ = match $conv(raw) {
            ::core::result::Result::Ok(value) => value,
            ::core::result::Result::Err(why) => {
                return ::core::result::Result::Err(::std::format!("{} = {} refused: {}", $name, raw, why))
            }
        };
    };
    ($values:ident, $h:expr, $name:literal; Parameter($q:ident $(. $path:ident)+)) => {
        $q $(.$path)+ = $values.get($h);
    };
    ($values:ident, $h:expr, $name:literal; $($other:tt)*) => {};
}

/// One row's entry of `param_fields`: the path of the field it fills, if any.
#[doc(hidden)]
#[macro_export]
macro_rules! __variables_field {
    ($fields:ident; Parameter($q:ident $(. $path:ident)+ $(via $conv:ident, start $s:expr)?)) => {
        $fields.push(&::core::concat!($(".", ::core::stringify!($path)),+)[1..]);
    };
    ($fields:ident; $($other:tt)*) => {};
}

/// One row's part of `write_outputs`: nothing unless it is an output.
#[doc(hidden)]
#[macro_export]
macro_rules! __variables_put {
    ($values:ident, $h:expr; Output($e:expr)) => {
        $values.set($h, &$e);
    };
    ($values:ident, $h:expr; $($other:tt)*) => {};
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn choose_lists_the_codes_allowed() {
        let options = [(10, "ten"), (20, "twenty")];
        assert_eq!(choose(1, &options), Ok(20));
        assert_eq!(choose(2, &options), Err("allowed are 0 (ten) and 1 (twenty)".to_string()));
        assert_eq!(choose(-1, &options[..1]), Err("allowed is 0 (ten)".to_string()));
        assert_eq!(choose(-1, &[(1, "a"), (2, "b"), (3, "c")]), Err("allowed are 0 (a), 1 (b) and 2 (c)".to_string()));
    }
}
