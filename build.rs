//! Generates the Rust view of `modelDescription/modelDescription.xml`.
//!
//! The XML is the one source of the FMU interface. This script reads it with
//! `quick-xml` and writes `$OUT_DIR/model_description.rs`: the GUID, the model
//! identifier, the log categories, the default tolerance, one `vr::NAME`
//! constant per variable and the variable table with causality, variability
//! and start values. The library includes that file, so a variable renamed or
//! removed in the XML fails to compile, and start values exist only in the XML.

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;
use std::fmt::Write as _;
use std::{env, fs, path::PathBuf};

const XML: &str = "modelDescription/modelDescription.xml";

#[derive(Default)]
struct Variable {
    name: String,
    vr: u32,
    causality: String,
    variability: String,
    kind: String,
    start: Option<String>,
    min: Option<String>,
    max: Option<String>,
}

#[derive(Default)]
struct Description {
    guid: String,
    model_identifier: String,
    tolerance: Option<String>,
    categories: Vec<String>,
    variables: Vec<Variable>,
}

fn attr(e: &BytesStart, key: &str) -> Option<String> {
    e.try_get_attribute(key).unwrap_or_else(|err| panic!("{XML}: bad attribute {key}: {err}")).map(
        |a| {
            a.unescape_value()
                .unwrap_or_else(|err| panic!("{XML}: bad value of {key}: {err}"))
                .into_owned()
        },
    )
}

fn parse(text: &str) -> Description {
    let mut reader = Reader::from_str(text);
    let mut desc = Description::default();
    let mut current: Option<Variable> = None;
    loop {
        let event = reader
            .read_event()
            .unwrap_or_else(|e| panic!("{XML}: {e} at byte {}", reader.buffer_position()));
        match event {
            Event::Start(e) | Event::Empty(e) => match e.name().as_ref() {
                b"fmiModelDescription" => desc.guid = attr(&e, "guid").expect("guid missing"),
                b"CoSimulation" => {
                    desc.model_identifier = attr(&e, "modelIdentifier").expect("modelIdentifier")
                }
                b"DefaultExperiment" => desc.tolerance = attr(&e, "tolerance"),
                b"Category" => desc.categories.push(attr(&e, "name").expect("Category name")),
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
                }
                b"String" | b"Enumeration" => {
                    panic!("{XML}: only Real, Integer, Boolean supported")
                }
                _ => {}
            },
            Event::End(e) if e.name().as_ref() == b"ScalarVariable" => {
                desc.variables.push(current.take().expect("unbalanced ScalarVariable"));
            }
            Event::Eof => break,
            _ => {}
        }
    }
    desc
}

/// `fibre1.x[3]` -> `FIBRE1_X_3`.
fn const_name(name: &str) -> String {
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
            let x: f64 = v.parse().unwrap_or_else(|_| panic!("{XML}: {kind} value {v:?}"));
            format!("Some({x:?})")
        }
    }
}

fn pascal(s: &str) -> String {
    let mut c = s.chars();
    c.next().map(|f| f.to_ascii_uppercase().to_string() + c.as_str()).unwrap_or_default()
}

fn generate(desc: &Description) -> String {
    let mut out = String::new();
    let w = &mut out;
    writeln!(w, "/// `guid` of the model description.").unwrap();
    writeln!(w, "pub const GUID: &str = {:?};", desc.guid).unwrap();
    writeln!(w, "/// `modelIdentifier`: the binary's name.").unwrap();
    writeln!(w, "pub const MODEL_IDENTIFIER: &str = {:?};", desc.model_identifier).unwrap();
    writeln!(w, "/// Declared `LogCategories`.").unwrap();
    writeln!(w, "pub const LOG_CATEGORIES: &[&str] = &{:?};", desc.categories).unwrap();
    let tol: f64 = desc.tolerance.as_deref().expect("DefaultExperiment tolerance").parse().unwrap();
    writeln!(w, "/// `DefaultExperiment` tolerance, used when the master defines none.").unwrap();
    writeln!(w, "pub const DEFAULT_TOLERANCE: f64 = {tol:?};").unwrap();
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
    out
}

fn check(desc: &Description) {
    let mut seen = std::collections::HashSet::new();
    for v in &desc.variables {
        assert!(!v.kind.is_empty(), "{XML}: variable {} has no type element", v.name);
        assert!(
            seen.insert((v.kind.clone(), v.vr)),
            "{XML}: value reference {} used twice for {} variables",
            v.vr,
            v.kind
        );
    }
}

fn main() {
    println!("cargo:rerun-if-changed={XML}");
    println!("cargo:rerun-if-changed=build.rs");
    let text = fs::read_to_string(XML).unwrap_or_else(|e| panic!("cannot read {XML}: {e}"));
    let desc = parse(&text);
    check(&desc);
    let out = PathBuf::from(env::var_os("OUT_DIR").unwrap()).join("model_description.rs");
    fs::write(out, generate(&desc)).expect("cannot write generated model description");
}
