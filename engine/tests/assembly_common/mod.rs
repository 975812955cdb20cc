//! The assembly shared by the engine's assembly tests.

use slung_geometry::Vec3;
use slung_models::generator::{AssemblySpec, LinkSpec, PayloadShape, PayloadSpec};
use slung_models::thesis_ch4::ch4_quadrotor;
use slung_models::PayloadAssembly;

/// Three vehicles at asymmetric points of a plate, cables of 2, 3 and 1 links of unequal
/// masses and lengths: an error in the sign of ρ₂ (b₂ right vs URDF y left) or in where a
/// link's mass sits unbalances it.
pub fn asymmetric() -> PayloadAssembly {
    AssemblySpec::new(
        "asymmetric",
        PayloadSpec::solid(
            "plate",
            0.6,
            PayloadShape::Box {
                b1: 0.9,
                b2: 0.8,
                b3: 0.1,
            },
        ),
    )
    .with_carrier(
        ch4_quadrotor(),
        vec![
            LinkSpec::point_mass(0.02, 0.3),
            LinkSpec::point_mass(0.03, 0.2),
        ],
        Vec3::new(0.4, 0.05, -0.05),
    )
    .with_carrier(
        ch4_quadrotor(),
        vec![
            LinkSpec::point_mass(0.01, 0.1),
            LinkSpec::point_mass(0.015, 0.25),
            LinkSpec::point_mass(0.02, 0.15),
        ],
        Vec3::new(-0.2, 0.3, -0.05),
    )
    .with_carrier(
        ch4_quadrotor(),
        vec![LinkSpec::point_mass(0.05, 0.6)],
        Vec3::new(-0.1, -0.35, -0.05),
    )
    .build()
    .unwrap()
}
