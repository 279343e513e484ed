//! Generates both model descriptions of this build and the Rust view of them.
//!
//! `modelDescription/modelDescription.xml` is the one source of the FMU interface: one
//! description of the model in which the arrays of the point masses and their dimension,
//! the structural parameter `n_masses`, are first-class (`build/interface.rs` reads it and
//! describes its form). From it, for the `n_masses` of the build, read from the environment
//! variable `FIBRE_PENDULUM_N_MASSES` (unset: the source's start value of `n_masses`, 10):
//!
//! - `build/fmi2.rs`: the FMI 2.0 description, the source's flattening for that `n_masses`
//!   (the arrays' scalars `fibre<f>.mass[j].{x, y, v_x, v_y}`, `der(...)` and the fibre
//!   points `fibre<f>.<x|y>[i]`, the start value of `n_masses`, `numberOfEventIndicators`
//!   `2 (n + 1)`), and its `ModelStructure` (outputs, derivatives, initial unknowns) from
//!   the dependencies declared in the workspace crate `fibre-pendulum-structure`
//!   (`model-structure/`: the chains, the outputs, the calculated parameters, the fibre
//!   grid), which the library uses as well; the GUID: the source's for its own `n_masses`,
//!   else one derived from it and `n_masses`, so a master never mixes a variant's XML with
//!   another variant's binary. Written to `$OUT_DIR/modelDescription.xml` (fmu-build packages
//!   exactly that file).
//! - the Rust view of the FMI 2.0 description, by the workspace's generator (`fmi-codegen`,
//!   which the controller FMU's build script uses as well): `$OUT_DIR/model_description.rs`
//!   with the GUID, the log categories, one `vr::NAME` constant per variable, the variable
//!   table and the continuous states; `$OUT_DIR/layout.rs` adds `N_MASSES`, and
//!   `$OUT_DIR/outputs.rs` (`build/fmi2.rs`, `outputs`) what each output is, from the source's
//!   declarations (`src/outputs.rs` evaluates them).
//! - `build/fmi3.rs`: the FMI 3.0 description (`$OUT_DIR/fmi3/modelDescription.xml`, the same
//!   for any `n_masses`: the arrays' dimension is the structural parameter) and its Rust view
//!   `$OUT_DIR/arrays.rs`, the description with arrays beside the variable table
//!   (`fmi_export::table::Arrays`: the arrays and the scalars it declares beyond the table's,
//!   which of those it keeps, the state vector, the instantiation token).
//!
//! The library includes the views, so the binary's tables and the packaged XML come from one
//! generation step and cannot disagree. The FMU's icon, drawn from the same description,
//! goes to `$OUT_DIR/fmu/icon.png` (`build/icon.rs`; fmu-build packages it).

#[path = "build/fmi2.rs"]
mod fmi2;
#[path = "build/fmi3.rs"]
mod fmi3;
#[path = "build/icon.rs"]
mod icon;
#[path = "build/interface.rs"]
mod interface;
#[path = "build/png.rs"]
mod png;

use std::{env, fs, path::PathBuf};

const XML: &str = "modelDescription/modelDescription.xml";
/// Selects the number of point masses per fibre of a variant build.
const N_MASSES_ENV: &str = "FIBRE_PENDULUM_N_MASSES";
/// Largest `n_masses` (the `max` of its declaration is checked against it).
const MAX_MASSES: usize = 50;

/// The GUID of the variant with `n` masses of the source with GUID `source` (a UUID derived
/// from both, [`fmi_codegen::derived_guid`]).
fn variant_guid(source: &str, n: usize) -> String {
    fmi_codegen::derived_guid(&format!("{source} n_masses={n}"))
}

fn check(desc: &fmi_codegen::Description, n: usize) {
    assert_eq!(desc.derivatives.len(), 8 * n + 2, "one state derivative per state");
    assert_eq!(desc.event_indicators, 2 * (n + 1), "one event indicator per segment");
}

fn main() {
    println!("cargo:rerun-if-changed={XML}");
    println!("cargo:rerun-if-changed=build.rs");
    for file in ["fmi2", "fmi3", "icon", "interface", "png"] {
        println!("cargo:rerun-if-changed=build/{file}.rs");
    }
    println!("cargo:rerun-if-env-changed={N_MASSES_ENV}");
    let text = fs::read_to_string(XML).unwrap_or_else(|e| panic!("cannot read {XML}: {e}"));
    let source = interface::Source::parse(&text);
    let default_n = source.default_n();
    let max = source.dimension().attribute("max").and_then(|m| m.parse::<usize>().ok());
    assert_eq!(max, Some(MAX_MASSES), "{XML}: the max of n_masses");
    let n = match env::var(N_MASSES_ENV) {
        Ok(s) => s.trim().parse::<usize>().ok().filter(|n| *n <= MAX_MASSES).unwrap_or_else(|| {
            panic!("{N_MASSES_ENV} = {s:?}: expected an integer in 0..={MAX_MASSES}")
        }),
        Err(_) => default_n,
    };
    let guid = if n == default_n { source.guid.clone() } else { variant_guid(&source.guid, n) };
    let variables = source.flatten(n);
    let structure = fmi2::structure(&source, n, &variables);
    let out_dir = PathBuf::from(env::var_os("OUT_DIR").unwrap());
    let xml = fmi2::xml(&source, n, &guid, &variables, &structure);
    fs::write(out_dir.join("modelDescription.xml"), xml).expect("cannot write the XML");
    let desc = fmi2::codegen(&source, n, &guid, &variables, &structure);
    fmi_codegen::check(&desc);
    fs::write(out_dir.join("model_description.rs"), fmi_codegen::rust_view(&desc))
        .expect("cannot write the generated model description");
    check(&desc, n);
    fs::write(out_dir.join("outputs.rs"), fmi2::outputs(&source, &variables))
        .expect("cannot write the outputs' table");
    // The FMI 3.0 description, any n: its structure is that of the source's own n_masses.
    let own = source.flatten(default_n);
    fmi3::write(&source, &own, &fmi2::structure(&source, default_n, &own), &out_dir);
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
