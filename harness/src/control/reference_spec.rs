//! Position and attitude references of a flight phase, resolved from their tables.

use std::f64::consts::PI;
use std::sync::Arc;

use slung_controllers::reference::{
    AttitudeReference, ConstantRateRotation, FixedAttitude, Hover, Lissajous, PositionReference,
};
use slung_geometry::{exp_so3, Vec3};

use super::checks::{direction, finite, one_of, positive, required, unused, vec3};
use super::file::{AttitudeRefSection, PositionRefSection, SinusoidSection};
use super::references::{EulerSinusoid, Line, Sinusoid};

/// x_d(t) of `s`; `key` names the table in errors.
pub fn position(key: &str, s: &PositionRefSection) -> Result<Arc<dyn PositionReference>, String> {
    let k = |n: &str| format!("{key}.{n}");
    let need = |n: &str, v: Option<[f64; 3]>| -> Result<Vec3, String> {
        vec3(
            &k(n),
            required(&k(n), v, &format!("kind = \"{}\" needs it", s.kind))?,
        )
    };
    match s.kind.as_str() {
        "hover" => {
            unused(
                &[
                    (&k("from"), s.from.is_some()),
                    (&k("to"), s.to.is_some()),
                    (&k("start"), s.start.is_some()),
                    (&k("duration"), s.duration.is_some()),
                    (&k("center"), s.center.is_some()),
                    (&k("amplitude"), s.amplitude.is_some()),
                    (&k("frequency"), s.frequency.is_some()),
                    (&k("phase"), s.phase.is_some()),
                    (&k("t0"), s.t0.is_some()),
                ],
                "by kind = \"hover\"",
            )?;
            Ok(Arc::new(Hover { x: need("x", s.x)? }))
        }
        "line" => {
            unused(
                &[
                    (&k("x"), s.x.is_some()),
                    (&k("center"), s.center.is_some()),
                    (&k("amplitude"), s.amplitude.is_some()),
                    (&k("frequency"), s.frequency.is_some()),
                    (&k("phase"), s.phase.is_some()),
                    (&k("t0"), s.t0.is_some()),
                ],
                "by kind = \"line\"",
            )?;
            let duration = positive(
                &k("duration"),
                required(&k("duration"), s.duration, "kind = \"line\" needs it")?,
            )?;
            Ok(Arc::new(Line {
                from: need("from", s.from)?,
                to: need("to", s.to)?,
                start: finite(&k("start"), s.start.unwrap_or(0.0))?,
                duration,
            }))
        }
        "lissajous" => {
            unused(
                &[
                    (&k("x"), s.x.is_some()),
                    (&k("from"), s.from.is_some()),
                    (&k("to"), s.to.is_some()),
                    (&k("start"), s.start.is_some()),
                    (&k("duration"), s.duration.is_some()),
                ],
                "by kind = \"lissajous\"",
            )?;
            let t0 = finite(&k("t0"), s.t0.unwrap_or(0.0))?;
            let frequency = need("frequency", s.frequency)?;
            let phase = vec3(&k("phase"), s.phase.unwrap_or([0.0; 3]))?;
            Ok(Arc::new(Lissajous {
                center: vec3(&k("center"), s.center.unwrap_or([0.0; 3]))?,
                amplitude: need("amplitude", s.amplitude)?,
                frequency,
                // sin(ω(t − t₀) + φ) = sin(ωt + φ − ωt₀).
                phase: phase - frequency * t0,
            }))
        }
        other => Err(format!(
            "{} = \"{other}\": expected \"hover\", \"line\" or \"lissajous\"",
            k("kind")
        )),
    }
}

fn sinusoid(key: &str, s: &SinusoidSection) -> Result<Sinusoid, String> {
    let k = |n: &str| format!("{key}.{n}");
    let amplitude = match one_of(
        (&k("amplitude"), s.amplitude),
        (&k("amplitude_deg"), s.amplitude_deg),
    )? {
        Some((0, a)) => finite(&k("amplitude"), a)?,
        Some((_, a)) => finite(&k("amplitude_deg"), a)?.to_radians(),
        None => 0.0,
    };
    let frequency = match one_of((&k("frequency"), s.frequency), (&k("period"), s.period))? {
        Some((0, w)) => finite(&k("frequency"), w)?,
        Some((_, p)) => 2.0 * PI / positive(&k("period"), p)?,
        None if amplitude != 0.0 => {
            return Err(format!(
                "{key} has an amplitude but neither frequency (rad/s) nor period (s)"
            ))
        }
        None => 0.0,
    };
    let phase = match one_of((&k("phase"), s.phase), (&k("phase_deg"), s.phase_deg))? {
        Some((0, p)) => finite(&k("phase"), p)?,
        Some((_, p)) => finite(&k("phase_deg"), p)?.to_radians(),
        None => 0.0,
    };
    Ok(Sinusoid {
        amplitude,
        frequency,
        phase,
        offset: finite(&k("offset"), s.offset.unwrap_or(0.0))?,
    })
}

/// R_d(t) of `s`.
pub fn attitude(key: &str, s: &AttitudeRefSection) -> Result<Arc<dyn AttitudeReference>, String> {
    let k = |n: &str| format!("{key}.{n}");
    let euler_keys = vec![
        (k("roll"), s.roll.is_some()),
        (k("pitch"), s.pitch.is_some()),
        (k("yaw"), s.yaw.is_some()),
    ];
    let rotation_keys = vec![
        (k("axis"), s.axis.is_some()),
        (k("rate"), s.rate.is_some()),
        (k("period"), s.period.is_some()),
        (k("t0"), s.t0.is_some()),
    ];
    let r0 = exp_so3(&vec3(
        &k("rotation_vector"),
        s.rotation_vector.unwrap_or([0.0; 3]),
    )?);
    match s.kind.as_str() {
        "fixed" => {
            let all: Vec<_> = euler_keys.into_iter().chain(rotation_keys).collect();
            unused(&all, "by kind = \"fixed\"")?;
            Ok(Arc::new(FixedAttitude(r0)))
        }
        "rotation" => {
            unused(&euler_keys, "by kind = \"rotation\"")?;
            let axis = direction(
                &k("axis"),
                required(&k("axis"), s.axis, "kind = \"rotation\" needs it")?,
            )?;
            let rate = match one_of((&k("rate"), s.rate), (&k("period"), s.period))? {
                Some((0, w)) => finite(&k("rate"), w)?,
                Some((_, p)) => 2.0 * PI / positive(&k("period"), p)?,
                None => {
                    return Err(format!(
                        "{key} (kind = \"rotation\") needs rate (rad/s) or period (s per turn)"
                    ))
                }
            };
            Ok(Arc::new(ConstantRateRotation {
                start: r0,
                t0: finite(&k("t0"), s.t0.unwrap_or(0.0))?,
                axis,
                rate,
            }))
        }
        "euler" => {
            let mut all = rotation_keys;
            all.push((k("rotation_vector"), s.rotation_vector.is_some()));
            unused(&all, "by kind = \"euler\"")?;
            let angle = |n: &str, v: &Option<SinusoidSection>| match v {
                Some(v) => sinusoid(&k(n), v),
                None => Ok(Sinusoid::constant(0.0)),
            };
            Ok(Arc::new(EulerSinusoid {
                roll: angle("roll", &s.roll)?,
                pitch: angle("pitch", &s.pitch)?,
                yaw: angle("yaw", &s.yaw)?,
            }))
        }
        other => Err(format!(
            "{} = \"{other}\": expected \"fixed\", \"rotation\" or \"euler\"",
            k("kind")
        )),
    }
}
