//! A bounding-volume hierarchy over the scene's triangles for point-distance queries, run once per
//! physics step by the viscosity field.

use glam::Vec3;

use crate::Bounds;

const LEAF_SIZE: usize = 8;

#[derive(Clone, Debug)]
struct Node {
    bounds: Bounds,
    /// Leaf: triangles `start..start + count`; inner: children at `start` and `start + 1`.
    start: u32,
    count: u32,
}

/// Triangles sorted into a tree of boxes.
#[derive(Clone, Debug, Default)]
pub struct Bvh {
    triangles: Vec<[Vec3; 3]>,
    nodes: Vec<Node>,
}

fn tri_bounds(t: &[Vec3; 3]) -> Bounds {
    let mut b = Bounds::EMPTY;
    t.iter().for_each(|p| b.add(*p));
    b
}

fn box_distance2(b: &Bounds, p: Vec3) -> f32 {
    let d = (b.min - p).max(p - b.max).max(Vec3::ZERO);
    d.length_squared()
}

/// Squared distance from `p` to triangle `abc` (Ericson, Real-Time Collision Detection, 5.1.5).
fn triangle_distance2(p: Vec3, [a, b, c]: &[Vec3; 3]) -> f32 {
    let (ab, ac, ap) = (*b - *a, *c - *a, p - *a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return ap.length_squared();
    }
    let bp = p - *b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return bp.length_squared();
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return (p - (*a + ab * v)).length_squared();
    }
    let cp = p - *c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return cp.length_squared();
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return (p - (*a + ac * w)).length_squared();
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (p - (*b + (*c - *b) * w)).length_squared();
    }
    let denom = 1.0 / (va + vb + vc);
    let (v, w) = (vb * denom, vc * denom);
    (p - (*a + ab * v + ac * w)).length_squared()
}

impl Bvh {
    /// Bytes its triangles and nodes hold.
    #[must_use]
    pub fn memory_bytes(&self) -> usize {
        self.triangles.len() * std::mem::size_of::<[Vec3; 3]>() + self.nodes.len() * std::mem::size_of::<Node>()
    }

    /// Builds the tree (median split on the longest axis).
    #[must_use]
    pub fn build(mut triangles: Vec<[Vec3; 3]>) -> Self {
        triangles.retain(|t| t.iter().all(|p| p.is_finite()));
        let mut bvh = Self { triangles: Vec::new(), nodes: Vec::new() };
        if triangles.is_empty() {
            return bvh;
        }
        bvh.nodes.push(Node { bounds: Bounds::EMPTY, start: 0, count: 0 });
        let n = triangles.len();
        bvh.split(&mut triangles, 0, 0, n);
        bvh.triangles = triangles;
        bvh
    }

    fn split(&mut self, tris: &mut [[Vec3; 3]], node: usize, start: usize, end: usize) {
        let mut bounds = Bounds::EMPTY;
        for t in &tris[start..end] {
            let b = tri_bounds(t);
            bounds.add(b.min);
            bounds.add(b.max);
        }
        self.nodes[node].bounds = bounds;
        let count = end - start;
        if count <= LEAF_SIZE {
            self.nodes[node].start = start as u32;
            self.nodes[node].count = count as u32;
            return;
        }
        let extent = bounds.max - bounds.min;
        let axis = if extent.x >= extent.y && extent.x >= extent.z {
            0
        } else if extent.y >= extent.z {
            1
        } else {
            2
        };
        let mid = start + count / 2;
        let centroid = |t: &[Vec3; 3]| (t[0][axis] + t[1][axis] + t[2][axis]) / 3.0;
        tris[start..end].select_nth_unstable_by(count / 2, |a, b| centroid(a).total_cmp(&centroid(b)));
        let left = self.nodes.len();
        self.nodes.push(Node { bounds: Bounds::EMPTY, start: 0, count: 0 });
        self.nodes.push(Node { bounds: Bounds::EMPTY, start: 0, count: 0 });
        self.nodes[node].start = left as u32;
        self.nodes[node].count = 0;
        self.split(tris, left, start, mid);
        self.split(tris, left + 1, mid, end);
    }

    /// Number of triangles held.
    #[must_use]
    pub fn len(&self) -> usize {
        self.triangles.len()
    }

    /// Whether it holds no triangle.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }

    /// Distance from `p` to the nearest triangle, m; infinity when empty or `p` is not finite.
    #[must_use]
    pub fn distance(&self, p: Vec3) -> f32 {
        if self.nodes.is_empty() || !p.is_finite() {
            return f32::INFINITY;
        }
        let mut best = f32::INFINITY;
        let mut stack = [0u32; 64];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            if box_distance2(&node.bounds, p) >= best {
                continue;
            }
            if node.count > 0 {
                for t in &self.triangles[node.start as usize..(node.start + node.count) as usize] {
                    best = best.min(triangle_distance2(p, t));
                }
            } else if top + 2 <= stack.len() {
                // Visit the nearer child first so the bound tightens early.
                let (a, b) = (node.start, node.start + 1);
                let da = box_distance2(&self.nodes[a as usize].bounds, p);
                let db = box_distance2(&self.nodes[b as usize].bounds, p);
                let (near, far) = if da <= db { (a, b) } else { (b, a) };
                stack[top] = far;
                stack[top + 1] = near;
                top += 2;
            }
        }
        best.sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_brute_force() {
        let mut tris = Vec::new();
        let mut seed = 1u32;
        let mut rnd = || {
            seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (seed >> 8) as f32 / (1u32 << 24) as f32 * 20.0 - 10.0
        };
        for _ in 0..500 {
            let a = Vec3::new(rnd(), rnd(), rnd());
            tris.push([a, a + Vec3::new(rnd(), rnd(), rnd()) * 0.1, a + Vec3::new(rnd(), rnd(), rnd()) * 0.1]);
        }
        let bvh = Bvh::build(tris.clone());
        for _ in 0..200 {
            let p = Vec3::new(rnd(), rnd(), rnd()) * 1.5;
            let brute = tris.iter().map(|t| triangle_distance2(p, t)).fold(f32::INFINITY, f32::min).sqrt();
            assert!((bvh.distance(p) - brute).abs() < 1e-5, "{} vs {brute}", bvh.distance(p));
        }
        assert_eq!(Bvh::default().distance(Vec3::ZERO), f32::INFINITY);
    }

    #[test]
    fn distance_to_a_unit_triangle() {
        let t = [Vec3::ZERO, Vec3::X, Vec3::Y];
        assert!((triangle_distance2(Vec3::new(0.2, 0.2, 3.0), &t) - 9.0).abs() < 1e-6);
        assert!((triangle_distance2(Vec3::new(-1.0, 0.0, 0.0), &t) - 1.0).abs() < 1e-6);
        assert!((triangle_distance2(Vec3::new(1.0, 1.0, 0.0), &t) - 0.5).abs() < 1e-6);
    }
}
