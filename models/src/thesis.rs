//! The vehicles of the thesis with their printed parameters, as used by the shipped URDF
//! files and the generator.

use nalgebra::{Matrix3, Vector3};

use crate::{Quadrotor, Rotors};

/// One of the thesis vehicles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ThesisVehicle {
    /// §2.5: m = 0.755 kg, the full J, d = 0.169 m, c_τf = 0.1056, fᵢ ≤ 3.2 N; no cable.
    Ch2,
    /// §3.5: m = 0.5 kg, J = diag[0.557, 0.557, 1.05]×10⁻² kg m², five links of 0.1 kg and
    /// 0.1 m (the last mass is the payload). §3.5 gives no rotor data.
    Ch3,
    /// Ch. 5 "Payload Stabilization with one Quadrotor": 0.791 kg, J = diag[0.56, 0.56,
    /// 1.05]×10⁻² kg m², d = 0.169 m, c_τf = 0.1056 m, a 0.036 kg payload on one 0.7 m
    /// link. Ch. 5 prints no rotor limit; the 3.2 N of §2.5 is used (same laboratory
    /// vehicle and motors).
    Ch5,
}

impl ThesisVehicle {
    /// All of them.
    pub const ALL: [ThesisVehicle; 3] = [Self::Ch2, Self::Ch3, Self::Ch5];

    /// The short name used on the command line: `ch2`, `ch3`, `ch5`.
    pub fn key(self) -> &'static str {
        match self {
            Self::Ch2 => "ch2",
            Self::Ch3 => "ch3",
            Self::Ch5 => "ch5",
        }
    }

    /// The model name of the shipped file (`ch2-quadrotor`, `ch3-five-link`, `ch5-one-link`).
    pub fn model_name(self) -> &'static str {
        match self {
            Self::Ch2 => "ch2-quadrotor",
            Self::Ch3 => "ch3-five-link",
            Self::Ch5 => "ch5-one-link",
        }
    }

    /// Parses [`key`](Self::key).
    pub fn from_key(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|v| v.key() == key)
    }

    /// The quadrotor, thesis body frame, named `quadrotor`, attached at its centre of mass.
    pub fn quadrotor(self) -> Quadrotor {
        let (mass, inertia, rotors) = match self {
            // The printed J is not exactly symmetric (0.0618 vs 0.06177, −0.0251 vs
            // −0.02502, 0.0101 vs 0.01007, ×10⁻²); slung uses the mean of each pair.
            Self::Ch2 => (
                0.755,
                Matrix3::new(
                    5.5711e-2,
                    0.061785e-2,
                    -0.02506e-2,
                    0.061785e-2,
                    5.5757e-2,
                    0.010085e-2,
                    -0.02506e-2,
                    0.010085e-2,
                    1.05053e-2,
                ),
                Some(Rotors {
                    arm_length: 0.169,
                    torque_coefficient: 0.1056,
                    thrust_min: 0.0,
                    thrust_max: 3.2,
                }),
            ),
            Self::Ch3 => (
                0.5,
                Matrix3::from_diagonal(&Vector3::new(0.557e-2, 0.557e-2, 1.05e-2)),
                None,
            ),
            Self::Ch5 => (
                0.791,
                Matrix3::from_diagonal(&Vector3::new(0.56e-2, 0.56e-2, 1.05e-2)),
                Some(Rotors {
                    arm_length: 0.169,
                    torque_coefficient: 0.1056,
                    thrust_min: 0.0,
                    thrust_max: 3.2,
                }),
            ),
        };
        Quadrotor {
            name: "quadrotor".into(),
            mass,
            inertia,
            rotors,
            cable_attachment: Vector3::zeros(),
        }
    }

    /// The cable of the thesis example, (mass kg, length m) per link, vehicle to payload.
    pub fn cable(self) -> Vec<(f64, f64)> {
        match self {
            Self::Ch2 => Vec::new(),
            Self::Ch3 => vec![(0.1, 0.1); 5],
            Self::Ch5 => vec![(0.036, 0.7)],
        }
    }
}
