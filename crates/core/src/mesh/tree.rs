//! A bounding-volume tree over a mesh's pieces of triangles (or a capsule's pieces) for the
//! distance queries. Each node keeps its axis-aligned box and an oriented box (the
//! principal axes of its points, Gottschalk's OBB tree): two trees are descended together
//! best first (a heap of node pairs by the bound of their distance), a pair dropped as soon
//! as its boxes are farther apart than the best distance found, so a search ends when no
//! pair left can beat it. The axis-aligned gap is the cheap test; the oriented boxes'
//! distance (parry's GJK on two cuboids) the tight one: a patch of a surface is a thin
//! oriented box, so between parts far apart only the pairs near the closest points are
//! opened. A ray walks one tree for the inside test.
//!
//! (parry's own tree walks node pairs depth first in a fixed order, and its composite
//! distance bounds a whole shape by one box: on CAD meshes both opened thousands of
//! triangle pairs a query.)

use parry3d_f64::math::{Mat3, Pose, Rot3, Vector};
use parry3d_f64::query::details::distance_support_map_support_map;
use parry3d_f64::shape::Cuboid;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Items a leaf holds at most.
const LEAF: usize = 4;

#[derive(Debug, Clone, Copy)]
struct Node {
    lo: Vector,
    hi: Vector,
    /// The oriented box: its frame in the tree's frame, and its half extents.
    frame: Pose,
    half: Vector,
    /// The node's items: `order[start .. start + len]`.
    start: u32,
    len: u32,
    /// Inner: the two children (0 for a leaf).
    left: u32,
    right: u32,
}

impl Node {
    fn is_leaf(&self) -> bool {
        self.left == 0
    }
}

/// The tree: nodes (the root first) and the items in leaf order.
#[derive(Debug, Clone, Default)]
pub struct Tree {
    nodes: Vec<Node>,
    order: Vec<u32>,
}

impl Tree {
    /// The tree of `n` items, item `k` the points `points(k)` swept by a ball of radius `r`
    /// (0 for triangles; a capsule's pieces are segments): median splits on the longest
    /// axis of the centres' box.
    pub fn new(n: usize, points: impl Fn(u32) -> [Vector; 3], r: f64) -> Self {
        let pts: Vec<[Vector; 3]> = (0..n as u32).map(points).collect();
        let mut order: Vec<u32> = (0..n as u32).collect();
        let mut nodes = Vec::with_capacity(2 * n / LEAF + 1);
        if n > 0 {
            build(&pts, r, &mut order, 0, &mut nodes);
        }
        Self { nodes, order }
    }

    /// Every item in a leaf whose box, and every box above it, passes `check(lo, hi)`.
    pub fn visit(&self, check: impl Fn(Vector, Vector) -> bool, mut leaf: impl FnMut(u32)) {
        if self.nodes.is_empty() {
            return;
        }
        let mut stack = vec![0u32];
        while let Some(i) = stack.pop() {
            let n = &self.nodes[i as usize];
            if !check(n.lo, n.hi) {
                continue;
            }
            if n.is_leaf() {
                for &t in &self.order[n.start as usize..(n.start + n.len) as usize] {
                    leaf(t);
                }
            } else {
                stack.push(n.left);
                stack.push(n.right);
            }
        }
    }

    /// Memory held, bytes.
    pub fn bytes(&self) -> usize {
        self.nodes.capacity() * std::mem::size_of::<Node>() + self.order.capacity() * 4
    }
}

/// The oriented box of some points (their principal axes), swept by `r`.
fn oriented(pts: &[[Vector; 3]], order: &[u32], r: f64) -> (Pose, Vector) {
    let n = (3 * order.len()) as f64;
    let all = || order.iter().flat_map(|&k| pts[k as usize]);
    let mean = all().fold(Vector::ZERO, |a, p| a + p) / n;
    let mut c = nalgebra::Matrix3::<f64>::zeros();
    for p in all() {
        let d = nalgebra::Vector3::new(p.x - mean.x, p.y - mean.y, p.z - mean.z);
        c += d * d.transpose();
    }
    let eig = nalgebra::SymmetricEigen::new(c);
    let col = |j: usize| {
        let v = eig.eigenvectors.column(j);
        Vector::new(v[0], v[1], v[2])
    };
    let (x, y) = (col(0).normalize_or(Vector::X), col(1));
    let y = (y - x * x.dot(y)).normalize_or(x.any_orthonormal_vector());
    let z = x.cross(y);
    let (mut lo, mut hi) = (
        Vector::splat(f64::INFINITY),
        Vector::splat(f64::NEG_INFINITY),
    );
    for p in all() {
        let q = Vector::new(x.dot(p), y.dot(p), z.dot(p));
        lo = lo.min(q);
        hi = hi.max(q);
    }
    let m = Mat3::from_cols(x, y, z);
    let centre = m * ((lo + hi) * 0.5);
    let frame = Pose::from_parts(centre, Rot3::from_mat3(&m).normalize());
    (frame, (hi - lo) * 0.5 + Vector::splat(r))
}

fn build(
    pts: &[[Vector; 3]],
    r: f64,
    order: &mut [u32],
    start: usize,
    nodes: &mut Vec<Node>,
) -> u32 {
    let id = nodes.len() as u32;
    let (mut lo, mut hi) = (
        Vector::splat(f64::INFINITY),
        Vector::splat(f64::NEG_INFINITY),
    );
    let (mut clo, mut chi) = (lo, hi);
    for &t in order.iter() {
        let [a, b, c] = pts[t as usize];
        let (l, h) = (a.min(b).min(c), a.max(b).max(c));
        lo = lo.min(l);
        hi = hi.max(h);
        let m = (l + h) * 0.5;
        clo = clo.min(m);
        chi = chi.max(m);
    }
    let (frame, half) = oriented(pts, order, r);
    nodes.push(Node {
        lo: lo - Vector::splat(r),
        hi: hi + Vector::splat(r),
        frame,
        half,
        start: start as u32,
        len: order.len() as u32,
        left: 0,
        right: 0,
    });
    if order.len() <= LEAF {
        return id;
    }
    let ext = chi - clo;
    let axis = if ext.x >= ext.y && ext.x >= ext.z {
        0
    } else if ext.y >= ext.z {
        1
    } else {
        2
    };
    let centre = |k: u32| {
        let [a, b, c] = pts[k as usize];
        (a.min(b).min(c) + a.max(b).max(c))[axis]
    };
    let mid = order.len() / 2;
    order.select_nth_unstable_by(mid, |a, b| centre(*a).total_cmp(&centre(*b)));
    let (left, right) = order.split_at_mut(mid);
    let l = build(pts, r, left, start, nodes);
    let rt = build(pts, r, right, start + mid, nodes);
    nodes[id as usize].left = l;
    nodes[id as usize].right = rt;
    id
}

/// A node pair on the heap: the smallest bound first, and of equal bounds (overlapping
/// boxes, bound 0) the smaller pair, so where parts overlap the search dives to the
/// triangles first and stops at the first pair that meets.
struct Item(f64, f64, u32, u32);

impl PartialEq for Item {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Item {}
impl PartialOrd for Item {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Item {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0).then(o.1.total_cmp(&self.1))
    }
}

/// The gap of the boxes `[lo, hi]` and `(c, e)` (centre, half extents).
fn gap(lo: Vector, hi: Vector, c: Vector, e: Vector) -> f64 {
    ((lo - (c + e)).max((c - e) - hi))
        .max(Vector::ZERO)
        .length()
}

/// The closest pair of items of two trees, the second at `pos12` in the first's frame,
/// when their distance is at most `cutoff`: `(distance, (k1, k2))`.
/// `item_distance(k1, k2, best)` is the distance of two items, or `None` when it is known to
/// be more than `best`.
pub fn closest(
    a: &Tree,
    b: &Tree,
    pos12: &Pose,
    cutoff: f64,
    item_distance: impl Fn(u32, u32, f64) -> Option<f64>,
) -> Option<(f64, (u32, u32))> {
    if a.nodes.is_empty() || b.nodes.is_empty() {
        return None;
    }
    let r = Mat3::from_quat(pos12.rotation);
    let abs = Mat3::from_cols(r.x_axis.abs(), r.y_axis.abs(), r.z_axis.abs());
    let mut best = cutoff;
    // The bound of node `i` of `a` and node `j` of `b` when it is at most `best`: the
    // axis-aligned gap first, then the oriented boxes' distance; and the pair's size.
    let bound = |i: u32, j: u32, best: f64| {
        let (na, nb) = (&a.nodes[i as usize], &b.nodes[j as usize]);
        let c = pos12.transform_point((nb.lo + nb.hi) * 0.5);
        let e = abs * ((nb.hi - nb.lo) * 0.5);
        let g = gap(na.lo, na.hi, c, e);
        if g > best {
            return None;
        }
        let rel = na.frame.inv_mul(&(*pos12 * nb.frame));
        let d =
            distance_support_map_support_map(&rel, &Cuboid::new(na.half), &Cuboid::new(nb.half));
        let g = g.max(d);
        (g <= best).then(|| (g, (na.hi - na.lo).length() + 2.0 * e.length()))
    };
    let mut found: Option<(f64, (u32, u32))> = None;
    let mut heap = BinaryHeap::new();
    if let Some((g, s)) = bound(0, 0, best) {
        heap.push(Item(g, s, 0, 0));
    }
    while let Some(Item(g, _, i, j)) = heap.pop() {
        if g > best || found.is_some_and(|(d, _)| g >= d) {
            break;
        }
        let (na, nb) = (&a.nodes[i as usize], &b.nodes[j as usize]);
        match (na.is_leaf(), nb.is_leaf()) {
            (true, true) => {
                for &t1 in &a.order[na.start as usize..(na.start + na.len) as usize] {
                    for &t2 in &b.order[nb.start as usize..(nb.start + nb.len) as usize] {
                        let Some(d) = item_distance(t1, t2, best) else {
                            continue;
                        };
                        if d <= best && found.is_none_or(|(fd, _)| d < fd) {
                            best = d;
                            found = Some((d, (t1, t2)));
                        }
                    }
                }
                if best == 0.0 && found.is_some() {
                    break;
                }
            }
            (leaf_a, leaf_b) => {
                // Open the inner node with the larger box (the other when it is a leaf).
                let size = |n: &Node| (n.hi - n.lo).length_squared();
                let split_a = !leaf_a && (leaf_b || size(na) >= size(nb));
                let children = if split_a {
                    [(na.left, j), (na.right, j)]
                } else {
                    [(i, nb.left), (i, nb.right)]
                };
                for (ci, cj) in children {
                    if let Some((g, s)) = bound(ci, cj, best) {
                        heap.push(Item(g, s, ci, cj));
                    }
                }
            }
        }
    }
    found
}
