//! The slung extension elements, read with roxmltree from the same text (urdf-rs drops
//! tags it does not know). A vehicle file (thesis Ch. 2–3) may have one
//! `<slung:vehicle>`:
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
//! model has no rotor data.
//!
//! An assembly file (thesis Ch. 4) must have one `<slung:assembly>`, with one
//! `<slung:vehicle>` per quadrotor inside it carrying its rotors in the same format:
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
//! tree.
//!
//! The two forms share one vocabulary, read once here: the namespace and its version
//! ([`slung_elements`]), the rotors ([`rotors`]) and the attribute rules. Unknown
//! elements and attributes in the slung namespace are errors (a typo must not silently
//! drop a thrust limit). models/README.md documents both forms.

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

// The vehicle form.

/// What `<slung:vehicle>` says.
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

const VEHICLE_EL: &str = "<slung:vehicle>";

/// Reads the extension element under `<robot>`, if any.
pub(crate) fn read(doc: &Document<'_>, ix: &Index) -> Result<Extension, ModelError> {
    let robot = doc.root_element();
    let mut found: Option<Node<'_, '_>> = None;
    for node in own_elements(robot, ix, &VEHICLE_FILE) {
        let node = node?;
        let line = Some(ix.line(node));
        if let Some(first) = found {
            return Err(ix.err(
                line,
                VEHICLE_EL,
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
    known_attributes(ix, node, VEHICLE_EL, &["link"])?;
    if let Some(l) = node.attribute("link") {
        ext.vehicle = Some((l.to_string(), ix.line(node)));
    }
    for child in node.children().filter(|n| n.is_element()) {
        let line = ix.line(child);
        let tag = child.tag_name();
        if tag.namespace() != Some(EXTENSION_NAMESPACE) {
            return Err(ix.err(
                Some(line),
                VEHICLE_EL,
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

// The assembly form.

const ASSEMBLY_EL: &str = "<slung:assembly>";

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

/// Reads the assembly extension; an assembly file must have it.
pub(crate) fn read_assembly(
    doc: &Document<'_>,
    ix: &Index,
) -> Result<AssemblyExtension, ModelError> {
    let robot = doc.root_element();
    let nodes = own_elements(robot, ix, &ASSEMBLY_FILE).collect::<Result<Vec<_>, _>>()?;
    if let [first, second, ..] = nodes[..] {
        return Err(ix.err(
            Some(ix.line(second)),
            ASSEMBLY_EL,
            format!(
                "a second <slung:assembly> (the first is on line {})",
                ix.line(first)
            ),
        ));
    }
    let node = nodes.first().copied().ok_or_else(|| {
        ix.err(
            Some(ix.line(robot)),
            "<robot>",
            format!(
                "has no <slung:assembly xmlns:slung=\"{EXTENSION_NAMESPACE}\"> element: an \
                 assembly file must say that it is one (a file without it is a single vehicle)"
            ),
        )
    })?;
    known_attributes(ix, node, ASSEMBLY_EL, &["payload"])?;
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
        if !is_slung(child, "vehicle") {
            return Err(ix.err(
                Some(line),
                ASSEMBLY_EL,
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

/// What a file of one kind may have in the slung namespace directly under `<robot>`: its
/// own element, and what to say about the other kind's element (the likely mistake: the
/// wrong loader, or a `<slung:vehicle>` outside its assembly) and about any other.
struct TopLevel {
    own: &'static str,
    other_kind: &'static str,
    other_kind_problem: &'static str,
    unknown_problem: &'static str,
}

const VEHICLE_FILE: TopLevel = TopLevel {
    own: "vehicle",
    other_kind: "assembly",
    other_kind_problem: "this file is a payload assembly (thesis Ch. 4: several quadrotors \
                         carrying one payload), not a single vehicle: load it with \
                         load_assembly_urdf (urdf_kind tells the two apart)",
    unknown_problem: "unknown slung element under <robot> (the extension is one \
                      <slung:vehicle>)",
};

const ASSEMBLY_FILE: TopLevel = TopLevel {
    own: "assembly",
    other_kind: "vehicle",
    other_kind_problem: "in an assembly file each <slung:vehicle link=…> goes inside \
                         <slung:assembly>, one per quadrotor",
    unknown_problem: "unknown slung element under <robot> (an assembly file has one \
                      <slung:assembly>)",
};

/// The file's own slung elements directly under `<robot>` (`kind.own`), in document
/// order. Every other element is checked as the walk reaches it, so the first problem in
/// the file is the one reported: one of the slung namespace that is not `kind.own` is an
/// error, and so is one of another version of the namespace (this reader must not
/// half-read a file written for another format); elements of other namespaces are
/// someone else's extension and are passed over.
fn own_elements<'a, 'i: 'a>(
    robot: Node<'a, 'i>,
    ix: &'a Index,
    kind: &'a TopLevel,
) -> impl Iterator<Item = Result<Node<'a, 'i>, ModelError>> + 'a {
    robot
        .children()
        .filter(|n| n.is_element())
        .filter_map(move |node| {
            let ns = node.tag_name().namespace()?;
            let line = Some(ix.line(node));
            let name = node.tag_name().name();
            if ns != EXTENSION_NAMESPACE {
                return ns.starts_with("urn:slung:").then(|| {
                    Err(ix.err(
                        line,
                        format!("<{name}>"),
                        format!(
                            "unsupported slung extension namespace \"{ns}\"; this version \
                             reads \"{EXTENSION_NAMESPACE}\""
                        ),
                    ))
                });
            }
            Some(if name == kind.own {
                Ok(node)
            } else if name == kind.other_kind {
                Err(ix.err(line, format!("<slung:{name}>"), kind.other_kind_problem))
            } else {
                Err(ix.err(line, format!("<slung:{name}>"), kind.unknown_problem))
            })
        })
}

/// Whether `node` is the slung element `<slung:{name}>`.
pub(crate) fn is_slung(node: Node<'_, '_>, name: &str) -> bool {
    node.is_element()
        && node.tag_name().namespace() == Some(EXTENSION_NAMESPACE)
        && node.tag_name().name() == name
}

/// `<slung:rotors>`, the same in both forms: the rotor constants and the four rotors, which
/// must be the thesis layout ([`THESIS_ROTOR_LAYOUT`]).
fn rotors(ix: &Index, node: Node<'_, '_>) -> Result<Rotors, ModelError> {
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
        if !is_slung(r, "rotor") {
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

fn attr_number(ix: &Index, node: Node<'_, '_>, attr: &str, el: &str) -> Result<f64, ModelError> {
    let line = Some(ix.line(node));
    let v = node
        .attribute(attr)
        .ok_or_else(|| ix.err(line, el, format!("has no {attr} attribute")))?;
    parse_finite(v).map_err(|p| ix.err(line, el, format!("{attr}: {p}")))
}

fn known_attributes(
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
