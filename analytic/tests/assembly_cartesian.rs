//! An independent second derivation of the Ch. 4 assembly, written here in Cartesian
//! coordinates, agrees with the analytic plant (the coordinate-free equations on
//! SO(3) × ℝ³ × SO(3)ⁿ × (S²)^{Σnᵢ}).
//!
//! # The Cartesian model (derived here, not taken from the plant)
//!
//! Every point mass is an unconstrained coordinate: vehicle i at P_i0 (mass mᵢ) and the
//! link masses P_i1 … P_i,nᵢ (m_ij) — including the last one, which the thesis puts at the
//! attachment point; here it is a free point held there by a constraint. The payload is a
//! rigid body (x₀, R₀ as a unit quaternion, Ω₀ body frame) obeying Newton–Euler. Holonomic
//! constraints with Lagrange multipliers:
//!
//! * rods  φ_ik = ½(‖P_ik − P_i,k−1‖² − l_ik²) = 0, k = 1…nᵢ;
//! * attachments  c_i = P_i,nᵢ − x₀ − R₀ρᵢ = 0 (three each).
//!
//! A link inertia j_ik about the point mass, perpendicular to the rod, without spin, has
//! kinetic energy ½ j‖q̇‖² = ½ (j/l²)‖Ṗ_ik − Ṗ_i,k−1‖² on the constraint set, so the
//! point-mass "mass matrix" K gets the constant couplings ±j/l² (K = diag(m) for j = 0).
//! With the generalised velocities (Ṗ, ẋ₀, Ω₀) and G the constraint Jacobian,
//!
//!   [K 0 0; 0 m₀I 0; 0 0 J₀] a = F + Gᵀλ,   G a = γ,
//!
//! F = gravity on every mass, −fᵢRᵢe₃ on each vehicle, −Ω₀ × J₀Ω₀ on the payload;
//! γ = −‖Ḋ_ik‖² for the rods and R₀Ω̂₀²ρᵢ for the attachments (second derivatives of the
//! constraints: D·D̈ + ‖Ḋ‖² = 0, P̈ − ẍ₀ + R₀ρ̂Ω̇₀ − R₀Ω̂₀²ρ = 0). The KKT system is solved by
//! LU. The vehicles' attitudes are quaternions with Jᵢ Ω̇ᵢ + Ωᵢ × JᵢΩᵢ = Mᵢ. Everything is
//! integrated with the classical RK4 in ℝ^N, quaternions renormalised after each step,
//! constraints not projected (their drift is reported).
//!
//! # What is compared, and the tolerance
//!
//! The two models are integrated by different methods, each with an O(h⁴) error, so their
//! gap is e(h) = d + C h⁴, d the model difference. Over 1 s of a 3-D swing of an
//! asymmetric three-vehicle assembly (cables of 1, 3 and 4 links) the measured maximum
//! point-position gap at h = 2, 1, 0.5, 0.25, 0.125, 0.0625 ms is 2.5e-3, 1.8e-4, 1.1e-5,
//! 7.2e-7, 4.5e-8, 2.8e-9 m: observed orders 3.84, 3.95, 3.99, 4.00, 4.00. A model
//! difference would flatten the last orders as e(h) approached d; it does not, and the
//! Richardson estimate (16 e(h/2) − e(h))/15 is ~1e-12 m. The gap is the Cartesian
//! model's own RK4 error (its rod-length drift is of the same size, 1e-9 m at 0.0625 ms).
//! Asserted: every observed order ≥ 3.5; the finest gap < 5e-9 m (measured 2.8e-9, i.e.
//! C ≈ 1.8e8 m/s⁴); the extrapolated difference below a tenth of the finest gap. The
//! same with link inertia j = 1e-5 kg m² (the plant's structured solve, joint-force cables): 2.5e-9 m, orders 4.00.

mod assembly_common;

use assembly_common::*;
use nalgebra::{DMatrix, DVector, Matrix3, Quaternion, Rotation3, UnitQuaternion};
use slung_analytic::assembly::{AssemblyAnalyticPlant, AssemblyOptions};
use slung_geometry::{hat, Vec3};
use slung_models::{PayloadAssembly, GRAVITY};
use slung_plant::{AssemblyDisturbance, AssemblyState, Input, Plant};

/// The Cartesian model. State: points (positions, then velocities), payload x₀, v₀,
/// quaternion, Ω₀, then per vehicle quaternion and Ωᵢ.
struct Cartesian {
    model: PayloadAssembly,
    /// First point index of each carrier (its vehicle); the cable's points follow.
    first: Vec<usize>,
    points: usize,
    k: DMatrix<f64>,
    mass: Vec<f64>,
}

fn quat_of(r: &Matrix3<f64>) -> Quaternion<f64> {
    *UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r)).quaternion()
}

fn rot_of(q: &Quaternion<f64>) -> Matrix3<f64> {
    UnitQuaternion::from_quaternion(*q)
        .to_rotation_matrix()
        .into_inner()
}

impl Cartesian {
    fn new(model: &PayloadAssembly) -> Self {
        let mut first = vec![];
        let mut mass = vec![];
        for c in &model.carriers {
            first.push(mass.len());
            mass.push(c.quadrotor.mass);
            mass.extend(c.cable.iter().map(|l| l.mass));
        }
        let points = mass.len();
        let mut k = DMatrix::<f64>::zeros(3 * points, 3 * points);
        for (a, m) in mass.iter().enumerate() {
            for d in 0..3 {
                k[(3 * a + d, 3 * a + d)] = *m;
            }
        }
        for (i, c) in model.carriers.iter().enumerate() {
            for (j, l) in c.cable.iter().enumerate() {
                let cst = l.inertia / (l.length * l.length);
                let (a, b) = (first[i] + j, first[i] + j + 1);
                for d in 0..3 {
                    k[(3 * a + d, 3 * a + d)] += cst;
                    k[(3 * b + d, 3 * b + d)] += cst;
                    k[(3 * a + d, 3 * b + d)] -= cst;
                    k[(3 * b + d, 3 * a + d)] -= cst;
                }
            }
        }
        Self {
            model: model.clone(),
            first,
            points,
            k,
            mass,
        }
    }

    fn dim(&self) -> usize {
        6 * self.points + 13 + 7 * self.model.carriers.len()
    }

    fn v3(y: &[f64], o: usize) -> Vec3 {
        Vec3::new(y[o], y[o + 1], y[o + 2])
    }
    fn q4(y: &[f64], o: usize) -> Quaternion<f64> {
        Quaternion::new(y[o], y[o + 1], y[o + 2], y[o + 3])
    }
    fn pos(&self, y: &[f64], a: usize) -> Vec3 {
        Self::v3(y, 3 * a)
    }
    fn vel(&self, y: &[f64], a: usize) -> Vec3 {
        Self::v3(y, 3 * (self.points + a))
    }
    fn pay(&self) -> usize {
        6 * self.points
    }
    fn veh(&self, i: usize) -> usize {
        6 * self.points + 13 + 7 * i
    }

    fn encode(&self, s: &AssemblyState) -> Vec<f64> {
        let mut y = vec![0.0; self.dim()];
        let put = |y: &mut Vec<f64>, o: usize, v: &[f64]| y[o..o + v.len()].copy_from_slice(v);
        for i in 0..self.model.carriers.len() {
            let veh = s.vehicle_point(&self.model, i);
            let a = self.first[i];
            put(&mut y, 3 * a, veh.x.as_slice());
            put(&mut y, 3 * (self.points + a), veh.v.as_slice());
            for (j, p) in s.link_points(&self.model, i).iter().enumerate() {
                put(&mut y, 3 * (a + 1 + j), p.x.as_slice());
                put(&mut y, 3 * (self.points + a + 1 + j), p.v.as_slice());
            }
            let q = quat_of(&s.carriers[i].r);
            let o = self.veh(i);
            put(&mut y, o, &[q.w, q.i, q.j, q.k]);
            put(&mut y, o + 4, s.carriers[i].omega.as_slice());
        }
        let o = self.pay();
        put(&mut y, o, s.payload.x.as_slice());
        put(&mut y, o + 3, s.payload.v.as_slice());
        let q = quat_of(&s.payload.r);
        put(&mut y, o + 6, &[q.w, q.i, q.j, q.k]);
        put(&mut y, o + 10, s.payload.omega.as_slice());
        y
    }

    fn rate(&self, y: &[f64], inputs: &[Input]) -> Vec<f64> {
        let np = self.points;
        let e3 = Vec3::z();
        let o = self.pay();
        let v0 = Self::v3(y, o + 3);
        let q0 = Self::q4(y, o + 6);
        let r0 = rot_of(&q0);
        let w0 = Self::v3(y, o + 10);
        let j0 = self.model.payload.inertia;
        let m0 = self.model.payload.mass;

        let nv = 3 * np + 6;
        let rods: usize = self.model.link_count();
        let nc = rods + 3 * self.model.carriers.len();
        let mut kkt = DMatrix::<f64>::zeros(nv + nc, nv + nc);
        let mut rhs = DVector::<f64>::zeros(nv + nc);
        kkt.view_mut((0, 0), (3 * np, 3 * np)).copy_from(&self.k);
        for d in 0..3 {
            kkt[(3 * np + d, 3 * np + d)] = m0;
        }
        kkt.view_mut((3 * np + 3, 3 * np + 3), (3, 3))
            .copy_from(&j0);
        for (a, m) in self.mass.iter().enumerate() {
            rhs.rows_mut(3 * a, 3).copy_from(&(e3 * (m * GRAVITY)));
        }
        rhs.rows_mut(3 * np, 3).copy_from(&(e3 * (m0 * GRAVITY)));
        rhs.rows_mut(3 * np + 3, 3)
            .copy_from(&(-w0.cross(&(j0 * w0))));
        let mut row = nv;
        for (i, c) in self.model.carriers.iter().enumerate() {
            let a0 = self.first[i];
            let rv = rot_of(&Self::q4(y, self.veh(i)));
            let f = -rv * e3 * inputs[i].f;
            let cur: Vec3 = rhs.fixed_rows::<3>(3 * a0).into();
            rhs.rows_mut(3 * a0, 3).copy_from(&(cur + f));
            // Rods.
            for k in 1..=c.cable.len() {
                let (a, b) = (a0 + k, a0 + k - 1);
                let d = self.pos(y, a) - self.pos(y, b);
                let dd = self.vel(y, a) - self.vel(y, b);
                for e in 0..3 {
                    kkt[(row, 3 * a + e)] = d[e];
                    kkt[(row, 3 * b + e)] = -d[e];
                    kkt[(3 * a + e, row)] = d[e];
                    kkt[(3 * b + e, row)] = -d[e];
                }
                rhs[row] = -dd.norm_squared();
                row += 1;
            }
            // Attachment: P − x₀ − R₀ρ = 0; velocity Jacobian [I, −I, R₀ρ̂].
            let last = a0 + c.cable.len();
            let rho = c.attachment;
            let jw = r0 * hat(&rho);
            let gamma = r0 * w0.cross(&w0.cross(&rho));
            for e in 0..3 {
                kkt[(row + e, 3 * last + e)] = 1.0;
                kkt[(3 * last + e, row + e)] = 1.0;
                kkt[(row + e, 3 * np + e)] = -1.0;
                kkt[(3 * np + e, row + e)] = -1.0;
                for d in 0..3 {
                    kkt[(row + e, 3 * np + 3 + d)] = jw[(e, d)];
                    kkt[(3 * np + 3 + d, row + e)] = jw[(e, d)];
                }
                rhs[row + e] = gamma[e];
            }
            row += 3;
        }
        let sol = kkt.lu().solve(&rhs).expect("KKT system is invertible");

        let mut out = vec![0.0; self.dim()];
        for a in 0..np {
            out[3 * a..3 * a + 3].copy_from_slice(self.vel(y, a).as_slice());
            out[3 * (np + a)..3 * (np + a) + 3].copy_from_slice(&sol.as_slice()[3 * a..3 * a + 3]);
        }
        let qdot = |q: &Quaternion<f64>, w: &Vec3| q * Quaternion::from_imag(*w) * 0.5;
        out[o..o + 3].copy_from_slice(v0.as_slice());
        out[o + 3..o + 6].copy_from_slice(&sol.as_slice()[3 * np..3 * np + 3]);
        let qd = qdot(&q0, &w0);
        out[o + 6..o + 10].copy_from_slice(&[qd.w, qd.i, qd.j, qd.k]);
        out[o + 10..o + 13].copy_from_slice(&sol.as_slice()[3 * np + 3..3 * np + 6]);
        for (i, c) in self.model.carriers.iter().enumerate() {
            let ov = self.veh(i);
            let q = Self::q4(y, ov);
            let w = Self::v3(y, ov + 4);
            let qd = qdot(&q, &w);
            out[ov..ov + 4].copy_from_slice(&[qd.w, qd.i, qd.j, qd.k]);
            let jv = c.quadrotor.inertia;
            let wd = jv.try_inverse().unwrap() * (inputs[i].moment - w.cross(&(jv * w)));
            out[ov + 4..ov + 7].copy_from_slice(wd.as_slice());
        }
        out
    }

    fn step(&self, y: &mut [f64], inputs: &[Input], h: f64) {
        let add = |a: &[f64], k: &[f64], s: f64| -> Vec<f64> {
            a.iter().zip(k).map(|(a, k)| a + s * k).collect()
        };
        let k1 = self.rate(y, inputs);
        let k2 = self.rate(&add(y, &k1, 0.5 * h), inputs);
        let k3 = self.rate(&add(y, &k2, 0.5 * h), inputs);
        let k4 = self.rate(&add(y, &k3, h), inputs);
        for i in 0..y.len() {
            y[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        let mut normalise = |o: usize| {
            let n = Self::q4(y, o).norm();
            for c in &mut y[o..o + 4] {
                *c /= n;
            }
        };
        normalise(self.pay() + 6);
        for i in 0..self.model.carriers.len() {
            normalise(self.veh(i));
        }
    }

    /// Largest rod-length and attachment violation, m.
    fn constraint_drift(&self, y: &[f64]) -> f64 {
        let o = self.pay();
        let r0 = rot_of(&Self::q4(y, o + 6));
        let x0 = Self::v3(y, o);
        let mut worst: f64 = 0.0;
        for (i, c) in self.model.carriers.iter().enumerate() {
            let a0 = self.first[i];
            for (k, l) in c.cable.iter().enumerate() {
                let d = self.pos(y, a0 + k + 1) - self.pos(y, a0 + k);
                worst = worst.max((d.norm() - l.length).abs());
            }
            let last = a0 + c.cable.len();
            worst = worst.max((self.pos(y, last) - x0 - r0 * c.attachment).norm());
        }
        worst
    }
}

fn inputs_for(model: &PayloadAssembly) -> Vec<Input> {
    let share = model.payload.mass * GRAVITY / model.carriers.len() as f64;
    model
        .carriers
        .iter()
        .enumerate()
        .map(|(i, c)| Input {
            f: (c.total_mass() * GRAVITY + share) * (1.05 + 0.03 * i as f64),
            moment: Vec3::new(2e-3, -1e-3, 5e-4 * (i as f64 + 1.0)),
        })
        .collect()
}

/// The largest gap over 1 s between the plant and the Cartesian model at step h, in point
/// positions (m), and the Cartesian constraint drift.
fn gap(model: &PayloadAssembly, h: f64) -> (f64, f64, f64) {
    let initial = lively_state(model, 0.35, 2.0);
    let inputs = inputs_for(model);
    let mut plant = AssemblyAnalyticPlant::new(
        model.clone(),
        initial.clone(),
        AssemblyDisturbance::default(),
        AssemblyOptions::default(),
    )
    .unwrap();
    let cart = Cartesian::new(model);
    let mut y = cart.encode(&initial);
    let steps = (1.0 / h).round() as usize;
    let (mut worst, mut worst_att, mut drift) = (0.0f64, 0.0f64, 0.0f64);
    for _ in 0..steps {
        plant.step(&inputs, h).unwrap();
        cart.step(&mut y, &inputs, h);
        let s = plant.state_ref();
        let o = cart.pay();
        worst = worst.max((s.payload.x - Cartesian::v3(&y, o)).norm());
        let r_c = rot_of(&Cartesian::q4(&y, o + 6));
        worst_att = worst_att.max((s.payload.r - r_c).norm());
        for i in 0..model.carriers.len() {
            let a0 = cart.first[i];
            worst = worst.max((s.vehicle_point(model, i).x - cart.pos(&y, a0)).norm());
            for (j, p) in s.link_points(model, i).iter().enumerate() {
                worst = worst.max((p.x - cart.pos(&y, a0 + 1 + j)).norm());
            }
            let rv = rot_of(&Cartesian::q4(&y, cart.veh(i)));
            worst_att = worst_att.max((s.carriers[i].r - rv).norm());
        }
        drift = drift.max(cart.constraint_drift(&y));
    }
    (worst, worst_att, drift)
}

fn study(name: &str, model: &PayloadAssembly, finest_bound: f64) {
    let hs = [2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5];
    let res: Vec<(f64, f64, f64)> = hs.iter().map(|&h| gap(model, h)).collect();
    let orders: Vec<f64> = (0..hs.len() - 1)
        .map(|k| (res[k].0 / res[k + 1].0).log2())
        .collect();
    for (h, r) in hs.iter().zip(&res) {
        eprintln!(
            "{name}: h = {:.2} ms: max point gap {:.3e} m, max ‖R − R_cart‖ {:.3e}, Cartesian constraint drift {:.3e} m",
            h * 1e3,
            r.0,
            r.1,
            r.2
        );
    }
    eprintln!("{name}: observed orders of the gap {orders:.2?}");
    // Order 4 down to the finest step: a model difference d would flatten the last
    // orders as e(h) approached d, so d is well below the finest gap.
    for p in &orders {
        assert!(
            *p >= 3.5,
            "{name}: observed order {p:.2}: the gap is not integration error"
        );
    }
    let finest = res[hs.len() - 1].0;
    // Richardson: e(h) = d + C h⁴ ⇒ d ≈ (16 e(h/2) − e(h))/15 (on max norms: an estimate).
    let d = (16.0 * finest - res[hs.len() - 2].0) / 15.0;
    eprintln!("{name}: extrapolated model difference {d:.1e} m");
    assert!(finest < finest_bound, "{name}: finest gap {finest:.3e} m");
    assert!(
        d.abs() < 0.1 * finest,
        "{name}: extrapolated difference {d:.3e} m"
    );
}

#[test]
fn cartesian_model_agrees_with_the_plant_point_masses() {
    study("asymmetric, j = 0", &asymmetric(0.0), 5e-9);
}

#[test]
fn cartesian_model_agrees_with_the_plant_with_link_inertia() {
    // Exercises the joint-force cables of the structured solve (links with inertia), at a
    // value large enough to matter.
    study("asymmetric, j = 1e-5 kg m²", &asymmetric(1e-5), 5e-9);
}
