//! The RKMK4 of [`crate::rkmk4`] on the assembly state SO(3) × ℝ³ × SO(3)ⁿ × (S²)^{Σnᵢ}
//! (with the velocities in ℝ³): R₀ = R₀⁰ exp(û₀) and Rᵢ = Rᵢ⁰ exp(ûᵢ) are both
//! body-trivialised, q_ij = exp(û_ij) q_ij⁰. The exponentials are the series of
//! `small_angle`, as for Ch. 3, and an evaluation can fail (a singular payload system).

use slung_geometry::Vec3;
use slung_plant::{AssemblyState, Input, LinkState, PlantError};

use super::accelerations::AssemblyField;
use super::prepared::Flat;
use crate::rates::rotation_bracket_added;
use crate::rkmk4::{LieGroupState, Rkmk4, So3Maps};
use crate::small_angle::Series;
use crate::Rates;

/// The rates of every state component, as the Lie-algebra generators that move it: the
/// payload with every link (flat, in model order) and the power as for a Ch. 3 vehicle
/// ([`Rates`]), and the attitude of each vehicle.
#[derive(Debug, Default)]
pub(crate) struct AssemblyRates {
    /// ẋ₀, v̇₀, Ω₀ (body: the generator of Ṙ₀ = R₀Ω̂₀), Ω̇₀; ω_ij (inertial: the
    /// generator of q̇_ij = ω̂_ij q_ij) and ω̇_ij, flat over links; the power of the inputs
    /// and disturbances, W.
    pub payload_and_links: Rates,
    /// Ωᵢ (body) per vehicle: the generator of Ṙᵢ = RᵢΩ̂ᵢ.
    pub vehicle_r_generator: Vec<Vec3>,
    pub vehicle_omega_dot: Vec<Vec3>,
}

impl Clone for AssemblyRates {
    fn clone(&self) -> Self {
        Self {
            payload_and_links: self.payload_and_links.clone(),
            vehicle_r_generator: self.vehicle_r_generator.clone(),
            vehicle_omega_dot: self.vehicle_omega_dot.clone(),
        }
    }

    /// Into the vectors already there, as [`Rates::clone_from`].
    fn clone_from(&mut self, source: &Self) {
        self.payload_and_links.clone_from(&source.payload_and_links);
        self.vehicle_r_generator
            .clone_from(&source.vehicle_r_generator);
        self.vehicle_omega_dot.clone_from(&source.vehicle_omega_dot);
    }
}

/// The stepper of an assembly of `field`'s model, for states shaped like `template`, with
/// its stage buffers (allocated once per plant).
pub(crate) fn assembly_stepper(
    field: &AssemblyField,
    template: &AssemblyState,
) -> Rkmk4<AssemblyState> {
    let vehicles = field.prepared.model.carriers.len();
    let rates = AssemblyRates {
        payload_and_links: Rates::with_links(field.prepared.link_count()),
        vehicle_r_generator: vec![Vec3::zeros(); vehicles],
        vehicle_omega_dot: vec![Vec3::zeros(); vehicles],
    };
    Rkmk4::new(template, rates, Flat::sized(&field.prepared))
}

impl LieGroupState for AssemblyState {
    type Rates = AssemblyRates;
    type Field = AssemblyField;
    /// The accelerations of one solve.
    type Scratch = Flat;
    type Input = [Input];
    type Error = PlantError;

    fn time(&self) -> f64 {
        self.t
    }

    fn set_time(&mut self, t: f64) {
        self.t = t;
    }

    fn evaluate(
        field: &mut AssemblyField,
        flat: &mut Flat,
        state: &AssemblyState,
        inputs: &[Input],
        out: &mut AssemblyRates,
    ) -> Result<(), PlantError> {
        field.solve(state, inputs, flat)?;
        let p = &state.payload;
        let tree = &mut out.payload_and_links;
        tree.x_dot = p.v;
        tree.v_dot = flat.payload_acceleration;
        tree.r_generator = p.omega;
        tree.omega_dot = flat.payload_angular_acceleration;
        // The solve wrote every ω̇_ij: hand its buffer over instead of copying it (the
        // one handed back is overwritten by the next solve).
        std::mem::swap(&mut tree.link_omega_dot, &mut flat.link_omega_dot);
        let prepared = &field.prepared;
        let mut power = 0.0;
        let mut first = 0;
        for (i, (c, carrier)) in state
            .carriers
            .iter()
            .zip(&prepared.model.carriers)
            .enumerate()
        {
            out.vehicle_r_generator[i] = c.omega;
            out.vehicle_omega_dot[i] = flat.vehicle_angular_acceleration[i];
            // ẋᵢ = v₀ + R₀(Ω₀ × ρᵢ) − Σⱼ l_ij q̇_ij (eq. `xi`), for the power of Fᵢ. The
            // generator of each link is its ω as the state holds it (see `Rates`). Index
            // loops over slices of one length, which the compiler checks once.
            let mut v = p.v + p.r * p.omega.cross(&carrier.attachment);
            let n = c.links.len();
            let (links, generators, lengths) = (
                &c.links[..n],
                &mut tree.q_generator[first..first + n],
                &prepared.length[first..first + n],
            );
            for k in 0..n {
                let l = &links[k];
                generators[k] = l.omega;
                v -= l.omega.cross(&l.q) * lengths[k];
            }
            first += n;
            // Fᵢ = −fᵢRᵢe₃ + Δ_xi, as the solve applied it.
            power += field.force[i].dot(&v) + field.moment[i].dot(&c.omega);
        }
        tree.power = power;
        Ok(())
    }

    fn add_bracket(a: &AssemblyRates, coef: f64, out: &mut AssemblyRates) {
        out.payload_and_links
            .add_bracket(&a.payload_and_links, coef);
        for (g, ag) in out
            .vehicle_r_generator
            .iter_mut()
            .zip(&a.vehicle_r_generator)
        {
            *g = rotation_bracket_added(ag, coef, g);
        }
    }

    fn apply(&self, k: &AssemblyRates, scale: f64, out: &mut AssemblyState) {
        let tree = &k.payload_and_links;
        tree.move_body::<Series>(&self.payload, scale, &mut out.payload);
        let mut g = 0;
        for (i, (bc, oc)) in self
            .carriers
            .iter()
            .zip(out.carriers.iter_mut())
            .enumerate()
        {
            oc.r = Series::move_rotation(&bc.r, &k.vehicle_r_generator[i], scale);
            oc.omega = bc.omega + k.vehicle_omega_dot[i] * scale;
            tree.move_links::<Series>(g, &bc.links, scale, &mut oc.links);
            g += bc.links.len();
        }
    }

    fn parts(r: &AssemblyRates) -> impl Iterator<Item = &[Vec3]> {
        r.payload_and_links
            .parts()
            .chain([&r.vehicle_r_generator[..], &r.vehicle_omega_dot[..]])
    }

    fn parts_mut(r: &mut AssemblyRates) -> impl Iterator<Item = &mut [Vec3]> {
        r.payload_and_links
            .parts_mut()
            .chain([&mut r.vehicle_r_generator[..], &mut r.vehicle_omega_dot[..]])
    }

    fn power(r: &AssemblyRates) -> f64 {
        r.payload_and_links.power
    }

    fn links_mut(&mut self) -> impl Iterator<Item = &mut LinkState> {
        self.carriers.iter_mut().flat_map(|c| c.links.iter_mut())
    }
}
