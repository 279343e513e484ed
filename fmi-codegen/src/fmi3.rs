//! The FMI 3.0 model description of a model whose description has scalars only, generated
//! from its one `modelDescription.xml` (FMI 2.0), so a model without arrays has both FMUs
//! from one source.
//!
//! - the identity (`modelName`, `description`, author, version, license, tool) carries over;
//!   `instantiationToken` is given by the caller;
//! - `<CoSimulation>`, `<ModelExchange>`: the same capabilities under their FMI 3.0 names
//!   (`canGetAndSetFMUState`, `providesDirectionalDerivatives`, ...), with what the FMI 3.0
//!   front end of `fmi-export` does not provide declared false (Event Mode in Co-Simulation,
//!   intermediate update, early return, adjoint and per-element dependencies);
//! - `UnitDefinitions`, `LogCategories` and `DefaultExperiment` verbatim (the same syntax in
//!   both versions; a unit `s` for `time` is added if missing);
//! - every `ScalarVariable` becomes its type element (Real → Float64, Integer → Int32,
//!   Boolean → Boolean) with the same name, value reference and attributes; FMI 3.0 requires
//!   one independent variable, so `time` is added with the value reference [`time_vr`];
//! - `ModelStructure`: outputs, derivatives and initial unknowns by value reference
//!   (`Output`, `ContinuousStateDerivative`, `InitialUnknown`), the event indicators none
//!   (a scalar model declares them as variables of their own).

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;
use std::fmt::Write as _;

/// The attributes of `e` as written (unescaped).
fn attributes(e: &BytesStart) -> Vec<(String, String)> {
    e.attributes()
        .map(|a| {
            let a = a.expect("a well-formed attribute");
            let key = String::from_utf8(a.key.as_ref().to_vec()).expect("an UTF-8 attribute name");
            (key, a.unescape_value().expect("an escaped attribute value").into_owned())
        })
        .collect()
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn get<'a>(attrs: &'a [(String, String)], key: &str) -> Option<&'a str> {
    attrs.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
}

/// The text of the first element `tag` of `text` (with its children), verbatim.
fn raw<'a>(text: &'a str, tag: &str) -> Option<&'a str> {
    let start = text.find(&format!("<{tag}"))?;
    let rest = &text[start..];
    let end = match (rest.find(&format!("</{tag}>")), rest.find("/>"), rest.find('>')) {
        (Some(close), _, _) => close + tag.len() + 3,
        (None, Some(empty), _) => empty + 2,
        _ => return None,
    };
    Some(&rest[..end])
}

/// One variable of the FMI 2.0 description.
struct Scalar {
    attrs: Vec<(String, String)>,
    kind: String,
    type_attrs: Vec<(String, String)>,
}

/// What the converter reads of the FMI 2.0 description.
#[derive(Default)]
struct Fmi2 {
    root: Vec<(String, String)>,
    co_simulation: Option<Vec<(String, String)>>,
    model_exchange: Option<Vec<(String, String)>>,
    variables: Vec<Scalar>,
    /// `ModelStructure`: (section, index, dependencies as indices).
    unknowns: Vec<(String, usize, Option<Vec<usize>>)>,
}

fn parse(text: &str) -> Fmi2 {
    let mut reader = Reader::from_str(text);
    let mut d = Fmi2::default();
    let mut section = String::new();
    let mut current: Option<Scalar> = None;
    loop {
        match reader.read_event().unwrap_or_else(|e| panic!("{e}")) {
            Event::Start(e) | Event::Empty(e) => match e.name().as_ref() {
                b"fmiModelDescription" => d.root = attributes(&e),
                b"CoSimulation" => d.co_simulation = Some(attributes(&e)),
                b"ModelExchange" => d.model_exchange = Some(attributes(&e)),
                b"ScalarVariable" => {
                    current = Some(Scalar {
                        attrs: attributes(&e),
                        kind: String::new(),
                        type_attrs: vec![],
                    })
                }
                kind @ (b"Real" | b"Integer" | b"Boolean") => {
                    let v = current.as_mut().expect("a type element inside a ScalarVariable");
                    v.kind = String::from_utf8(kind.to_vec()).unwrap();
                    v.type_attrs = attributes(&e);
                }
                s @ (b"Outputs" | b"Derivatives" | b"InitialUnknowns") => {
                    section = String::from_utf8(s.to_vec()).unwrap()
                }
                b"Unknown" => {
                    let a = attributes(&e);
                    let index = get(&a, "index").expect("index").parse().expect("an index");
                    let deps = get(&a, "dependencies").map(|s| {
                        s.split_whitespace().map(|i| i.parse().expect("an index")).collect()
                    });
                    d.unknowns.push((section.clone(), index, deps));
                }
                b"String" | b"Enumeration" => panic!("only Real, Integer, Boolean variables"),
                _ => {}
            },
            Event::End(e) if e.name().as_ref() == b"ScalarVariable" => {
                d.variables.push(current.take().expect("balanced ScalarVariable"));
            }
            Event::Eof => break,
            _ => {}
        }
    }
    d
}

/// The value reference of `time` in the generated description: one above the largest.
pub fn time_vr(fmi2: &str) -> u32 {
    let d = parse(fmi2);
    let vr = |v: &Scalar| get(&v.attrs, "valueReference").expect("valueReference").parse::<u32>();
    d.variables
        .iter()
        .map(|v| vr(v).expect("an unsigned value reference"))
        .max()
        .map_or(0, |m| m + 1)
}

/// Writes ` key="value"` for each present attribute.
fn write_attrs(x: &mut String, attrs: &[(String, String)], keys: &[&str]) {
    for key in keys {
        if let Some(value) = get(attrs, key) {
            write!(x, " {key}=\"{}\"", escape(value)).unwrap();
        }
    }
}

/// The capabilities of an interface element under their FMI 3.0 names.
fn interface(x: &mut String, tag: &str, a: &[(String, String)]) {
    let flag = |key: &str| get(a, key).unwrap_or("false").to_string();
    write!(x, "  <{tag}\n    modelIdentifier=\"{}\"", get(a, "modelIdentifier").unwrap()).unwrap();
    let mut attr = |k: &str, v: String| write!(x, "\n    {k}=\"{v}\"").unwrap();
    attr("needsExecutionTool", flag("needsExecutionTool"));
    attr("canBeInstantiatedOnlyOncePerProcess", flag("canBeInstantiatedOnlyOncePerProcess"));
    attr("canGetAndSetFMUState", flag("canGetAndSetFMUstate"));
    attr("canSerializeFMUState", flag("canSerializeFMUstate"));
    attr("providesDirectionalDerivatives", flag("providesDirectionalDerivative"));
    attr("providesAdjointDerivatives", "false".into());
    attr("providesPerElementDependencies", "false".into());
    if tag == "CoSimulation" {
        let variable = flag("canHandleVariableCommunicationStepSize");
        attr("canHandleVariableCommunicationStepSize", variable);
        attr("maxOutputDerivativeOrder", get(a, "maxOutputDerivativeOrder").unwrap_or("0").into());
        attr("providesIntermediateUpdate", "false".into());
        attr("mightReturnEarlyFromDoStep", "false".into());
        attr("canReturnEarlyAfterIntermediateUpdate", "false".into());
        attr("hasEventMode", "false".into());
    } else {
        let not_needed = flag("completedIntegratorStepNotNeeded") == "true";
        attr("needsCompletedIntegratorStep", (!not_needed).to_string());
    }
    attr("providesEvaluateDiscreteStates", "false".into());
    x.push_str("/>\n\n");
}

/// The FMI 3.0 description of the scalar FMI 2.0 description `fmi2`, with `token` as its
/// `instantiationToken`.
pub fn from_scalars(fmi2: &str, token: &str) -> String {
    let d = parse(fmi2);
    let time = time_vr(fmi2);
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    x.push_str(
        "<!-- Generated by fmi-codegen from the FMI 2.0 modelDescription.xml: do not edit -->\n",
    );
    x.push_str("<fmiModelDescription\n  fmiVersion=\"3.0\"");
    let root = |k: &str| get(&d.root, k).map(escape);
    write!(x, "\n  modelName=\"{}\"", root("modelName").expect("modelName")).unwrap();
    write!(x, "\n  instantiationToken=\"{}\"", escape(token)).unwrap();
    for key in ["description", "author", "version", "license", "generationTool"] {
        if let Some(v) = root(key) {
            write!(x, "\n  {key}=\"{v}\"").unwrap();
        }
    }
    x.push_str("\n  variableNamingConvention=\"flat\">\n\n");
    if let Some(a) = &d.model_exchange {
        interface(&mut x, "ModelExchange", a);
    }
    if let Some(a) = &d.co_simulation {
        interface(&mut x, "CoSimulation", a);
    }
    let units = raw(fmi2, "UnitDefinitions").unwrap_or("<UnitDefinitions>\n  </UnitDefinitions>");
    let units = if units.contains("<Unit name=\"s\">") {
        units.to_string()
    } else {
        units.replacen(
            "<UnitDefinitions>",
            "<UnitDefinitions>\n    <Unit name=\"s\"><BaseUnit s=\"1\"/></Unit>",
            1,
        )
    };
    writeln!(x, "  {units}\n").unwrap();
    for tag in ["LogCategories", "DefaultExperiment"] {
        if let Some(text) = raw(fmi2, tag) {
            writeln!(x, "  {text}\n").unwrap();
        }
    }
    x.push_str("  <ModelVariables>\n");
    writeln!(
        x,
        "    <Float64 name=\"time\" valueReference=\"{time}\" causality=\"independent\" \
         variability=\"continuous\" unit=\"s\" description=\"Simulation time\"/>"
    )
    .unwrap();
    let vr_of = |index: usize| -> &str {
        get(&d.variables[index - 1].attrs, "valueReference").expect("valueReference")
    };
    for v in &d.variables {
        let ty = match v.kind.as_str() {
            "Real" => "Float64",
            "Integer" => "Int32",
            _ => "Boolean",
        };
        write!(x, "    <{ty}").unwrap();
        write_attrs(&mut x, &v.attrs, &["name", "valueReference", "causality", "variability"]);
        write_attrs(&mut x, &v.attrs, &["initial", "description"]);
        write_attrs(&mut x, &v.type_attrs, &["quantity", "unit", "displayUnit", "start"]);
        write_attrs(&mut x, &v.type_attrs, &["min", "max", "nominal"]);
        if let Some(index) = get(&v.type_attrs, "derivative") {
            write!(x, " derivative=\"{}\"", vr_of(index.parse().expect("an index"))).unwrap();
        }
        x.push_str("/>\n");
    }
    x.push_str("  </ModelVariables>\n\n  <ModelStructure>\n");
    for (section, element) in [
        ("Outputs", "Output"),
        ("Derivatives", "ContinuousStateDerivative"),
        ("InitialUnknowns", "InitialUnknown"),
    ] {
        for (_, index, deps) in d.unknowns.iter().filter(|(s, _, _)| s == section) {
            write!(x, "    <{element} valueReference=\"{}\"", vr_of(*index)).unwrap();
            if let Some(deps) = deps {
                let vrs: Vec<&str> = deps.iter().map(|&i| vr_of(i)).collect();
                write!(x, " dependencies=\"{}\"", vrs.join(" ")).unwrap();
            }
            x.push_str("/>\n");
        }
    }
    x.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    x
}
