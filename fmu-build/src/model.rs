//! Reads what the tool needs from modelDescription.xml: identity, DefaultExperiment, variables.

use crate::error::{Context, Error, Result};
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

/// The parts of an FMI 2.0 model description that packaging and running use.
#[derive(Debug)]
pub struct ModelDescription {
    pub guid: String,
    /// `CoSimulation/@modelIdentifier`: names the binary and the FMU.
    pub model_identifier: String,
    pub experiment: Experiment,
    /// The names of the declared `LogCategories`.
    pub log_categories: Vec<String>,
    variables: Vec<Variable>,
}

/// An output of type Real: what a run records.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Output {
    pub name: String,
    pub value_reference: u32,
}

/// The DefaultExperiment, with startTime defaulting to 0 and the others required.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Experiment {
    pub start: f64,
    pub stop: f64,
    pub tolerance: f64,
    pub step: f64,
}

#[derive(Debug)]
struct Variable {
    name: String,
    value_reference: u32,
    is_real: bool,
    is_output: bool,
}

impl ModelDescription {
    pub fn parse(xml: &str) -> Result<Self> {
        let mut reader = Reader::from_str(xml);
        let mut guid = None;
        let mut model_identifier = None;
        let mut experiment = None;
        let mut variables = Vec::new();
        let mut log_categories = Vec::new();
        // The ScalarVariable being read: its type is the first child element.
        let mut open_variable: Option<Variable> = None;
        loop {
            let event = reader
                .read_event()
                .context(format!("XML error at byte {}", reader.error_position()))?;
            let (element, is_empty) = match &event {
                Event::Start(e) => (e, false),
                Event::Empty(e) => (e, true),
                Event::End(e) if e.local_name().as_ref() == b"ScalarVariable" => {
                    variables.extend(open_variable.take());
                    continue;
                }
                Event::Eof => break,
                _ => continue,
            };
            match element.local_name().as_ref() {
                b"fmiModelDescription" => {
                    let version = required(element, "fmiVersion")?;
                    if version != "2.0" {
                        return Err(Error::new(format!("fmiVersion is {version:?}, not \"2.0\"")));
                    }
                    guid = Some(required(element, "guid")?);
                }
                b"CoSimulation" => model_identifier = Some(required(element, "modelIdentifier")?),
                b"DefaultExperiment" => experiment = Some(Experiment::from_element(element)?),
                b"Category" => log_categories.push(required(element, "name")?),
                b"ScalarVariable" => {
                    let name = required(element, "name")?;
                    let vr = required(element, "valueReference")?;
                    let value_reference = vr.parse().map_err(|_| {
                        Error::new(format!("variable {name}: bad valueReference {vr:?}"))
                    })?;
                    let is_output = optional(element, "causality")?.as_deref() == Some("output");
                    let variable = Variable { name, value_reference, is_real: false, is_output };
                    if is_empty {
                        variables.push(variable);
                    } else {
                        open_variable = Some(variable);
                    }
                }
                type_name => {
                    if let Some(variable) = open_variable.as_mut() {
                        variable.is_real |= type_name == b"Real";
                    }
                }
            }
        }
        Ok(Self {
            guid: guid.ok_or_else(|| Error::new("no fmiModelDescription element"))?,
            model_identifier: model_identifier
                .ok_or_else(|| Error::new("no CoSimulation element: not a co-simulation FMU"))?,
            experiment: experiment.ok_or_else(|| Error::new("no DefaultExperiment element"))?,
            log_categories,
            variables,
        })
    }

    /// The Real outputs, in the order of the model description.
    pub fn outputs(&self) -> Vec<Output> {
        let outputs = self.variables.iter().filter(|v| v.is_real && v.is_output);
        outputs
            .map(|v| Output { name: v.name.clone(), value_reference: v.value_reference })
            .collect()
    }
}

impl Experiment {
    fn from_element(element: &BytesStart) -> Result<Self> {
        let number = |name: &str| -> Result<Option<f64>> {
            optional(element, name)?
                .map(|text| {
                    text.trim().parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| {
                        Error::new(format!("DefaultExperiment: bad {name} {text:?}"))
                    })
                })
                .transpose()
        };
        let require = |name: &str| {
            number(name)?.ok_or_else(|| Error::new(format!("DefaultExperiment lacks {name}")))
        };
        let experiment = Self {
            start: number("startTime")?.unwrap_or(0.0),
            stop: require("stopTime")?,
            tolerance: require("tolerance")?,
            step: require("stepSize")?,
        };
        if experiment.stop <= experiment.start || experiment.step <= 0.0 {
            return Err(Error::new(format!(
                "DefaultExperiment needs startTime < stopTime and stepSize > 0: {experiment:?}"
            )));
        }
        Ok(experiment)
    }
}

fn optional(element: &BytesStart, name: &str) -> Result<Option<String>> {
    let tag = String::from_utf8_lossy(element.local_name().as_ref()).into_owned();
    let attribute = element.try_get_attribute(name).context(format!("{tag}: bad attributes"))?;
    attribute
        .map(|a| a.unescape_value().map(|v| v.into_owned()))
        .transpose()
        .context(format!("{tag}/@{name}"))
}

fn required(element: &BytesStart, name: &str) -> Result<String> {
    optional(element, name)?.ok_or_else(|| {
        let tag = String::from_utf8_lossy(element.local_name().as_ref()).into_owned();
        Error::new(format!("{tag} lacks the attribute {name}"))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A model description of the workspace (the controller's: an FMI 2.0 source as it is
    /// packaged; the pendulum's source is not itself a model description).
    const MODEL: &str = include_str!("../../examples/pd_controller/modelDescription.xml");

    fn minimal(experiment: &str, variables: &str) -> String {
        format!(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{{g}}">
                 <CoSimulation modelIdentifier="M"/>{experiment}
                 <ModelVariables>{variables}</ModelVariables>
               </fmiModelDescription>"#
        )
    }

    #[test]
    fn reads_the_project_model_description() {
        let md = ModelDescription::parse(MODEL).unwrap();
        let attribute = |key: &str| {
            let at = MODEL.find(&format!(" {key}=\"")).unwrap() + key.len() + 3;
            MODEL[at..at + MODEL[at..].find('"').unwrap()].to_owned()
        };
        assert_eq!(md.guid, attribute("guid"));
        assert_eq!(md.model_identifier, attribute("modelIdentifier"));
        let expected = Experiment { start: 0.0, stop: 2.0, tolerance: 1e-4, step: 1e-3 };
        assert_eq!(md.experiment, expected);
        assert_eq!(md.log_categories.len(), MODEL.matches("<Category ").count());
        assert!(md.log_categories.iter().any(|c| c == "logCalls"));
        // Every output of the source is Real: one Output per causality="output".
        assert_eq!(md.outputs().len(), MODEL.matches(r#"causality="output""#).count());
    }

    #[test]
    fn start_time_defaults_to_zero() {
        let xml =
            minimal(r#"<DefaultExperiment stopTime="2" tolerance="1e-6" stepSize="0.5"/>"#, "");
        let md = ModelDescription::parse(&xml).unwrap();
        assert_eq!(md.experiment.start, 0.0);
        assert_eq!(md.experiment.step, 0.5);
    }

    #[test]
    fn rejects_incomplete_or_inconsistent_experiments() {
        for (experiment, needle) in [
            (r#"<DefaultExperiment stopTime="1" tolerance="1e-6"/>"#, "lacks stepSize"),
            (r#"<DefaultExperiment stopTime="x" tolerance="1" stepSize="1"/>"#, "bad stopTime"),
            (
                r#"<DefaultExperiment stopTime="0" tolerance="1" stepSize="1"/>"#,
                "startTime < stopTime",
            ),
            ("", "no DefaultExperiment"),
        ] {
            let error = ModelDescription::parse(&minimal(experiment, "")).unwrap_err();
            assert!(error.to_string().contains(needle), "{error}");
        }
    }

    #[test]
    fn the_outputs_are_the_real_outputs_in_order() {
        let variables = r#"
            <ScalarVariable name="a&amp;b" valueReference="7" causality="output"><Real/></ScalarVariable>
            <ScalarVariable name="n" valueReference="8" causality="output"><Integer/></ScalarVariable>
            <ScalarVariable name="p" valueReference="9" causality="parameter"><Real/></ScalarVariable>
            <ScalarVariable name="y" valueReference="3" causality="output"><Real/></ScalarVariable>"#;
        let experiment = r#"<DefaultExperiment stopTime="1" tolerance="1" stepSize="1"/>"#;
        let md = ModelDescription::parse(&minimal(experiment, variables)).unwrap();
        let output = |name: &str, value_reference| Output { name: name.into(), value_reference };
        assert_eq!(md.outputs(), [output("a&b", 7), output("y", 3)]);
    }

    #[test]
    fn rejects_other_fmi_versions() {
        let xml = MODEL.replace(r#"fmiVersion="2.0""#, r#"fmiVersion="3.0""#);
        assert!(ModelDescription::parse(&xml).is_err());
    }
}
