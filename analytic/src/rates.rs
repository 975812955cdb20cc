use slung_geometry::Vec3;

/// The time derivative of a [`State`](slung_plant::State), written as the Lie-algebra
/// elements that move each manifold component: Ṙ = R Ω̂ (body), q̇ᵢ = ω̂ᵢ qᵢ (inertial).
#[derive(Clone, Debug, Default)]
pub struct Rates {
    /// ẋ = v, m/s.
    pub x_dot: Vec3,
    /// v̇ = ẍ, m/s².
    pub v_dot: Vec3,
    /// Ω: the body-frame generator of Ṙ = R Ω̂, rad/s.
    pub r_generator: Vec3,
    /// Ω̇, rad/s², body frame.
    pub omega_dot: Vec3,
    /// ωᵢ: the inertial generator of q̇ᵢ = ω̂ᵢ qᵢ (tangential part), rad/s.
    pub q_generator: Vec<Vec3>,
    /// ω̇ᵢ, rad/s², inertial.
    pub link_omega_dot: Vec<Vec3>,
    /// Power of the inputs and disturbances, (−fRe₃ + W_xθ_x)·v + (M + W_Rθ_R)·Ω, W.
    pub power: f64,
}

impl Rates {
    /// Zeroed rates for `n` links.
    pub fn with_links(n: usize) -> Self {
        Self {
            q_generator: vec![Vec3::zeros(); n],
            link_omega_dot: vec![Vec3::zeros(); n],
            ..Default::default()
        }
    }
}
