//! The controller's Rust view of `modelDescription.xml` (GUID, log categories, value
//! references, variable table), written to `$OUT_DIR/model_description.rs` by the
//! workspace's generator, the same as the pendulum's.

fn main() {
    const XML: &str = "modelDescription.xml";
    println!("cargo:rerun-if-changed={XML}");
    let text = std::fs::read_to_string(XML).unwrap_or_else(|e| panic!("cannot read {XML}: {e}"));
    let out_dir = std::path::PathBuf::from(std::env::var_os("OUT_DIR").expect("OUT_DIR"));
    fmi_codegen::generate(&text, &out_dir);
}
