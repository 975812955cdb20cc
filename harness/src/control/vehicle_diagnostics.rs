//! The `control.csv` columns of the Ch. 2–3 laws (docs/trace-format.md, "Closed-loop
//! diagnostics"): the attitude errors of Ch. 2 (Ψ, e_R, e_Ω), the commanded attitude
//! R_c and rate Ω_c, the position errors, the commanded and applied inputs, the rotor
//! thrusts, the thrust vector u = −f R e₃, the law's own state (adaptive estimates,
//! integrals) and, with a cable, the link errors e_q, e_ω of Prop. 3.1 and each link's
//! deflection from e₃.

use slung_controllers::{
    ControlLaw, Diagnostics, FlexibleCableController, GeometricController, RotorMixer, StepRecord,
};
use slung_geometry::{link_errors, Vec3};
use slung_models::System;
use slung_plant::State;

use super::instrumented::DiagnosticRow;

/// The own-state columns of a Ch. 2–3 law (adaptive estimates, integrals).
pub trait OwnColumns: ControlLaw<Measured = State, Diagnostics = Diagnostics> {
    /// Their names.
    fn own_columns(&self) -> Vec<String>;
    /// Their values for `own`.
    fn own_values(&self, own: &Self::Own, out: &mut Vec<f64>);
}

impl OwnColumns for GeometricController {
    fn own_columns(&self) -> Vec<String> {
        let mut c: Vec<String> = (1..=self.params_x).map(|i| format!("theta_x{i}")).collect();
        c.extend((1..=self.params_r).map(|i| format!("theta_R{i}")));
        c
    }

    fn own_values(&self, own: &Self::Own, out: &mut Vec<f64>) {
        out.extend(own.theta_x.iter());
        out.extend(own.theta_r.iter());
    }
}

impl OwnColumns for FlexibleCableController {
    fn own_columns(&self) -> Vec<String> {
        ["eI1", "eI2", "eI3", "ez1", "ez2", "ez3"]
            .iter()
            .map(|s| s.to_string())
            .collect()
    }

    fn own_values(&self, own: &Self::Own, out: &mut Vec<f64>) {
        out.extend(own.e_i.iter());
        // The δx block of e_𝐱 (the part K_z = [k_z I₃, 0, …] uses).
        out.extend(own.e_x.iter().take(3));
    }
}

/// The fixed columns of every closed-loop run, before the own-state and link columns.
pub const BASE_COLUMNS: &[&str] = &[
    "t",
    "mode",
    "Psi",
    "eR1",
    "eR2",
    "eR3",
    "eW1",
    "eW2",
    "eW3",
    "Wd1",
    "Wd2",
    "Wd3",
    "Wc1",
    "Wc2",
    "Wc3",
    "Rc11",
    "Rc12",
    "Rc13",
    "Rc21",
    "Rc22",
    "Rc23",
    "Rc31",
    "Rc32",
    "Rc33",
    "xd1",
    "xd2",
    "xd3",
    "ex1",
    "ex2",
    "ex3",
    "vd1",
    "vd2",
    "vd3",
    "f_cmd",
    "M1_cmd",
    "M2_cmd",
    "M3_cmd",
    "f",
    "M1",
    "M2",
    "M3",
    "rotor1",
    "rotor2",
    "rotor3",
    "rotor4",
    "saturated",
    "u1",
    "u2",
    "u3",
];

impl<L: OwnColumns> DiagnosticRow for L {
    fn diagnostic_columns(&self, system: &System) -> Vec<String> {
        let links = system.link_count();
        let mut c: Vec<String> = BASE_COLUMNS.iter().map(|s| s.to_string()).collect();
        c.extend(self.own_columns());
        if links > 0 {
            c.push("e_q".into());
            c.push("e_omega".into());
            c.extend((1..=links).map(|i| format!("defl{i}")));
        }
        c
    }

    fn diagnostic_row(
        &self,
        state: &State,
        own: &L::Own,
        step: &StepRecord<Diagnostics>,
        allocation: &[Option<RotorMixer>],
        v: &mut Vec<f64>,
    ) {
        let d = &step.diagnostics;
        let (commanded, applied) = (&step.commanded[0], &step.applied[0]);
        v.clear();
        let b = &state.body;
        v.push(state.t);
        v.push(d.mode as f64);
        v.push(d.attitude.psi);
        v.extend(d.attitude.e_r.iter());
        v.extend(d.attitude.e_omega.iter());
        v.extend((b.omega - d.attitude.e_omega).iter());
        v.extend(d.omega_c.iter());
        for i in 0..3 {
            for j in 0..3 {
                v.push(d.r_c[(i, j)]);
            }
        }
        let nan3 = Vec3::repeat(f64::NAN);
        v.extend(d.e_x.map(|e| b.x - e).unwrap_or(nan3).iter());
        v.extend(d.e_x.unwrap_or(nan3).iter());
        v.extend(d.e_v.map(|e| b.v - e).unwrap_or(nan3).iter());
        v.push(commanded.f);
        v.extend(commanded.moment.iter());
        v.push(applied.f);
        v.extend(applied.moment.iter());
        // Rotor thrusts: those the mixer applied, else the allocation of the applied
        // input (unclamped) where the model has rotor data.
        let allocation = allocation.first().copied().flatten();
        let rotors = step.rotors[0].or_else(|| allocation.map(|m| m.rotor_thrusts(applied)));
        v.extend(rotors.unwrap_or([f64::NAN; 4]));
        v.push(if step.saturated[0] { 1.0 } else { 0.0 });
        let u: Vec3 = -(b.r.column(2) * applied.f);
        v.extend(u.iter());
        self.own_values(own, v);
        if !state.links.is_empty() {
            let q: Vec<Vec3> = state.links.iter().map(|l| l.q).collect();
            let w: Vec<Vec3> = state.links.iter().map(|l| l.omega).collect();
            let e = link_errors(&q, &w, &Vec3::z(), &Vec3::zeros());
            v.push(e.e_q);
            v.push(e.e_omega);
            v.extend(q.iter().map(|q| q.z.clamp(-1.0, 1.0).acos()));
        }
    }
}
