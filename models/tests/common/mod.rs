//! What the bad-file tests of both loaders share (`urdf_errors.rs` for vehicles,
//! `assembly_errors.rs` for assemblies): each case is a good file with one thing broken,
//! and the message must name the file, the element (and its line where it is known) and
//! the problem.

use std::fmt::Debug;

use slung_models::ModelError;

/// A link with no parent joint, for the "several root links" case of either kind of file.
pub const STRAY_ROOT: &str = r#"  <link name="stray">
    <inertial>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
  </link>
</robot>"#;

/// `good` with `from` (which must be there) replaced by `to`, once.
pub fn broken(good: &str, from: &str, to: &str) -> String {
    assert!(good.contains(from), "the template has no {from:?}");
    good.replacen(from, to, 1)
}

/// The 1-based line of the first occurrence of `needle` in `text`.
pub fn line_of(text: &str, needle: &str) -> usize {
    let at = text.find(needle).unwrap_or_else(|| panic!("no {needle:?}"));
    text[..at].matches('\n').count() + 1
}

/// Expects `loaded` to be an error that starts with `file` and contains each of
/// `parts`; returns its text.
pub fn expect_error<T: Debug>(loaded: Result<T, ModelError>, file: &str, parts: &[&str]) -> String {
    let e = loaded.expect_err("a bad file loaded").to_string();
    assert!(e.starts_with(file), "{e}\n(does not name {file})");
    for p in parts {
        assert!(e.contains(p), "{e}\n(no {p:?})");
    }
    e
}

/// Asserts that the message `e` starts with `file:LINE:`, LINE that of `needle` in `text`.
pub fn assert_at(e: &str, file: &str, text: &str, needle: &str) {
    let at = format!("{file}:{}:", line_of(text, needle));
    assert!(e.starts_with(&at), "{e}\n(not at {at})");
}
