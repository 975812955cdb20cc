//! Values as a scenario file writes them, checked: finite numbers, vectors, matrices,
//! rotations and thrusts, each error naming its key (the same rules in every kind of
//! scenario).

use nalgebra::Matrix3;
use serde::Deserialize;
use slung_geometry::{exp_so3, Mat3, Vec3};

/// Distance from SO(3) / S² / tangency that an initial state may have, from decimal
/// round-off in the file.
pub const INITIAL_STATE_TOLERANCE: f64 = 1e-9;

/// `v`, or what is wrong with it, naming `key`.
pub(crate) fn finite(key: &str, v: f64) -> Result<(), String> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(format!("{key} must be a finite number, got {v}"))
    }
}

/// A vector (zero when absent), every component finite.
pub(crate) fn vec3(key: &str, v: Option<[f64; 3]>) -> Result<Vec3, String> {
    let v = v.unwrap_or([0.0; 3]);
    for (i, c) in v.iter().enumerate() {
        finite(&format!("{key}[{i}]"), *c)?;
    }
    Ok(Vec3::new(v[0], v[1], v[2]))
}

/// A 3×3 matrix written as rows (DESIGN.md §2: row-major in files), every entry finite.
pub(crate) fn mat3(key: &str, m: [[f64; 3]; 3]) -> Result<Matrix3<f64>, String> {
    for (i, row) in m.iter().enumerate() {
        for (j, c) in row.iter().enumerate() {
            finite(&format!("{key}[{i}][{j}]"), *c)?;
        }
    }
    Ok(Matrix3::from_fn(|i, j| m[i][j]))
}

/// `a / b` as a whole number ≥ 1 when it is one (to 1e-9 relative).
pub(crate) fn grid_count(a: f64, b: f64) -> Option<usize> {
    let r = a / b;
    let n = r.round();
    if n >= 1.0 && (r - n).abs() <= 1e-9 * n.max(1.0) {
        Some(n as usize)
    } else {
        None
    }
}

/// A thrust value: newtons, or "hover" for the share of the weight the vehicle carries
/// at equilibrium.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(crate) enum Thrust {
    Newtons(f64),
    Named(String),
}

impl Thrust {
    /// The thrust in newtons; `hover` gives the equilibrium value when it is asked for.
    pub(crate) fn resolve(
        &self,
        key: &str,
        hover: impl FnOnce() -> Result<f64, String>,
    ) -> Result<f64, String> {
        match self {
            Thrust::Newtons(f) => {
                finite(key, *f)?;
                Ok(*f)
            }
            Thrust::Named(h) if h == "hover" => hover(),
            Thrust::Named(h) => Err(format!(
                "{key} = \"{h}\": expected a number (N) or \"hover\""
            )),
        }
    }
}

/// A rotation as written: `R = [9 numbers]` (row-major; a 3×3 array is accepted too) or
/// `rotation = { axis = "x", degrees = 30 }`.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(crate) enum MatrixValue {
    Flat(Vec<f64>),
    Rows(Vec<Vec<f64>>),
}

/// `rotation = { axis = …, degrees | radians = … }`: exp of the angle about the axis.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RotationSection {
    axis: AxisValue,
    degrees: Option<f64>,
    radians: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(crate) enum AxisValue {
    Named(String),
    Vector([f64; 3]),
}

/// A rotation from `R` or `rotation` under `key` (identity when neither is given).
pub(crate) fn rotation(
    key: &str,
    r: &Option<MatrixValue>,
    rot: &Option<RotationSection>,
) -> Result<Mat3, String> {
    match (r, rot) {
        (Some(_), Some(_)) => Err(format!("[{key}] gives both R and rotation; use one")),
        (None, None) => Ok(Mat3::identity()),
        (Some(m), None) => rotation_matrix(key, m),
        (None, Some(s)) => rotation_about_axis(key, s),
    }
}

fn rotation_matrix(key: &str, m: &MatrixValue) -> Result<Mat3, String> {
    let flat: Vec<f64> = match m {
        MatrixValue::Flat(v) => v.clone(),
        MatrixValue::Rows(rows) => {
            if rows.len() != 3 || rows.iter().any(|r| r.len() != 3) {
                return Err(format!(
                    "{key}.R must be 9 numbers (row-major) or 3 rows of 3"
                ));
            }
            rows.iter().flatten().copied().collect()
        }
    };
    if flat.len() != 9 {
        return Err(format!(
            "{key}.R must be 9 numbers (row-major), got {}",
            flat.len()
        ));
    }
    for (k, v) in flat.iter().enumerate() {
        finite(&format!("{key}.R[{k}]"), *v)?;
    }
    let m = Mat3::from_row_slice(&flat);
    let e = slung_geometry::orthogonality_error(&m);
    if e > INITIAL_STATE_TOLERANCE || m.determinant() < 0.0 {
        return Err(format!(
            "{key}.R is not a rotation (‖RᵀR − I‖ = {e:.3e}, det = {:.6})",
            m.determinant()
        ));
    }
    Ok(m)
}

fn rotation_about_axis(key: &str, s: &RotationSection) -> Result<Mat3, String> {
    let axis = match &s.axis {
        AxisValue::Named(n) => match n.as_str() {
            "x" => Vec3::x(),
            "y" => Vec3::y(),
            "z" => Vec3::z(),
            other => {
                return Err(format!(
                    "{key}.rotation.axis = \"{other}\": expected \"x\", \"y\", \"z\" or a \
                     vector [a, b, c]"
                ))
            }
        },
        AxisValue::Vector(v) => {
            let a = vec3(&format!("{key}.rotation.axis"), Some(*v))?;
            if a.norm() < 1e-12 {
                return Err(format!("{key}.rotation.axis must not be zero"));
            }
            a.normalize()
        }
    };
    let angle = match (s.degrees, s.radians) {
        (Some(d), None) => {
            finite(&format!("{key}.rotation.degrees"), d)?;
            d.to_radians()
        }
        (None, Some(r)) => {
            finite(&format!("{key}.rotation.radians"), r)?;
            r
        }
        _ => {
            return Err(format!(
                "{key}.rotation needs exactly one of degrees and radians"
            ))
        }
    };
    Ok(exp_so3(&(axis * angle)))
}

/// A fixed disturbance as written: Δ_x (inertial force, N) and Δ_R (body-frame moment,
/// N m), each zero when absent. A vehicle scenario's `[disturbance]`, an entry of an
/// assembly scenario's `[[disturbance.vehicles]]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ForceAndMoment {
    delta_x: Option<[f64; 3]>,
    #[serde(rename = "delta_R")]
    delta_r: Option<[f64; 3]>,
}

impl ForceAndMoment {
    /// (Δ_x, Δ_R) checked, the keys named under `key`.
    pub(crate) fn resolve(&self, key: &str) -> Result<(Vec3, Vec3), String> {
        Ok((
            vec3(&format!("{key}.delta_x"), self.delta_x)?,
            vec3(&format!("{key}.delta_R"), self.delta_r)?,
        ))
    }
}
