//! The slung extension element, read with roxmltree from the same text (urdf-rs drops
//! tags it does not know):
//!
//! ```xml
//! <slung:vehicle xmlns:slung="urn:slung:vehicle:1" link="quadrotor">
//!   <slung:rotors arm_length="0.169" torque_coefficient="0.1056" thrust_min="0" thrust_max="3.2">
//!     <slung:rotor index="1" axis="+x" spin="cw"/>
//!     <slung:rotor index="2" axis="-y" spin="ccw"/>
//!     <slung:rotor index="3" axis="-x" spin="cw"/>
//!     <slung:rotor index="4" axis="+y" spin="ccw"/>
//!   </slung:rotors>
//!   <slung:cable_end link="payload" length="0.1"/>
//! </slung:vehicle>
//! ```
//!
//! Everything is optional: without the element the root link is the vehicle and the
//! model has no rotor data. Unknown elements and attributes in the slung namespace are
//! errors (a typo must not silently drop a thrust limit). models/README.md documents it.

use roxmltree::{Document, Node};

use super::source::{parse_finite, Index};
use crate::{ModelError, Rotors};

/// The namespace of the extension; the trailing number is the format version.
pub const EXTENSION_NAMESPACE: &str = "urn:slung:vehicle:1";

/// The rotor layout of thesis §2.1 in the URDF body frame (x forward, y left, z up):
/// rotor i on the arm along `axis` at distance d, spinning `spin` seen from above. Rotor 1
/// is on +b₁ = +x, rotor 2 on +b₂ = −y (the thesis b₂ points right), and τᵢ = (−1)ⁱ c_τf fᵢ
/// about b₃ (down) means rotors 1 and 3 turn clockwise seen from above (their reaction
/// torque on the body points up), rotors 2 and 4 counter-clockwise.
pub const THESIS_ROTOR_LAYOUT: [(u32, &str, &str); 4] = [
    (1, "+x", "cw"),
    (2, "-y", "ccw"),
    (3, "-x", "cw"),
    (4, "+y", "ccw"),
];

/// What the extension element says.
#[derive(Debug, Default)]
pub(crate) struct Extension {
    /// The vehicle link and the line that names it.
    pub vehicle: Option<(String, u32)>,
    /// The rotors and the line of `<slung:rotors>`.
    pub rotors: Option<(Rotors, u32)>,
    /// `<slung:cable_end link length>`: the last link, its length, the line.
    pub cable_end: Option<(String, f64, u32)>,
    /// Whether the element is in the file at all.
    pub present: bool,
}

const EL: &str = "<slung:vehicle>";

/// Reads the extension element under `<robot>`, if any.
pub(crate) fn read(doc: &Document<'_>, ix: &Index) -> Result<Extension, ModelError> {
    let robot = doc.root_element();
    let mut found: Option<Node<'_, '_>> = None;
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
            continue; // someone else's extension
        }
        if node.tag_name().name() == "assembly" {
            return Err(ix.err(
                line,
                "<slung:assembly>",
                "this file is a payload assembly (thesis Ch. 4: several quadrotors carrying \
                 one payload), not a single vehicle: load it with load_assembly_urdf \
                 (urdf_kind tells the two apart)",
            ));
        }
        if node.tag_name().name() != "vehicle" {
            return Err(ix.err(
                line,
                format!("<slung:{}>", node.tag_name().name()),
                "unknown slung element under <robot> (the extension is one <slung:vehicle>)",
            ));
        }
        if let Some(first) = found {
            return Err(ix.err(
                line,
                EL,
                format!(
                    "a second <slung:vehicle> (the first is on line {})",
                    ix.line(first)
                ),
            ));
        }
        found = Some(node);
    }
    let Some(node) = found else {
        return Ok(Extension::default());
    };
    let mut ext = Extension {
        present: true,
        ..Extension::default()
    };
    known_attributes(ix, node, EL, &["link"])?;
    if let Some(l) = node.attribute("link") {
        ext.vehicle = Some((l.to_string(), ix.line(node)));
    }
    for child in node.children().filter(|n| n.is_element()) {
        let line = ix.line(child);
        let tag = child.tag_name();
        if tag.namespace() != Some(EXTENSION_NAMESPACE) {
            return Err(ix.err(
                Some(line),
                EL,
                format!(
                    "unexpected child <{}> (known: <slung:rotors>, <slung:cable_end>)",
                    tag.name()
                ),
            ));
        }
        match tag.name() {
            "rotors" => {
                if let Some((_, first)) = &ext.rotors {
                    return Err(ix.err(
                        Some(line),
                        "<slung:rotors>",
                        format!("a second <slung:rotors> (the first is on line {first})"),
                    ));
                }
                ext.rotors = Some((rotors(ix, child)?, line));
            }
            "cable_end" => {
                let el = "<slung:cable_end>";
                if let Some((_, _, first)) = &ext.cable_end {
                    return Err(ix.err(
                        Some(line),
                        el,
                        format!("a second <slung:cable_end> (the first is on line {first})"),
                    ));
                }
                known_attributes(ix, child, el, &["link", "length"])?;
                let link = child
                    .attribute("link")
                    .ok_or_else(|| ix.err(Some(line), el, "has no link attribute"))?;
                let length = attr_number(ix, child, "length", el)?;
                if length <= 0.0 {
                    return Err(ix.err(
                        Some(line),
                        el,
                        format!("link length must be positive, got {length} m"),
                    ));
                }
                ext.cable_end = Some((link.to_string(), length, line));
            }
            other => {
                return Err(ix.err(
                    Some(line),
                    format!("<slung:{other}>"),
                    "unknown slung element (known under <slung:vehicle>: <slung:rotors>, \
                     <slung:cable_end>)",
                ))
            }
        }
    }
    Ok(ext)
}

pub(crate) fn rotors(ix: &Index, node: Node<'_, '_>) -> Result<Rotors, ModelError> {
    let el = "<slung:rotors>";
    let line = Some(ix.line(node));
    known_attributes(
        ix,
        node,
        el,
        &[
            "arm_length",
            "torque_coefficient",
            "thrust_min",
            "thrust_max",
        ],
    )?;
    let arm_length = attr_number(ix, node, "arm_length", el)?;
    let torque_coefficient = attr_number(ix, node, "torque_coefficient", el)?;
    let thrust_max = attr_number(ix, node, "thrust_max", el)?;
    let thrust_min = match node.attribute("thrust_min") {
        Some(_) => attr_number(ix, node, "thrust_min", el)?,
        None => 0.0,
    };
    for (what, v) in [
        ("arm_length", arm_length),
        ("torque_coefficient", torque_coefficient),
        ("thrust_max", thrust_max),
    ] {
        if v <= 0.0 {
            return Err(ix.err(line, el, format!("{what} must be positive, got {v}")));
        }
    }
    if thrust_min < 0.0 || thrust_min >= thrust_max {
        return Err(ix.err(
            line,
            el,
            format!(
                "rotor thrust range [{thrust_min}, {thrust_max}] N is empty or negative \
                 (need 0 ≤ thrust_min < thrust_max)"
            ),
        ));
    }
    let mut seen = [false; 4];
    for r in node.children().filter(|n| n.is_element()) {
        let rl = Some(ix.line(r));
        if r.tag_name().namespace() != Some(EXTENSION_NAMESPACE) || r.tag_name().name() != "rotor" {
            return Err(ix.err(
                rl,
                el,
                format!(
                    "unexpected child <{}> (only <slung:rotor> elements)",
                    r.tag_name().name()
                ),
            ));
        }
        known_attributes(ix, r, "<slung:rotor>", &["index", "axis", "spin"])?;
        let get = |a: &str| {
            r.attribute(a)
                .ok_or_else(|| ix.err(rl, "<slung:rotor>", format!("has no {a} attribute")))
        };
        let index = get("index")?;
        let i: usize = match index.trim().parse::<usize>() {
            Ok(i @ 1..=4) => i,
            _ => {
                return Err(ix.err(
                    rl,
                    "<slung:rotor>",
                    format!("index \"{index}\" is not one of 1, 2, 3, 4"),
                ))
            }
        };
        let rel = format!("<slung:rotor index=\"{i}\">");
        if seen[i - 1] {
            return Err(ix.err(rl, rel, "rotor given twice"));
        }
        seen[i - 1] = true;
        let (axis, spin) = (get("axis")?, get("spin")?);
        let (_, want_axis, want_spin) = THESIS_ROTOR_LAYOUT[i - 1];
        if axis != want_axis || spin != want_spin {
            return Err(ix.err(
                rl,
                rel,
                format!(
                    "axis=\"{axis}\" spin=\"{spin}\" is not the thesis layout (§2.1, URDF body \
                     frame, spin seen from above: rotor 1 +x cw, 2 -y ccw, 3 -x cw, 4 +y ccw); \
                     slung's rotor model supports only that layout, so rotor {i} must be \
                     axis=\"{want_axis}\" spin=\"{want_spin}\""
                ),
            ));
        }
    }
    if let Some(missing) = seen.iter().position(|s| !s) {
        return Err(ix.err(
            line,
            el,
            format!(
                "rotor {} is missing: give all four <slung:rotor index axis spin/> elements",
                missing + 1
            ),
        ));
    }
    Ok(Rotors {
        arm_length,
        torque_coefficient,
        thrust_min,
        thrust_max,
    })
}

pub(crate) fn attr_number(
    ix: &Index,
    node: Node<'_, '_>,
    attr: &str,
    el: &str,
) -> Result<f64, ModelError> {
    let line = Some(ix.line(node));
    let v = node
        .attribute(attr)
        .ok_or_else(|| ix.err(line, el, format!("has no {attr} attribute")))?;
    parse_finite(v).map_err(|p| ix.err(line, el, format!("{attr}: {p}")))
}

pub(crate) fn known_attributes(
    ix: &Index,
    node: Node<'_, '_>,
    el: &str,
    known: &[&str],
) -> Result<(), ModelError> {
    for a in node.attributes() {
        if a.namespace().is_none() && !known.contains(&a.name()) {
            return Err(ix.err(
                Some(ix.line(node)),
                el,
                format!(
                    "unknown attribute \"{}\" (known: {})",
                    a.name(),
                    known.join(", ")
                ),
            ));
        }
    }
    Ok(())
}
