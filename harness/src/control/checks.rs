//! Small value checks shared by the `[controller]` resolvers; every message names the
//! key.

use slung_controllers::Gain;
use slung_geometry::Vec3;

use super::file::GainValue;

/// `v` when finite and > 0.
pub fn positive(key: &str, v: f64) -> Result<f64, String> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(format!("{key} must be finite and positive, got {v}"))
    }
}

/// `v` when finite and ≥ 0.
pub fn nonnegative(key: &str, v: f64) -> Result<f64, String> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(format!("{key} must be finite and not negative, got {v}"))
    }
}

/// `v` when finite.
pub fn finite(key: &str, v: f64) -> Result<f64, String> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("{key} must be a finite number, got {v}"))
    }
}

/// A required value.
pub fn required<T: Copy>(key: &str, v: Option<T>, why: &str) -> Result<T, String> {
    v.ok_or_else(|| format!("{key} is missing: {why}"))
}

/// A vector with finite components.
pub fn vec3(key: &str, v: [f64; 3]) -> Result<Vec3, String> {
    for (i, c) in v.iter().enumerate() {
        finite(&format!("{key}[{i}]"), *c)?;
    }
    Ok(Vec3::new(v[0], v[1], v[2]))
}

/// A non-zero vector, normalised.
pub fn direction(key: &str, v: [f64; 3]) -> Result<Vec3, String> {
    let u = vec3(key, v)?;
    let n = u.norm();
    if n < 1e-9 {
        return Err(format!("{key} must be a non-zero direction, got {v:?}"));
    }
    Ok(u / n)
}

/// A gain with every component finite and > 0.
pub fn gain(key: &str, v: GainValue) -> Result<Gain, String> {
    match v {
        GainValue::Scalar(k) => Ok(Gain::scalar(positive(key, k)?)),
        GainValue::PerAxis(k) => {
            for (i, c) in k.iter().enumerate() {
                positive(&format!("{key}[{i}]"), *c)?;
            }
            Ok(Gain::per_axis(Vec3::new(k[0], k[1], k[2])))
        }
    }
}

/// Rejects every key of `given` that is set, saying why it does not apply.
pub fn unused<S: AsRef<str>>(given: &[(S, bool)], why: &str) -> Result<(), String> {
    match given.iter().find(|(_, set)| *set) {
        Some((key, _)) => Err(format!("{} is not used {why}; remove it", key.as_ref())),
        None => Ok(()),
    }
}

/// At most one of two alternative keys.
pub fn one_of<T: Copy>(
    a: (&str, Option<T>),
    b: (&str, Option<T>),
) -> Result<Option<(usize, T)>, String> {
    match (a.1, b.1) {
        (Some(_), Some(_)) => Err(format!("give {} or {}, not both", a.0, b.0)),
        (Some(x), None) => Ok(Some((0, x))),
        (None, Some(y)) => Ok(Some((1, y))),
        (None, None) => Ok(None),
    }
}

/// True when `t` is a whole number of control steps (to 1e-9 relative).
pub fn on_grid(t: f64, step: f64) -> bool {
    let r = t / step;
    (r - r.round()).abs() <= 1e-9 * r.abs().max(1.0)
}
