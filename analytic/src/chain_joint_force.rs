//! The O(n) solve of a chain of point masses on rods whose links have inertia, by the
//! joint forces: a block-tridiagonal system with 3×3 blocks, solved by block Thomas
//! elimination. It is the tension solve (`chain_tension.rs`) with each scalar tension
//! grown into a force vector, and reduces to it when every link inertia is zero.
//! docs/derivation-ch3.md §5b; for a Ch. 4 cable, docs/derivation-ch4.md §5.
//!
//! Points P₀ … Pₙ (P₀ the vehicle, mass m₀, force F = −fRe₃ + Δ_x besides gravity; Pₖ the
//! point mass mₖ of link k), rod k from Pₖ₋₁ to Pₖ of length lₖ and direction qₖ, link k
//! with inertia jₖ about its point mass perpendicular to the rod (no spin). On the
//! constraint set q̇ₖ = Δₖ̇/lₖ with Δₖ = Pₖ − Pₖ₋₁, so the link's rotational energy
//! ½jₖ‖q̇ₖ‖² is ½βₖ‖Δ̇ₖ‖², βₖ = jₖ/lₖ². Let Jₖ be the force rod k exerts on Pₖ₋₁ (and −Jₖ
//! on Pₖ). Newton on every free point,
//!
//!   mₖ P̈ₖ = mₖ g e₃ + [k = 0] F − Jₖ + Jₖ₊₁            (J₀ = 0; Jₙ₊₁ = 0 when free),
//!
//! and the rod: the Lagrangian with multipliers (Hamilton's principle on the constraint
//! set, K = diag(m) + Σ βₖ(eₖ − eₖ₋₁)(eₖ − eₖ₋₁)ᵀ, docs/derivation-ch3.md §5b) gives
//! Jₖ = Tₖqₖ + βₖ Δ̈ₖ: along the rod a free multiplier, across it the link's inertia.
//! With the constraint qₖ·Δ̈ₖ = −lₖ‖q̇ₖ‖² = cₖ this is, with Pₖ⊥ = I − qₖqₖᵀ and
//! Bₖ = qₖqₖᵀ + βₖPₖ⊥ (three equations per rod, the first line its axial part):
//!
//!   Bₖ Δ̈ₖ − Pₖ⊥ Jₖ = cₖ qₖ.
//!
//! Newton gives Δ̈ₖ = ρₖ − μₖJₖ + Jₖ₊₁/mₖ + Jₖ₋₁/mₖ₋₁ with μₖ = 1/mₖ + 1/mₖ₋₁ and
//! ρ₁ = −F/m₀ (gravity cancels; ρₖ = 0 further down), so
//!
//!   −(μₖBₖ + Pₖ⊥) Jₖ + (Bₖ/mₖ) Jₖ₊₁ + (Bₖ/mₖ₋₁) Jₖ₋₁ = cₖqₖ − Bₖρₖ.
//!
//! Every block of row k is a function of qₖ alone, so in qₖ's frame the row is diagonal:
//! axially the tension row (dominant: the off-diagonal terms sum to μₖ, the diagonal's
//! size), across the rod −(μₖβₖ + 1) against off-diagonal terms summing to μₖβₖ. The code
//! scales the transverse pair by sₖ = μₖ/(μₖβₖ + 1), which makes the diagonal block
//! −μₖI. So the system is block diagonally dominant row by row in each row's own frame,
//! as the tension system is, and block Thomas elimination without pivoting stays
//! accurate; the tests measure it on 200-link bent chains against the dense ELwm solve
//! and an independent Cartesian derivation. Then ω̇ₖ = qₖ × (P̈ₖ − P̈ₖ₋₁)/lₖ.
//!
//! For a Ch. 4 cable the last point Pₙ sits on the payload (its mass counted in the
//! payload's rigid body), so P̈ₙ = ä is given: Δ̈ₙ = ä − g e₃ − (F' − Jₙ₋₁ + Jₙ)/mₙ₋₁
//! (F' the force on Pₙ₋₁: F when n = 1), i.e. μₙ = 1/mₙ₋₁ and ρₙ = ä − g e₃ − F'/mₙ₋₁.
//! Only the last row depends on ä, so after elimination Jₙ = yₙ − D̃ₙ⁻¹Bₙ ä, and the cable
//! pulls the payload at its attachment with
//!
//!   −Jₙ = σ − M ä,   σ = −yₙ,   M = −D̃ₙ⁻¹Bₙ (D̃ₙ is negative definite),
//!
//! an effective mass (κqₙqₙᵀ when every jₖ = 0) plus a force.

use nalgebra::Matrix3;
use slung_geometry::Vec3;
use slung_models::GRAVITY;
use slung_plant::LinkState;

/// What the end of the chain is attached to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum ChainEnd {
    /// The last point mass is free (Ch. 3: the payload).
    Free,
    /// The last point mass moves with a body of given acceleration (Ch. 4: the
    /// attachment point on the payload).
    Attached,
}

/// The eliminated block system is singular (only at a non-finite state).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Singular;

/// The joint-force solve of one chain: its constants and the elimination's results.
#[derive(Clone, Debug)]
pub(crate) struct JointForceSolver {
    end: ChainEnd,
    /// 1/mₖ, k = 0 … n.
    inv_mass: Vec<f64>,
    /// Per row (index k − 1), constants of the model computed once: μₖ = 1/mₖ + 1/mₖ₋₁
    /// (1/mₖ₋₁ in an attached last row), 1/mₖ of the point below (0 in an attached last
    /// row) and sβ with βₖ = jₖ/lₖ² and the transverse scaling s = μ/(μβ + 1) (see
    /// `solve`).
    mu: Vec<f64>,
    inv_below: Vec<f64>,
    transverse: Vec<f64>,
    /// lₖ and 1/lₖ, k = 1 … n (index k − 1).
    length: Vec<f64>,
    inv_length: Vec<f64>,
    /// Xₖ = D̃ₖ⁻¹Uₖ (Uₖ = Bₖ/mₖ, the block of Jₖ₊₁ in row k), then nothing more.
    x: Vec<Matrix3<f64>>,
    /// yₖ = D̃ₖ⁻¹r̃ₖ, then the joint forces Jₖ.
    y: Vec<Vec3>,
    /// D̃ₙ⁻¹Bₙ of the last row (attached: minus the cable's effective mass).
    last_response: Matrix3<f64>,
    /// The force on the vehicle of the last solve.
    force: Vec3,
}

impl JointForceSolver {
    /// The solve of a chain hanging from a vehicle of mass `vehicle_mass`, with links of
    /// (mass, length, inertia), vehicle first; `end` says whether the last point is free.
    pub fn new(vehicle_mass: f64, links: &[(f64, f64, f64)], end: ChainEnd) -> Self {
        let n = links.len();
        let inv_mass: Vec<f64> = std::iter::once(vehicle_mass)
            .chain(links.iter().map(|l| l.0))
            .map(|m| 1.0 / m)
            .collect();
        let beta: Vec<f64> = links.iter().map(|l| l.2 / (l.1 * l.1)).collect();
        let (mut mu, mut inv_below, mut transverse) = (vec![], vec![], vec![]);
        for k in 1..=n {
            let inv_above = inv_mass[k - 1];
            let (m, below) = if end == ChainEnd::Attached && k == n {
                (inv_above, 0.0)
            } else {
                (inv_mass[k] + inv_above, inv_mass[k])
            };
            let b = beta[k - 1];
            mu.push(m);
            inv_below.push(below);
            transverse.push(m / (m * b + 1.0) * b);
        }
        Self {
            end,
            inv_mass,
            mu,
            inv_below,
            transverse,
            length: links.iter().map(|l| l.1).collect(),
            inv_length: links.iter().map(|l| 1.0 / l.1).collect(),
            x: vec![Matrix3::zeros(); n],
            y: vec![Vec3::zeros(); n],
            last_response: Matrix3::zeros(),
            force: Vec3::zeros(),
        }
    }

    fn links(&self) -> usize {
        self.length.len()
    }

    /// Eliminates the system at the link directions and rates `links` with `force` on the
    /// vehicle (for an attached chain, at ä = 0 with the response to ä kept). Then
    /// [`accelerations`](Self::accelerations) and, attached,
    /// [`payload_force`](Self::payload_force) read the result.
    pub fn solve(&mut self, links: &[LinkState], force: &Vec3) -> Result<(), Singular> {
        let n = self.links();
        debug_assert_eq!(links.len(), n);
        self.force = *force;
        let ge3 = Vec3::new(0.0, 0.0, GRAVITY);
        // Row k − 1's eliminated inverse times its right-hand side, and its Xₖ₋₁.
        let mut x_above = Matrix3::zeros();
        let mut y_above = Vec3::zeros();
        for k in 1..=n {
            let l = &links[k - 1];
            let q = l.q;
            let attached_last = self.end == ChainEnd::Attached && k == n;
            let inv_above = self.inv_mass[k - 1];
            let (mu, inv_below) = (self.mu[k - 1], self.inv_below[k - 1]);
            // The rod's equations with the transverse pair scaled by s = μ/(μβ + 1):
            // B = qqᵀ + sβP⊥ and sP⊥ in place of P⊥ (same solution), so that the
            // diagonal block −(μB + sP⊥) = −(μqqᵀ + s(μβ + 1)P⊥) is exactly −μI; without
            // the scaling the 3×3 inverses mixed rows of size μ and 1, and round-off grew
            // as μ·n (2e-12 relative at n = 100). sβ is the model's (`transverse`).
            let qqt = q * q.transpose();
            let b = qqt + (Matrix3::identity() - qqt) * self.transverse[k - 1];
            // ρₖ: −F/m₀ in the first row; −g e₃ − F'/mₙ₋₁ in an attached last row (ä
            // apart); gravity cancels elsewhere.
            let mut rho = if k == 1 {
                -force * inv_above
            } else {
                Vec3::zeros()
            };
            if attached_last {
                rho -= ge3;
            }
            let c = -self.length[k - 1] * l.omega.cross(&q).norm_squared();
            let lower = b * inv_above; // the block of Jₖ₋₁
            let diag = Matrix3::from_diagonal_element(-mu) - lower * x_above;
            let rhs = q * c - b * rho - lower * y_above;
            let inv = inverse3(&diag).ok_or(Singular)?;
            let upper = b * inv_below; // the block of Jₖ₊₁ (zero in a last row)
            x_above = inv * upper;
            y_above = inv * rhs;
            self.x[k - 1] = x_above;
            self.y[k - 1] = y_above;
            if k == n {
                self.last_response = inv * b;
            }
        }
        if !y_above.iter().all(|v| v.is_finite()) {
            return Err(Singular);
        }
        Ok(())
    }

    /// Back-substitution for the attachment acceleration `att` (ignored when free): every
    /// joint force, then P̈₀ (returned) and ω̇ₖ of every link into `link_omega_dot`.
    pub fn accelerations(
        &mut self,
        links: &[LinkState],
        att: &Vec3,
        link_omega_dot: &mut [Vec3],
    ) -> Vec3 {
        let n = self.links();
        let ge3 = Vec3::new(0.0, 0.0, GRAVITY);
        if self.end == ChainEnd::Attached {
            // Jₙ = yₙ − D̃ₙ⁻¹Bₙ ä.
            self.y[n - 1] -= self.last_response * att;
        }
        for k in (1..n).rev() {
            let below = self.y[k];
            self.y[k - 1] -= self.x[k - 1] * below;
        }
        let joint = |k: usize| {
            if k >= 1 && k <= n {
                self.y[k - 1]
            } else {
                Vec3::zeros()
            }
        };
        let first = ge3 + (self.force + joint(1)) * self.inv_mass[0];
        let mut above = first;
        for k in 1..=n {
            let point = if self.end == ChainEnd::Attached && k == n {
                *att
            } else {
                ge3 + (joint(k + 1) - joint(k)) * self.inv_mass[k]
            };
            link_omega_dot[k - 1] = links[k - 1].q.cross(&(point - above)) * self.inv_length[k - 1];
            above = point;
        }
        first
    }

    /// The attached cable's action on the payload, −Jₙ = σ − M ä (see the module
    /// comment): (σ, M), inertial frame, M symmetrised. Call after
    /// [`solve`](Self::solve), before [`accelerations`](Self::accelerations).
    pub fn payload_force(&self) -> (Vec3, Matrix3<f64>) {
        debug_assert_eq!(self.end, ChainEnd::Attached);
        let m = self.last_response;
        (-self.y[self.links() - 1], -(m + m.transpose()) * 0.5)
    }
}

/// M⁻¹ of a 3×3 matrix by its adjugate: the rows of M⁻¹ are the cross products of M's
/// columns c₁ × c₂, c₂ × c₀, c₀ × c₁ over det M = c₀ · (c₁ × c₂), with one division
/// for all nine entries. Why not nalgebra's `try_inverse`: it divides each cofactor by
/// the determinant, nine divisions a row of this solve, and the divider bounds the step
/// (docs/performance.md, "Latency"). None when det M is zero, as `try_inverse`.
fn inverse3(m: &Matrix3<f64>) -> Option<Matrix3<f64>> {
    let (c0, c1, c2) = (m.column(0), m.column(1), m.column(2));
    let r0 = c1.cross(&c2);
    let det = c0.dot(&r0);
    if det == 0.0 {
        return None;
    }
    let inv_det = 1.0 / det;
    let (r1, r2) = (c2.cross(&c0), c0.cross(&c1));
    Some(Matrix3::from_rows(&[
        (r0 * inv_det).transpose(),
        (r1 * inv_det).transpose(),
        (r2 * inv_det).transpose(),
    ]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use slung_geometry::project_tangent;

    #[test]
    fn the_adjugate_inverse_is_an_inverse_and_matches_nalgebra() {
        let mut tested = 0;
        for k in 0..200usize {
            let m = Matrix3::from_fn(|i, j| {
                let n = (k * 9 + i * 3 + j) as f64;
                (n * n * 0.371).sin() + (n * 1.93).cos()
            });
            let Some(reference) = m.try_inverse() else {
                continue;
            };
            // Relative to the condition number, as any inverse's error is.
            let cond = m.norm() * reference.norm();
            if cond > 1e8 {
                continue;
            }
            let inv = inverse3(&m).expect("invertible");
            assert!((inv * m - Matrix3::identity()).norm() < 1e-15 * cond, "{m}");
            assert!(
                (inv - reference).norm() < 1e-15 * cond * reference.norm(),
                "{m}"
            );
            tested += 1;
        }
        assert!(tested > 150, "{tested}");
        assert!(inverse3(&Matrix3::zeros()).is_none());
        let singular = Matrix3::new(1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 1.0, 1.0);
        assert!(inverse3(&singular).is_none());
    }

    /// A bent chain of `n` links with inertia `j`, and its link states.
    fn chain(n: usize, j: f64) -> (Vec<(f64, f64, f64)>, Vec<LinkState>) {
        let links = (0..n)
            .map(|k| (0.01 + 0.005 * k as f64, 0.1 + 0.02 * k as f64, j))
            .collect();
        let states = (0..n)
            .map(|k| {
                let a = 0.8 * ((k as f64) * 0.9 + 0.3).sin();
                let q = Vec3::new(a.sin(), 0.4 * a.cos(), a.cos()).normalize();
                LinkState {
                    q,
                    omega: project_tangent(&q, &Vec3::new(2.0 - k as f64, 1.5, -1.0)),
                }
            })
            .collect();
        (links, states)
    }

    #[test]
    fn an_attached_chain_meets_every_rod_constraint_and_newton_at_every_point() {
        for (n, j) in [(1, 0.0), (1, 1e-4), (3, 0.0), (3, 1e-4), (6, 1e-6)] {
            let (links, states) = chain(n, j);
            let m0 = 0.7;
            let force = Vec3::new(0.3, -0.2, -9.0);
            let att = Vec3::new(0.4, -1.1, 0.7);
            let mut s = JointForceSolver::new(m0, &links, ChainEnd::Attached);
            s.solve(&states, &force).unwrap();
            let (sigma, m) = s.payload_force();
            let mut wd = vec![Vec3::zeros(); n];
            s.accelerations(&states, &att, &mut wd);
            // The joint forces after back-substitution, and the points' accelerations.
            let joint: Vec<Vec3> = s.y.clone();
            assert!(
                (-joint[n - 1] - (sigma - m * att)).norm() < 1e-12,
                "n = {n}, j = {j}"
            );
            let ge3 = Vec3::new(0.0, 0.0, GRAVITY);
            let mass = |k: usize| if k == 0 { m0 } else { links[k - 1].0 };
            let mut p = vec![ge3 + (force + joint[0]) / m0];
            for k in 1..n {
                let below = if k < n { joint[k] } else { Vec3::zeros() };
                p.push(ge3 + (below - joint[k - 1]) / mass(k));
            }
            p.push(att);
            for k in 1..=n {
                let l = &states[k - 1];
                let d = p[k] - p[k - 1];
                let c = -links[k - 1].1 * l.omega.cross(&l.q).norm_squared();
                assert!((l.q.dot(&d) - c).abs() < 1e-11, "n = {n}, j = {j}: rod {k}");
                // Jₖ across the rod is βₖ Δ̈ₖ across it.
                let beta = links[k - 1].2 / (links[k - 1].1 * links[k - 1].1);
                let perp = |v: Vec3| v - l.q * l.q.dot(&v);
                assert!(
                    (perp(joint[k - 1]) - perp(d) * beta).norm() < 1e-12,
                    "n = {n}, j = {j}: joint {k} transverse"
                );
                // ω̇ₖ = qₖ × Δ̈ₖ / lₖ.
                assert!((wd[k - 1] - l.q.cross(&d) / links[k - 1].1).norm() < 1e-10);
            }
        }
    }
}
