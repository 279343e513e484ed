//! The FMU's own reference result, as the FMI layered standard `org.fmi-standard.fmi-ls-ref`
//! (1.0.0-alpha.1, as modelica/Reference-FMUs ship it) lays it out: a manifest
//! `extra/org.fmi-standard.fmi-ls-ref/fmi-ls-manifest.xml` naming `<model>_out.csv` beside it,
//! the output of the default experiment. The CSV is the packaged FMU's run by
//! [`crate::runner`]: the time and every Real output, one column each (the model description's
//! names, quoted as in the Reference-FMUs' CSVs), at every k-th communication point
//! ([`crate::runner::MAX_INTERVALS`]), each number rounded to [`DIGITS`] significant digits
//! (far below the effect of the experiment's tolerance; half the size of exact numbers) in its
//! shortest form.

use crate::documentation::escape;
use crate::model::Experiment;
use crate::runner::Report;
use std::fmt::Write;

/// The significant digits of the CSV's numbers: a relative rounding of at most 5e-10.
pub const DIGITS: usize = 9;

/// The folder of the layered standard in the FMU.
pub const FOLDER: &str = "extra/org.fmi-standard.fmi-ls-ref";

/// The manifest's and the CSV's archive paths and contents.
pub fn files(model_identifier: &str, report: &Report) -> [(String, Vec<u8>); 2] {
    let csv_name = format!("{model_identifier}_out.csv");
    let manifest = manifest(&csv_name, &report.experiment, report.every);
    [
        (format!("{FOLDER}/fmi-ls-manifest.xml"), manifest.into_bytes()),
        (format!("{FOLDER}/{csv_name}"), csv(report).into_bytes()),
    ]
}

fn manifest(csv_name: &str, e: &Experiment, every: usize) -> String {
    let description = format!(
        "Reference results of this FMU: {csv_name} is the output of its default experiment \
         (Co-Simulation, start {} s, stop {} s, tolerance {}, communication step {} s), the \
         time and every Real output at the start and after every {every} communication steps, \
         to {DIGITS} significant digits, computed by fmu-build from the packaged binary",
        e.start, e.stop, e.tolerance, e.step
    );
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiReferences\n    \
         xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n    \
         xmlns:fmi-ls=\"http://fmi-standard.org/fmi-ls-manifest\"\n    \
         fmi-ls:fmi-ls-name=\"org.fmi-standard.fmi-ls-ref\"\n    \
         fmi-ls:fmi-ls-version=\"1.0.0-alpha.1\"\n    \
         fmi-ls:fmi-ls-description=\"{}\">\n    \
         <Related type=\"text/csv\" source=\"{}\" role=\"result\" \
         description=\"Output of the default experiment\"/>\n</fmiReferences>\n",
        escape(&description),
        escape(csv_name)
    )
}

/// The result as CSV: a header of quoted names, then one row per recorded point.
pub fn csv(report: &Report) -> String {
    let mut out = String::from("\"time\"");
    for output in &report.outputs {
        let _ = write!(out, ",\"{}\"", output.name.replace('"', "\"\""));
    }
    out.push('\n');
    for (time, values) in &report.rows {
        out.push_str(&number(*time));
        for &value in values {
            out.push(',');
            out.push_str(&number(value));
        }
        out.push('\n');
    }
    out
}

/// `x` rounded to [`DIGITS`] significant digits, in the shorter of the plain and the exponent
/// form of that rounded value (both read back to the same `f64`).
fn number(x: f64) -> String {
    let rounded: f64 = format!("{x:.*e}", DIGITS - 1).parse().unwrap_or(x);
    let (plain, exponent) = (format!("{rounded}"), format!("{rounded:e}"));
    if exponent.len() < plain.len() {
        exponent
    } else {
        plain
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Output;
    use std::time::Duration;

    fn report() -> Report {
        let output = |name: &str| Output { name: name.into(), value_reference: 0 };
        Report {
            experiment: Experiment { start: 0.0, stop: 2.0, tolerance: 1e-4, step: 0.5 },
            steps: 4,
            wall_time: Duration::ZERO,
            outputs: vec![output("y"), output("a.x[1]")],
            ranges: vec![],
            every: 2,
            rows: vec![
                (0.0, vec![1.0, -2.5e-17]),
                (1.0, vec![0.1 + 0.2, 1.23456789012e300]),
                (2.0, vec![3.0, 0.0]),
            ],
        }
    }

    #[test]
    fn the_csv_has_a_quoted_header_and_exact_numbers() {
        let text = csv(&report());
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], r#""time","y","a.x[1]""#);
        assert_eq!(lines[1], "0,1,-2.5e-17");
        assert_eq!(lines[2], "1,0.3,1.23456789e300");
        assert_eq!(lines.len(), 4);
        for field in lines[1..].iter().flat_map(|l| l.split(',')) {
            let x: f64 = field.parse().unwrap();
            assert_eq!(number(x), field, "round trip");
        }
        assert_eq!(number(1.5753892919241795e-4), "1.57538929e-4");
        assert_eq!(number(44.62656481741533), "44.6265648");
        assert_eq!(number(-0.0061803398874989484), "-0.00618033989");
    }

    #[test]
    fn the_manifest_names_the_csv_as_the_layered_standard_says() {
        let [(manifest_path, manifest), (csv_path, _)] = files("M", &report());
        assert_eq!(manifest_path, "extra/org.fmi-standard.fmi-ls-ref/fmi-ls-manifest.xml");
        assert_eq!(csv_path, "extra/org.fmi-standard.fmi-ls-ref/M_out.csv");
        let manifest = String::from_utf8(manifest).unwrap();
        for needle in [
            "<fmiReferences\n",
            r#"fmi-ls:fmi-ls-name="org.fmi-standard.fmi-ls-ref""#,
            r#"fmi-ls:fmi-ls-version="1.0.0-alpha.1""#,
            r#"<Related type="text/csv" source="M_out.csv" role="result" description="Output of the default experiment"/>"#,
            "after every 2 communication steps",
        ] {
            assert!(manifest.contains(needle), "{needle:?} in {manifest}");
        }
        let mut reader = quick_xml::Reader::from_str(&manifest);
        while !matches!(reader.read_event().unwrap(), quick_xml::events::Event::Eof) {}
    }
}
