//! Mass properties of the assembly's engine bodies.
//!
//! Body frames (rapier, z up): the payload's origin is its centre of mass, axes the
//! payload body axes turned by T. A cable link's origin is its payload-side joint and its
//! axis [`LINK_AXIS`] points along q_ij, from the vehicle toward the payload, so the
//! vehicle end is at −l·[`LINK_AXIS`] (up, for a hanging cable) and a link whose rotation
//! is the identity hangs straight. The model measures a link's centre of mass from its
//! vehicle end (`CableLink::center_of_mass`, = l for the thesis point mass at the payload
//! end), so in the link frame it sits at −(l − c)·[`LINK_AXIS`]: at the origin for a
//! thesis link.

use rapier3d_f64::math::{Real, Vector};
use rapier3d_f64::prelude::MassProperties;
use slung_models::{CableLink, PayloadAssembly};

use crate::mass::{link_principal_inertia, LINK_AXIS};

/// Where a link's centre of mass sits in its frame.
pub(crate) fn link_center_of_mass(link: &CableLink) -> Vector {
    -LINK_AXIS * (link.length - link.center_of_mass)
}

/// Where the joint toward the vehicle sits in a link's frame.
pub(crate) fn vehicle_end(link: &CableLink) -> Vector {
    -LINK_AXIS * link.length
}

/// Link (i, j): mass m_ij at [`link_center_of_mass`], principal inertia from the model
/// with `link_inertia` wherever it has 0 (shared with the single vehicle).
pub(crate) fn link(link: &CableLink, link_inertia: Real) -> MassProperties {
    MassProperties::new(
        link_center_of_mass(link),
        link.mass,
        link_principal_inertia(link, link_inertia),
    )
}

/// The assembly the engine actually simulates: `model` with every link's inertia replaced
/// by what the engine gives it (`link_inertia` wherever the model has 0). Run on this
/// model, the analytic Ch. 4 plant simulates the same system as the engine (DESIGN.md §4,
/// §5).
pub fn engine_equivalent_assembly(model: &PayloadAssembly, link_inertia: Real) -> PayloadAssembly {
    let mut m = model.clone();
    for l in m.carriers.iter_mut().flat_map(|c| c.cable.iter_mut()) {
        let j = link_principal_inertia(l, link_inertia);
        l.inertia = j.x;
        l.axial_inertia = j.z;
    }
    m
}
