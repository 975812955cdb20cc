//! The attitude error function Ψ with weight G and its error vectors (thesis Ch. 2,
//! Prop. 1, eqs. `errr`, `eomega`).

use crate::{vee, Mat3, Vec3};

/// The weight G = diag(g₁, g₂, g₃) of Ψ(R, R_d) = ½ tr[G(I − R_dᵀR)]. Prop. 1 asks for
/// distinct positive gᵢ; G = I (the usual case) is allowed here too, since every
/// property used by the controllers still holds for it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorWeight {
    /// The diagonal (g₁, g₂, g₃), dimensionless, all > 0.
    pub g: Vec3,
}

impl Default for ErrorWeight {
    fn default() -> Self {
        Self {
            g: Vec3::new(1.0, 1.0, 1.0),
        }
    }
}

impl ErrorWeight {
    /// G as a matrix.
    pub fn matrix(&self) -> Mat3 {
        Mat3::from_diagonal(&self.g)
    }

    fn pair_sums(&self) -> [f64; 3] {
        let g = self.g;
        [g.x + g.y, g.y + g.z, g.z + g.x]
    }

    fn pair_differences(&self) -> [f64; 3] {
        let g = self.g;
        [g.x - g.y, g.y - g.z, g.z - g.x]
    }

    /// h₁ = min{gᵢ + gⱼ} of Prop. 1 (iv).
    pub fn h1(&self) -> f64 {
        self.pair_sums().into_iter().fold(f64::INFINITY, f64::min)
    }

    /// b₁ = h₁ / (h₂ + h₃), the constant of the lower bound b₁‖e_R‖² ≤ Ψ (Prop. 1 (iv)).
    pub fn lower_bound_constant(&self) -> f64 {
        let h2 = self
            .pair_differences()
            .into_iter()
            .map(|d| d * d)
            .fold(0.0, f64::max);
        let h3 = self
            .pair_sums()
            .into_iter()
            .map(|s| s * s)
            .fold(0.0, f64::max);
        self.h1() / (h2 + h3)
    }

    /// b₂ = h₁h₄ / (h₅(h₁ − ψ)), the constant of the upper bound Ψ ≤ b₂‖e_R‖², valid
    /// where Ψ < ψ < h₁ and ψ < 2 (Prop. 1 (v)). `None` if ψ is outside that range.
    pub fn upper_bound_constant(&self, psi: f64) -> Option<f64> {
        let h1 = self.h1();
        if !(psi > 0.0 && psi < 2.0 && psi < h1) {
            return None;
        }
        let h4 = self.pair_sums().into_iter().fold(0.0, f64::max);
        let h5 = self
            .pair_sums()
            .into_iter()
            .map(|s| s * s)
            .fold(f64::INFINITY, f64::min);
        Some(h1 * h4 / (h5 * (h1 - psi)))
    }
}

/// Ψ, e_R and e_Ω for one attitude and its command.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudeError {
    /// Ψ(R, R_d) = ½ tr[G(I − R_dᵀR)], dimensionless.
    pub psi: f64,
    /// e_R = ½ (G R_dᵀR − RᵀR_d G)^∨, body frame, dimensionless.
    pub e_r: Vec3,
    /// e_Ω = Ω − RᵀR_d Ω_d, body frame, rad/s.
    pub e_omega: Vec3,
}

impl AttitudeError {
    /// Evaluates Prop. 1 for attitude `r` with body rate `omega` against the command
    /// (`r_d`, `omega_d`), both rates in their own body frames.
    pub fn new(weight: &ErrorWeight, r: &Mat3, omega: &Vec3, r_d: &Mat3, omega_d: &Vec3) -> Self {
        let g = weight.matrix();
        let rd_t_r = r_d.transpose() * r;
        let psi = 0.5 * (g * (Mat3::identity() - rd_t_r)).trace();
        // The bracket is skew already, so vee() (which takes the skew part) returns its
        // exact vee; the ½ is eq. `errr`'s.
        let e_r = vee(&(g * rd_t_r - rd_t_r.transpose() * g)) * 0.5;
        let e_omega = omega - rd_t_r.transpose() * omega_d;
        Self { psi, e_r, e_omega }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{exp_so3, hat};
    use proptest::prelude::*;

    fn vec3(r: f64) -> impl Strategy<Value = Vec3> {
        (-r..r, -r..r, -r..r).prop_map(|(a, b, c)| Vec3::new(a, b, c))
    }

    fn weight() -> impl Strategy<Value = ErrorWeight> {
        (0.2..3.0f64, 0.2..3.0f64, 0.2..3.0f64).prop_map(|(a, b, c)| ErrorWeight {
            g: Vec3::new(a, b, c),
        })
    }

    #[test]
    fn e_r_matches_the_printed_formula() {
        // Direct evaluation of ½(G R_dᵀR − RᵀR_d G)^∨ with an explicit ½, against ours.
        let w = ErrorWeight {
            g: Vec3::new(1.0, 1.5, 2.0),
        };
        let r = exp_so3(&Vec3::new(0.3, -0.2, 0.9));
        let rd = exp_so3(&Vec3::new(-0.1, 0.4, 0.2));
        let g = w.matrix();
        let m = (g * rd.transpose() * r - r.transpose() * rd * g) * 0.5;
        let printed = Vec3::new(m[(2, 1)], m[(0, 2)], m[(1, 0)]);
        let e = AttitudeError::new(&w, &r, &Vec3::zeros(), &rd, &Vec3::zeros());
        assert!((e.e_r - printed).norm() < 1e-15);
    }

    proptest! {
        #[test]
        fn directional_derivative_of_psi_is_e_r_dot_eta(
            w in weight(), a in vec3(3.0), b in vec3(3.0), eta in vec3(1.0)
        ) {
            let r = exp_so3(&a);
            let rd = exp_so3(&b);
            let psi = |r: &Mat3| AttitudeError::new(&w, r, &Vec3::zeros(), &rd, &Vec3::zeros()).psi;
            let eps = 1e-6;
            let fd = (psi(&(r * exp_so3(&(eta * eps)))) - psi(&(r * exp_so3(&(-eta * eps))))) / (2.0 * eps);
            let e = AttitudeError::new(&w, &r, &Vec3::zeros(), &rd, &Vec3::zeros());
            prop_assert!((fd - e.e_r.dot(&eta)).abs() < 1e-8, "fd={fd} e_r·η={}", e.e_r.dot(&eta));
        }

        #[test]
        fn psi_is_zero_at_the_command_and_positive_elsewhere(w in weight(), a in vec3(3.0), b in vec3(1.5)) {
            let rd = exp_so3(&a);
            prop_assume!(b.norm() > 1e-3);
            let at = AttitudeError::new(&w, &rd, &Vec3::zeros(), &rd, &Vec3::zeros());
            prop_assert!(at.psi.abs() < 1e-14);
            prop_assert!(at.e_r.norm() < 1e-14);
            let off = AttitudeError::new(&w, &(rd * exp_so3(&b)), &Vec3::zeros(), &rd, &Vec3::zeros());
            prop_assert!(off.psi > 0.0);
        }

        #[test]
        fn lower_bound_iv_holds(w in weight(), a in vec3(3.0), b in vec3(3.0)) {
            let e = AttitudeError::new(&w, &exp_so3(&a), &Vec3::zeros(), &exp_so3(&b), &Vec3::zeros());
            let b1 = w.lower_bound_constant();
            prop_assert!(b1 * e.e_r.norm_squared() <= e.psi + 1e-12);
        }

        #[test]
        fn upper_bound_v_holds_inside_its_sublevel_set(
            w in weight(), a in vec3(3.0), b in vec3(1.0), frac in 0.3..0.99f64
        ) {
            let psi_bar = frac * w.h1().min(2.0);
            let rd = exp_so3(&a);
            let e = AttitudeError::new(&w, &(rd * exp_so3(&b)), &Vec3::zeros(), &rd, &Vec3::zeros());
            prop_assume!(e.psi < psi_bar);
            let b2 = w.upper_bound_constant(psi_bar).expect("ψ̄ in range");
            prop_assert!(e.psi <= b2 * e.e_r.norm_squared() + 1e-12, "Ψ={} b2={} |e_R|²={}", e.psi, b2, e.e_r.norm_squared());
        }

        #[test]
        fn psi_rate_is_e_r_dot_e_omega(w in weight(), a in vec3(2.0), b in vec3(2.0), om in vec3(2.0), omd in vec3(2.0)) {
            // Prop. 1 (vi): along Ṙ = RΩ̂, Ṙ_d = R_dΩ̂_d, Ψ̇ = e_R · e_Ω.
            let (r, rd) = (exp_so3(&a), exp_so3(&b));
            let h = 1e-6;
            let psi_at = |s: f64| AttitudeError::new(&w, &(r * exp_so3(&(om * s))), &om, &(rd * exp_so3(&(omd * s))), &omd).psi;
            let fd = (psi_at(h) - psi_at(-h)) / (2.0 * h);
            let e = AttitudeError::new(&w, &r, &om, &rd, &omd);
            prop_assert!((fd - e.e_r.dot(&e.e_omega)).abs() < 1e-7);
            let _ = hat(&om);
        }
    }
}
