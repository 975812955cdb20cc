//! The thesis' proved domain on the two axes of a region-of-attraction slice, computed
//! from the base scenario's gains and nominal model (docs/sweeps.md, "Region of
//! attraction"), or the reason none is drawn.
//!
//! Only Prop. 2.2 (attitude mode, Ch. 2) gives a domain in terms of initial conditions
//! that a slice can show: Ψ(R(0), R_d) against ‖Ω(0)‖. Prop. 3.3 (Ch. 3) states that
//! gains exist for which the hanging equilibrium is asymptotically stable, and Prop. 4.3
//! (Ch. 4) that the equilibrium is exponentially stable: both are local results about
//! the linearised model, with no region of initial conditions given.

use slung_controllers::stability::attitude_mode_omega_bound;
use slung_controllers::FlightMode;
use slung_geometry::Vec3;

use crate::scenario::ControlSpec;
use crate::sweep::file::{Dimension, Target};
use crate::sweep::{Base, BaseScenario};

/// What the thesis proves on a slice's axes.
#[derive(Clone, Debug)]
pub struct ProvedDomain {
    /// The statement, with the proposition and the numbers, or why there is none.
    pub statement: String,
    /// The region, when the thesis gives one on these axes.
    pub region: Option<AttitudeRegion>,
}

/// {(Ψ(0), ‖Ω(0)‖) : ½ âᵀJâ ‖Ω(0)‖² + k_R Ψ(0) < 2 k_R} (Prop. 2.2, with the energy
/// argument of [`attitude_mode_omega_bound`]).
#[derive(Clone, Debug)]
pub struct AttitudeRegion {
    /// k_R, N m.
    pub k_r: f64,
    /// âᵀJâ of the Ω(0) axis, kg m² (the controller's nominal J).
    pub j_axis: f64,
    /// Which slice axis (0 = x, 1 = y) is the attitude; the other is ‖Ω(0)‖.
    pub attitude_axis: usize,
    /// True when the attitude axis is a rotation angle θ (Ψ = 1 − cos θ), false for Ψ.
    pub attitude_is_angle: bool,
}

impl AttitudeRegion {
    fn psi(&self, v: f64) -> f64 {
        if self.attitude_is_angle {
            1.0 - v.cos()
        } else {
            v
        }
    }

    /// True when the slice point (x, y) lies inside.
    pub fn contains(&self, x: f64, y: f64) -> bool {
        let (a, w) = if self.attitude_axis == 0 {
            (x, y)
        } else {
            (y, x)
        };
        let psi = self.psi(a);
        0.5 * self.j_axis * w * w + self.k_r * psi < 2.0 * self.k_r
    }

    /// The boundary ‖Ω(0)‖ = bound(Ψ(0)) (both signs of Ω) as slice points, sampled at
    /// `n` attitudes over `[lo, hi]`.
    pub fn boundary(&self, lo: f64, hi: f64, n: usize) -> [Vec<(f64, f64)>; 2] {
        let mut up = Vec::with_capacity(n);
        let mut down = Vec::with_capacity(n);
        for k in 0..n {
            let a = lo + (hi - lo) * k as f64 / (n - 1).max(1) as f64;
            let w = attitude_mode_omega_bound(self.k_r, self.j_axis, self.psi(a));
            let (p, q) = if self.attitude_axis == 0 {
                ((a, w), (a, -w))
            } else {
                ((w, a), (-w, a))
            };
            up.push(p);
            down.push(q);
        }
        [up, down]
    }
}

fn none(why: impl Into<String>) -> ProvedDomain {
    ProvedDomain {
        statement: why.into(),
        region: None,
    }
}

/// The proved domain of `base`'s controller on the slice spanned by `dims` (x, y).
pub fn proved_domain(base: &Base, dims: [&Dimension; 2]) -> ProvedDomain {
    let s =
        match &base.scenario {
            BaseScenario::Assembly(_) => return none(
                "Prop. 4.3 (Ch. 4) proves the equilibrium of zero tracking errors exponentially \
                 stable, a local result about the linearised model (Prop. 4.2): the thesis gives \
                 no region of initial conditions, so none is drawn.",
            ),
            BaseScenario::Vehicle(s) => s,
        };
    let g =
        match &s.control {
            ControlSpec::Geometric(g) => g,
            ControlSpec::FlexibleCable(_) => return none(
                "Prop. 3.3 (Ch. 3) proves that gains exist for which the hanging equilibrium is \
                 asymptotically stable, a local result about the linearised model (Prop. 3.2): \
                 the thesis gives no region of initial conditions, so none is drawn.",
            ),
            ControlSpec::OpenLoop(_) => return none("open loop: no controller, no proved domain."),
        };
    let attitude = dims
        .iter()
        .position(|d| matches!(d.target, Target::Psi | Target::RotationAngle));
    let omega = dims.iter().position(|d| d.target == Target::Omega);
    let (Some(attitude_axis), Some(omega_axis)) = (attitude, omega) else {
        return none(
            "Prop. 2.2 gives its domain in Ψ(R(0), R_d) and Ω(0): the slice needs one axis \
             initial.psi or initial.rotation_angle and one initial.Omega; none is drawn on \
             these axes.",
        );
    };
    let phases = g.law.plan.phases();
    let reason = if phases.len() != 1 {
        Some("the controller has more than one phase (the domain is that of one attitude phase)")
    } else if !matches!(phases[0].mode, FlightMode::Attitude { .. }) {
        Some("the controller is in position mode (Prop. 2.3's domain is in Ψ(R(0), R_c(0)) and e_x, not Ω(0))")
    } else if g.law.adaptive.is_some() {
        Some("the controller is adaptive (the argument below is for θ̄_R = 0)")
    } else if s.delta_r != Vec3::zeros() {
        Some("the scenario has a moment disturbance Δ_R (the argument below is for Δ_R = 0)")
    } else if g.mixer.is_some() {
        Some("the scenario saturates the rotors (the proof assumes M is applied as computed)")
    } else if g.law.attitude.k_r.as_scalar().is_none() {
        Some("k_R is per axis (the proposition is stated for a scalar k_R)")
    } else {
        None
    };
    if let Some(r) = reason {
        return none(format!("Prop. 2.2's domain is not drawn: {r}."));
    }
    if let FlightMode::Attitude { reference, .. } = &phases[0].mode {
        let t_end = s.duration;
        let fixed_identity = [0.0, 0.5 * t_end, t_end].iter().all(|&t| {
            let r = reference.sample(t);
            (r.r - slung_geometry::Mat3::identity()).norm() < 1e-12
                && r.omega.norm() < 1e-12
                && r.omega_dot.norm() < 1e-12
        });
        if !fixed_identity {
            return none(
                "Prop. 2.2's domain is not drawn: R_d is not the fixed identity (the slice's Ψ \
                 is Ψ(R(0), I), and the argument below needs Ω_d = 0).",
            );
        }
    }
    let k_r = g.law.attitude.k_r.as_scalar().unwrap_or(0.0);
    let a = &dims[omega_axis].axis;
    let a = Vec3::new(a[0], a[1], a[2]);
    let j_axis = a.dot(&(g.law.inertia * a));
    let lambda_max = g.law.inertia.symmetric_eigenvalues().max();
    let region = AttitudeRegion {
        k_r,
        j_axis,
        attitude_axis,
        attitude_is_angle: dims[attitude_axis].target == Target::RotationAngle,
    };
    ProvedDomain {
        statement: format!(
            "Prop. 2.2 (attitude mode) on D₂ = {{Ψ(R, R_d) < ψ₂ < 2}} (eq. D2). The thesis does not \
             bound Ω(0); its proof needs the trajectory to stay in D₂, which the energy \
             E = ½ e_Ω·Je_Ω + k_R Ψ (Ė = −k_Ω‖e_Ω‖² for a fixed R_d, no Δ_R, θ̄_R = 0) \
             guarantees when E(0) < 2 k_R: the region drawn is \
             ½ âᵀJâ ‖Ω(0)‖² + k_R Ψ(0) < 2 k_R with k_R = {k_r}, âᵀJâ = {j_axis:.6e} kg m² \
             (â = {:?}; for every direction of Ω(0), λ_M(J) = {lambda_max:.6e}). Every case \
             inside it must converge.",
            dims[omega_axis].axis
        ),
        region: Some(region),
    }
}
