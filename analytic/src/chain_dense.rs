//! The Ch. 3 equations in the thesis' own matrix form (Prop. 3.1, eq. ELwm), solved by a
//! dense LU factorisation. O(n³): kept as the reference that the O(n) recursion is
//! tested against, and selectable with `Solver::Dense`.

use nalgebra::{DMatrix, DVector};
use slung_geometry::{hat, Vec3};
use slung_models::{VehicleModel, GRAVITY};
use slung_plant::State;

use crate::MassCoefficients;

/// Solves eq. ELwm for [ẍ; ω̇₁ … ω̇ₙ] with `external_force` = −fRe₃ + Δ_x. A link
/// inertia jᵢ adds ½ jᵢ‖q̇ᵢ‖² to the kinetic energy, i.e. jᵢ to the diagonal block Mᵢᵢ
/// (docs/derivation-ch3.md §4). ‖ωⱼ‖² is read as ‖q̇ⱼ‖² (the tangential part).
pub fn accelerations_dense(
    model: &VehicleModel,
    coeffs: &MassCoefficients,
    state: &State,
    external_force: &Vec3,
) -> (Vec3, Vec<Vec3>) {
    let n = model.link_count();
    let dim = 3 + 3 * n;
    let mut a = DMatrix::<f64>::zeros(dim, dim);
    let mut rhs = DVector::<f64>::zeros(dim);
    let e3 = Vec3::z();
    let q: Vec<Vec3> = state.links.iter().map(|l| l.q).collect();
    let w2: Vec<f64> = state
        .links
        .iter()
        .map(|l| l.omega.cross(&l.q).norm_squared())
        .collect();

    // Row block 0: M₀₀ ẍ − Σ M₀ⱼ q̂ⱼ ω̇ⱼ = Σ M₀ⱼ‖ωⱼ‖² qⱼ − fRe₃ + M₀₀ g e₃ + Δ_x.
    for d in 0..3 {
        a[(d, d)] = coeffs.m00;
    }
    let mut r0 = external_force + e3 * (coeffs.m00 * GRAVITY);
    for j in 0..n {
        let blk = -hat(&q[j]) * coeffs.m0[j];
        a.view_mut((0, 3 + 3 * j), (3, 3)).copy_from(&blk);
        r0 += q[j] * (coeffs.m0[j] * w2[j]);
    }
    rhs.rows_mut(0, 3).copy_from(&r0);

    // Row block i: q̂ᵢ M_i0 ẍ + Mᵢᵢ ω̇ᵢ − Σ_{j≠i} Mᵢⱼ q̂ᵢ q̂ⱼ ω̇ⱼ
    //            = Σ_{j≠i} Mᵢⱼ‖ωⱼ‖² q̂ᵢ qⱼ + (Σ_{a≥i} m_a) g lᵢ q̂ᵢ e₃.
    for i in 0..n {
        let row = 3 + 3 * i;
        let qi = hat(&q[i]);
        a.view_mut((row, 0), (3, 3)).copy_from(&(qi * coeffs.m0[i]));
        let mut ri = qi * e3 * (coeffs.hanging_mass[i] * GRAVITY * coeffs.length[i]);
        for j in 0..n {
            let col = 3 + 3 * j;
            if j == i {
                let mii = coeffs.mij(i, i) + model.cable[i].inertia;
                for d in 0..3 {
                    a[(row + d, col + d)] = mii;
                }
            } else {
                let mij = coeffs.mij(i, j);
                a.view_mut((row, col), (3, 3))
                    .copy_from(&(-(qi * hat(&q[j])) * mij));
                ri += qi * q[j] * (mij * w2[j]);
            }
        }
        rhs.rows_mut(row, 3).copy_from(&ri);
    }

    let sol = a
        .lu()
        .solve(&rhs)
        .unwrap_or_else(|| DVector::from_element(dim, f64::NAN));
    let x_ddot = Vec3::new(sol[0], sol[1], sol[2]);
    let wd = (0..n)
        .map(|i| Vec3::new(sol[3 + 3 * i], sol[4 + 3 * i], sol[5 + 3 * i]))
        .collect();
    (x_ddot, wd)
}
