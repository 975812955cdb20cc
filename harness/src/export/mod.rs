//! `slung export`: a slung system written for another engine — MJCF for MuJoCo, and URDF
//! in the dialects MuJoCo, Drake and PyBullet read — so that the vehicle validated here
//! opens in each with one command, and MuJoCo can check both slung plants (the peer,
//! `crate::peer`).
//!
//! One concept per file: `tree` (the system as one tree of rigid bodies in the z-up
//! frame, the rapier plant's tree), `mjcf` (MuJoCo's format), `urdf_variants` (the three
//! URDF dialects), `xml` (escaping and numbers). Writing the file is `write_new`.
//!
//! Every exported file simulates what the rapier plant simulates: a point-mass link
//! (thesis Prop. 3.1, 4.1: no rotational inertia) gets `link_inertia` about each
//! principal axis, the rule and default (1e-7 kg m²) of `[plant.rapier] link_inertia`
//! (`slung_engine::EngineOptions`; DESIGN.md §4), and the analytic plant run on
//! `Scenario::engine_equivalent` models the same value.

pub mod mjcf;
pub mod tree;
pub mod urdf_variants;
pub mod xml;

use std::io::Write as _;
use std::path::Path;

use slung_models::System;

pub use tree::{BodyRole, ExportBody, ExportTree};

use crate::HarnessError;

/// MuJoCo's smallest mass or principal moment of a moving body (`mjMINVAL`, 1e-15): a
/// body below it fails to compile ("mass and inertia of moving bodies must be larger
/// than mjMINVAL").
pub const MUJOCO_MIN_VALUE: f64 = 1e-15;

/// The file formats `slung export` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Target {
    /// MuJoCo's own format (MJCF), with actuators for f and M.
    Mjcf,
    /// URDF with MuJoCo's `<mujoco>` extension and a floating base.
    UrdfMujoco,
    /// URDF with Drake's `drake:joint type="ball"`.
    UrdfDrake,
    /// URDF with `spherical` joints, as PyBullet loads them.
    UrdfPybullet,
}

impl Target {
    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Target::Mjcf => "mjcf",
            Target::UrdfMujoco => "urdf-mujoco",
            Target::UrdfDrake => "urdf-drake",
            Target::UrdfPybullet => "urdf-pybullet",
        }
    }

    /// What the file is, for its header.
    pub fn describe(self) -> &'static str {
        match self {
            Target::Mjcf => "MJCF (MuJoCo)",
            Target::UrdfMujoco => "URDF for MuJoCo",
            Target::UrdfDrake => "URDF for Drake",
            Target::UrdfPybullet => "URDF for PyBullet",
        }
    }

    /// The engine that reads it.
    fn engine(self) -> &'static str {
        match self {
            Target::Mjcf | Target::UrdfMujoco => "MuJoCo",
            Target::UrdfDrake => "Drake",
            Target::UrdfPybullet => "PyBullet",
        }
    }
}

/// How to export.
#[derive(Clone, Debug, PartialEq)]
pub struct ExportOptions {
    /// Moment of inertia given to a point-mass link about each principal axis, kg m²
    /// (default 1e-7, `[plant.rapier] link_inertia`).
    pub link_inertia: f64,
    /// The integrator step written into the file, s (MuJoCo targets; default 0.25 ms,
    /// a quarter of the thesis scenarios' 1 ms control step).
    pub timestep: f64,
    /// The model file exported, for the header.
    pub source: String,
}

impl Default for ExportOptions {
    fn default() -> Self {
        Self {
            link_inertia: slung_engine::EngineOptions::default().link_inertia,
            timestep: 2.5e-4,
            source: String::new(),
        }
    }
}

/// The header comment of every exported file: where it came from and how its frames and
/// inputs relate to the thesis.
pub(crate) fn header(tree: &ExportTree, opts: &ExportOptions, what: &str) -> String {
    let mut bodies = String::new();
    for b in &tree.bodies {
        let role = match &b.role {
            BodyRole::Vehicle { index, .. } => format!("vehicle {}", index + 1),
            BodyRole::Link { .. } => "cable link (point mass)".into(),
            BodyRole::Payload => "rigid payload".into(),
        };
        let parent = b
            .parent
            .map(|p| format!("ball joint to {}", tree.bodies[p].name))
            .unwrap_or_else(|| "free (floating base)".into());
        bodies.push_str(&format!(
            "  {}: {role}, m = {} kg, {parent}\n",
            b.name,
            xml::num(b.mass)
        ));
    }
    format!(
        "{name}: {what}, written by `slung export` (slung {version}) from {source}.\n\
         Kind: {kind} (thesis Ch. 2-4). Bodies, parent before child:\n{bodies}\n\
         Frames. This file is z up (REP 103, like slung's URDF files); slung's traces use the\n\
         thesis frame, e3 down. The map is the half turn T = diag(1, -1, -1):\n\
         x_here = T x_thesis for every vector (positions, velocities, angular velocities,\n\
         forces, body-frame moments), R_here = T R_thesis T for rotations (body to world),\n\
         J_here = T J_thesis T for inertias. Gravity +g e3 in the thesis is -g z here.\n\
         A vehicle's or rigid payload's frame origin is its centre of mass; a cable link's\n\
         origin is its joint to its parent, its axis -z at rest, its point mass on that axis.\n\
         Thrust f acts along -b3 = +z of the vehicle frame, M = T M_thesis in that frame.\n\n\
         Point masses. The thesis' links are point masses with no rotational inertia, which\n\
         no rigid-body engine integrates; every link whose model inertia is 0 gets\n\
         {j} kg m^2 about each principal axis (perpendicular and along the link), the\n\
         rule and value of slung's rapier plant ([plant.rapier] link_inertia, default\n\
         1e-7). slung's analytic plant models the same value when it is the reference.\n",
        name = tree.name,
        version = env!("CARGO_PKG_VERSION"),
        source = if opts.source.is_empty() {
            "a slung model"
        } else {
            &opts.source
        },
        kind = tree.kind,
        j = xml::num(opts.link_inertia),
    )
}

/// Why `target` cannot represent `tree`, naming the body and the problem.
fn unrepresentable(tree: &ExportTree, target: Target) -> Option<String> {
    for b in &tree.bodies {
        let moments = b.inertia.symmetric_eigenvalues();
        let least = moments.iter().copied().fold(f64::INFINITY, f64::min);
        let tiny = |x: f64| x.is_nan() || x < MUJOCO_MIN_VALUE;
        if tiny(least) || tiny(b.mass) {
            return Some(format!(
                "body \"{}\": mass {} kg and least principal moment {least:e} kg m^2; {} needs \
                 every moving body's mass and principal moments positive (MuJoCo: at least \
                 mjMINVAL = 1e-15; Drake and PyBullet: a ball joint on a body without rotational \
                 inertia has a singular mass matrix). Give point-mass links an inertia with \
                 --link-inertia (default 1e-7 kg m^2, as the rapier plant)",
                b.name,
                b.mass,
                target.engine()
            ));
        }
        if matches!(target, Target::Mjcf | Target::UrdfMujoco) && b.name == "world" {
            return Some(format!(
                "body \"world\": MuJoCo names its fixed world body \"world\", so a moving body \
                 of that name cannot exist in {}; rename the link in the model",
                target.describe()
            ));
        }
    }
    None
}

/// The text of `system` exported for `target`.
pub fn export(system: &System, target: Target, opts: &ExportOptions) -> Result<String, String> {
    system.validate().map_err(|e| e.to_string())?;
    if !(opts.link_inertia.is_finite() && opts.link_inertia >= 0.0) {
        return Err(format!(
            "--link-inertia must be finite and non-negative, got {} kg m^2",
            opts.link_inertia
        ));
    }
    if !(opts.timestep.is_finite() && opts.timestep > 0.0) {
        return Err(format!(
            "--timestep must be positive, got {} s",
            opts.timestep
        ));
    }
    let tree = ExportTree::new(system, opts.link_inertia);
    if let Some(why) = unrepresentable(&tree, target) {
        return Err(format!("cannot export to {}: {why}", target.name()));
    }
    Ok(match target {
        Target::Mjcf => mjcf::write(&tree, opts),
        t => urdf_variants::write(&tree, opts, t),
    })
}

/// Writes `text` to `path` whole or not at all: through a hidden temporary file in the
/// same directory, moved into place by a rename (`force`) or by a hard link that fails
/// when `path` exists (no `force`: an existing file is never replaced, even one created
/// meanwhile). No partial file is left behind on any error.
pub fn write_new(path: &Path, text: &str, force: bool) -> Result<(), HarnessError> {
    let io = |what: &'static str| {
        move |source| HarnessError::Io {
            path: path.to_path_buf(),
            what,
            source,
        }
    };
    if !force && path.symlink_metadata().is_ok() {
        return Err(HarnessError::Other(format!(
            "{}: exists; give --force to replace it",
            path.display()
        )));
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "export".into());
    let tmp = dir.join(format!(".{name}.{}.partial", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp).map_err(io("cannot create the file"))?;
        f.write_all(text.as_bytes())
            .map_err(io("cannot write the file"))?;
        f.sync_all().map_err(io("cannot write the file"))?;
        if force {
            std::fs::rename(&tmp, path).map_err(io("cannot move the file into place"))
        } else {
            match std::fs::hard_link(&tmp, path) {
                Ok(()) => Ok(()),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    Err(HarnessError::Other(format!(
                        "{}: exists; give --force to replace it",
                        path.display()
                    )))
                }
                Err(e) => Err(io("cannot move the file into place")(e)),
            }
        }
    })();
    let _ = std::fs::remove_file(&tmp);
    result
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3;
    use slung_models::VehicleModel;

    fn ch3() -> System {
        System::from(
            VehicleModel::quadrotor("quadrotor", 0.5, Matrix3::identity() * 0.01)
                .with_cable(&[(0.1, 0.1); 3]),
        )
    }

    #[test]
    fn every_target_parses_as_xml_and_names_every_body() {
        for t in [
            Target::Mjcf,
            Target::UrdfMujoco,
            Target::UrdfDrake,
            Target::UrdfPybullet,
        ] {
            let text = export(&ch3(), t, &ExportOptions::default()).unwrap();
            let doc = roxmltree::Document::parse(&text).unwrap();
            for name in ["quadrotor", "link1", "link2", "payload"] {
                let tag = if t == Target::Mjcf { "body" } else { "link" };
                assert!(
                    doc.descendants()
                        .any(|n| n.has_tag_name(tag) && n.attribute("name") == Some(name)),
                    "{t:?}: {name}"
                );
            }
        }
    }

    #[test]
    fn a_point_mass_without_inertia_is_refused_with_the_reason() {
        let opts = ExportOptions {
            link_inertia: 0.0,
            ..Default::default()
        };
        let e = export(&ch3(), Target::Mjcf, &opts).unwrap_err();
        assert!(e.contains("link1") && e.contains("mjMINVAL"), "{e}");
    }

    #[test]
    fn a_body_named_world_cannot_go_to_mujoco_but_can_go_to_drake() {
        let m = System::from(VehicleModel::quadrotor(
            "world",
            0.5,
            Matrix3::identity() * 0.01,
        ));
        let e = export(&m, Target::UrdfMujoco, &ExportOptions::default()).unwrap_err();
        assert!(e.contains("\"world\""), "{e}");
        assert!(export(&m, Target::UrdfDrake, &ExportOptions::default()).is_ok());
    }

    #[test]
    fn an_existing_file_is_kept_without_force_and_no_partial_is_left() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("m.xml");
        std::fs::write(&p, "old").unwrap();
        let e = write_new(&p, "new", false).unwrap_err().to_string();
        assert!(e.contains("--force"), "{e}");
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "old");
        write_new(&p, "new", true).unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "new");
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(left.len(), 1);
    }
}
