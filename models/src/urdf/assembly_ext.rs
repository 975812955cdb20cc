//! The extension element of an assembly file (thesis Ch. 4), read with roxmltree like the
//! vehicle's:
//!
//! ```xml
//! <slung:assembly xmlns:slung="urn:slung:vehicle:1" payload="payload">
//!   <slung:vehicle link="quadrotor1">
//!     <slung:rotors arm_length="0.169" torque_coefficient="0.1056" thrust_max="3.2">
//!       <slung:rotor index="1" axis="+x" spin="cw"/>
//!       …
//!     </slung:rotors>
//!   </slung:vehicle>
//!   <slung:vehicle link="quadrotor2"/>
//! </slung:assembly>
//! ```
//!
//! Its presence is what makes a file an assembly ([`super::urdf_kind`]): a payload with
//! one cable and a vehicle is, as a tree, the same shape as a vehicle with a cable, so the
//! structure alone cannot tell which end is which. `payload` (optional) names the root
//! link; each `<slung:vehicle link>` (optional) names a quadrotor, i.e. a leaf of the
//! tree, and carries its rotors in the vehicle's format. Unknown elements and attributes
//! in the slung namespace are errors, as in the vehicle's extension.

use roxmltree::{Document, Node};

use super::extension::{known_attributes, rotors};
use super::source::Index;
use super::EXTENSION_NAMESPACE;
use crate::{ModelError, Rotors};

const EL: &str = "<slung:assembly>";

/// One `<slung:vehicle>` inside `<slung:assembly>`.
#[derive(Debug)]
pub(crate) struct VehicleEntry {
    /// The quadrotor link it names.
    pub link: String,
    /// Its rotors, if given.
    pub rotors: Option<Rotors>,
    /// The line of the element.
    pub line: u32,
}

/// What `<slung:assembly>` says.
#[derive(Debug)]
pub(crate) struct AssemblyExtension {
    /// The payload link and the line naming it.
    pub payload: Option<(String, u32)>,
    /// The vehicles it describes.
    pub vehicles: Vec<VehicleEntry>,
    /// The line of `<slung:assembly>`.
    pub line: u32,
}

/// The `<slung:assembly>` element under `<robot>`, if there is one (and only one).
pub(crate) fn find<'a, 'i>(
    doc: &'a Document<'i>,
    ix: &Index,
) -> Result<Option<Node<'a, 'i>>, ModelError> {
    let mut found: Option<Node<'a, 'i>> = None;
    for node in doc.root_element().children().filter(|n| n.is_element()) {
        if node.tag_name().namespace() != Some(EXTENSION_NAMESPACE)
            || node.tag_name().name() != "assembly"
        {
            continue;
        }
        if let Some(first) = found {
            return Err(ix.err(
                Some(ix.line(node)),
                EL,
                format!(
                    "a second <slung:assembly> (the first is on line {})",
                    ix.line(first)
                ),
            ));
        }
        found = Some(node);
    }
    Ok(found)
}

/// Reads the assembly extension; an assembly file must have it.
pub(crate) fn read(doc: &Document<'_>, ix: &Index) -> Result<AssemblyExtension, ModelError> {
    let robot = doc.root_element();
    // Every other slung element under <robot> is a mistake in an assembly file.
    for node in robot.children().filter(|n| n.is_element()) {
        let Some(ns) = node.tag_name().namespace() else {
            continue;
        };
        let line = Some(ix.line(node));
        if ns != EXTENSION_NAMESPACE {
            if ns.starts_with("urn:slung:") {
                return Err(ix.err(
                    line,
                    format!("<{}>", node.tag_name().name()),
                    format!(
                        "unsupported slung extension namespace \"{ns}\"; this version reads \
                         \"{EXTENSION_NAMESPACE}\""
                    ),
                ));
            }
            continue;
        }
        match node.tag_name().name() {
            "assembly" => {}
            "vehicle" => {
                return Err(ix.err(
                    line,
                    "<slung:vehicle>",
                    "in an assembly file each <slung:vehicle link=…> goes inside \
                     <slung:assembly>, one per quadrotor",
                ))
            }
            other => {
                return Err(ix.err(
                    line,
                    format!("<slung:{other}>"),
                    "unknown slung element under <robot> (an assembly file has one \
                     <slung:assembly>)",
                ))
            }
        }
    }
    let node = find(doc, ix)?.ok_or_else(|| {
        ix.err(
            Some(ix.line(robot)),
            "<robot>",
            format!(
                "has no <slung:assembly xmlns:slung=\"{EXTENSION_NAMESPACE}\"> element: an \
                 assembly file must say that it is one (a file without it is a single vehicle)"
            ),
        )
    })?;
    known_attributes(ix, node, EL, &["payload"])?;
    let mut ext = AssemblyExtension {
        payload: node
            .attribute("payload")
            .map(|p| (p.to_string(), ix.line(node))),
        vehicles: Vec::new(),
        line: ix.line(node),
    };
    for child in node.children().filter(|n| n.is_element()) {
        let line = ix.line(child);
        let tag = child.tag_name();
        if tag.namespace() != Some(EXTENSION_NAMESPACE) || tag.name() != "vehicle" {
            return Err(ix.err(
                Some(line),
                EL,
                format!(
                    "unexpected child <{}> (only <slung:vehicle link=…> elements)",
                    tag.name()
                ),
            ));
        }
        let el = "<slung:vehicle>";
        known_attributes(ix, child, el, &["link"])?;
        let link = child
            .attribute("link")
            .filter(|l| !l.trim().is_empty())
            .ok_or_else(|| ix.err(Some(line), el, "has no link attribute"))?
            .to_string();
        if let Some(first) = ext.vehicles.iter().find(|v| v.link == link) {
            return Err(ix.err(
                Some(line),
                format!("<slung:vehicle link=\"{link}\">"),
                format!(
                    "a second entry for this link (the first is on line {})",
                    first.line
                ),
            ));
        }
        let mut entry = VehicleEntry {
            link,
            rotors: None,
            line,
        };
        for g in child.children().filter(|n| n.is_element()) {
            let gl = Some(ix.line(g));
            let gt = g.tag_name();
            match (gt.namespace() == Some(EXTENSION_NAMESPACE), gt.name()) {
                (true, "rotors") if entry.rotors.is_none() => entry.rotors = Some(rotors(ix, g)?),
                (true, "rotors") => {
                    return Err(ix.err(gl, "<slung:rotors>", "a second <slung:rotors>"))
                }
                (true, "cable_end") => {
                    return Err(ix.err(
                        gl,
                        "<slung:cable_end>",
                        "not used in an assembly: every link's length is given by the joint \
                         toward its vehicle",
                    ))
                }
                (_, other) => {
                    return Err(ix.err(
                        gl,
                        el,
                        format!("unexpected child <{other}> (known: <slung:rotors>)"),
                    ))
                }
            }
        }
        ext.vehicles.push(entry);
    }
    Ok(ext)
}
