//! The joint tree of a payload assembly (thesis Ch. 4): the payload is the root link, and
//! each joint below it starts one cable, a chain payload → link nᵢ → … → link 1 →
//! quadrotor that ends at a leaf. The checks shared with the vehicle (missing links,
//! cycles, second roots) are `tree::structure`; this file adds the branching rules.

use super::source::{link_el, Index};
use super::tree::{branch_error, structure};
use crate::ModelError;

/// One cable, from the payload outward: (joint, child link) per step; the last child is
/// the quadrotor, the others are the cable links n, n − 1, …, 1 (none is an error of the
/// build, which first tells a cable that ends at a point mass from a vehicle hung
/// directly on the payload).
#[derive(Debug)]
pub(crate) struct Branch {
    pub steps: Vec<(usize, usize)>,
}

/// The payload (root) and its cables in document order of their first joints.
#[derive(Debug)]
pub(crate) struct AssemblyTree {
    pub root: usize,
    pub branches: Vec<Branch>,
}

/// Orders the links of `robot` into an assembly tree.
pub(crate) fn tree(robot: &urdf_rs::Robot, ix: &Index) -> Result<AssemblyTree, ModelError> {
    let s = structure(robot, ix, "payload")?;
    let root_name = &robot.links[s.root].name;
    if s.child_joints[s.root].is_empty() {
        return Err(ix.err(
            ix.link_line(root_name),
            link_el(root_name),
            "the payload (the root link) carries no cable: an assembly has one joint below \
             the payload per quadrotor",
        ));
    }
    let mut branches = Vec::with_capacity(s.child_joints[s.root].len());
    for &first in &s.child_joints[s.root] {
        let mut steps = vec![(first, s.ends[first].1)];
        let mut at = s.ends[first].1;
        loop {
            match s.child_joints[at].as_slice() {
                [] => break,
                [j] => {
                    steps.push((*j, s.ends[*j].1));
                    at = s.ends[*j].1;
                }
                many => {
                    return Err(branch_error(
                        robot,
                        ix,
                        at,
                        many,
                        "each cable of an assembly is one chain of links from the payload to \
                         its quadrotor, so a cable link has at most one joint below it",
                    ))
                }
            }
        }
        branches.push(Branch { steps });
    }
    Ok(AssemblyTree {
        root: s.root,
        branches,
    })
}
