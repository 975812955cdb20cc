//! An independent second derivation of the Ch. 3 vehicle, written here from Newton's
//! laws in Cartesian coordinates, agrees with the analytic plant (the coordinate-free
//! equations of Prop. 3.1 on SO(3) × ℝ³ × (S²)ⁿ) to ≤ 1e-9 m in every point-mass position
//! over 1 s of a 3-D swing with non-zero initial link rates, both at h = 1e-4 s.
//!
//! # The Cartesian model (derived here, not taken from the plant)
//!
//! Point masses P₀ = x (the quadrotor, mass m₀ = m) and P₁ … Pₙ (mass mᵢ), rods
//! dᵢ = Pᵢ − Pᵢ₋₁ held at length lᵢ by the holonomic constraints
//! φᵢ = ½(‖dᵢ‖² − lᵢ²) = 0. Optionally each link carries a rotational inertia jᵢ about
//! its point mass, perpendicular to the rod, without spin: its kinetic energy is
//! ½jᵢ‖q̇ᵢ‖², and on the constraint set qᵢ = dᵢ/lᵢ, so it is ½(jᵢ/lᵢ²)‖ḋᵢ‖². The whole
//! kinetic energy is then ½ Σ K_ab Ṗ_a·Ṗ_b with the constant tridiagonal
//! K = diag(m₀ … mₙ) + Σᵢ (jᵢ/lᵢ²)(eᵢ − eᵢ₋₁)(eᵢ − eᵢ₋₁)ᵀ (K = diag(m) when jᵢ = 0).
//! Lagrange's equations with multipliers λᵢ:
//!
//!   Σ_b K_ab P̈_b = m_a g e₃ + δ_a0 (−f R e₃ + Δ_x) + Σᵢ λᵢ ∂φᵢ/∂P_a,
//!   ∂φᵢ/∂Pᵢ = dᵢ, ∂φᵢ/∂Pᵢ₋₁ = −dᵢ.
//!
//! With jᵢ = 0 this is Newton's second law for each mass with the rod tension −λᵢ along
//! the rod; with jᵢ > 0 the inertial coupling through K gives the joint force a
//! transverse part. Differentiating each constraint twice, dᵢ·(P̈ᵢ − P̈ᵢ₋₁) + ‖ḋᵢ‖² = 0,
//! and substituting P̈ = K⁻¹(F + Gᵀλ) gives the n×n system (tridiagonal when jᵢ = 0)
//!
//!   A λ = −‖ḋ‖² − G K⁻¹F,  A_ik = (dᵢ·d_k)(K⁻¹ᵢₖ − K⁻¹ᵢ,ₖ₋₁ − K⁻¹ᵢ₋₁,ₖ + K⁻¹ᵢ₋₁,ₖ₋₁).
//!
//! The attitude: a unit quaternion with q̇ = ½ q ⊗ (0, Ω), R(q) body → inertial, and
//! J Ω̇ + Ω × JΩ = M. Everything is integrated together with the classical RK4; the
//! quaternion is renormalised after each step; the rod constraints are not projected
//! (their drift is measured and reported instead: it stays at round-off).

use nalgebra::{DMatrix, DVector, Matrix3, Vector4};
use slung_analytic::{AnalyticOptions, AnalyticPlant, Solver};
use slung_geometry::{exp_so3, project_tangent, Vec3};
use slung_models::VehicleModel;
use slung_plant::{Disturbance, Input, LinkState, Plant, RigidBodyState, State};

const G: f64 = 9.81;

/// The Cartesian point-mass model. State layout: P₀…Pₙ, V₀…Vₙ, quaternion (w, x, y, z), Ω.
struct Cartesian {
    n: usize,
    /// m₀ … mₙ.
    mass: Vec<f64>,
    /// K⁻¹, (n+1)×(n+1).
    k_inv: DMatrix<f64>,
    j: Matrix3<f64>,
    j_inv: Matrix3<f64>,
}

impl Cartesian {
    fn new(m0: f64, j: Matrix3<f64>, links: &[(f64, f64, f64)]) -> Self {
        let n = links.len();
        let mut mass = vec![m0];
        mass.extend(links.iter().map(|l| l.0));
        let mut k = DMatrix::<f64>::from_diagonal(&DVector::from_vec(mass.clone()));
        for (i, &(_, len, inertia)) in links.iter().enumerate() {
            // Link i+1 joins points i and i+1.
            let c = inertia / (len * len);
            let (a, b) = (i, i + 1);
            k[(a, a)] += c;
            k[(b, b)] += c;
            k[(a, b)] -= c;
            k[(b, a)] -= c;
        }
        let k_inv = k.cholesky().expect("K is SPD").inverse();
        Self {
            n,
            mass,
            k_inv,
            j,
            j_inv: j.try_inverse().unwrap(),
        }
    }

    fn dim(&self) -> usize {
        6 * (self.n + 1) + 7
    }

    fn p(y: &[f64], a: usize) -> Vec3 {
        Vec3::new(y[3 * a], y[3 * a + 1], y[3 * a + 2])
    }

    fn vel(&self, y: &[f64], a: usize) -> Vec3 {
        Self::p(y, self.n + 1 + a)
    }

    fn quat_offset(&self) -> usize {
        6 * (self.n + 1)
    }

    fn quat(&self, y: &[f64]) -> Vector4<f64> {
        let o = self.quat_offset();
        Vector4::new(y[o], y[o + 1], y[o + 2], y[o + 3])
    }

    fn omega(&self, y: &[f64]) -> Vec3 {
        let o = self.quat_offset() + 4;
        Vec3::new(y[o], y[o + 1], y[o + 2])
    }

    /// R(q) = (w² − v·v) I + 2 v vᵀ + 2 w v̂ of the normalised quaternion (body → inertial).
    fn rotation(q: &Vector4<f64>) -> Matrix3<f64> {
        let q = q / q.norm();
        let (w, v) = (q[0], Vec3::new(q[1], q[2], q[3]));
        let vhat = Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0);
        Matrix3::identity() * (w * w - v.dot(&v)) + v * v.transpose() * 2.0 + vhat * (2.0 * w)
    }

    /// ẏ at y.
    fn rate(&self, y: &[f64], input: &Input, delta_x: &Vec3, delta_r: &Vec3) -> Vec<f64> {
        let n = self.n;
        let e3 = Vec3::z();
        let quat = self.quat(y);
        let r = Self::rotation(&quat);
        let omega = self.omega(y);

        // Applied forces F_a.
        let mut force: Vec<Vec3> = self.mass.iter().map(|m| e3 * (m * G)).collect();
        force[0] += -r * e3 * input.f + delta_x;
        // Unconstrained accelerations a⁰ = K⁻¹F.
        let acc0: Vec<Vec3> = (0..=n)
            .map(|a| (0..=n).map(|b| force[b] * self.k_inv[(a, b)]).sum())
            .collect();
        // Rods: dᵢ, ḋᵢ for links i = 1…n (stored at i−1).
        let d: Vec<Vec3> = (1..=n).map(|i| Self::p(y, i) - Self::p(y, i - 1)).collect();
        let dd: Vec<Vec3> = (1..=n)
            .map(|i| self.vel(y, i) - self.vel(y, i - 1))
            .collect();
        let kinv = |a: usize, b: usize| self.k_inv[(a, b)];
        let mut a_mat = DMatrix::<f64>::zeros(n, n);
        let mut rhs = DVector::<f64>::zeros(n);
        for i in 1..=n {
            for k in 1..=n {
                let c = kinv(i, k) - kinv(i, k - 1) - kinv(i - 1, k) + kinv(i - 1, k - 1);
                a_mat[(i - 1, k - 1)] = d[i - 1].dot(&d[k - 1]) * c;
            }
            rhs[i - 1] = -dd[i - 1].norm_squared() - d[i - 1].dot(&(acc0[i] - acc0[i - 1]));
        }
        let lambda = a_mat.cholesky().expect("A is SPD").solve(&rhs);
        // P̈_a = a⁰_a + Σₖ λₖ (K⁻¹_{a,k} − K⁻¹_{a,k−1}) dₖ.
        let acc: Vec<Vec3> = (0..=n)
            .map(|a| {
                acc0[a]
                    + (1..=n)
                        .map(|k| d[k - 1] * (lambda[k - 1] * (kinv(a, k) - kinv(a, k - 1))))
                        .sum::<Vec3>()
            })
            .collect();

        let mut out = vec![0.0; self.dim()];
        for a in 0..=n {
            let v = self.vel(y, a);
            out[3 * a..3 * a + 3].copy_from_slice(v.as_slice());
            let o = 3 * (n + 1 + a);
            out[o..o + 3].copy_from_slice(acc[a].as_slice());
        }
        // q̇ = ½ q ⊗ (0, Ω) = ½ (−v·Ω, wΩ + v × Ω).
        let (w, v) = (quat[0], Vec3::new(quat[1], quat[2], quat[3]));
        let qv = (omega * w + v.cross(&omega)) * 0.5;
        let o = self.quat_offset();
        out[o] = -0.5 * v.dot(&omega);
        out[o + 1..o + 4].copy_from_slice(qv.as_slice());
        // J Ω̇ = M + Δ_R − Ω × JΩ.
        let wd = self.j_inv * (input.moment + delta_r - omega.cross(&(self.j * omega)));
        out[o + 4..o + 7].copy_from_slice(wd.as_slice());
        out
    }

    /// One classical RK4 step of size h, then the quaternion renormalised.
    fn step(&self, y: &mut [f64], input: &Input, h: f64) {
        let (dx, dr) = (Vec3::zeros(), Vec3::zeros());
        let add = |a: &[f64], k: &[f64], s: f64| -> Vec<f64> {
            a.iter().zip(k).map(|(a, k)| a + s * k).collect()
        };
        let k1 = self.rate(y, input, &dx, &dr);
        let k2 = self.rate(&add(y, &k1, 0.5 * h), input, &dx, &dr);
        let k3 = self.rate(&add(y, &k2, 0.5 * h), input, &dx, &dr);
        let k4 = self.rate(&add(y, &k3, h), input, &dx, &dr);
        for i in 0..y.len() {
            y[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        let o = self.quat_offset();
        let norm = self.quat(y).norm();
        for c in &mut y[o..o + 4] {
            *c /= norm;
        }
    }

    /// P₀ … Pₙ.
    fn positions(&self, y: &[f64]) -> Vec<Vec3> {
        (0..=self.n).map(|a| Self::p(y, a)).collect()
    }
}

/// The Ch. 3 vehicle (§3.5), 0.5 kg and five 0.1 kg / 0.1 m links, each with inertia `j`.
fn ch3_vehicle(j: f64) -> VehicleModel {
    let mut m = VehicleModel::quadrotor(
        "quadrotor",
        0.5,
        Matrix3::from_diagonal(&Vec3::new(0.557e-2, 0.557e-2, 1.05e-2)),
    )
    .with_cable(&[(0.1, 0.1); 5]);
    for l in &mut m.cable {
        l.inertia = j;
    }
    m
}

/// Rotation vector of the initial attitude.
const ATTITUDE: [f64; 3] = [0.15, -0.25, 0.4];

/// A 3-D swing: the bent cable of scenarios/ch3-open-loop-swing.toml with rates ×3, a
/// tilted, turning, moving vehicle.
fn swing_state(model: &VehicleModel) -> State {
    let dirs = [
        Vec3::new(0.0, 0.6, 0.8),
        Vec3::new(0.6, 0.0, 0.8),
        Vec3::new(0.36, 0.48, 0.8),
        Vec3::new(-0.48, 0.36, 0.8),
        Vec3::new(0.0, -0.6, 0.8),
    ];
    let rates = [
        Vec3::new(1.0, 0.8, -0.6),
        Vec3::new(0.8, -1.5, -0.6),
        Vec3::new(0.8, -0.6, 0.0),
        Vec3::new(0.6, 0.8, 0.0),
        Vec3::new(0.5, 0.8, 0.6),
    ];
    let mut s = State::hanging(model, Vec3::zeros());
    s.body = RigidBodyState {
        x: Vec3::new(0.2, -0.1, 0.3),
        v: Vec3::new(0.3, -0.4, 0.2),
        r: exp_so3(&Vec3::from(ATTITUDE)),
        omega: Vec3::new(0.8, -0.6, 1.2),
    };
    for (l, (d, w)) in s.links.iter_mut().zip(dirs.iter().zip(&rates)) {
        let q = d.normalize();
        *l = LinkState {
            q,
            omega: project_tangent(&q, &(w * 3.0)),
        };
    }
    s
}

fn input(model: &VehicleModel) -> Input {
    Input {
        f: 1.05 * model.hover_thrust(),
        moment: Vec3::new(2e-3, -1e-3, 1e-3),
    }
}

/// The Cartesian initial value from the same numbers: positions and velocities summed
/// along the cable here, the quaternion from the rotation vector.
fn cartesian_initial(model: &VehicleModel, s: &State, cart: &Cartesian) -> Vec<f64> {
    let n = model.link_count();
    let mut y = vec![0.0; cart.dim()];
    let (mut p, mut v) = (s.body.x, s.body.v);
    y[0..3].copy_from_slice(p.as_slice());
    y[3 * (n + 1)..3 * (n + 1) + 3].copy_from_slice(v.as_slice());
    for (i, (l, c)) in s.links.iter().zip(&model.cable).enumerate() {
        p += l.q * c.length;
        v += l.omega.cross(&l.q) * c.length;
        let a = i + 1;
        y[3 * a..3 * a + 3].copy_from_slice(p.as_slice());
        let o = 3 * (n + 1 + a);
        y[o..o + 3].copy_from_slice(v.as_slice());
    }
    let a = Vec3::from(ATTITUDE);
    let half = 0.5 * a.norm();
    let axis = a.normalize() * half.sin();
    let o = cart.quat_offset();
    y[o..o + 4].copy_from_slice(&[half.cos(), axis.x, axis.y, axis.z]);
    y[o + 4..o + 7].copy_from_slice(s.body.omega.as_slice());
    y
}

struct Comparison {
    /// max over steps and point masses of ‖P_plant − P_cart‖, m.
    position_gap: f64,
    /// max ‖R_plant − R(q)‖_F.
    attitude_gap: f64,
    /// max |‖dᵢ‖ − lᵢ| of the Cartesian run (constraint drift), m.
    drift: f64,
    /// final positions of the Cartesian run.
    cart_final: Vec<Vec3>,
}

/// Plant at `h_plant` and the Cartesian model at `h_cart`, compared on the plant's grid
/// over 1 s (`h_cart` divides `h_plant`).
fn compare(j: f64, h_plant: f64, h_cart: f64) -> Comparison {
    let model = ch3_vehicle(j);
    let initial = swing_state(&model);
    let u = input(&model);
    let links: Vec<(f64, f64, f64)> = model
        .cable
        .iter()
        .map(|l| (l.mass, l.length, l.inertia))
        .collect();
    let cart = Cartesian::new(model.quadrotor.mass, model.quadrotor.inertia, &links);
    let mut y = cartesian_initial(&model, &initial, &cart);
    // Same starting point, same attitude convention.
    assert!((Cartesian::rotation(&cart.quat(&y)) - initial.body.r).norm() < 1e-15);

    let mut plant = AnalyticPlant::new(
        model.clone(),
        initial,
        Disturbance::none(),
        AnalyticOptions {
            substeps: 1,
            solver: Solver::Recursive,
        },
    )
    .unwrap();
    let steps = (1.0 / h_plant).round() as usize;
    let sub = (h_plant / h_cart).round() as usize;
    let mut out = Comparison {
        position_gap: 0.0,
        attitude_gap: 0.0,
        drift: 0.0,
        cart_final: vec![],
    };
    for _ in 0..steps {
        plant.step(&[u], h_plant).unwrap();
        for _ in 0..sub {
            cart.step(&mut y, &u, h_cart);
        }
        let s = plant.state_ref();
        let mut pts = vec![s.body.x];
        pts.extend(s.link_positions(&model));
        let cp = cart.positions(&y);
        for (a, b) in pts.iter().zip(&cp) {
            out.position_gap = out.position_gap.max((a - b).norm());
        }
        let rq = Cartesian::rotation(&cart.quat(&y));
        out.attitude_gap = out.attitude_gap.max((s.body.r - rq).norm());
        for (i, c) in model.cable.iter().enumerate() {
            out.drift = out.drift.max(((cp[i + 1] - cp[i]).norm() - c.length).abs());
        }
        out.cart_final = cp;
    }
    out
}

fn check(j: f64) -> Vec<Vec3> {
    // The requirement: both at 1e-4 s.
    let c = compare(j, 1e-4, 1e-4);
    // The Cartesian model's own error at 1e-4 s: RK4 in Cartesian coordinates follows the
    // circular motion of the masses less closely than RKMK4 on S², so the residual gap is
    // mostly the reference's. A 4× finer reference must close it further.
    let fine = compare(j, 1e-4, 2.5e-5);
    let self_gap = c
        .cart_final
        .iter()
        .zip(&fine.cart_final)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    // The plant at its usual 1 ms step, for scale.
    let coarse = compare(j, 1e-3, 1e-4);
    eprintln!(
        "j = {j:e} kg m²: plant vs Cartesian, both at 1e-4 s: max point-mass gap {:.3e} m, \
         max ‖R − R(q)‖ {:.3e}, rod drift {:.3e} m; Cartesian at 2.5e-5 s: gap {:.3e} m, \
         ‖R − R(q)‖ {:.3e}, rod drift {:.3e} m; Cartesian 1e-4 vs 2.5e-5 s at 1 s: \
         {self_gap:.3e} m; plant at 1e-3 s vs Cartesian at 1e-4 s: {:.3e} m",
        c.position_gap,
        c.attitude_gap,
        c.drift,
        fine.position_gap,
        fine.attitude_gap,
        fine.drift,
        coarse.position_gap
    );
    assert!(
        c.position_gap <= 1e-9,
        "plant and Cartesian model (both at 1e-4 s) differ by {:.3e} m",
        c.position_gap
    );
    assert!(
        fine.position_gap <= 1e-10,
        "plant at 1e-4 s and Cartesian model at 2.5e-5 s differ by {:.3e} m",
        fine.position_gap
    );
    assert!(
        fine.drift <= 1e-11,
        "rod constraint drift {:.3e} m",
        fine.drift
    );
    assert!(
        c.attitude_gap <= 1e-12,
        "attitudes differ by {:.3e}",
        c.attitude_gap
    );
    c.cart_final
}

#[test]
fn point_masses_match_an_independent_cartesian_newton_model_to_a_nanometre() {
    check(0.0);
}

#[test]
fn point_masses_match_the_cartesian_model_with_link_inertia() {
    // jᵢ = 2e-4 kg m², 20 % of mᵢlᵢ²: the transverse joint force matters.
    let with = check(2e-4);
    let without = compare(0.0, 1e-4, 1e-4).cart_final;
    let effect = with
        .iter()
        .zip(&without)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    eprintln!("effect of the link inertia on the point masses at 1 s: {effect:.3e} m");
    // The inertia changes the motion by far more than the agreement tolerance, so the
    // agreement above tests the inertia terms and not only the rest.
    assert!(
        effect > 1e-4,
        "link inertia moved the masses by only {effect:.3e} m"
    );
}
