//! The RKMK4 of [`crate::rkmk4`] on the assembly state SO(3) × ℝ³ × SO(3)ⁿ × (S²)^{Σnᵢ}
//! (with the velocities in ℝ³): R₀ = R₀⁰ exp(û₀) and Rᵢ = Rᵢ⁰ exp(ûᵢ) are both
//! body-trivialised, q_ij = exp(û_ij) q_ij⁰. The exponentials are the series of
//! `small_angle`, as for Ch. 3, and an evaluation can fail (a singular payload system).

use slung_geometry::Vec3;
use slung_plant::{AssemblyState, Input, LinkState, PlantError};

use super::accelerations::AssemblyField;
use super::prepared::Flat;
use crate::lanes::{Lanes, Mat3Lanes, Vec3Lanes};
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
        for (i, c) in state.carriers.iter().enumerate() {
            out.vehicle_r_generator[i] = c.omega;
            out.vehicle_omega_dot[i] = flat.vehicle_angular_acceleration[i];
            // The generator of each link is its ω as the state holds it (see `Rates`).
            let first = prepared.offsets[i];
            let generators = &mut tree.q_generator[first..first + c.links.len()];
            for (g, l) in generators.iter_mut().zip(&c.links) {
                *g = l.omega;
            }
            // Fᵢ = −fᵢRᵢe₃ + Δ_xi, as the solve applied it, at the ẋᵢ the solve summed.
            power += field.force[i].dot(&flat.vehicle_velocity[i]) + field.moment[i].dot(&c.omega);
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
        // The vehicles' attitudes two at a time, one per lane (`lanes.rs`; each lane the
        // bits of its vehicle alone), an odd one alone.
        let n = self.carriers.len();
        let (from, to) = (&self.carriers[..], &mut out.carriers[..n]);
        let (generators, omega_dots) = (&k.vehicle_r_generator[..n], &k.vehicle_omega_dot[..n]);
        let s = Lanes::splat(scale);
        let mut to_pairs = to.chunks_exact_mut(2);
        for (((o, f), g), wd) in (&mut to_pairs)
            .zip(from.chunks_exact(2))
            .zip(generators.chunks_exact(2))
            .zip(omega_dots.chunks_exact(2))
        {
            let r = Series::move_rotations(
                &Mat3Lanes::new(&f[0].r, &f[1].r),
                &Vec3Lanes::new(&g[0], &g[1]),
                scale,
            );
            let omega =
                Vec3Lanes::new(&f[0].omega, &f[1].omega) + Vec3Lanes::new(&wd[0], &wd[1]).scale(s);
            for (lane, o) in o.iter_mut().enumerate() {
                o.r = r.lane(lane);
                o.omega = omega.lane(lane);
            }
        }
        let paired = n - n % 2;
        for (i, o) in (paired..n).zip(to_pairs.into_remainder()) {
            let f = &from[i];
            o.r = Series::move_rotation(&f.r, &generators[i], scale);
            o.omega = f.omega + omega_dots[i] * scale;
        }
        let mut g = 0;
        for (bc, oc) in self.carriers.iter().zip(out.carriers.iter_mut()) {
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
