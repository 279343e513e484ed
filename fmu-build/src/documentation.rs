//! The FMU's documentation (`documentation/index.html`), generated from the same
//! modelDescription.xml that is packaged (FMI 2.0 or FMI 3.0: each FMU's page describes its own
//! version's variables, value references, arrays and capabilities), so it cannot drift from it.
//! The prose that is not in the XML (what the model is, how to cite it) comes from the model
//! package's assets (`fmu/model.html`, `fmu/citation.html`: [`Prose`]); a part of it that
//! holds for one version only is marked `<fmi2>...</fmi2>` or `<fmi3>...</fmi3>`
//! ([`for_version`]).

use crate::error::{Context, Error, Result};
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;
use std::fmt::Write;

/// The model package's static HTML, inserted as it stands (without a leading comment).
#[derive(Debug, Clone, Copy, Default)]
pub struct Prose<'a> {
    /// What the model is: after the identity table.
    pub model: &'a str,
    /// How to cite it: after the capability flags.
    pub citation: &'a str,
}

/// An element's attributes in document order, unescaped.
type Attributes = Vec<(String, String)>;

/// Everything of the model description that the documentation shows.
#[derive(Debug, Default)]
pub struct Description {
    /// `fmiVersion`: `2.0` or `3.0`.
    version: String,
    model: Attributes,
    co_simulation: Attributes,
    model_exchange: bool,
    experiment: Attributes,
    units: Vec<Unit>,
    pub variables: Vec<Variable>,
}

#[derive(Debug, Default)]
struct Unit {
    name: String,
    base: Attributes,
    display: Vec<String>,
}

/// One variable (an FMI 2.0 ScalarVariable with the attributes of its type element, an FMI 3.0
/// variable element with its own).
#[derive(Debug, Default)]
pub struct Variable {
    pub name: String,
    value_reference: String,
    causality: String,
    variability: String,
    description: String,
    /// Real, Integer, Boolean, String or Enumeration; FMI 3.0: Float64, Int32, UInt64, ...
    kind: String,
    typed: Attributes,
    /// FMI 3.0 `Dimension`s: the value reference of a structural parameter or a fixed size.
    dimensions: Vec<Dimension>,
}

#[derive(Debug)]
enum Dimension {
    Reference(String),
    Start(String),
}

/// The FMI 3.0 variable elements.
const FMI3_TYPES: [&[u8]; 14] = [
    b"Float32",
    b"Float64",
    b"Int8",
    b"UInt8",
    b"Int16",
    b"UInt16",
    b"Int32",
    b"UInt32",
    b"Int64",
    b"UInt64",
    b"Boolean",
    b"String",
    b"Binary",
    b"Enumeration",
];

fn attributes(element: &BytesStart) -> Result<Attributes> {
    let tag = String::from_utf8_lossy(element.local_name().as_ref()).into_owned();
    element
        .attributes()
        .map(|attribute| {
            let attribute = attribute.context(format!("{tag}: bad attribute"))?;
            let key = String::from_utf8_lossy(attribute.key.local_name().as_ref()).into_owned();
            let value = attribute.unescape_value().context(format!("{tag}/@{key}"))?;
            Ok((key, value.into_owned()))
        })
        .collect()
}

fn get<'a>(attributes: &'a Attributes, name: &str) -> Option<&'a str> {
    attributes.iter().find(|(key, _)| key == name).map(|(_, value)| value.as_str())
}

impl Variable {
    fn attribute(&self, name: &str) -> Option<&str> {
        get(&self.typed, name)
    }
}

impl Description {
    pub fn parse(xml: &str) -> Result<Self> {
        let mut reader = Reader::from_str(xml);
        let mut description = Self::default();
        let mut in_variable = false;
        loop {
            let event = reader
                .read_event()
                .context(format!("XML error at byte {}", reader.error_position()))?;
            let element = match &event {
                Event::Start(e) | Event::Empty(e) => e,
                Event::End(e) if e.local_name().as_ref() == b"ScalarVariable" => {
                    in_variable = false;
                    continue;
                }
                Event::End(e)
                    if description.version == "3.0"
                        && FMI3_TYPES.contains(&e.local_name().as_ref()) =>
                {
                    in_variable = false;
                    continue;
                }
                Event::Eof => break,
                _ => continue,
            };
            let tag = element.local_name();
            match tag.as_ref() {
                b"fmiModelDescription" => {
                    description.model = attributes(element)?;
                    description.version = description.model("fmiVersion").to_owned();
                }
                b"CoSimulation" => description.co_simulation = attributes(element)?,
                b"ModelExchange" => description.model_exchange = true,
                b"DefaultExperiment" => description.experiment = attributes(element)?,
                b"Unit" => description.units.push(Unit {
                    name: get(&attributes(element)?, "name").unwrap_or_default().to_owned(),
                    ..Unit::default()
                }),
                b"BaseUnit" => {
                    if let Some(unit) = description.units.last_mut() {
                        unit.base = attributes(element)?;
                    }
                }
                b"DisplayUnit" => {
                    if let Some(unit) = description.units.last_mut() {
                        let a = attributes(element)?;
                        let factor = get(&a, "factor").unwrap_or("1");
                        let name = get(&a, "name").unwrap_or_default();
                        unit.display.push(format!("{name} (factor {factor})"));
                    }
                }
                b"ScalarVariable" => {
                    let a = attributes(element)?;
                    let text = |name, default: &str| get(&a, name).unwrap_or(default).to_owned();
                    description.variables.push(Variable {
                        name: get(&a, "name")
                            .ok_or_else(|| Error::new("ScalarVariable lacks a name"))?
                            .to_owned(),
                        value_reference: text("valueReference", ""),
                        causality: text("causality", "local"),
                        variability: text("variability", "continuous"),
                        description: text("description", ""),
                        ..Variable::default()
                    });
                    in_variable = matches!(event, Event::Start(_));
                }
                kind if description.version == "3.0" && FMI3_TYPES.contains(&kind) => {
                    if in_variable {
                        continue; // the start of a Binary or String variable
                    }
                    let a = attributes(element)?;
                    let text = |name, default: &str| get(&a, name).unwrap_or(default).to_owned();
                    let own = ["name", "valueReference", "causality", "variability", "description"];
                    description.variables.push(Variable {
                        name: get(&a, "name")
                            .ok_or_else(|| Error::new("a variable lacks a name"))?
                            .to_owned(),
                        value_reference: text("valueReference", ""),
                        causality: text("causality", "local"),
                        variability: text("variability", "continuous"),
                        description: text("description", ""),
                        kind: String::from_utf8_lossy(kind).into_owned(),
                        typed: a
                            .iter()
                            .filter(|(k, _)| !own.contains(&k.as_str()))
                            .cloned()
                            .collect(),
                        dimensions: Vec::new(),
                    });
                    in_variable = matches!(event, Event::Start(_));
                }
                b"Dimension" if in_variable => {
                    let a = attributes(element)?;
                    let dimension = match (get(&a, "valueReference"), get(&a, "start")) {
                        (Some(vr), _) => Dimension::Reference(vr.to_owned()),
                        (None, Some(start)) => Dimension::Start(start.to_owned()),
                        (None, None) => return Err(Error::new("a Dimension without a size")),
                    };
                    if let Some(variable) = description.variables.last_mut() {
                        variable.dimensions.push(dimension);
                    }
                }
                kind @ (b"Real" | b"Integer" | b"Boolean" | b"String" | b"Enumeration")
                    if in_variable =>
                {
                    if let Some(variable) = description.variables.last_mut() {
                        variable.kind = String::from_utf8_lossy(kind).into_owned();
                        variable.typed = attributes(element)?;
                    }
                }
                _ => {}
            }
        }
        if description.model.is_empty() {
            return Err(Error::new("no fmiModelDescription element"));
        }
        Ok(description)
    }

    fn model(&self, name: &str) -> &str {
        get(&self.model, name).unwrap_or_default()
    }

    /// The complete, self-contained page; `icon` (a PNG) is embedded as a data URI.
    pub fn html(&self, icon: Option<&[u8]>, prose: Prose) -> String {
        let name = escape(self.model("modelName"));
        let kinds = match (self.model_exchange, self.co_simulation.is_empty()) {
            (true, false) => "Model Exchange and Co-Simulation",
            (true, true) => "Model Exchange",
            (false, _) => "Co-Simulation",
        };
        let icon = icon.map_or_else(String::new, |icon| {
            format!(
                "<img class=\"icon\" alt=\"The system at its default geometry\" width=\"128\" \
                 height=\"128\" src=\"data:image/png;base64,{}\"/>\n",
                base64(icon)
            )
        });
        let mut html = String::new();
        let w = &mut html;
        let _ = write!(
            w,
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n\
             <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n\
             <title>{name}: FMI {} FMU ({kinds})</title>\n<style>{STYLE}</style>\n\
             </head>\n<body>\n<header>\n{icon}<h1>{name}</h1>\n<p class=\"lead\">{}</p>\n\
             </header>\n",
            escape(&self.version),
            escape(self.model("description")),
        );
        self.write_identity(w);
        w.push_str(&for_version(without_leading_comment(prose.model), &self.version));
        self.write_variables(w);
        self.write_units(w);
        self.write_experiment(w);
        self.write_capabilities(w);
        w.push_str(&for_version(without_leading_comment(prose.citation), &self.version));
        let _ = write!(
            w,
            "<footer>Generated by {} from modelDescription.xml.</footer>\n</body>\n</html>\n",
            escape(self.model("generationTool"))
        );
        html
    }

    fn write_identity(&self, w: &mut String) {
        w.push_str("<section id=\"identity\">\n<h2>Identity</h2>\n<table class=\"pairs\">\n");
        let keys = ["fmiVersion", "version", "guid", "instantiationToken", "author", "license"];
        for key in keys.into_iter().chain(["generationTool"]) {
            if let Some(value) = get(&self.model, key) {
                let _ =
                    writeln!(w, "<tr><th>{key}</th><td><code>{}</code></td></tr>", escape(value));
            }
        }
        if let Some(id) = get(&self.co_simulation, "modelIdentifier") {
            let folder = if self.version == "3.0" { "x86_64-linux" } else { "linux64" };
            let _ = writeln!(
                w,
                "<tr><th>modelIdentifier</th><td><code>{}</code> (binary \
                 <code>binaries/{folder}/{0}.so</code>)</td></tr>",
                escape(id)
            );
        }
        w.push_str("</table>\n</section>\n");
    }

    fn write_variables(&self, w: &mut String) {
        let what = if self.version == "3.0" {
            "variables of the model description, in its order (ModelStructure refers to them by \
             value reference, vr). An array's type gives its dimensions: the structural \
             parameter that sizes it (its current value; set in Configuration Mode) or a fixed \
             size; its start, min and max hold for every element"
        } else {
            "ScalarVariables of the model description, in its order (index = position, as \
             ModelStructure counts)"
        };
        let _ = write!(
            w,
            "<section id=\"variables\">\n<h2>Variables</h2>\n<p>All {} {what}.</p>\n\
             <div class=\"scroll\"><table class=\"variables\">\n<thead><tr><th>#</th><th>name</th>\
             <th>vr</th><th>causality</th><th>variability</th><th>type</th><th>unit</th>\
             <th>start</th><th>min</th><th>max</th><th>description</th></tr></thead>\n<tbody>\n",
            self.variables.len()
        );
        for (index, v) in self.variables.iter().enumerate() {
            let cell = |name| v.attribute(name).map(escape).unwrap_or_default();
            let unit = match (v.attribute("unit"), v.attribute("displayUnit")) {
                (Some(unit), Some(display)) if display != unit => {
                    format!("{} (display {})", escape(unit), escape(display))
                }
                (Some(unit), _) => escape(unit),
                (None, _) => String::new(),
            };
            let _ = writeln!(
                w,
                "<tr id=\"var-{}\"><td>{}</td><td><code>{}</code></td><td>{}</td><td>{}</td>\
                 <td>{}</td><td>{}</td><td>{unit}</td><td>{}</td><td>{}</td><td>{}</td>\
                 <td>{}</td></tr>",
                escape(&v.name).replace(['[', ']'], "_"),
                index + 1,
                escape(&v.name),
                escape(&v.value_reference),
                escape(&v.causality),
                escape(&v.variability),
                self.kind(v),
                cell("start"),
                cell("min"),
                cell("max"),
                escape(&v.description),
            );
        }
        w.push_str("</tbody>\n</table></div>\n</section>\n");
    }

    /// The type of `v`, with its FMI 3.0 dimensions: `Float64[n_masses]`.
    fn kind(&self, v: &Variable) -> String {
        let mut kind = escape(&v.kind);
        for d in &v.dimensions {
            let size = match d {
                Dimension::Start(n) => n.as_str(),
                Dimension::Reference(vr) => self
                    .variables
                    .iter()
                    .find(|p| p.value_reference == *vr && p.dimensions.is_empty())
                    .map_or(vr.as_str(), |p| p.name.as_str()),
            };
            kind.push_str(&format!("[{}]", escape(size)));
        }
        kind
    }

    fn write_units(&self, w: &mut String) {
        if self.units.is_empty() {
            return;
        }
        w.push_str(
            "<section id=\"units\">\n<h2>Units</h2>\n<table>\n<thead><tr><th>unit</th>\
             <th>SI base units (exponents)</th><th>display units</th></tr></thead>\n<tbody>\n",
        );
        for unit in &self.units {
            let base: Vec<String> =
                unit.base.iter().map(|(k, v)| format!("{}^{}", escape(k), escape(v))).collect();
            let _ = writeln!(
                w,
                "<tr><td><code>{}</code></td><td>{}</td><td>{}</td></tr>",
                escape(&unit.name),
                base.join(" "),
                escape(&unit.display.join(", "))
            );
        }
        w.push_str("</tbody>\n</table>\n</section>\n");
    }

    fn write_experiment(&self, w: &mut String) {
        w.push_str("<section id=\"experiment\">\n<h2>Default experiment</h2>\n");
        if self.experiment.is_empty() {
            w.push_str("<p>The model description declares none.</p>\n</section>\n");
            return;
        }
        w.push_str("<table class=\"pairs\">\n");
        for (key, value) in &self.experiment {
            let unit = if key == "tolerance" { "" } else { " s" };
            let _ =
                writeln!(w, "<tr><th>{}</th><td>{}{unit}</td></tr>", escape(key), escape(value));
        }
        w.push_str("</table>\n</section>\n");
    }

    fn write_capabilities(&self, w: &mut String) {
        w.push_str(
            "<section id=\"capabilities\">\n<h2>Capability flags (CoSimulation)</h2>\n\
             <table class=\"pairs\">\n",
        );
        for (key, value) in &self.co_simulation {
            if key != "modelIdentifier" {
                let _ = writeln!(w, "<tr><th>{}</th><td>{}</td></tr>", escape(key), escape(value));
            }
        }
        w.push_str("</table>\n</section>\n");
    }
}

const STYLE: &str = "
body{font-family:system-ui,-apple-system,'Segoe UI',Roboto,sans-serif;line-height:1.5;color:#1d2330;
background:#fff;max-width:72rem;margin:0 auto;padding:1rem 1.5rem 3rem}
header{display:flex;flex-wrap:wrap;align-items:center;gap:0 1.5rem;border-bottom:2px solid #1c4085}
header h1{margin:0.5rem 0;color:#1c4085}
.lead{flex-basis:100%;font-size:1.05rem}
.icon{border:1px solid #d5dbe6;border-radius:6px}
h2{color:#1c4085;border-bottom:1px solid #d5dbe6;margin-top:2rem}
h3{margin-bottom:0.3rem}
pre{background:#f4f6fa;border:1px solid #d5dbe6;border-radius:4px;padding:0.6rem 0.8rem;overflow-x:auto}
code,pre{font-family:ui-monospace,'DejaVu Sans Mono',Menlo,Consolas,monospace;font-size:0.9em}
table{border-collapse:collapse;font-size:0.9rem}
th,td{border:1px solid #d5dbe6;padding:0.2rem 0.5rem;text-align:left;vertical-align:top}
thead th{background:#e8edf6;position:sticky;top:0}
table.pairs th{background:#f4f6fa;font-weight:600}
tbody tr:nth-child(even){background:#f9fafc}
.scroll{overflow-x:auto}
blockquote{border-left:4px solid #1c4085;margin:0.5rem 0;padding:0.2rem 1rem;background:#f4f6fa}
footer{margin-top:2rem;color:#5b6475;font-size:0.85rem}
";

/// The prose `html` for the FMI `version` of the page: the parts marked
/// `<fmiN>...</fmiN>` (N = 2, 3) are kept, without the marks, where N is the page's version,
/// and dropped, with one line break that follows the closing mark, elsewhere.
pub fn for_version(html: &str, version: &str) -> String {
    let own = if version == "3.0" { "fmi3" } else { "fmi2" };
    let mut out = String::with_capacity(html.len());
    let mut rest = html;
    while let Some(at) = rest.find("<fmi") {
        let tag = &rest[at + 1..];
        let Some(name) = ["fmi2>", "fmi3>"].iter().find(|t| tag.starts_with(**t)) else {
            out.push_str(&rest[..at + 4]);
            rest = &rest[at + 4..];
            continue;
        };
        let name = &name[..4];
        out.push_str(&rest[..at]);
        let inner_start = at + 2 + name.len();
        let close = format!("</{name}>");
        let end = rest[inner_start..].find(&close).map_or(rest.len(), |e| inner_start + e);
        if name == own {
            out.push_str(&rest[inner_start..end]);
            rest = rest.get(end + close.len()..).unwrap_or("");
        } else {
            rest = rest.get(end + close.len()..).unwrap_or("");
            rest = rest.strip_prefix('\n').unwrap_or(rest);
        }
    }
    out.push_str(rest);
    out
}

/// The static HTML without its leading comment (a note for whoever edits the file).
fn without_leading_comment(html: &str) -> &str {
    match html.strip_prefix("<!--").and_then(|rest| rest.split_once("-->")) {
        Some((_, rest)) => rest.trim_start(),
        None => html,
    }
}

/// Escapes text for HTML element content and double- or single-quoted attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// Standard base64 with padding (RFC 4648), for the embedded icon.
fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for group in bytes.chunks(3) {
        let n = group.iter().enumerate().fold(0u32, |n, (i, &b)| n | u32::from(b) << (16 - 8 * i));
        for i in 0..4 {
            if i <= group.len() {
                out.push(char::from(ALPHABET[(n >> (18 - 6 * i)) as usize & 63]));
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A model description of the workspace (the controller's: an FMI 2.0 source as it is
    /// packaged; the pendulum's source is not itself a model description).
    const MODEL: &str = include_str!("../../examples/pd_controller/modelDescription.xml");

    fn project() -> Description {
        Description::parse(MODEL).unwrap()
    }

    /// The ScalarVariable names of the XML, found independently of `Description::parse`.
    fn names_in_xml() -> Vec<String> {
        MODEL
            .split("<ScalarVariable name=\"")
            .skip(1)
            .map(|rest| rest[..rest.find('"').unwrap()].replace("&lt;", "<").replace("&amp;", "&"))
            .collect()
    }

    #[test]
    fn the_page_lists_every_variable_of_the_xml() {
        let names = names_in_xml();
        assert!(names.len() >= 6, "{} variables", names.len());
        let description = project();
        let parsed: Vec<_> = description.variables.iter().map(|v| v.name.clone()).collect();
        assert_eq!(parsed, names);
        let html = description.html(Some(b"png"), PROSE);
        for (index, name) in names.iter().enumerate() {
            let row = format!(
                "<tr id=\"var-{}\"><td>{}</td><td><code>{}</code></td>",
                name.replace(['[', ']'], "_"),
                index + 1,
                escape(name)
            );
            assert!(html.contains(&row), "no row for {name}");
        }
        assert_eq!(html.matches("<tr id=\"var-").count(), names.len());
        // Units, start values, bounds and descriptions come along.
        assert!(html.contains("<td>m</td><td>0.05</td><td>0</td><td></td>"));
        assert!(html.contains("rad (display deg)"));
        assert!(html.contains("|x| &lt;= x_max"), "descriptions are unescaped, then escaped again");
    }

    const PROSE: Prose = Prose {
        model: "<!-- a note -->\n<section id=\"system\">\n<p>What it is.</p>\n</section>\n",
        citation: "<section id=\"citation\"><p>Cite it.</p></section>\n",
    };

    #[test]
    fn the_page_has_the_prose_experiment_capabilities_and_citation() {
        let html = project().html(Some(&[0x89, b'P', b'N', b'G']), PROSE);
        let name = get(&project().model, "modelName").unwrap().to_owned();
        let guid = get(&project().model, "guid").unwrap().to_owned();
        for needle in [
            format!("<title>{name}: FMI 2.0 FMU (Co-Simulation)</title>"),
            "<section id=\"system\">\n<p>What it is.</p>\n</section>\n<section id=\"variables\">"
                .into(),
            "</section>\n<section id=\"citation\"><p>Cite it.</p></section>\n<footer>".into(),
            "<tr><th>stopTime</th><td>2 s</td></tr>".into(),
            "<tr><th>tolerance</th><td>1e-4</td></tr>".into(),
            "<tr><th>canHandleVariableCommunicationStepSize</th><td>true</td></tr>".into(),
            "<tr><th>canRunAsynchronuously</th><td>false</td></tr>".into(),
            guid,
            "src=\"data:image/png;base64,iVBORw==\"".into(),
        ] {
            assert!(html.contains(&needle), "missing {needle:?}");
        }
        assert!(!html.contains("<!--"), "the static files' notes stay out of the page");
    }

    #[test]
    fn a_co_simulation_fmu_without_an_icon_says_so() {
        let xml = r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g}">
            <CoSimulation modelIdentifier="M"/></fmiModelDescription>"#;
        let html = Description::parse(xml).unwrap().html(None, PROSE);
        assert!(html.contains("<title>M: FMI 2.0 FMU (Co-Simulation)</title>"));
        assert!(!html.contains("<img"));
    }

    #[test]
    fn the_page_is_well_formed_and_self_contained() {
        let html = project().html(Some(b"png"), PROSE);
        let mut reader = Reader::from_str(&html);
        let mut depth = 0i32;
        loop {
            match reader.read_event() {
                Ok(Event::Start(_)) => depth += 1,
                Ok(Event::End(_)) => depth -= 1,
                Ok(Event::Eof) => break,
                Ok(_) => {}
                Err(error) => panic!("not well-formed at {}: {error}", reader.error_position()),
            }
        }
        assert_eq!(depth, 0);
        for external in ["http:", "https:", "<link", "<script", "@import", "url("] {
            assert!(!html.contains(external), "external resource {external:?}");
        }
    }

    #[test]
    fn an_fmi3_page_describes_its_own_version_and_arrays() {
        let xml = r#"<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="{t}">
            <CoSimulation modelIdentifier="M" hasEventMode="false"/>
            <ModelVariables>
              <UInt64 name="n" valueReference="7" causality="structuralParameter" variability="fixed" start="3"/>
              <Float64 name="x" valueReference="8" causality="output" unit="m" description="a &lt; b">
                <Dimension valueReference="7"/>
              </Float64>
              <Float64 name="y" valueReference="9"><Dimension start="2"/></Float64>
            </ModelVariables>
          </fmiModelDescription>"#;
        let prose = Prose {
            model: "<p>a<fmi2>2</fmi2><fmi3>3</fmi3></p>\n<fmi2><p>two</p></fmi2>\n",
            citation: "",
        };
        let html = Description::parse(xml).unwrap().html(None, prose);
        for needle in [
            "<title>M: FMI 3.0 FMU (Co-Simulation)</title>",
            "<tr><th>instantiationToken</th><td><code>{t}</code></td></tr>",
            "<code>binaries/x86_64-linux/M.so</code>",
            "<td>structuralParameter</td><td>fixed</td><td>UInt64</td><td></td><td>3</td>",
            "<td>output</td><td>continuous</td><td>Float64[n]</td><td>m</td>",
            "<td>Float64[2]</td>",
            "<td>a &lt; b</td>",
            "<p>a3</p>\n<section id=\"variables\">",
            "<tr><th>hasEventMode</th><td>false</td></tr>",
        ] {
            assert!(html.contains(needle), "missing {needle:?}");
        }
        assert!(!html.contains("two"), "the FMI 2.0 part of the prose stays out");
        assert_eq!(html.matches("<tr id=\"var-").count(), 3);
    }

    #[test]
    fn the_prose_keeps_the_parts_of_its_version() {
        let html = "a<fmi2>b</fmi2><fmi3>c</fmi3>d\n<fmi3>e</fmi3>\nf <fmix>";
        assert_eq!(for_version(html, "2.0"), "abd\nf <fmix>");
        assert_eq!(for_version(html, "3.0"), "acd\ne\nf <fmix>");
    }

    #[test]
    fn escapes_and_encodes() {
        assert_eq!(escape(r#"a<b & "c" 'd'>"#), "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
        assert_eq!(base64(b""), "");
        assert_eq!(base64(b"f"), "Zg==");
        assert_eq!(base64(b"fo"), "Zm8=");
        assert_eq!(base64(b"foobar"), "Zm9vYmFy");
    }
}
