//! The payload assemblies of thesis §4.5 (numerical examples), as used by the shipped
//! URDF files `ch4-box.urdf`, `ch4-box-heavy.urdf` and `ch4-rod.urdf`.
//!
//! All vectors are in the thesis frame (b₃ down): an attachment with ρ₃ = −0.1 m is on
//! the top face of a 0.2 m high box. §4.5 gives no rotor data for the Ch. 4 vehicles, so
//! the presets have none (like Ch. 3). Where §4.5 leaves a number out, the choice is
//! slung's and is written in the file's comment:
//! - the heavy box (second case) does not restate ρᵢ: the top corners of the 1.0 × 1.2 ×
//!   0.2 m box, [±0.5, ±0.6, −0.1] m, matching the first case, where ρᵢ are the top
//!   corners of its box;
//! - the rod has no numbers at all: a 0.5 kg rod of 1.0 m along b₁ with radius 0.01 m,
//!   held at its ends ρ = [±0.5, 0, 0] m by one 0.05 kg, 1.0 m link each. An ideal thin rod
//!   has no moment about its axis, which no rigid-body plant can integrate: it gets the
//!   solid cylinder's ½ m r² = 2.5e-5 kg m² (and m(3r² + L²)/12 about the other axes).

use nalgebra::{Matrix3, Vector3};

use crate::generator::{AssemblySpec, LinkSpec, PayloadShape, PayloadSpec};
use crate::{PayloadAssembly, Quadrotor};

/// One of the §4.5 assemblies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ThesisAssembly {
    /// "Stabilization of the Rigid Body": four quadrotors, five-link cables, 0.5 kg box.
    Box,
    /// "Payload Stabilization with Large Initial Attitude Errors": the same vehicles and
    /// cables, a 1.0 kg box of 1.0 × 1.2 × 0.2 m.
    BoxHeavy,
    /// "Two Quadrotors Stabilizing a Rod": two quadrotors, one link each.
    Rod,
}

impl ThesisAssembly {
    /// All of them.
    pub const ALL: [ThesisAssembly; 3] = [Self::Box, Self::BoxHeavy, Self::Rod];

    /// The model name of the shipped file and the command-line key.
    pub fn key(self) -> &'static str {
        match self {
            Self::Box => "ch4-box",
            Self::BoxHeavy => "ch4-box-heavy",
            Self::Rod => "ch4-rod",
        }
    }

    /// Parses [`key`](Self::key).
    pub fn from_key(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|a| a.key() == key)
    }

    /// The generator spec, with the notes that go into the file.
    pub fn spec(self) -> AssemblySpec {
        match self {
            Self::Box => box_spec(
                self.key(),
                0.5,
                [0.6, 0.8, 0.2],
                "Thesis section 4.5, first case (\"Stabilization of the Rigid Body\").",
            ),
            Self::BoxHeavy => {
                let mut s = box_spec(
                    self.key(),
                    1.0,
                    [1.0, 1.2, 0.2],
                    "Thesis section 4.5, second case (\"Payload Stabilization with Large \
                     Initial Attitude Errors\").",
                );
                s.notes.push(
                    "slung's choice: the thesis does not restate rho_i for this box; the cables \
                     are at its top corners [+-0.5, +-0.6, -0.1] m (thesis frame), as in the \
                     first case."
                        .into(),
                );
                s
            }
            Self::Rod => {
                let (half, radius) = (0.5, 0.01);
                let mut s = AssemblySpec::new(
                    self.key(),
                    PayloadSpec::solid(
                        "payload",
                        0.5,
                        PayloadShape::Rod {
                            length: 2.0 * half,
                            radius,
                        },
                    ),
                );
                for x in [half, -half] {
                    s = s.with_carrier(
                        ch4_quadrotor(),
                        vec![LinkSpec::point_mass(0.05, 1.0)],
                        Vector3::new(x, 0.0, 0.0),
                    );
                }
                s.notes = vec![
                    "Thesis section 4.5, third case (\"Two Quadrotors Stabilizing a Rod\").".into(),
                    "slung's choice: the thesis gives no rod numbers; a 0.5 kg rod of 1.0 m along \
                     b1, radius 0.01 m, held at its ends rho = [+-0.5, 0, 0] m by one 0.05 kg, \
                     1.0 m link per quadrotor."
                        .into(),
                    "slung's choice: a thin rod has no moment about its axis; it gets the solid \
                     cylinder's 0.5 m r^2 = 2.5e-5 kg m^2 so that both plants can integrate it."
                        .into(),
                ];
                s
            }
        }
    }

    /// The model.
    pub fn model(self) -> PayloadAssembly {
        // The presets are valid by construction (checked by the tests).
        self.spec()
            .build()
            .unwrap_or_else(|e| unreachable!("thesis preset {}: {e}", self.key()))
    }
}

/// The §4.5 quadrotor: m = 0.755 kg, J = diag[0.557, 0.557, 1.05]×10⁻² kg m², no rotor
/// data, named `quadrotor` (the generator names vehicle i `quadrotor{i}`).
pub fn ch4_quadrotor() -> Quadrotor {
    Quadrotor {
        name: "quadrotor".into(),
        mass: 0.755,
        inertia: Matrix3::from_diagonal(&Vector3::new(0.557e-2, 0.557e-2, 1.05e-2)),
        rotors: None,
        cable_attachment: Vector3::zeros(),
    }
}

/// Four vehicles on five 0.01 kg / 0.15 m links each, at the top corners of a solid box of
/// `dims` (along b₁, b₂, b₃) and `mass`, in the thesis order ρ₁ = [+, −], ρ₂ = [+, +],
/// ρ₃ = [−, −], ρ₄ = [−, +] (b₁, b₂ signs).
fn box_spec(name: &str, mass: f64, dims: [f64; 3], source: &str) -> AssemblySpec {
    let [b1, b2, b3] = dims;
    let mut s = AssemblySpec::new(
        name,
        PayloadSpec::solid("payload", mass, PayloadShape::Box { b1, b2, b3 }),
    );
    for (sx, sy) in [(1.0, -1.0), (1.0, 1.0), (-1.0, -1.0), (-1.0, 1.0)] {
        s = s.with_carrier(
            ch4_quadrotor(),
            vec![LinkSpec::point_mass(0.01, 0.15); 5],
            Vector3::new(sx * b1 / 2.0, sy * b2 / 2.0, -b3 / 2.0),
        );
    }
    s.notes = vec![source.into()];
    s
}

/// §4.5 first case: four 0.755 kg quadrotors on five-link cables (0.01 kg, 0.15 m per
/// link) at ρ₁…₄ = [0.3, ∓0.4, −0.1], [−0.3, ∓0.4, −0.1] m of a 0.5 kg box 0.6 × 0.8 ×
/// 0.2 m (0.6 along b₁, 0.8 along b₂).
pub fn ch4_box() -> PayloadAssembly {
    ThesisAssembly::Box.model()
}

/// §4.5 second case: as [`ch4_box`] with a 1.0 kg box of 1.0 × 1.2 × 0.2 m, cables at its
/// top corners [±0.5, ±0.6, −0.1] m (slung's choice; the thesis does not restate ρ).
pub fn ch4_box_heavy() -> PayloadAssembly {
    ThesisAssembly::BoxHeavy.model()
}

/// §4.5 third case: two quadrotors on one 0.05 kg, 1.0 m link each, holding the ends
/// ρ = [±0.5, 0, 0] m of a 0.5 kg, 1.0 m rod of radius 0.01 m along b₁ (all slung's
/// choice; the rod's axial moment is the solid cylinder's ½ m r²).
pub fn ch4_rod() -> PayloadAssembly {
    ThesisAssembly::Rod.model()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_attachments_are_the_printed_ones() {
        let m = ch4_box();
        let rho: Vec<[f64; 3]> = m.carriers.iter().map(|c| c.attachment.into()).collect();
        assert_eq!(
            rho,
            [
                [0.3, -0.4, -0.1],
                [0.3, 0.4, -0.1],
                [-0.3, -0.4, -0.1],
                [-0.3, 0.4, -0.1]
            ]
        );
        assert_eq!(m.payload.mass, 0.5);
        assert_eq!(m.link_count(), 20);
        // M_T = 0.5 + 4 (0.755 + 5 · 0.01) = 3.72 kg.
        assert!((m.total_mass() - 3.72).abs() < 1e-12);
        for c in &m.carriers {
            assert_eq!(c.quadrotor.mass, 0.755);
            for l in &c.cable {
                assert_eq!((l.mass, l.length, l.center_of_mass), (0.01, 0.15, 0.15));
            }
        }
        assert_eq!(m.carriers[3].cable[4].name, "cable4_link5");
        assert_eq!(m.analytic_limitation(), None);
    }

    #[test]
    fn heavy_box_and_rod() {
        let h = ch4_box_heavy();
        assert_eq!(h.payload.mass, 1.0);
        assert_eq!(h.carriers[0].attachment, Vector3::new(0.5, -0.6, -0.1));
        // J₃₃ = m (1.0² + 1.2²)/12.
        assert!((h.payload.inertia[(2, 2)] - 2.44 / 12.0).abs() < 1e-15);
        let r = ch4_rod();
        assert_eq!(r.vehicle_count(), 2);
        assert_eq!(r.carriers[1].attachment, Vector3::new(-0.5, 0.0, 0.0));
        assert_eq!(r.carriers[0].cable.len(), 1);
        assert!((r.payload.inertia[(0, 0)] - 2.5e-5).abs() < 1e-18);
    }
}
