//! Mass properties of the engine bodies, from the model, and the model the engine
//! therefore simulates.
//!
//! Body frames (rapier, z up): a quadrotor's or a rigid payload's origin is its centre of
//! mass, its axes the thesis body axes turned by T (x forward, y left, z up). A cable
//! link's frame is described in `link_frame`.

use rapier3d_f64::math::{Real, Vector};
use rapier3d_f64::prelude::MassProperties;
use slung_geometry::Mat3;
use slung_models::{CableLink, PayloadAssembly, Quadrotor, VehicleModel};

use crate::boundary::inertia_to_engine;
use crate::link_frame::LinkOrigin;

/// The quadrotor: mass m, inertia J (thesis body frame, turned into the z-up body frame),
/// centre of mass at the origin.
pub(crate) fn quadrotor(q: &Quadrotor) -> MassProperties {
    rigid_body(q.mass, &q.inertia)
}

/// A rigid body of `mass` with the thesis body-frame inertia `inertia` about its centre
/// of mass, which is the body frame's origin (the quadrotor; an assembly's payload).
///
/// A diagonal J is passed as principal moments directly; only a J with products of
/// inertia goes through rapier's eigen-decomposition (which then picks the principal
/// frame).
pub(crate) fn rigid_body(mass: Real, inertia: &Mat3) -> MassProperties {
    let j = inertia_to_engine(inertia);
    let diagonal = j.x_axis.y == 0.0
        && j.x_axis.z == 0.0
        && j.y_axis.x == 0.0
        && j.y_axis.z == 0.0
        && j.z_axis.x == 0.0
        && j.z_axis.y == 0.0;
    if diagonal {
        MassProperties::new(
            Vector::ZERO,
            mass,
            Vector::new(j.x_axis.x, j.y_axis.y, j.z_axis.z),
        )
    } else {
        MassProperties::with_inertia_matrix(Vector::ZERO, mass, j)
    }
}

/// The principal moments (perpendicular, perpendicular, axial) the engine gives `link`,
/// kg m²: the model's values, with `link_inertia` wherever the model has 0 (a point mass
/// needs positive inertia in any engine, DESIGN.md §4).
pub(crate) fn link_principal_inertia(link: &CableLink, link_inertia: Real) -> Vector {
    let or_default = |j: Real| if j > 0.0 { j } else { link_inertia };
    let perpendicular = or_default(link.inertia);
    Vector::new(perpendicular, perpendicular, or_default(link.axial_inertia))
}

/// A cable link whose frame origin is `origin`: mass mᵢ at its centre of mass, principal
/// inertia from [`link_principal_inertia`] about the link's own axes.
pub(crate) fn link(link: &CableLink, origin: LinkOrigin, link_inertia: Real) -> MassProperties {
    MassProperties::new(
        origin.center_of_mass(link),
        link.mass,
        link_principal_inertia(link, link_inertia),
    )
}

/// The model the engine actually simulates: `model` with each link's inertia replaced by
/// what `link_principal_inertia` gives it. Run on this model, the analytic plant
/// simulates the same system as the engine (DESIGN.md §4, §5).
pub fn engine_equivalent_model(model: &VehicleModel, link_inertia: Real) -> VehicleModel {
    let mut m = model.clone();
    m.cable
        .iter_mut()
        .for_each(|l| give_engine_inertia(l, link_inertia));
    m
}

/// The assembly the engine actually simulates: `model` with every link's inertia replaced
/// by what the engine gives it (`link_inertia` wherever the model has 0). Run on this
/// model, the analytic Ch. 4 plant simulates the same system as the engine (DESIGN.md §4,
/// §5).
pub fn engine_equivalent_assembly(model: &PayloadAssembly, link_inertia: Real) -> PayloadAssembly {
    let mut m = model.clone();
    m.carriers
        .iter_mut()
        .flat_map(|c| c.cable.iter_mut())
        .for_each(|l| give_engine_inertia(l, link_inertia));
    m
}

/// Writes into `link` the inertia the engine gives it.
fn give_engine_inertia(link: &mut CableLink, link_inertia: Real) {
    let j = link_principal_inertia(link, link_inertia);
    link.inertia = j.x;
    link.axial_inertia = j.z;
}
