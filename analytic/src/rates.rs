use slung_geometry::Vec3;
use slung_plant::{LinkState, RigidBodyState};

use crate::lanes::{Lanes, Vec3Lanes};
use crate::rkmk4::So3Maps;

/// The time derivative of a [`State`](slung_plant::State), written as the Lie-algebra
/// elements that move each manifold component: Ṙ = R Ω̂ (body), q̇ᵢ = ω̂ᵢ qᵢ (inertial).
///
/// The same rates describe the payload of an assembly with all its links (flat, in model
/// order), which the assembly's state space extends by the vehicle attitudes: a rigid body
/// on SE(3) with links on S² is one state space in both chapters, so its RKMK4 moves are
/// written here once.
#[derive(Debug, Default)]
pub struct Rates {
    /// ẋ = v, m/s.
    pub x_dot: Vec3,
    /// v̇ = ẍ, m/s².
    pub v_dot: Vec3,
    /// Ω: the body-frame generator of Ṙ = R Ω̂, rad/s.
    pub r_generator: Vec3,
    /// Ω̇, rad/s², body frame.
    pub omega_dot: Vec3,
    /// ωᵢ: the inertial generator of q̇ᵢ = ω̂ᵢ qᵢ, rad/s: the stage state's ωᵢ itself.
    /// Any generator field ξ with q̇ = ξ̂q serves RKMK4 (its order holds for every smooth
    /// one); ωᵢ is tangent at the start of each step (projected after it) and leaves the
    /// tangent plane at the stages by O(h²), which moves the result by less than the
    /// method's error (docs/derivation-ch3.md §6). Its tangential part, taken until
    /// session 13, cost a projection per link and evaluation.
    pub q_generator: Vec<Vec3>,
    /// ω̇ᵢ, rad/s², inertial.
    pub link_omega_dot: Vec<Vec3>,
    /// Power of the inputs and disturbances, (−fRe₃ + W_xθ_x)·v + (M + W_Rθ_R)·Ω, W.
    pub power: f64,
}

impl Clone for Rates {
    fn clone(&self) -> Self {
        Self {
            q_generator: self.q_generator.clone(),
            link_omega_dot: self.link_omega_dot.clone(),
            ..*self
        }
    }

    /// Into the vectors already there (the derived one would allocate new ones): the
    /// RKMK4 step copies a stage's rates every step.
    fn clone_from(&mut self, source: &Self) {
        self.x_dot = source.x_dot;
        self.v_dot = source.v_dot;
        self.r_generator = source.r_generator;
        self.omega_dot = source.omega_dot;
        self.q_generator.clone_from(&source.q_generator);
        self.link_omega_dot.clone_from(&source.link_omega_dot);
        self.power = source.power;
    }
}

impl Rates {
    /// Zeroed rates for `n` links.
    pub fn with_links(n: usize) -> Self {
        Self {
            q_generator: vec![Vec3::zeros(); n],
            link_omega_dot: vec![Vec3::zeros(); n],
            ..Default::default()
        }
    }

    /// `self` += coef·[a, self] on the generators (docs/derivation-ch3.md §6): the
    /// body-trivialised rotation's bracket is −a × b (Ṙ = RΩ̂ acts on the right), a link's
    /// a × b (q̇ = ω̂q acts on the left); the vector parts unchanged.
    #[inline]
    pub(crate) fn add_bracket(&mut self, a: &Rates, coef: f64) {
        self.r_generator = rotation_bracket_added(&a.r_generator, coef, &self.r_generator);
        for (g, ag) in self.q_generator.iter_mut().zip(&a.q_generator) {
            *g = direction_bracket_added(ag, coef, g);
        }
    }

    /// `out` = the rigid body `from` moved by the algebra coordinates u = scale·self:
    /// x + u_x, v + u_v, R exp(û_R), Ω + u_Ω.
    pub(crate) fn move_body<M: So3Maps>(
        &self,
        from: &RigidBodyState,
        scale: f64,
        out: &mut RigidBodyState,
    ) {
        out.x = from.x + self.x_dot * scale;
        out.v = from.v + self.v_dot * scale;
        out.r = M::move_rotation(&from.r, &self.r_generator, scale);
        out.omega = from.omega + self.omega_dot * scale;
    }

    /// `out` = the links `from`, the links `first`, `first + 1`, … of these rates, moved
    /// by u = scale·self: exp(û_qᵢ) qᵢ, ωᵢ + u_ωᵢ.
    ///
    /// Two neighbouring links at a time, one per lane of an SSE2 register (`lanes.rs`):
    /// one at a time the compiler packs a vector's x and y and leaves z alone, and the
    /// cross products shuffle; each lane is the bits of its link moved alone.
    #[inline]
    pub(crate) fn move_links<M: So3Maps>(
        &self,
        first: usize,
        from: &[LinkState],
        scale: f64,
        out: &mut [LinkState],
    ) {
        let n = from.len();
        debug_assert_eq!(out.len(), n);
        let (q_gen, omega_dot, out) = (
            &self.q_generator[first..first + n],
            &self.link_omega_dot[first..first + n],
            &mut out[..n],
        );
        let (from_pairs, q_gen_pairs, omega_dot_pairs) = (
            from.chunks_exact(2),
            q_gen.chunks_exact(2),
            omega_dot.chunks_exact(2),
        );
        let (from_rest, q_gen_rest, omega_dot_rest) = (
            from_pairs.remainder(),
            q_gen_pairs.remainder(),
            omega_dot_pairs.remainder(),
        );
        let mut out_pairs = out.chunks_exact_mut(2);
        let s = Lanes::splat(scale);
        for (((o, f), g), wd) in (&mut out_pairs)
            .zip(from_pairs)
            .zip(q_gen_pairs)
            .zip(omega_dot_pairs)
        {
            let lanes = |a: &Vec3, b: &Vec3| Vec3Lanes::new(a, b);
            let q = M::move_directions(&lanes(&f[0].q, &f[1].q), &lanes(&g[0], &g[1]), scale);
            let omega = lanes(&f[0].omega, &f[1].omega) + lanes(&wd[0], &wd[1]).scale(s);
            for (lane, o) in o.iter_mut().enumerate() {
                o.q = q.lane(lane);
                o.omega = omega.lane(lane);
            }
        }
        for (((o, f), g), wd) in out_pairs
            .into_remainder()
            .iter_mut()
            .zip(from_rest)
            .zip(q_gen_rest)
            .zip(omega_dot_rest)
        {
            o.q = M::move_direction(&f.q, g, scale);
            o.omega = f.omega + wd * scale;
        }
    }

    /// Every vector component, as slices in one fixed order (for the RK4 combination).
    pub(crate) fn parts(&self) -> impl Iterator<Item = &[Vec3]> {
        [
            std::slice::from_ref(&self.x_dot),
            std::slice::from_ref(&self.v_dot),
            std::slice::from_ref(&self.r_generator),
            std::slice::from_ref(&self.omega_dot),
            &self.q_generator,
            &self.link_omega_dot,
        ]
        .into_iter()
    }

    /// [`parts`](Self::parts), mutably, in the same order.
    pub(crate) fn parts_mut(&mut self) -> impl Iterator<Item = &mut [Vec3]> {
        [
            std::slice::from_mut(&mut self.x_dot),
            std::slice::from_mut(&mut self.v_dot),
            std::slice::from_mut(&mut self.r_generator),
            std::slice::from_mut(&mut self.omega_dot),
            &mut self.q_generator,
            &mut self.link_omega_dot,
        ]
        .into_iter()
    }
}

/// b + coef·[a, b] in the algebra of a body-trivialised rotation, [a, b] = −a × b.
#[inline]
pub(crate) fn rotation_bracket_added(a: &Vec3, coef: f64, b: &Vec3) -> Vec3 {
    b - a.cross(b) * coef
}

/// b + coef·[a, b] in the algebra of a link direction, [a, b] = a × b.
#[inline]
pub(crate) fn direction_bracket_added(a: &Vec3, coef: f64, b: &Vec3) -> Vec3 {
    b + a.cross(b) * coef
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::small_angle::Series;

    /// Links moved two at a time are moved as one at a time, to the bit, for an odd and an
    /// even count and from any first generator.
    #[test]
    fn links_in_pairs_move_as_links_alone() {
        let v = |k: usize, j: usize| ((k * 7 + j) as f64 * 1.618).sin();
        let link = |k: usize| LinkState {
            q: Vec3::new(v(k, 0), v(k, 1), v(k, 2)).normalize(),
            omega: Vec3::new(v(k, 3), v(k, 4), v(k, 5)),
        };
        let mut rates = Rates::with_links(9);
        for k in 0..9 {
            rates.q_generator[k] = Vec3::new(v(k, 6), v(k, 7), v(k, 8)) * 10f64.powi(k as i32 % 4);
            rates.link_omega_dot[k] = Vec3::new(v(k, 9), v(k, 10), v(k, 11));
        }
        for (first, n) in [(0, 1), (0, 2), (1, 5), (3, 6), (0, 9)] {
            let from: Vec<LinkState> = (0..n).map(link).collect();
            let mut out = vec![link(99); n];
            rates.move_links::<Series>(first, &from, 0.37e-3, &mut out);
            for (k, (o, f)) in out.iter().zip(&from).enumerate() {
                let q = Series::move_direction(&f.q, &rates.q_generator[first + k], 0.37e-3);
                let omega = f.omega + rates.link_omega_dot[first + k] * 0.37e-3;
                for (a, b) in
                    o.q.iter()
                        .chain(o.omega.iter())
                        .zip(q.iter().chain(omega.iter()))
                {
                    assert_eq!(a.to_bits(), b.to_bits(), "link {k} of {n} from {first}");
                }
            }
        }
    }
}
