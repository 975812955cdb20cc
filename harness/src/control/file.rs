//! The `[controller]` table of a scenario file as written (docs/scenario-format.md,
//! "Closed loop"). Every table rejects unknown keys by name; the values are checked when
//! the section is resolved ([`super::geometric`], [`super::cable`]).

use std::fmt;

use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};

/// `[controller]`: which law and its parameters. The keys of both kinds share one table
/// so that a key of the wrong kind is reported by name ("k_z is a flexible-cable key").
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ControllerSection {
    /// "geometric" (thesis Ch. 2) or "flexible-cable" (thesis Ch. 3).
    pub kind: String,
    /// Pass the command through the rotor mixer with the model's rotor limits: `true`,
    /// `false` (default), or "max-only" (saturate only above the maximum, as §2.5 states).
    pub mixer: Option<MixerChoice>,
    /// b₁d, the desired heading (default e₁).
    pub heading: Option<[f64; 3]>,

    // --- geometric (Ch. 2) ---
    /// k_x, N/m: a number or one per axis.
    pub k_x: Option<GainValue>,
    /// k_v, N s/m.
    pub k_v: Option<GainValue>,
    /// k_R, N m (both kinds).
    #[serde(rename = "k_R")]
    pub k_r: Option<GainValue>,
    /// k_Ω, N m s (both kinds).
    #[serde(rename = "k_Omega")]
    pub k_omega: Option<GainValue>,
    /// c₁ of the adaptive law for θ_x (and of Prop. 2.3).
    pub c1: Option<f64>,
    /// c₂ of the adaptive law for θ_R / the attitude integral (both kinds).
    pub c2: Option<f64>,
    /// Adaptive terms on (geometric).
    pub adaptive: Option<bool>,
    /// γ_x.
    pub gamma_x: Option<f64>,
    /// γ_R.
    #[serde(rename = "gamma_R")]
    pub gamma_r: Option<f64>,
    /// B_θ, the radius of the projection ball of θ̄_x.
    #[serde(rename = "B_theta")]
    pub b_theta: Option<f64>,
    /// The controller's mass m: kg, or "quadrotor" (default) or "total".
    pub mass: Option<MassChoice>,
    /// The flight plan.
    #[serde(default)]
    pub phases: Vec<PhaseSection>,

    // --- flexible-cable (Ch. 3) ---
    /// "thesis" (the printed §3.5 gains) or "lqr".
    pub gains: Option<String>,
    /// The hover point x_d, m.
    pub x_d: Option<[f64; 3]>,
    /// The integral terms e_𝐱 and e_I on.
    pub integral: Option<bool>,
    /// k_z of K_z = [k_z I₃, 0, …].
    pub k_z: Option<f64>,
    /// σ of sat_σ.
    pub sigma: Option<f64>,
    /// k_I of the attitude integral.
    #[serde(rename = "k_I")]
    pub k_i: Option<f64>,
    /// Clamp e_𝐱 itself to [−σ, σ] (default true).
    pub anti_windup: Option<bool>,
    /// LQR weights (gains = "lqr").
    pub lqr: Option<LqrSection>,
}

/// `[controller.lqr]`: Q = diag(q_x I₃, q_q I₂ₙ, q_v I₃, q_omega I₂ₙ), R = r I₃.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LqrSection {
    /// Weight on δx.
    pub q_x: Option<f64>,
    /// Weight on every link coordinate.
    pub q_q: Option<f64>,
    /// Weight on δẋ.
    pub q_v: Option<f64>,
    /// Weight on every link rate.
    pub q_omega: Option<f64>,
    /// Weight on δu.
    pub r: Option<f64>,
}

/// `[[controller.phases]]`: one flight mode and when it ends.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PhaseSection {
    /// "attitude" or "position".
    pub mode: String,
    /// The phase ends at t ≥ this, s.
    pub until: Option<f64>,
    /// … or when Ψ falls below this.
    pub until_psi_below: Option<f64>,
    /// … or when ‖e_x‖ falls below this, m.
    pub until_position_error_below: Option<f64>,
    /// R_d(t) (attitude mode).
    pub attitude: Option<AttitudeRefSection>,
    /// x_d(t) (position mode; in attitude mode the target of thrust = "track").
    pub position: Option<PositionRefSection>,
    /// b₁d of this phase (position mode; default: the controller's heading).
    pub heading: Option<[f64; 3]>,
    /// Thrust in attitude mode: "track" (eq. f toward `position`), "hover" (m g with the
    /// controller's m), or newtons.
    pub thrust: Option<ThrustChoice>,
}

/// An attitude reference R_d(t).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct AttitudeRefSection {
    /// "fixed", "rotation" or "euler".
    pub kind: String,
    /// fixed: R_d as a rotation vector (exp map), rad; rotation: R_d(t₀).
    pub rotation_vector: Option<[f64; 3]>,
    /// rotation: the axis e (normalised on load).
    pub axis: Option<[f64; 3]>,
    /// rotation: ω, rad/s.
    pub rate: Option<f64>,
    /// rotation: the time of one revolution, s (ω = 2π/period).
    pub period: Option<f64>,
    /// rotation: t₀, s.
    pub t0: Option<f64>,
    /// euler: roll φ(t).
    pub roll: Option<SinusoidSection>,
    /// euler: pitch θ(t).
    pub pitch: Option<SinusoidSection>,
    /// euler: yaw ψ(t).
    pub yaw: Option<SinusoidSection>,
}

/// An angle a sin(ω t + φ) + c.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SinusoidSection {
    /// a, rad.
    pub amplitude: Option<f64>,
    /// a, degrees.
    pub amplitude_deg: Option<f64>,
    /// ω, rad/s.
    pub frequency: Option<f64>,
    /// 2π/ω, s.
    pub period: Option<f64>,
    /// φ, rad.
    pub phase: Option<f64>,
    /// φ, degrees.
    pub phase_deg: Option<f64>,
    /// c, rad.
    pub offset: Option<f64>,
}

/// A position reference x_d(t).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PositionRefSection {
    /// "hover", "line" or "lissajous".
    pub kind: String,
    /// hover: the point, m.
    pub x: Option<[f64; 3]>,
    /// line: the start point, m.
    pub from: Option<[f64; 3]>,
    /// line: the end point, m.
    pub to: Option<[f64; 3]>,
    /// line: when it leaves `from`, s.
    pub start: Option<f64>,
    /// line: how long it takes, s.
    pub duration: Option<f64>,
    /// lissajous: c, m.
    pub center: Option<[f64; 3]>,
    /// lissajous: a, m.
    pub amplitude: Option<[f64; 3]>,
    /// lissajous: ω per axis, rad/s.
    pub frequency: Option<[f64; 3]>,
    /// lissajous: φ per axis, rad.
    pub phase: Option<[f64; 3]>,
    /// lissajous: the time origin t₀, s: x_k = c_k + a_k sin(ω_k (t − t₀) + φ_k).
    pub t0: Option<f64>,
}

/// A gain: the same on every axis, or one per axis.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
#[serde(untagged)]
pub enum GainValue {
    /// k.
    Scalar(f64),
    /// (k₁, k₂, k₃).
    PerAxis([f64; 3]),
}

/// `mixer = true | false | "max-only"`.
#[derive(Clone, Debug, Serialize, PartialEq)]
#[serde(untagged)]
pub enum MixerChoice {
    /// On with the model's limits, or off.
    Flag(bool),
    /// "max-only".
    Named(String),
}

/// `mass = 0.755 | "quadrotor" | "total"`.
#[derive(Clone, Debug, Serialize, PartialEq)]
#[serde(untagged)]
pub enum MassChoice {
    /// kg.
    Kilograms(f64),
    /// "quadrotor" or "total".
    Named(String),
}

/// `thrust = "track" | "hover" | 7.4`.
#[derive(Clone, Debug, Serialize, PartialEq)]
#[serde(untagged)]
pub enum ThrustChoice {
    /// N.
    Newtons(f64),
    /// "track" or "hover".
    Named(String),
}

// Hand-written visitors: serde's untagged enums would report "data did not match any
// variant"; these say what was expected.

/// What a visitor of a number-or-something value accepts.
struct Expecting<T> {
    what: &'static str,
    number: Option<fn(f64) -> T>,
    text: Option<fn(String) -> T>,
    flag: Option<fn(bool) -> T>,
    triple: Option<fn([f64; 3]) -> T>,
}

impl<'de, T> Visitor<'de> for Expecting<T> {
    type Value = T;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.what)
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<T, E> {
        match self.number {
            Some(n) => Ok(n(v)),
            None => Err(E::invalid_type(de::Unexpected::Float(v), &self)),
        }
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<T, E> {
        match self.number {
            Some(n) => Ok(n(v as f64)),
            None => Err(E::invalid_type(de::Unexpected::Signed(v), &self)),
        }
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<T, E> {
        match self.number {
            Some(n) => Ok(n(v as f64)),
            None => Err(E::invalid_type(de::Unexpected::Unsigned(v), &self)),
        }
    }

    fn visit_bool<E: de::Error>(self, v: bool) -> Result<T, E> {
        match self.flag {
            Some(b) => Ok(b(v)),
            None => Err(E::invalid_type(de::Unexpected::Bool(v), &self)),
        }
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<T, E> {
        match self.text {
            Some(s) => Ok(s(v.to_string())),
            None => Err(E::invalid_type(de::Unexpected::Str(v), &self)),
        }
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<T, A::Error> {
        let Some(make) = self.triple else {
            return Err(de::Error::invalid_type(de::Unexpected::Seq, &self));
        };
        let mut v = [0.0; 3];
        for (i, slot) in v.iter_mut().enumerate() {
            *slot = seq
                .next_element::<f64>()?
                .ok_or_else(|| de::Error::invalid_length(i, &self))?;
        }
        if seq.next_element::<de::IgnoredAny>()?.is_some() {
            return Err(de::Error::invalid_length(4, &self));
        }
        Ok(make(v))
    }
}

impl<'de> Deserialize<'de> for GainValue {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(Expecting {
            what: "a gain: a number, or [k1, k2, k3] for one per axis",
            number: Some(GainValue::Scalar),
            text: None,
            flag: None,
            triple: Some(GainValue::PerAxis),
        })
    }
}

impl<'de> Deserialize<'de> for MixerChoice {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(Expecting {
            what: "true, false or \"max-only\"",
            number: None,
            text: Some(MixerChoice::Named),
            flag: Some(MixerChoice::Flag),
            triple: None,
        })
    }
}

impl<'de> Deserialize<'de> for MassChoice {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(Expecting {
            what: "a mass in kg, \"quadrotor\" or \"total\"",
            number: Some(MassChoice::Kilograms),
            text: Some(MassChoice::Named),
            flag: None,
            triple: None,
        })
    }
}

impl<'de> Deserialize<'de> for ThrustChoice {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(Expecting {
            what: "a thrust in N, \"track\" or \"hover\"",
            number: Some(ThrustChoice::Newtons),
            text: Some(ThrustChoice::Named),
            flag: None,
            triple: None,
        })
    }
}
