//! `slung model --out FILE …`: writes a vehicle as URDF (a thesis vehicle or an explicit
//! quadrotor, with a cable of n links of given masses and lengths), so that nobody
//! writes a long chain by hand. The file is read back before it is written: what lands
//! on disk is a file `slung check-model` accepts.

use std::io::Write as _;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use nalgebra::Matrix3;
use slung_models::generator::{LinkSpec, VehicleSpec};
use slung_models::thesis::ThesisVehicle;
use slung_models::{parse_urdf, Quadrotor, Rotors};

use crate::HarnessError;

/// A thesis vehicle to start from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Preset {
    /// §2.5: 0.755 kg, full J, d = 0.169 m, c_τf = 0.1056, 3.2 N per rotor; no cable.
    Ch2,
    /// §3.5: 0.5 kg, J = diag[0.557, 0.557, 1.05]e-2; five 0.1 kg / 0.1 m links.
    Ch3,
    /// Ch. 5: 0.791 kg, J = diag[0.56, 0.56, 1.05]e-2, d = 0.169 m, c_τf = 0.1056,
    /// 3.2 N per rotor; a 0.036 kg payload on one 0.7 m link.
    Ch5,
}

impl From<Preset> for ThesisVehicle {
    fn from(p: Preset) -> Self {
        match p {
            Preset::Ch2 => ThesisVehicle::Ch2,
            Preset::Ch3 => ThesisVehicle::Ch3,
            Preset::Ch5 => ThesisVehicle::Ch5,
        }
    }
}

/// Arguments of `slung model`.
#[derive(Debug, Args)]
#[command(
    allow_negative_numbers = true,
    after_help = "Examples:\n  \
        slung model --from ch3 --out ch3.urdf\n  \
        slung model --from ch3 --links 50 --link-mass 0.01 --link-length 0.01 --payload-mass 0.2 --out long.urdf\n  \
        slung model --mass 1.2 --inertia-diagonal 0.01,0.01,0.02 --links 3 --link-mass 0.05,0.05,0.3 --link-length 0.2 --out mine.urdf\n\n\
        Conventions of the file: models/README.md. Check the result with slung check-model FILE."
)]
pub struct ModelArgs {
    /// Where to write the URDF file; `-` writes to standard output.
    #[arg(long, short)]
    pub out: PathBuf,
    /// Overwrite FILE if it exists.
    #[arg(long)]
    pub force: bool,
    /// Start from a thesis vehicle (its quadrotor, rotors and cable); the options below
    /// replace parts of it.
    #[arg(long, value_enum)]
    pub from: Option<Preset>,
    /// Model name (`<robot name>`); default: the file stem (the preset's name for `-`).
    #[arg(long)]
    pub name: Option<String>,
    /// Quadrotor link name.
    #[arg(long, default_value = "quadrotor")]
    pub vehicle_link: String,
    /// Quadrotor mass m, kg.
    #[arg(long)]
    pub mass: Option<f64>,
    /// Quadrotor inertia diagonal J11,J22,J33, kg m² (thesis body frame).
    #[arg(long, value_delimiter = ',', conflicts_with = "inertia")]
    pub inertia_diagonal: Option<Vec<f64>>,
    /// Full quadrotor inertia J, 9 values row-major, kg m², thesis body frame (b1 forward,
    /// b2 right, b3 down); it is written to the URDF as T J T.
    #[arg(long, value_delimiter = ',')]
    pub inertia: Option<Vec<f64>>,
    /// Rotor arm length d, m.
    #[arg(long)]
    pub arm_length: Option<f64>,
    /// Rotor torque coefficient c_τf, m.
    #[arg(long)]
    pub torque_coefficient: Option<f64>,
    /// Highest thrust of one rotor, N.
    #[arg(long)]
    pub thrust_max: Option<f64>,
    /// Lowest thrust of one rotor, N (default 0).
    #[arg(long)]
    pub thrust_min: Option<f64>,
    /// Number of cable links n (0: a bare quadrotor). Default: the number of values of
    /// --link-mass / --link-length, or the preset's cable.
    #[arg(long)]
    pub links: Option<usize>,
    /// Link masses mᵢ, kg: one value for every link, or one per link (comma-separated).
    #[arg(long, value_delimiter = ',')]
    pub link_mass: Vec<f64>,
    /// Link lengths lᵢ, m: one value for every link, or one per link (comma-separated).
    #[arg(long, value_delimiter = ',')]
    pub link_length: Vec<f64>,
    /// Mass of the last link (the payload), kg, replacing its --link-mass.
    #[arg(long)]
    pub payload_mass: Option<f64>,
    /// Perpendicular and axial inertia of every link, kg m² (default 0: point masses).
    #[arg(long)]
    pub link_inertia: Option<f64>,
}

/// Builds the vehicle, checks that its URDF reads back to it, writes it.
pub fn execute(a: ModelArgs) -> Result<(), HarnessError> {
    let spec = spec(&a)?;
    let model = spec
        .build()
        .map_err(|e| bad(format!("the vehicle is not valid: {e}")))?;
    let text = spec
        .to_urdf()
        .map_err(|e| bad(format!("the vehicle is not valid: {e}")))?;
    let back = parse_urdf(&text, "generated URDF").map_err(|e| {
        HarnessError::Other(format!(
            "internal error: the generated URDF does not load: {e}"
        ))
    })?;
    if back.model != model {
        return Err(HarnessError::Other(
            "internal error: the generated URDF does not read back to the same vehicle".into(),
        ));
    }
    if a.out.as_os_str() == "-" {
        print!("{text}");
        return Ok(());
    }
    let mut f = std::fs::OpenOptions::new()
        .write(true)
        .create(true)
        .truncate(true)
        .create_new(!a.force)
        .open(&a.out)
        .map_err(|source| HarnessError::Io {
            path: a.out.clone(),
            what: if a.out.exists() && !a.force {
                "exists (use --force to overwrite)"
            } else {
                "cannot create the model file"
            },
            source,
        })?;
    f.write_all(text.as_bytes())
        .map_err(|source| HarnessError::Io {
            path: a.out.clone(),
            what: "cannot write the model file",
            source,
        })?;
    eprintln!(
        "wrote {}: \"{}\", {} cable link(s), total mass {} kg, hover thrust {} N{}",
        a.out.display(),
        model.name,
        model.link_count(),
        model.total_mass(),
        model.hover_thrust(),
        match model.analytic_limitation() {
            None => String::new(),
            Some(_) => "; the analytic plant cannot run it (see slung check-model)".into(),
        }
    );
    Ok(())
}

fn bad(m: String) -> HarnessError {
    HarnessError::Other(format!("slung model: {m}"))
}

/// The vehicle the arguments describe.
pub fn spec(a: &ModelArgs) -> Result<VehicleSpec, HarnessError> {
    let preset = a.from.map(ThesisVehicle::from);
    let base = preset.map(|p| p.quadrotor());

    let mass = a
        .mass
        .or(base.as_ref().map(|q| q.mass))
        .ok_or_else(|| bad("give --from ch2|ch3|ch5 or the quadrotor's --mass".into()))?;
    let inertia = match (&a.inertia, &a.inertia_diagonal) {
        (Some(v), _) => {
            if v.len() != 9 {
                return Err(bad(format!(
                    "--inertia needs 9 values (row-major 3×3), got {}",
                    v.len()
                )));
            }
            Matrix3::from_row_slice(v)
        }
        (None, Some(v)) => {
            if v.len() != 3 {
                return Err(bad(format!(
                    "--inertia-diagonal needs 3 values, got {}",
                    v.len()
                )));
            }
            Matrix3::from_diagonal(&nalgebra::Vector3::new(v[0], v[1], v[2]))
        }
        (None, None) => base.as_ref().map(|q| q.inertia).ok_or_else(|| {
            bad("give --from ch2|ch3|ch5 or the quadrotor's --inertia / --inertia-diagonal".into())
        })?,
    };

    let rotor_flags = [
        a.arm_length,
        a.torque_coefficient,
        a.thrust_max,
        a.thrust_min,
    ];
    let rotors = match (
        base.as_ref().and_then(|q| q.rotors.clone()),
        rotor_flags.iter().any(Option::is_some),
    ) {
        (r, false) => r,
        (Some(r), true) => Some(Rotors {
            arm_length: a.arm_length.unwrap_or(r.arm_length),
            torque_coefficient: a.torque_coefficient.unwrap_or(r.torque_coefficient),
            thrust_min: a.thrust_min.unwrap_or(r.thrust_min),
            thrust_max: a.thrust_max.unwrap_or(r.thrust_max),
        }),
        (None, true) => match (a.arm_length, a.torque_coefficient, a.thrust_max) {
            (Some(arm_length), Some(torque_coefficient), Some(thrust_max)) => Some(Rotors {
                arm_length,
                torque_coefficient,
                thrust_min: a.thrust_min.unwrap_or(0.0),
                thrust_max,
            }),
            _ => {
                return Err(bad(
                    "rotors need --arm-length, --torque-coefficient and --thrust-max together \
                     (this vehicle has no rotor data to start from)"
                        .into(),
                ))
            }
        },
    };

    let quadrotor = Quadrotor {
        name: a.vehicle_link.clone(),
        mass,
        inertia,
        rotors,
        cable_attachment: nalgebra::Vector3::zeros(),
    };
    // The file stem names the vehicle the user asked for; a preset's name only when
    // writing to standard output.
    let name = a
        .name
        .clone()
        .or_else(|| {
            a.out
                .file_stem()
                .filter(|_| a.out.as_os_str() != "-")
                .map(|s| s.to_string_lossy().into_owned())
        })
        .or(preset.map(|p| p.model_name().to_string()))
        .unwrap_or_else(|| "vehicle".into());
    let mut spec = VehicleSpec::new(&name, quadrotor);
    spec.links = preset
        .map(|p| {
            p.cable()
                .iter()
                .map(|&(m, l)| LinkSpec::point_mass(m, l))
                .collect()
        })
        .unwrap_or_default();

    let cable_given = a.links.is_some() || !a.link_mass.is_empty() || !a.link_length.is_empty();
    if cable_given {
        let n = a
            .links
            .unwrap_or_else(|| a.link_mass.len().max(a.link_length.len()));
        if n == 0 {
            if !a.link_mass.is_empty() || !a.link_length.is_empty() {
                return Err(bad("--links 0 takes no --link-mass / --link-length".into()));
            }
            spec.links.clear();
        } else {
            let masses = per_link("--link-mass", &a.link_mass, n)?;
            let lengths = per_link("--link-length", &a.link_length, n)?;
            spec.links = masses
                .into_iter()
                .zip(lengths)
                .map(|(m, l)| LinkSpec::point_mass(m, l))
                .collect();
        }
    }
    if let Some(m) = a.payload_mass {
        spec = spec.with_payload_mass(m);
    }
    if let Some(j) = a.link_inertia {
        spec = spec.with_link_inertia(j);
    }
    if let Some(p) = preset {
        spec.notes.push(format!(
            "Run: slung model, from the thesis preset {} (slung_models::thesis){}.",
            p.key(),
            if cable_given || a.payload_mass.is_some() || a.link_inertia.is_some() {
                ", with the cable replaced or changed"
            } else {
                ""
            }
        ));
    }
    Ok(spec)
}

/// One value for every link, or exactly `n`.
fn per_link(flag: &str, v: &[f64], n: usize) -> Result<Vec<f64>, HarnessError> {
    match v.len() {
        0 => Err(bad(format!(
            "the cable needs {flag}: one value for every link or {n} values"
        ))),
        1 => Ok(vec![v[0]; n]),
        k if k == n => Ok(v.to_vec()),
        k => Err(bad(format!(
            "{flag} has {k} values for {n} links: give one value or {n}"
        ))),
    }
}
