//! The controller's Rust view of `modelDescription.xml` (GUID, log categories, value
//! references, variable table), written to `$OUT_DIR/model_description.rs` by the
//! workspace's generator, the same as the pendulum's, and the FMI 3.0 description generated
//! from the same file (`$OUT_DIR/fmi3/modelDescription.xml`, its view `arrays.rs`, the
//! description with arrays beside the table).

fn main() {
    const XML: &str = "modelDescription.xml";
    println!("cargo:rerun-if-changed={XML}");
    let text = std::fs::read_to_string(XML).unwrap_or_else(|e| panic!("cannot read {XML}: {e}"));
    let out_dir = std::path::PathBuf::from(std::env::var_os("OUT_DIR").expect("OUT_DIR"));
    fmi_codegen::generate(&text, &out_dir);
    // The packager reads both descriptions from the build script's output, as the pendulum's.
    std::fs::write(out_dir.join("modelDescription.xml"), &text).expect("cannot copy the XML");
    fmi_codegen::generate_fmi3(&text, &out_dir);
}
