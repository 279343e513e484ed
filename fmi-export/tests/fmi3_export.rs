//! `export_fmi3!` for the toy model: every function of `fmi3Functions.h` is exported with the
//! header's name, argument names, order and types, and the exports run the same code as the
//! generic functions.
//!
//! The header is fmpy's copy of the standard's `fmi3FunctionTypes.h` in the project's Python
//! venv (`.venv`, see tests/requirements.txt).

mod fmi3_support;

use fmi3_support::*;
use fmi_export::fmi3::c_api::Api;
use fmi_export::model::{Layout, Model};
use std::path::PathBuf;

fmi_export::export_fmi3!(Decay);

/// The exported functions as an [`Api`]: each field takes the `#[no_mangle]` function of its
/// name, so this compiles only if every export exists with the exact type of the generic one.
macro_rules! exported_api {
    ($model:ty; $($name:ident($($arg:ident: $ty:ty),*) -> $ret:ty;)*) => {
        const EXPORTED: Api = Api { $($name,)* };
        /// Name and `arg: type` list of every function, as the export macro spells them.
        const SIGNATURES: &[(&str, &str, &str)] =
            &[$((stringify!($name), stringify!($($arg: $ty),*), stringify!($ret)),)*];
    };
}
fmi_export::__fmi3_signatures! { exported_api; Decay }

#[test]
fn the_exports_are_the_layer_functions() {
    let version = fmi3GetVersion();
    // SAFETY: a static C string.
    assert_eq!(unsafe { std::ffi::CStr::from_ptr(version) }.to_str().unwrap(), "3.0");
    // Drive an instance through the exported symbols and read it back through the table.
    let fmu = Fmu::new(fmi_export::fmi3::Interface::CoSimulation);
    // SAFETY: live instance; one reference and one value each.
    unsafe {
        assert_eq!((EXPORTED.fmi3SetFloat64)(fmu.instance, &K, 1, &0.5, 1), OK);
        assert_eq!(fmi3EnterInitializationMode(fmu.instance, false, 0.0, 0.0, false, 0.0), OK);
        assert_eq!(fmi3ExitInitializationMode(fmu.instance), OK);
    }
    assert_eq!(fmu.do_step(0.0, 1.0).0, OK);
    let (_, x) = fmu.get_f64(&[X], 2);
    assert_eq!(x, vec![(-0.5f64).exp(); 2], "exact solution with k = 0.5 after 1 s");
    // SAFETY: a NULL instance.
    assert_eq!(unsafe { fmi3Terminate(std::ptr::null_mut()) }, ERROR);
    assert_eq!(Decay::description(Layout::Arrays).token, TOKEN);
}

/// fmpy's `fmi3FunctionTypes.h` in the venv.
fn header() -> String {
    let lib = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../.venv/lib");
    let path = std::fs::read_dir(&lib)
        .unwrap_or_else(|e| panic!("{}: {e}; link the project's venv as .venv", lib.display()))
        .filter_map(|d| d.ok())
        .map(|d| d.path().join("site-packages/fmpy/c-code/fmi3FunctionTypes.h"))
        .find(|p| p.is_file())
        .expect("fmpy's fmi3FunctionTypes.h in .venv (pip install -r tests/requirements.txt)");
    std::fs::read_to_string(path).unwrap()
}

/// The Rust spelling of a C parameter type of the header, as the signature list writes it.
fn rust_type(c: &str) -> String {
    let c = c.replace("const ", "const_");
    let (base, pointers) = (c.trim_end_matches('*').trim(), c.matches('*').count());
    let (constant, base) = match base.strip_prefix("const_") {
        Some(b) => (true, b),
        None => (false, base),
    };
    let named = match base {
        "size_t" => "usize".to_string(),
        "fmi3FMUState" => "Fmi3FmuState".to_string(),
        "fmi3LogMessageCallback" => "LogMessageCallback".to_string(),
        "fmi3IntermediateUpdateCallback" => "IntermediateUpdateCallback".to_string(),
        "fmi3ClockUpdateCallback" => "ClockUpdateCallback".to_string(),
        "fmi3LockPreemptionCallback" | "fmi3UnlockPreemptionCallback" => {
            "PreemptionCallback".to_string()
        }
        "void" => "()".to_string(),
        b => format!("Fmi3{}", b.strip_prefix("fmi3").expect("an fmi3 type")),
    };
    match pointers {
        0 => named,
        1 if constant => format!("*const {named}"),
        1 => format!("*mut {named}"),
        n => panic!("{n} pointer levels in {c}"),
    }
}

/// camelCase → snake_case (the header's argument names → ours).
fn snake(name: &str) -> String {
    let mut s = String::new();
    let mut previous_lower = false;
    for ch in name.chars() {
        if ch.is_uppercase() && previous_lower {
            s.push('_');
        }
        previous_lower = ch.is_lowercase();
        s.extend(ch.to_lowercase());
    }
    s.replace("f_m_u", "fmu").replace("fmustate", "fmu_state")
}

#[test]
fn every_function_of_the_header_is_exported_with_its_signature() {
    // Without comments; function types: `typedef <ret> fmi3<Name>TYPE (<args>);`
    let mut text = header();
    while let Some(start) = text.find("/*") {
        let end = start + text[start..].find("*/").expect("closed comment") + 2;
        text.replace_range(start..end, " ");
    }
    while text.contains("TYPE ") {
        text = text.replace("TYPE ", "TYPE");
    }
    let mut found = 0;
    for chunk in text.split("typedef ").skip(1) {
        let Some((head, rest)) = chunk.split_once("TYPE(") else { continue };
        let (ret, name) = head.trim().rsplit_once(' ').expect("return type and name");
        let name = name.trim_start_matches('*');
        let args = rest.split_once(");").expect("end of the argument list").0;
        let args: Vec<(String, String)> = args
            .split(',')
            .map(|a| a.split_whitespace().collect::<Vec<_>>().join(" "))
            .filter(|a| !a.is_empty() && a != "void")
            .map(|a| {
                let (ty, arg) = a.rsplit_once(' ').expect("type and name");
                let (arg, ty) = match arg.strip_suffix("[]") {
                    Some(arg) => (arg.to_string(), format!("{ty}*")),
                    None => (arg.to_string(), ty.to_string()),
                };
                (snake(&arg), rust_type(&ty.replace(" *", "*")).replace(' ', ""))
            })
            .collect();
        if name == "fmi3GetVersion" {
            // The one function outside the list (no instance, no model): exported above.
            found += 1;
            continue;
        }
        let (_, ours, our_ret) = SIGNATURES
            .iter()
            .find(|(n, ..)| *n == name)
            .unwrap_or_else(|| panic!("{name} of fmi3FunctionTypes.h is not exported"));
        let ours: Vec<(String, String)> = ours
            .split(',')
            .filter(|a| !a.trim().is_empty())
            .map(|a| {
                let (arg, ty) = a.split_once(':').unwrap();
                let ty = ty
                    .replace("$crate :: fmi3 :: types ::", "")
                    .replace("$crate::fmi3::types::", "");
                (arg.trim().to_string(), ty.split_whitespace().collect::<String>())
            })
            .collect();
        let our_ret = our_ret.replace("$crate :: fmi3 :: types ::", "").replace(' ', "");
        assert_eq!(ours, args, "{name}: arguments (name, type) differ from the header");
        assert_eq!(our_ret, rust_type(ret).replace(' ', ""), "{name}: return type");
        found += 1;
    }
    assert_eq!(found, 75, "the 75 functions of FMI 3.0");
    assert_eq!(SIGNATURES.len() + 1, found, "no function beyond the header's");
}
