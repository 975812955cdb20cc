//! The roxmltree pass over the URDF text: well-formedness with a position, the elements
//! slung reads checked strictly (every number parses and is finite, every required
//! attribute is there, joint types are supported), and the line of each link and joint
//! so that later errors can point at them.
//!
//! urdf-rs is lenient where a user needs a message: it turns a missing `<inertial>` into
//! a zero mass, skips tokens of a vector that are not numbers, and reports a bad number
//! without saying where. This pass runs first so those cases get a file, a line and the
//! element.

use std::collections::HashMap;

use roxmltree::{Document, Node};

use crate::ModelError;

/// Joint types of URDF (urdfdom), for telling "unknown" from "unsupported".
const URDF_JOINT_TYPES: [&str; 7] = [
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "spherical",
];

/// The elements URDF (urdfdom's schema) allows under `<robot>`, with `<mujoco>`, the
/// one un-namespaced extension a common engine reads. Others are refused: a misspelt
/// element would otherwise be dropped without a word (`<jiont>` leaves a link loose).
const ROBOT_CHILDREN: [&str; 6] = [
    "link",
    "joint",
    "material",
    "transmission",
    "gazebo",
    "mujoco",
];
/// URDF's children of `<link>`.
const LINK_CHILDREN: [&str; 3] = ["inertial", "visual", "collision"];
/// URDF's children of `<inertial>`: a misspelt `<orgin>` would put the centre of mass
/// at the link origin.
const INERTIAL_CHILDREN: [&str; 3] = ["origin", "mass", "inertia"];
/// URDF's children of `<joint>`: a misspelt `<orgin>` would put the joint at the
/// parent's origin.
const JOINT_CHILDREN: [&str; 9] = [
    "origin",
    "parent",
    "child",
    "axis",
    "calibration",
    "dynamics",
    "limit",
    "mimic",
    "safety_controller",
];
/// URDF's attributes of `<origin>` (`quat_xyzw`, a newer urdfdom's, gets its own message).
const ORIGIN_ATTRIBUTES: [&str; 3] = ["xyz", "rpy", "quat_xyzw"];
/// URDF's attributes of `<inertia>`.
const INERTIA_ATTRIBUTES: [&str; 6] = ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"];

/// The one joint type slung reads: every cable joint is a ball joint.
pub(crate) const SUPPORTED_JOINT_TYPE: &str = "spherical";

/// Lines (1-based) of the parts of one `<link>`.
#[derive(Clone, Debug)]
pub(crate) struct LinkLines {
    pub link: u32,
    pub inertia: u32,
    pub inertial_origin: u32,
}

/// Lines (1-based) of the parts of one `<joint>`.
#[derive(Clone, Debug)]
pub(crate) struct JointLines {
    pub joint: u32,
    pub origin: u32,
}

/// Where things are in the file, and how to report a problem there.
#[derive(Debug)]
pub(crate) struct Index {
    pub file: String,
    pub links: HashMap<String, LinkLines>,
    pub joints: HashMap<String, JointLines>,
    /// Byte offset of the start of each line (roxmltree's `text_pos_at` scans from the
    /// start of the text on every call, which is quadratic for a long cable).
    line_starts: Vec<usize>,
}

impl Index {
    /// The 1-based line of a node.
    pub fn line(&self, node: Node<'_, '_>) -> u32 {
        let at = node.range().start;
        let line = self.line_starts.partition_point(|&s| s <= at);
        u32::try_from(line).unwrap_or(u32::MAX)
    }

    /// An error at `line` of this file.
    pub fn err(
        &self,
        line: Option<u32>,
        element: impl Into<String>,
        problem: impl Into<String>,
    ) -> ModelError {
        ModelError::InFile {
            file: self.file.clone(),
            line,
            element: element.into(),
            problem: problem.into(),
        }
    }

    pub fn link_line(&self, name: &str) -> Option<u32> {
        self.links.get(name).map(|l| l.link)
    }

    pub fn joint_line(&self, name: &str) -> Option<u32> {
        self.joints.get(name).map(|j| j.joint)
    }
}

/// `link "name"`, the way errors name a link.
pub(crate) fn link_el(name: &str) -> String {
    format!("link \"{name}\"")
}

/// `joint "name"`, the way errors name a joint.
pub(crate) fn joint_el(name: &str) -> String {
    format!("joint \"{name}\"")
}

/// Parses the XML (an error names the line and column) and checks the root element.
pub(crate) fn parse_document<'t>(text: &'t str, file: &str) -> Result<Document<'t>, ModelError> {
    let doc = Document::parse(text).map_err(|e| ModelError::InFile {
        file: file.to_string(),
        line: Some(e.pos().row),
        element: String::new(),
        problem: format!("malformed XML: {e}"),
    })?;
    let root = doc.root_element();
    if root.tag_name().name() != "robot" || root.tag_name().namespace().is_some() {
        return Err(ModelError::InFile {
            file: file.to_string(),
            line: Some(doc.text_pos_at(root.range().start).row),
            element: format!("<{}>", root.tag_name().name()),
            problem: "the root element of a URDF file must be <robot>".into(),
        });
    }
    Ok(doc)
}

/// Strict checks of every `<link>` and `<joint>` under `<robot>`, and their lines.
pub(crate) fn index(doc: &Document<'_>, file: &str) -> Result<Index, ModelError> {
    let text = doc.input_text();
    let line_starts = std::iter::once(0)
        .chain(text.match_indices('\n').map(|(i, _)| i + 1))
        .collect();
    let mut ix = Index {
        file: file.to_string(),
        links: HashMap::new(),
        joints: HashMap::new(),
        line_starts,
    };
    let robot = doc.root_element();
    for node in robot.children().filter(|n| n.is_element()) {
        if node.tag_name().namespace().is_some() {
            continue; // extension elements: see extension.rs
        }
        let tag = node.tag_name().name();
        if !ROBOT_CHILDREN.contains(&tag) {
            return Err(unknown_element(&ix, node, "<robot>", &ROBOT_CHILDREN));
        }
        match tag {
            "link" => {
                let (name, lines) = check_link(&ix, node)?;
                if let Some(first) = ix.links.get(&name) {
                    return Err(ix.err(
                        Some(lines.link),
                        link_el(&name),
                        format!(
                            "a second link with this name (the first is on line {})",
                            first.link
                        ),
                    ));
                }
                ix.links.insert(name, lines);
            }
            "joint" => {
                let (name, lines) = check_joint(&ix, node)?;
                if let Some(first) = ix.joints.get(&name) {
                    return Err(ix.err(
                        Some(lines.joint),
                        joint_el(&name),
                        format!(
                            "a second joint with this name (the first is on line {})",
                            first.joint
                        ),
                    ));
                }
                ix.joints.insert(name, lines);
            }
            _ => {}
        }
    }
    if ix.links.is_empty() {
        return Err(ix.err(
            Some(ix.line(robot)),
            "<robot>",
            "has no <link>: a vehicle needs at least the quadrotor link",
        ));
    }
    Ok(ix)
}

fn name_of(ix: &Index, node: Node<'_, '_>, what: &str) -> Result<String, ModelError> {
    match node.attribute("name") {
        Some(n) if !n.trim().is_empty() => Ok(n.to_string()),
        _ => Err(ix.err(
            Some(ix.line(node)),
            format!("<{what}>"),
            "has no name attribute (every link and joint needs a unique name)",
        )),
    }
}

/// An element that URDF does not have where it stands, with the ones it has there.
fn unknown_element(ix: &Index, node: Node<'_, '_>, parent: &str, known: &[&str]) -> ModelError {
    ix.err(
        Some(ix.line(node)),
        parent,
        format!(
            "unknown element <{}>: URDF has {} here (a misspelling would be ignored, so it \
             is refused; put extension elements in a namespace, as <slung:…> are)",
            node.tag_name().name(),
            known
                .iter()
                .map(|k| format!("<{k}>"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    )
}

/// Every un-namespaced child element of `node` is one of `known`.
fn known_children(
    ix: &Index,
    node: Node<'_, '_>,
    element: &str,
    known: &[&str],
) -> Result<(), ModelError> {
    match node.children().find(|c| {
        c.is_element()
            && c.tag_name().namespace().is_none()
            && !known.contains(&c.tag_name().name())
    }) {
        Some(c) => Err(unknown_element(ix, c, element, known)),
        None => Ok(()),
    }
}

/// Every un-namespaced attribute of `node` is one of `known`.
fn known_attributes(
    ix: &Index,
    node: Node<'_, '_>,
    element: &str,
    known: &[&str],
) -> Result<(), ModelError> {
    match node
        .attributes()
        .find(|a| a.namespace().is_none() && !known.contains(&a.name()))
    {
        Some(a) => Err(ix.err(
            Some(ix.line(node)),
            element,
            format!(
                "<{}> has an unknown attribute {}=\"{}\": URDF has {} (a misspelling would be \
                 ignored, so it is refused)",
                node.tag_name().name(),
                a.name(),
                a.value(),
                known.join(", ")
            ),
        )),
        None => Ok(()),
    }
}

/// The only child element `tag` of `node` (none is fine, two is an error).
fn only_child<'a, 'i>(
    ix: &Index,
    node: Node<'a, 'i>,
    tag: &str,
    element: &str,
) -> Result<Option<Node<'a, 'i>>, ModelError> {
    let mut found = node.children().filter(|c| {
        c.is_element() && c.tag_name().name() == tag && c.tag_name().namespace().is_none()
    });
    let first = found.next();
    if let Some(second) = found.next() {
        return Err(ix.err(
            Some(ix.line(second)),
            element,
            format!("has more than one <{tag}>"),
        ));
    }
    Ok(first)
}

fn check_link(ix: &Index, node: Node<'_, '_>) -> Result<(String, LinkLines), ModelError> {
    let name = name_of(ix, node, "link")?;
    let el = link_el(&name);
    let link_line = ix.line(node);
    known_children(ix, node, &el, &LINK_CHILDREN)?;
    let inertial = only_child(ix, node, "inertial", &el)?.ok_or_else(|| {
        ix.err(
            Some(link_line),
            &el,
            "mass is missing: the link has no <inertial> (every link needs \
             <inertial><mass value=\"…\"/><inertia …/></inertial>; a massless link cannot be simulated)",
        )
    })?;
    known_children(ix, inertial, &el, &INERTIAL_CHILDREN)?;
    let mass = only_child(ix, inertial, "mass", &el)?.ok_or_else(|| {
        ix.err(
            Some(ix.line(inertial)),
            &el,
            "mass is missing: <inertial> has no <mass value=\"…\"/>",
        )
    })?;
    known_attributes(ix, mass, &el, &["value"])?;
    let m = number(ix, mass, "value", &el, "mass")?;
    if m <= 0.0 {
        return Err(ix.err(
            Some(ix.line(mass)),
            &el,
            format!("mass must be positive, got {m} kg"),
        ));
    }
    let inertia = only_child(ix, inertial, "inertia", &el)?.ok_or_else(|| {
        ix.err(
            Some(ix.line(inertial)),
            &el,
            "<inertial> has no <inertia ixx=… ixy=… ixz=… iyy=… iyz=… izz=…/> (write zeros for a point mass)",
        )
    })?;
    known_attributes(ix, inertia, &el, &INERTIA_ATTRIBUTES)?;
    for a in INERTIA_ATTRIBUTES {
        number(ix, inertia, a, &el, a)?;
    }
    let origin = only_child(ix, inertial, "origin", &el)?;
    let origin_line = match origin {
        Some(o) => {
            check_pose(ix, o, &el, "inertial origin")?;
            ix.line(o)
        }
        None => ix.line(inertial),
    };
    Ok((
        name,
        LinkLines {
            link: link_line,
            inertia: ix.line(inertia),
            inertial_origin: origin_line,
        },
    ))
}

fn check_joint(ix: &Index, node: Node<'_, '_>) -> Result<(String, JointLines), ModelError> {
    let name = name_of(ix, node, "joint")?;
    let el = joint_el(&name);
    let line = ix.line(node);
    known_children(ix, node, &el, &JOINT_CHILDREN)?;
    let ty = node.attribute("type").ok_or_else(|| {
        ix.err(
            Some(line),
            &el,
            format!("has no type attribute (slung supports type=\"{SUPPORTED_JOINT_TYPE}\")"),
        )
    })?;
    if ty != SUPPORTED_JOINT_TYPE {
        let problem = if URDF_JOINT_TYPES.contains(&ty) {
            format!(
                "joint type \"{ty}\" is not supported: a slung vehicle is a quadrotor with a chain of \
                 cable links, and the only supported joint type is \"{SUPPORTED_JOINT_TYPE}\""
            )
        } else {
            format!(
                "unknown joint type \"{ty}\" (URDF has {}); the only supported joint type is \
                 \"{SUPPORTED_JOINT_TYPE}\"",
                URDF_JOINT_TYPES.join(", ")
            )
        };
        return Err(ix.err(Some(line), &el, problem));
    }
    for end in ["parent", "child"] {
        let e = only_child(ix, node, end, &el)?
            .ok_or_else(|| ix.err(Some(line), &el, format!("has no <{end} link=\"…\"/>")))?;
        if e.attribute("link").is_none_or(|l| l.trim().is_empty()) {
            return Err(ix.err(
                Some(ix.line(e)),
                &el,
                format!("<{end}> has no link attribute"),
            ));
        }
    }
    let origin = only_child(ix, node, "origin", &el)?;
    let origin_line = match origin {
        Some(o) => {
            check_pose(ix, o, &el, "origin")?;
            ix.line(o)
        }
        None => line,
    };
    Ok((
        name,
        JointLines {
            joint: line,
            origin: origin_line,
        },
    ))
}

/// `xyz` and `rpy` of an `<origin>`, when present, are three finite numbers each.
fn check_pose(ix: &Index, origin: Node<'_, '_>, el: &str, what: &str) -> Result<(), ModelError> {
    known_attributes(ix, origin, el, &ORIGIN_ATTRIBUTES)?;
    if origin.attribute("quat_xyzw").is_some() {
        return Err(ix.err(
            Some(ix.line(origin)),
            el,
            format!("{what}: quat_xyzw is not read by slung; give the orientation as rpy"),
        ));
    }
    for a in ["xyz", "rpy"] {
        if let Some(v) = origin.attribute(a) {
            triple(v).map_err(|p| {
                ix.err(
                    Some(ix.line(origin)),
                    el,
                    format!("{what} {a}=\"{v}\": {p}"),
                )
            })?;
        }
    }
    Ok(())
}

/// Three finite numbers separated by white space.
pub(crate) fn triple(v: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = v.split_whitespace().collect();
    if parts.len() != 3 {
        return Err(format!(
            "expected three numbers, found {} values",
            parts.len()
        ));
    }
    let mut out = [0.0; 3];
    for (o, p) in out.iter_mut().zip(&parts) {
        *o = parse_finite(p)?;
    }
    Ok(out)
}

/// One finite number of magnitude at most [`crate::MAX_MAGNITUDE`].
pub(crate) fn parse_finite(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v.abs() <= crate::MAX_MAGNITUDE => Ok(v),
        Ok(v) if v.is_finite() => Err(format!(
            "{v:e} is beyond ±{:e}, the largest magnitude slung reads",
            crate::MAX_MAGNITUDE
        )),
        Ok(v) => Err(format!("{v} is not a finite number")),
        Err(_) => Err(format!("\"{}\" is not a number", s.trim())),
    }
}

/// A required numeric attribute, finite.
pub(crate) fn number(
    ix: &Index,
    node: Node<'_, '_>,
    attr: &str,
    el: &str,
    what: &str,
) -> Result<f64, ModelError> {
    let line = Some(ix.line(node));
    let v = node.attribute(attr).ok_or_else(|| {
        ix.err(
            line,
            el,
            format!(
                "{what} is missing: <{}> has no {attr} attribute",
                node.tag_name().name()
            ),
        )
    })?;
    parse_finite(v).map_err(|p| ix.err(line, el, format!("{what}: {p}")))
}
