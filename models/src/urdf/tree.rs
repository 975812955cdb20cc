//! The joint tree of a slung URDF file, checked and ordered into cables.
//!
//! Both kinds of file are one tree of spherical joints: a vehicle (thesis Ch. 2–3) is
//! the quadrotor at the root with one cable chain below it ([`chain`]); a payload
//! assembly (Ch. 4) is the payload at the root with one cable chain per vehicle, each
//! ending at its quadrotor ([`assembly_tree`]). What they share is checked once here:
//! the tree itself ([`structure`]: a joint to a missing link, a cycle, a second root) and
//! the rule that a cable is a chain, one joint below each link ([`cable_below`]). Every
//! error names the joint or link and its line.

use std::collections::HashMap;

use super::source::{joint_el, link_el, Index};
use crate::ModelError;

/// One step along a cable: the joint and the link below it (indices into
/// `robot.joints` and `robot.links`).
pub(crate) type Step = (usize, usize);

/// A vehicle's cable, root first: the root link's index in `robot.links` (the
/// quadrotor), then for each cable link the joint above it and the link.
#[derive(Debug)]
pub(crate) struct Chain {
    pub root: usize,
    pub steps: Vec<Step>,
}

/// One cable of an assembly, from the payload outward: (joint, child link) per step; the
/// last child is the quadrotor, the others are the cable links n, n − 1, …, 1 (none is an
/// error of the build, which first tells a cable that ends at a point mass from a
/// vehicle hung directly on the payload).
#[derive(Debug)]
pub(crate) struct Branch {
    pub steps: Vec<Step>,
}

/// An assembly: the payload (root) and its cables in document order of their first
/// joints.
#[derive(Debug)]
pub(crate) struct AssemblyTree {
    pub root: usize,
    pub branches: Vec<Branch>,
}

/// The parent/child structure of a joint tree with one root, checked (no joint to a
/// missing link, no cycle, no second root).
#[derive(Debug)]
struct Structure {
    /// The root link.
    pub root: usize,
    /// The joints below each link, in document order.
    pub child_joints: Vec<Vec<usize>>,
    /// (parent link, child link) of each joint.
    pub ends: Vec<(usize, usize)>,
}

/// Orders the links of `robot` into the vehicle chain.
pub(crate) fn chain(robot: &urdf_rs::Robot, ix: &Index) -> Result<Chain, ModelError> {
    let s = structure(robot, ix, "quadrotor")?;
    const ONE_CHAIN: &str = "a slung vehicle is one chain of cable links below the quadrotor, \
                             so each link has at most one joint below it";
    // A root with several cables is the shape of an assembly whose marker is missing.
    let why = if s.child_joints[s.root].len() > 1 {
        format!(
            "{ONE_CHAIN}; several quadrotors carrying this link as their payload are an \
             assembly, which the file marks with a <slung:assembly> element \
             (models/README.md)"
        )
    } else {
        ONE_CHAIN.to_string()
    };
    let steps = cable_below(robot, ix, &s, s.root, &why)?;
    Ok(Chain {
        root: s.root,
        steps,
    })
}

/// Orders the links of `robot` into an assembly tree: each joint below the payload
/// starts one cable, a chain payload → link nᵢ → … → link 1 → quadrotor that ends at a
/// leaf.
pub(crate) fn assembly_tree(
    robot: &urdf_rs::Robot,
    ix: &Index,
) -> Result<AssemblyTree, ModelError> {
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
        let top = s.ends[first].1;
        let mut steps = vec![(first, top)];
        steps.extend(cable_below(
            robot,
            ix,
            &s,
            top,
            "each cable of an assembly is one chain of links from the payload to its \
             quadrotor, so a cable link has at most one joint below it",
        )?);
        branches.push(Branch { steps });
    }
    Ok(AssemblyTree {
        root: s.root,
        branches,
    })
}

/// The chain of joints and links below link `from`, down to a leaf: a cable (of either
/// kind of file) is a chain, so a link with several child joints is an error; `why` says
/// so in the terms of that file.
fn cable_below(
    robot: &urdf_rs::Robot,
    ix: &Index,
    s: &Structure,
    from: usize,
    why: &str,
) -> Result<Vec<Step>, ModelError> {
    let mut steps = Vec::new();
    let mut at = from;
    loop {
        match s.child_joints[at].as_slice() {
            [] => return Ok(steps),
            [j] => {
                steps.push((*j, s.ends[*j].1));
                at = s.ends[*j].1;
            }
            many => return Err(branch_error(robot, ix, at, many, why)),
        }
    }
}

/// The error for link `at` with several child joints where one chain is expected.
fn branch_error(
    robot: &urdf_rs::Robot,
    ix: &Index,
    at: usize,
    joints: &[usize],
    why: &str,
) -> ModelError {
    let name = &robot.links[at].name;
    ix.err(
        ix.link_line(name),
        link_el(name),
        format!(
            "has {} child joints ({}): {why}",
            joints.len(),
            joints
                .iter()
                .map(|&j| format!("\"{}\"", robot.joints[j].name))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    )
}

/// Checks the joint tree of `robot` and finds its root; `root_role` names what the root
/// must be ("quadrotor", "payload") in the message about a second root.
fn structure(robot: &urdf_rs::Robot, ix: &Index, root_role: &str) -> Result<Structure, ModelError> {
    let by_name: HashMap<&str, usize> = robot
        .links
        .iter()
        .enumerate()
        .map(|(i, l)| (l.name.as_str(), i))
        .collect();
    let names = || {
        robot
            .links
            .iter()
            .map(|l| format!("\"{}\"", l.name))
            .collect::<Vec<_>>()
            .join(", ")
    };
    // The joint above each link, and the joints below it.
    let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
    let mut child_joints: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
    let mut ends = Vec::with_capacity(robot.joints.len());
    for (j, joint) in robot.joints.iter().enumerate() {
        let line = ix.joint_line(&joint.name);
        let el = joint_el(&joint.name);
        let find = |end: &str, link: &str| {
            by_name.get(link).copied().ok_or_else(|| {
                ix.err(
                    line,
                    &el,
                    format!(
                        "{end} link \"{link}\" does not exist (the links are {})",
                        names()
                    ),
                )
            })
        };
        let p = find("parent", &joint.parent.link)?;
        let c = find("child", &joint.child.link)?;
        if p == c {
            return Err(ix.err(
                line,
                &el,
                format!(
                    "joins link \"{}\" to itself: the joints form a cycle",
                    joint.parent.link
                ),
            ));
        }
        if let Some(other) = parent_joint[c] {
            return Err(ix.err(
                line,
                &el,
                format!(
                    "link \"{}\" is already the child of joint \"{}\": each link has one parent \
                     joint, so two would close a cycle",
                    joint.child.link, robot.joints[other].name
                ),
            ));
        }
        parent_joint[c] = Some(j);
        child_joints[p].push(j);
        ends.push((p, c));
    }
    // Cycles: with at most one parent each, walking up from a link either reaches a root
    // or a link known to lead to one, or comes back to a link already on the walk. Each
    // link is walked over once (linear in the number of links).
    const UNSEEN: u8 = 0;
    const ON_WALK: u8 = 1;
    const REACHES_ROOT: u8 = 2;
    let mut state = vec![UNSEEN; robot.links.len()];
    for start in 0..robot.links.len() {
        let mut walk = Vec::new();
        let mut at = start;
        while state[at] != REACHES_ROOT {
            let Some(j) = parent_joint[at] else {
                break;
            };
            if state[at] == ON_WALK {
                let cycle_start = walk.iter().position(|&(l, _)| l == at).unwrap_or(0);
                let joints: Vec<String> = walk[cycle_start..]
                    .iter()
                    .map(|&(_, j): &(usize, usize)| format!("\"{}\"", robot.joints[j].name))
                    .collect();
                let jname = &robot.joints[walk[cycle_start].1].name;
                return Err(ix.err(
                    ix.joint_line(jname),
                    joint_el(jname),
                    format!(
                        "the joints {} form a cycle (link \"{}\" is its own ancestor); a \
                         vehicle is a tree",
                        joints.join(", "),
                        robot.links[at].name
                    ),
                ));
            }
            state[at] = ON_WALK;
            walk.push((at, j));
            at = ends[j].0;
        }
        state[at] = REACHES_ROOT;
        for (l, _) in walk {
            state[l] = REACHES_ROOT;
        }
    }
    let roots: Vec<usize> = (0..robot.links.len())
        .filter(|&l| parent_joint[l].is_none())
        .collect();
    if roots.len() > 1 {
        let second = &robot.links[roots[1]].name;
        return Err(ix.err(
            ix.link_line(second),
            link_el(second),
            format!(
                "several root links ({}): every link but the {root_role} must be the child of \
                 a joint, so that the model is one tree",
                roots
                    .iter()
                    .map(|&r| format!("\"{}\"", robot.links[r].name))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ));
    }
    // No cycle and ≤ 1 parent each means exactly one root exists (and there are links).
    let Some(&root) = roots.first() else {
        return Err(ix.err(None, "", "the file has no root link"));
    };
    Ok(Structure {
        root,
        child_joints,
        ends,
    })
}
