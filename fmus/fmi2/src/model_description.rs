//! The FMI 2.0 model description, generated from the variable table (never written by hand),
//! and the GUID derived from it.

use crate::vars::{Causality, Declarations, ScalarVariable, Start, VarType};
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;
use std::collections::BTreeSet;

/// What a unit says about itself beyond its variables.
#[derive(Clone, Debug)]
pub struct ModelInfo {
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub version: &'static str,
    pub default_step_s: f64,
    pub default_stop_s: f64,
}

/// Log categories declared in `<LogCategories>`; their order is the bit order in the instance.
/// Indices of the categories in [`LOG_CATEGORIES`] (the instance keeps one flag per index).
pub const LOG_EVENTS: usize = 0;
pub const LOG_STATUS_WARNING: usize = 1;
pub const LOG_STATUS_ERROR: usize = 2;
pub const LOG_STATUS_FATAL: usize = 3;
pub const LOG_CALLS: usize = 4;

pub const LOG_CATEGORIES: [(&str, &str); 5] = [
    ("logEvents", "Mode switches, resets and other events of the model (debug)"),
    ("logStatusWarning", "Calls that return fmi2Warning"),
    ("logStatusError", "Calls that return fmi2Error: refused values, illegal call sequences"),
    ("logStatusFatal", "Calls that return fmi2Fatal: internal failures"),
    ("logCalls", "Every FMI function call (debug)"),
];

struct UnitDef {
    name: &'static str,
    /// (base unit attribute, exponent)
    base: &'static [(&'static str, i32)],
    /// (display unit, factor): display = factor · value
    display: &'static [(&'static str, f64)],
    /// value in base units = factor · value in this unit
    factor: f64,
}

const DEG_PER_RAD: f64 = 57.295_779_513_082_32;
const UNITS: &[UnitDef] = &[
    UnitDef { name: "1", base: &[], display: &[], factor: 1.0 },
    UnitDef { name: "m", base: &[("m", 1)], display: &[("km", 1e-3)], factor: 1.0 },
    UnitDef { name: "m/s", base: &[("m", 1), ("s", -1)], display: &[("km/s", 1e-3)], factor: 1.0 },
    UnitDef { name: "s", base: &[("s", 1)], display: &[], factor: 1.0 },
    UnitDef { name: "d", base: &[("s", 1)], display: &[], factor: 86400.0 },
    UnitDef {
        name: "rad",
        base: &[("rad", 1)],
        display: &[("deg", DEG_PER_RAD), ("arcsec", DEG_PER_RAD * 3600.0)],
        factor: 1.0,
    },
    UnitDef {
        name: "rad/s",
        base: &[("s", -1), ("rad", 1)],
        display: &[("deg/s", DEG_PER_RAD), ("rpm", 60.0 / (2.0 * std::f64::consts::PI))],
        factor: 1.0,
    },
    UnitDef { name: "T", base: &[("kg", 1), ("s", -2), ("A", -1)], display: &[("nT", 1e9), ("uT", 1e6)], factor: 1.0 },
    UnitDef { name: "nT", base: &[("kg", 1), ("s", -2), ("A", -1)], display: &[], factor: 1e-9 },
    UnitDef { name: "T/rtHz", base: &[], display: &[("pT/rtHz", 1e12)], factor: 1.0 },
    UnitDef { name: "T/rts", base: &[], display: &[("nT/rts", 1e9)], factor: 1.0 },
    UnitDef { name: "A.m2", base: &[("m", 2), ("A", 1)], display: &[], factor: 1.0 },
    UnitDef { name: "N.m", base: &[("kg", 1), ("m", 2), ("s", -2)], display: &[("mN.m", 1e3)], factor: 1.0 },
    UnitDef { name: "N.m.s", base: &[("kg", 1), ("m", 2), ("s", -1)], display: &[], factor: 1.0 },
    UnitDef { name: "N.m/rad", base: &[("kg", 1), ("m", 2), ("s", -2), ("rad", -1)], display: &[], factor: 1.0 },
    UnitDef { name: "N.m.s/rad", base: &[("kg", 1), ("m", 2), ("s", -1), ("rad", -1)], display: &[], factor: 1.0 },
    UnitDef { name: "kg.m2", base: &[("kg", 1), ("m", 2)], display: &[], factor: 1.0 },
    UnitDef { name: "J", base: &[("kg", 1), ("m", 2), ("s", -2)], display: &[], factor: 1.0 },
    UnitDef { name: "mag", base: &[], display: &[], factor: 1.0 },
    UnitDef { name: "1/s", base: &[("s", -1)], display: &[], factor: 1.0 },
    UnitDef { name: "rad/s2", base: &[("s", -2), ("rad", 1)], display: &[("deg/s2", DEG_PER_RAD)], factor: 1.0 },
];

/// Whether `unit` is one the model description can define.
pub fn known_unit(unit: &str) -> bool {
    UNITS.iter().any(|u| u.name == unit)
}

/// Shortest decimal that reads back to the same f64.
fn fmt_real(x: f64) -> String {
    let s = format!("{x:?}");
    s.strip_suffix(".0").map(str::to_string).unwrap_or(s)
}

/// A stable GUID: a name-based (v5) UUID of the model identifier and everything in the
/// variable table that an importer relies on. It changes whenever the interface changes.
pub fn guid(info: &ModelInfo, decl: &Declarations) -> String {
    let mut key = format!("{}|{}", info.model_identifier, info.version);
    for v in &decl.vars {
        key.push_str(&format!(
            "|{}:{}:{}:{}:{}:{:?}:{:?}",
            v.name,
            v.value_reference,
            v.var_type.name(),
            v.causality.name(),
            v.variability.name(),
            v.unit,
            v.start
        ));
    }
    let id = uuid::Uuid::new_v5(&uuid::Uuid::NAMESPACE_OID, key.as_bytes());
    format!("{{{id}}}")
}

fn attr_start(v: &ScalarVariable) -> Option<String> {
    v.start.as_ref().map(|s| match s {
        Start::Real(x) => fmt_real(*x),
        Start::Integer(i) => i.to_string(),
        Start::Boolean(b) => b.to_string(),
        // escaped by quick-xml (`&`, `<`, `>`, quotes); control characters are refused when
        // the variable is declared
        Start::String(text) => text.to_string(),
    })
}

/// The XML writer of the model description (in memory).
type Xml = Writer<Vec<u8>>;

fn put(w: &mut Xml, e: Event) {
    w.write_event(e).expect("writing XML to memory cannot fail")
}

/// The complete `modelDescription.xml`.
pub fn generate(info: &ModelInfo, decl: &Declarations) -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    put(&mut w, Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
    put(&mut w, Event::Start(root_element(info, &guid(info, decl))));
    put(&mut w, Event::Empty(co_simulation(info)));
    write_unit_definitions(&mut w, decl);
    write_log_categories(&mut w);
    put(&mut w, Event::Empty(default_experiment(info)));
    write_model_variables(&mut w, decl);
    write_model_structure(&mut w, decl);
    put(&mut w, Event::End(BytesEnd::new("fmiModelDescription")));
    let mut s = String::from_utf8(w.into_inner()).expect("XML is UTF-8");
    s.push('\n');
    s
}

/// `<fmiModelDescription>` with its attributes.
fn root_element(info: &ModelInfo, guid: &str) -> BytesStart<'static> {
    let mut root = BytesStart::new("fmiModelDescription");
    root.push_attribute(("fmiVersion", "2.0"));
    root.push_attribute(("modelName", info.model_identifier));
    root.push_attribute(("guid", guid));
    root.push_attribute(("description", info.description));
    root.push_attribute(("version", info.version));
    root.push_attribute(("generationTool", concat!("adcs_fmi2 ", env!("CARGO_PKG_VERSION"))));
    root.push_attribute(("variableNamingConvention", "structured"));
    root.push_attribute(("numberOfEventIndicators", "0"));
    root
}

/// `<CoSimulation>`: the capabilities of every unit.
fn co_simulation(info: &ModelInfo) -> BytesStart<'static> {
    let mut cs = BytesStart::new("CoSimulation");
    for (k, v) in [
        ("modelIdentifier", info.model_identifier),
        ("needsExecutionTool", "false"),
        ("canHandleVariableCommunicationStepSize", "true"),
        ("canInterpolateInputs", "false"),
        ("maxOutputDerivativeOrder", "0"),
        ("canRunAsynchronuously", "false"),
        ("canBeInstantiatedOnlyOncePerProcess", "false"),
        ("canNotUseMemoryManagementFunctions", "true"),
        ("canGetAndSetFMUstate", "true"),
        ("canSerializeFMUstate", "true"),
        ("providesDirectionalDerivative", "false"),
    ] {
        cs.push_attribute((k, v));
    }
    cs
}

/// `<UnitDefinitions>`: the units actually used, in table order.
fn write_unit_definitions(w: &mut Xml, decl: &Declarations) {
    let used: BTreeSet<&str> = decl.vars.iter().filter_map(|v| v.unit).collect();
    // a unit without a definition would be dropped here and refused by importers (fmpy:
    // "The unit ... is not defined"): refuse it already (the packager reports the panic)
    for v in &decl.vars {
        if let Some(u) = v.unit {
            assert!(known_unit(u), "variable {}: unit \"{u}\" has no definition in UNITS", v.name);
        }
    }
    put(w, Event::Start(BytesStart::new("UnitDefinitions")));
    for u in UNITS.iter().filter(|u| used.contains(u.name)) {
        let mut unit = BytesStart::new("Unit");
        unit.push_attribute(("name", u.name));
        put(w, Event::Start(unit));
        let mut base = BytesStart::new("BaseUnit");
        for (k, e) in u.base {
            base.push_attribute((*k, e.to_string().as_str()));
        }
        if u.factor != 1.0 {
            base.push_attribute(("factor", fmt_real(u.factor).as_str()));
        }
        put(w, Event::Empty(base));
        for (name, factor) in u.display {
            let mut d = BytesStart::new("DisplayUnit");
            d.push_attribute(("name", *name));
            d.push_attribute(("factor", fmt_real(*factor).as_str()));
            put(w, Event::Empty(d));
        }
        put(w, Event::End(BytesEnd::new("Unit")));
    }
    put(w, Event::End(BytesEnd::new("UnitDefinitions")));
}

/// `<LogCategories>`: [`LOG_CATEGORIES`] in their order.
fn write_log_categories(w: &mut Xml) {
    put(w, Event::Start(BytesStart::new("LogCategories")));
    for (name, desc) in LOG_CATEGORIES {
        let mut c = BytesStart::new("Category");
        c.push_attribute(("name", name));
        c.push_attribute(("description", desc));
        put(w, Event::Empty(c));
    }
    put(w, Event::End(BytesEnd::new("LogCategories")));
}

/// `<DefaultExperiment>`: from 0 to the unit's default stop time, its default step.
fn default_experiment(info: &ModelInfo) -> BytesStart<'static> {
    let mut de = BytesStart::new("DefaultExperiment");
    de.push_attribute(("startTime", "0"));
    de.push_attribute(("stopTime", fmt_real(info.default_stop_s).as_str()));
    de.push_attribute(("stepSize", fmt_real(info.default_step_s).as_str()));
    de
}

/// `<ModelVariables>`: one `<ScalarVariable>` per variable of the table, in its order, each
/// after a comment with its index.
fn write_model_variables(w: &mut Xml, decl: &Declarations) {
    put(w, Event::Start(BytesStart::new("ModelVariables")));
    for (k, v) in decl.vars.iter().enumerate() {
        put(w, Event::Comment(quick_xml::events::BytesText::new(&format!(" index {} ", k + 1))));
        let mut sv = BytesStart::new("ScalarVariable");
        sv.push_attribute(("name", v.name.as_str()));
        sv.push_attribute(("valueReference", v.value_reference.to_string().as_str()));
        sv.push_attribute(("description", v.description.as_str()));
        sv.push_attribute(("causality", v.causality.name()));
        sv.push_attribute(("variability", v.variability.name()));
        if let Some(initial) = v.initial() {
            sv.push_attribute(("initial", initial));
        }
        put(w, Event::Start(sv));
        put(w, Event::Empty(type_element(v)));
        put(w, Event::End(BytesEnd::new("ScalarVariable")));
    }
    put(w, Event::End(BytesEnd::new("ModelVariables")));
}

/// The type element of a `<ScalarVariable>` (`<Real>`, `<Integer>`, `<Boolean>`, `<String>`):
/// start, unit, display unit, min and max where given (a String has a start only).
fn type_element(v: &ScalarVariable) -> BytesStart<'static> {
    let mut t = BytesStart::new(v.var_type.name());
    if let Some(s) = attr_start(v) {
        t.push_attribute(("start", s.as_str()));
    }
    if v.var_type == VarType::Real {
        if let Some(u) = v.unit {
            t.push_attribute(("unit", u));
        }
        if let Some(d) = v.display_unit {
            t.push_attribute(("displayUnit", d));
        }
    }
    if let Some(m) = v.min {
        let s = if v.var_type == VarType::Integer { (m as i64).to_string() } else { fmt_real(m) };
        t.push_attribute(("min", s.as_str()));
    }
    if let Some(m) = v.max {
        let s = if v.var_type == VarType::Integer { (m as i64).to_string() } else { fmt_real(m) };
        t.push_attribute(("max", s.as_str()));
    }
    t
}

/// `<ModelStructure>`: every output, as output and initial unknown. Outputs are computed in
/// fmi2DoStep from the state; none depends directly on an input (`dependencies=""`). In
/// initialization mode an output may depend on the inputs its row names (`depends [...]`, see
/// [`initial_dependencies`]) and, conservatively, on every parameter (the knowns of
/// initialization mode are the inputs and the variables with initial="exact").
fn write_model_structure(w: &mut Xml, decl: &Declarations) {
    put(w, Event::Start(BytesStart::new("ModelStructure")));
    let outputs: Vec<usize> =
        decl.vars.iter().enumerate().filter(|(_, v)| v.causality == Causality::Output).map(|(k, _)| k + 1).collect();
    put(w, Event::Start(BytesStart::new("Outputs")));
    for &i in &outputs {
        let mut u = BytesStart::new("Unknown");
        u.push_attribute(("index", i.to_string().as_str()));
        u.push_attribute(("dependencies", ""));
        put(w, Event::Empty(u));
    }
    put(w, Event::End(BytesEnd::new("Outputs")));
    put(w, Event::Start(BytesStart::new("InitialUnknowns")));
    let params: Vec<usize> =
        decl.vars.iter().enumerate().filter(|(_, v)| v.causality == Causality::Parameter).map(|(k, _)| k + 1).collect();
    for &i in &outputs {
        let inputs = initial_dependencies(decl, &decl.vars[i - 1]).unwrap_or_else(|e| panic!("{e}"));
        let mut deps: Vec<usize> = inputs.into_iter().chain(params.iter().copied()).collect();
        deps.sort_unstable();
        let deps: Vec<String> = deps.iter().map(usize::to_string).collect();
        let mut u = BytesStart::new("Unknown");
        u.push_attribute(("index", i.to_string().as_str()));
        u.push_attribute(("dependencies", deps.join(" ").as_str()));
        put(w, Event::Empty(u));
    }
    put(w, Event::End(BytesEnd::new("InitialUnknowns")));
    put(w, Event::End(BytesEnd::new("ModelStructure")));
}

/// The indices (1-based, ascending) of the input scalars output `v` may depend on in
/// initialization mode: every element of each variable its row names. A name that is not an
/// input of the unit is refused (a unit's test calls [`check_dependencies`]).
pub fn initial_dependencies(decl: &Declarations, v: &ScalarVariable) -> Result<Vec<usize>, String> {
    let mut deps = Vec::new();
    for &name in v.initial_deps {
        let elements: Vec<usize> = decl
            .vars
            .iter()
            .enumerate()
            .filter(|(_, x)| x.name == name || x.name.strip_prefix(name).is_some_and(|rest| rest.starts_with('[')))
            .map(|(k, _)| k + 1)
            .collect();
        match elements.first().map(|&k| decl.vars[k - 1].causality) {
            Some(Causality::Input) => deps.extend(elements),
            Some(c) => {
                return Err(format!("{}: depends on \"{name}\", which has causality {}, not input", v.name, c.name()))
            }
            None => return Err(format!("{}: depends on \"{name}\", which the unit does not declare", v.name)),
        }
    }
    deps.sort_unstable();
    deps.dedup();
    Ok(deps)
}

/// For a unit's tests: every `depends [...]` of the table names an input of the unit.
pub fn check_dependencies(decl: &Declarations) -> Result<(), String> {
    for v in &decl.vars {
        if v.causality != Causality::Output && !v.initial_deps.is_empty() {
            return Err(format!("{}: only an output has initial dependencies", v.name));
        }
        initial_dependencies(decl, v)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The category indices the instance uses name the categories of the model description.
    #[test]
    fn log_category_indices_match_names() {
        let at = |k: usize| LOG_CATEGORIES[k].0;
        assert_eq!(
            [at(LOG_EVENTS), at(LOG_STATUS_WARNING), at(LOG_STATUS_ERROR), at(LOG_STATUS_FATAL), at(LOG_CALLS)],
            ["logEvents", "logStatusWarning", "logStatusError", "logStatusFatal", "logCalls"]
        );
    }

    /// An output's `depends` lists every element of the inputs it names, with every parameter,
    /// in ascending index order; a name that is not an input is refused with its reason.
    #[test]
    fn initial_dependencies_name_inputs() {
        use crate::vars::Attr;
        use crate::{Real, RealVec};
        let mut d = Declarations::default();
        let _: RealVec<2> = d.declare("u", Causality::Input, Some(vec![Start::Real(0.0); 2]), Attr::default(), "");
        let _: Real = d.declare("k", Causality::Parameter, Some(vec![Start::Real(1.0)]), Attr::default(), "");
        let _: Real = d.declare("y", Causality::Output, None, Attr::default().depends(&["u"]), "");
        let _: Real = d.declare("z", Causality::Output, None, Attr::default(), "");
        assert_eq!(initial_dependencies(&d, &d.vars[3]), Ok(vec![1, 2]));
        assert_eq!(initial_dependencies(&d, &d.vars[4]), Ok(vec![]));
        assert_eq!(check_dependencies(&d), Ok(()));
        let xml = model_description_xml_for_test(&d);
        assert!(xml.contains(r#"<Unknown index="4" dependencies="1 2 3"/>"#), "{xml}");
        assert!(xml.contains(r#"<Unknown index="5" dependencies="3"/>"#), "{xml}");
        let _: Real = d.declare("w", Causality::Output, None, Attr::default().depends(&["k"]), "");
        assert_eq!(check_dependencies(&d), Err("w: depends on \"k\", which has causality parameter, not input".into()));
        d.vars.pop();
        let _: Real = d.declare("v", Causality::Output, None, Attr::default().depends(&["x"]), "");
        assert_eq!(check_dependencies(&d), Err("v: depends on \"x\", which the unit does not declare".into()));
    }

    fn model_description_xml_for_test(d: &Declarations) -> String {
        let mut w = Writer::new(Vec::new());
        write_model_structure(&mut w, d);
        String::from_utf8(w.into_inner()).unwrap()
    }
}
