//! The inertial parameters and the base parameters of a chain.
//!
//! Inverse dynamics is linear in each link's ten inertial parameters π_k = (m, m·cx, m·cy,
//! m·cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz): the mass, the first moments and the inertia about the
//! link's joint, in the link's frame (I = I_C + m S(c)ᵀ S(c)). Not every combination shows in
//! the torques (a link turning about a fixed axis reveals only its inertia about that axis,
//! joined with the masses beyond it): the **base parameters** β = P π are the combinations the
//! torques determine. They are found numerically here, by a rank-revealing (column-pivoted) QR
//! of the regressor evaluated at random states of the kernel's own inputs: the pivot columns
//! are the base regressor, and each other column is a fixed combination of them, which folds
//! its parameter into the base parameters.
//!
//! A joint with a drive (docs/spec.md, "Actuators") adds three parameters after the links',
//! [`DRIVE_NAMES`]: the torques are linear in its reflected armature N² I_rotor (in the full
//! rotor model too, the gear ratio being known), its viscous and its Coulomb friction.

use crate::interface::InputKey;
use crate::interface::{InputGroup, group_len};
use crate::ir::NodeId;
use crate::mechanics::Graph;
use crate::rng::Rng;
use crate::spec::{Attitude, Base};

/// The ten inertial parameters of a link, in the order of the regressor's columns: m, the
/// first moments m·c, and the inertia about the joint's origin (Ixx, Ixy, Iyy, Ixz, Iyz, Izz).
pub const PER_LINK: usize = 10;

/// The parameters' names in a link, in column order.
pub const NAMES: [&str; PER_LINK] = ["m", "mcx", "mcy", "mcz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz"];

/// The name of the full set's column `col` of the links' columns: `m_1`, `mcx_2`, `Izz_4`
/// (links from 1).
pub fn parameter_name(col: usize) -> String {
    format!("{}_{}", NAMES[col % PER_LINK], col / PER_LINK + 1)
}

/// The parameters of a joint's drive, in the order of its regressor columns after the links':
/// the reflected armature N² I_rotor, viscous friction b, Coulomb friction f_c.
pub const DRIVE_NAMES: [&str; 3] = ["armature", "viscous", "coulomb"];

/// A link's inertial parameters from its mass, centre of mass (from its joint) and inertia
/// about the centre of mass, all in its frame.
pub fn inertial_parameters(mass: f64, com: [f64; 3], inertia: [[f64; 3]; 3]) -> [f64; PER_LINK] {
    let [x, y, z] = com;
    // I about the joint: I_C + m (|c|² 1 − c cᵀ).
    let i = |r: usize, c: usize| {
        let cc = [x, y, z];
        let delta = if r == c { x * x + y * y + z * z } else { 0.0 };
        inertia[r][c] + mass * (delta - cc[r] * cc[c])
    };
    [mass, mass * x, mass * y, mass * z, i(0, 0), i(0, 1), i(1, 1), i(0, 2), i(1, 2), i(2, 2)]
}

/// The mass, centre of mass and inertia about the centre of mass from a link's inertial
/// parameters (the mass must not be zero).
pub fn link_inertials(p: &[f64; PER_LINK]) -> (f64, [f64; 3], [[f64; 3]; 3]) {
    let m = p[0];
    let c = [p[1] / m, p[2] / m, p[3] / m];
    let io = [[p[4], p[5], p[7]], [p[5], p[6], p[8]], [p[7], p[8], p[9]]];
    let cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    let ic = std::array::from_fn(|r| {
        std::array::from_fn(|k| io[r][k] - m * (if r == k { cc } else { 0.0 } - c[r] * c[k]))
    });
    (m, c, ic)
}

/// The base parameters of a chain: which columns of the full regressor stay (the base
/// regressor's, in order), and each base parameter as a combination of the full set.
#[derive(Debug, Clone, PartialEq)]
pub struct BaseParameters {
    /// The full set's columns that form the base regressor, ascending.
    pub columns: Vec<usize>,
    /// For each base parameter, its terms (full-set column, coefficient): β_i = Σ c π_col.
    pub map: Vec<Vec<(usize, f64)>>,
    /// The full set's size.
    pub full: usize,
    /// The full set's names, by column (`m_1`, …, and the drives' `armature_2`, `viscous_2`,
    /// `coulomb_2`).
    pub names: Vec<String>,
}

impl BaseParameters {
    /// How many there are.
    pub fn count(&self) -> usize {
        self.columns.len()
    }

    /// β = P π.
    pub fn of(&self, pi: &[f64]) -> Vec<f64> {
        self.map.iter().map(|terms| terms.iter().map(|&(c, k)| k * pi[c]).sum()).collect()
    }

    /// Each base parameter written out, `β1 = Izz_1 + 0.09 m_3 + …`.
    pub fn describe(&self) -> Vec<String> {
        self.map
            .iter()
            .enumerate()
            .map(|(i, terms)| {
                let mut text = format!("β{} =", i + 1);
                for (j, &(c, k)) in terms.iter().enumerate() {
                    let name = &self.names[c];
                    let sign = if k < 0.0 {
                        " −"
                    } else if j > 0 {
                        " +"
                    } else {
                        ""
                    };
                    let mag = k.abs();
                    if (mag - 1.0).abs() < 1e-12 {
                        text.push_str(&format!("{sign} {name}"));
                    } else {
                        // Six significant digits, without trailing zeros.
                        let digits =
                            format!("{mag:.*}", (5 - mag.log10().floor() as i32).clamp(0, 12) as usize);
                        let digits = if digits.contains('.') {
                            digits.trim_end_matches('0').trim_end_matches('.').to_string()
                        } else {
                            digits
                        };
                        text.push_str(&format!("{sign} {digits} {name}"));
                    }
                }
                text
            })
            .collect()
    }
}

/// The values of the kernel's inputs at one random state: joints over the circle, rates and
/// accelerations of a few units, a random attitude of the kernel's form.
fn random_input(
    rng: &mut Rng,
    key: InputKey,
    base: Base,
    params: &[f64],
    cache: &mut Vec<(InputKey, f64)>,
) -> f64 {
    if let Some(&(_, v)) = cache.iter().find(|(k, _)| *k == key) {
        return v;
    }
    let v = match key {
        InputKey::Param(i) => params[i as usize],
        InputKey::State(InputGroup::Attitude, i) => {
            // All entries of one attitude at once, so that they describe a rotation.
            let len = group_len(InputGroup::Attitude, 0, base);
            let e = [rng.sym(std::f64::consts::PI), rng.sym(1.4), rng.sym(std::f64::consts::PI)];
            let values: Vec<f64> = match base {
                Base::Moving(Attitude::Euler321) => e.to_vec(),
                Base::Moving(Attitude::Quaternion) => {
                    let q = [rng.sym(1.0), rng.sym(1.0), rng.sym(1.0), rng.sym(1.0)];
                    let n = q.iter().map(|a| a * a).sum::<f64>().sqrt();
                    q.iter().map(|a| a / n).collect()
                }
                Base::Moving(Attitude::RotationMatrix) => crate::spec::rpy_matrix(e).concat(),
                Base::Moving(Attitude::Down) => {
                    let d = rng.sym3(1.0);
                    let n = d.iter().map(|a| a * a).sum::<f64>().sqrt();
                    d.iter().map(|a| a / n).collect()
                }
                Base::Fixed => vec![0.0; len],
            };
            for (k, &x) in values.iter().enumerate() {
                cache.push((InputKey::State(InputGroup::Attitude, k as u8), x));
            }
            return values[i as usize];
        }
        InputKey::State(InputGroup::Q, _) => rng.sym(std::f64::consts::PI),
        InputKey::State(_, _) => rng.sym(3.0),
    };
    cache.push((key, v));
    v
}

/// The base parameters of the regressor `columns` (each an n-vector of nodes, named by
/// `names`) of a kernel on `base`, with parameter values `params` for a runtime kernel's inputs.
pub fn base_parameters(
    g: &Graph,
    columns: &[Vec<NodeId>],
    names: Vec<String>,
    base: Base,
    params: &[f64],
) -> BaseParameters {
    let full = columns.len();
    let roots: Vec<NodeId> = columns.iter().flatten().copied().collect();
    let n = columns.first().map_or(0, Vec::len);
    // Enough states that the stacked rows exceed the columns several times over.
    let states = (3 * full).div_ceil(n.max(1)).max(8);
    let mut rng = Rng::new(0x1999_0042);
    let mut rows: Vec<Vec<f64>> = Vec::with_capacity(states * n);
    for _ in 0..states {
        let mut cache = Vec::new();
        let mut values = std::collections::BTreeMap::new();
        for key in g.used_inputs(&roots) {
            values.insert(key, random_input(&mut rng, key, base, params, &mut cache));
        }
        let v = g.eval(&roots, &|k| values.get(&k).copied().unwrap_or(0.0));
        for i in 0..n {
            rows.push((0..full).map(|c| v[c * n + i]).collect());
        }
    }
    let (order, rank, r) = greedy_qr(rows, full);
    // β over the independent columns: π_dep enters as R11⁻¹ R12.
    let (independent, dependent) = order.split_at(rank);
    let mut map: Vec<Vec<(usize, f64)>> = independent.iter().map(|&c| vec![(c, 1.0)]).collect();
    for (d, &dc) in dependent.iter().enumerate() {
        // Solve R11 x = R12[:, d] by back substitution.
        let mut x = vec![0.0; rank];
        for i in (0..rank).rev() {
            let mut s = r[i][rank + d];
            for j in i + 1..rank {
                s -= r[i][j] * x[j];
            }
            x[i] = s / r[i][i];
        }
        for (i, &xi) in x.iter().enumerate() {
            // Coefficients that are rounding of zero stay out of the map.
            if xi.abs() > 1e-10 {
                map[i].push((dc, xi));
            }
        }
    }
    // The base regressor's columns in ascending order, the map with them.
    let mut pairs: Vec<(usize, Vec<(usize, f64)>)> = independent.iter().copied().zip(map).collect();
    pairs.sort_by_key(|(c, _)| *c);
    for (_, terms) in &mut pairs {
        terms[1..].sort_by_key(|(c, _)| *c);
    }
    let (columns, map) = pairs.into_iter().unzip();
    BaseParameters { columns, map, full, names }
}

/// Householder QR of the matrix `rows` (m × n) taking the columns in their order and keeping
/// each one that is independent of those kept before it (its part outside their span above
/// 1e-9 of the largest column's norm): the kept columns, then the others, the number kept, and R (those rows,
/// columns in that order). Taking columns in order makes the choice a property of the chain's
/// structure, not of the sampled numbers.
fn greedy_qr(mut a: Vec<Vec<f64>>, n: usize) -> (Vec<usize>, usize, Vec<Vec<f64>>) {
    let m = a.len();
    let (mut kept, mut dropped) = (Vec::new(), Vec::new());
    // Independence is judged against the largest column: a column that cancels symbolically
    // but not numerically is rounding (1e-16 of the others), whatever its own size.
    let norm =
        |a: &[Vec<f64>], j: usize, from: usize| (from..m).map(|i| a[i][j] * a[i][j]).sum::<f64>().sqrt();
    let largest = (0..n).map(|j| norm(&a, j, 0)).fold(0.0f64, f64::max);
    for j in 0..n {
        let k = kept.len();
        let outside = norm(&a, j, k);
        if k == m || outside <= 1e-9 * largest {
            dropped.push(j);
            continue;
        }
        // Householder reflection of column j below row k, applied to the later columns.
        let alpha = -a[k][j].signum() * outside;
        let mut v: Vec<f64> = (k..m).map(|i| a[i][j]).collect();
        v[0] -= alpha;
        let vv: f64 = v.iter().map(|x| x * x).sum();
        let mut dots = vec![0.0; n];
        for (row, vi) in a[k..].iter().zip(&v) {
            for (d, x) in dots.iter_mut().zip(row).skip(j) {
                *d += vi * x;
            }
        }
        for (row, vi) in a[k..].iter_mut().zip(&v) {
            for (x, d) in row.iter_mut().zip(&dots).skip(j) {
                *x -= 2.0 * d / vv * vi;
            }
        }
        kept.push(j);
    }
    let rank = kept.len();
    let order: Vec<usize> = kept.iter().chain(&dropped).copied().collect();
    let r = a.into_iter().take(rank).map(|row| order.iter().map(|&c| row[c]).collect()).collect();
    (order, rank, r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inertial_parameters_round_trip() {
        let ic = [[0.3, 0.01, -0.02], [0.01, 0.2, 0.03], [-0.02, 0.03, 0.25]];
        let p = inertial_parameters(1.5, [0.1, -0.2, 0.05], ic);
        let (m, c, back) = link_inertials(&p);
        assert!((m - 1.5).abs() < 1e-15 && (c[1] + 0.2).abs() < 1e-15);
        for r in 0..3 {
            for k in 0..3 {
                assert!((back[r][k] - ic[r][k]).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn greedy_qr_keeps_the_first_independent_columns() {
        // Column 2 = 2 col0 − col1; column 3 is zero; column 4 is new.
        let rows: Vec<Vec<f64>> = (0..6)
            .map(|i| {
                let (a, b, c) = ((i as f64).sin(), (i as f64 * 1.7).cos(), (i as f64 * 0.3).exp());
                vec![a, b, 2.0 * a - b, 0.0, c]
            })
            .collect();
        let (order, rank, r) = greedy_qr(rows, 5);
        assert_eq!((rank, &order[..]), (3, &[0, 1, 4, 2, 3][..]));
        // Column 2 from R: R11 x = R12 gives (2, −1, 0).
        let (a, b) = (r[1][3] / r[1][1], 0.0);
        let x0 = (r[0][3] - r[0][1] * a - r[0][2] * b) / r[0][0];
        assert!((x0 - 2.0).abs() < 1e-12 && (a + 1.0).abs() < 1e-12);
    }
}
