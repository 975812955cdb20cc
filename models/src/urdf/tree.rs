//! The joint tree of a slung vehicle: one root link (the quadrotor) and a single chain of
//! joints below it (an assembly's tree, rooted at the payload, is read by `assembly_tree`
//! on the same [`Structure`]). Anything else (a joint to a missing link, a cycle, a second root, a
//! branch) is an error that names the joint or link and its line.

use std::collections::HashMap;

use super::source::{joint_el, link_el, Index};
use crate::ModelError;

/// The chain, root first: the root link's index in `robot.links`, then for each cable
/// link the index of the joint above it and of the link.
#[derive(Debug)]
pub(crate) struct Chain {
    pub root: usize,
    pub steps: Vec<(usize, usize)>,
}

/// The parent/child structure of a joint tree with one root, checked (no joint to a
/// missing link, no cycle, no second root).
#[derive(Debug)]
pub(crate) struct Structure {
    /// The root link.
    pub root: usize,
    /// The joints below each link, in document order.
    pub child_joints: Vec<Vec<usize>>,
    /// (parent link, child link) of each joint.
    pub ends: Vec<(usize, usize)>,
}

/// Orders the links of `robot` into the vehicle chain.
pub(crate) fn chain(robot: &urdf_rs::Robot, ix: &Index) -> Result<Chain, ModelError> {
    let Structure {
        root,
        child_joints,
        ends,
    } = structure(robot, ix, "quadrotor")?;
    let mut steps = Vec::new();
    let mut at = root;
    loop {
        match child_joints[at].as_slice() {
            [] => break,
            [j] => {
                steps.push((*j, ends[*j].1));
                at = ends[*j].1;
            }
            many => {
                return Err(branch_error(
                    robot,
                    ix,
                    at,
                    many,
                    "a slung vehicle is one chain of cable links below the quadrotor, so each \
                     link has at most one joint below it",
                ))
            }
        }
    }
    Ok(Chain { root, steps })
}

/// The error for link `at` with several child joints where one chain is expected.
pub(crate) fn branch_error(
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
pub(crate) fn structure(
    robot: &urdf_rs::Robot,
    ix: &Index,
    root_role: &str,
) -> Result<Structure, ModelError> {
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
