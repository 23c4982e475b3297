//! Exact nearest-neighbour distances from every point of one set to another.
//!
//! "Exact" is literal: for every query the returned distance is the minimum over all targets of
//! [`point_distance`], the same f64 formula [`brute_force_distances`] uses, so the two agree
//! bit for bit (tests check it, including duplicates and collinear clouds). No approximate
//! search is used anywhere.
//!
//! Speed comes from how the work is organised more than from the tree itself:
//! * a median-split kd-tree over the targets with 32-point leaves whose nodes store the
//!   *tight* bounding box of their points (no split planes; the node shape is implied by the
//!   split position). Sampled surfaces are thin, and the distance to a tight box is a much
//!   better lower bound than the distance to a kd cell, so fewer leaves are opened;
//! * queries are visited in a spatially coherent order: Morton (Z-curve) order for arbitrary
//!   queries, or, when both sets have trees (Chamfer), the other tree's own leaf order, which
//!   costs nothing;
//! * each search starts *in the leaf of the previous query's answer*, with that answer's
//!   exact distance as the bound, and climbs: at each ancestor only the unseen sibling subtree
//!   is searched, and only if its box is closer than the best so far. For coherent queries
//!   most siblings are rejected by one box test, instead of a descent from the root;
//! * coherent chunks of queries are spread over rayon's threads.
//!
//! Measured on the 100k-vs-100k sphere benchmark (one thread, CPU time): ~31 ms per 100k
//! queries, against ~48 ms for kiddo 6's exact `nearest_one` on the same points in sampling
//! order.
//!
//! Exactness of the pruning: a subtree is skipped only when the f64 squared distance from the
//! query to its points' tight bounding box is already ≥ the best f64 squared distance found.
//! Every point in the box has per-axis differences at least as large as the box gaps, and f64
//! rounding is monotone, so its computed squared distance cannot be smaller: nothing strictly
//! closer is ever skipped (ties keep the first one found, which has the same distance). Leaf
//! distances use the same f64 formula as brute force, so the minimum is bit-identical.

use glam::Vec3;
use rayon::prelude::*;
use std::fmt;

/// Leaves hold at most this many points.
const LEAF: usize = 32;
/// Queries per rayon task: large enough that the warm-start chain stays long.
const CHUNK: usize = 2048;

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum NearestError {
    /// The target set is empty, so "nearest" has no answer.
    EmptyTargets,
    /// A query or target point (index given) has a NaN or infinite coordinate.
    NonFinite { target: bool, index: usize },
}

impl fmt::Display for NearestError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NearestError::EmptyTargets => {
                write!(f, "nearest-neighbour search against an empty point set")
            }
            NearestError::NonFinite { target, index } => write!(
                f,
                "{} point {index} has a non-finite coordinate",
                if *target { "target" } else { "query" }
            ),
        }
    }
}

impl std::error::Error for NearestError {}

/// Euclidean distance computed in f64 from f32 coordinates: the one formula every function in
/// this module uses.
#[inline]
pub fn point_distance(a: Vec3, b: Vec3) -> f64 {
    squared_distance(widen(a), widen(b)).sqrt()
}

#[inline]
fn widen(v: Vec3) -> [f64; 3] {
    [v.x as f64, v.y as f64, v.z as f64]
}

#[inline]
fn squared_distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    let (dx, dy, dz) = (a[0] - b[0], a[1] - b[1], a[2] - b[2]);
    dx * dx + dy * dy + dz * dz
}

/// The O(|queries|·|targets|) reference: for each query, the minimum [`point_distance`].
pub fn brute_force_distances(queries: &[Vec3], targets: &[Vec3]) -> Result<Vec<f64>, NearestError> {
    check(queries, targets)?;
    Ok(queries
        .iter()
        .map(|&q| {
            let q = widen(q);
            targets
                .iter()
                .map(|&t| squared_distance(q, widen(t)))
                .fold(f64::INFINITY, f64::min)
                .sqrt()
        })
        .collect())
}

/// For every query, the distance to the nearest target (exact; see the module docs).
pub fn nearest_distances(queries: &[Vec3], targets: &[Vec3]) -> Result<Vec<f64>, NearestError> {
    NearestIndex::new(targets)?.distances(queries)
}

fn check(queries: &[Vec3], targets: &[Vec3]) -> Result<(), NearestError> {
    if targets.is_empty() {
        return Err(NearestError::EmptyTargets);
    }
    first_non_finite(targets, true)?;
    first_non_finite(queries, false)
}

fn first_non_finite(points: &[Vec3], target: bool) -> Result<(), NearestError> {
    match points.iter().position(|p| !p.is_finite()) {
        Some(index) => Err(NearestError::NonFinite { target, index }),
        None => Ok(()),
    }
}

/// A kd-tree over a fixed target set, built once and queried many times.
#[derive(Clone, Debug)]
pub struct NearestIndex {
    /// Target coordinates in tree order, one array per axis (leaf scans vectorise), widened
    /// once so the scans do no conversion.
    coords: [Vec<f64>; 3],
    /// `original[i]` is the caller's index of tree slot `i`.
    original: Vec<u32>,
    /// Tight bounding box of every node's points, in heap order (children of `n` are `2n+1`
    /// and `2n+2`), as [min x, min y, min z, max x, max y, max z].
    boxes: Vec<[f64; 6]>,
}

impl NearestIndex {
    pub fn new(targets: &[Vec3]) -> Result<NearestIndex, NearestError> {
        check(&[], targets)?;
        let mut items: Vec<([f32; 3], u32)> = targets
            .iter()
            .enumerate()
            .map(|(i, &p)| (p.to_array(), i as u32))
            .collect();
        let mut boxes = vec![[0.0f64; 6]; heap_size(items.len())];
        for (node, bbox) in build(&mut items, 0).1 {
            boxes[node] = bbox.map(f64::from);
        }
        let coords = [0, 1, 2].map(|k| items.iter().map(|(p, _)| p[k] as f64).collect());
        Ok(NearestIndex {
            coords,
            original: items.iter().map(|&(_, i)| i).collect(),
            boxes,
        })
    }

    pub fn len(&self) -> usize {
        self.original.len()
    }

    pub fn is_empty(&self) -> bool {
        self.original.is_empty()
    }

    /// For every query, the distance to its nearest target.
    pub fn distances(&self, queries: &[Vec3]) -> Result<Vec<f64>, NearestError> {
        Ok(self
            .nearest_all(queries)?
            .into_iter()
            .map(|(_, d)| d)
            .collect())
    }

    /// For every query, (caller's index of the nearest target, distance). With several targets
    /// at the same distance, which one is returned is unspecified.
    pub fn nearest_all(&self, queries: &[Vec3]) -> Result<Vec<(u32, f64)>, NearestError> {
        first_non_finite(queries, false)?;
        let order = morton_order(queries);
        let sorted = self.search_in_order(order.len(), |k| widen(queries[order[k] as usize]));
        let mut out = vec![(0u32, 0.0f64); queries.len()];
        for (&qi, (slot, d2)) in order.iter().zip(sorted) {
            out[qi as usize] = (self.original[slot], d2.sqrt());
        }
        Ok(out)
    }

    /// For every point of `other`'s target set (in the caller's order of that set), the
    /// distance to the nearest target of `self`. Cheaper than [`Self::distances`] when both
    /// trees exist anyway (Chamfer builds both): `other`'s tree order is already spatially
    /// coherent, so no Morton sort is needed.
    pub fn distances_from(&self, other: &NearestIndex) -> Vec<f64> {
        let [xs, ys, zs] = &other.coords;
        let sorted = self.search_in_order(other.len(), |k| [xs[k], ys[k], zs[k]]);
        let mut out = vec![0.0f64; other.len()];
        for (&qi, (_, d2)) in other.original.iter().zip(sorted) {
            out[qi as usize] = d2.sqrt();
        }
        out
    }

    /// (slot, squared distance) of the nearest target for queries `query(0..n)`, which should
    /// come in a spatially coherent order: chunks run in parallel, and inside a chunk each
    /// search starts from the previous answer.
    fn search_in_order(
        &self,
        n: usize,
        query: impl Fn(usize) -> [f64; 3] + Sync,
    ) -> Vec<(usize, f64)> {
        let starts: Vec<usize> = (0..n).step_by(CHUNK).collect();
        starts
            .par_iter()
            .flat_map_iter(|&start| {
                let mut hint = 0usize;
                let query = &query;
                (start..(start + CHUNK).min(n)).map(move |k| {
                    let found = self.search(query(k), hint);
                    hint = found.0;
                    found
                })
            })
            .collect()
    }

    /// Nearest target to one point: (caller's index, distance).
    pub fn nearest(&self, query: Vec3) -> (u32, f64) {
        let (slot, d2) = self.search(widen(query), 0);
        (self.original[slot], d2.sqrt())
    }

    fn slot_distance(&self, q: [f64; 3], i: usize) -> f64 {
        squared_distance(q, [self.coords[0][i], self.coords[1][i], self.coords[2][i]])
    }

    /// Tree slot and squared distance of the nearest target. The search starts in the leaf
    /// holding target slot `hint` (for coherent queries, usually the answer's leaf) and then
    /// climbs: at each ancestor only the sibling subtree not yet seen is searched, and only if
    /// its box is closer than the best so far. Every subtree is thus searched or excluded
    /// exactly once, so the result is the global nearest; for coherent queries most siblings
    /// are excluded by one box test instead of a descent from the root.
    fn search(&self, q: [f64; 3], hint: usize) -> (usize, f64) {
        let mut best = (hint, self.slot_distance(q, hint));
        // Ancestors of the hint's leaf, root first. Depth ≤ log2(u32::MAX / LEAF) < 40.
        let mut path = [(0usize, 0usize, 0usize); 40];
        let mut depth = 0;
        let (mut node, mut lo, mut hi) = (0, 0, self.len());
        while hi - lo > LEAF {
            path[depth] = (node, lo, hi);
            depth += 1;
            let mid = lo + (hi - lo) / 2;
            (node, lo, hi) = if hint < mid {
                (2 * node + 1, lo, mid)
            } else {
                (2 * node + 2, mid, hi)
            };
        }
        self.scan_leaf(lo, hi, q, &mut best);
        let mut child = node;
        for &(parent, plo, phi) in path[..depth].iter().rev() {
            let mid = plo + (phi - plo) / 2;
            let sibling = if child == 2 * parent + 1 {
                (2 * parent + 2, mid, phi)
            } else {
                (2 * parent + 1, plo, mid)
            };
            if self.box_distance(sibling.0, q) < best.1 {
                self.descend(sibling.0, sibling.1, sibling.2, q, &mut best);
            }
            child = parent;
        }
        best
    }

    /// Squared distance from `q` to the box of `node`: never more than the computed squared
    /// distance to any point inside it, since each per-axis gap is at most the point's per-axis
    /// difference and f64 rounding is monotone. Pruning on it is therefore exact.
    fn box_distance(&self, node: usize, q: [f64; 3]) -> f64 {
        let b = &self.boxes[node];
        // Plain comparisons, not f64::max: inputs are finite, so NaN handling is wasted work.
        let gap = |k: usize| {
            let (below, above) = (b[k] - q[k], q[k] - b[k + 3]);
            let g = if below > above { below } else { above };
            if g > 0.0 { g } else { 0.0 }
        };
        let (gx, gy, gz) = (gap(0), gap(1), gap(2));
        gx * gx + gy * gy + gz * gz
    }

    /// Depth-first search, nearer box first, skipping every box not closer than the best so far.
    fn descend(&self, node: usize, lo: usize, hi: usize, q: [f64; 3], best: &mut (usize, f64)) {
        if hi - lo <= LEAF {
            self.scan_leaf(lo, hi, q, best);
            return;
        }
        let mid = lo + (hi - lo) / 2;
        let left = (2 * node + 1, lo, mid);
        let right = (2 * node + 2, mid, hi);
        let (dl, dr) = (self.box_distance(left.0, q), self.box_distance(right.0, q));
        let ((near, dn), (far, df)) = if dl <= dr {
            ((left, dl), (right, dr))
        } else {
            ((right, dr), (left, dl))
        };
        if dn < best.1 {
            self.descend(near.0, near.1, near.2, q, best);
        }
        if df < best.1 {
            self.descend(far.0, far.1, far.2, q, best);
        }
    }

    fn scan_leaf(&self, lo: usize, hi: usize, q: [f64; 3], best: &mut (usize, f64)) {
        // Two passes: all squared distances first (a branch-free loop the compiler
        // vectorises), then the minimum.
        let [xs, ys, zs] = &self.coords;
        let (xs, ys, zs) = (&xs[lo..hi], &ys[lo..hi], &zs[lo..hi]);
        let mut d2 = [f64::INFINITY; LEAF];
        for (j, d) in d2.iter_mut().enumerate().take(hi - lo) {
            let (dx, dy, dz) = (q[0] - xs[j], q[1] - ys[j], q[2] - zs[j]);
            *d = dx * dx + dy * dy + dz * dz;
        }
        for (j, &d) in d2.iter().enumerate() {
            if d < best.1 {
                *best = (lo + j, d);
            }
        }
    }
}

/// Number of heap slots of a tree over `n` points (inner nodes and leaves).
fn heap_size(n: usize) -> usize {
    fn deepest(node: usize, len: usize) -> usize {
        if len <= LEAF {
            return node + 1;
        }
        let half = len / 2;
        deepest(2 * node + 1, half).max(deepest(2 * node + 2, len - half))
    }
    deepest(0, n)
}

/// Median-splits `items` in place along the widest axis of their box, recursively. Returns
/// this node's tight box and the box of every node of the subtree as (heap index, box).
/// Large halves are built in parallel.
fn build(items: &mut [([f32; 3], u32)], node: usize) -> ([f32; 6], Vec<(usize, [f32; 6])>) {
    let bbox = bounding_box(items);
    if items.len() <= LEAF {
        return (bbox, vec![(node, bbox)]);
    }
    let ext = [bbox[3] - bbox[0], bbox[4] - bbox[1], bbox[5] - bbox[2]];
    let axis = if ext[0] >= ext[1] && ext[0] >= ext[2] {
        0
    } else if ext[1] >= ext[2] {
        1
    } else {
        2
    };
    let mid = items.len() / 2;
    items.select_nth_unstable_by(mid, |a, b| a.0[axis].total_cmp(&b.0[axis]));
    let (left, right) = items.split_at_mut(mid);
    let ((_, mut l), (_, r)) = if left.len() > 8192 {
        rayon::join(|| build(left, 2 * node + 1), || build(right, 2 * node + 2))
    } else {
        (build(left, 2 * node + 1), build(right, 2 * node + 2))
    };
    l.extend(r);
    l.push((node, bbox));
    (bbox, l)
}

fn bounding_box(items: &[([f32; 3], u32)]) -> [f32; 6] {
    let mut b = [
        f32::INFINITY,
        f32::INFINITY,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::NEG_INFINITY,
        f32::NEG_INFINITY,
    ];
    for (p, _) in items {
        for k in 0..3 {
            b[k] = b[k].min(p[k]);
            b[k + 3] = b[k + 3].max(p[k]);
        }
    }
    b
}

/// Query indices sorted along a Z-order curve (10 bits per axis over the queries' bounds), so
/// that consecutive queries are spatial neighbours.
fn morton_order(queries: &[Vec3]) -> Vec<u32> {
    let lo = queries
        .iter()
        .fold(Vec3::splat(f32::INFINITY), |a, &p| a.min(p));
    let hi = queries
        .iter()
        .fold(Vec3::splat(f32::NEG_INFINITY), |a, &p| a.max(p));
    let scale = (hi - lo).max_element();
    let scale = if scale > 0.0 { 1023.0 / scale } else { 0.0 };
    let mut keyed: Vec<u64> = queries
        .par_iter()
        .enumerate()
        .map(|(i, &p)| {
            let c = ((p - lo) * scale).min(Vec3::splat(1023.0)).as_uvec3();
            let code = spread_bits(c.x) | (spread_bits(c.y) << 1) | (spread_bits(c.z) << 2);
            ((code as u64) << 32) | i as u64
        })
        .collect();
    keyed.par_sort_unstable();
    keyed.into_iter().map(|k| k as u32).collect()
}

/// Inserts two zero bits between each of the low 10 bits of `x`.
fn spread_bits(x: u32) -> u32 {
    let mut x = x & 0x3FF;
    x = (x | (x << 16)) & 0x0300_00FF;
    x = (x | (x << 8)) & 0x0300_F00F;
    x = (x | (x << 4)) & 0x030C_30C3;
    (x | (x << 2)) & 0x0924_9249
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compare::sampling::splitmix64_at;

    /// Deterministic points in [-1, 1)³ from the SplitMix64 stream.
    fn cloud(n: usize, seed: u64) -> Vec<Vec3> {
        let u = |k: u64| (splitmix64_at(seed, k) >> 40) as f32 / (1u64 << 24) as f32 * 2.0 - 1.0;
        (0..n as u64)
            .map(|i| Vec3::new(u(3 * i), u(3 * i + 1), u(3 * i + 2)))
            .collect()
    }

    /// Both query paths (Morton-ordered queries, and tree-to-tree in the other tree's order)
    /// against brute force, bit for bit.
    fn assert_bitwise_equal(q: &[Vec3], t: &[Vec3]) {
        let slow = brute_force_distances(q, t).unwrap();
        let morton = nearest_distances(q, t).unwrap();
        let tree_to_tree = NearestIndex::new(t)
            .unwrap()
            .distances_from(&NearestIndex::new(q).unwrap());
        for fast in [morton, tree_to_tree] {
            for (i, (a, b)) in fast.iter().zip(&slow).enumerate() {
                assert_eq!(a.to_bits(), b.to_bits(), "query {i}: {a} vs {b}");
            }
        }
    }

    #[test]
    fn spread_bits_interleaves() {
        assert_eq!(spread_bits(0b1), 0b1);
        assert_eq!(spread_bits(0b11), 0b1001);
        assert_eq!(spread_bits(0x3FF), 0x0924_9249);
    }

    #[test]
    fn matches_brute_force_on_random_clouds() {
        for (nq, nt, seed) in [
            (1, 1, 1),
            (50, 3, 2),
            (500, 17, 3),
            (3000, 2000, 4),
            (100, 5000, 5),
        ] {
            assert_bitwise_equal(&cloud(nq, seed), &cloud(nt, seed + 100));
        }
        // Thin, curved point sets like the ones Chamfer sees.
        use crate::compare::{sampling::sample_surface, shapes::uv_sphere};
        let inner = sample_surface(&uv_sphere(1.0, 16, 32), 3000, 1);
        let outer = sample_surface(&uv_sphere(1.02, 16, 32), 2500, 2);
        assert_bitwise_equal(&inner, &outer);
        assert_bitwise_equal(&outer, &inner);
    }

    #[test]
    fn matches_brute_force_with_duplicates_and_collinear_points() {
        // Many copies of few points: every split value repeats.
        let dup: Vec<Vec3> = cloud(7, 9).into_iter().cycle().take(900).collect();
        assert_bitwise_equal(&cloud(400, 10), &dup);
        assert_bitwise_equal(&dup, &dup);
        // All targets on one line, queries around it and on it.
        let line: Vec<Vec3> = (0..1000)
            .map(|i| Vec3::new(i as f32 * 0.001, 2.0 * i as f32 * 0.001, 0.0))
            .collect();
        assert_bitwise_equal(&cloud(500, 11), &line);
        assert_bitwise_equal(&line, &line);
        // A single point repeated: zero extent on every axis.
        let same = vec![Vec3::new(0.25, -0.5, 3.0); 300];
        assert_bitwise_equal(&cloud(200, 12), &same);
        assert_bitwise_equal(&same, &cloud(200, 12));
    }

    #[test]
    fn identical_sets_are_all_zero() {
        assert!(!NearestIndex::new(&cloud(3, 1)).unwrap().is_empty());
        let p = cloud(5000, 13);
        assert!(nearest_distances(&p, &p).unwrap().iter().all(|&d| d == 0.0));
    }

    #[test]
    fn reports_the_index_of_the_nearest_target() {
        let t = cloud(3000, 14);
        let index = NearestIndex::new(&t).unwrap();
        for (q, (i, d)) in cloud(300, 15)
            .iter()
            .zip(index.nearest_all(&cloud(300, 15)).unwrap())
        {
            assert_eq!(point_distance(*q, t[i as usize]), d);
            assert_eq!(index.nearest(*q).1, d);
        }
    }

    #[test]
    fn rejects_empty_targets_and_non_finite_points() {
        let p = cloud(10, 16);
        assert_eq!(nearest_distances(&p, &[]), Err(NearestError::EmptyTargets));
        assert_eq!(nearest_distances(&[], &p), Ok(vec![]));
        let mut bad = p.clone();
        bad[3].y = f32::NAN;
        assert_eq!(
            nearest_distances(&p, &bad),
            Err(NearestError::NonFinite {
                target: true,
                index: 3
            })
        );
        assert_eq!(
            nearest_distances(&bad, &p),
            Err(NearestError::NonFinite {
                target: false,
                index: 3
            })
        );
    }
}
