//! The one form both linearisations take, 𝐌𝐱̈ + 𝐆𝐱 = 𝐁δu — Prop. 3.2 for one vehicle
//! (eq. `Lin`, [`CableLinearization`](crate::CableLinearization)) and Prop. 4.2 for an
//! assembly (eq. `EOMLin`, [`AssemblyLinearization`](crate::AssemblyLinearization)) —
//! and its first-order forms on z₁ = (𝐱, 𝐱̇), which the gain design, the integral terms
//! and `slung check-gains` work on. The two models differ in what 𝐌, 𝐆, 𝐁 are, not in
//! what is done with them, so that is written once here.

use nalgebra::DMatrix;

/// 𝐌⁻¹ by Cholesky, `None` when 𝐌 is not positive definite (both models build 𝐌 as the
/// kinetic-energy Hessian at the equilibrium, so it is whenever the masses are positive).
pub(crate) fn mass_inverse(m: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    m.clone().cholesky().map(|c| c.inverse())
}

/// The open loop ż₁ = A z₁ + B_u δu: A = [0, I; −𝐌⁻¹𝐆, 0], B_u = [0; 𝐌⁻¹𝐁].
pub(crate) fn open_loop(
    m_inv: &DMatrix<f64>,
    g: &DMatrix<f64>,
    b: &DMatrix<f64>,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let d = m_inv.nrows();
    let inputs = b.ncols();
    let mut a = DMatrix::<f64>::zeros(2 * d, 2 * d);
    a.view_mut((0, d), (d, d))
        .copy_from(&DMatrix::identity(d, d));
    a.view_mut((d, 0), (d, d)).copy_from(&(-m_inv * g));
    let mut bu = DMatrix::<f64>::zeros(2 * d, inputs);
    bu.view_mut((d, 0), (d, inputs)).copy_from(&(m_inv * b));
    (a, bu)
}

/// 𝔹 = [0; 𝐌⁻¹] ∈ ℝ^{2D×D}: the input matrix of generalised forces (a force on every
/// coordinate, as a disturbance acts).
pub(crate) fn force_input(m_inv: &DMatrix<f64>) -> DMatrix<f64> {
    let d = m_inv.nrows();
    let mut bb = DMatrix::<f64>::zeros(2 * d, d);
    bb.view_mut((d, 0), (d, d)).copy_from(m_inv);
    bb
}

/// 𝔸 = [0, I; −𝐌⁻¹(𝐆 + 𝐁K_x), −𝐌⁻¹𝐁K_ẋ]: the closed loop under δu = −K_x𝐱 − K_ẋ𝐱̇
/// (Ch. 3 eq. `delu`, and its n-vehicle form of Prop. 4.3).
pub(crate) fn closed_loop(
    m_inv: &DMatrix<f64>,
    g: &DMatrix<f64>,
    b: &DMatrix<f64>,
    kx: &DMatrix<f64>,
    kxdot: &DMatrix<f64>,
) -> DMatrix<f64> {
    let d = m_inv.nrows();
    let mut a = DMatrix::<f64>::zeros(2 * d, 2 * d);
    a.view_mut((0, d), (d, d))
        .copy_from(&DMatrix::identity(d, d));
    a.view_mut((d, 0), (d, d))
        .copy_from(&(-m_inv * (g + b * kx)));
    a.view_mut((d, d), (d, d)).copy_from(&(-m_inv * b * kxdot));
    a
}
