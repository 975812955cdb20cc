//! The right-hand side of the analytic plant: EL1–EL4 (Ch. 2) with the cable of
//! Prop. 3.1 (Ch. 3) attached at the centre of mass.

use nalgebra::Matrix3;
use slung_geometry::Vec3;
use slung_models::VehicleModel;
use slung_plant::{Disturbance, Input, State};

use crate::chain_joint_force::{ChainEnd, JointForceSolver};
use crate::{accelerations_dense, MassCoefficients, Rates, Solver, TensionSolver};

/// Accelerations of one evaluation: ẍ of the vehicle and ω̇ᵢ of every link.
#[derive(Clone, Debug)]
pub struct Accelerations {
    /// ẍ, m/s², inertial.
    pub x_ddot: Vec3,
    /// ω̇ᵢ, rad/s², inertial.
    pub link_omega_dot: Vec<Vec3>,
}

/// The vector field of one model with one disturbance, with its scratch space.
#[derive(Clone, Debug)]
pub struct VectorField {
    model: VehicleModel,
    coeffs: MassCoefficients,
    j: Matrix3<f64>,
    j_inv: Matrix3<f64>,
    disturbance: Disturbance,
    /// Δ_x and Δ_R when they do not depend on the state (`Disturbance::fixed_parts`), read
    /// once instead of through the regressor at every evaluation.
    fixed_disturbance: Option<(Vec3, Vec3)>,
    solver: Solver,
    linear: LinearSolve,
}

/// The O(n) solve of the model's chain.
#[derive(Clone, Debug)]
enum LinearSolve {
    /// Point masses on massless rods: the tension solve (`chain_tension.rs`).
    Tension(TensionSolver),
    /// Links with inertia: the joint-force solve (`chain_joint_force.rs`).
    JointForce(Box<JointForceSolver>),
}

impl VectorField {
    /// The field of `model` (already validated) under `disturbance`.
    pub fn new(model: VehicleModel, disturbance: Disturbance, solver: Solver) -> Self {
        let j = model.quadrotor.inertia;
        let j_inv = j.try_inverse().unwrap_or_else(Matrix3::zeros);
        Self {
            coeffs: MassCoefficients::new(&model),
            linear: if TensionSolver::applies(&model) {
                LinearSolve::Tension(TensionSolver::new(&model))
            } else {
                let links: Vec<_> = model
                    .cable
                    .iter()
                    .map(|l| (l.mass, l.length, l.inertia))
                    .collect();
                LinearSolve::JointForce(Box::new(JointForceSolver::new(
                    model.quadrotor.mass,
                    &links,
                    ChainEnd::Free,
                )))
            },
            model,
            j,
            j_inv,
            fixed_disturbance: disturbance.fixed_parts(),
            disturbance,
            solver,
        }
    }

    /// The model.
    pub fn model(&self) -> &VehicleModel {
        &self.model
    }

    /// The disturbance.
    pub fn disturbance(&self) -> &Disturbance {
        &self.disturbance
    }

    /// ẍ and ω̇ᵢ at `state` under `input` (the translational part of EL2 / Prop. 3.1).
    pub fn accelerations(&mut self, state: &State, input: &Input) -> Accelerations {
        let mut wd = vec![Vec3::zeros(); self.model.link_count()];
        let external = self.external_force(state, input);
        let x_ddot = self.translational(state, external, &mut wd);
        Accelerations {
            x_ddot,
            link_omega_dot: wd,
        }
    }

    /// −f R e₃ + W_x θ_x (EL2; −fRe₃ + Δ_x in Prop. 3.1).
    fn external_force(&self, state: &State, input: &Input) -> Vec3 {
        let delta_x = match &self.fixed_disturbance {
            Some((delta_x, _)) => *delta_x,
            None => self.disturbance.force(state),
        };
        -state.body.r.column(2) * input.f + delta_x
    }

    /// ẍ for the external force `external` (see [`Self::external_force`]), with the
    /// link accelerations ω̇ᵢ into `wd`.
    fn translational(&mut self, state: &State, external: Vec3, wd: &mut [Vec3]) -> Vec3 {
        match (self.solver, &mut self.linear) {
            (Solver::Recursive, LinearSolve::Tension(t)) => t.accelerations(state, &external, wd),
            (Solver::Recursive, LinearSolve::JointForce(k)) => {
                match k.solve(&state.links, &external) {
                    Ok(()) => k.accelerations(&state.links, &Vec3::zeros(), wd),
                    // Singular only at a non-finite state: let the plant report the divergence.
                    Err(_) => {
                        wd.fill(Vec3::repeat(f64::NAN));
                        Vec3::repeat(f64::NAN)
                    }
                }
            }
            (Solver::Dense, _) => {
                let (xdd, w) = accelerations_dense(&self.model, &self.coeffs, state, &external);
                wd.copy_from_slice(&w);
                xdd
            }
        }
    }

    /// Writes the rates of every state component at `state` into `out`.
    pub fn evaluate(&mut self, state: &State, input: &Input, out: &mut Rates) {
        let b = &state.body;
        let force = self.external_force(state, input);
        let x_ddot = self.translational(state, force, &mut out.link_omega_dot);
        // EL4: J Ω̇ + Ω × JΩ = M + W_R θ_R.
        let delta_r = match &self.fixed_disturbance {
            Some((_, delta_r)) => *delta_r,
            None => self.disturbance.moment(state),
        };
        let moment = input.moment + delta_r;
        let omega_dot = self.j_inv * (moment - b.omega.cross(&(self.j * b.omega)));
        out.x_dot = b.v;
        out.v_dot = x_ddot;
        out.r_generator = b.omega;
        out.omega_dot = omega_dot;
        // The generator of q̇ᵢ = ωᵢ × qᵢ: ωᵢ itself (see `Rates::q_generator`).
        for (g, l) in out.q_generator.iter_mut().zip(&state.links) {
            *g = l.omega;
        }
        out.power = force.dot(&b.v) + moment.dot(&b.omega);
    }
}
