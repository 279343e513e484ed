//! The FMI 3.0 FMU of a model, packaged beside the FMI 2.0 one from the same libraries (they
//! export both the fmi2* and the fmi3* functions) with the package's FMI 3.0 model description
//! (assets.rs). The archive is written by the same
//! code as the FMI 2.0 one ([`crate::package`], [`Standard::Fmi3`]: platform tuples as
//! folders, the icon under `terminalsAndIcons/`).

use crate::error::{Context, Error, Result};
use crate::package::{self, Binary, Content, File, Standard};
use quick_xml::events::Event;
use quick_xml::Reader;
use std::path::{Path, PathBuf};

/// What packaging needs of an FMI 3.0 model description.
#[derive(Debug, PartialEq, Eq)]
pub struct Description {
    pub instantiation_token: String,
    /// The `modelIdentifier` of `CoSimulation` (and `ModelExchange`, which must agree).
    pub model_identifier: String,
}

impl Description {
    pub fn parse(xml: &str) -> Result<Self> {
        let mut reader = Reader::from_str(xml);
        let (mut token, mut identifiers) = (None, Vec::new());
        loop {
            let event = reader
                .read_event()
                .context(format!("XML error at byte {}", reader.error_position()))?;
            let element = match &event {
                Event::Start(e) | Event::Empty(e) => e,
                Event::Eof => break,
                _ => continue,
            };
            let attribute = |name: &str| -> Result<Option<String>> {
                let a = element.try_get_attribute(name).context("bad attributes")?;
                a.map(|a| a.unescape_value().map(|v| v.into_owned()))
                    .transpose()
                    .context(format!("attribute {name}"))
            };
            match element.local_name().as_ref() {
                b"fmiModelDescription" => {
                    let version = attribute("fmiVersion")?.unwrap_or_default();
                    if version != "3.0" {
                        return Err(Error::new(format!("fmiVersion is {version:?}, not \"3.0\"")));
                    }
                    token = attribute("instantiationToken")?;
                }
                b"ModelExchange" | b"CoSimulation" => {
                    identifiers.extend(attribute("modelIdentifier")?);
                }
                _ => {}
            }
        }
        let instantiation_token =
            token.ok_or_else(|| Error::new("no fmiModelDescription with an instantiationToken"))?;
        let model_identifier =
            identifiers.first().cloned().ok_or_else(|| Error::new("no CoSimulation element"))?;
        if identifiers.iter().any(|i| *i != model_identifier) {
            return Err(Error::new(format!("the modelIdentifiers differ: {identifiers:?}")));
        }
        Ok(Self { instantiation_token, model_identifier })
    }
}

/// The FMI 3.0 FMU beside the FMI 2.0 one at `fmi2`: `X.fmu` → `X-fmi3.fmu`.
pub fn path_beside(fmi2: &Path) -> PathBuf {
    let stem = fmi2.file_stem().map_or_else(Default::default, |s| s.to_string_lossy());
    fmi2.with_file_name(format!("{stem}-fmi3.fmu"))
}

/// Packages the FMI 3.0 FMU of `xml` with `binaries` (the FMI 2.0 FMU's icon and further
/// files, its own documentation page) at `out`; the model identifier must be the FMI 2.0 one (`expected`), the
/// name of the libraries.
pub fn write_fmu(
    out: &Path,
    xml: &str,
    expected: &str,
    extras: (Option<&[u8]>, Option<&[u8]>),
    files: &[File],
    binaries: &[Binary],
) -> Result<Description> {
    let description = Description::parse(xml).context("the FMI 3.0 model description")?;
    if description.model_identifier != expected {
        return Err(Error::new(format!(
            "the FMI 3.0 modelIdentifier {} is not the FMI 2.0 one, {expected}, the name of the \
             library",
            description.model_identifier
        )));
    }
    let (icon, documentation) = extras;
    let content = Content { model_description: xml.as_bytes(), icon, documentation, files };
    package::write_fmu(out, Standard::Fmi3, &content, expected, binaries)?;
    Ok(description)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_token_and_identifier_of_fmi3_only() {
        let xml = r#"<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="{t}">
              <ModelExchange modelIdentifier="M"/><CoSimulation modelIdentifier="M"/>
            </fmiModelDescription>"#;
        let d = Description::parse(xml).unwrap();
        assert_eq!((d.instantiation_token.as_str(), d.model_identifier.as_str()), ("{t}", "M"));
        let fmi2 = xml.replace("3.0", "2.0");
        assert!(Description::parse(&fmi2).unwrap_err().to_string().contains("not \"3.0\""));
        let split = xml
            .replace(r#"CoSimulation modelIdentifier="M""#, r#"CoSimulation modelIdentifier="N""#);
        assert!(Description::parse(&split).unwrap_err().to_string().contains("differ"));
    }

    #[test]
    fn the_fmi3_fmu_is_named_after_the_fmi2_one() {
        let p = path_beside(Path::new("/t/fmu/M.fmu"));
        assert_eq!(p, PathBuf::from("/t/fmu/M-fmi3.fmu"));
    }
}
