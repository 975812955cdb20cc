//! Sweeps of the payload assembly (Ch. 4) and the sweep keys added for them, and the
//! region of attraction (`slung roa`): its maps, its proved domain, and the report of a
//! case inside the domain that did not converge.

use std::path::{Path, PathBuf};
use std::process::Command;

use slung_harness::atomic_csv::TableFormat;
use slung_harness::roa;
use slung_harness::sweep::{self, table, Base, Sweep, SweepOptions};

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(path)
}

fn sweep_file(dir: &Path, scenario: &str, body: &str) -> Sweep {
    let path = dir.join("sweep.toml");
    let text = format!("scenario = {:?}\n{body}", repo(scenario));
    std::fs::write(&path, text).unwrap();
    Sweep::load(&path).unwrap()
}

fn options(out: &Path) -> SweepOptions {
    SweepOptions {
        out: out.to_path_buf(),
        shard: None,
        jobs: Some(2),
        keep_traces: None,
        resume: false,
        progress: false,
    }
}

fn column(rows: &[Vec<String>], header: &[String], name: &str) -> Vec<String> {
    let i = header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"));
    rows.iter().map(|r| r[i].clone()).collect()
}

/// A weaker vehicle is the plant's: the controller commands the same first thrust, the
/// plant's payload sinks further (+e₃ is down).
#[test]
fn a_weaker_vehicle_of_an_assembly_weakens_the_plant_not_the_controller() {
    let tmp = tempfile::tempdir().unwrap();
    let s = sweep_file(
        tmp.path(),
        "scenarios/ch4-rod.toml",
        "duration = 0.3\n[judge]\nsettle = 0.1\npayload_position = 100.0\n\
         [[dimension]]\nkey = \"model.thrust_scale\"\nvehicle = 1\nvalues = [1.0, 0.5]\n",
    );
    let out = tmp.path().join("out");
    let mut o = options(&out);
    o.keep_traces = Some(TableFormat::Csv);
    let summary = sweep::run(&s, &o).unwrap();
    assert_eq!((summary.cases, summary.converged), (2, 2));
    let read = |case: &str, file: &str| {
        table::read_csv(&out.join("traces").join(case).join("analytic").join(file)).unwrap()
    };
    let (h, nominal) = read("c000000", "control.csv");
    let (_, weak) = read("c000001", "control.csv");
    let f1 = h.iter().position(|c| c == "f1").unwrap();
    assert_eq!(nominal[0][f1], weak[0][f1]);
    let (h, nominal) = read("c000000", "trace.csv");
    let (_, weak) = read("c000001", "trace.csv");
    let z = h.iter().position(|c| c.ends_with(".z")).unwrap();
    let last = nominal.len() - 1;
    let (zn, zw): (f64, f64) = (
        nominal[last][z].parse().unwrap(),
        weak[last][z].parse().unwrap(),
    );
    assert!(zw > zn + 1e-3, "{}: nominal {zn}, weak {zw}", h[z]);
    // The table judges the payload: no vehicle position error for an assembly.
    let (header, rows) = table::read_csv(&out.join(table::CSV_NAME)).unwrap();
    assert!(column(&rows, &header, "analytic_final_position_error")
        .iter()
        .all(String::is_empty));
    assert!(column(&rows, &header, "analytic_final_payload_error")
        .iter()
        .all(|v| v.parse::<f64>().is_ok()));
}

/// Attachment error, payload tilt and offset reach what they name, and nothing else.
#[test]
fn assembly_keys_change_what_they_name() {
    let tmp = tempfile::tempdir().unwrap();
    let s = sweep_file(
        tmp.path(),
        "scenarios/ch4-rod.toml",
        "[judge]\nsettle = 0.1\npayload_position = 1.0\n\
         [[dimension]]\nkey = \"model.attachment_offset\"\nvehicle = 2\naxis = [0, 0, 2]\nvalues = [0.05]\n\
         [[dimension]]\nkey = \"initial.payload_tilt\"\naxis = [0, 1, 0]\nvalues = [0.4]\n\
         [[dimension]]\nkey = \"initial.x_offset\"\naxis = [1, 0, 0]\nvalues = [0.3]\n",
    );
    let base = Base::load(&s).unwrap();
    let case = sweep::cases::case(&s, 0).unwrap();
    let applied = sweep::apply(&s, &base, &case).unwrap();
    let nominal = base.scenario().system().as_assembly().unwrap();
    let plant = applied.plant_system.as_assembly().unwrap();
    // The plant's second attachment is 5 cm lower along b₃; the first and the
    // scenario's (the controller's) are untouched.
    let d = plant.carriers[1].attachment - nominal.carriers[1].attachment;
    assert!((d - slung_geometry::Vec3::new(0.0, 0.0, 0.05)).norm() < 1e-15);
    assert_eq!(plant.carriers[0].attachment, nominal.carriers[0].attachment);
    assert_eq!(applied.scenario.system(), base.scenario().system());
    let (start, initial) = (
        base.scenario().initial_state(),
        applied.scenario.initial_state(),
    );
    let (p0, p) = (
        start.rigid_payload().unwrap(),
        initial.rigid_payload().unwrap(),
    );
    assert!((p.x - p0.x - slung_geometry::Vec3::new(0.3, 0.0, 0.0)).norm() < 1e-15);
    let tilt = slung_geometry::exp_so3(&slung_geometry::Vec3::new(0.0, 0.4, 0.0));
    assert!((p.r - tilt).norm() < 1e-15);
    assert_eq!(applied.thrust_scale, vec![1.0, 1.0]);
}

/// `initial.psi` gives the attitude error it names.
#[test]
fn initial_psi_sets_the_attitude_error() {
    let tmp = tempfile::tempdir().unwrap();
    let s = sweep_file(
        tmp.path(),
        "sweeps/scenarios/ch2-attitude-hold.toml",
        "[judge]\nsettle = 1.0\npsi = 0.1\n[[dimension]]\nkey = \"initial.psi\"\n\
         axis = [1, 1, 0]\nvalues = [0.0, 0.5, 1.5, 1.99]\n",
    );
    let base = Base::load(&s).unwrap();
    for (i, want) in [0.0, 0.5, 1.5, 1.99].iter().enumerate() {
        let case = sweep::cases::case(&s, i).unwrap();
        let state = sweep::apply(&s, &base, &case)
            .unwrap()
            .scenario
            .initial_state();
        let r = state.vehicle(base.scenario().system(), 0).r;
        let psi = 0.5 * (3.0 - r.trace());
        assert!((psi - want).abs() < 1e-12, "Ψ {psi}, wanted {want}");
    }
}

const CH2_SLICE: &str = "[judge]\nsettle = 6.0\npsi = 1e-3\n\
    [[dimension]]\nkey = \"initial.psi\"\nlinspace = [0.0, 1.9, 3]\n\
    [[dimension]]\nkey = \"initial.Omega\"\nlinspace = [0.0, 12.0, 3]\n";

/// The Ch. 2 attitude slice: its proved domain is drawn, the cases inside it converge,
/// and the map shows every case.
#[test]
fn the_ch2_attitude_slice_converges_inside_its_proved_domain() {
    let tmp = tempfile::tempdir().unwrap();
    let s = sweep_file(
        tmp.path(),
        "sweeps/scenarios/ch2-attitude-hold.toml",
        CH2_SLICE,
    );
    let out = tmp.path().join("out");
    let r = roa::run(&s, &options(&out)).unwrap();
    assert!(r.domain_drawn);
    // (Ψ, w) with ½ J₁₁ w² + k_R Ψ < 2 k_R (J₁₁ = 0.0557 kg m², k_R = 0.7: w < 7.09
    // at Ψ = 0, 5.14 at 0.95, 1.59 at 1.9): (0, 0), (0, 6), (0.95, 0), (1.9, 0).
    assert_eq!(r.inside, 4, "{:?}", r);
    assert!(r.violations.is_empty(), "{:?}", r.violations);
    let svg = std::fs::read_to_string(out.join("roa-analytic.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.matches("<rect").count() >= 9);
    assert!(svg.contains("proved domain"));
    let report = std::fs::read_to_string(out.join(roa::REPORT_NAME)).unwrap();
    assert!(report.contains("Prop. 2.2") && report.contains("Every case inside"));
}

/// A case inside the proved domain that does not meet the judge is reported with its
/// traces, and `slung roa` exits 1. (A threshold no run can meet stands in for a
/// controller bug.)
#[test]
fn a_case_inside_the_domain_that_does_not_converge_is_reported_with_its_traces() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("sweep.toml");
    let body = CH2_SLICE.replace("psi = 1e-3", "psi = 1e-300");
    std::fs::write(
        &path,
        format!(
            "scenario = {:?}\n{body}",
            repo("sweeps/scenarios/ch2-attitude-hold.toml")
        ),
    )
    .unwrap();
    let out = tmp.path().join("out");
    let status = Command::new(env!("CARGO_BIN_EXE_slung"))
        .args(["roa", path.to_str().unwrap(), "--quiet", "--out"])
        .arg(&out)
        .status()
        .unwrap();
    assert_eq!(status.code(), Some(1));
    let report = std::fs::read_to_string(out.join(roa::REPORT_NAME)).unwrap();
    assert!(report.contains("Inside the proved domain but not converged"));
    // Case i·3 + j at (Ψ_i, w_j): the four inside are c0, c1, c3, c6; c0 starts at rest
    // at R_d (Ψ ≡ 0, which meets even this threshold).
    assert!(report.contains("Inside the proved domain: 4 cases, 1 converged."));
    for id in ["c000001", "c000003", "c000006"] {
        assert!(report.contains(id), "{id} missing from:\n{report}");
        let trace = out
            .join("counterexamples")
            .join(id)
            .join("analytic/trace.csv");
        assert!(trace.exists(), "{}", trace.display());
    }
    for id in [
        "c000000", "c000002", "c000004", "c000005", "c000007", "c000008",
    ] {
        assert!(!report.contains(&format!("| {id} |")), "{id}:\n{report}");
    }
}

/// Ch. 3 and Ch. 4 prove local results: no region is drawn, and the report says why.
#[test]
fn no_domain_is_drawn_where_the_thesis_gives_none() {
    let tmp = tempfile::tempdir().unwrap();
    for (scenario, judge, prop) in [
        (
            "sweeps/scenarios/ch3-five-link-hold.toml",
            "position = 0.05",
            "Prop. 3.3",
        ),
        (
            "sweeps/scenarios/ch4-box-hold.toml",
            "payload_position = 0.02",
            "Prop. 4.3",
        ),
    ] {
        let s = sweep_file(
            tmp.path(),
            scenario,
            &format!(
                "[judge]\nsettle = 1.0\n{judge}\n\
                 [[dimension]]\nkey = \"initial.link_deflection\"\nvalues = [0.0, 0.1]\n\
                 [[dimension]]\nkey = \"initial.x_offset\"\nvalues = [0.0, 0.1]\n"
            ),
        );
        let base = Base::load(&s).unwrap();
        let d = roa::domain::proved_domain(&base, [&s.dimensions[0], &s.dimensions[1]]);
        assert!(d.region.is_none());
        assert!(d.statement.contains(prop), "{}", d.statement);
    }
}

/// A slice is two grids: anything else is refused, naming the dimension.
#[test]
fn a_slice_is_two_grids() {
    let tmp = tempfile::tempdir().unwrap();
    let s = sweep_file(
        tmp.path(),
        "sweeps/scenarios/ch2-attitude-hold.toml",
        "samples = 2\n[judge]\nsettle = 1.0\npsi = 0.1\n\
         [[dimension]]\nkey = \"initial.psi\"\nvalues = [0.5]\n\
         [[dimension]]\nkey = \"initial.Omega\"\nuniform = [0.0, 1.0]\n",
    );
    let e = roa::slice(&s).unwrap_err().to_string();
    assert!(e.contains("dimension[1]") && e.contains("grids"), "{e}");
    let s = sweep_file(
        tmp.path(),
        "sweeps/scenarios/ch2-attitude-hold.toml",
        "[judge]\nsettle = 1.0\npsi = 0.1\n[[dimension]]\nkey = \"initial.psi\"\nvalues = [0.5]\n",
    );
    let e = roa::slice(&s).unwrap_err().to_string();
    assert!(e.contains("exactly two"), "{e}");
}

/// A gain key changes the controller (its first moment doubles with k_R here, from rest
/// at Ψ(0) = 0.5), and is refused where the controller has no such gain.
#[test]
fn gain_keys_change_the_controller() {
    let tmp = tempfile::tempdir().unwrap();
    let s = sweep_file(
        tmp.path(),
        "sweeps/scenarios/ch2-attitude-hold.toml",
        "duration = 0.01\n[judge]\nsettle = 0.001\npsi = 2.0\n\
         [[dimension]]\nkey = \"initial.psi\"\nvalues = [0.5]\n\
         [[dimension]]\nkey = \"gain.k_R\"\nvalues = [1.0, 2.0]\n",
    );
    let out = tmp.path().join("out");
    let mut o = options(&out);
    o.keep_traces = Some(TableFormat::Csv);
    sweep::run(&s, &o).unwrap();
    let first = |case: &str| {
        let (h, rows) =
            table::read_csv(&out.join("traces").join(case).join("analytic/control.csv")).unwrap();
        let i = h.iter().position(|c| c == "M1_cmd").unwrap();
        rows[0][i].parse::<f64>().unwrap()
    };
    let (m1, m2) = (first("c000000"), first("c000001"));
    assert!(m1.abs() > 0.1, "{m1}");
    assert!((m2 - 2.0 * m1).abs() < 1e-12 * m1.abs(), "{m1} {m2}");
    for (scenario, key) in [
        ("scenarios/ch3-five-link.toml", "gain.k_x"),
        ("scenarios/ch3-open-loop-swing.toml", "gain.k_R"),
    ] {
        let path = tmp.path().join("bad.toml");
        std::fs::write(
            &path,
            format!(
                "scenario = {:?}\n[judge]\nsettle = 0.1\npsi = 0.1\n\
                 [[dimension]]\nkey = \"{key}\"\nvalues = [1.5]\n",
                repo(scenario)
            ),
        )
        .unwrap();
        let e = Base::load(&Sweep::load(&path).unwrap())
            .unwrap_err()
            .to_string();
        assert!(e.contains(key) && e.contains("no such gain"), "{e}");
    }
}
