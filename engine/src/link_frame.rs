//! A cable link's own frame: where its axis points and where its centre of mass and its
//! far joint sit, whichever end of the cable the tree grows from.
//!
//! Every link body's frame origin is its joint to its parent in the tree, and its axis
//! [`LINK_AXIS`] points along the thesis' link direction q (from the vehicle toward the
//! payload), so a link whose joint rotation is the identity hangs straight down under a
//! level parent. In a Ch. 2–3 vehicle the tree grows from the quadrotor, so the origin is
//! the link's vehicle end; in a Ch. 4 assembly it grows from the payload, so the origin is
//! its payload end. The model measures a link's centre of mass from its vehicle end
//! (`CableLink::center_of_mass`, = l for the thesis point mass at the payload end).

use rapier3d_f64::math::Vector;
use slung_models::CableLink;

/// The link axis in the link's own frame: along q, from the vehicle toward the payload.
pub const LINK_AXIS: Vector = Vector::NEG_Z;

/// Which end of a link is its frame origin (its joint to its parent in the tree).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LinkOrigin {
    /// The vehicle end: the tree is rooted at the quadrotor (thesis Ch. 2–3).
    VehicleEnd,
    /// The payload end: the tree is rooted at the rigid payload (thesis Ch. 4).
    PayloadEnd,
}

impl LinkOrigin {
    /// Where `link`'s centre of mass sits in its frame.
    pub fn center_of_mass(self, link: &CableLink) -> Vector {
        match self {
            LinkOrigin::VehicleEnd => LINK_AXIS * link.center_of_mass,
            // At the origin for a thesis link (point mass at the payload end).
            LinkOrigin::PayloadEnd => -LINK_AXIS * (link.length - link.center_of_mass),
        }
    }

    /// Where the joint of the next body in the tree sits in `link`'s frame: its payload
    /// end in a vehicle's tree, its vehicle end in an assembly's.
    pub fn far_end(self, link: &CableLink) -> Vector {
        match self {
            LinkOrigin::VehicleEnd => LINK_AXIS * link.length,
            LinkOrigin::PayloadEnd => -LINK_AXIS * link.length,
        }
    }
}
