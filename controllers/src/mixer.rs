//! The rotor mixer (f, M) ↔ (f₁, …, f₄) and per-rotor saturation (thesis §2.1).
//!
//! Rotor i sits at distance d on the body axes: r₁ = d b₁, r₂ = d b₂, r₃ = −d b₁,
//! r₄ = −d b₂, each thrusting fᵢ along −b₃, with reaction torque τᵢ = (−1)ⁱ c_τf fᵢ about
//! b₃. The moment of rotor i is rᵢ × (−fᵢ e₃) + τᵢ e₃, so
//!
//! ```text
//! [f ]   [  1    1    1    1 ] [f₁]
//! [M₁] = [  0   −d    0    d ] [f₂]
//! [M₂]   [  d    0   −d    0 ] [f₃]
//! [M₃]   [−c_τf c_τf −c_τf c_τf] [f₄]
//! ```
//!
//! (d e₁ × −e₃ = d e₂, d e₂ × −e₃ = −d e₁), with the inverse
//! f₁ = f/4 + M₂/2d − M₃/4c_τf, f₂ = f/4 − M₁/2d + M₃/4c_τf,
//! f₃ = f/4 − M₂/2d − M₃/4c_τf, f₄ = f/4 + M₁/2d + M₃/4c_τf.
//!
//! Saturation clamps every rotor to [f_min, f_max] independently, as the thesis does
//! ("any thrust command above the maximum thrust is saturated"), and maps back: the plant
//! receives the (f, M) the clamped rotors actually produce.

use nalgebra::{Matrix4, Vector4};
use slung_geometry::Vec3;
use slung_models::Rotors;
use slung_plant::Input;

/// The mixer of one quadrotor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotorMixer {
    /// d, m.
    pub arm_length: f64,
    /// c_τf, m.
    pub torque_coefficient: f64,
    /// Per-rotor thrust range, N.
    pub thrust_min: f64,
    /// Per-rotor thrust range, N.
    pub thrust_max: f64,
}

/// The result of saturating a commanded input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Saturated {
    /// The (f, M) the clamped rotors produce.
    pub input: Input,
    /// The clamped rotor thrusts f₁…f₄, N.
    pub rotors: [f64; 4],
    /// True when at least one rotor was clamped.
    pub clamped: bool,
}

impl RotorMixer {
    /// The mixer of a model's rotors.
    pub fn new(rotors: &Rotors) -> Self {
        Self {
            arm_length: rotors.arm_length,
            torque_coefficient: rotors.torque_coefficient,
            thrust_min: rotors.thrust_min,
            thrust_max: rotors.thrust_max,
        }
    }

    /// The 4×4 matrix mapping (f₁, f₂, f₃, f₄) to (f, M₁, M₂, M₃).
    pub fn wrench_matrix(&self) -> Matrix4<f64> {
        let d = self.arm_length;
        let c = self.torque_coefficient;
        Matrix4::new(
            1.0, 1.0, 1.0, 1.0, //
            0.0, -d, 0.0, d, //
            d, 0.0, -d, 0.0, //
            -c, c, -c, c,
        )
    }

    /// Its inverse in closed form, mapping (f, M₁, M₂, M₃) to (f₁, …, f₄).
    pub fn allocation_matrix(&self) -> Matrix4<f64> {
        let a = 0.5 / self.arm_length;
        let b = 0.25 / self.torque_coefficient;
        Matrix4::new(
            0.25, 0.0, a, -b, //
            0.25, -a, 0.0, b, //
            0.25, 0.0, -a, -b, //
            0.25, a, 0.0, b,
        )
    }

    /// f₁…f₄ for a commanded (f, M), unclamped.
    pub fn rotor_thrusts(&self, input: &Input) -> [f64; 4] {
        let w = Vector4::new(input.f, input.moment.x, input.moment.y, input.moment.z);
        let r = self.allocation_matrix() * w;
        [r[0], r[1], r[2], r[3]]
    }

    /// The (f, M) of rotor thrusts f₁…f₄.
    pub fn input_from_rotors(&self, rotors: &[f64; 4]) -> Input {
        let w = self.wrench_matrix() * Vector4::from_column_slice(rotors);
        Input {
            f: w[0],
            moment: Vec3::new(w[1], w[2], w[3]),
        }
    }

    /// Clamps every rotor of the commanded input to its range.
    pub fn saturate(&self, input: &Input) -> Saturated {
        let raw = self.rotor_thrusts(input);
        let mut rotors = raw;
        let mut clamped = false;
        for f in &mut rotors {
            let c = f.clamp(self.thrust_min, self.thrust_max);
            clamped |= c != *f;
            *f = c;
        }
        let input = if clamped {
            self.input_from_rotors(&rotors)
        } else {
            *input
        };
        Saturated {
            input,
            rotors,
            clamped,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use slung_geometry::hat;

    fn thesis() -> RotorMixer {
        RotorMixer {
            arm_length: 0.169,
            torque_coefficient: 0.1056,
            thrust_min: 0.0,
            thrust_max: 3.2,
        }
    }

    #[test]
    fn closed_form_inverse_is_the_inverse() {
        let m = thesis();
        let p = m.wrench_matrix() * m.allocation_matrix();
        assert!((p - Matrix4::identity()).norm() < 1e-14);
    }

    #[test]
    fn wrench_matrix_follows_from_the_rotor_geometry() {
        // Sum of rᵢ × (−fᵢ e₃) + (−1)ⁱ c fᵢ e₃ for each unit rotor thrust.
        let m = thesis();
        let d = m.arm_length;
        let pos = [Vec3::x() * d, Vec3::y() * d, -Vec3::x() * d, -Vec3::y() * d];
        let w = m.wrench_matrix();
        for i in 0..4 {
            let sign = if (i + 1) % 2 == 0 { 1.0 } else { -1.0 };
            let moment = hat(&pos[i]) * (-Vec3::z()) + Vec3::z() * (sign * m.torque_coefficient);
            assert!((w[(0, i)] - 1.0).abs() < 1e-15);
            for k in 0..3 {
                assert!((w[(1 + k, i)] - moment[k]).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn saturation_clamps_and_maps_back() {
        let m = thesis();
        let cmd = Input {
            f: 7.0,
            moment: Vec3::new(0.5, 0.0, 0.0),
        };
        let s = m.saturate(&cmd);
        assert!(s.clamped);
        assert!(s.rotors.iter().all(|f| (0.0..=3.2).contains(f)));
        let back = m.input_from_rotors(&s.rotors);
        assert!((back.f - s.input.f).abs() < 1e-14);
        // Inside the range nothing changes.
        let ok = Input {
            f: 7.0,
            moment: Vec3::new(0.01, -0.02, 0.003),
        };
        assert_eq!(m.saturate(&ok).input, ok);
    }
}
