//! Bad sweep files: each error names the key that is wrong.

use std::path::{Path, PathBuf};

use slung_harness::sweep::Sweep;

fn scenario() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/ch3-five-link.toml")
}

fn parse(body: &str) -> Result<Sweep, String> {
    let text = format!("scenario = {:?}\n{body}", scenario());
    Sweep::parse(&text, Path::new("bad.toml")).map_err(|e| e.to_string())
}

const JUDGE: &str = "[judge]\nsettle = 1.0\nposition = 0.1\n";

fn fails_naming(body: &str, words: &[&str]) {
    let e = parse(body).expect_err("should be refused");
    for w in words {
        assert!(e.contains(w), "error {e:?} should name {w:?}");
    }
}

#[test]
fn a_good_file_parses() {
    let s = parse(&format!(
        "plants = [\"analytic\", \"rapier\"]\nseed = 4\nsamples = 3\n{JUDGE}\
         [[dimension]]\nkey = \"model.payload_mass\"\nuniform = [0.8, 1.2]\n\
         [[dimension]]\nkey = \"initial.rotation_angle\"\naxis = [0, 2, 0]\nlinspace = [0, 1, 3]\n"
    ))
    .unwrap();
    assert_eq!(s.samples, 3);
    assert_eq!(s.dimensions[1].axis, [0.0, 1.0, 0.0]);
    assert_eq!(slung_harness::sweep::case_count(&s), 9);
}

#[test]
fn unknown_keys_are_named() {
    fails_naming(&format!("bogus = 1\n{JUDGE}"), &["bogus"]);
    fails_naming(
        &format!(
            "{JUDGE}tolerance = 3\n[[dimension]]\nkey = \"model.link_length\"\nvalues = [1]\n"
        ),
        &["tolerance"],
    );
    fails_naming(
        &format!("{JUDGE}[[dimension]]\nkey = \"model.link_length\"\nvalues = [1]\nstep = 2\n"),
        &["step"],
    );
    fails_naming(
        &format!("{JUDGE}[[dimension]]\nkey = \"model.wingspan\"\nvalues = [1]\n"),
        &["dimension[0].key", "model.wingspan", "model.payload_mass"],
    );
}

#[test]
fn empty_dimensions_are_named() {
    fails_naming(JUDGE, &["[[dimension]]"]);
    fails_naming(
        &format!("{JUDGE}[[dimension]]\nkey = \"model.link_length\"\nvalues = []\n"),
        &["dimension[0]", "model.link_length", "values", "empty"],
    );
    fails_naming(
        &format!("{JUDGE}[[dimension]]\nkey = \"initial.Omega\"\nlinspace = [0, 1, 0]\n"),
        &["initial.Omega", "linspace", "empty"],
    );
    fails_naming(
        &format!("{JUDGE}[[dimension]]\nkey = \"initial.Omega\"\n"),
        &["initial.Omega", "linspace, values, uniform"],
    );
}

#[test]
fn bad_distributions_are_named() {
    let dim = |d: &str| format!("samples = 2\n{JUDGE}[[dimension]]\nkey = \"initial.v\"\n{d}\n");
    fails_naming(
        &dim("uniform = [1.0, 1.0]"),
        &["initial.v", "uniform", "a < b"],
    );
    fails_naming(
        &dim("normal = [0.0, -1.0]"),
        &["initial.v", "normal[1]", "standard deviation"],
    );
    fails_naming(
        &dim("lognormal = [0.0, 0.0]"),
        &["initial.v", "lognormal[1]", "sigma"],
    );
    fails_naming(
        &dim("uniform = [0, 1]\nnormal = [0, 1]"),
        &["initial.v", "only one of"],
    );
    fails_naming(&dim("psi = [0, 1]"), &["initial.v", "psi"]);
    fails_naming(
        &format!("samples = 2\n{JUDGE}[[dimension]]\nkey = \"initial.random_rotation\"\npsi = [1.5, 2.5]\n"),
        &["initial.random_rotation", "psi"],
    );
    // Random draws need samples; grids refuse them.
    fails_naming(
        &format!("{JUDGE}[[dimension]]\nkey = \"initial.v\"\nuniform = [0, 1]\n"),
        &["samples"],
    );
    fails_naming(
        &format!("samples = 4\n{JUDGE}[[dimension]]\nkey = \"initial.v\"\nvalues = [0, 1]\n"),
        &["samples", "not used"],
    );
}

#[test]
fn other_mistakes_are_named() {
    let dim = "[[dimension]]\nkey = \"model.payload_mass\"\nvalues = [1.0]\n";
    fails_naming(
        &format!("plants = [\"bullet\"]\n{JUDGE}{dim}"),
        &["plants[0]", "bullet"],
    );
    fails_naming(&format!("plants = []\n{JUDGE}{dim}"), &["plants"]);
    fails_naming(
        &format!("[judge]\nsettle = 1.0\n{dim}"),
        &["judge", "threshold"],
    );
    fails_naming(
        &format!("[judge]\nsettle = -1.0\npsi = 0.1\n{dim}"),
        &["judge.settle"],
    );
    fails_naming(
        &format!("{JUDGE}[[dimension]]\nkey = \"model.payload_mass\"\nvalues = [1.0, -0.5]\n"),
        &["model.payload_mass", "scale factor"],
    );
    fails_naming(
        &format!("{JUDGE}[[dimension]]\nkey = \"model.payload_mass\"\naxis = [1, 0, 0]\nvalues = [1.0]\n"),
        &["model.payload_mass", "axis"],
    );
    fails_naming(
        &format!("{JUDGE}{dim}[[dimension]]\nkey = \"model.payload_mass\"\nvalues = [2.0]\n"),
        &["dimension[1].key", "twice"],
    );
}

/// The keys of one system refused for the other, with the system named; `vehicle`
/// checked against the model.
#[test]
fn keys_of_the_other_system_are_refused_on_load() {
    let scenarios = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    let load = |scenario: &str, body: &str| {
        let text = format!("scenario = {:?}\n{body}", scenarios.join(scenario));
        let s = Sweep::parse(&text, Path::new("keys.toml")).map_err(|e| e.to_string())?;
        slung_harness::sweep::Base::load(&s)
            .map(|_| ())
            .map_err(|e| e.to_string())
    };
    let payload = "[judge]\nsettle = 1.0\npayload_position = 0.1\n";
    let refused = |scenario: &str, body: &str, words: &[&str]| {
        let e = load(scenario, body).expect_err("should be refused");
        for w in words {
            assert!(e.contains(w), "error {e:?} should name {w:?}");
        }
    };
    refused(
        "ch4-rod.toml",
        &format!("{payload}[[dimension]]\nkey = \"initial.Omega\"\nvalues = [1.0]\n"),
        &["initial.Omega", "one quadrotor", "assembly"],
    );
    refused(
        "ch3-five-link.toml",
        &format!("{JUDGE}[[dimension]]\nkey = \"initial.payload_tilt\"\nvalues = [0.1]\n"),
        &["initial.payload_tilt", "assembly", "one quadrotor"],
    );
    refused(
        "ch4-rod.toml",
        &format!("{JUDGE}[[dimension]]\nkey = \"initial.payload_tilt\"\nvalues = [0.1]\n"),
        &["judge.position", "payload_position"],
    );
    refused(
        "ch4-rod.toml",
        &format!(
            "{payload}[[dimension]]\nkey = \"model.thrust_scale\"\nvehicle = 3\nvalues = [0.9]\n"
        ),
        &["model.thrust_scale", "vehicle = 3", "2 vehicles"],
    );
    fails_naming(
        &format!(
            "{JUDGE}[[dimension]]\nkey = \"model.thrust_scale\"\nvehicle = 0\nvalues = [0.9]\n"
        ),
        &["model.thrust_scale", "vehicle = 0", "from 1"],
    );
    fails_naming(
        &format!("{JUDGE}[[dimension]]\nkey = \"initial.v\"\nvehicle = 1\nvalues = [0.9]\n"),
        &["initial.v", "vehicle is not used"],
    );
    fails_naming(
        &format!("{JUDGE}[[dimension]]\nkey = \"initial.psi\"\nvalues = [0.5, 2.5]\n"),
        &["initial.psi", "[0, 2]", "2.5"],
    );
    fails_naming(
        &format!("{JUDGE}[[dimension]]\nkey = \"model.thrust_scale\"\nvalues = [0.0]\n"),
        &["model.thrust_scale", "scale factor"],
    );
    // The keys of both apply to both.
    load(
        "ch4-rod.toml",
        &format!(
            "{payload}[[dimension]]\nkey = \"model.attachment_offset\"\nvehicle = 2\n\
             axis = [0, 1, 0]\nvalues = [0.05]\n[[dimension]]\nkey = \"model.link_length\"\nvalues = [1.1]\n"
        ),
    )
    .unwrap();
}
