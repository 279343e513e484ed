//! The FMI 3.0 model description: the source's variables as they are, arrays with a
//! `<Dimension>` referring to the structural parameter `n_masses` (never kept by hand).
//!
//! [`write`] writes `$OUT_DIR/fmi3/modelDescription.xml` and its Rust view
//! `$OUT_DIR/arrays.rs` (the description with arrays beside the variable table:
//! `fmi_export::table::Arrays`, its variables beyond the table's scalars, the
//! instantiation token):
//!
//! - every scalar of the source ([`crate::interface`]) keeps its name, value reference,
//!   attributes and description (Real → Float64, Integer → Int32, Boolean → Boolean; FMI 2.0
//!   function names in FMI 3.0 terms), unless the source says what FMI 3.0 declares instead
//!   (`n_masses`: the `UInt64` structural parameter); the scalars `only="fmi3"` (`time`, the
//!   event indicators `fibre<f>.elongation_D`) are declared here only;
//! - every array of the source is one `Float64` array of dimension `n_masses`;
//! - the ModelStructure: the FMI 2.0 unknowns of the source's own `n_masses`, with indices
//!   turned into value references and the flattened elements into their arrays
//!   ([`Origin`]), united (an array depends on what any element of it depends on);
//!   continuous states in the order of the FMI 2.0 derivatives, grouped per array
//!   (`ContinuousStateDerivative`), then the event indicators (the variables of quantity
//!   `elongation`);
//! - `instantiationToken`: derived from the FMI 2.0 GUID, so a 2.0 description never matches a
//!   3.0 instantiation.

use crate::fmi2::{Structure, Unknown};
use crate::interface::{xml_escape, Entry, Flat, Origin, Source, MASS_STATES};
use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::{fs, path::Path};

/// A variable of the FMI 3.0 description.
#[derive(Clone, Debug)]
struct Variable3 {
    name: String,
    vr: u32,
    /// `Float64`, `Int32`, `UInt64`, `Boolean`.
    kind: String,
    causality: String,
    variability: String,
    initial: Option<String>,
    description: String,
    /// Type attributes (`unit`, `start`, `derivative` as a value reference, ...).
    attributes: Vec<(String, String)>,
    /// Sized by `n_masses`.
    array: bool,
}

impl Variable3 {
    fn xml(&self, n_masses_vr: u32) -> String {
        let mut s = format!(
            "    <{} name=\"{}\" valueReference=\"{}\" causality=\"{}\" variability=\"{}\"",
            self.kind,
            xml_escape(&self.name),
            self.vr,
            self.causality,
            self.variability
        );
        if let Some(initial) = &self.initial {
            write!(s, " initial=\"{initial}\"").unwrap();
        }
        for (k, v) in &self.attributes {
            write!(s, " {k}=\"{}\"", xml_escape(v)).unwrap();
        }
        write!(s, "\n      description=\"{}\"", xml_escape(&self.description)).unwrap();
        if self.array {
            write!(
                s,
                ">\n      <Dimension valueReference=\"{n_masses_vr}\"/>\n    </{}>",
                self.kind
            )
            .unwrap();
        } else {
            s.push_str("/>");
        }
        s
    }
}

/// FMI 2.0 function names in descriptions, in FMI 3.0 terms.
fn fmi3_terms(text: &str) -> String {
    text.replace("fmi2SetupExperiment", "fmi3EnterInitializationMode")
        .replace("fmi2Discard", "fmi3Discard")
        .replace("fmi2SetDebugLogging", "fmi3SetDebugLogging")
        .replace("fmi2", "fmi3")
}

/// The value reference of the variable named `name` in the source.
fn vr_of(source: &Source, name: &str) -> u32 {
    source
        .entries
        .iter()
        .find_map(|e| match e {
            Entry::Scalar(s) if s.name == name => Some(s.vr),
            Entry::Array(a) if a.name == name => Some(a.vr),
            _ => None,
        })
        .unwrap_or_else(|| panic!("the source: no variable {name}"))
}

/// The FMI 3.0 variables, in the order of the source.
fn variables(source: &Source) -> Vec<Variable3> {
    let derivative = |attrs: &mut Vec<(String, String)>, state: Option<&str>| {
        attrs.retain(|(k, _)| k != "derivative");
        if let Some(state) = state {
            attrs.push(("derivative".into(), vr_of(source, state).to_string()));
        }
    };
    source
        .entries
        .iter()
        .map(|e| match e {
            Entry::Scalar(s) => {
                let mut attributes = s.attributes.clone();
                derivative(&mut attributes, s.attribute("derivative"));
                let kind = s.fmi3_type.clone().unwrap_or_else(|| {
                    match s.kind.as_str() {
                        "Real" => "Float64",
                        "Integer" => "Int32",
                        _ => "Boolean",
                    }
                    .into()
                });
                Variable3 {
                    name: s.name.clone(),
                    vr: s.vr,
                    kind,
                    causality: s.fmi3_causality.clone().unwrap_or_else(|| s.causality.clone()),
                    variability: s.variability.clone(),
                    initial: s.initial.clone(),
                    description: (s.fmi3_description.clone())
                        .unwrap_or_else(|| fmi3_terms(&s.description)),
                    attributes,
                    array: false,
                }
            }
            Entry::Array(a) => {
                let mut attributes = a.attributes.clone();
                derivative(&mut attributes, a.derivative.as_deref());
                Variable3 {
                    name: a.name.clone(),
                    vr: a.vr,
                    kind: "Float64".into(),
                    causality: a.causality.clone(),
                    variability: "continuous".into(),
                    initial: None,
                    description: a.description.clone(),
                    attributes,
                    array: true,
                }
            }
        })
        .collect()
}

/// The FMI 2.0 unknowns as FMI 3.0 ones: value references in order of first appearance,
/// dependencies united (`None` wins: depends on everything).
fn unknowns(list: &[Unknown], map: &[u32]) -> Vec<(u32, Option<BTreeSet<u32>>)> {
    let mut out: Vec<(u32, Option<BTreeSet<u32>>)> = Vec::new();
    for (index, deps) in list {
        let vr = map[index - 1];
        let deps: Option<BTreeSet<u32>> =
            deps.as_ref().map(|d| d.iter().map(|&i| map[i - 1]).collect());
        match out.iter_mut().find(|(v, _)| *v == vr) {
            Some((_, have)) => {
                *have = match (have.take(), deps) {
                    (Some(mut a), Some(b)) => {
                        a.extend(b);
                        Some(a)
                    }
                    _ => None,
                }
            }
            None => out.push((vr, deps)),
        }
    }
    out
}

/// The ModelStructure. An output that is a continuous state depends on itself only: the FMI 2.0
/// fibre points `fibre<f>.<x|y>[i]` also depend on the anchors (they interpolate between the
/// nodes for an `n_masses` other than 10), the FMI 3.0 arrays are the point masses' positions.
fn structure(source: &Source, fmi2: &Structure, map: &[u32], vars: &[Variable3]) -> String {
    let states: BTreeSet<u32> = vars
        .iter()
        .filter_map(|v| v.attributes.iter().find(|(k, _)| k == "derivative"))
        .map(|(_, state)| state.parse().expect("a value reference"))
        .collect();
    let mut outputs = unknowns(&fmi2.outputs, map);
    for (vr, deps) in &mut outputs {
        if states.contains(vr) {
            *deps = Some(BTreeSet::from([*vr]));
        }
    }
    let mut s = String::from("  <ModelStructure>\n");
    let mut element = |tag: &str, list: Vec<(u32, Option<BTreeSet<u32>>)>| {
        for (vr, deps) in list {
            match deps {
                None => writeln!(s, "    <{tag} valueReference=\"{vr}\"/>").unwrap(),
                Some(d) => {
                    let d: Vec<String> = d.iter().map(u32::to_string).collect();
                    writeln!(
                        s,
                        "    <{tag} valueReference=\"{vr}\" dependencies=\"{}\"/>",
                        d.join(" ")
                    )
                    .unwrap()
                }
            }
        }
    };
    element("Output", outputs);
    element("ContinuousStateDerivative", unknowns(&fmi2.derivatives, map));
    element("InitialUnknown", unknowns(&fmi2.initial_unknowns, map));
    let indicators = source.entries.iter().filter_map(|e| match e {
        Entry::Scalar(s) if s.quantity.as_deref() == Some("elongation") => Some((s.vr, None)),
        Entry::Array(a) if a.quantity.as_deref() == Some("elongation") => Some((a.vr, None)),
        _ => None,
    });
    element("EventIndicator", indicators.collect());
    s.push_str("  </ModelStructure>\n");
    s
}

/// The raw text of element `tag` of `text` (`<tag ...>...</tag>` or `<tag .../>`).
fn raw<'a>(text: &'a str, tag: &str) -> &'a str {
    let start = text.find(&format!("<{tag}")).unwrap_or_else(|| panic!("no <{tag}>"));
    let end = match text[start..].find(&format!("</{tag}>")) {
        Some(e) => start + e + tag.len() + 3,
        None => start + text[start..].find("/>").expect("empty element") + 2,
    };
    &text[start..end]
}

/// The value of the root attribute `key` of the source's header, escaped.
fn root(source: &Source, key: &str) -> String {
    let pattern = format!(" {key}=\"");
    let header = &source.header[..source.header.find('>').expect("the root element")];
    let value = header.split(&pattern).nth(1).and_then(|s| s.split('"').next());
    value.unwrap_or_default().to_string()
}

/// The FMI 3.0 model description of `source` and the Rust view of it; `fmi2` is the source
/// flattened for its own `n_masses` with its `structure`, `token` the instantiation token.
fn describe(
    source: &Source,
    fmi2: &[Flat],
    fmi2_structure: &Structure,
    token: &str,
) -> (String, String) {
    let vars = variables(source);
    // Per FMI 2.0 variable index (1-based), the FMI 3.0 value reference it belongs to.
    let map: Vec<u32> = fmi2
        .iter()
        .map(|v| match v.origin {
            Origin::Scalar(_) => v.vr,
            Origin::Grid { array, .. } | Origin::Mass { array, .. } => match &source.entries[array]
            {
                Entry::Array(a) => a.vr,
                Entry::Scalar(_) => unreachable!(),
            },
        })
        .collect();
    let id = &source.model_identifier;
    let n_masses_vr = source.dimension().vr;
    let header = &source.header;
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    write!(
        x,
        "<!-- Generated by build.rs (build/fmi3.rs) from modelDescription/modelDescription.xml: \
         do not edit -->\n<fmiModelDescription\n  fmiVersion=\"3.0\"\n  modelName=\"{}\"\n  \
         instantiationToken=\"{token}\"\n  description=\"{}\"\n  author=\"{}\"\n  \
         version=\"{}\"\n  license=\"{}\"\n  generationTool=\"{}\"\n  \
         variableNamingConvention=\"structured\">\n\n",
        root(source, "modelName"),
        root(source, "description"),
        root(source, "author"),
        root(source, "version"),
        root(source, "license"),
        root(source, "generationTool"),
    )
    .unwrap();
    // Capabilities: true only where the FMI 3.0 front end implements them (docs/fmi3.md).
    write!(
        x,
        "  <ModelExchange\n    modelIdentifier=\"{id}\"\n    needsExecutionTool=\"false\"\n    \
         canBeInstantiatedOnlyOncePerProcess=\"false\"\n    canGetAndSetFMUState=\"true\"\n    \
         canSerializeFMUState=\"true\"\n    providesDirectionalDerivatives=\"false\"\n    \
         providesAdjointDerivatives=\"false\"\n    providesPerElementDependencies=\"false\"\n    \
         needsCompletedIntegratorStep=\"true\"\n    providesEvaluateDiscreteStates=\"false\"/>\n\n  \
         <CoSimulation\n    modelIdentifier=\"{id}\"\n    needsExecutionTool=\"false\"\n    \
         canBeInstantiatedOnlyOncePerProcess=\"false\"\n    canGetAndSetFMUState=\"true\"\n    \
         canSerializeFMUState=\"true\"\n    providesDirectionalDerivatives=\"true\"\n    \
         providesAdjointDerivatives=\"false\"\n    providesPerElementDependencies=\"false\"\n    \
         canHandleVariableCommunicationStepSize=\"true\"\n    maxOutputDerivativeOrder=\"1\"\n    \
         providesIntermediateUpdate=\"false\"\n    mightReturnEarlyFromDoStep=\"false\"\n    \
         canReturnEarlyAfterIntermediateUpdate=\"false\"\n    hasEventMode=\"false\"\n    \
         providesEvaluateDiscreteStates=\"false\"/>\n\n"
    )
    .unwrap();
    let units = raw(header, "UnitDefinitions");
    let units = units.replacen(
        "<UnitDefinitions>",
        "<UnitDefinitions>\n    <Unit name=\"s\"><BaseUnit s=\"1\"/></Unit>",
        1,
    );
    writeln!(x, "  {units}\n").unwrap();
    writeln!(x, "  {}\n", fmi3_terms(raw(header, "LogCategories"))).unwrap();
    writeln!(x, "  {}\n", raw(header, "DefaultExperiment")).unwrap();
    x.push_str("  <ModelVariables>\n");
    for v in &vars {
        writeln!(x, "{}", v.xml(n_masses_vr)).unwrap();
    }
    x.push_str("  </ModelVariables>\n\n");
    x.push_str(&structure(source, fmi2_structure, &map, &vars));
    x.push_str("</fmiModelDescription>\n");

    let time = source.scalars().find(|(_, s)| s.causality == "independent");
    let time_vr = time.expect("an independent variable (time)").1.vr;
    let mut r = String::new();
    writeln!(r, "/// `instantiationToken` of the description with arrays.").unwrap();
    writeln!(r, "pub const INSTANTIATION_TOKEN: &str = {token:?};").unwrap();
    writeln!(r, "/// Value reference of the independent variable `time`.").unwrap();
    writeln!(r, "pub const TIME_VR: u32 = {time_vr};").unwrap();
    writeln!(
        r,
        "/// The arrays sized by `n_masses` and the other variables only the description with"
    )
    .unwrap();
    writeln!(r, "/// arrays declares, in the order of the XML.").unwrap();
    writeln!(r, "pub static ARRAYS: &[Array<Quantity>] = &[").unwrap();
    let k_of = |q: &str| MASS_STATES.iter().position(|s| *s == q);
    let mut at_d = Vec::new();
    for e in &source.entries {
        let (name, vr, array, output, quantity) = match e {
            Entry::Array(a) => {
                let quantity = match (a.quantity.as_deref(), &a.derivative) {
                    (Some("elongation"), _) => format!("Elongation({})", a.fibre - 1),
                    (Some(q), None) => {
                        let k = k_of(q).expect("a mass's state");
                        format!("State {{ fibre: {}, k: {k} }}", a.fibre - 1)
                    }
                    (None, Some(state)) => {
                        let q = source.array(state).1.quantity.as_deref().expect("a quantity");
                        let k = k_of(q).expect("a mass's state");
                        format!("Derivative {{ fibre: {}, k: {k} }}", a.fibre - 1)
                    }
                    _ => panic!("{}: an array has a quantity or is a derivative", a.name),
                };
                (&a.name, a.vr, true, a.causality == "output", quantity)
            }
            Entry::Scalar(s) if s.fmi3_only && s.vr != time_vr => {
                assert_eq!(s.quantity.as_deref(), Some("elongation"), "{}: its quantity", s.name);
                let fibre = s.fibre.expect("the fibre of an elongation");
                at_d.push(s.vr);
                let output = s.causality == "output";
                (&s.name, s.vr, false, output, format!("ElongationD({})", fibre - 1))
            }
            Entry::Scalar(_) => continue,
        };
        let attributes = match e {
            Entry::Array(a) => &a.attributes,
            Entry::Scalar(s) => &s.attributes,
        };
        let nominal = attributes.iter().find(|(k, _)| k == "nominal").map_or("1", |(_, n)| n);
        let nominal: f64 = nominal.parse().expect("a numeric nominal");
        writeln!(
            r,
            "    Array {{ name: {name:?}, vr: {vr}, array: {array}, output: {output}, \
             nominal: {nominal:?}, quantity: Quantity::{quantity} }},"
        )
        .unwrap();
    }
    writeln!(r, "];").unwrap();
    writeln!(r, "/// `fibre<f>.elongation_D`: the event indicator of the segment at D.").unwrap();
    writeln!(r, "pub const ELONGATION_D: [u32; 2] = [{}, {}];", at_d[0], at_d[1]).unwrap();
    let elements: Vec<String> = fmi2
        .iter()
        .filter(|v| !matches!(v.origin, Origin::Scalar(_)))
        .map(|v| v.vr.to_string())
        .collect();
    // The state vector: the scalar states in the order of the FMI 2.0 derivatives, then per
    // fibre the arrays of its point masses' states.
    let state_of = |index: usize| {
        let derivative = fmi2[index - 1].attribute("derivative").expect("a derivative");
        &fmi2[derivative.parse::<usize>().expect("a state's index") - 1]
    };
    let mut states: Vec<String> = (fmi2_structure.derivatives.iter())
        .map(|(index, _)| state_of(*index))
        .filter(|v| matches!(v.origin, Origin::Scalar(_)))
        .map(|v| v.vr.to_string())
        .collect();
    for fibre in 1..=2 {
        for k in 0..MASS_STATES.len() {
            match &source.entries[source.state_array(fibre, k)] {
                Entry::Array(a) => states.push(a.vr.to_string()),
                Entry::Scalar(_) => unreachable!("state_array finds arrays"),
            }
        }
    }
    writeln!(
        r,
        "/// The description with arrays beside the table of the description with scalars."
    )
    .unwrap();
    writeln!(r, "pub static DESCRIPTION: Arrays<Quantity> = Arrays {{").unwrap();
    writeln!(r, "    scalars: VARIABLES,").unwrap();
    writeln!(r, "    time: TIME_VR,").unwrap();
    writeln!(r, "    dimension: Some({n_masses_vr}),").unwrap();
    writeln!(r, "    variables: ARRAYS,").unwrap();
    writeln!(r, "    elements: &[{}],", elements.join(", ")).unwrap();
    writeln!(r, "    states: &[{}],", states.join(", ")).unwrap();
    writeln!(r, "}};").unwrap();
    (x, r)
}

/// Writes `$OUT_DIR/fmi3/modelDescription.xml` and `$OUT_DIR/arrays.rs` of `source`;
/// `fmi2` is its flattening for its own `n_masses`, with `structure`.
pub fn write(source: &Source, fmi2: &[Flat], structure: &Structure, out_dir: &Path) {
    let token = crate::variant_guid(&format!("{} FMI 3.0", source.guid), 0);
    let (xml, rust) = describe(source, fmi2, structure, &token);
    fs::create_dir_all(out_dir.join("fmi3")).expect("cannot create $OUT_DIR/fmi3");
    fs::write(out_dir.join("fmi3/modelDescription.xml"), xml).expect("cannot write the FMI 3 XML");
    fs::write(out_dir.join("arrays.rs"), rust).expect("cannot write the view with arrays");
}
