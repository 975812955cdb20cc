//! What every evaluation of the Ch. 4 vector field needs from the model, computed once,
//! and the flat buffers the solves write into (no allocation per evaluation).

use slung_geometry::{Mat3, Vec3};
use slung_models::PayloadAssembly;
use slung_plant::{AssemblyDisturbance, AssemblyState, Input, PlantError};

use crate::lanes::{Mat3Lanes, Vec3Lanes};

/// The model with its constant data: link offsets into the flat link arrays, the inverse
/// vehicle inertias, the per-link masses and lengths.
#[derive(Clone, Debug)]
pub(crate) struct Prepared {
    pub model: PayloadAssembly,
    /// Index of link (i, 1) in the flat arrays; `offsets[n]` = Σnᵢ.
    pub offsets: Vec<usize>,
    /// Jᵢ⁻¹, vehicle body frame.
    pub vehicle_inertia_inv: Vec<Mat3>,
    /// Per link (flat): 1/m of the point above the link (the vehicle for j = 1), 1/kg.
    pub inv_mass_above: Vec<f64>,
    /// Per link (flat): l_ij, m.
    pub length: Vec<f64>,
    /// Per link (flat): 1/l_ij, 1/m.
    pub inv_length: Vec<f64>,
    /// Jᵢ and Jᵢ⁻¹ of vehicles 2k and 2k + 1, one per lane (`vehicle_attitudes`).
    pub vehicle_inertia_pairs: Vec<(Mat3Lanes, Mat3Lanes)>,
}

impl Prepared {
    /// Checks the model (`validate`, `analytic_limitation`) and prepares it.
    pub fn new(model: PayloadAssembly) -> Result<Self, PlantError> {
        model.validate()?;
        if let Some(why) = model.analytic_limitation() {
            return Err(PlantError::Unsupported(why));
        }
        let mut offsets = Vec::with_capacity(model.carriers.len() + 1);
        let mut acc = 0;
        for c in &model.carriers {
            offsets.push(acc);
            acc += c.cable.len();
        }
        offsets.push(acc);
        let mut vehicle_inertia_inv = Vec::with_capacity(model.carriers.len());
        for c in &model.carriers {
            // validate() has checked that Jᵢ is symmetric positive definite.
            let inv = c.quadrotor.inertia.try_inverse().ok_or_else(|| {
                PlantError::Unsupported(format!("{}: inertia is singular", c.quadrotor.name))
            })?;
            vehicle_inertia_inv.push(inv);
        }
        let mut inv_mass_above = Vec::with_capacity(acc);
        let mut length = Vec::with_capacity(acc);
        for c in &model.carriers {
            let mut above = c.quadrotor.mass;
            for l in &c.cable {
                inv_mass_above.push(1.0 / above);
                length.push(l.length);
                above = l.mass;
            }
        }
        let inv_length = length.iter().map(|l| 1.0 / l).collect();
        let vehicle_inertia_pairs = model
            .carriers
            .chunks_exact(2)
            .zip(vehicle_inertia_inv.chunks_exact(2))
            .map(|(c, inv)| {
                let (ja, jb) = (&c[0].quadrotor.inertia, &c[1].quadrotor.inertia);
                (Mat3Lanes::new(ja, jb), Mat3Lanes::new(&inv[0], &inv[1]))
            })
            .collect();
        Ok(Self {
            model,
            offsets,
            vehicle_inertia_inv,
            inv_mass_above,
            length,
            inv_length,
            vehicle_inertia_pairs,
        })
    }

    /// Σnᵢ.
    pub fn link_count(&self) -> usize {
        self.offsets[self.offsets.len() - 1]
    }

    /// Checks that `state` fits the model (numbers of vehicles and links) and is finite.
    pub fn check_shape(&self, state: &AssemblyState) -> Result<(), PlantError> {
        let bad = |s: String| Err(PlantError::Input(format!("state: {s}")));
        if state.carriers.len() != self.model.carriers.len() {
            return bad(format!(
                "{} vehicle states for a model of {} vehicles",
                state.carriers.len(),
                self.model.carriers.len()
            ));
        }
        for (c, m) in state.carriers.iter().zip(&self.model.carriers) {
            if c.links.len() != m.cable.len() {
                return bad(format!(
                    "{}: {} link states for a cable of {} links",
                    m.quadrotor.name,
                    c.links.len(),
                    m.cable.len()
                ));
            }
        }
        if !state.is_finite() {
            return bad("a component is NaN or infinite".into());
        }
        Ok(())
    }

    /// Checks that there is one finite input per vehicle.
    pub fn check_inputs(&self, t: f64, inputs: &[Input]) -> Result<(), PlantError> {
        let n = self.model.carriers.len();
        if inputs.len() != n {
            return Err(PlantError::Input(format!(
                "{} inputs for an assembly of {n} vehicles (one per vehicle, in model order)",
                inputs.len()
            )));
        }
        if let Some((i, u)) = inputs.iter().enumerate().find(|(_, u)| !u.is_finite()) {
            return Err(PlantError::Input(format!(
                "input of vehicle {} ({}) at t = {t} s is not finite: f = {}, M = {:?}",
                i + 1,
                self.model.carriers[i].quadrotor.name,
                u.f,
                u.moment
            )));
        }
        Ok(())
    }

    /// Checks that each disturbance list is empty or has one finite entry per vehicle.
    pub fn check_disturbance(&self, d: &AssemblyDisturbance) -> Result<(), PlantError> {
        let n = self.model.carriers.len();
        for (what, list) in [
            ("vehicle_force", &d.vehicle_force),
            ("vehicle_moment", &d.vehicle_moment),
        ] {
            if !list.is_empty() && list.len() != n {
                return Err(PlantError::Input(format!(
                    "disturbance {what} has {} entries for {n} vehicles (give none or one per vehicle)",
                    list.len()
                )));
            }
            if list.iter().any(|v| !v.iter().all(|c| c.is_finite())) {
                return Err(PlantError::Input(format!(
                    "disturbance {what} has a non-finite entry"
                )));
            }
        }
        Ok(())
    }
}

/// The accelerations of one evaluation, links flat in model order.
#[derive(Clone, Debug, Default)]
pub(crate) struct Flat {
    /// ẍ₀, inertial.
    pub payload_acceleration: Vec3,
    /// Ω̇₀, payload body frame.
    pub payload_angular_acceleration: Vec3,
    /// Ω̇ᵢ, vehicle body frame.
    pub vehicle_angular_acceleration: Vec<Vec3>,
    /// ω̇_ij, inertial.
    pub link_omega_dot: Vec<Vec3>,
    /// ẋᵢ, inertial (for the power of Fᵢ): the structured solve forms every q̇_ij on its
    /// way, so it sums them here instead of the evaluation forming them again.
    pub vehicle_velocity: Vec<Vec3>,
}

impl Flat {
    pub fn sized(p: &Prepared) -> Self {
        Self {
            vehicle_angular_acceleration: vec![Vec3::zeros(); p.model.carriers.len()],
            link_omega_dot: vec![Vec3::zeros(); p.link_count()],
            vehicle_velocity: vec![Vec3::zeros(); p.model.carriers.len()],
            ..Default::default()
        }
    }
}

/// The applied (non-gravitational) force on each vehicle's point mass, inertial:
/// Fᵢ = −fᵢRᵢe₃ + Δ_xi (thesis §4.1 thrust, plus the Ch. 3 disturbance per vehicle), and
/// the moment on each vehicle, Mᵢ + Δ_Ri, body frame.
pub(crate) fn vehicle_forces(
    state: &AssemblyState,
    inputs: &[Input],
    d: &AssemblyDisturbance,
    force: &mut [Vec3],
    moment: &mut [Vec3],
) {
    for (i, (c, u)) in state.carriers.iter().zip(inputs).enumerate() {
        force[i] = -c.r.column(2) * u.f + d.force(i);
        moment[i] = u.moment + d.moment(i);
    }
}

/// ẋᵢ = v₀ + R₀(Ω₀ × ρᵢ) − Σⱼ l_ij q̇_ij (eq. `xi`), q̇_ij = ω_ij × q_ij, inertial: the
/// velocity of vehicle i. The structured solve's paired cables sum the same terms in the
/// same order as they eliminate (`structured::eliminate`).
pub(crate) fn vehicle_velocity(p: &Prepared, state: &AssemblyState, i: usize) -> Vec3 {
    let pay = &state.payload;
    let mut v = pay.v + pay.r * pay.omega.cross(&p.model.carriers[i].attachment);
    let first = p.offsets[i];
    let links = &state.carriers[i].links;
    for (l, length) in links.iter().zip(&p.length[first..first + links.len()]) {
        v -= l.omega.cross(&l.q) * *length;
    }
    v
}

/// The attitude equation of every vehicle, Jᵢ Ω̇ᵢ + Ωᵢ × JᵢΩᵢ = Mᵢ + Δ_Ri (EOMM4 with
/// the dot that the print lacks). The cable joins the centre of mass, so no cable force
/// has a moment on the vehicle and this decouples exactly. `moment`: Mᵢ + Δ_Ri
/// ([`vehicle_forces`]).
pub(crate) fn vehicle_attitudes(
    p: &Prepared,
    state: &AssemblyState,
    moment: &[Vec3],
    out: &mut [Vec3],
) {
    let n = p.model.carriers.len();
    let (carriers, moment, out) = (&state.carriers[..n], &moment[..n], &mut out[..n]);
    // Two vehicles at a time, one per lane (`lanes.rs`; each lane the bits of its vehicle
    // alone), an odd one alone.
    for (k, (inertia, inverse)) in p.vehicle_inertia_pairs.iter().enumerate() {
        let (a, b) = (2 * k, 2 * k + 1);
        let omega = Vec3Lanes::new(&carriers[a].omega, &carriers[b].omega);
        let m = Vec3Lanes::new(&moment[a], &moment[b]);
        let omega_dot = inverse.mul_vec(&(m - omega.cross(&inertia.mul_vec(&omega))));
        out[a] = omega_dot.lane(0);
        out[b] = omega_dot.lane(1);
    }
    for i in 2 * p.vehicle_inertia_pairs.len()..n {
        let j = &p.model.carriers[i].quadrotor.inertia;
        let omega = carriers[i].omega;
        out[i] = p.vehicle_inertia_inv[i] * (moment[i] - omega.cross(&(j * omega)));
    }
}
