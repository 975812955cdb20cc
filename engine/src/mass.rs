//! Mass properties of the engine bodies, from the model.
//!
//! Body frames (rapier, z up): the quadrotor's origin is its centre of mass, axes x
//! forward, y left, z up (the thesis body frame turned by T). A link's origin is its
//! inboard joint and its axis is the local −z axis, so that a link of a level vehicle
//! hangs straight down when its joint rotation is the identity; its centre of mass lies
//! `center_of_mass` metres along that axis.

use rapier3d_f64::math::{Real, Vector};
use rapier3d_f64::prelude::MassProperties;
use slung_models::{CableLink, Quadrotor, VehicleModel};

use crate::boundary::inertia_to_engine;

/// The link axis in the link's own frame: from the inboard joint toward the payload.
pub(crate) const LINK_AXIS: Vector = Vector::NEG_Z;

/// The quadrotor: mass m, inertia J (thesis body frame, turned into the z-up body frame),
/// centre of mass at the origin.
///
/// A diagonal J is passed as principal moments directly; only a J with products of
/// inertia goes through rapier's eigen-decomposition (which then picks the principal
/// frame).
pub(crate) fn quadrotor(q: &Quadrotor) -> MassProperties {
    rigid_body(q.mass, &q.inertia)
}

/// A rigid body of `mass` with the thesis body-frame inertia `inertia` about its centre
/// of mass, which is the body frame's origin (the quadrotor; an assembly's payload).
pub(crate) fn rigid_body(mass: Real, inertia: &slung_geometry::Mat3) -> MassProperties {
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

/// Link i: mass mᵢ at `center_of_mass` along [`LINK_AXIS`], principal inertia from
/// [`link_principal_inertia`] about the link's own axes.
pub(crate) fn link(link: &CableLink, link_inertia: Real) -> MassProperties {
    MassProperties::new(
        LINK_AXIS * link.center_of_mass,
        link.mass,
        link_principal_inertia(link, link_inertia),
    )
}

/// The model the engine actually simulates: `model` with each link's inertia replaced by
/// what `link_principal_inertia` gives it. Run on this model, the analytic plant
/// simulates the same system as the engine (DESIGN.md §4, §5).
pub fn engine_equivalent_model(model: &VehicleModel, link_inertia: Real) -> VehicleModel {
    let mut m = model.clone();
    for l in &mut m.cable {
        let j = link_principal_inertia(l, link_inertia);
        l.inertia = j.x;
        l.axial_inertia = j.z;
    }
    m
}
