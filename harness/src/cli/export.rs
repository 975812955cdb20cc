//! `slung export MODEL --to TARGET --out FILE`: a vehicle or assembly URDF written for
//! MuJoCo (MJCF or URDF), Drake or PyBullet (`crate::export`).

use std::path::PathBuf;

use clap::Args;
use slung_models::System;

use crate::export::{export, write_new, ExportOptions, Target};
use crate::HarnessError;

/// Arguments of `slung export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// The model: a vehicle or assembly URDF (models/*.urdf).
    pub model: PathBuf,
    /// The format to write.
    #[arg(long, value_enum)]
    pub to: Target,
    /// The file to write; an existing file is refused without --force.
    #[arg(long)]
    pub out: PathBuf,
    /// Replace FILE if it exists.
    #[arg(long)]
    pub force: bool,
    /// Moment of inertia given to point-mass links about each principal axis, kg m²
    /// (the rapier plant's [plant.rapier] link_inertia).
    #[arg(long, default_value_t = ExportOptions::default().link_inertia)]
    pub link_inertia: f64,
    /// The integrator step written into MuJoCo files, s.
    #[arg(long, default_value_t = ExportOptions::default().timestep)]
    pub timestep: f64,
}

/// Runs it.
pub fn execute(a: ExportArgs) -> Result<(), HarnessError> {
    let system = System::load_urdf(&a.model).map_err(|e| HarnessError::Model {
        path: a.model.clone(),
        message: e.to_string(),
    })?;
    let opts = ExportOptions {
        link_inertia: a.link_inertia,
        timestep: a.timestep,
        source: a.model.display().to_string(),
    };
    let text = export(&system, a.to, &opts).map_err(|message| HarnessError::Model {
        path: a.model.clone(),
        message,
    })?;
    write_new(&a.out, &text, a.force)?;
    note!(
        "wrote {}: \"{}\" as {} ({} bodies, {} vehicle(s), point-mass links at {} kg m²)",
        a.out.display(),
        system.name(),
        a.to.describe(),
        system.body_names().len(),
        system.vehicle_count(),
        a.link_inertia
    );
    Ok(())
}
