//! Gains for the linearised assembly of Prop. 4.2: LQR with Bryson-rule weights (the
//! thesis prints no Ch. 4 gains), the controllability report, the closed-loop
//! eigenvalues, and the saturated integral term generalising Ch. 3's eq. `exterm`.
//!
//! δu = −K_x𝐱 − K_ẋ𝐱̇ with K_x, K_ẋ ∈ ℝ^{3n×D} (rows 3i…3i+2 are K_x,i, K_ẋ,i of the
//! thesis), designed on ż₁ = Az₁ + B_uδu, z₁ = (𝐱, 𝐱̇).

use nalgebra::{Complex, DMatrix, DVector};

use crate::assembly_linearization::AssemblyLinearization;
use crate::gain_design::{
    care, eigenvalues, is_hurwitz, lqr_with_pbh, pbh_matrix, pbh_test, pbh_test_second_order,
    spectral_abscissa, Controllability, DesignError, Lqr, RiccatiOptions,
    STABILISABILITY_TOLERANCE,
};

/// The largest acceptable excursion of each quantity, for Bryson's rule
/// Q = diag(1/s²), R = I/s_u²: every term of the cost is 1 when its quantity is at its
/// scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AssemblyLqrScales {
    /// δx₀, m.
    pub position: f64,
    /// each component of η₀, rad.
    pub attitude: f64,
    /// each component of Cᵀξ_ij, rad.
    pub link: f64,
    /// δẋ₀, m/s.
    pub velocity: f64,
    /// each component of η̇₀, rad/s.
    pub angular_velocity: f64,
    /// each component of Cᵀξ̇_ij, rad/s.
    pub link_rate: f64,
    /// each component of δuᵢ, N.
    pub input: f64,
}

impl Default for AssemblyLqrScales {
    /// Scales read off the §4.5 box run: the payload starts 4 m from x₀d, so a position
    /// scale of 1 m with a force scale of 2.5 N per axis and vehicle (27 % of the
    /// 9.1 N hover thrust of each thesis vehicle) gives a position loop of about
    /// 1 rad/s and, from 4 m, vehicle tilts of at most 13° and thrusts within 9.0–10.5 N
    /// (measured) instead of saturating commands; 0.3 rad (17°) for the payload tilt, the
    /// size of the §4.5 second case's initial tilt, and 1 m/s, 1 rad/s for its rates.
    /// The cable shape is no objective of §4.5 (only e_q is plotted), so its scales are
    /// loose, 1 rad and 5 rad/s: the links are then damped through the payload loop
    /// rather than driven by large link gains. With 0.3 rad and 2 rad/s the tilted-box
    /// case with cables curled by 0.15 rad per link still converges, but 0.2 rad per link
    /// diverges; with 1 rad and 5 rad/s it converges up to 0.25 rad per link (docs §8.6).
    fn default() -> Self {
        Self {
            position: 1.0,
            attitude: 0.3,
            link: 1.0,
            velocity: 1.0,
            angular_velocity: 1.0,
            link_rate: 5.0,
            input: 2.5,
        }
    }
}

impl AssemblyLqrScales {
    /// (Q, R) for `lin`.
    pub fn matrices(&self, lin: &AssemblyLinearization) -> (DMatrix<f64>, DMatrix<f64>) {
        let d = lin.dim();
        let k = lin.eta_dim();
        let w = |s: f64| 1.0 / (s * s);
        let mut q = DVector::<f64>::zeros(2 * d);
        for r in 0..d {
            let (p, v) = if r < 3 {
                (self.position, self.velocity)
            } else if r < 3 + k {
                (self.attitude, self.angular_velocity)
            } else {
                (self.link, self.link_rate)
            };
            q[r] = w(p);
            q[d + r] = w(v);
        }
        let m = lin.b.ncols();
        (
            DMatrix::from_diagonal(&q),
            DMatrix::identity(m, m) * w(self.input),
        )
    }
}

/// K_x and K_ẋ of δu = −K_x𝐱 − K_ẋ𝐱̇ for all vehicles.
#[derive(Clone, Debug, PartialEq)]
pub struct AssemblyGains {
    /// K_x ∈ ℝ^{3n×D}.
    pub kx: DMatrix<f64>,
    /// K_ẋ ∈ ℝ^{3n×D}.
    pub kxdot: DMatrix<f64>,
}

/// An LQR design with what it was designed from.
#[derive(Clone, Debug)]
pub struct AssemblyDesign {
    /// The gains.
    pub gains: AssemblyGains,
    /// Q, R used.
    pub q: DMatrix<f64>,
    /// R.
    pub r: DMatrix<f64>,
    /// The Riccati solution P and the closed loop.
    pub lqr: Lqr,
}

impl AssemblyGains {
    /// LQR on the linearised model with Bryson scales. Fails with the PBH report when
    /// (A, B_u) is not stabilisable (e.g. a rod built with all three η₀ components).
    pub fn lqr(
        lin: &AssemblyLinearization,
        scales: &AssemblyLqrScales,
    ) -> Result<AssemblyDesign, DesignError> {
        // Stabilisability first, by PBH: a marginal uncontrollable mode (the rod's spin)
        // can slip through the Riccati solver's Hurwitz check, whose eigenvalues of a
        // Jordan block at 0 are only determined to ~√ε. The second-order test certifies
        // most modes by a half-size SVD (the full test was two thirds of the box's
        // design); its margins are exact wherever the checks below and in
        // `lqr_with_pbh` (at most STABILISABILITY_TOLERANCE) read them.
        let (a, bu) = lin.state_space();
        let (q, r) = scales.matrices(lin);
        // The PBH test and the Riccati equation are independent: both at once, on two
        // threads (the Riccati solve is most of the design and mostly serial); every
        // verdict of the test still comes first, and the solution is used only after.
        let (pbh, riccati) = rayon::join(
            || pbh_test_second_order(&a, &bu, 1e-10, STABILISABILITY_TOLERANCE),
            || care(&a, &bu, &q, &r, RiccatiOptions::default()),
        );
        let pbh = pbh?;
        let marginal: Vec<String> = modes_of(lin, &a, &bu, &pbh)
            .iter()
            .filter(|m| m.lambda.re > -1e-6)
            .map(|m| {
                format!(
                    "λ = {:.2e}{:+.2e}i along {}",
                    m.lambda.re, m.lambda.im, m.coordinate
                )
            })
            .collect();
        if !marginal.is_empty() {
            return Err(DesignError::NotStabilizable(format!(
                "uncontrollable modes that are not stable: {}",
                marginal.join("; ")
            )));
        }
        // The PBH test above serves the LQR's own stabilisability check too.
        let design = lqr_with_pbh(&a, &bu, &q, &r, &pbh, || riccati)?;
        let d = lin.dim();
        let m = bu.ncols();
        let gains = Self {
            kx: design.k.view((0, 0), (m, d)).clone_owned(),
            kxdot: design.k.view((0, d), (m, d)).clone_owned(),
        };
        Ok(AssemblyDesign {
            gains,
            q,
            r,
            lqr: design,
        })
    }

    /// 𝔸 for these gains.
    pub fn closed_loop(&self, lin: &AssemblyLinearization) -> DMatrix<f64> {
        lin.closed_loop(&self.kx, &self.kxdot)
    }

    /// [K_x K_ẋ] ∈ ℝ^{3n×2D}.
    pub fn stacked(&self) -> DMatrix<f64> {
        let (m, d) = self.kx.shape();
        let mut k = DMatrix::<f64>::zeros(m, 2 * d);
        k.view_mut((0, 0), (m, d)).copy_from(&self.kx);
        k.view_mut((0, d), (m, d)).copy_from(&self.kxdot);
        k
    }
}

/// The PBH test of the open loop (A, B_u), relative tolerance 1e-10.
pub fn controllability(lin: &AssemblyLinearization) -> Result<Controllability, DesignError> {
    let (a, bu) = lin.state_space();
    pbh_test(&a, &bu, 1e-10)
}

/// An uncontrollable mode of (A, B_u): an eigenvalue λ and a left null vector w of
/// [A − λI, B_u] (wᵀA = λwᵀ, wᵀB_u = 0: the combination of states no input can move).
#[derive(Clone, Debug, PartialEq)]
pub struct UncontrollableMode {
    /// λ (the mean of a cluster of numerically repeated eigenvalues).
    pub lambda: Complex<f64>,
    /// |w_k|, normalised to ‖w‖ = 1, over z₁ = (𝐱, 𝐱̇).
    pub weights: DVector<f64>,
    /// The name of the coordinate with the largest weight.
    pub coordinate: String,
}

/// The name of coordinate k of z₁ = (𝐱, 𝐱̇): `δx0[c]`, `eta0[c]` (component c of the
/// retained basis of η₀), `q[i][j][c]` (Cᵀξ_ij, vehicle and link from 0), and the same
/// with `d/dt` for the rates.
pub fn coordinate_name(lin: &AssemblyLinearization, k: usize) -> String {
    let d = lin.dim();
    let (rate, k) = if k >= d { ("d/dt ", k - d) } else { ("", k) };
    let ke = lin.eta_dim();
    if k < 3 {
        return format!("{rate}δx0[{k}]");
    }
    if k < 3 + ke {
        return format!("{rate}eta0[{}]", k - 3);
    }
    for (i, n) in lin.links.iter().enumerate() {
        for j in 0..*n {
            let r = lin.link_index(i, j);
            if k == r || k == r + 1 {
                return format!("{rate}q[{i}][{j}][{}]", k - r);
            }
        }
    }
    format!("{rate}?{k}")
}

/// The uncontrollable modes by PBH (relative tolerance `rel_tol`): eigenvalues whose
/// margin is at or below it are clustered (numerically repeated eigenvalues of a Jordan
/// block spread by ~√ε), and for each cluster the left singular vectors of [A − λI, B_u]
/// with singular value ≤ rel_tol‖[A, B_u]‖_F are returned.
pub fn uncontrollable_modes(
    lin: &AssemblyLinearization,
    rel_tol: f64,
) -> Result<Vec<UncontrollableMode>, DesignError> {
    let (a, bu) = lin.state_space();
    let pbh = pbh_test(&a, &bu, rel_tol)?;
    Ok(modes_of(lin, &a, &bu, &pbh))
}

/// [`uncontrollable_modes`] from the PBH test `pbh` of (A, B_u) = `lin.state_space()`, at
/// its tolerance.
fn modes_of(
    lin: &AssemblyLinearization,
    a: &DMatrix<f64>,
    bu: &DMatrix<f64>,
    pbh: &Controllability,
) -> Vec<UncontrollableMode> {
    let rel_tol = pbh.tolerance;
    let mut clusters: Vec<Vec<Complex<f64>>> = Vec::new();
    for l in pbh.uncontrollable() {
        match clusters
            .iter_mut()
            .find(|c| (c[0] - l).norm() < 1e-4 * (1.0 + l.norm()))
        {
            Some(c) => c.push(l),
            None => clusters.push(vec![l]),
        }
    }
    let n = a.nrows();
    let scale = (a.norm_squared() + bu.norm_squared()).sqrt();
    let mut out = Vec::new();
    for c in clusters {
        let lambda = c.iter().sum::<Complex<f64>>() / c.len() as f64;
        let svd = pbh_matrix(a, bu, lambda).svd(true, false);
        let u = svd.u.expect("requested");
        for (k, s) in svd.singular_values.iter().enumerate() {
            if *s <= rel_tol * scale {
                let w = DVector::from_iterator(n, u.column(k).iter().map(|v| v.norm()));
                let (imax, _) =
                    w.iter()
                        .enumerate()
                        .fold((0, 0.0), |b, (i, v)| if *v > b.1 { (i, *v) } else { b });
                out.push(UncontrollableMode {
                    lambda,
                    coordinate: coordinate_name(lin, imax),
                    weights: w,
                });
            }
        }
    }
    out
}

/// The eigenvalues of the linearised closed loop 𝔸, sorted by decreasing real part
/// (slowest first); an error naming the rightmost one unless all lie in the open left
/// half plane. The library form of `slung check-gains`.
pub fn closed_loop_eigenvalues(
    lin: &AssemblyLinearization,
    gains: &AssemblyGains,
) -> Result<Vec<Complex<f64>>, String> {
    let d = lin.dim();
    let m = lin.b.ncols();
    if gains.kx.shape() != (m, d) || gains.kxdot.shape() != (m, d) {
        return Err(format!(
            "gains are {:?} and {:?}; this model needs {m}×{d}",
            gains.kx.shape(),
            gains.kxdot.shape()
        ));
    }
    let mut ev = eigenvalues(&gains.closed_loop(lin)).map_err(|e| e.to_string())?;
    ev.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
    match ev.first() {
        Some(l) if l.re.is_finite() && l.re < 0.0 => Ok(ev),
        Some(l) => Err(format!(
            "the linearised closed loop is not Hurwitz: eigenvalue {:.6} {:+.6}i",
            l.re, l.im
        )),
        None => Err("empty model".into()),
    }
}

/// The saturated integral term of the Ch. 4 controller, generalising Ch. 3's eqs. `A`,
/// `exterm` to n vehicles: one integrator eᵤ,ᵢ ∈ ℝ³ per vehicle,
///
/// ėᵤ = L z₁, L = R⁻¹B_uᵀP (P from 𝔸ᵀP + P𝔸 = −Q_L), Aᵢ ∋ −k_z sat_σ(eᵤ,ᵢ).
///
/// Ch. 3 integrates (P𝔹)ᵀz₁ ∈ ℝ^D and feeds back K_z sat with K_z = [k_zI₃, 0]; only the
/// three δx rows act. Here the same rows are taken in input space: B_uᵀP = 𝐁ᵀ(P𝔹)ᵀ-rows,
/// which for one vehicle (𝐁 = [I₃; 0]) are exactly Ch. 3's. The cross term of the proof,
/// 2z₁ᵀPB_u(Δ − k_z sat(eᵤ)), is then cancelled by the potential ∫2r(k_z sat(μ) − Δ)·dμ,
/// a gradient because sat acts per component with a scalar gain — for any n; a matched
/// constant force Δᵢ on each vehicle is removed at eᵤ = Δ/k_z if ‖Δ‖_∞ < k_zσ. R⁻¹ (a
/// scalar for R = rI) only puts eᵤ in N s. With P the LQR Riccati solution (which solves
/// the Lyapunov equation of 𝔸 with Q_L = Q + KᵀRK), L = [K_x K_ẋ]: eᵤ integrates the PD
/// term's own output.
#[derive(Clone, Debug, PartialEq)]
pub struct AssemblyIntegral {
    /// k_z, 1/s.
    pub k_z: f64,
    /// σ of sat_σ, N s.
    pub sigma: f64,
    /// L ∈ ℝ^{3n×2D}.
    pub l: DMatrix<f64>,
    /// Clamp eᵤ itself to [−σ, σ] (anti-windup, as Ch. 3's default).
    pub anti_windup: bool,
}

impl AssemblyIntegral {
    /// The integral term from an LQR design: P its Riccati solution, L = R⁻¹B_uᵀP = K.
    pub fn from_lqr(
        lin: &AssemblyLinearization,
        design: &AssemblyDesign,
        k_z: f64,
        sigma: f64,
    ) -> Result<Self, DesignError> {
        let (_, bu) = lin.state_space();
        let r_inv = design
            .r
            .clone()
            .try_inverse()
            .ok_or_else(|| DesignError::Singular("R".into()))?;
        Self::design(lin, &design.gains, &design.lqr.p, &r_inv, &bu, k_z, sigma)
    }

    fn design(
        lin: &AssemblyLinearization,
        gains: &AssemblyGains,
        p: &DMatrix<f64>,
        r_inv: &DMatrix<f64>,
        bu: &DMatrix<f64>,
        k_z: f64,
        sigma: f64,
    ) -> Result<Self, DesignError> {
        let a = gains.closed_loop(lin);
        if !is_hurwitz(&a) {
            return Err(DesignError::NotStabilizable(format!(
                "the closed loop is not Hurwitz (max Re λ = {:.4})",
                spectral_abscissa(&a)
            )));
        }
        if !(k_z > 0.0 && sigma > 0.0) {
            return Err(DesignError::Dimension("k_z and σ must be positive".into()));
        }
        Ok(Self {
            k_z,
            sigma,
            l: r_inv * bu.transpose() * p,
            anti_windup: true,
        })
    }

    /// The linearised loop with the unsaturated integral, thrust along Aᵢ exactly:
    /// ż₁ = 𝔸z₁ − B_u k_z eᵤ, ėᵤ = L z₁.
    pub fn augmented_loop(
        &self,
        lin: &AssemblyLinearization,
        gains: &AssemblyGains,
    ) -> DMatrix<f64> {
        let a = gains.closed_loop(lin);
        let (_, bu) = lin.state_space();
        let n = a.nrows();
        let m = bu.ncols();
        let mut out = DMatrix::<f64>::zeros(n + m, n + m);
        out.view_mut((0, 0), (n, n)).copy_from(&a);
        out.view_mut((0, n), (n, m)).copy_from(&(-&bu * self.k_z));
        out.view_mut((n, 0), (m, n)).copy_from(&self.l);
        out
    }

    /// The slowest decay rate −max Re λ of [`augmented_loop`](Self::augmented_loop),
    /// ignoring the exact zero eigenvalues of integrator directions in the null space
    /// of 𝐁 (internal vertical forces of n ≥ 4 vehicles, which move nothing in the
    /// linear model and are never excited because ėᵤ ∈ range 𝐁ᵀ): those are projected
    /// out before the eigenvalues are taken.
    pub fn decay_rate(&self, lin: &AssemblyLinearization, gains: &AssemblyGains) -> f64 {
        let full = self.augmented_loop(lin, gains);
        let n = full.nrows() - lin.b.ncols();
        let svd = lin.b.clone().svd(false, true);
        let vt = svd.v_t.expect("requested");
        let smax = svd.singular_values.max();
        let rows: Vec<usize> = (0..svd.singular_values.len())
            .filter(|&k| svd.singular_values[k] > 1e-10 * smax)
            .collect();
        // Basis of range 𝐁ᵀ in input space.
        let mut basis = DMatrix::<f64>::zeros(lin.b.ncols(), rows.len());
        for (c, &k) in rows.iter().enumerate() {
            basis.set_column(c, &vt.row(k).transpose());
        }
        let k = basis.ncols();
        let mut t = DMatrix::<f64>::zeros(n + lin.b.ncols(), n + k);
        t.view_mut((0, 0), (n, n))
            .copy_from(&DMatrix::identity(n, n));
        t.view_mut((n, n), (lin.b.ncols(), k)).copy_from(&basis);
        let reduced = t.transpose() * full * &t;
        -spectral_abscissa(&reduced)
    }

    /// The knee of the decay rate in k_z: the smallest k_z in [10⁻², 10²] whose
    /// [`decay_rate`](Self::decay_rate) reaches 90 % of the largest on that range (grid
    /// 10^{k/10}, then bisection in log k_z). The rate saturates as k_z grows — it is
    /// bounded by the PD loop's own slow modes — while the integral's fast modes lose
    /// damping (rod of the tests: rate 0.22 s⁻¹ at k_z = 1, 0.59 at the knee k_z = 6.0,
    /// 0.65 at 30, 0.62 at 100, where max |Im λ/Re λ| has grown from 4.5 to 23), so the
    /// maximiser would buy the last few per cent of rate with lightly damped modes.
    ///
    /// An error when a k_z of the grid gives no computable rate (the eigenvalues of the
    /// augmented loop did not converge: seen on the 104-state loop of the four-vehicle,
    /// five-link box, where nalgebra's Schur iteration does not converge even balanced).
    pub fn best_gain(
        &self,
        lin: &AssemblyLinearization,
        gains: &AssemblyGains,
    ) -> Result<f64, String> {
        let rate = |lk: f64| {
            let mut s = self.clone();
            s.k_z = 10f64.powf(lk);
            s.decay_rate(lin, gains)
        };
        let grid: Vec<(f64, f64)> = (-20..=20)
            .map(|k| {
                let lk = k as f64 / 10.0;
                (lk, rate(lk))
            })
            .collect();
        // A knee read off a grid with holes is no knee: the maximum may sit in a hole. (On
        // the box, whether one of the 41 converges depends on the last bits of the gains:
        // none did, then k_z = 10^1.3 alone did after the Riccati solve's stopping rule
        // changed P by 5e-12.)
        let computed = grid.iter().filter(|g| g.1.is_finite()).count();
        if computed < grid.len() {
            return Err(format!(
                "the decay rate of the linearised loop with the integral ({} states) could \
                 be computed for {computed} of the {} values of k_z in [10⁻², 10²] (the \
                 eigenvalues of the others did not converge), so its knee is unknown; give k_z",
                lin.b.nrows() * 2 + lin.b.ncols(),
                grid.len()
            ));
        }
        let top = grid.iter().map(|g| g.1).fold(f64::NEG_INFINITY, f64::max);
        let target = 0.9 * top;
        let Some(k) = grid.iter().position(|g| g.1 >= target) else {
            return Err("the decay rate's maximum is not on its grid".into());
        };
        if k == 0 {
            return Ok(10f64.powf(grid[0].0));
        }
        let (mut lo, mut hi) = (grid[k - 1].0, grid[k].0);
        for _ in 0..30 {
            let mid = 0.5 * (lo + hi);
            if rate(mid) >= target {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Ok(10f64.powf(hi))
    }
}
