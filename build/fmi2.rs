//! The FMI 2.0 model description: the source's flattening for the build's `n_masses`
//! ([`Source::flatten`]), its `ModelStructure` from the declared dependencies
//! (`fibre_pendulum_structure`), and the same description as `fmi-codegen` takes it for the
//! Rust variable table ([`codegen`]).

use crate::interface::{scalar_xml, Flat, Origin, Source, MASS_STATES};
use fibre_pendulum_structure::calculated::CALCULATED_PARAMETERS;
use fibre_pendulum_structure::{Chains, Output, Var};
use std::fmt::Write as _;

/// One `Unknown`: the 1-based index of the variable and its dependencies (sorted, unique;
/// `None`: on everything).
pub type Unknown = (usize, Option<Vec<usize>>);

/// The `ModelStructure` of the FMI 2.0 description of one `n_masses`.
#[derive(Debug, Default)]
pub struct Structure {
    pub outputs: Vec<Unknown>,
    pub derivatives: Vec<Unknown>,
    pub initial_unknowns: Vec<Unknown>,
}

fn unknown(index: usize, deps: Option<Vec<usize>>) -> Unknown {
    (
        index,
        deps.map(|mut d| {
            d.sort_unstable();
            d.dedup();
            d
        }),
    )
}

/// Variable indices (1-based) of the declared dependencies in the flattened `variables`.
struct Indices<'a> {
    source: &'a Source,
    variables: &'a [Flat],
}

impl Indices<'_> {
    fn origin(&self, origin: Origin) -> Option<usize> {
        self.variables.iter().position(|v| v.origin == origin).map(|i| i + 1)
    }

    fn of(&self, var: Var) -> usize {
        match var {
            Var::Named(name) => self
                .source
                .scalars()
                .find(|(_, s)| s.name == name)
                .and_then(|(index, _)| self.origin(Origin::Scalar(index))),
            Var::Mass { fibre, j, k } => {
                self.origin(Origin::Mass { array: self.source.state_array(fibre + 1, k), j })
            }
        }
        .unwrap_or_else(|| panic!("the source: no variable {var:?} (a declared dependency)"))
    }

    fn all(&self, vars: Option<Vec<Var>>) -> Option<Vec<usize>> {
        vars.map(|vars| vars.into_iter().map(|v| self.of(v)).collect())
    }

    /// The output that the flattened variable `v` is.
    fn output(&self, v: &Flat) -> Output {
        match v.origin {
            Origin::Scalar(_) => Output::named(&v.name).unwrap_or_else(|| {
                panic!("output {} is not declared in fibre-pendulum-structure (Output)", v.name)
            }),
            Origin::Grid { array, i } => {
                let (_, a) = self.source.arrays().find(|(index, _)| *index == array).unwrap();
                let quantity = a.quantity.as_deref().expect("a grid of positions");
                let axis = MASS_STATES[..2].iter().position(|q| *q == quantity).expect("x or y");
                Output::Point { fibre: a.fibre - 1, axis, i }
            }
            Origin::Mass { .. } => panic!("{}: a point mass's state is no output", v.name),
        }
    }
}

/// The derivative attribute (the state's index) of `v`.
fn derivative(v: &Flat) -> Option<usize> {
    v.attribute("derivative").map(|d| d.parse().expect("a derivative's index"))
}

/// The `ModelStructure` of the flattened `variables` for `n` point masses per fibre.
pub fn structure(source: &Source, n: usize, variables: &[Flat]) -> Structure {
    let chains = Chains { n };
    let ix = Indices { source, variables };
    let mut s = Structure::default();
    // A Co-Simulation instance may change n_masses, and with fewer masses an
    // output can reach the anchors, so depend on the inputs directly: the
    // inputs an output depends on are declared for every layout (those of the
    // massless one, n = 0, where every anchor-related output sees them, cover
    // all n), the states for the described one.
    let massless = Chains { n: 0 };
    let inputs = [ix.of(Var::Named("x")), ix.of(Var::Named("psi"))];
    for (i, v) in variables.iter().enumerate().filter(|(_, v)| v.causality == "output") {
        let output = ix.output(v);
        let mut deps = ix.all(Some(output.reads(chains))).unwrap();
        let massless_deps = ix.all(Some(output.reads(massless))).unwrap();
        deps.extend(massless_deps.into_iter().filter(|d| inputs.contains(d)));
        s.outputs.push(unknown(i + 1, Some(deps)));
    }
    let states: Vec<usize> = chains.states().into_iter().map(|v| ix.of(v)).collect();
    let derivative_of = |state: usize| {
        variables.iter().position(|v| derivative(v) == Some(state)).expect("a derivative")
    };
    for (k, &state) in states.iter().enumerate() {
        s.derivatives.push(unknown(derivative_of(state) + 1, ix.all(Some(chains.derivative(k)))));
    }
    let calculated = |name: &str| {
        let declared = CALCULATED_PARAMETERS.iter().find(|(p, _)| *p == name);
        let (_, deps) = declared.unwrap_or_else(|| {
            panic!("{name} is not declared in fibre-pendulum-structure (calculated)")
        });
        Some(deps.iter().map(|&d| Var::Named(d)).collect())
    };
    for (i, v) in variables.iter().enumerate() {
        let state = states.iter().position(|&s| s == i + 1);
        let derivative = derivative(v).and_then(|s| states.iter().position(|&x| x == s));
        let deps = if v.causality == "output" {
            ix.output(v).initial(chains)
        } else if v.causality == "calculatedParameter" {
            calculated(&v.name)
        } else if let Some(k) = state {
            chains.initial_state(chains.states()[k])
        } else if let Some(k) = derivative {
            chains.initial_derivative(k)
        } else {
            continue;
        };
        s.initial_unknowns.push(unknown(i + 1, ix.all(deps)));
    }
    s
}

/// The Rust table of the outputs of the flattened `variables`: per output its slot (index
/// into the variable table) and what it is (`fibre_pendulum_structure::Output`), from the
/// source's declarations, never from a variable's name.
pub fn outputs(source: &Source, variables: &[Flat]) -> String {
    let ix = Indices { source, variables };
    let mut r = String::from(
        "/// Every output: its slot in `VARIABLES` and what it is, in the order of the XML.\n",
    );
    r.push_str("pub static OUTPUTS: &[(usize, Output)] = &[\n");
    for (slot, v) in variables.iter().enumerate().filter(|(_, v)| v.causality == "output") {
        writeln!(r, "    ({slot}, Output::{:?}),", ix.output(v)).unwrap();
    }
    r.push_str("];\n");
    r
}

/// Replaces the value of the first attribute `key` of `text`.
fn replace_attribute(text: &mut String, key: &str, value: &str) {
    let pattern = format!(" {key}=\"");
    let start =
        text.find(&pattern).unwrap_or_else(|| panic!("the source: no {key}")) + pattern.len();
    let end = start + text[start..].find('"').expect("unterminated attribute");
    text.replace_range(start..end, value);
}

/// The text of the FMI 2.0 description of the flattened `variables` for `n` masses, with
/// `guid` and `structure`.
pub fn xml(source: &Source, n: usize, guid: &str, variables: &[Flat], s: &Structure) -> String {
    let mut header = source.header.clone();
    replace_attribute(&mut header, "guid", guid);
    replace_attribute(
        &mut header,
        "numberOfEventIndicators",
        &source.event_indicators(n).to_string(),
    );
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    x.push_str(&header);
    let masses = variables.iter().position(|v| matches!(v.origin, Origin::Mass { .. }));
    for (i, v) in variables.iter().enumerate() {
        if masses == Some(i) {
            x.push_str(MASSES_COMMENT);
        }
        scalar_xml(&mut x, i + 1, v);
    }
    if masses.is_none() {
        x.push_str(MASSES_COMMENT);
    }
    x.push_str("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n");
    let section = |x: &mut String, list: &[Unknown]| {
        for (index, deps) in list {
            match deps {
                None => writeln!(x, "      <Unknown index=\"{index}\"/>").unwrap(),
                Some(deps) => {
                    let list: Vec<String> = deps.iter().map(usize::to_string).collect();
                    writeln!(
                        x,
                        "      <Unknown index=\"{index}\" dependencies=\"{}\"/>",
                        list.join(" ")
                    )
                    .unwrap()
                }
            }
        }
    };
    section(&mut x, &s.outputs);
    x.push_str("    </Outputs>\n    <Derivatives>\n");
    section(&mut x, &s.derivatives);
    x.push_str("    </Derivatives>\n    <InitialUnknowns>\n");
    section(&mut x, &s.initial_unknowns);
    x.push_str("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n");
    x
}

/// Written before the point masses' scalars (the FMI 2.0 descriptions of earlier builds
/// carried it from the source; kept so the packaged description stays the same).
const MASSES_COMMENT: &str = "    <!-- The point masses' states fibre<f>.mass[j].{x,y,v_x,v_y} \
and their derivatives\n         (j = 1..n_masses) follow here, generated by build.rs for the \
n_masses this FMU is built\n         with, and after them the ModelStructure, whose dependencies \
follow from n_masses. -->\n";

/// The FMI 2.0 description as `fmi-codegen` takes it for the Rust view.
pub fn codegen(
    source: &Source,
    n: usize,
    guid: &str,
    variables: &[Flat],
    s: &Structure,
) -> fmi_codegen::Description {
    let variables = variables
        .iter()
        .map(|v| fmi_codegen::Variable {
            name: v.name.clone(),
            vr: v.vr,
            causality: v.causality.clone(),
            variability: v.variability.clone(),
            kind: v.kind.clone(),
            start: v.attribute("start").map(str::to_string),
            min: v.attribute("min").map(str::to_string),
            max: v.attribute("max").map(str::to_string),
            nominal: v.attribute("nominal").map(str::to_string),
            derivative: derivative(v),
        })
        .collect();
    fmi_codegen::Description {
        guid: guid.to_string(),
        model_identifier: source.model_identifier.clone(),
        tolerance: source.tolerance.clone(),
        categories: source.categories.clone(),
        variables,
        derivatives: s.derivatives.iter().map(|(index, _)| *index).collect(),
        event_indicators: source.event_indicators(n),
    }
}
