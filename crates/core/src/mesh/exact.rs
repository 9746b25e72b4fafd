//! Closed-form distances between triangles and segments (Ericson, *Real-Time Collision
//! Detection*, §5.1): a point and a triangle, two segments, a segment and a triangle, two
//! triangles. Exact in f64 and about five times cheaper than GJK on the same pair, which is
//! what a mesh query spends most of its time on.

use parry3d_f64::math::Vector;

/// The closest point of the segment `p → q` to `x`.
fn on_segment(x: Vector, p: Vector, q: Vector) -> Vector {
    let d = q - p;
    let len2 = d.length_squared();
    if len2 == 0.0 {
        return p;
    }
    p + d * ((x - p).dot(d) / len2).clamp(0.0, 1.0)
}

/// The closest point of the triangle `a b c` to `p` (a degenerate triangle as its edges).
pub fn point_triangle(p: Vector, a: Vector, b: Vector, c: Vector) -> Vector {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let sum = va + vb + vc;
    if sum.abs() <= f64::MIN_POSITIVE || sum.is_nan() {
        // No area: the nearest of the three edges.
        let e = [
            on_segment(p, a, b),
            on_segment(p, b, c),
            on_segment(p, c, a),
        ];
        return e
            .into_iter()
            .min_by(|x, y| x.distance_squared(p).total_cmp(&y.distance_squared(p)))
            .unwrap_or(a);
    }
    let (v, w) = (vb / sum, vc / sum);
    a + ab * v + ac * w
}

/// The closest points of the segments `p1 → q1` and `p2 → q2`.
pub fn segment_segment(p1: Vector, q1: Vector, p2: Vector, q2: Vector) -> (Vector, Vector) {
    let (d1, d2, r) = (q1 - p1, q2 - p2, p1 - p2);
    let (a, e, f) = (d1.length_squared(), d2.length_squared(), d2.dot(r));
    let eps = 1e-300;
    let (s, t);
    if a <= eps && e <= eps {
        return (p1, p2);
    }
    if a <= eps {
        s = 0.0;
        t = (f / e).clamp(0.0, 1.0);
    } else {
        let c = d1.dot(r);
        if e <= eps {
            t = 0.0;
            s = (-c / a).clamp(0.0, 1.0);
        } else {
            let b = d1.dot(d2);
            let denom = a * e - b * b;
            let s0 = if denom > 0.0 {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let t0 = (b * s0 + f) / e;
            if t0 < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t0 > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            } else {
                t = t0;
                s = s0;
            }
        }
    }
    (p1 + d1 * s, p2 + d2 * t)
}

/// Möller–Trumbore: where the line `o + s d` crosses the triangle `a b c`, as its `s`
/// (`None` when it passes by or runs parallel).
pub fn crossing(o: Vector, d: Vector, a: Vector, b: Vector, c: Vector) -> Option<f64> {
    let (e1, e2) = (b - a, c - a);
    let h = d.cross(e2);
    let det = e1.dot(h);
    if det.abs() < 1e-300 {
        return None;
    }
    let inv = 1.0 / det;
    let s = o - a;
    let u = s.dot(h) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = d.dot(q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    Some(e2.dot(q) * inv)
}

/// Whether the segment `p → q` meets the triangle `a b c`.
fn segment_crosses(p: Vector, q: Vector, a: Vector, b: Vector, c: Vector) -> bool {
    crossing(p, q - p, a, b, c).is_some_and(|s| (0.0..=1.0).contains(&s))
}

/// The closest points of the segment `p → q` and the triangle `t` (one point twice where
/// they meet).
pub fn segment_triangle(p: Vector, q: Vector, t: [Vector; 3]) -> (Vector, Vector) {
    let [a, b, c] = t;
    if segment_crosses(p, q, a, b, c) {
        // Where it crosses: the closest point of the triangle to the segment's line there.
        let n = (b - a).cross(c - a);
        let denom = n.dot(q - p);
        let x = if denom.abs() > 1e-300 {
            p + (q - p) * (n.dot(a - p) / denom)
        } else {
            p
        };
        return (x, x);
    }
    let mut best = (p, point_triangle(p, a, b, c));
    let mut consider = |x: Vector, y: Vector| {
        if x.distance_squared(y) < best.0.distance_squared(best.1) {
            best = (x, y);
        }
    };
    consider(q, point_triangle(q, a, b, c));
    for (e0, e1) in [(a, b), (b, c), (c, a)] {
        let (x, y) = segment_segment(p, q, e0, e1);
        consider(x, y);
    }
    best
}

/// The closest points of two triangles (one point twice where they meet).
pub fn triangle_triangle(t1: [Vector; 3], t2: [Vector; 3]) -> (Vector, Vector) {
    let edges = |t: &[Vector; 3]| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])];
    // They can meet only where each one's corners are not all strictly on one side of the
    // other's plane.
    let apart = |t: &[Vector; 3], u: &[Vector; 3]| {
        let n = (t[1] - t[0]).cross(t[2] - t[0]);
        let s = u.map(|p| n.dot(p - t[0]));
        (s[0] > 0.0 && s[1] > 0.0 && s[2] > 0.0) || (s[0] < 0.0 && s[1] < 0.0 && s[2] < 0.0)
    };
    if !apart(&t1, &t2) && !apart(&t2, &t1) {
        for (p, q) in edges(&t1) {
            if segment_crosses(p, q, t2[0], t2[1], t2[2]) {
                let (x, _) = segment_triangle(p, q, t2);
                return (x, x);
            }
        }
        for (p, q) in edges(&t2) {
            if segment_crosses(p, q, t1[0], t1[1], t1[2]) {
                let (x, _) = segment_triangle(p, q, t1);
                return (x, x);
            }
        }
    }
    let mut best = (t1[0], point_triangle(t1[0], t2[0], t2[1], t2[2]));
    let mut consider = |x: Vector, y: Vector| {
        if x.distance_squared(y) < best.0.distance_squared(best.1) {
            best = (x, y);
        }
    };
    for v in &t1[1..] {
        consider(*v, point_triangle(*v, t2[0], t2[1], t2[2]));
    }
    for v in &t2 {
        consider(point_triangle(*v, t1[0], t1[1], t1[2]), *v);
    }
    for (p1, q1) in edges(&t1) {
        for (p2, q2) in edges(&t2) {
            let (x, y) = segment_segment(p1, q1, p2, q2);
            consider(x, y);
        }
    }
    best
}
