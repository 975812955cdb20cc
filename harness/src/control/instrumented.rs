//! The controller a closed-loop Ch. 2–3 run steps: an [`Integrated`] law from
//! `slung_controllers`, wrapped so that every step leaves a row of diagnostics (the
//! columns of `control.csv`, docs/trace-format.md) that the run loop reads through
//! [`Controller::last_diagnostics`]. The last trace row (at the end time, where no step
//! starts) is filled by [`Controller::probe_diagnostics`], which evaluates the pure law
//! at that state without advancing it.

use slung_controllers::{
    measured_as, ControlError, ControlLaw, Controller, Diagnostics, FlexibleCableController,
    GeometricController, Integrated, RotorMixer,
};
use slung_geometry::{link_errors, Vec3};
use slung_models::VehicleModel;
use slung_plant::{Input, State, SystemState};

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

/// An [`Integrated`] law that records its diagnostics.
pub struct Instrumented<L: OwnColumns> {
    inner: Integrated<L>,
    mixer: Option<RotorMixer>,
    allocation: Option<RotorMixer>,
    model: VehicleModel,
    /// The row of the last step.
    row: Vec<f64>,
}

impl<L: OwnColumns> Instrumented<L> {
    /// `law` for `model`, through `mixer` when given. Rotor thrusts are reported whenever
    /// the model has rotors (unclamped when there is no mixer).
    pub fn new(law: L, mixer: Option<RotorMixer>, model: &VehicleModel) -> Self {
        let inner = Integrated::new(law).with_mixers(vec![mixer]);
        Self {
            inner,
            mixer,
            allocation: model.quadrotor.rotors.as_ref().map(RotorMixer::new),
            model: model.clone(),
            row: Vec::new(),
        }
    }

    /// The wrapped controller (own state, last step).
    pub fn inner(&self) -> &Integrated<L> {
        &self.inner
    }

    #[allow(clippy::too_many_arguments)]
    fn sample(
        &self,
        state: &State,
        commanded: &Input,
        applied: &Input,
        rotors: Option<[f64; 4]>,
        saturated: bool,
        d: &Diagnostics,
        own: &L::Own,
        v: &mut Vec<f64>,
    ) {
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
        let rotors = rotors.or_else(|| self.allocation.map(|m| m.rotor_thrusts(applied)));
        v.extend(rotors.unwrap_or([f64::NAN; 4]));
        v.push(if saturated { 1.0 } else { 0.0 });
        let u: Vec3 = -(b.r.column(2) * applied.f);
        v.extend(u.iter());
        self.inner.law().own_values(own, v);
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

impl<L: OwnColumns> Controller for Instrumented<L> {
    fn name(&self) -> &str {
        self.inner.name()
    }

    fn step(
        &mut self,
        measured: &SystemState,
        dt: f64,
        inputs: &mut [Input],
    ) -> Result<(), ControlError> {
        let state: &State = measured_as(self.inner.name(), measured)?;
        let own = self.inner.own_state().clone();
        self.inner.step(measured, dt, inputs)?;
        let mut row = std::mem::take(&mut self.row);
        if let Some(r) = self.inner.last_step() {
            self.sample(
                state,
                &r.commanded[0],
                &r.applied[0],
                r.rotors[0],
                r.saturated[0],
                &r.diagnostics,
                &own,
                &mut row,
            );
        }
        self.row = row;
        Ok(())
    }

    fn diagnostic_columns(&self) -> Vec<String> {
        let mut c: Vec<String> = BASE_COLUMNS.iter().map(|s| s.to_string()).collect();
        c.extend(self.inner.law().own_columns());
        if self.model.link_count() > 0 {
            c.push("e_q".into());
            c.push("e_omega".into());
            c.extend((1..=self.model.link_count()).map(|i| format!("defl{i}")));
        }
        c
    }

    fn last_diagnostics(&self) -> Option<&[f64]> {
        (!self.row.is_empty()).then_some(self.row.as_slice())
    }

    fn probe_diagnostics(&self, measured: &SystemState) -> Result<Option<Vec<f64>>, ControlError> {
        let state: &State = measured_as(self.inner.name(), measured)?;
        let own = self.inner.own_state();
        let out = self.inner.law().evaluate(own, state)?;
        let commanded = out.inputs[0];
        let (applied, rotors, saturated) = match &self.mixer {
            Some(m) => {
                let s = m.saturate(&commanded);
                (s.input, Some(s.rotors), s.clamped)
            }
            None => (commanded, None, false),
        };
        let mut row = Vec::with_capacity(64);
        self.sample(
            state,
            &commanded,
            &applied,
            rotors,
            saturated,
            &out.diagnostics,
            own,
            &mut row,
        );
        Ok(Some(row))
    }
}
