//! The accelerations of the Ch. 4 assembly at one state: the pure function that the
//! controllers' linearisation checks use, and the vector field the plant integrates.

use slung_geometry::Vec3;
use slung_models::PayloadAssembly;
use slung_plant::{AssemblyDisturbance, AssemblyState, Input, PlantError};

use super::dense::Dense;
use super::prepared::{vehicle_attitudes, vehicle_forces, Flat, Prepared};
use super::structured::Structured;

/// Which solve of the Ch. 4 equations to use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum AssemblySolver {
    /// The structured O(Σnᵢ) solve (default; the same as `Structured`, kept as the
    /// scenario files' default name).
    #[default]
    Auto,
    /// The O(Σnᵢ) solve: per cable the tension solve (point masses, the thesis model) or
    /// the joint-force solve (links with inertia), then one 6×6 payload solve.
    Structured,
    /// The dense solve in minimal generalised speeds, O((6 + 2Σnᵢ)³): the reference.
    Dense,
}

impl std::str::FromStr for AssemblySolver {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "auto" => Ok(Self::Auto),
            "structured" => Ok(Self::Structured),
            "dense" => Ok(Self::Dense),
            other => Err(format!(
                "unknown assembly solver '{other}' (expected 'auto', 'structured' or 'dense')"
            )),
        }
    }
}

/// The accelerations of vehicle i and its cable.
#[derive(Clone, Debug, PartialEq)]
pub struct CarrierAccelerations {
    /// Ω̇ᵢ, rad/s², vehicle body frame.
    pub angular_acceleration: Vec3,
    /// ω̇_ij, rad/s², inertial, tangent (q_ij · ω̇_ij = 0), j = 1…nᵢ vehicle to payload.
    pub link_angular_accelerations: Vec<Vec3>,
}

/// The accelerations of the whole assembly at one state (the second-order part of the
/// vector field of Prop. 4.1, derived in docs/derivation-ch4.md).
#[derive(Clone, Debug, PartialEq)]
pub struct AssemblyAccelerations {
    /// ẍ₀, m/s², inertial.
    pub payload_acceleration: Vec3,
    /// Ω̇₀, rad/s², payload body frame.
    pub payload_angular_acceleration: Vec3,
    /// One per vehicle, in model order.
    pub carriers: Vec<CarrierAccelerations>,
}

/// ẍ₀, Ω̇₀, Ω̇ᵢ and ω̇_ij of `model` at `state` under `inputs` (one per vehicle, model
/// order) and `disturbance`, with the default solver ([`AssemblySolver::Auto`]).
///
/// Pure: validates the model, checks the shapes and finiteness of the state, the inputs
/// and the disturbance, and reports any problem as a [`PlantError`]. The state is used as
/// given (the equations hold on the manifold; a state slightly off it, e.g. by a
/// finite-difference perturbation, gets the same formulas evaluated there); link rates
/// enter only through q̇_ij = ω_ij × q_ij.
pub fn assembly_accelerations(
    model: &PayloadAssembly,
    state: &AssemblyState,
    inputs: &[Input],
    disturbance: &AssemblyDisturbance,
) -> Result<AssemblyAccelerations, PlantError> {
    assembly_accelerations_with(model, state, inputs, disturbance, AssemblySolver::Auto)
}

/// [`assembly_accelerations`] with a chosen solver.
pub fn assembly_accelerations_with(
    model: &PayloadAssembly,
    state: &AssemblyState,
    inputs: &[Input],
    disturbance: &AssemblyDisturbance,
    solver: AssemblySolver,
) -> Result<AssemblyAccelerations, PlantError> {
    let mut field = AssemblyField::new(model.clone(), disturbance.clone(), solver)?;
    field.prepared.check_shape(state)?;
    field.prepared.check_inputs(state.t, inputs)?;
    let mut flat = Flat::sized(&field.prepared);
    field.solve(state, inputs, &mut flat)?;
    let p = &field.prepared;
    Ok(AssemblyAccelerations {
        payload_acceleration: flat.payload_acceleration,
        payload_angular_acceleration: flat.payload_angular_acceleration,
        carriers: (0..p.model.carriers.len())
            .map(|i| CarrierAccelerations {
                angular_acceleration: flat.vehicle_angular_acceleration[i],
                link_angular_accelerations: flat.link_omega_dot[p.offsets[i]..p.offsets[i + 1]]
                    .to_vec(),
            })
            .collect(),
    })
}

#[derive(Clone, Debug)]
enum Solve {
    Structured(Box<Structured>),
    Dense(Box<Dense>),
}

/// The vector field of one model under one disturbance, with its scratch space.
#[derive(Clone, Debug)]
pub(crate) struct AssemblyField {
    pub prepared: Prepared,
    pub disturbance: AssemblyDisturbance,
    solve: Solve,
    /// Fᵢ and Mᵢ + Δ_Ri of the last solve (`vehicle_forces`), kept for the power.
    pub force: Vec<Vec3>,
    pub moment: Vec<Vec3>,
}

impl AssemblyField {
    /// Validates the model and the disturbance and picks the solve.
    pub fn new(
        model: PayloadAssembly,
        disturbance: AssemblyDisturbance,
        solver: AssemblySolver,
    ) -> Result<Self, PlantError> {
        let prepared = Prepared::new(model)?;
        prepared.check_disturbance(&disturbance)?;
        let structured = match solver {
            AssemblySolver::Auto | AssemblySolver::Structured => true,
            AssemblySolver::Dense => false,
        };
        let solve = if structured {
            Solve::Structured(Box::new(Structured::new(&prepared)))
        } else {
            Solve::Dense(Box::new(Dense::new(&prepared)))
        };
        Ok(Self {
            force: vec![Vec3::zeros(); prepared.model.carriers.len()],
            moment: vec![Vec3::zeros(); prepared.model.carriers.len()],
            prepared,
            disturbance,
            solve,
        })
    }

    /// True when the structured solve is in use.
    pub fn is_structured(&self) -> bool {
        matches!(self.solve, Solve::Structured(_))
    }

    /// All accelerations at `state` into `out` (inputs already checked).
    pub fn solve(
        &mut self,
        state: &AssemblyState,
        inputs: &[Input],
        out: &mut Flat,
    ) -> Result<(), PlantError> {
        let p = &self.prepared;
        vehicle_forces(
            state,
            inputs,
            &self.disturbance,
            &mut self.force,
            &mut self.moment,
        );
        let ok = match &mut self.solve {
            Solve::Structured(s) => s.solve(p, state, &self.force, out),
            Solve::Dense(d) => d.solve(p, state, &self.force, out),
        };
        if !ok {
            return Err(PlantError::Diverged {
                t: state.t,
                what: "the payload equations are not positive definite or gave a non-finite \
                       acceleration"
                    .into(),
            });
        }
        vehicle_attitudes(
            p,
            state,
            &self.moment,
            &mut out.vehicle_angular_acceleration,
        );
        Ok(())
    }
}
