//! The disturbance of a [`System`](slung_models::System) of either kind: the regressor
//! terms W_x θ_x, W_R θ_R of one vehicle (Ch. 2 EL2, EL4; Δ_x, Δ_R of Prop. 3.1) or the
//! fixed force and moment on each vehicle of an assembly (§4.5).

use crate::{AssemblyDisturbance, Disturbance};

/// A disturbance of the kind of its system.
#[derive(Clone, Debug)]
pub enum SystemDisturbance {
    /// For a vehicle with its cable.
    Vehicle(Disturbance),
    /// For an assembly, per vehicle.
    Assembly(AssemblyDisturbance),
}

impl SystemDisturbance {
    /// No disturbance, for a system of `model`'s kind.
    pub fn none(model: &slung_models::System) -> Self {
        match model {
            slung_models::System::Vehicle(_) => SystemDisturbance::Vehicle(Disturbance::none()),
            slung_models::System::Assembly(_) => {
                SystemDisturbance::Assembly(AssemblyDisturbance::default())
            }
        }
    }
}

impl From<Disturbance> for SystemDisturbance {
    fn from(d: Disturbance) -> Self {
        SystemDisturbance::Vehicle(d)
    }
}

impl From<AssemblyDisturbance> for SystemDisturbance {
    fn from(d: AssemblyDisturbance) -> Self {
        SystemDisturbance::Assembly(d)
    }
}
