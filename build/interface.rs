//! The interface source (`modelDescription/modelDescription.xml`) read into one description
//! of the model in which arrays and their dimension are first-class ([`Source`]), and its
//! FMI 2.0 flattening for a given `n_masses` ([`Source::flatten`]).
//!
//! The source's header (up to `<ModelVariables>`) is the FMI 2.0 one; its variables are in
//! the order of the FMI 3.0 description:
//!
//! - `ScalarVariable`: a scalar as in FMI 2.0, its `derivative` naming its state; `only="fmi3"`
//!   (the independent variable `time`, the event indicators `fibre<f>.elongation_D`) exists in
//!   the FMI 3.0 description only; `fmi3Type`, `fmi3Causality`, `fmi3Description` say what the
//!   FMI 3.0 description declares instead (the structural parameter `n_masses`);
//! - `Array`: an array of dimension `n_masses`, the `quantity` of the point masses of fibre
//!   `fibre` (or, with `derivative`, the time derivative of the array it names), and in it
//!   its FMI 2.0 flattenings: `Masses`, one scalar per point mass `j = 1..n_masses`
//!   (value reference `valueReference + stride (j - 1)`), appended after every other scalar
//!   per fibre, per mass, per array; `Grid`, the `size` points `i` of the fibre's fixed grid
//!   (`fibre_pendulum_structure::fibre_grid`), in the array's place. An array with neither
//!   (`fibre<f>.elongation`) is, with its fibre's `elongation_D`, the FMI 2.0 event indicators.
//!
//! Names and descriptions of flattened scalars are the templates' with `{i}`, `{j}` replaced;
//! no variable is ever identified by parsing its name.

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;
use std::fmt::Write as _;

/// The four states of a point mass, in the order of the state vector (`Var::Mass::k`).
pub const MASS_STATES: [&str; 4] = ["x", "y", "v_x", "v_y"];

/// A scalar of the source.
#[derive(Default, Clone, Debug)]
pub struct Scalar {
    pub name: String,
    pub vr: u32,
    pub causality: String,
    pub variability: String,
    pub initial: Option<String>,
    pub description: String,
    /// `Real`, `Integer`, `Boolean` (FMI 2.0).
    pub kind: String,
    /// Attributes of the type element in source order (`derivative`: the state's name).
    pub attributes: Vec<(String, String)>,
    /// Declared by the FMI 3.0 description only.
    pub fmi3_only: bool,
    pub fmi3_type: Option<String>,
    pub fmi3_causality: Option<String>,
    pub fmi3_description: Option<String>,
    /// `fibre` (1, 2) and `quantity`, for the event indicators.
    pub fibre: Option<usize>,
    pub quantity: Option<String>,
}

impl Scalar {
    pub fn attribute(&self, key: &str) -> Option<&str> {
        self.attributes.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }
}

/// One FMI 2.0 flattening of an array: `Grid` or `Masses`.
#[derive(Default, Clone, Debug)]
pub struct Flattening {
    /// The name template (`{i}` or `{j}`).
    pub name: String,
    /// Value reference of element 1.
    pub vr: u32,
    pub stride: u32,
    pub causality: String,
    pub nominal: Option<String>,
    /// The description template.
    pub description: String,
    /// `Grid`: its number of points.
    pub size: usize,
}

/// An array of dimension `n_masses`.
#[derive(Default, Clone, Debug)]
pub struct Array {
    pub name: String,
    pub vr: u32,
    pub causality: String,
    /// 1 or 2.
    pub fibre: usize,
    /// One of [`MASS_STATES`] or `elongation` (`None` for a derivative).
    pub quantity: Option<String>,
    /// The array this is the time derivative of.
    pub derivative: Option<String>,
    /// Type attributes (`unit`, `nominal`) in source order.
    pub attributes: Vec<(String, String)>,
    pub description: String,
    pub grid: Option<Flattening>,
    pub masses: Option<Flattening>,
}

#[derive(Clone, Debug)]
pub enum Entry {
    Scalar(Scalar),
    Array(Array),
}

/// The source, read.
#[derive(Default, Debug)]
pub struct Source {
    /// The FMI 2.0 header text: from `<fmiModelDescription` to `  <ModelVariables>\n`.
    pub header: String,
    pub guid: String,
    pub model_identifier: String,
    pub tolerance: Option<String>,
    pub categories: Vec<String>,
    pub entries: Vec<Entry>,
}

/// Where an FMI 2.0 scalar comes from (indices into [`Source::entries`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Origin {
    Scalar(usize),
    /// Point `i` (1-based) of the grid of an array.
    Grid {
        array: usize,
        i: usize,
    },
    /// Point mass `j` (1-based) of an array.
    Mass {
        array: usize,
        j: usize,
    },
}

/// A scalar of the FMI 2.0 description of one `n_masses`.
#[derive(Clone, Debug)]
pub struct Flat {
    pub name: String,
    pub vr: u32,
    pub kind: String,
    pub causality: String,
    pub variability: String,
    pub initial: Option<String>,
    pub description: String,
    /// Type attributes as written (`derivative`: the state's 1-based index).
    pub attributes: Vec<(String, String)>,
    pub origin: Origin,
}

impl Flat {
    pub fn attribute(&self, key: &str) -> Option<&str> {
        self.attributes.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }
}

fn attributes(e: &BytesStart) -> Vec<(String, String)> {
    e.attributes()
        .map(|a| {
            let a = a.expect("well-formed attribute");
            let key = String::from_utf8(a.key.as_ref().to_vec()).expect("UTF-8 attribute name");
            (key, a.unescape_value().expect("attribute value").into_owned())
        })
        .collect()
}

fn get(a: &[(String, String)], key: &str) -> Option<String> {
    a.iter().find(|(k, _)| k == key).map(|(_, v)| v.clone())
}

fn number<T: std::str::FromStr>(a: &[(String, String)], key: &str, what: &str) -> T {
    let v = get(a, key).unwrap_or_else(|| panic!("{what}: no {key}"));
    v.parse().unwrap_or_else(|_| panic!("{what}: {key} = {v:?}"))
}

fn flattening(a: &[(String, String)]) -> Flattening {
    let name = get(a, "name").expect("a flattening's name");
    Flattening {
        vr: number(a, "valueReference", &name),
        stride: number(a, "stride", &name),
        causality: get(a, "causality").unwrap_or_else(|| "local".into()),
        nominal: get(a, "nominal"),
        description: get(a, "description").unwrap_or_default(),
        size: get(a, "size").map_or(0, |s| s.parse().expect("a grid's size")),
        name,
    }
}

pub fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

impl Source {
    /// Reads the source `text` (panics with the problem: this runs in the build script).
    pub fn parse(text: &str) -> Source {
        let root = text.find("<fmiModelDescription").expect("<fmiModelDescription>");
        let body = "  <ModelVariables>\n";
        let end = text.find(body).expect("<ModelVariables>") + body.len();
        let mut src = Source { header: text[root..end].to_string(), ..Source::default() };
        let mut reader = Reader::from_str(text);
        let mut scalar: Option<Scalar> = None;
        let mut array: Option<Array> = None;
        loop {
            let event = reader.read_event().unwrap_or_else(|e| panic!("the source: {e}"));
            match event {
                Event::Start(ref e) | Event::Empty(ref e) => {
                    let a = attributes(e);
                    match e.name().as_ref() {
                        b"fmiModelDescription" => src.guid = get(&a, "guid").expect("guid"),
                        b"CoSimulation" | b"ModelExchange" => {
                            src.model_identifier = get(&a, "modelIdentifier").expect("identifier")
                        }
                        b"DefaultExperiment" => src.tolerance = get(&a, "tolerance"),
                        b"Category" => src.categories.push(get(&a, "name").expect("name")),
                        b"ScalarVariable" => {
                            let name = get(&a, "name").expect("a variable's name");
                            scalar = Some(Scalar {
                                vr: number(&a, "valueReference", &name),
                                causality: get(&a, "causality").unwrap_or_else(|| "local".into()),
                                variability: get(&a, "variability")
                                    .unwrap_or_else(|| "continuous".into()),
                                initial: get(&a, "initial"),
                                description: get(&a, "description").unwrap_or_default(),
                                fmi3_only: get(&a, "only").as_deref() == Some("fmi3"),
                                fmi3_type: get(&a, "fmi3Type"),
                                fmi3_causality: get(&a, "fmi3Causality"),
                                fmi3_description: get(&a, "fmi3Description"),
                                fibre: get(&a, "fibre").map(|f| f.parse().expect("fibre")),
                                quantity: get(&a, "quantity"),
                                name,
                                ..Scalar::default()
                            })
                        }
                        kind @ (b"Real" | b"Integer" | b"Boolean") => {
                            let v = scalar.as_mut().expect("a type element inside a variable");
                            v.kind = String::from_utf8(kind.to_vec()).unwrap();
                            v.attributes = a;
                        }
                        b"Array" => {
                            let name = get(&a, "name").expect("an array's name");
                            let typed = ["unit", "nominal"];
                            let new = Array {
                                vr: number(&a, "valueReference", &name),
                                causality: get(&a, "causality").unwrap_or_else(|| "local".into()),
                                fibre: number(&a, "fibre", &name),
                                quantity: get(&a, "quantity"),
                                derivative: get(&a, "derivative"),
                                attributes: (a.iter())
                                    .filter(|(k, _)| typed.contains(&k.as_str()))
                                    .cloned()
                                    .collect(),
                                description: get(&a, "description").unwrap_or_default(),
                                name,
                                ..Array::default()
                            };
                            if matches!(event, Event::Empty(_)) {
                                src.entries.push(Entry::Array(new));
                            } else {
                                array = Some(new);
                            }
                        }
                        b"Grid" => {
                            array.as_mut().expect("Grid inside Array").grid = {
                                let grid = flattening(&a);
                                assert!(grid.size > 0, "{}: a grid has a size", grid.name);
                                Some(grid)
                            }
                        }
                        b"Masses" => {
                            array.as_mut().expect("Masses inside Array").masses =
                                Some(flattening(&a))
                        }
                        b"String" | b"Enumeration" => panic!("only Real, Integer, Boolean"),
                        _ => {}
                    }
                }
                Event::End(e) if e.name().as_ref() == b"ScalarVariable" => {
                    src.entries.push(Entry::Scalar(scalar.take().expect("balanced")));
                }
                Event::End(e) if e.name().as_ref() == b"Array" => {
                    src.entries.push(Entry::Array(array.take().expect("balanced")));
                }
                Event::Eof => break,
                _ => {}
            }
        }
        src
    }

    pub fn scalars(&self) -> impl Iterator<Item = (usize, &Scalar)> {
        self.entries.iter().enumerate().filter_map(|(i, e)| match e {
            Entry::Scalar(s) => Some((i, s)),
            Entry::Array(_) => None,
        })
    }

    pub fn arrays(&self) -> impl Iterator<Item = (usize, &Array)> {
        self.entries.iter().enumerate().filter_map(|(i, e)| match e {
            Entry::Array(a) => Some((i, a)),
            Entry::Scalar(_) => None,
        })
    }

    /// The structural parameter that sizes the arrays (`n_masses`).
    pub fn dimension(&self) -> &Scalar {
        let mut structural = self
            .scalars()
            .filter(|(_, s)| s.fmi3_causality.as_deref() == Some("structuralParameter"));
        let (_, s) = structural.next().expect("a structural parameter (n_masses)");
        assert!(structural.next().is_none(), "one structural parameter sizes the arrays");
        s
    }

    /// The start value of the structural parameter: the `n_masses` of the source's GUID.
    pub fn default_n(&self) -> usize {
        let s = self.dimension().attribute("start").expect("n_masses has a start value");
        s.parse().expect("n_masses has an integer start value")
    }

    /// The array named `name`.
    pub fn array(&self, name: &str) -> (usize, &Array) {
        self.arrays()
            .find(|(_, a)| a.name == name)
            .unwrap_or_else(|| panic!("the source: no array {name}"))
    }

    /// State `k` of [`MASS_STATES`] of the point masses of fibre `fibre` (1, 2): its array.
    pub fn state_array(&self, fibre: usize, k: usize) -> usize {
        self.arrays()
            .find(|(_, a)| a.fibre == fibre && a.quantity.as_deref() == Some(MASS_STATES[k]))
            .map(|(i, _)| i)
            .unwrap_or_else(|| {
                panic!("the source: no array of {} of fibre {fibre}", MASS_STATES[k])
            })
    }

    /// The FMI 2.0 scalars for `n` point masses per fibre, in the order of its description:
    /// the scalars and grids in source order, then per fibre, per point mass, per array the
    /// point masses' scalars.
    pub fn flatten(&self, n: usize) -> Vec<Flat> {
        let mut out = Vec::new();
        for (index, entry) in self.entries.iter().enumerate() {
            match entry {
                Entry::Scalar(s) if !s.fmi3_only => {
                    let mut attributes = s.attributes.clone();
                    if std::ptr::eq(s, self.dimension()) {
                        attributes.iter_mut().filter(|(k, _)| k == "start").for_each(|a| {
                            a.1 = n.to_string();
                        });
                    }
                    out.push(Flat {
                        name: s.name.clone(),
                        vr: s.vr,
                        kind: s.kind.clone(),
                        causality: s.causality.clone(),
                        variability: s.variability.clone(),
                        initial: s.initial.clone(),
                        description: s.description.clone(),
                        attributes,
                        origin: Origin::Scalar(index),
                    })
                }
                Entry::Array(a) if a.grid.is_some() => {
                    let grid = a.grid.as_ref().unwrap();
                    for i in 1..=grid.size {
                        out.push(element(a, grid, i, Origin::Grid { array: index, i }));
                    }
                }
                _ => {}
            }
        }
        for fibre in 1..=2 {
            for j in 1..=n {
                for (index, a) in self.arrays().filter(|(_, a)| a.fibre == fibre) {
                    if let Some(masses) = &a.masses {
                        out.push(element(a, masses, j, Origin::Mass { array: index, j }));
                    }
                }
            }
        }
        // `derivative`: the index of the state, named (a scalar) or the same mass's element.
        let position = |origin: Origin| 1 + out.iter().position(|v| v.origin == origin).unwrap();
        let resolved: Vec<Option<usize>> = out
            .iter()
            .map(|v| match v.origin {
                Origin::Scalar(index) => match &self.entries[index] {
                    Entry::Scalar(s) => s.attribute("derivative").map(|state| {
                        let named = out.iter().position(|w| w.name == state && w.kind == "Real");
                        1 + named.unwrap_or_else(|| panic!("{}: no state {state}", s.name))
                    }),
                    Entry::Array(_) => unreachable!(),
                },
                Origin::Mass { array, j } => match &self.entries[array] {
                    Entry::Array(a) => a
                        .derivative
                        .as_ref()
                        .map(|state| position(Origin::Mass { array: self.array(state).0, j })),
                    Entry::Scalar(_) => unreachable!(),
                },
                Origin::Grid { .. } => None,
            })
            .collect();
        for (v, state) in out.iter_mut().zip(resolved) {
            if let Some(state) = state {
                match v.attributes.iter_mut().find(|(k, _)| k == "derivative") {
                    Some(a) => a.1 = state.to_string(),
                    None => v.attributes.push(("derivative".into(), state.to_string())),
                }
            }
        }
        out
    }

    /// The FMI 2.0 event indicators of `n` point masses per fibre: the flattened elongations.
    pub fn event_indicators(&self, n: usize) -> usize {
        let elongation = |q: &Option<String>| q.as_deref() == Some("elongation");
        let scalars = self.scalars().filter(|(_, s)| elongation(&s.quantity)).count();
        let arrays = self.arrays().filter(|(_, a)| elongation(&a.quantity)).count();
        scalars + n * arrays
    }
}

/// Element `k` (1-based) of the flattening `f` of array `a`.
fn element(a: &Array, f: &Flattening, k: usize, origin: Origin) -> Flat {
    let placeholder = if matches!(origin, Origin::Grid { .. }) { "{i}" } else { "{j}" };
    let unit = a.attributes.iter().filter(|(key, _)| key == "unit").cloned();
    let nominal = f.nominal.iter().map(|n| ("nominal".to_string(), n.clone()));
    Flat {
        name: f.name.replace(placeholder, &k.to_string()),
        vr: f.vr + f.stride * (k as u32 - 1),
        kind: "Real".into(),
        causality: f.causality.clone(),
        variability: "continuous".into(),
        initial: None,
        description: f.description.replace(placeholder, &k.to_string()),
        attributes: unit.chain(nominal).collect(),
        origin,
    }
}

/// The text of one FMI 2.0 `ScalarVariable`, `index` its 1-based index.
pub fn scalar_xml(out: &mut String, index: usize, v: &Flat) {
    write!(
        out,
        "    <!-- {index} --><ScalarVariable name=\"{}\" valueReference=\"{}\" causality=\"{}\" \
         variability=\"{}\"",
        xml_escape(&v.name),
        v.vr,
        v.causality,
        v.variability
    )
    .unwrap();
    if let Some(initial) = &v.initial {
        write!(out, " initial=\"{initial}\"").unwrap();
    }
    write!(out, "\n      description=\"{}\">\n      <{}", xml_escape(&v.description), v.kind)
        .unwrap();
    for (k, value) in &v.attributes {
        write!(out, " {k}=\"{}\"", xml_escape(value)).unwrap();
    }
    out.push_str("/></ScalarVariable>\n");
}
