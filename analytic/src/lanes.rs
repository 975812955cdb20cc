//! Two independent problems side by side: a number of each in one [`Lanes`], a vector of
//! each in one [`Vec3Lanes`], every operation lane by lane.
//!
//! Why: the structured Ch. 4 solve treated the cables one by one, and each cable's
//! tension system is a chain of dependent divisions that leaves half of every SSE2
//! register empty (the compiler packs a vector's x and y, not its z, and shuffles for
//! every cross product). Two cables of one length in the two lanes run both chains at once
//! and need no shuffles: the box's solve took 10 % fewer instructions and its loop 7 % less
//! time (docs/performance.md, "Two cables at once"). The RKMK4 moves take two neighbouring
//! links of a cable the same way (`rates.rs`).
//!
//! A [`Lanes`] is one SSE2 register (`wide`'s `f64x2`), not two f64: written as two f64,
//! LLVM re-packed the lanes as it liked, x with y of one link and shuffles between, and the
//! paired link moves took as many instructions as one link at a time (10.96k → 10.92k a
//! box step, callgrind); as one register the solve went 16.27k → 14.60k and the moves
//! 10.92k → 9.48k (docs/performance.md, "One register a pair").
//!
//! Each lane's arithmetic is exactly the scalar formula's, operation for operation and in
//! the same order (the products and sums of nalgebra's `cross`, `dot` and
//! `norm_squared`), so a lane gives the bits the cable would give alone: IEEE-754
//! rounds every operation on its own, and Rust never fuses or reorders them.

use std::ops::{Add, Div, Mul, Neg, Sub};

use slung_geometry::{Mat3, Vec3};
use wide::f64x2;

/// One f64 of each of two problems, in one SSE2 register on x86-64 (every x86-64
/// processor has SSE2, so the portable build has it; `wide`'s `f64x2`, two f64 where
/// there is no such register). Each operation rounds every lane as the scalar one would
/// (IEEE-754, nothing fused).
#[derive(Clone, Copy, Default, PartialEq)]
pub(crate) struct Lanes(f64x2);

impl Lanes {
    #[inline(always)]
    pub fn new(a: f64, b: f64) -> Self {
        Self(f64x2::new([a, b]))
    }

    #[inline(always)]
    pub fn splat(v: f64) -> Self {
        Self(f64x2::splat(v))
    }

    /// Both lanes, lane 0 first.
    #[inline(always)]
    pub fn to_array(self) -> [f64; 2] {
        self.0.to_array()
    }

    #[inline(always)]
    pub fn lane(self, i: usize) -> f64 {
        self.to_array()[i]
    }
}

impl std::fmt::Debug for Lanes {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_tuple("Lanes").field(&self.to_array()).finish()
    }
}

macro_rules! lane_op {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for Lanes {
            type Output = Lanes;
            #[inline(always)]
            fn $method(self, rhs: Lanes) -> Lanes {
                Lanes(self.0 $op rhs.0)
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl Neg for Lanes {
    type Output = Lanes;
    /// The sign bit flipped, as scalar negation does (for a zero and a NaN too).
    #[inline(always)]
    fn neg(self) -> Lanes {
        Lanes(-self.0)
    }
}

/// One 3-vector of each of two problems, by component.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Vec3Lanes {
    pub x: Lanes,
    pub y: Lanes,
    pub z: Lanes,
}

impl Vec3Lanes {
    #[inline(always)]
    pub fn new(a: &Vec3, b: &Vec3) -> Self {
        Self {
            x: Lanes::new(a.x, b.x),
            y: Lanes::new(a.y, b.y),
            z: Lanes::new(a.z, b.z),
        }
    }

    /// The same vector in both lanes.
    #[inline(always)]
    pub fn splat(v: &Vec3) -> Self {
        Self::new(v, v)
    }

    /// Lane `i` as a vector.
    #[inline(always)]
    pub fn lane(&self, i: usize) -> Vec3 {
        Vec3::new(self.x.lane(i), self.y.lane(i), self.z.lane(i))
    }

    /// a × b, as nalgebra forms it: (a_y b_z − a_z b_y, a_z b_x − a_x b_z, a_x b_y − a_y b_x).
    #[inline(always)]
    pub fn cross(&self, b: &Self) -> Self {
        Self {
            x: self.y * b.z - self.z * b.y,
            y: self.z * b.x - self.x * b.z,
            z: self.x * b.y - self.y * b.x,
        }
    }

    /// a · b, as nalgebra sums it: (a_x b_x + a_y b_y) + a_z b_z.
    #[inline(always)]
    pub fn dot(&self, b: &Self) -> Lanes {
        self.x * b.x + self.y * b.y + self.z * b.z
    }

    /// ‖a‖², as nalgebra forms it: 0 + a · a.
    #[inline(always)]
    pub fn norm_squared(&self) -> Lanes {
        Lanes::splat(0.0) + self.dot(self)
    }

    /// Every component times its lane's `s`.
    #[inline(always)]
    pub fn scale(&self, s: Lanes) -> Self {
        Self {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
        }
    }
}

impl Add for Vec3Lanes {
    type Output = Vec3Lanes;
    #[inline(always)]
    fn add(self, b: Vec3Lanes) -> Vec3Lanes {
        Vec3Lanes {
            x: self.x + b.x,
            y: self.y + b.y,
            z: self.z + b.z,
        }
    }
}

impl Sub for Vec3Lanes {
    type Output = Vec3Lanes;
    #[inline(always)]
    fn sub(self, b: Vec3Lanes) -> Vec3Lanes {
        Vec3Lanes {
            x: self.x - b.x,
            y: self.y - b.y,
            z: self.z - b.z,
        }
    }
}

/// One 3×3 matrix of each of two problems, by entry: `m[i][j]` is row i, column j.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Mat3Lanes {
    pub m: [[Lanes; 3]; 3],
}

impl Mat3Lanes {
    #[inline(always)]
    pub fn new(a: &Mat3, b: &Mat3) -> Self {
        Self {
            m: std::array::from_fn(|i| std::array::from_fn(|j| Lanes::new(a[(i, j)], b[(i, j)]))),
        }
    }

    /// Lane `l` as a matrix.
    #[inline(always)]
    pub fn lane(&self, l: usize) -> Mat3 {
        Mat3::from_fn(|i, j| self.m[i][j].lane(l))
    }

    /// A B, as nalgebra sums it (column by column, `gemv`): (A_i0 B_0j + A_i1 B_1j) + A_i2 B_2j.
    #[inline(always)]
    pub fn mul(&self, b: &Self) -> Self {
        let (a, b) = (&self.m, &b.m);
        Self {
            m: std::array::from_fn(|i| {
                std::array::from_fn(|j| a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j])
            }),
        }
    }

    /// A v, as nalgebra sums it: (A_i0 v_0 + A_i1 v_1) + A_i2 v_2.
    #[inline(always)]
    pub fn mul_vec(&self, v: &Vec3Lanes) -> Vec3Lanes {
        let a = &self.m;
        let row = |i: usize| a[i][0] * v.x + a[i][1] * v.y + a[i][2] * v.z;
        Vec3Lanes {
            x: row(0),
            y: row(1),
            z: row(2),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn v3() -> impl Strategy<Value = Vec3> {
        (-1e3..1e3f64, -1e3..1e3f64, -1e3..1e3f64).prop_map(|(x, y, z)| Vec3::new(x, y, z))
    }

    fn same_bits(a: &Vec3, b: &Vec3) -> bool {
        a.iter()
            .zip(b.iter())
            .all(|(x, y)| x.to_bits() == y.to_bits())
    }

    proptest! {
        /// Each lane gives nalgebra's bits, whatever the other lane holds.
        #[test]
        fn lanes_are_nalgebra_to_the_bit(a in v3(), b in v3(), c in v3(), d in v3(), s in -1e3..1e3f64, t in -1e3..1e3f64) {
            let (p, q) = (Vec3Lanes::new(&a, &c), Vec3Lanes::new(&b, &d));
            let st = Lanes::new(s, t);
            prop_assert!(same_bits(&p.cross(&q).lane(0), &a.cross(&b)));
            prop_assert!(same_bits(&p.cross(&q).lane(1), &c.cross(&d)));
            prop_assert_eq!(p.dot(&q).lane(0).to_bits(), a.dot(&b).to_bits());
            prop_assert_eq!(p.dot(&q).lane(1).to_bits(), c.dot(&d).to_bits());
            prop_assert_eq!(p.norm_squared().lane(0).to_bits(), a.norm_squared().to_bits());
            prop_assert_eq!(p.norm_squared().lane(1).to_bits(), c.norm_squared().to_bits());
            prop_assert!(same_bits(&p.scale(st).lane(0), &(a * s)));
            prop_assert!(same_bits(&p.scale(st).lane(1), &(c * t)));
            prop_assert!(same_bits(&(p + q).lane(1), &(c + d)));
            prop_assert!(same_bits(&(p - q).lane(0), &(a - b)));
            prop_assert_eq!((st / Lanes::new(t, s)).lane(1).to_bits(), (t / s).to_bits());
        }
    }

    fn m3() -> impl Strategy<Value = Mat3> {
        proptest::collection::vec(-1e3..1e3f64, 9).prop_map(Mat3::from_iterator)
    }

    proptest! {
        /// Each lane of the matrix products gives nalgebra's bits.
        #[test]
        fn matrix_lanes_are_nalgebra_to_the_bit(a in m3(), b in m3(), c in m3(), d in m3(), u in v3(), v in v3()) {
            let bits = |x: &Mat3, y: &Mat3| x.iter().zip(y.iter()).all(|(p, q)| p.to_bits() == q.to_bits());
            let (p, q) = (Mat3Lanes::new(&a, &c), Mat3Lanes::new(&b, &d));
            prop_assert!(bits(&p.lane(0), &a) && bits(&p.lane(1), &c));
            prop_assert!(bits(&p.mul(&q).lane(0), &(a * b)));
            prop_assert!(bits(&p.mul(&q).lane(1), &(c * d)));
            let w = Vec3Lanes::new(&u, &v);
            prop_assert!(same_bits(&p.mul_vec(&w).lane(0), &(a * u)));
            prop_assert!(same_bits(&p.mul_vec(&w).lane(1), &(c * v)));
        }
    }

    /// Signed zeros, subnormals and non-finite values pass lane by lane as nalgebra's do
    /// (NaN as NaN: its payload is not specified).
    #[test]
    fn special_values_follow_nalgebra() {
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
        let same3 = |a: Vec3, b: Vec3| a.iter().zip(b.iter()).all(|(x, y)| same(*x, *y));
        let specials = [
            0.0,
            -0.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            1e-310,
            -1.5,
        ];
        let ge3 = Vec3::new(0.0, 0.0, 9.81);
        for &x in &specials {
            for &y in &specials {
                let (a, b) = (Vec3::new(x, y, -x), Vec3::new(y, -0.0, x));
                let (p, q) = (Vec3Lanes::new(&a, &b), Vec3Lanes::new(&b, &a));
                for (lane, (u, v)) in [(0, (a, b)), (1, (b, a))] {
                    assert!(same3(p.cross(&q).lane(lane), u.cross(&v)));
                    assert!(same(p.dot(&q).lane(lane), u.dot(&v)));
                    assert!(same(p.norm_squared().lane(lane), u.norm_squared()));
                    assert!(same3((Vec3Lanes::splat(&ge3) + p).lane(lane), ge3 + u));
                    assert!(same3((p - q).lane(lane), u - v));
                    assert!(same3(p.scale(Lanes::splat(-0.0)).lane(lane), u * -0.0));
                }
            }
        }
    }
}
