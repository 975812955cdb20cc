//! `slung model --out FILE …`: writes a vehicle as URDF (a thesis vehicle or an explicit
//! quadrotor, with a cable of n links of given masses and lengths), so that nobody
//! writes a long chain by hand. The file is read back before it is written: what lands
//! on disk is a file `slung check-model` accepts.
//!
//! The assembly form (`--assembly PRESET`, or `--vehicles N` with a payload and cables)
//! writes a thesis Ch. 4 payload assembly instead: n quadrotors, each on its own cable,
//! carrying one rigid payload (models/README.md, "Assemblies (thesis Ch. 4)").

use std::io::Write as _;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use nalgebra::Matrix3;
use slung_models::generator::{AssemblySpec, LinkSpec, PayloadShape, PayloadSpec, VehicleSpec};
use slung_models::thesis::ThesisVehicle;
use slung_models::thesis_ch4::{ch4_quadrotor, ThesisAssembly};
use slung_models::{parse_assembly_urdf, parse_urdf, Quadrotor, Rotors};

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

/// A thesis Ch. 4 assembly to write as it is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum AssemblyPreset {
    /// §4.5 first case: four 0.755 kg quadrotors on five 0.01 kg / 0.15 m links, 0.5 kg
    /// box 0.6 × 0.8 × 0.2 m.
    Ch4Box,
    /// §4.5 second case: the same vehicles, 1.0 kg box 1.0 × 1.2 × 0.2 m.
    Ch4BoxHeavy,
    /// §4.5 third case: two quadrotors on one 0.05 kg / 1.0 m link each, 0.5 kg rod 1.0 m.
    Ch4Rod,
}

impl From<AssemblyPreset> for ThesisAssembly {
    fn from(p: AssemblyPreset) -> Self {
        match p {
            AssemblyPreset::Ch4Box => ThesisAssembly::Box,
            AssemblyPreset::Ch4BoxHeavy => ThesisAssembly::BoxHeavy,
            AssemblyPreset::Ch4Rod => ThesisAssembly::Rod,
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
        Assemblies (thesis Ch. 4):\n  \
        slung model --assembly ch4-box --out box.urdf\n  \
        slung model --vehicles 4 --cable-links 5 --link-mass 0.01 --link-length 0.15 --payload-mass 0.5 --payload-box 0.6,0.8,0.2 --out box.urdf\n  \
        slung model --vehicles 3 --cable-links 2,3,4 --link-mass 0.01 --link-length 0.2 --payload-mass 0.4 --payload-box 0.5,0.5,0.02 --attach 0.25,0,-0.01,-0.2,0.2,-0.01,-0.2,-0.2,-0.01 --out three.urdf\n\n\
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
    /// Mass of the last link (the payload), kg, replacing its --link-mass. In the assembly
    /// form: the rigid payload's mass m0.
    #[arg(long)]
    pub payload_mass: Option<f64>,
    /// Perpendicular and axial inertia of every link, kg m² (default 0: point masses).
    #[arg(long)]
    pub link_inertia: Option<f64>,
    /// Assembly form: write a thesis Ch. 4 assembly as it is (only --name, --out and
    /// --force go with it).
    #[arg(long, value_enum)]
    pub assembly: Option<AssemblyPreset>,
    /// Assembly form: number of quadrotors carrying one payload. Each is the quadrotor of
    /// --from (default: the Ch. 4 vehicle, 0.755 kg) with the quadrotor options above; in
    /// this form --link-mass / --link-length take one value, one per cable, or one per
    /// link (cable by cable, vehicle to payload).
    #[arg(long)]
    pub vehicles: Option<usize>,
    /// Assembly form: links per cable, one value for every cable or one per vehicle.
    #[arg(long, value_delimiter = ',')]
    pub cable_links: Vec<usize>,
    /// Assembly form: a solid box payload, edges along b1,b2,b3, m (inertia from the
    /// shape).
    #[arg(long, value_delimiter = ',', conflicts_with_all = ["payload_rod", "payload_inertia_diagonal"])]
    pub payload_box: Option<Vec<f64>>,
    /// Assembly form: a rod payload along b1, LENGTH,RADIUS in m (a solid cylinder's
    /// inertia).
    #[arg(
        long,
        value_delimiter = ',',
        conflicts_with = "payload_inertia_diagonal"
    )]
    pub payload_rod: Option<Vec<f64>>,
    /// Assembly form: the payload inertia diagonal J01,J02,J03, kg m² (thesis body frame).
    #[arg(long, value_delimiter = ',')]
    pub payload_inertia_diagonal: Option<Vec<f64>>,
    /// Assembly form: attachment points ρ1,…,ρn, 3 values each (m, thesis payload frame,
    /// b3 down). Default: the top corners of a box for 4 vehicles (thesis order), the
    /// ends of a rod for 2.
    #[arg(long, value_delimiter = ',')]
    pub attach: Vec<f64>,
}

/// Builds the vehicle (or assembly), checks that its URDF reads back to it, writes it.
pub fn execute(a: ModelArgs) -> Result<(), HarnessError> {
    if a.assembly.is_some() || a.vehicles.is_some() {
        return execute_assembly(&a);
    }
    if let Some(flag) = assembly_only_flag(&a) {
        return Err(bad(format!(
            "{flag} belongs to the assembly form: give --vehicles N (or --assembly PRESET)"
        )));
    }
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
    if write_out(&a, &text)? {
        return Ok(());
    }
    note!(
        "wrote {}: \"{}\", {} cable link(s), total mass {} kg, hover thrust {} N{}",
        a.out.display(),
        model.name,
        model.link_count(),
        super::check_model::short(model.total_mass()),
        super::check_model::short(model.hover_thrust()),
        match model.analytic_limitation() {
            None => String::new(),
            Some(_) => "; the analytic plant cannot run it (see slung check-model)".into(),
        }
    );
    Ok(())
}

/// Writes `text` to `--out`, refusing to overwrite without `--force`, or to standard
/// output for `-` (then returns true: nothing more is printed).
fn write_out(a: &ModelArgs, text: &str) -> Result<bool, HarnessError> {
    if a.out.as_os_str() == "-" {
        out!("{text}")?;
        return Ok(true);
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
    Ok(false)
}

/// The first assembly-form flag given, if any.
fn assembly_only_flag(a: &ModelArgs) -> Option<&'static str> {
    [
        ("--cable-links", !a.cable_links.is_empty()),
        ("--payload-box", a.payload_box.is_some()),
        ("--payload-rod", a.payload_rod.is_some()),
        (
            "--payload-inertia-diagonal",
            a.payload_inertia_diagonal.is_some(),
        ),
        ("--attach", !a.attach.is_empty()),
    ]
    .into_iter()
    .find_map(|(f, given)| given.then_some(f))
}

/// The assembly form: builds it, checks that its URDF reads back to it, writes it.
fn execute_assembly(a: &ModelArgs) -> Result<(), HarnessError> {
    let spec = assembly_spec(a)?;
    let model = spec
        .build()
        .map_err(|e| bad(format!("the assembly is not valid: {e}")))?;
    let text = spec
        .to_urdf()
        .map_err(|e| bad(format!("the assembly is not valid: {e}")))?;
    let back = parse_assembly_urdf(&text, "generated URDF").map_err(|e| {
        HarnessError::Other(format!(
            "internal error: the generated URDF does not load: {e}"
        ))
    })?;
    if back.model != model {
        return Err(HarnessError::Other(
            "internal error: the generated URDF does not read back to the same assembly".into(),
        ));
    }
    if write_out(a, &text)? {
        return Ok(());
    }
    note!(
        "wrote {}: assembly \"{}\", {} quadrotor(s), {} cable link(s), total mass {} kg, \
         total hover thrust {} N",
        a.out.display(),
        model.name,
        model.vehicle_count(),
        model.link_count(),
        super::check_model::short(model.total_mass()),
        super::check_model::short(model.hover_thrust()),
    );
    Ok(())
}

/// The assembly the arguments describe.
pub fn assembly_spec(a: &ModelArgs) -> Result<AssemblySpec, HarnessError> {
    let file_name = || {
        a.name.clone().or_else(|| {
            a.out
                .file_stem()
                .filter(|_| a.out.as_os_str() != "-")
                .map(|s| s.to_string_lossy().into_owned())
        })
    };
    if let Some(p) = a.assembly {
        let vehicle_flags = a.from.is_some()
            || a.mass.is_some()
            || a.inertia.is_some()
            || a.inertia_diagonal.is_some()
            || [
                a.arm_length,
                a.torque_coefficient,
                a.thrust_max,
                a.thrust_min,
            ]
            .iter()
            .any(Option::is_some);
        let cable_flags = a.links.is_some()
            || !a.link_mass.is_empty()
            || !a.link_length.is_empty()
            || a.payload_mass.is_some()
            || a.link_inertia.is_some()
            || a.vehicles.is_some();
        if vehicle_flags || cable_flags || assembly_only_flag(a).is_some() {
            return Err(bad(
                "--assembly writes the thesis preset as it is (only --name, --out and --force \
                 go with it); to change it, describe the assembly with --vehicles N …"
                    .into(),
            ));
        }
        let preset = ThesisAssembly::from(p);
        let mut spec = preset.spec();
        if let Some(name) = file_name() {
            spec.name = name;
        }
        spec.notes
            .push(format!("Run: slung model --assembly {}.", preset.key()));
        return Ok(spec);
    }
    let n = a.vehicles.unwrap_or(0);
    if n == 0 {
        return Err(bad("--vehicles must be at least 1".into()));
    }
    if a.links.is_some() {
        return Err(bad(
            "in the assembly form the number of links per cable is --cable-links (one value \
             or one per vehicle), not --links"
                .into(),
        ));
    }
    let quadrotor = quadrotor(
        a,
        a.from
            .map(|p| ThesisVehicle::from(p).quadrotor())
            .unwrap_or_else(ch4_quadrotor),
    )?;

    let counts = match a.cable_links.len() {
        0 => {
            return Err(bad(
                "the assembly needs --cable-links: links per cable".into()
            ))
        }
        1 => vec![a.cable_links[0]; n],
        k if k == n => a.cable_links.clone(),
        k => {
            return Err(bad(format!(
                "--cable-links has {k} values for {n} vehicles: give one value or {n}"
            )))
        }
    };
    if let Some(i) = counts.iter().position(|&c| c == 0) {
        return Err(bad(format!(
            "cable {} has 0 links: each quadrotor of an assembly hangs on at least one link",
            i + 1
        )));
    }
    let masses = per_cable_link("--link-mass", &a.link_mass, &counts)?;
    let lengths = per_cable_link("--link-length", &a.link_length, &counts)?;

    let m0 = a
        .payload_mass
        .ok_or_else(|| bad("the assembly needs --payload-mass (kg)".into()))?;
    let (payload, default_attach) =
        match (&a.payload_box, &a.payload_rod, &a.payload_inertia_diagonal) {
            (Some(d), _, _) => {
                let [b1, b2, b3] = three("--payload-box", d)?;
                let attach = (n == 4).then(|| {
                    [(1.0, -1.0), (1.0, 1.0), (-1.0, -1.0), (-1.0, 1.0)]
                        .map(|(sx, sy)| [sx * b1 / 2.0, sy * b2 / 2.0, -b3 / 2.0])
                        .to_vec()
                });
                (
                    PayloadSpec::solid("payload", m0, PayloadShape::Box { b1, b2, b3 }),
                    attach,
                )
            }
            (None, Some(d), _) => {
                if d.len() != 2 {
                    return Err(bad(format!(
                        "--payload-rod needs LENGTH,RADIUS (2 values), got {}",
                        d.len()
                    )));
                }
                let (length, radius) = (d[0], d[1]);
                let attach =
                    (n == 2).then(|| vec![[length / 2.0, 0.0, 0.0], [-length / 2.0, 0.0, 0.0]]);
                (
                    PayloadSpec::solid("payload", m0, PayloadShape::Rod { length, radius }),
                    attach,
                )
            }
            (None, None, Some(d)) => {
                let [j1, j2, j3] = three("--payload-inertia-diagonal", d)?;
                (
                    PayloadSpec::with_inertia(
                        "payload",
                        m0,
                        Matrix3::from_diagonal(&nalgebra::Vector3::new(j1, j2, j3)),
                    ),
                    None,
                )
            }
            (None, None, None) => {
                return Err(bad(
                    "the assembly needs a payload shape: --payload-box B1,B2,B3, --payload-rod \
                 LENGTH,RADIUS or --payload-inertia-diagonal J1,J2,J3"
                        .into(),
                ))
            }
        };
    let attach: Vec<[f64; 3]> = if a.attach.is_empty() {
        default_attach.ok_or_else(|| {
            bad(format!(
                "give the {n} attachment points with --attach (3 values each, thesis payload \
                 frame); only 4 vehicles on a box or 2 on a rod have a default"
            ))
        })?
    } else if a.attach.len() == 3 * n {
        a.attach.chunks(3).map(|c| [c[0], c[1], c[2]]).collect()
    } else {
        return Err(bad(format!(
            "--attach has {} values for {n} vehicles: give 3 per vehicle ({})",
            a.attach.len(),
            3 * n
        )));
    };

    let name = file_name().unwrap_or_else(|| "assembly".into());
    let mut spec = AssemblySpec::new(&name, payload);
    let mut k = 0;
    for (i, &c) in counts.iter().enumerate() {
        let mut links: Vec<LinkSpec> = (0..c)
            .map(|j| LinkSpec::point_mass(masses[k + j], lengths[k + j]))
            .collect();
        if let Some(j) = a.link_inertia {
            for l in &mut links {
                l.inertia = j;
                l.axial_inertia = j;
            }
        }
        k += c;
        spec = spec.with_carrier(quadrotor.clone(), links, nalgebra::Vector3::from(attach[i]));
    }
    spec.notes.push(format!(
        "Run: slung model --vehicles {n} (the assembly form){}.",
        a.from
            .map(|p| format!(
                ", quadrotor from the thesis preset {}",
                ThesisVehicle::from(p).key()
            ))
            .unwrap_or_default()
    ));
    Ok(spec)
}

/// Three values of `flag`.
fn three(flag: &str, v: &[f64]) -> Result<[f64; 3], HarnessError> {
    match v {
        [a, b, c] => Ok([*a, *b, *c]),
        _ => Err(bad(format!("{flag} needs 3 values, got {}", v.len()))),
    }
}

/// One value for every link, one per cable, or one per link (cable by cable).
fn per_cable_link(flag: &str, v: &[f64], counts: &[usize]) -> Result<Vec<f64>, HarnessError> {
    let total: usize = counts.iter().sum();
    match v.len() {
        0 => Err(bad(format!(
            "the cables need {flag}: one value, one per cable ({}) or one per link ({total})",
            counts.len()
        ))),
        1 => Ok(vec![v[0]; total]),
        k if k == total => Ok(v.to_vec()),
        k if k == counts.len() => Ok(counts
            .iter()
            .zip(v)
            .flat_map(|(&c, &x)| std::iter::repeat_n(x, c))
            .collect()),
        k => Err(bad(format!(
            "{flag} has {k} values: give one, one per cable ({}) or one per link ({total})",
            counts.len()
        ))),
    }
}

fn bad(m: String) -> HarnessError {
    HarnessError::Other(format!("slung model: {m}"))
}

/// The vehicle the arguments describe.
pub fn spec(a: &ModelArgs) -> Result<VehicleSpec, HarnessError> {
    let preset = a.from.map(ThesisVehicle::from);
    let base = preset.map(|p| p.quadrotor());

    let quadrotor = match &base {
        Some(q) => self::quadrotor(a, q.clone())?,
        None => {
            if a.mass.is_none() {
                return Err(bad(
                    "give --from ch2|ch3|ch5 or the quadrotor's --mass".into()
                ));
            }
            if a.inertia.is_none() && a.inertia_diagonal.is_none() {
                return Err(bad(
                    "give --from ch2|ch3|ch5 or the quadrotor's --inertia / --inertia-diagonal"
                        .into(),
                ));
            }
            // Mass and inertia are given; rotors only if the rotor flags say so.
            self::quadrotor(
                a,
                Quadrotor {
                    name: a.vehicle_link.clone(),
                    mass: 0.0,
                    inertia: Matrix3::zeros(),
                    rotors: None,
                    cable_attachment: nalgebra::Vector3::zeros(),
                },
            )?
        }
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

/// `base` with the quadrotor options of `a` applied (mass, inertia, rotors), named
/// `--vehicle-link`.
fn quadrotor(a: &ModelArgs, base: Quadrotor) -> Result<Quadrotor, HarnessError> {
    let mass = a.mass.unwrap_or(base.mass);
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
        (None, None) => base.inertia,
    };

    let rotor_flags = [
        a.arm_length,
        a.torque_coefficient,
        a.thrust_max,
        a.thrust_min,
    ];
    let rotors = match (base.rotors, rotor_flags.iter().any(Option::is_some)) {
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
    Ok(Quadrotor {
        name: a.vehicle_link.clone(),
        mass,
        inertia,
        rotors,
        cable_attachment: nalgebra::Vector3::zeros(),
    })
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
