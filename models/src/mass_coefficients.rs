use crate::VehicleModel;

/// The inertia coefficients of the Ch. 3 kinetic energy (thesis eq. `Mij`):
/// M₀₀ = m + Σ mᵢ, M₀ᵢ = (Σ_{a≥i} m_a) lᵢ, Mᵢⱼ = (Σ_{a≥max(i,j)} m_a) lᵢ lⱼ.
/// Indices here are 0-based: `m0[i]` is M₀,ᵢ₊₁. A property of the model: the analytic
/// plant's equations of motion (Prop. 3.1) and the controllers' linearisation
/// (Prop. 3.2) are both written in them.
#[derive(Clone, Debug)]
pub struct MassCoefficients {
    /// M₀₀, kg.
    pub m00: f64,
    /// M₀ᵢ, kg m.
    pub m0: Vec<f64>,
    /// Σ_{a≥i} m_a, kg: the mass hanging from joint i (the suffix sums).
    pub hanging_mass: Vec<f64>,
    /// lᵢ, m.
    pub length: Vec<f64>,
}

impl MassCoefficients {
    /// The coefficients of `model`.
    pub fn new(model: &VehicleModel) -> Self {
        let n = model.link_count();
        let mut hanging_mass = vec![0.0; n];
        let mut acc = 0.0;
        for i in (0..n).rev() {
            acc += model.cable[i].mass;
            hanging_mass[i] = acc;
        }
        let length: Vec<f64> = model.cable.iter().map(|l| l.length).collect();
        let m0 = (0..n).map(|i| hanging_mass[i] * length[i]).collect();
        Self {
            m00: model.total_mass(),
            m0,
            hanging_mass,
            length,
        }
    }

    /// Mᵢⱼ (0-based), kg m².
    pub fn mij(&self, i: usize, j: usize) -> f64 {
        self.hanging_mass[i.max(j)] * self.length[i] * self.length[j]
    }
}
