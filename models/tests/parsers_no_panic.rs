//! No input makes the URDF loaders panic (docs/reliability.md): arbitrary text, text
//! made of URDF and slung-extension fragments, and byte-mutated copies of every shipped
//! URDF go through both loaders and `urdf_kind_of`, which must return (an error, for
//! anything that is not a whole URDF). The fuzzers (`fuzz/`) run the same entry points
//! for longer; what they measured is in docs/reliability.md.

use proptest::prelude::*;
use slung_models::{parse_assembly_urdf, parse_urdf, urdf_kind_of};

const FILE: &str = "mutated.urdf";

/// Every URDF that ships: the models and the test fixtures.
const SHIPPED: [&str; 10] = [
    include_str!("../a3-unequal.urdf"),
    include_str!("../ch2-quadrotor.urdf"),
    include_str!("../ch3-five-link.urdf"),
    include_str!("../ch4-box-heavy.urdf"),
    include_str!("../ch4-box.urdf"),
    include_str!("../ch4-rod.urdf"),
    include_str!("../ch5-one-link.urdf"),
    include_str!("../x12-three-link.urdf"),
    include_str!("data/good-vehicle.urdf"),
    include_str!("data/good-assembly.urdf"),
];

/// Pieces of URDF and of the extension, for text that gets past the XML parser.
const FRAGMENTS: &[&str] = &[
    "<?xml version=\"1.0\"?>",
    "<robot name=\"r\">",
    "</robot>",
    "<link name=\"a\">",
    "<link name=\"b\">",
    "<link name=\"\">",
    "</link>",
    "<inertial>",
    "</inertial>",
    "<mass value=\"1\"/>",
    "<mass value=\"0\"/>",
    "<mass value=\"1e308\"/>",
    "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>",
    "<inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/>",
    "<inertia ixx=\"1e300\" ixy=\"1e300\" ixz=\"0\" iyy=\"1e-300\" iyz=\"0\" izz=\"1\"/>",
    "<origin xyz=\"0 0 -1\" rpy=\"0 0 0\"/>",
    "<origin xyz=\"0 0 1\"/>",
    "<origin xyz=\"0 0 1e308\" rpy=\"1e308 0 0\"/>",
    "<joint name=\"j\" type=\"spherical\">",
    "<joint name=\"k\" type=\"fixed\">",
    "</joint>",
    "<parent link=\"a\"/>",
    "<parent link=\"b\"/>",
    "<child link=\"a\"/>",
    "<child link=\"b\"/>",
    "<slung:vehicle xmlns:slung=\"urn:slung:vehicle:1\" link=\"a\">",
    "</slung:vehicle>",
    "<slung:assembly xmlns:slung=\"urn:slung:vehicle:1\" payload=\"a\">",
    "</slung:assembly>",
    "<slung:vehicle link=\"b\"/>",
    "<slung:rotors arm_length=\"0.1\" torque_coefficient=\"0.01\" thrust_max=\"3\">",
    "</slung:rotors>",
    "<slung:rotor index=\"1\" axis=\"+x\" spin=\"cw\"/>",
    "<slung:rotor index=\"2\" axis=\"-y\" spin=\"ccw\"/>",
    "<slung:cable_end link=\"b\" length=\"0.1\"/>",
    "<!-- c -->",
    "\n",
    " ",
];

#[path = "support/byte_edits.rs"]
mod byte_edits;
use byte_edits::{edit, mutate};

/// Every entry point a URDF's text goes through; true when either loader accepts it.
fn loads(text: &str) -> bool {
    let _ = urdf_kind_of(text, FILE);
    let vehicle = parse_urdf(text, FILE).is_ok();
    let assembly = parse_assembly_urdf(text, FILE).map(|a| a.model.validate());
    vehicle || matches!(assembly, Ok(Ok(())))
}

proptest! {
    #[test]
    fn arbitrary_text_is_an_error(text in any::<String>()) {
        prop_assert!(!loads(&text));
    }

    #[test]
    fn urdf_fragments_load_or_are_an_error(
        parts in prop::collection::vec(prop::sample::select(FRAGMENTS), 0..60)
    ) {
        // Either is fine; neither loader may panic.
        let _ = loads(&parts.concat());
    }

    #[test]
    fn mutated_shipped_files_load_or_are_an_error(
        file in 0..SHIPPED.len(),
        edits in prop::collection::vec(edit(), 1..8),
    ) {
        let bytes = mutate(SHIPPED[file].as_bytes(), &edits);
        // The loaders read a file with read_to_string: what is not UTF-8 never reaches
        // them, so the mutation is read as the text it comes closest to.
        let text = String::from_utf8_lossy(&bytes);
        let _ = loads(&text);
    }
}
