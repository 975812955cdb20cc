//! The URDF loaders, both kinds (`slung_models::parse_urdf`, `parse_assembly_urdf`,
//! `urdf_kind_of`: what `System::load_urdf` and `slung check-model` run on a file's
//! text), and on a model that loads, what `slung check-model` prints and the generator:
//! a loaded model written again must load again.

#![no_main]

use libfuzzer_sys::fuzz_target;
use slung_harness::cli::check_model::{assembly_report, report};
use slung_models::generator::{write_assembly_urdf, write_urdf};
use slung_models::{parse_assembly_urdf, parse_urdf, urdf_kind_of, System};

const FILE: &str = "fuzz.urdf";

fuzz_target!(|data: &[u8]| {
    // The loaders read files with read_to_string: text that is not UTF-8 is an error
    // before any parser sees it.
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let _ = urdf_kind_of(text, FILE);
    if let Ok(v) = parse_urdf(text, FILE) {
        let _ = report(FILE, &v);
        let system = System::Vehicle(v.model.clone());
        let _ = (system.analytic_limitation(), system.body_names());
        let written = write_urdf(&v.model);
        if let Err(e) = parse_urdf(&written, FILE) {
            panic!("a loaded vehicle, written by the generator, does not load: {e}\n{written}");
        }
    }
    if let Ok(a) = parse_assembly_urdf(text, FILE) {
        if a.model.validate().is_ok() {
            let _ = assembly_report(FILE, &a);
            let system = System::Assembly(a.model.clone());
            let _ = (system.analytic_limitation(), system.body_names());
            let written = write_assembly_urdf(&a.model);
            if let Err(e) = parse_assembly_urdf(&written, FILE) {
                panic!(
                    "a loaded assembly, written by the generator, does not load: {e}\n{written}"
                );
            }
        }
    }
});
