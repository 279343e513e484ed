//! Generates the model description of this build and the Rust view of it.
//!
//! `modelDescription/modelDescription.xml` is the one source of the FMU
//! interface. It declares every variable that does not depend on the number
//! of point masses per fibre. This script completes it for the `n_masses` of
//! the build, read from the environment variable `FIBRE_PENDULUM_N_MASSES`
//! (unset: the source's start value of `n_masses`, 10):
//!
//! - the start value of `n_masses` and `numberOfEventIndicators` (one per
//!   fibre segment, `2 (n + 1)`);
//! - the point masses' continuous states `fibre<f>.mass[j].{x, y, v_x, v_y}`
//!   and their derivatives `der(...)`, appended to `ModelVariables`;
//! - the `ModelStructure` (outputs, derivatives, initial unknowns): the
//!   dependencies declared beside what they describe (`src/model_structure.rs`
//!   for the chains, `src/outputs/declaration.rs` for the outputs,
//!   `src/physics/parameters/calculated.rs` for the calculated parameters),
//!   which this script includes and maps to variable indices ([`Indices`]);
//! - the GUID: the source's for its own `n_masses`, else one derived from it
//!   and `n_masses`, so a master never mixes a variant's XML with another
//!   variant's binary.
//!
//! The completed XML is written to `$OUT_DIR/modelDescription.xml` (fmu-build
//! packages exactly that file) and then given to the workspace's generator
//! (`fmi-codegen`, which the controller FMU's build script uses as well) for
//! `$OUT_DIR/model_description.rs`: the GUID, the log categories, one
//! `vr::NAME` constant per variable, the variable table and the continuous
//! states; `$OUT_DIR/layout.rs` adds `N_MASSES`. The library includes both, so
//! the binary's tables and the packaged XML come from one generation step and
//! cannot disagree. The FMU's icon, drawn from the same XML, goes to
//! `$OUT_DIR/fmu/icon.png` (`build/icon.rs`; fmu-build packages it).

#[path = "build/fmi3.rs"]
mod fmi3;
#[path = "build/icon.rs"]
mod icon;
#[path = "build/png.rs"]
mod png;

#[path = "src/physics/parameters/calculated.rs"]
mod calculated;
#[path = "src/physics/fibre_grid.rs"]
mod fibre_grid;
/// `crate::physics::fibre_grid`, as `src/model_structure.rs` uses it.
mod physics {
    pub(crate) use super::fibre_grid;
}
#[path = "src/model_structure.rs"]
mod model_structure;
#[path = "src/outputs/declaration.rs"]
mod outputs;

use calculated::CALCULATED_PARAMETERS;
use fmi_codegen::{parse, Description, Variable};
use model_structure::{Chains, Var};
use outputs::Output;
use std::fmt::Write as _;
use std::{env, fs, path::PathBuf};

const XML: &str = "modelDescription/modelDescription.xml";
/// Selects the number of point masses per fibre of a variant build.
const N_MASSES_ENV: &str = "FIBRE_PENDULUM_N_MASSES";
/// Largest `n_masses` (the `max` of its declaration is checked against it).
const MAX_MASSES: usize = 50;

// ---------------------------------------------------------------- completing the XML

/// The GUID of the variant with `n` masses of the source with GUID `source` (a UUID derived
/// from both, [`fmi_codegen::derived_guid`]).
fn variant_guid(source: &str, n: usize) -> String {
    fmi_codegen::derived_guid(&format!("{source} n_masses={n}"))
}

/// Replaces the value of the first attribute `key` after byte `from` of `text`.
fn replace_attribute(text: &mut String, from: usize, key: &str, value: &str) {
    let pattern = format!("{key}=\"");
    let start = from + text[from..].find(&pattern).unwrap_or_else(|| panic!("{XML}: no {key}"));
    let start = start + pattern.len();
    let end = start + text[start..].find('"').expect("unterminated attribute");
    text.replace_range(start..end, value);
}

/// `(suffix, unit, description, nominal)` of the four states of a point
/// mass, in the order of the state vector.
const MASS_STATES: [(&str, &str, &str, &str); 4] = [
    ("x", "m", "x coordinate", "1"),
    ("y", "m", "y coordinate", "1"),
    ("v_x", "m/s", "velocity along x", "10"),
    ("v_y", "m/s", "velocity along y", "10"),
];
/// Units of the derivatives of [`MASS_STATES`].
const MASS_DERIVATIVE_UNITS: [&str; 4] = ["m/s", "m/s", "m/s2", "m/s2"];

/// Value reference of state `k` (or, with `derivative`, of its derivative) of
/// mass `j` of fibre `f` (1, 2): `1000 f + 10 j + k (+ 4)`.
fn mass_vr(f: usize, j: usize, k: usize, derivative: bool) -> usize {
    1000 * f + 10 * j + k + if derivative { 4 } else { 0 }
}

/// The ScalarVariables of the point masses' states and their derivatives,
/// numbered from `first_index`: per mass its four states, then their four
/// derivatives.
fn mass_variables(n: usize, first_index: usize) -> String {
    let mut out = String::new();
    let mut index = first_index;
    for f in 1..=2 {
        let anchor = if f == 1 { "B" } else { "C" };
        for j in 1..=n {
            let first_state = index;
            for (k, (suffix, unit, what, nominal)) in MASS_STATES.iter().enumerate() {
                writeln!(
                    out,
                    "    <!-- {index} --><ScalarVariable name=\"fibre{f}.mass[{j}].{suffix}\" \
                     valueReference=\"{}\" causality=\"local\" variability=\"continuous\"\n      \
                     description=\"{what} of point mass {j} of fibre {f}, counted from D towards \
                     {anchor} (continuous state)\">\n      \
                     <Real unit=\"{unit}\" nominal=\"{nominal}\"/></ScalarVariable>",
                    mass_vr(f, j, k, false)
                )
                .unwrap();
                index += 1;
            }
            for (k, (suffix, _, what, _)) in MASS_STATES.iter().enumerate() {
                writeln!(
                    out,
                    "    <!-- {index} --><ScalarVariable name=\"der(fibre{f}.mass[{j}].{suffix})\" \
                     valueReference=\"{}\" causality=\"local\" variability=\"continuous\"\n      \
                     description=\"Derivative of the {what} of point mass {j} of fibre {f}\">\n      \
                     <Real unit=\"{}\" derivative=\"{}\"/></ScalarVariable>",
                    mass_vr(f, j, k, true),
                    MASS_DERIVATIVE_UNITS[k],
                    first_state + k
                )
                .unwrap();
                index += 1;
            }
        }
    }
    out
}

/// Variable indices (1-based) of the declared dependencies
/// (`src/model_structure.rs`) of the completed description `variables`.
struct Indices<'a> {
    variables: &'a [Variable],
}

impl Indices<'_> {
    fn name(&self, name: &str) -> usize {
        1 + self
            .variables
            .iter()
            .position(|v| v.name == name)
            .unwrap_or_else(|| panic!("{XML}: no variable {name} (a declared dependency)"))
    }

    fn of(&self, var: Var) -> usize {
        match var {
            Var::Named(name) => self.name(name),
            Var::Mass { fibre, j, k } => {
                self.name(&format!("fibre{}.mass[{j}].{}", fibre + 1, MASS_STATES[k].0))
            }
        }
    }

    fn all(&self, vars: Option<Vec<Var>>) -> Option<Vec<usize>> {
        vars.map(|vars| vars.into_iter().map(|v| self.of(v)).collect())
    }
}

/// The output `name` as `src/outputs/declaration.rs` declares it.
fn output(name: &str) -> Output {
    Output::of(name).unwrap_or_else(|| {
        panic!("{XML}: output {name} is not declared in src/outputs/declaration.rs (Output::of)")
    })
}

/// `<Unknown index=".." dependencies=".."/>` with sorted, unique dependencies.
fn unknown(out: &mut String, index: usize, deps: Option<Vec<usize>>) {
    match deps {
        None => writeln!(out, "      <Unknown index=\"{index}\"/>").unwrap(),
        Some(mut deps) => {
            deps.sort_unstable();
            deps.dedup();
            let list: Vec<String> = deps.iter().map(usize::to_string).collect();
            writeln!(out, "      <Unknown index=\"{index}\" dependencies=\"{}\"/>", list.join(" "))
                .unwrap();
        }
    }
}

fn model_structure(chains: Chains, variables: &[Variable]) -> String {
    let ix = Indices { variables };
    let mut out = String::from("  <ModelStructure>\n    <Outputs>\n");
    let outputs = (variables.iter().enumerate()).filter(|(_, v)| v.causality == "output");
    // A Co-Simulation instance may change n_masses, and with fewer masses an
    // output can reach the anchors, so depend on the inputs directly: the
    // inputs an output depends on are declared for every layout (those of the
    // massless one, n = 0, where every anchor-related output sees them, cover
    // all n), the states for the described one.
    let massless = Chains { n: 0 };
    let inputs = [ix.name("x"), ix.name("psi")];
    for (i, v) in outputs {
        let mut deps = ix.all(Some(output(&v.name).reads(chains))).unwrap();
        let massless_deps = ix.all(Some(output(&v.name).reads(massless))).unwrap();
        deps.extend(massless_deps.into_iter().filter(|d| inputs.contains(d)));
        unknown(&mut out, i + 1, Some(deps));
    }
    out.push_str("    </Outputs>\n    <Derivatives>\n");
    let states: Vec<usize> = chains.states().into_iter().map(|v| ix.of(v)).collect();
    let derivative_of = |state: usize| {
        variables.iter().position(|v| v.derivative == Some(state)).expect("a derivative")
    };
    for (k, &state) in states.iter().enumerate() {
        unknown(&mut out, derivative_of(state) + 1, ix.all(Some(chains.derivative(k))));
    }
    out.push_str("    </Derivatives>\n    <InitialUnknowns>\n");
    let calculated = |name: &str| {
        let declared = CALCULATED_PARAMETERS.iter().find(|(p, _)| *p == name);
        let (_, deps) = declared.unwrap_or_else(|| {
            panic!("{XML}: {name} is not declared in src/physics/parameters/calculated.rs")
        });
        Some(deps.iter().map(|&d| Var::Named(d)).collect())
    };
    for (i, v) in variables.iter().enumerate() {
        let state = states.iter().position(|&s| s == i + 1);
        let derivative = v.derivative.and_then(|s| states.iter().position(|&x| x == s));
        let deps = if v.causality == "output" {
            output(&v.name).initial(chains)
        } else if v.causality == "calculatedParameter" {
            calculated(&v.name)
        } else if let Some(k) = state {
            chains.initial_state(chains.states()[k])
        } else if let Some(k) = derivative {
            chains.initial_derivative(k)
        } else {
            continue;
        };
        unknown(&mut out, i + 1, ix.all(deps));
    }
    out.push_str("    </InitialUnknowns>\n  </ModelStructure>");
    out
}

/// The source completed for `n` point masses per fibre (module docs).
fn complete(source: &str, n: usize) -> String {
    let desc = parse(source);
    let default_n: usize = desc
        .variables
        .iter()
        .find(|v| v.name == "n_masses")
        .and_then(|v| v.start.as_deref()?.parse().ok())
        .expect("n_masses has an integer start value");
    let mut text = source.to_string();
    if n != default_n {
        replace_attribute(&mut text, 0, "guid", &variant_guid(&desc.guid, n));
    }
    replace_attribute(&mut text, 0, "numberOfEventIndicators", &(2 * (n + 1)).to_string());
    let n_masses = text.find("name=\"n_masses\"").expect("n_masses declared");
    replace_attribute(&mut text, n_masses, "start", &n.to_string());
    let end = text.find("  </ModelVariables>").expect("</ModelVariables>");
    text.insert_str(end, &mass_variables(n, desc.variables.len() + 1));
    let variables = parse(&text).variables;
    let structure = model_structure(Chains { n }, &variables);
    let placeholder = "  <ModelStructure/>";
    assert!(text.contains(placeholder), "{XML}: ModelStructure is generated, leave it empty");
    text.replace(placeholder, &structure)
}

fn check(desc: &Description, n: usize) {
    assert_eq!(desc.derivatives.len(), 8 * n + 2, "one state derivative per state");
    assert_eq!(desc.event_indicators, 2 * (n + 1), "one event indicator per segment");
}

fn main() {
    println!("cargo:rerun-if-changed={XML}");
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=build/fmi3.rs");
    println!("cargo:rerun-if-changed=build/icon.rs");
    println!("cargo:rerun-if-changed=build/png.rs");
    for declarations in [
        "model_structure.rs",
        "outputs/declaration.rs",
        "physics/parameters/calculated.rs",
        "physics/fibre_grid.rs",
    ] {
        println!("cargo:rerun-if-changed=src/{declarations}");
    }
    println!("cargo:rerun-if-env-changed={N_MASSES_ENV}");
    let source = fs::read_to_string(XML).unwrap_or_else(|e| panic!("cannot read {XML}: {e}"));
    let default_n = parse(&source)
        .variables
        .iter()
        .find(|v| v.name == "n_masses")
        .and_then(|v| v.start.as_deref()?.parse::<usize>().ok())
        .expect("n_masses has an integer start value");
    let n = match env::var(N_MASSES_ENV) {
        Ok(s) => s.trim().parse::<usize>().ok().filter(|n| *n <= MAX_MASSES).unwrap_or_else(|| {
            panic!("{N_MASSES_ENV} = {s:?}: expected an integer in 0..={MAX_MASSES}")
        }),
        Err(_) => default_n,
    };
    let text = complete(&source, n);
    let out_dir = PathBuf::from(env::var_os("OUT_DIR").unwrap());
    fs::write(out_dir.join("modelDescription.xml"), &text).expect("cannot write the XML");
    let desc = fmi_codegen::generate(&text, &out_dir);
    fmi3::write(&complete(&source, default_n), &out_dir); // the FMI 3.0 description, any n
    check(&desc, n);
    let geometry = icon::geometry(&desc.variables).unwrap_or_else(|e| panic!("the icon: {e}"));
    fs::create_dir_all(out_dir.join("fmu")).expect("cannot create $OUT_DIR/fmu");
    fs::write(out_dir.join("fmu/icon.png"), icon::render(&geometry))
        .expect("cannot write the icon");
    let layout = format!(
        "/// `n_masses` of the described state layout (the build's start value).\n\
         pub const N_MASSES: usize = {n};\n"
    );
    fs::write(out_dir.join("layout.rs"), layout).expect("cannot write layout.rs");
}
