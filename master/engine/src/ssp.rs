//! System Structure and Parameterization (SSP 1.0): the `.ssd` system description and the
//! `.ssp` archive that carries one with its FMUs.
//!
//! What is read: one `ssd:System` of FMU components (`ssd:Component`, type
//! `application/x-fmu-sharedlibrary`), each with its `ssd:Connectors` and its parameter values
//! (`ssd:ParameterBindings`, inline `ssv:ParameterSet` or an `.ssv` file by `source`), the
//! `ssd:Connections` between components, and `ssd:DefaultExperiment`. What is refused, with
//! the reason: anything else an SSD can hold that this master would silently get wrong
//! (nested systems, connections to the system's own connectors, parameter mappings,
//! signal dictionaries).
//!
//! The checks here need no FMU: well-formed XML, the SSP namespaces, required attributes,
//! unique names, connections between declared connectors of existing components, output to
//! input, the same type on both ends, one driver per input. [`crate::system`] then checks
//! every connector and parameter against the FMUs' model descriptions.

use roxmltree::{Document, Node};
use std::collections::{BTreeMap, HashSet};
use std::fmt;
use std::path::{Path, PathBuf};

pub const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
pub const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
pub const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
/// The SSD an `.ssp` archive must have at its root.
pub const SSP_ROOT_SSD: &str = "SystemStructure.ssd";

/// An SSD or SSP that cannot be used, with where and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SspError {
    /// The file (or `<embedded default>`).
    pub file: String,
    /// Line in the file, when known.
    pub line: Option<u32>,
    pub message: String,
}

impl fmt::Display for SspError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "invalid SSP {} (line {l}): {}", self.file, self.message),
            None => write!(f, "invalid SSP {}: {}", self.file, self.message),
        }
    }
}

impl std::error::Error for SspError {}

/// Connector kinds of SSP 1.0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConnectorKind {
    Input,
    Output,
    Parameter,
    CalculatedParameter,
    Inout,
}

impl ConnectorKind {
    fn parse(s: &str) -> Option<ConnectorKind> {
        Some(match s {
            "input" => ConnectorKind::Input,
            "output" => ConnectorKind::Output,
            "parameter" => ConnectorKind::Parameter,
            "calculatedParameter" => ConnectorKind::CalculatedParameter,
            "inout" => ConnectorKind::Inout,
            _ => return None,
        })
    }

    /// The FMI 2.0 causality this kind stands for.
    pub fn fmi_causality(self) -> &'static str {
        match self {
            ConnectorKind::Input => "input",
            ConnectorKind::Output => "output",
            ConnectorKind::Parameter => "parameter",
            ConnectorKind::CalculatedParameter => "calculatedParameter",
            ConnectorKind::Inout => "inout",
        }
    }
}

/// FMI 2.0 scalar types, as SSP names them (`ssc:Real`, …).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ScalarType {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
    Binary,
}

impl ScalarType {
    pub fn parse(s: &str) -> Option<ScalarType> {
        Some(match s {
            "Real" => ScalarType::Real,
            "Integer" => ScalarType::Integer,
            "Boolean" => ScalarType::Boolean,
            "String" => ScalarType::String,
            "Enumeration" => ScalarType::Enumeration,
            "Binary" => ScalarType::Binary,
            _ => return None,
        })
    }
}

impl fmt::Display for ScalarType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self, f)
    }
}

/// A parameter value from an SSD or SSV.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamValue {
    Real(f64),
    Integer(i64),
    Boolean(bool),
    String(String),
}

impl fmt::Display for ParamValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamValue::Real(x) => write!(f, "{x}"),
            ParamValue::Integer(x) => write!(f, "{x}"),
            ParamValue::Boolean(x) => write!(f, "{x}"),
            ParamValue::String(x) => write!(f, "{x:?}"),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Connector {
    pub name: String,
    pub kind: ConnectorKind,
    /// The declared type (`None` when the SSD leaves it to the component).
    pub ty: Option<ScalarType>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Component {
    pub name: String,
    /// The `source` attribute as written (a URI reference, relative to the SSD).
    pub source: String,
    pub connectors: Vec<Connector>,
    /// Parameter values in file order (a later value of the same name wins).
    pub parameters: Vec<(String, ParamValue)>,
}

impl Component {
    pub fn connector(&self, name: &str) -> Option<&Connector> {
        self.connectors.iter().find(|c| c.name == name)
    }
}

/// `start_element.start_connector` → `end_element.end_connector`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Connection {
    pub start_element: String,
    pub start_connector: String,
    pub end_element: String,
    pub end_connector: String,
}

impl fmt::Display for Connection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}.{} → {}.{}", self.start_element, self.start_connector, self.end_element, self.end_connector)
    }
}

/// A parsed and structurally checked system description.
#[derive(Clone, Debug, PartialEq)]
pub struct Ssd {
    pub name: String,
    pub system_name: String,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
    pub start_time_s: Option<f64>,
    pub stop_time_s: Option<f64>,
}

impl Ssd {
    pub fn component(&self, name: &str) -> Option<&Component> {
        self.components.iter().find(|c| c.name == name)
    }
}

struct Ctx<'a> {
    file: &'a str,
    doc: &'a Document<'a>,
    /// Folder against which `.ssv` sources are resolved.
    base_dir: Option<&'a Path>,
}

impl Ctx<'_> {
    fn err(&self, node: Option<Node>, message: impl Into<String>) -> SspError {
        SspError {
            file: self.file.to_string(),
            line: node.map(|n| self.doc.text_pos_at(n.range().start).row),
            message: message.into(),
        }
    }

    fn attr<'n>(&self, node: Node<'n, '_>, name: &str) -> Result<&'n str, SspError> {
        node.attribute(name).ok_or_else(|| self.err(Some(node), format!("<{}> has no `{name}` attribute", qname(node))))
    }
}

fn qname(n: Node) -> String {
    let prefix = n.tag_name().namespace().and_then(|ns| n.lookup_prefix(ns)).unwrap_or("");
    if prefix.is_empty() {
        n.tag_name().name().to_string()
    } else {
        format!("{prefix}:{}", n.tag_name().name())
    }
}

fn is(n: &Node, ns: &str, name: &str) -> bool {
    n.is_element() && n.tag_name().name() == name && n.tag_name().namespace() == Some(ns)
}

fn elements<'a, 'i>(n: Node<'a, 'i>) -> impl Iterator<Item = Node<'a, 'i>> {
    n.children().filter(|c| c.is_element())
}

fn is_annotation(n: &Node) -> bool {
    is(n, NS_SSC, "Annotations") || is(n, NS_SSD, "Annotations")
}

fn parse_f64(ctx: &Ctx, node: Node, attr: &str) -> Result<Option<f64>, SspError> {
    match node.attribute(attr) {
        None => Ok(None),
        Some(s) => s
            .trim()
            .parse::<f64>()
            .map(Some)
            .map_err(|_| ctx.err(Some(node), format!("`{attr}` = {s:?} is not a number"))),
    }
}

/// Parses an SSD document. `file` names it in messages; `base_dir` resolves `.ssv` sources.
pub fn parse_ssd(xml: &str, file: &str, base_dir: Option<&Path>) -> Result<Ssd, SspError> {
    let doc = Document::parse(xml).map_err(|e| SspError {
        file: file.to_string(),
        line: Some(e.pos().row),
        message: format!("not well-formed XML: {e}"),
    })?;
    let ctx = Ctx { file, doc: &doc, base_dir };
    let root = doc.root_element();
    if !is(&root, NS_SSD, "SystemStructureDescription") {
        return Err(ctx.err(
            Some(root),
            format!(
                "the root element is <{}> (namespace {:?}); expected ssd:SystemStructureDescription in {NS_SSD}",
                qname(root),
                root.tag_name().namespace().unwrap_or("none")
            ),
        ));
    }
    let (name, system, start_time_s, stop_time_s) = parse_root(&ctx, root)?;
    let system_name = ctx.attr(system, "name")?.to_string();
    let mut components: Vec<Component> = Vec::new();
    let mut connections = Vec::new();
    for c in elements(system) {
        if is(&c, NS_SSD, "Elements") {
            parse_elements(&ctx, c, &mut components)?;
        } else if is(&c, NS_SSD, "Connections") {
            parse_connections(&ctx, c, &mut connections)?;
        } else if is(&c, NS_SSD, "Connectors") {
            if elements(c).next().is_some() {
                return Err(ctx.err(Some(c), "connectors of the system itself are not supported"));
            }
        } else if is(&c, NS_SSD, "ParameterBindings") {
            return Err(
                ctx.err(Some(c), "parameter bindings on the system are not supported: bind them on each component")
            );
        } else if is_annotation(&c)
            || is(&c, NS_SSD, "SignalDictionaries")
            || is(&c, NS_SSD, "Elements")
            || is(&c, NS_SSD, "GraphicalElements")
        {
        } else {
            return Err(ctx.err(Some(c), format!("unexpected element <{}> in ssd:System", qname(c))));
        }
    }
    if components.is_empty() {
        return Err(ctx.err(Some(system), "the system has no components"));
    }
    check_connections(&ctx, &components, &connections)?;
    let connections = connections.into_iter().map(|(c, _)| c).collect();
    Ok(Ssd { name, system_name, components, connections, start_time_s, stop_time_s })
}

/// The root element's version and name, its one ssd:System and its DefaultExperiment.
fn parse_root<'a, 'i>(
    ctx: &Ctx<'a>,
    root: Node<'a, 'i>,
) -> Result<(String, Node<'a, 'i>, Option<f64>, Option<f64>), SspError> {
    let version = ctx.attr(root, "version")?;
    if !matches!(version, "1.0" | "2.0") {
        return Err(ctx.err(Some(root), format!("version = {version:?}; supported: \"1.0\" (and \"2.0\")")));
    }
    let name = ctx.attr(root, "name")?.to_string();
    let mut system = None;
    let mut start_time_s = None;
    let mut stop_time_s = None;
    for c in elements(root) {
        if is(&c, NS_SSD, "System") {
            if system.is_some() {
                return Err(ctx.err(Some(c), "more than one ssd:System"));
            }
            system = Some(c);
        } else if is(&c, NS_SSD, "DefaultExperiment") {
            start_time_s = parse_f64(ctx, c, "startTime")?;
            stop_time_s = parse_f64(ctx, c, "stopTime")?;
        } else if is_annotation(&c)
            || is(&c, NS_SSD, "Units")
            || is(&c, NS_SSD, "Enumerations")
            || is(&c, NS_SSD, "MetaData")
        {
        } else {
            return Err(
                ctx.err(Some(c), format!("unexpected element <{}> in ssd:SystemStructureDescription", qname(c)))
            );
        }
    }
    let system = system.ok_or_else(|| ctx.err(Some(root), "no ssd:System element"))?;
    Ok((name, system, start_time_s, stop_time_s))
}

/// The components of an ssd:Elements, each name once.
fn parse_elements(ctx: &Ctx, c: Node, components: &mut Vec<Component>) -> Result<(), SspError> {
    for e in elements(c) {
        if is(&e, NS_SSD, "Component") {
            let comp = parse_component(ctx, e)?;
            if components.iter().any(|k| k.name == comp.name) {
                return Err(ctx.err(Some(e), format!("two components are named `{}`", comp.name)));
            }
            components.push(comp);
        } else if is(&e, NS_SSD, "System") {
            return Err(ctx.err(Some(e), "nested ssd:System elements are not supported: flatten the system"));
        } else if is(&e, NS_SSD, "SignalDictionaryReference") {
            return Err(ctx.err(Some(e), "signal dictionaries are not supported"));
        } else {
            return Err(ctx.err(Some(e), format!("unexpected element <{}> in ssd:Elements", qname(e))));
        }
    }
    Ok(())
}

/// The connections of an ssd:Connections, with their nodes (for the messages).
fn parse_connections<'a, 'i>(
    ctx: &Ctx<'a>,
    c: Node<'a, 'i>,
    connections: &mut Vec<(Connection, Node<'a, 'i>)>,
) -> Result<(), SspError> {
    for e in elements(c) {
        if !is(&e, NS_SSD, "Connection") {
            return Err(ctx.err(Some(e), format!("unexpected element <{}> in ssd:Connections", qname(e))));
        }
        let start_connector = ctx.attr(e, "startConnector")?.to_string();
        let end_connector = ctx.attr(e, "endConnector")?.to_string();
        let (Some(start_element), Some(end_element)) = (e.attribute("startElement"), e.attribute("endElement")) else {
            return Err(ctx.err(
                Some(e),
                "a connection without startElement or endElement goes to the system's own connectors, which are not supported",
            ));
        };
        if elements(e).any(|x| {
            is(&x, NS_SSC, "LinearTransformation")
                || is(&x, NS_SSC, "BooleanMappingTransformation")
                || is(&x, NS_SSC, "IntegerMappingTransformation")
                || is(&x, NS_SSC, "EnumerationMappingTransformation")
        }) {
            return Err(ctx.err(Some(e), "connection transformations are not supported"));
        }
        let conn = Connection {
            start_element: start_element.to_string(),
            start_connector,
            end_element: end_element.to_string(),
            end_connector,
        };
        connections.push((conn, e));
    }
    Ok(())
}

/// Connections between declared connectors, output to input, one driver per input.
fn check_connections(ctx: &Ctx, components: &[Component], connections: &[(Connection, Node)]) -> Result<(), SspError> {
    let mut driven = HashSet::new();
    for (conn, node) in connections {
        let end = |element: &str, connector: &str, which: &str| -> Result<&Connector, SspError> {
            let comp = components.iter().find(|c| c.name == element).ok_or_else(|| {
                ctx.err(Some(*node), format!("connection {conn}: no component named `{element}` ({which} element)"))
            })?;
            comp.connector(connector).ok_or_else(|| {
                ctx.err(
                    Some(*node),
                    format!("connection {conn}: component `{element}` declares no connector `{connector}` in its ssd:Connectors"),
                )
            })
        };
        let a = end(&conn.start_element, &conn.start_connector, "start")?;
        let b = end(&conn.end_element, &conn.end_connector, "end")?;
        if !matches!(a.kind, ConnectorKind::Output | ConnectorKind::Inout | ConnectorKind::CalculatedParameter) {
            return Err(ctx.err(
                Some(*node),
                format!(
                    "connection {conn}: the start connector is of kind {}; expected output",
                    a.kind.fmi_causality()
                ),
            ));
        }
        if !matches!(b.kind, ConnectorKind::Input | ConnectorKind::Inout) {
            return Err(ctx.err(
                Some(*node),
                format!("connection {conn}: the end connector is of kind {}; expected input", b.kind.fmi_causality()),
            ));
        }
        if let (Some(ta), Some(tb)) = (a.ty, b.ty) {
            if ta != tb {
                return Err(ctx.err(Some(*node), format!("connection {conn}: type mismatch, {ta} → {tb}")));
            }
        }
        if !driven.insert((conn.end_element.clone(), conn.end_connector.clone())) {
            return Err(ctx.err(
                Some(*node),
                format!(
                    "connection {conn}: input {}.{} is already driven by another connection",
                    conn.end_element, conn.end_connector
                ),
            ));
        }
    }
    Ok(())
}

fn parse_component(ctx: &Ctx, e: Node) -> Result<Component, SspError> {
    let name = ctx.attr(e, "name")?.to_string();
    let source = ctx.attr(e, "source")?.to_string();
    if let Some(t) = e.attribute("type") {
        if t != "application/x-fmu-sharedlibrary" {
            return Err(ctx.err(
                Some(e),
                format!("component `{name}` has type {t:?}; only application/x-fmu-sharedlibrary (FMUs) is supported"),
            ));
        }
    }
    if let Some(i) = e.attribute("implementation") {
        if !matches!(i, "any" | "CoSimulation") {
            return Err(ctx.err(
                Some(e),
                format!("component `{name}` asks for implementation {i:?}; this master runs CoSimulation"),
            ));
        }
    }
    let mut connectors: Vec<Connector> = Vec::new();
    let mut parameters = Vec::new();
    for c in elements(e) {
        if is(&c, NS_SSD, "Connectors") {
            for k in elements(c) {
                if !is(&k, NS_SSD, "Connector") {
                    return Err(ctx.err(Some(k), format!("unexpected element <{}> in ssd:Connectors", qname(k))));
                }
                let cname = ctx.attr(k, "name")?.to_string();
                let kind_s = ctx.attr(k, "kind")?;
                let kind = ConnectorKind::parse(kind_s).ok_or_else(|| {
                    ctx.err(Some(k), format!("connector `{name}.{cname}`: kind = {kind_s:?}; allowed: input, output, parameter, calculatedParameter, inout"))
                })?;
                let mut ty = None;
                for t in elements(k) {
                    if t.tag_name().namespace() == Some(NS_SSC) {
                        if let Some(st) = ScalarType::parse(t.tag_name().name()) {
                            if ty.is_some() {
                                return Err(ctx.err(Some(t), format!("connector `{name}.{cname}` has two types")));
                            }
                            ty = Some(st);
                            continue;
                        }
                    }
                    if !is_annotation(&t) && !is(&t, NS_SSD, "ConnectorGeometry") {
                        return Err(ctx
                            .err(Some(t), format!("unexpected element <{}> in connector `{name}.{cname}`", qname(t))));
                    }
                }
                if connectors.iter().any(|x| x.name == cname) {
                    return Err(ctx.err(Some(k), format!("component `{name}` declares connector `{cname}` twice")));
                }
                connectors.push(Connector { name: cname, kind, ty });
            }
        } else if is(&c, NS_SSD, "ParameterBindings") {
            for b in elements(c) {
                if !is(&b, NS_SSD, "ParameterBinding") {
                    return Err(ctx.err(Some(b), format!("unexpected element <{}> in ssd:ParameterBindings", qname(b))));
                }
                parse_binding(ctx, b, &name, &mut parameters)?;
            }
        } else if is_annotation(&c) || is(&c, NS_SSD, "ElementGeometry") {
        } else {
            return Err(ctx.err(Some(c), format!("unexpected element <{}> in component `{name}`", qname(c))));
        }
    }
    Ok(Component { name, source, connectors, parameters })
}

fn parse_binding(ctx: &Ctx, b: Node, comp: &str, out: &mut Vec<(String, ParamValue)>) -> Result<(), SspError> {
    if b.attribute("prefix").is_some_and(|p| !p.is_empty()) {
        return Err(ctx.err(Some(b), format!("component `{comp}`: ParameterBinding prefixes are not supported")));
    }
    if elements(b).any(|x| is(&x, NS_SSD, "ParameterMapping")) {
        return Err(ctx.err(Some(b), format!("component `{comp}`: parameter mappings are not supported")));
    }
    let inline: Vec<Node> = elements(b).filter(|x| is(x, NS_SSD, "ParameterValues")).collect();
    match (b.attribute("source"), inline.as_slice()) {
        (Some(_), [_, ..]) => {
            Err(ctx.err(Some(b), format!("component `{comp}`: a ParameterBinding has both a source and inline values")))
        }
        (Some(src), []) => {
            let path = match ctx.base_dir {
                Some(dir) => resolve_source(dir, src).map_err(|m| ctx.err(Some(b), m))?,
                None => {
                    return Err(ctx.err(
                        Some(b),
                        format!("component `{comp}`: parameter source {src:?} cannot be resolved (no folder)"),
                    ))
                }
            };
            let text = std::fs::read_to_string(&path).map_err(|e| {
                ctx.err(Some(b), format!("component `{comp}`: cannot read parameter file {}: {e}", path.display()))
            })?;
            let doc = Document::parse(&text).map_err(|e| SspError {
                file: path.display().to_string(),
                line: Some(e.pos().row),
                message: format!("not well-formed XML: {e}"),
            })?;
            let file = path.display().to_string();
            let sub = Ctx { file: &file, doc: &doc, base_dir: None };
            let root = doc.root_element();
            if !is(&root, NS_SSV, "ParameterSet") {
                return Err(sub.err(
                    Some(root),
                    format!("the root element is <{}>; expected ssv:ParameterSet in {NS_SSV}", qname(root)),
                ));
            }
            parse_parameter_set(&sub, root, comp, out)
        }
        (None, [pv]) => {
            for s in elements(*pv) {
                if !is(&s, NS_SSV, "ParameterSet") {
                    return Err(ctx.err(Some(s), format!("unexpected element <{}> in ssd:ParameterValues", qname(s))));
                }
                parse_parameter_set(ctx, s, comp, out)?;
            }
            Ok(())
        }
        (None, []) => Err(ctx.err(
            Some(b),
            format!("component `{comp}`: a ParameterBinding with neither a source nor ssd:ParameterValues"),
        )),
        (None, _) => {
            Err(ctx.err(Some(b), format!("component `{comp}`: a ParameterBinding with two ssd:ParameterValues")))
        }
    }
}

fn parse_parameter_set(ctx: &Ctx, set: Node, comp: &str, out: &mut Vec<(String, ParamValue)>) -> Result<(), SspError> {
    ctx.attr(set, "version")?;
    ctx.attr(set, "name")?;
    for ps in elements(set) {
        if is(&ps, NS_SSV, "Parameters") {
            for p in elements(ps) {
                if !is(&p, NS_SSV, "Parameter") {
                    return Err(ctx.err(Some(p), format!("unexpected element <{}> in ssv:Parameters", qname(p))));
                }
                let pname = ctx.attr(p, "name")?.to_string();
                let vals: Vec<Node> = elements(p)
                    .filter(|x| x.tag_name().namespace() == Some(NS_SSV) && x.tag_name().name() != "Unit")
                    .collect();
                let [v] = vals.as_slice() else {
                    return Err(ctx.err(Some(p), format!("parameter `{comp}.{pname}` needs exactly one value element (ssv:Real, ssv:Integer, ssv:Boolean or ssv:String)")));
                };
                let raw = ctx.attr(*v, "value")?;
                let bad =
                    |ty: &str| ctx.err(Some(*v), format!("parameter `{comp}.{pname}`: {raw:?} is not a valid {ty}"));
                let value = match v.tag_name().name() {
                    "Real" => ParamValue::Real(raw.trim().parse().map_err(|_| bad("Real"))?),
                    "Integer" => ParamValue::Integer(raw.trim().parse().map_err(|_| bad("Integer"))?),
                    "Boolean" => ParamValue::Boolean(match raw.trim() {
                        "true" | "1" => true,
                        "false" | "0" => false,
                        _ => return Err(bad("Boolean (true, false, 1, 0)")),
                    }),
                    "String" => ParamValue::String(raw.to_string()),
                    other => {
                        return Err(ctx.err(
                            Some(*v),
                            format!("parameter `{comp}.{pname}`: value type ssv:{other} is not supported"),
                        ));
                    }
                };
                out.push((pname, value));
            }
        } else if !is_annotation(&ps) && !is(&ps, NS_SSV, "Units") && !is(&ps, NS_SSV, "Enumerations") {
            return Err(ctx.err(Some(ps), format!("unexpected element <{}> in ssv:ParameterSet", qname(ps))));
        }
    }
    Ok(())
}

/// Resolves a `source` URI reference against a folder: a relative reference (`a/b.fmu`,
/// `../x.fmu`, percent-encoded) or a `file:` URI.
pub fn resolve_source(base_dir: &Path, source: &str) -> Result<PathBuf, String> {
    // the folder of a bare file name (`my_system.ssd`) is the current folder
    let base_dir = if base_dir.as_os_str().is_empty() { Path::new(".") } else { base_dir };
    let base_abs = std::path::absolute(base_dir).map_err(|e| format!("cannot resolve {}: {e}", base_dir.display()))?;
    let base = url::Url::from_directory_path(&base_abs)
        .map_err(|_| format!("cannot express {} as a file URI", base_abs.display()))?;
    let u = base.join(source).map_err(|e| format!("source {source:?} is not a valid URI reference: {e}"))?;
    if u.scheme() != "file" {
        return Err(format!("source {source:?} is not a file (scheme {}:)", u.scheme()));
    }
    u.to_file_path().map_err(|_| format!("source {source:?} does not name a local file"))
}

/// Where an SSD came from: how its component sources are resolved.
#[derive(Clone, Debug)]
pub enum Origin {
    /// A file on disk: sources relative to its folder.
    File(PathBuf),
    /// An `.ssp` archive unpacked into a temporary folder: sources relative to its root.
    Archive { archive: PathBuf, dir: std::sync::Arc<tempfile::TempDir> },
    /// A system compiled into a tool (see [`parse_embedded`]).
    Embedded(Embedded),
}

/// A system description compiled into a tool: how the reports name it and where its component
/// sources are resolved.
#[derive(Clone, Debug)]
pub struct Embedded {
    /// How reports name the system, e.g. `embedded default (systems/x.ssd)`.
    pub label: String,
    /// The path the SSD is taken to have: its sources are resolved relative to its folder.
    /// `Err` says why the tool could not place it (the message of a component's error).
    pub treated_as: Result<PathBuf, String>,
    /// Appended to the error of an FMU file that does not exist (how to make it).
    pub missing_fmu_hint: String,
}

/// An SSD and where it came from.
#[derive(Clone, Debug)]
pub struct LoadedSsd {
    pub ssd: Ssd,
    pub origin: Origin,
}

/// Reads an `.ssd` file, or an `.ssp` archive (unpacked; its `SystemStructure.ssd` is read).
pub fn load(path: &Path) -> Result<LoadedSsd, SspError> {
    let file = path.display().to_string();
    let e = |m: String| SspError { file: file.clone(), line: None, message: m };
    if !path.exists() {
        return Err(e("no such file".into()));
    }
    let is_archive = path.extension().is_some_and(|x| x.eq_ignore_ascii_case("ssp"));
    if is_archive {
        let f = std::fs::File::open(path).map_err(|x| e(format!("cannot open: {x}")))?;
        let mut zip = zip::ZipArchive::new(f).map_err(|x| e(format!("not a zip archive: {x}")))?;
        let dir = tempfile::Builder::new()
            .prefix("cosim-ssp-")
            .tempdir()
            .map_err(|x| e(format!("cannot make a temporary folder: {x}")))?;
        zip.extract(dir.path()).map_err(|x| e(format!("cannot unpack: {x}")))?;
        let ssd_path = dir.path().join(SSP_ROOT_SSD);
        let text = std::fs::read_to_string(&ssd_path)
            .map_err(|_| e(format!("the archive has no {SSP_ROOT_SSD} at its root")))?;
        let ssd = parse_ssd(&text, &format!("{file}!/{SSP_ROOT_SSD}"), Some(dir.path()))?;
        Ok(LoadedSsd { ssd, origin: Origin::Archive { archive: path.to_path_buf(), dir: std::sync::Arc::new(dir) } })
    } else {
        let text = std::fs::read_to_string(path).map_err(|x| e(format!("cannot read: {x}")))?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let ssd = parse_ssd(&text, &file, Some(&dir))?;
        Ok(LoadedSsd { ssd, origin: Origin::File(path.to_path_buf()) })
    }
}

/// A system description compiled into a tool: `text` is parsed as the file `file` (for
/// messages), its sources resolved as `embedded` says.
pub fn parse_embedded(text: &str, file: &str, embedded: Embedded) -> Result<LoadedSsd, SspError> {
    let ssd = parse_ssd(text, file, None)?;
    Ok(LoadedSsd { ssd, origin: Origin::Embedded(embedded) })
}

/// Parameter values of a component, the last of each name.
pub fn parameter_map(c: &Component) -> BTreeMap<String, ParamValue> {
    c.parameters.iter().cloned().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wrap(system: &str) -> String {
        format!(
            r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="t"
  xmlns:ssc="{NS_SSC}" xmlns:ssd="{NS_SSD}" xmlns:ssv="{NS_SSV}">
  <ssd:System name="s">
{system}
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="12.5"/>
</ssd:SystemStructureDescription>"#
        )
    }

    const TWO: &str = r#"
    <ssd:Elements>
      <ssd:Component name="a" source="a.fmu" type="application/x-fmu-sharedlibrary">
        <ssd:Connectors>
          <ssd:Connector name="y[1]" kind="output"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="n" kind="output"><ssc:Integer/></ssd:Connector>
          <ssd:Connector name="u" kind="input"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
        <ssd:ParameterBindings>
          <ssd:ParameterBinding>
            <ssd:ParameterValues>
              <ssv:ParameterSet version="1.0" name="p">
                <ssv:Parameters>
                  <ssv:Parameter name="k"><ssv:Real value="2.5"/></ssv:Parameter>
                  <ssv:Parameter name="seed"><ssv:Integer value="7"/></ssv:Parameter>
                  <ssv:Parameter name="on"><ssv:Boolean value="true"/></ssv:Parameter>
                </ssv:Parameters>
              </ssv:ParameterSet>
            </ssd:ParameterValues>
          </ssd:ParameterBinding>
        </ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="b" source="sub/b%20x.fmu">
        <ssd:Connectors>
          <ssd:Connector name="u[1]" kind="input"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="n" kind="input"/>
          <ssd:Connector name="y" kind="output"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="a" startConnector="y[1]" endElement="b" endConnector="u[1]"/>
      <ssd:Connection startElement="a" startConnector="n" endElement="b" endConnector="n"/>
      <ssd:Connection startElement="b" startConnector="y" endElement="a" endConnector="u"/>
    </ssd:Connections>"#;

    #[test]
    fn parses_components_connections_parameters() {
        let ssd = parse_ssd(&wrap(TWO), "t.ssd", None).unwrap();
        assert_eq!(ssd.name, "t");
        assert_eq!(ssd.system_name, "s");
        assert_eq!(ssd.stop_time_s, Some(12.5));
        assert_eq!(ssd.components.len(), 2);
        let a = &ssd.components[0];
        assert_eq!(
            a.connectors[0],
            Connector { name: "y[1]".into(), kind: ConnectorKind::Output, ty: Some(ScalarType::Real) }
        );
        assert_eq!(
            a.parameters,
            vec![
                ("k".into(), ParamValue::Real(2.5)),
                ("seed".into(), ParamValue::Integer(7)),
                ("on".into(), ParamValue::Boolean(true))
            ]
        );
        assert_eq!(ssd.components[1].connectors[1].ty, None);
        assert_eq!(ssd.connections.len(), 3);
        assert_eq!(ssd.connections[2].to_string(), "b.y → a.u");
    }

    #[test]
    fn resolves_sources() {
        let p = resolve_source(Path::new("/x/y"), "sub/b%20x.fmu").unwrap();
        assert_eq!(p, PathBuf::from("/x/y/sub/b x.fmu"));
        assert_eq!(
            resolve_source(Path::new("/x/y"), "../../target/fmu/p.fmu").unwrap(),
            PathBuf::from("/target/fmu/p.fmu")
        );
        assert_eq!(resolve_source(Path::new("/x/y"), "file:///abs/p.fmu").unwrap(), PathBuf::from("/abs/p.fmu"));
        assert!(resolve_source(Path::new("/x"), "http://example.org/p.fmu").is_err());
        // the folder of a bare file name, `my_system.ssd`, is "": the current folder (it was
        // refused with "cannot resolve : cannot make an empty path absolute")
        let cwd = std::env::current_dir().unwrap();
        assert_eq!(resolve_source(Path::new(""), "u/p.fmu").unwrap(), cwd.join("u").join("p.fmu"));
        let bare = Path::new("my_system.ssd").parent().unwrap();
        assert_eq!(resolve_source(bare, "p.fmu").unwrap(), cwd.join("p.fmu"));
    }

    /// Each refused SSD, with the phrase its message must contain.
    #[test]
    fn bad_ssds_are_refused_with_a_reason() {
        let cases: Vec<(String, &str)> = vec![
            ("<not xml".to_string(), "not well-formed XML"),
            (
                r#"<SystemStructureDescription version="1.0" name="x"/>"#.to_string(),
                "expected ssd:SystemStructureDescription",
            ),
            (wrap(TWO).replace(r#"version="1.0" name="t""#, r#"name="t""#), "no `version` attribute"),
            (wrap(TWO).replace(r#"version="1.0" name="t""#, r#"version="9" name="t""#), "version = \"9\""),
            (
                wrap(TWO).replace(r#"<ssd:Component name="b""#, r#"<ssd:Component name="a""#),
                "two components are named `a`",
            ),
            (wrap(TWO).replace(r#"source="a.fmu" "#, ""), "no `source` attribute"),
            (
                wrap(TWO).replace(r#"endElement="b" endConnector="u[1]""#, r#"endElement="c" endConnector="u[1]""#),
                "no component named `c`",
            ),
            (wrap(TWO).replace(r#"startConnector="y[1]""#, r#"startConnector="y[9]""#), "declares no connector `y[9]`"),
            (
                wrap(TWO).replace(
                    r#"startElement="b" startConnector="y" endElement="a" endConnector="u""#,
                    r#"startElement="a" startConnector="u" endElement="b" endConnector="y""#,
                ),
                "expected output",
            ),
            (
                wrap(TWO).replace(
                    r#"<ssd:Connector name="u[1]" kind="input"><ssc:Real/>"#,
                    r#"<ssd:Connector name="u[1]" kind="input"><ssc:Boolean/>"#,
                ),
                "type mismatch, Real → Boolean",
            ),
            (wrap(TWO).replace(r#"kind="output"><ssc:Integer/>"#, r#"kind="out"><ssc:Integer/>"#), "kind = \"out\""),
            (
                wrap(TWO).replace(r#"<ssv:Real value="2.5"/>"#, r#"<ssv:Real value="fast"/>"#),
                "\"fast\" is not a valid Real",
            ),
            (wrap(TWO).replace(r#"<ssv:Real value="2.5"/>"#, ""), "exactly one value element"),
            (
                wrap(TWO).replace(r#"type="application/x-fmu-sharedlibrary""#, r#"type="application/x-ssp-package""#),
                "only application/x-fmu-sharedlibrary",
            ),
            (
                wrap(TWO).replace(
                    r#"startElement="a" startConnector="n" endElement="b" endConnector="n""#,
                    r#"startElement="a" startConnector="y[1]" endElement="b" endConnector="u[1]""#,
                ),
                "already driven",
            ),
            (wrap(TWO).replace(r#"startElement="a" "#, ""), "system's own connectors"),
            (wrap("<ssd:Elements/>"), "no components"),
            (wrap(&TWO.replace("<ssd:Elements>", r#"<ssd:Elements><ssd:System name="inner"/>"#)), "nested ssd:System"),
            (wrap(TWO).replace("<ssd:System name=\"s\">", "<ssd:System>"), "<ssd:System> has no `name` attribute"),
            (
                wrap(TWO).replace("<ssd:ParameterValues>", "<ssd:ParameterMapping/><ssd:ParameterValues>"),
                "parameter mappings",
            ),
        ];
        for (xml, phrase) in cases {
            let e = parse_ssd(&xml, "bad.ssd", None).expect_err(phrase);
            let m = e.to_string();
            assert!(m.contains(phrase), "expected {phrase:?} in: {m}");
            assert!(m.starts_with("invalid SSP bad.ssd"), "{m}");
        }
    }

    #[test]
    fn error_lines_point_at_the_element() {
        let xml = wrap(TWO).replace(r#"startConnector="y[1]""#, r#"startConnector="y[9]""#);
        let e = parse_ssd(&xml, "bad.ssd", None).unwrap_err();
        let line = xml.lines().position(|l| l.contains("y[9]")).unwrap() as u32 + 1;
        assert_eq!(e.line, Some(line));
    }

    #[test]
    fn ssv_files_and_ssp_archives() {
        let dir = tempfile::tempdir().unwrap();
        let ssv = format!(
            r#"<ssv:ParameterSet xmlns:ssv="{NS_SSV}" version="1.0" name="ext"><ssv:Parameters>
               <ssv:Parameter name="k"><ssv:Real value="9"/></ssv:Parameter></ssv:Parameters></ssv:ParameterSet>"#
        );
        std::fs::write(dir.path().join("p.ssv"), ssv).unwrap();
        let xml = wrap(TWO).replacen(
            "<ssd:ParameterBinding>",
            r#"<ssd:ParameterBinding source="p.ssv"/><ssd:ParameterBinding>"#,
            1,
        );
        let ssd_path = dir.path().join("sys.ssd");
        std::fs::write(&ssd_path, &xml).unwrap();
        let l = load(&ssd_path).unwrap();
        assert_eq!(l.ssd.components[0].parameters[0], ("k".to_string(), ParamValue::Real(9.0)));
        assert_eq!(parameter_map(&l.ssd.components[0])["k"], ParamValue::Real(2.5), "the later value wins");

        // an .ssp archive with SystemStructure.ssd at its root
        let ssp = dir.path().join("sys.ssp");
        {
            let f = std::fs::File::create(&ssp).unwrap();
            let mut z = zip::ZipWriter::new(f);
            let o = zip::write::SimpleFileOptions::default();
            z.start_file(SSP_ROOT_SSD, o).unwrap();
            std::io::Write::write_all(&mut z, wrap(TWO).as_bytes()).unwrap();
            z.finish().unwrap();
        }
        let l = load(&ssp).unwrap();
        assert_eq!(l.ssd.components.len(), 2);
        assert!(matches!(l.origin, Origin::Archive { .. }));

        // an archive without the root SSD, and a file that is no archive
        let bad = dir.path().join("bad.ssp");
        {
            let f = std::fs::File::create(&bad).unwrap();
            let mut z = zip::ZipWriter::new(f);
            z.start_file("other.ssd", zip::write::SimpleFileOptions::default()).unwrap();
            z.finish().unwrap();
        }
        assert!(load(&bad).unwrap_err().to_string().contains("has no SystemStructure.ssd"));
        std::fs::write(dir.path().join("junk.ssp"), "junk").unwrap();
        assert!(load(&dir.path().join("junk.ssp")).unwrap_err().to_string().contains("not a zip archive"));
        assert!(load(&dir.path().join("missing.ssd")).unwrap_err().to_string().contains("no such file"));
    }
}
