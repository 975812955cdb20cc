//! Case generation: every grid point times `samples` random draws, each case with a
//! stable id and its values drawn from a generator seeded by the sweep's seed and the
//! case id alone, so a case is the same whichever shard, thread or order runs it.

use rand_core::Rng;
use rand_pcg::Pcg64Mcg;

use super::file::{Sweep, Values};

/// One case of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// Its position in the sweep, from 0.
    pub index: usize,
    /// Its id, `c` and the index in six or more digits.
    pub id: String,
    /// One value per dimension, in the sweep's order.
    pub values: Vec<f64>,
    /// For `initial.random_rotation`: the rotation drawn (row-major), else `None`.
    pub rotation: Option<[f64; 9]>,
}

/// The id of case `index`.
pub fn case_id(index: usize) -> String {
    format!("c{index:06}")
}

/// 64-bit FNV-1a of `bytes`: a hash fixed by its definition, the same on every
/// machine and version.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The shard (1-based, of `count`) that runs case `id`.
pub fn shard_of(id: &str, count: usize) -> usize {
    (fnv1a(id.as_bytes()) % count as u64) as usize + 1
}

/// The number of cases of `sweep`.
pub fn case_count(sweep: &Sweep) -> usize {
    grid_sizes(sweep).iter().product::<usize>() * sweep.samples
}

fn grid_sizes(sweep: &Sweep) -> Vec<usize> {
    sweep
        .dimensions
        .iter()
        .map(|d| match &d.values {
            Values::Grid(v) => v.len(),
            _ => 1,
        })
        .collect()
}

/// A uniform double in [0, 1) from 53 random bits.
fn unit(rng: &mut Pcg64Mcg) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A standard normal by Box–Muller (one of the pair).
fn standard_normal(rng: &mut Pcg64Mcg) -> f64 {
    let u1 = 1.0 - unit(rng); // (0, 1]
    let u2 = unit(rng);
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// A uniformly random rotation (Haar measure: a unit quaternion of four normals),
/// row-major.
fn random_rotation(rng: &mut Pcg64Mcg) -> [f64; 9] {
    loop {
        let q = [
            standard_normal(rng),
            standard_normal(rng),
            standard_normal(rng),
            standard_normal(rng),
        ];
        let n = q.iter().map(|c| c * c).sum::<f64>().sqrt();
        if n < 1e-9 {
            continue;
        }
        let [w, x, y, z] = q.map(|c| c / n);
        return [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ];
    }
}

/// Ψ(R, I) = ½ tr(I − R) of a row-major rotation.
pub fn psi_of(r: &[f64; 9]) -> f64 {
    0.5 * (3.0 - r[0] - r[4] - r[8])
}

/// The generator of case `id` under `seed`: its state from the seed and the id's hash.
fn generator(seed: u64, id: &str) -> Pcg64Mcg {
    Pcg64Mcg::new((u128::from(seed) << 64) | u128::from(fnv1a(id.as_bytes())))
}

/// Case `index` of `sweep`. Grid dimensions vary with the first slowest, then the
/// samples of the random draws.
pub fn case(sweep: &Sweep, index: usize) -> Result<Case, String> {
    let id = case_id(index);
    let sizes = grid_sizes(sweep);
    let mut rest = index / sweep.samples;
    let mut grid_index = vec![0; sizes.len()];
    for (k, n) in sizes.iter().enumerate().rev() {
        grid_index[k] = rest % n;
        rest /= n;
    }
    let mut rng = generator(sweep.seed, &id);
    let mut rotation = None;
    let mut values = Vec::with_capacity(sweep.dimensions.len());
    for (k, d) in sweep.dimensions.iter().enumerate() {
        let v = match d.values {
            Values::Grid(ref v) => v[grid_index[k]],
            Values::Uniform(a, b) => a + (b - a) * unit(&mut rng),
            Values::Normal(m, s) => m + s * standard_normal(&mut rng),
            Values::LogNormal(m, s) => (m + s * standard_normal(&mut rng)).exp(),
            Values::RotationPsi(lo, hi) => {
                let mut found = None;
                for _ in 0..100_000 {
                    let r = random_rotation(&mut rng);
                    let p = psi_of(&r);
                    if (lo..=hi).contains(&p) {
                        found = Some((r, p));
                        break;
                    }
                }
                let (r, p) = found.ok_or_else(|| {
                    format!(
                        "{}: no rotation with Ψ in [{lo}, {hi}] in 100000 draws (bounds too \
                         narrow)",
                        d.key
                    )
                })?;
                rotation = Some(r);
                p
            }
        };
        values.push(v);
    }
    Ok(Case {
        index,
        id,
        values,
        rotation,
    })
}

/// Every case of `sweep` that shard `shard` (`(k, N)`, 1-based) runs, in index order.
pub fn cases(sweep: &Sweep, shard: Option<(usize, usize)>) -> Result<Vec<Case>, String> {
    let mut out = Vec::new();
    for index in 0..case_count(sweep) {
        if let Some((k, n)) = shard {
            if shard_of(&case_id(index), n) != k {
                continue;
            }
        }
        out.push(case(sweep, index)?);
    }
    Ok(out)
}
