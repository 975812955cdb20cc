//! `slung check-model FILE`: loads a URDF vehicle, validates it and prints the model the
//! plants will simulate, in the thesis frame.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;
use nalgebra::Matrix3;
use slung_models::{
    read_assembly_urdf, read_urdf, urdf_kind, UrdfAssembly, UrdfKind, UrdfVehicle, GRAVITY,
};

use crate::HarnessError;

/// Arguments of `slung check-model`.
#[derive(Debug, Args)]
pub struct CheckModelArgs {
    /// The URDF file (conventions: models/README.md).
    pub file: PathBuf,
}

/// Loads, checks and prints; an unloadable file is an error naming the file, the element
/// and the line.
pub fn execute(a: CheckModelArgs) -> Result<(), HarnessError> {
    // The loader's message already starts with the file name (and line).
    let err = |e: slung_models::ModelError| HarnessError::Other(e.to_string());
    let file = a.file.display().to_string();
    match urdf_kind(&a.file).map_err(err)? {
        UrdfKind::Vehicle => {
            let v = read_urdf(&a.file).map_err(err)?;
            out!("{}", report(&file, &v))?;
        }
        UrdfKind::Assembly => {
            let v = read_assembly_urdf(&a.file).map_err(err)?;
            v.model.validate().map_err(|e| HarnessError::Model {
                path: a.file.clone(),
                message: e.to_string(),
            })?;
            out!("{}", assembly_report(&file, &v))?;
        }
    }
    Ok(())
}

/// The printed description of a loaded assembly (thesis Ch. 4).
pub fn assembly_report(file: &str, v: &UrdfAssembly) -> String {
    let m = &v.model;
    let p = &m.payload;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{file}: assembly \"{}\" is valid: {} quadrotors carrying one payload (thesis Ch. 4)",
        m.name,
        m.vehicle_count()
    );
    let _ = writeln!(
        s,
        "frames: thesis body frames (b3 down); the URDF is z up\n\njoint tree (payload to vehicles):"
    );
    let _ = writeln!(s, "  {}  (payload, root)", p.name);
    for (c, (joints, vj)) in m
        .carriers
        .iter()
        .zip(v.cable_joints.iter().zip(&v.vehicle_joints))
    {
        let mut depth = 1;
        for (l, j) in c.cable.iter().zip(joints).rev() {
            let _ = writeln!(
                s,
                "  {}└─ {} (spherical) ─ {}",
                "   ".repeat(depth - 1),
                j,
                l.name
            );
            depth += 1;
        }
        let _ = writeln!(
            s,
            "  {}└─ {} (spherical) ─ {} (vehicle)",
            "   ".repeat(depth - 1),
            vj,
            c.quadrotor.name
        );
    }
    let _ = writeln!(s, "\npayload \"{}\":", p.name);
    let _ = writeln!(s, "  mass m₀           {} kg", short(p.mass));
    s.push_str(&matrix("  inertia J₀        ", &p.inertia, " kg m²"));
    let _ = writeln!(
        s,
        "\n    i  vehicle        mass kg  J diag kg m²                      links  cable kg  cable m  ρᵢ (payload frame) m"
    );
    for (i, c) in m.carriers.iter().enumerate() {
        let q = &c.quadrotor;
        let r = c.attachment;
        let _ = writeln!(
            s,
            "  {:>3}  {:<12} {:>8}  [{}, {}, {}]  {:>5}  {:>8}  {:>7}  [{}, {}, {}]",
            i + 1,
            q.name,
            short(q.mass),
            short(q.inertia[(0, 0)]),
            short(q.inertia[(1, 1)]),
            short(q.inertia[(2, 2)]),
            c.cable.len(),
            short(c.cable.iter().map(|l| l.mass).sum()),
            short(c.cable_length()),
            short(r.x),
            short(r.y),
            short(r.z)
        );
    }
    let _ = writeln!(s, "\ntotal mass M_T     {} kg", short(m.total_mass()));
    let _ = writeln!(
        s,
        "hover thrust       {} N in total (M_T g, g = {GRAVITY} m/s²)",
        short(m.hover_thrust())
    );
    s.push_str("\nplants:\n");
    match m.analytic_limitation() {
        None => s.push_str(
            "  analytic  yes (Prop. 4.1, derived from the Lagrangian: docs/derivation-ch4.md)\n",
        ),
        Some(why) => {
            let _ = writeln!(s, "  analytic  no: {why}");
        }
    }
    s.push_str("  rapier    yes (one multibody tree rooted at the payload)\n");
    s
}

/// The printed description of a loaded vehicle.
pub fn report(file: &str, v: &UrdfVehicle) -> String {
    let m = &v.model;
    let q = &m.quadrotor;
    let mut s = String::new();
    let _ = writeln!(s, "{file}: model \"{}\" is valid", m.name);
    let _ = writeln!(
        s,
        "frames: thesis body frame (b1 forward, b2 right, b3 down); the URDF is z up"
    );
    if !v.has_extension {
        let _ = writeln!(
            s,
            "note: no <slung:vehicle> extension element: the root link is the vehicle and \
             there is no rotor data"
        );
    }

    s.push_str("\njoint tree (vehicle to payload):\n");
    let _ = writeln!(s, "  {}  (vehicle, root)", q.name);
    for (i, (l, j)) in m.cable.iter().zip(&v.joints).enumerate() {
        let _ = writeln!(s, "  {}└─ {} (spherical) ─ {}", "   ".repeat(i), j, l.name);
    }

    let _ = writeln!(s, "\nvehicle \"{}\":", q.name);
    let _ = writeln!(s, "  mass m            {} kg", short(q.mass));
    s.push_str(&matrix("  inertia J         ", &q.inertia, " kg m²"));
    let a = q.cable_attachment;
    if !m.cable.is_empty() {
        let _ = writeln!(
            s,
            "  cable attachment  [{}, {}, {}] m from the centre of mass",
            short(a.x),
            short(a.y),
            short(a.z)
        );
    }
    match &q.rotors {
        Some(r) => {
            let _ = writeln!(
                s,
                "  rotors            arm length d = {} m",
                short(r.arm_length)
            );
            let _ = writeln!(
                s,
                "                    torque coefficient c_τf = {} m (τᵢ = (−1)ⁱ c_τf fᵢ about b3)",
                short(r.torque_coefficient)
            );
            let _ = writeln!(
                s,
                "                    thrust per rotor {} … {} N (all four: {} … {} N)",
                short(r.thrust_min),
                short(r.thrust_max),
                short(4.0 * r.thrust_min),
                short(4.0 * r.thrust_max)
            );
            let _ = writeln!(
                s,
                "                    layout (thesis §2.1): 1 on +b1 cw, 2 on +b2 ccw, 3 on −b1 cw, \
                 4 on −b2 ccw (spin seen from above)"
            );
        }
        None => {
            let _ = writeln!(s, "  rotors            not given (no rotor limits apply)");
        }
    }

    if m.cable.is_empty() {
        s.push_str("\ncable: none\n");
    } else {
        let len: f64 = m.cable.iter().map(|l| l.length).sum();
        let mass: f64 = m.cable.iter().map(|l| l.mass).sum();
        let _ = writeln!(
            s,
            "\ncable: {} link(s), {} m, {} kg (the last mass is the payload)",
            m.cable.len(),
            short(len),
            short(mass)
        );
        let w = m
            .cable
            .iter()
            .map(|l| l.name.len())
            .max()
            .unwrap_or(4)
            .max(4);
        let _ = writeln!(
            s,
            "  {:>3}  {:<w$}  {:>10}  {:>10}  {:>16}  {:>12}  {:>12}",
            "i", "link", "mass kg", "length m", "COM from joint m", "J⊥ kg m²", "J∥ kg m²"
        );
        for (i, l) in m.cable.iter().enumerate() {
            let _ = writeln!(
                s,
                "  {:>3}  {:<w$}  {:>10}  {:>10}  {:>16}  {:>12}  {:>12}",
                i + 1,
                l.name,
                short(l.mass),
                short(l.length),
                short(l.center_of_mass),
                short(l.inertia),
                short(l.axial_inertia)
            );
        }
    }

    let _ = writeln!(s, "\ntotal mass M₀₀     {} kg", short(m.total_mass()));
    let _ = writeln!(
        s,
        "hover thrust       {} N (M₀₀ g, g = {GRAVITY} m/s²)",
        short(m.hover_thrust())
    );
    if let Some(r) = &q.rotors {
        let share = m.hover_thrust() / (4.0 * r.thrust_max);
        if share >= 1.0 {
            let _ = writeln!(
                s,
                "warning: hover needs {:.0} % of the rotors' total thrust: this vehicle cannot \
                 hover within its rotor limits",
                100.0 * share
            );
        } else {
            let _ = writeln!(
                s,
                "                   {:.1} % of the rotors' total thrust",
                100.0 * share
            );
        }
    }

    s.push_str("\nplants:\n");
    match m.analytic_limitation() {
        None => s.push_str("  analytic  yes\n"),
        Some(why) => {
            let _ = writeln!(s, "  analytic  no: {why}");
        }
    }
    let zero_inertia = m
        .cable
        .iter()
        .any(|l| l.inertia == 0.0 || l.axial_inertia == 0.0);
    if zero_inertia {
        s.push_str(
            "  rapier    yes (links with zero inertia get the scenario's plant.rapier.link_inertia)\n",
        );
    } else {
        s.push_str("  rapier    yes\n");
    }
    s
}

fn matrix(label: &str, j: &Matrix3<f64>, unit: &str) -> String {
    let pad = " ".repeat(label.chars().count());
    let mut s = String::new();
    for r in 0..3 {
        let _ = writeln!(
            s,
            "{}[{:>13.6e} {:>13.6e} {:>13.6e} ]{}",
            if r == 0 { label } else { &pad },
            j[(r, 0)],
            j[(r, 1)],
            j[(r, 2)],
            if r == 2 { unit } else { "" }
        );
    }
    s
}

/// A number to 10 significant digits, shortest form (0.827, not 0.8270000000000001).
pub fn short(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let r: f64 = format!("{v:.9e}").parse().unwrap_or(v);
    if r.abs() < 1e-4 || r.abs() >= 1e15 {
        format!("{r:e}")
    } else {
        format!("{r}")
    }
}
