//! Linear algebra on graph nodes: 3-vectors and 3×3 matrices for the mechanics, dense
//! row-major products for the formula language, and the unrolled LDLᵀ factorisation.

use crate::ir::NodeId;
use crate::mechanics::Graph;

/// A 3-vector of nodes.
pub type V3 = [NodeId; 3];
/// A 3×3 matrix of nodes, row-major.
pub type M3 = [NodeId; 9];

/// Vector algebra on graph nodes.
pub struct Algebra<'g> {
    /// The graph the nodes live in.
    pub g: &'g mut Graph,
}

impl Algebra<'_> {
    /// The zero vector.
    pub fn zero(&mut self) -> V3 {
        let z = self.g.constant(0.0);
        [z, z, z]
    }

    /// a + b
    pub fn add(&mut self, a: V3, b: V3) -> V3 {
        [0, 1, 2].map(|i| self.g.add(a[i], b[i]))
    }

    /// a − b
    pub fn sub(&mut self, a: V3, b: V3) -> V3 {
        [0, 1, 2].map(|i| self.g.sub(a[i], b[i]))
    }

    /// k a
    pub fn scale(&mut self, k: NodeId, a: V3) -> V3 {
        [0, 1, 2].map(|i| self.g.mul(k, a[i]))
    }

    /// −a
    pub fn neg(&mut self, a: V3) -> V3 {
        [0, 1, 2].map(|i| self.g.neg(a[i]))
    }

    /// a × b
    pub fn cross(&mut self, a: V3, b: V3) -> V3 {
        [0, 1, 2].map(|i| {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            let p = self.g.mul(a[j], b[k]);
            let q = self.g.mul(a[k], b[j]);
            self.g.sub(p, q)
        })
    }

    /// ω × (I ω), the gyroscopic moment of a body with inertia `inertia` turning at `w`. With
    /// principal axes (every off-diagonal entry a constant zero) it is written in the products
    /// of ω's components, (I_zz − I_yy) ω_y ω_z and its two cyclic shifts: three products and
    /// three scalings where I ω and the cross product take nine multiplications.
    pub fn gyroscopic(&mut self, inertia: &M3, w: V3) -> V3 {
        let principal = [1, 2, 3, 5, 6, 7].iter().all(|&k| self.g.as_const(inertia[k]) == Some(0.0));
        if !principal {
            let iw = self.mul(inertia, w);
            return self.cross(w, iw);
        }
        [0, 1, 2].map(|i| {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            let difference = self.g.sub(inertia[4 * k], inertia[4 * j]);
            let product = self.g.mul(w[j], w[k]);
            self.g.mul(difference, product)
        })
    }

    /// The acceleration of a point at `r` on a body whose reference point accelerates at `a`,
    /// turning at `w` with angular acceleration `wd`: a + ẇ × r + w × (w × r), written as
    /// a + W r with W = [ẇ]× + w wᵀ − |w|² 1. W's entries (w_i w_j ∓ ẇ_k off the diagonal,
    /// −(w_j² + w_k²) on it) are the same nodes for every point of a body, and the products
    /// w_i w_j also those of its gyroscopic moment, so a body computes them once and each point
    /// costs one multiply-add per entry of r that is not zero (three for a point on an axis,
    /// where the two cross products take nine operations).
    pub fn carried(&mut self, a: V3, w: V3, wd: V3, r: V3) -> V3 {
        [0, 1, 2].map(|i| {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            let (wij, wik) = (self.g.mul(w[i], w[j]), self.g.mul(w[i], w[k]));
            let (wjj, wkk) = (self.g.mul(w[j], w[j]), self.g.mul(w[k], w[k]));
            let along_j = self.g.sub(wij, wd[k]);
            let along_k = self.g.add(wik, wd[j]);
            let squares = self.g.add(wjj, wkk);
            let terms = [self.g.mul(r[j], along_j), self.g.mul(r[k], along_k), self.g.mul(r[i], squares)];
            let s = self.g.add(a[i], terms[0]);
            let s = self.g.add(s, terms[1]);
            self.g.sub(s, terms[2])
        })
    }

    /// a · b
    pub fn dot(&mut self, a: V3, b: V3) -> NodeId {
        let mut acc = self.g.constant(0.0);
        for i in 0..3 {
            let p = self.g.mul(a[i], b[i]);
            acc = self.g.add(acc, p);
        }
        acc
    }

    /// M v
    pub fn mul(&mut self, m: &M3, v: V3) -> V3 {
        [0, 1, 2].map(|r| self.dot([m[3 * r], m[3 * r + 1], m[3 * r + 2]], v))
    }

    /// Mᵀ v
    pub fn mul_t(&mut self, m: &M3, v: V3) -> V3 {
        [0, 1, 2].map(|c| self.dot([m[c], m[3 + c], m[6 + c]], v))
    }

    /// A B
    pub fn matmul(&mut self, a: &M3, b: &M3) -> M3 {
        let p = matmul(self.g, a, (3, 3), b, 3);
        std::array::from_fn(|i| p[i])
    }

    /// Constant nodes of a numeric matrix.
    pub fn constants(&mut self, m: &[[f64; 3]; 3]) -> M3 {
        std::array::from_fn(|i| self.g.constant(m[i / 3][i % 3]))
    }

    /// The passive rotation about unit axis u by `angle`: cos·I − sin·[u]× + (1 − cos)·u uᵀ
    /// (maps components in the old frame to the turned frame).
    pub fn passive_rotation(&mut self, u: [f64; 3], angle: NodeId) -> M3 {
        let g = &mut *self.g;
        let (s, c) = (g.sin(angle), g.cos(angle));
        let one = g.constant(1.0);
        let omc = g.sub(one, c);
        let skew = [[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]];
        std::array::from_fn(|k| {
            let (i, j) = (k / 3, k % 3);
            let diag = if i == j { c } else { g.constant(0.0) };
            let ks = g.constant(skew[i][j]);
            let sk = g.mul(ks, s);
            let kc = g.constant(u[i] * u[j]);
            let uu = g.mul(kc, omc);
            let t = g.sub(diag, sk);
            g.add(t, uu)
        })
    }
}

/// The row-major product of an r×k matrix and a k×c matrix.
pub fn matmul(g: &mut Graph, a: &[NodeId], (r, k): (usize, usize), b: &[NodeId], c: usize) -> Vec<NodeId> {
    let mut out = Vec::with_capacity(r * c);
    for i in 0..r {
        for j in 0..c {
            let mut acc = g.constant(0.0);
            for t in 0..k {
                let p = g.mul(a[i * k + t], b[t * c + j]);
                acc = g.add(acc, p);
            }
            out.push(acc);
        }
    }
    out
}

/// The transpose of a row-major r×c matrix.
pub fn transpose(m: &[NodeId], r: usize, c: usize) -> Vec<NodeId> {
    (0..c).flat_map(|j| (0..r).map(move |i| m[i * c + j])).collect()
}

/// The unrolled LDLᵀ factorisation of symmetric M (lower triangle read): the unit lower
/// factor L (row-major), the pivots' reciprocals and the pivots D.
pub fn ldl(g: &mut Graph, m: &[NodeId], n: usize) -> (Vec<NodeId>, Vec<NodeId>, Vec<NodeId>) {
    let mut l = vec![g.constant(0.0); n * n];
    let mut dinv = Vec::with_capacity(n);
    let mut d = Vec::with_capacity(n);
    let one = g.constant(1.0);
    for j in 0..n {
        let mut djj = m[j * n + j];
        for k in 0..j {
            let t = g.mul(l[j * n + k], l[j * n + k]);
            let t = g.mul(t, d[k]);
            djj = g.sub(djj, t);
        }
        d.push(djj);
        dinv.push(g.div(one, djj));
        for i in j + 1..n {
            let mut s = m[i * n + j];
            for k in 0..j {
                let t = g.mul(l[i * n + k], l[j * n + k]);
                let t = g.mul(t, d[k]);
                s = g.sub(s, t);
            }
            l[i * n + j] = g.mul(s, dinv[j]);
        }
    }
    (l, dinv, d)
}

/// Solves M x = b for symmetric positive definite M by an unrolled LDLᵀ factorisation, reading
/// M's lower triangle. Entries that are constant zero fold away, so block structure in M gives a
/// block solve without being special-cased.
pub fn solve_symmetric(g: &mut Graph, m: &[NodeId], b: &[NodeId], n: usize) -> Vec<NodeId> {
    let (l, dinv, _) = ldl(g, m, n);
    let mut y = b.to_vec();
    for i in 0..n {
        for k in 0..i {
            let t = g.mul(l[i * n + k], y[k]);
            y[i] = g.sub(y[i], t);
        }
    }
    let mut x: Vec<NodeId> = (0..n).map(|i| g.mul(y[i], dinv[i])).collect();
    for i in (0..n).rev() {
        for k in i + 1..n {
            let t = g.mul(l[k * n + i], x[k]);
            x[i] = g.sub(x[i], t);
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::{Algebra, V3};
    use crate::interface::InputKey;
    use crate::mechanics::Graph;
    use nalgebra::{Matrix3, Vector3};

    /// Seeded values in [−2, 2] for the inputs (parameters 0, 1, …).
    fn value(key: InputKey) -> f64 {
        let InputKey::Param(i) = key else { unreachable!("the tests' inputs are parameters") };
        let x = (f64::from(i) + 1.0) * 0.618_033_988_749_895;
        4.0 * (x - x.floor()) - 2.0
    }

    fn inputs(g: &mut Graph, first: u32) -> V3 {
        [0, 1, 2].map(|i| g.input(InputKey::Param(first + i)))
    }

    fn numeric(g: &Graph, v: V3) -> Vector3<f64> {
        Vector3::from_column_slice(&g.eval(&v, &value))
    }

    /// Relative to the largest entry: the rewritten forms differ from the cross products only by
    /// rounding (a few ulps of the terms).
    const TOL: f64 = 1e-14;

    fn close(a: Vector3<f64>, b: Vector3<f64>) -> bool {
        (a - b).amax() <= TOL * b.amax().max(1.0)
    }

    #[test]
    fn carried_is_a_plus_wd_cross_r_plus_w_cross_w_cross_r() {
        let mut g = Graph::new();
        let (a, w, wd, r) = (inputs(&mut g, 0), inputs(&mut g, 3), inputs(&mut g, 6), inputs(&mut g, 9));
        let got = Algebra { g: &mut g }.carried(a, w, wd, r);
        let [a, w, wd, r] = [a, w, wd, r].map(|v| numeric(&g, v));
        assert!(close(numeric(&g, got), a + wd.cross(&r) + w.cross(&w.cross(&r))));
    }

    #[test]
    fn the_gyroscopic_moment_is_w_cross_i_w_for_principal_and_full_inertias() {
        let mut g = Graph::new();
        let w = inputs(&mut g, 0);
        let [d0, d1, d2] = inputs(&mut g, 3);
        let [p, q, s] = inputs(&mut g, 6);
        let z = g.constant(0.0);
        let principal = [d0, z, z, z, d1, z, z, z, d2];
        let full = [d0, p, q, p, d1, s, q, s, d2];
        for inertia in [principal, full] {
            let got = Algebra { g: &mut g }.gyroscopic(&inertia, w);
            let i = Matrix3::from_row_slice(&g.eval(&inertia, &value));
            let wv = numeric(&g, w);
            assert!(close(numeric(&g, got), wv.cross(&(i * wv))));
        }
        // With principal axes: three products of ω's components and three scalings.
        let got = Algebra { g: &mut g }.gyroscopic(&principal, w);
        let ops = g.op_counts(&got);
        assert_eq!((ops.mul, ops.fma), (6, 0), "{ops:?}");
    }
}
