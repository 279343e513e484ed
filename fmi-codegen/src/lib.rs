//! The build-script side of `fmi-export`: one generator from `modelDescription.xml` for
//! every FMU of the workspace.
//!
//! [`parse`] reads a model description (FMI 2.0: Real, Integer and Boolean variables);
//! [`rust_view`] writes its Rust view, which the FMU's library includes from `$OUT_DIR`:
//! `GUID`, `MODEL_IDENTIFIER`, `LOG_CATEGORIES`, `DEFAULT_TOLERANCE`,
//! `NUMBER_OF_EVENT_INDICATORS`, one `vr::NAME` constant per variable, `VARIABLES` (the
//! table of `fmi_export::model_description::Variable`s with causality, variability, start,
//! min and max) and `CONTINUOUS_STATES` in the order of `ModelStructure/Derivatives`.
//! [`generate`] does both for one file and checks that value references are unique per
//! type, so the binary's tables cannot drift from the interface it declares.

pub mod fmi3;

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;
use std::fmt::Write as _;
use std::path::Path;

/// One `ScalarVariable`, as written in the XML.
#[derive(Default, Clone, Debug)]
pub struct Variable {
    pub name: String,
    pub vr: u32,
    pub causality: String,
    pub variability: String,
    pub kind: String,
    pub start: Option<String>,
    pub min: Option<String>,
    pub max: Option<String>,
    pub nominal: Option<String>,
    /// Index (1-based) of the state this variable is the derivative of.
    pub derivative: Option<usize>,
}

/// What the generator reads of a model description.
#[derive(Default, Debug)]
pub struct Description {
    pub guid: String,
    pub model_identifier: String,
    pub tolerance: Option<String>,
    pub categories: Vec<String>,
    pub variables: Vec<Variable>,
    /// `ModelStructure/Derivatives`: indices of the state derivatives.
    pub derivatives: Vec<usize>,
    /// `numberOfEventIndicators`.
    pub event_indicators: usize,
}

fn attr(e: &BytesStart, key: &str) -> Option<String> {
    e.try_get_attribute(key).unwrap_or_else(|err| panic!("bad attribute {key}: {err}")).map(|a| {
        a.unescape_value().unwrap_or_else(|err| panic!("bad value of {key}: {err}")).into_owned()
    })
}

/// The model description `text` (panics with the problem: this runs in build scripts).
pub fn parse(text: &str) -> Description {
    let mut reader = Reader::from_str(text);
    let mut desc = Description::default();
    let mut current: Option<Variable> = None;
    let mut in_derivatives = false;
    loop {
        let event = reader
            .read_event()
            .unwrap_or_else(|e| panic!("{e} at byte {}", reader.buffer_position()));
        match event {
            Event::Start(e) | Event::Empty(e) => match e.name().as_ref() {
                b"fmiModelDescription" => {
                    desc.guid = attr(&e, "guid").expect("guid missing");
                    desc.event_indicators = attr(&e, "numberOfEventIndicators")
                        .map_or(0, |n| n.parse().expect("numberOfEventIndicators"));
                }
                b"CoSimulation" | b"ModelExchange" => {
                    let id = attr(&e, "modelIdentifier").expect("modelIdentifier");
                    assert!(
                        desc.model_identifier.is_empty() || desc.model_identifier == id,
                        "one binary serves Model Exchange and Co-Simulation: one modelIdentifier"
                    );
                    desc.model_identifier = id;
                }
                b"DefaultExperiment" => desc.tolerance = attr(&e, "tolerance"),
                b"Category" => desc.categories.push(attr(&e, "name").expect("Category name")),
                b"Derivatives" => in_derivatives = true,
                b"Unknown" if in_derivatives => desc
                    .derivatives
                    .push(attr(&e, "index").expect("index").parse().expect("index is an integer")),
                b"ScalarVariable" => {
                    current = Some(Variable {
                        name: attr(&e, "name").expect("variable name"),
                        vr: attr(&e, "valueReference")
                            .expect("valueReference")
                            .parse()
                            .expect("valueReference must be an unsigned integer"),
                        causality: attr(&e, "causality").unwrap_or_else(|| "local".into()),
                        variability: attr(&e, "variability").unwrap_or_else(|| "continuous".into()),
                        ..Variable::default()
                    })
                }
                kind @ (b"Real" | b"Integer" | b"Boolean") => {
                    let v = current.as_mut().expect("type element outside ScalarVariable");
                    v.kind = String::from_utf8(kind.to_vec()).unwrap();
                    v.start = attr(&e, "start");
                    v.min = attr(&e, "min");
                    v.max = attr(&e, "max");
                    v.nominal = attr(&e, "nominal");
                    v.derivative = attr(&e, "derivative").map(|d| d.parse().expect("derivative"));
                }
                b"String" | b"Enumeration" => {
                    panic!("only Real, Integer, Boolean variables are supported")
                }
                _ => {}
            },
            Event::End(e) if e.name().as_ref() == b"ScalarVariable" => {
                desc.variables.push(current.take().expect("unbalanced ScalarVariable"));
            }
            Event::End(e) if e.name().as_ref() == b"Derivatives" => in_derivatives = false,
            Event::Eof => break,
            _ => {}
        }
    }
    desc
}

// ---------------------------------------------------------------- the Rust view

/// The name of the `vr::` constant of the variable `name`: `fibre1.x[3]` ->
/// `FIBRE1_X_3`, `der(phi)` -> `DER_PHI`.
pub fn const_name(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c.to_ascii_uppercase() } else { '_' })
        .collect();
    while s.ends_with('_') {
        s.pop();
    }
    s
}

fn number(value: &Option<String>, kind: &str) -> String {
    match value.as_deref() {
        None => "None".into(),
        Some("true") => "Some(1.0)".into(),
        Some("false") => "Some(0.0)".into(),
        Some(v) => {
            let x: f64 = v.parse().unwrap_or_else(|_| panic!("{kind} value {v:?}"));
            format!("Some({x:?})")
        }
    }
}

fn pascal(s: &str) -> String {
    let mut c = s.chars();
    c.next().map(|f| f.to_ascii_uppercase().to_string() + c.as_str()).unwrap_or_default()
}

/// The Rust view of `desc` (module docs).
pub fn rust_view(desc: &Description) -> String {
    let mut out = String::new();
    let w = &mut out;
    writeln!(w, "/// `guid` of the model description.").unwrap();
    writeln!(w, "pub const GUID: &str = {:?};", desc.guid).unwrap();
    writeln!(w, "/// `modelIdentifier`: the binary's name.").unwrap();
    writeln!(w, "pub const MODEL_IDENTIFIER: &str = {:?};", desc.model_identifier).unwrap();
    writeln!(w, "/// Declared `LogCategories`.").unwrap();
    writeln!(w, "pub const LOG_CATEGORIES: &[&str] = &{:?};", desc.categories).unwrap();
    let tol: f64 = desc.tolerance.as_deref().map_or(1e-4, |t| t.parse().expect("tolerance"));
    writeln!(w, "/// `DefaultExperiment` tolerance, used when the master defines none.").unwrap();
    writeln!(w, "pub const DEFAULT_TOLERANCE: f64 = {tol:?};").unwrap();
    writeln!(w, "/// `numberOfEventIndicators`.").unwrap();
    writeln!(w, "pub const NUMBER_OF_EVENT_INDICATORS: usize = {};", desc.event_indicators)
        .unwrap();
    writeln!(w, "/// Value references, one constant per variable.").unwrap();
    writeln!(w, "pub mod vr {{").unwrap();
    for v in &desc.variables {
        writeln!(w, "    /// `{}`", v.name).unwrap();
        writeln!(w, "    pub const {}: u32 = {};", const_name(&v.name), v.vr).unwrap();
    }
    writeln!(w, "}}").unwrap();
    writeln!(w, "/// All model variables, in the order of the XML.").unwrap();
    writeln!(w, "pub static VARIABLES: &[Variable] = &[").unwrap();
    for v in &desc.variables {
        writeln!(
            w,
            "    Variable {{ name: {:?}, vr: {}, kind: Kind::{}, causality: Causality::{}, \
             variability: Variability::{}, start: {}, min: {}, max: {} }},",
            v.name,
            v.vr,
            v.kind,
            pascal(&v.causality),
            pascal(&v.variability),
            number(&v.start, "start"),
            number(&v.min, "min"),
            number(&v.max, "max"),
        )
        .unwrap();
    }
    writeln!(w, "];").unwrap();
    writeln!(w, "/// The continuous states in the order of `ModelStructure/Derivatives`.").unwrap();
    writeln!(w, "pub static CONTINUOUS_STATES: &[ContinuousState] = &[").unwrap();
    for &d in &desc.derivatives {
        let derivative = &desc.variables[d - 1];
        let state = &desc.variables[derivative.derivative.expect("derivative attribute") - 1];
        let nominal = number(&state.nominal, "nominal");
        writeln!(
            w,
            "    ContinuousState {{ vr: {}, derivative_vr: {}, nominal: {} }},",
            state.vr,
            derivative.vr,
            nominal.strip_prefix("Some(").map_or("1.0", |s| s.trim_end_matches(')'))
        )
        .unwrap();
    }
    writeln!(w, "];").unwrap();
    out
}

/// Panics unless every variable has a type and every value reference is unique per type.
pub fn check(desc: &Description) {
    let mut seen = std::collections::HashSet::new();
    for v in &desc.variables {
        assert!(!v.kind.is_empty(), "variable {} has no type element", v.name);
        assert!(
            seen.insert((v.kind.clone(), v.vr)),
            "value reference {} used twice for {} variables",
            v.vr,
            v.kind
        );
    }
}

/// For a build script: parses and checks the model description `text` and writes its Rust
/// view to `out_dir/model_description.rs`; returns the description.
/// FNV-1a, 64 bit, from `basis`.
fn fnv1a(bytes: &[u8], basis: u64) -> u64 {
    bytes.iter().fold(basis, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3))
}

/// A GUID derived from `key`: 128 bits of FNV-1a (two bases), as a version-8 (custom) UUID.
/// A build derives the GUID of a variant, or the token of another description, from the
/// source's GUID, so a master never mixes one description with another's binary.
pub fn derived_guid(key: &str) -> String {
    let (a, b) = (fnv1a(key.as_bytes(), 0xcbf2_9ce4_8422_2325), fnv1a(key.as_bytes(), 0x8422_2325));
    let x = (u128::from(a) << 64) | u128::from(b);
    let x = (x & !(0xf << 76) | (0x8 << 76)) & !(0x3 << 62) | (0x2 << 62);
    let h = format!("{x:032x}");
    format!("{{{}-{}-{}-{}-{}}}", &h[..8], &h[8..12], &h[12..16], &h[16..20], &h[20..])
}

/// Writes the FMI 3.0 description of the scalar description `text` ([`fmi3::from_scalars`])
/// to `$OUT_DIR/fmi3/modelDescription.xml`, with an instantiation token derived from its GUID,
/// and its Rust view to `$OUT_DIR/arrays.rs`: `INSTANTIATION_TOKEN`, `TIME_VR` and
/// `DESCRIPTION`, the description with arrays beside the table (`fmi_export::table::Arrays`:
/// the table's scalars and `time`, no arrays; the includer provides `VARIABLES` and `Arrays`).
pub fn generate_fmi3(text: &str, out_dir: &Path) {
    let token = derived_guid(&format!("{} FMI 3.0", parse(text).guid));
    let dir = out_dir.join("fmi3");
    std::fs::create_dir_all(&dir).expect("cannot create $OUT_DIR/fmi3");
    std::fs::write(dir.join("modelDescription.xml"), fmi3::from_scalars(text, &token))
        .expect("cannot write the FMI 3.0 description");
    let view = format!(
        "/// `instantiationToken` of the FMI 3.0 model description.\n\
         pub const INSTANTIATION_TOKEN: &str = {token:?};\n\
         /// Value reference of the independent variable `time` (FMI 3.0).\n\
         pub const TIME_VR: u32 = {};\n\
         /// The description with arrays beside the table: its scalars and `time`.\n\
         pub static DESCRIPTION: Arrays<()> = Arrays {{\n    \
         scalars: VARIABLES,\n    time: TIME_VR,\n    dimension: None,\n    variables: &[],\n    \
         elements: &[],\n    states: &[],\n}};\n",
        fmi3::time_vr(text)
    );
    std::fs::write(out_dir.join("arrays.rs"), view).expect("cannot write the view with arrays");
}

pub fn generate(text: &str, out_dir: &Path) -> Description {
    let desc = parse(text);
    check(&desc);
    std::fs::write(out_dir.join("model_description.rs"), rust_view(&desc))
        .expect("cannot write the generated model description");
    desc
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = r#"<fmiModelDescription guid="{g}" numberOfEventIndicators="2">
      <CoSimulation modelIdentifier="M"/><ModelExchange modelIdentifier="M"/>
      <LogCategories><Category name="logEvents"/></LogCategories>
      <DefaultExperiment tolerance="1e-6"/>
      <ModelVariables>
        <ScalarVariable name="x" valueReference="3" causality="local"><Real start="1" nominal="2"/></ScalarVariable>
        <ScalarVariable name="der(x)" valueReference="4"><Real derivative="1"/></ScalarVariable>
        <ScalarVariable name="k.v[2]" valueReference="3" causality="parameter" variability="fixed"><Integer start="5" min="0"/></ScalarVariable>
      </ModelVariables>
      <ModelStructure><Derivatives><Unknown index="2"/></Derivatives></ModelStructure>
    </fmiModelDescription>"#;

    #[test]
    fn the_rust_view_declares_every_variable_and_state() {
        let view = rust_view(&parse(XML));
        for line in [
            "pub const GUID: &str = \"{g}\";",
            "pub const MODEL_IDENTIFIER: &str = \"M\";",
            "pub const LOG_CATEGORIES: &[&str] = &[\"logEvents\"];",
            "pub const DEFAULT_TOLERANCE: f64 = 1e-6;",
            "pub const NUMBER_OF_EVENT_INDICATORS: usize = 2;",
            "pub const K_V_2: u32 = 3;",
            "pub const DER_X: u32 = 4;",
            "ContinuousState { vr: 3, derivative_vr: 4, nominal: 2.0 },",
        ] {
            assert!(view.contains(line), "{line} in\n{view}");
        }
        assert!(view.contains(
            "kind: Kind::Integer, causality: Causality::Parameter, \
             variability: Variability::Fixed, start: Some(5.0), min: Some(0.0), max: None"
        ));
    }

    #[test]
    #[should_panic(expected = "value reference 3 used twice for Real")]
    fn a_value_reference_twice_per_type_is_refused() {
        check(&parse(&XML.replace("valueReference=\"4\"", "valueReference=\"3\"")));
    }
}
