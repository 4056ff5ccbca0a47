//! Shadow rays traced in f64: the shadow-casting triangles of a frame in a bounding volume
//! hierarchy, and whether a segment from a surfel towards a light hits one of them.

use glam::DVec3;

/// Triangles a leaf holds at most.
const LEAF: usize = 4;

struct Node {
    lo: DVec3,
    hi: DVec3,
    /// A leaf: `first..first + count` of `order`; else `first` is the right child (the
    /// left one follows this node).
    first: u32,
    count: u32,
}

/// The triangles that cast shadows, each with its key (its index among the frame's
/// triangles), in a bounding volume hierarchy.
pub struct Occluders {
    triangles: Vec<[DVec3; 3]>,
    keys: Vec<u32>,
    order: Vec<u32>,
    nodes: Vec<Node>,
}

impl Occluders {
    pub fn new(items: Vec<(u32, [DVec3; 3])>) -> Self {
        let (keys, triangles): (Vec<u32>, Vec<[DVec3; 3]>) = items.into_iter().unzip();
        let mut occluders = Occluders {
            order: (0..triangles.len() as u32).collect(),
            triangles,
            keys,
            nodes: Vec::new(),
        };
        if !occluders.triangles.is_empty() {
            let centres: Vec<DVec3> =
                occluders.triangles.iter().map(|t| (t[0] + t[1] + t[2]) / 3.0).collect();
            let n = occluders.order.len();
            occluders.build(&centres, 0, n);
        }
        occluders
    }

    /// Builds the node over `order[start..end]`: split at the median of the centres along
    /// the longest axis of their bounds.
    fn build(&mut self, centres: &[DVec3], start: usize, end: usize) -> usize {
        let (lo, hi) = self.order[start..end].iter().fold(
            (DVec3::INFINITY, DVec3::NEG_INFINITY),
            |(lo, hi), &i| {
                let t = &self.triangles[i as usize];
                (lo.min(t[0]).min(t[1]).min(t[2]), hi.max(t[0]).max(t[1]).max(t[2]))
            },
        );
        let index = self.nodes.len();
        self.nodes.push(Node { lo, hi, first: start as u32, count: (end - start) as u32 });
        if end - start <= LEAF {
            return index;
        }
        let (clo, chi) = self.order[start..end]
            .iter()
            .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), &i| {
                (lo.min(centres[i as usize]), hi.max(centres[i as usize]))
            });
        let extent = chi - clo;
        let axis = if extent.x >= extent.y && extent.x >= extent.z {
            0
        } else if extent.y >= extent.z {
            1
        } else {
            2
        };
        let mid = (start + end) / 2;
        self.order[start..end].select_nth_unstable_by(mid - start, |&a, &b| {
            centres[a as usize][axis].total_cmp(&centres[b as usize][axis])
        });
        self.build(centres, start, mid);
        let right = self.build(centres, mid, end);
        self.nodes[index].first = right as u32;
        self.nodes[index].count = 0;
        index
    }

    /// Whether the segment from `origin` along the unit `direction`, for `t` in
    /// `(t_min, t_max)`, hits a triangle other than the one keyed `skip` (the surfel's own).
    pub fn blocked(
        &self,
        origin: DVec3,
        direction: DVec3,
        t_min: f64,
        t_max: f64,
        skip: u32,
    ) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let inverse = direction.recip();
        let mut stack = vec![0usize];
        while let Some(at) = stack.pop() {
            let node = &self.nodes[at];
            if !slab(node.lo, node.hi, origin, inverse, t_max) {
                continue;
            }
            if node.count > 0 {
                let range = node.first as usize..(node.first + node.count) as usize;
                for &i in &self.order[range] {
                    if self.keys[i as usize] == skip {
                        continue;
                    }
                    if let Some(t) = intersect(&self.triangles[i as usize], origin, direction) {
                        if t > t_min && t < t_max {
                            return true;
                        }
                    }
                }
            } else {
                stack.push(at + 1);
                stack.push(node.first as usize);
            }
        }
        false
    }
}

/// Whether the ray meets the box for some `t` in `[0, t_max]`.
fn slab(lo: DVec3, hi: DVec3, origin: DVec3, inverse: DVec3, t_max: f64) -> bool {
    let a = (lo - origin) * inverse;
    let b = (hi - origin) * inverse;
    // NaN (0 * inf, a ray in the box's plane) counts as inside: keep the box.
    let near = a.min(b);
    let far = a.max(b);
    let enter = [near.x, near.y, near.z].into_iter().filter(|v| !v.is_nan()).fold(0.0, f64::max);
    let leave = [far.x, far.y, far.z].into_iter().filter(|v| !v.is_nan()).fold(t_max, f64::min);
    enter <= leave
}

/// Möller-Trumbore: the ray parameter where it crosses the triangle (either face, edges
/// included), if it does.
fn intersect(t: &[DVec3; 3], origin: DVec3, direction: DVec3) -> Option<f64> {
    let e1 = t[1] - t[0];
    let e2 = t[2] - t[0];
    let p = direction.cross(e2);
    let det = e1.dot(p);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let inv = 1.0 / det;
    let s = origin - t[0];
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = direction.dot(q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    Some(e2.dot(q) * inv)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(y: f64, key: u32) -> Vec<(u32, [DVec3; 3])> {
        let p = |x: f64, z: f64| DVec3::new(x, y, z);
        vec![
            (key, [p(-1.0, -1.0), p(1.0, -1.0), p(1.0, 1.0)]),
            (key + 1, [p(-1.0, -1.0), p(1.0, 1.0), p(-1.0, 1.0)]),
        ]
    }

    #[test]
    fn a_square_blocks_the_rays_through_it_and_no_others() {
        let mut items = square(1.0, 0);
        // Many small far triangles, so the hierarchy has depth.
        for k in 0..200 {
            let x = 10.0 + k as f64;
            items.push((
                2 + k,
                [DVec3::new(x, 0.0, 0.0), DVec3::new(x + 0.5, 0.0, 0.0), DVec3::new(x, 0.5, 0.0)],
            ));
        }
        let o = Occluders::new(items);
        let up = DVec3::Y;
        assert!(o.blocked(DVec3::ZERO, up, 1e-9, f64::INFINITY, u32::MAX));
        assert!(o.blocked(DVec3::new(0.99, 0.0, -0.99), up, 1e-9, f64::INFINITY, u32::MAX));
        assert!(!o.blocked(DVec3::new(1.01, 0.0, 0.0), up, 1e-9, f64::INFINITY, u32::MAX));
        // The segment ends before the square (a point light below it).
        assert!(!o.blocked(DVec3::ZERO, up, 1e-9, 0.99, u32::MAX));
        // Rays going away from it.
        assert!(!o.blocked(DVec3::ZERO, -up, 1e-9, f64::INFINITY, u32::MAX));
        // A surfel on the square itself is not shadowed by its own triangle.
        assert!(!o.blocked(DVec3::new(0.5, 1.0, -0.2), up, 1e-9, f64::INFINITY, 0));
        // The far triangles block along -Z through them.
        assert!(o.blocked(DVec3::new(50.1, 0.1, 5.0), DVec3::NEG_Z, 1e-9, f64::INFINITY, u32::MAX));
        assert!(!o.blocked(
            DVec3::new(50.8, 0.4, 5.0),
            DVec3::NEG_Z,
            1e-9,
            f64::INFINITY,
            u32::MAX
        ));
    }

    #[test]
    fn no_triangles_block_nothing() {
        let o = Occluders::new(Vec::new());
        assert!(!o.blocked(DVec3::ZERO, DVec3::Y, 0.0, f64::INFINITY, 0));
    }
}
