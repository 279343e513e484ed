//! The icon the build script draws (`build/icon.rs`, `build/png.rs`): a build script's own unit
//! tests do not run, so they are compiled and run here.

#[path = "../build/icon.rs"]
mod icon;
#[path = "../build/png.rs"]
mod png;

use icon::Geometry;

fn variable(name: &str, start: &str) -> fmi_codegen::Variable {
    fmi_codegen::Variable { name: name.into(), start: Some(start.into()), ..Default::default() }
}

#[test]
fn reads_the_geometry_of_the_model_description() {
    // The FMI 2.0 description the build script generates (and draws the icon from).
    let variables = fmi_codegen::parse(fibre_pendulum::model_description::XML).variables;
    let geometry = icon::geometry(&variables).unwrap();
    assert_eq!(geometry, Geometry { a: 1.2, d: 0.75, l: 1.0, n_masses: 10 });
    let d_beyond_l: Vec<_> = variables
        .iter()
        .map(|v| if v.name == "d" { variable("d", "1.5") } else { v.clone() })
        .collect();
    assert!(icon::geometry(&d_beyond_l).unwrap_err().contains("cannot draw"));
    assert!(icon::geometry(&[variable("a", "1")]).unwrap_err().contains("\"d\""));
}
