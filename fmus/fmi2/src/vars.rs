//! The variable table that drives get/set checks, the model description and the GUID, and the
//! value store of an instance. A unit writes its table once, with [`crate::variables!`]; the
//! typed handles to its values are in [`crate::handles`].
//!
//! Arrays follow the FMI *structured* naming convention, 1-based: `x[1]`, `A[2,3]`
//! (row 2, column 3); matrix slots are stored row-major.

use crate::handles::Handle;
use serde::{Deserialize, Serialize};

/// The FMI 2.0 type of a scalar variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    /// Text: UTF-8, at most [`MAX_STRING_BYTES`] bytes, no NUL (`fmi2SetString` takes C strings).
    String,
}

impl VarType {
    /// The type's name in the model description and in messages (`Real`, …, `String`).
    pub fn name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        }
    }
}

/// The longest String value accepted, in bytes of UTF-8 (without the terminating NUL): by
/// `fmi2SetString`, in a restored FMU state, by [`crate::params_from_named`] and as a declared
/// start value. Enough for any line of text a unit takes (a TLE line is 69 characters) while
/// refusing what is clearly no such value (a file's contents passed by mistake).
pub const MAX_STRING_BYTES: usize = 4096;

/// How many characters of a String value messages show before they cut it short.
const SHOWN_CHARS: usize = 80;

/// A String value (the bytes an importer passed, UTF-8 or not) as messages show it: quoted and
/// escaped like Rust's `{:?}` (`"1 25544U …"`, a newline as `\n`), bytes that are not UTF-8 as
/// U+FFFD; a value longer than 80 characters is cut there and followed by an ellipsis and its
/// length (`"xxxx…xx"… (5000 bytes)`). Reads at most the first 320 bytes of a long value.
pub fn shown_text(bytes: &[u8]) -> String {
    // 80 characters take at most 4 bytes each; a character cut at the end of the head lies
    // beyond the 80th and is not shown
    let head_len = bytes.len().min(4 * SHOWN_CHARS);
    let head = String::from_utf8_lossy(&bytes[..head_len]);
    let cut = head.char_indices().nth(SHOWN_CHARS).map_or(head.len(), |(k, _)| k);
    if cut == head.len() && head_len == bytes.len() {
        format!("{head:?}")
    } else {
        format!("{:?}… ({} bytes)", &head[..cut], bytes.len())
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
#[derive(Clone, Debug, PartialEq)]
pub enum Start {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    /// A String's start value.
    String(std::sync::Arc<str>),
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
    /// For an output: the inputs (variable names, `"A_BN"` for all of its elements) its value at
    /// the end of initialisation may depend on; see [`Attr::depends`].
    pub initial_deps: &'static [&'static str],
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

    /// Why value `x` is refused for this variable, if it is: not a finite number, or outside the
    /// declared `min`/`max` (`"orbit_e" = -1 1 refused: allowed range is >= 0 1`). The message names
    /// the variable, the value and what is allowed; the model's own check comes on top.
    pub fn refusal(&self, x: f64) -> Option<String> {
        if !x.is_finite() {
            return Some(format!("\"{}\" = {x} refused: the value must be a finite number", self.name));
        }
        let range = match (self.min, self.max) {
            (Some(a), Some(b)) if x < a || x > b => format!("[{}, {}]", num(a), num(b)),
            (Some(a), None) if x < a => format!(">= {}", num(a)),
            (None, Some(b)) if x > b => format!("<= {}", num(b)),
            _ => return None,
        };
        let unit = self.unit.map(|u| format!(" {u}")).unwrap_or_default();
        Some(format!("\"{}\" = {}{unit} refused: allowed range is {range}{unit}", self.name, num(x)))
    }
}

/// A double as messages print it: as Rust's `{}` (shortest round trip, `0.1`, `17030`) where that is
/// short, in `{:e}` form (`1e308`, `5e-324`, also shortest round trip) where the plain form would run
/// to dozens of digits (|x| ≥ 1e16 or 0 < |x| < 1e-5).
pub fn num(x: f64) -> Num {
    Num(x, None)
}

/// [`num`] with `{:.prec$}` digits in the plain form (`0.1000000000000000`), for times.
pub fn num_prec(x: f64, prec: usize) -> Num {
    Num(x, Some(prec))
}

/// `msg` with every double that Rust's `{}` printed at length (`0.000…05`, `1000…0`: more than 20
/// characters) rewritten as [`num`] prints it (`5e-324`, `1e308`), the value unchanged: a number
/// is rewritten only if it is exactly the `{}` text of the double it parses to (so an integer
/// counter that is no double's text stays as it is). What the units' own messages print goes
/// through it on the way to the importer's logger (issue 15: messages with 300 digits).
pub fn short_numbers(msg: &str) -> std::borrow::Cow<'_, str> {
    const LONG: usize = 20;
    let b = msg.as_bytes();
    let number_at = |i: usize| -> usize {
        // the end of the run of digits and at most one '.' starting at i
        let mut j = i;
        let mut dot = false;
        while j < b.len()
            && (b[j].is_ascii_digit() || (b[j] == b'.' && !dot && j + 1 < b.len() && b[j + 1].is_ascii_digit()))
        {
            dot |= b[j] == b'.';
            j += 1;
        }
        j
    };
    let mut out = String::new();
    let mut done = 0;
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit() && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'.'));
        if !starts {
            i += 1;
            continue;
        }
        let j = number_at(i);
        let sign = usize::from(i > 0 && b[i - 1] == b'-');
        let text = &msg[i - sign..j];
        let exponent = j < b.len() && matches!(b[j], b'e' | b'E');
        if text.len() > LONG && !exponent {
            if let Ok(x) = text.parse::<f64>() {
                if x.to_string() == text {
                    out.push_str(&msg[done..i - sign]);
                    out.push_str(&num(x).to_string());
                    done = j;
                }
            }
        }
        i = j;
    }
    if done == 0 {
        return std::borrow::Cow::Borrowed(msg);
    }
    out.push_str(&msg[done..]);
    std::borrow::Cow::Owned(out)
}

/// What [`num`] and [`num_prec`] return: formats as described there.
#[derive(Clone, Copy, Debug)]
pub struct Num(f64, Option<usize>);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let a = self.0.abs();
        if a.is_finite() && a != 0.0 && !(1e-5..1e16).contains(&a) {
            write!(f, "{:e}", self.0)
        } else if let Some(p) = self.1 {
            write!(f, "{:.*}", p, self.0)
        } else {
            write!(f, "{}", self.0)
        }
    }
}

/// The values of all variables of one instance, one vector per type, indexed by slot. Part of
/// the serialised FMU state (`STATE_FORMAT_VERSION` in `instance.rs`): a field added here is a
/// new format version.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Values {
    pub real: Vec<f64>,
    pub integer: Vec<i32>,
    pub boolean: Vec<bool>,
    /// The String values (format version 3 on).
    pub string: Vec<String>,
}

/// Optional attributes of a declaration.
#[derive(Clone, Copy, Debug, Default)]
pub struct Attr {
    pub unit: Option<&'static str>,
    pub display_unit: Option<&'static str>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub initial_deps: &'static [&'static str],
}

impl Attr {
    pub fn unit(mut self, unit: &'static str) -> Self {
        self.unit = Some(unit);
        self
    }
    pub fn display(mut self, display_unit: &'static str) -> Self {
        self.display_unit = Some(display_unit);
        self
    }
    /// `min` of a Real or an Integer (an Integer's bound is given as an integer or a float).
    pub fn min(mut self, min: impl Into<f64>) -> Self {
        self.min = Some(min.into());
        self
    }
    pub fn max(mut self, max: impl Into<f64>) -> Self {
        self.max = Some(max.into());
        self
    }
    /// For an output: the inputs its value after `fmi2ExitInitializationMode` (and from
    /// `fmi2Get*` in initialization mode) may depend on, by variable name. Not given: none (the
    /// output then depends on the parameters only). The model description's
    /// `<InitialUnknowns>` lists them, with every parameter.
    pub fn depends(mut self, inputs: &'static [&'static str]) -> Self {
        self.initial_deps = inputs;
        self
    }
}

/// The variable table under construction; the unit's `VarTable::declare` fills it once.
#[derive(Clone, Debug, Default)]
pub struct Declarations {
    pub vars: Vec<ScalarVariable>,
    n_real: usize,
    n_int: usize,
    n_bool: usize,
    n_string: usize,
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
            VarType::String => &mut self.n_string,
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
            initial_deps: attr.initial_deps,
            description: description.to_string(),
        });
        slot
    }

    /// Declares variable `name` of handle type `H` (one scalar, or the elements of a vector or
    /// matrix, in slot order) and returns its handle. `start` holds one value per scalar: outputs
    /// have none (initial = "calculated"), inputs and parameters have one, locals either.
    pub fn declare<H: Handle>(&mut self, name: &str, c: Causality, start: Option<Vec<Start>>, a: Attr, d: &str) -> H {
        let names = H::scalar_names(name);
        match c {
            Causality::Output => assert!(start.is_none(), "{name}: an output has no start value"),
            Causality::Input | Causality::Parameter => assert!(start.is_some(), "{name}: a start value is needed"),
            Causality::Local => {}
        }
        if let Some(s) = &start {
            assert_eq!(s.len(), names.len(), "{name}: start needs {} values", names.len());
        }
        if H::TYPE == VarType::String {
            check_string_declaration(name, start.as_deref(), &a);
        }
        let mut first = None;
        for (k, n) in names.into_iter().enumerate() {
            let slot = self.push(n, H::TYPE, c, start.as_ref().map(|s| s[k].clone()), a, d);
            first.get_or_insert(slot);
        }
        H::at(first.expect("a handle has at least one scalar"))
    }

    /// The value store with every start value in place (outputs start at zero/false).
    pub fn initial_values(&self) -> Values {
        let mut v = Values {
            real: vec![0.0; self.n_real],
            integer: vec![0; self.n_int],
            boolean: vec![false; self.n_bool],
            string: vec![String::new(); self.n_string],
        };
        for sv in &self.vars {
            match &sv.start {
                Some(Start::Real(x)) => v.real[sv.slot] = *x,
                Some(Start::Integer(x)) => v.integer[sv.slot] = *x,
                Some(Start::Boolean(x)) => v.boolean[sv.slot] = *x,
                Some(Start::String(x)) => v.string[sv.slot] = x.to_string(),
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

/// What a String declaration may not have: a unit, display unit, min or max (the model
/// description has no such attributes for a String), and a start value that no setter would
/// take (longer than [`MAX_STRING_BYTES`]) or that the model description cannot carry exactly
/// (control characters: XML has no NUL, and reads a newline or tab in an attribute as a space).
fn check_string_declaration(name: &str, start: Option<&[Start]>, a: &Attr) {
    assert!(
        a.unit.is_none() && a.display_unit.is_none() && a.min.is_none() && a.max.is_none(),
        "{name}: a String variable has no unit, display unit, min or max"
    );
    for s in start.into_iter().flatten() {
        let Start::String(text) = s else { panic!("{name}: the start value of a String variable is {s:?}") };
        assert!(
            text.len() <= MAX_STRING_BYTES && !text.chars().any(char::is_control),
            "{name}: start value {} refused: at most {MAX_STRING_BYTES} bytes and no control characters",
            shown_text(text.as_bytes())
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Short values are shown whole and quoted; long ones cut after 80 characters (also when
    /// they are multi-byte or not UTF-8) with an ellipsis and their length in bytes.
    #[test]
    fn string_values_are_shown_quoted_and_cut_short() {
        assert_eq!(shown_text(b"1 25544U"), "\"1 25544U\"");
        assert_eq!(shown_text(b"a\"b\n"), "\"a\\\"b\\n\"");
        assert_eq!(shown_text(b"ab\xffc"), "\"ab\u{fffd}c\"");
        let x80 = "x".repeat(80);
        assert_eq!(shown_text(x80.as_bytes()), format!("\"{x80}\""));
        assert_eq!(shown_text("x".repeat(5000).as_bytes()), format!("\"{x80}\"… (5000 bytes)"));
        let snow = "☃".repeat(81);
        assert_eq!(shown_text(snow.as_bytes()), format!("\"{}\"… (243 bytes)", "☃".repeat(80)));
        let four = "𝄞".repeat(81);
        assert_eq!(shown_text(four.as_bytes()), format!("\"{}\"… (324 bytes)", "𝄞".repeat(80)));
        assert_eq!(shown_text(&[0xff; 100]), format!("\"{}\"… (100 bytes)", "\u{fffd}".repeat(80)));
    }

    /// Truth: Rust's `{}` of 5e-324, 1e308 and -1.5e-30; the same doubles after the rewrite; an
    /// integer that is no double's `{}` text, short numbers, exponents and words untouched.
    #[test]
    fn long_doubles_in_a_message_are_shortened() {
        let msg = format!("a = {} refused, b = {}, c = {}; ok", 5e-324, 1e308, -1.5e-30);
        assert!(msg.len() > 600);
        assert_eq!(short_numbers(&msg), "a = 5e-324 refused, b = 1e308, c = -1.5e-30; ok");
        for kept in ["seq 18446744073709551615", "x = 0.1, y = 1e-300, t = 17030.25", "v2 A_BN[1,1] 12345"] {
            assert_eq!(short_numbers(kept), kept);
        }
        let exact = 0.1 + 0.2;
        assert_eq!(short_numbers(&format!("{exact}")), format!("{exact}"), "17 digits: short enough");
    }
}
