//! The reference's traced shadows: one ray per surfel and casting light through a BVH of
//! the casting triangles (`occluders`) and the casting exact quadrics, and the pixels near
//! a shadow's edge, where the GPU's shadow maps may decide otherwise.

use glam::DVec3;

use super::context::SceneFrame;
use super::exact::Exact;
use super::geometry::{triangles_of, Triangles};
use super::occluders::Occluders;
use super::reach::Reach;
use super::shading::{self, Surfel};
use crate::scene::LightState;

/// A frame's traced shadows: its shadow-casting triangles, and each casting light's views
/// (whose texel sizes say how far from a shadow's edge the GPU may disagree).
pub(super) struct Shadows {
    pub(super) occluders: Occluders,
    /// The exact objects that cast shadows.
    pub(super) exact: Vec<Exact>,
    /// For each light of the frame, its shadow maps' views when it casts.
    pub(super) views: Vec<Option<crate::render::shadow_views::LightShadow>>,
    /// The lights that can reach each point (all of them but where many have a range).
    pub(super) reach: Reach,
}

/// How far from a point whose traced shadow differs a pixel counts as a shadow edge: the
/// filter's reach (2 texels for PCF: bilinear taps a texel apart; half a texel hard), plus the light's biases, in texels
/// of its map, spread by 1 / N.L (at most 1 / [`MIN_STRETCH`]) where the map falls
/// obliquely.
pub(super) const EDGE_TEXELS: f64 = 2.0;
/// The smallest N.L the edge margin is spread by: a map's texel on a receiver grazed at
/// angle `a` is `1 / sin(a)` texels long.
pub(super) const MIN_STRETCH: f64 = 0.05;
/// Below this `|face normal . L|`, a surfel counts as on its shadow terminator.
pub(super) const TERMINATOR: f64 = 0.02;

impl Shadows {
    pub(super) fn new(at: SceneFrame, aspect: f64, triangles: Triangles, exact: &[Exact]) -> Self {
        let SceneFrame { scene, frame } = at;
        let casting = crate::render::shadow_views::shadow_views(scene, frame, aspect);
        let mut views = vec![None; frame.lights.len()];
        let mut items = Vec::new();
        if !casting.is_empty() {
            for (i, object) in frame.objects.iter().enumerate() {
                if !object.casts_shadows {
                    continue;
                }
                let first = triangles.key(i as u32, 0);
                let count = triangles_of(frame.mesh(&scene.meshes, object.mesh), object.part);
                for key in first..first + count {
                    items.push((key, triangles.world[key as usize].position));
                }
            }
        }
        for light in casting {
            let index = light.light;
            views[index] = Some(light);
        }
        let any_casting = views.iter().any(Option::is_some);
        let casting_exact = exact
            .iter()
            .filter(|e| any_casting && frame.objects[e.object as usize].casts_shadows)
            .cloned()
            .collect();
        let occluders = Occluders::new(items);
        Shadows { occluders, exact: casting_exact, views, reach: Reach::new(&frame.lights) }
    }

    /// Whether the traced shadow ray from `p` (on triangle `key`) to `light` is blocked.
    pub(super) fn blocked(&self, light: &LightState, p: DVec3, key: u32) -> bool {
        let Some((l, distance)) = shading::to_light(light, p) else { return false };
        let t_min = 1e-9 * (1.0 + p.abs().max_element());
        let t_max = distance * (1.0 - 1e-12);
        self.occluders.blocked(p, l, t_min, t_max, key)
            || self.exact.iter().any(|e| e.blocks(p, l, t_min, t_max))
    }

    /// For each light, how much of it reaches the surfel (1 or 0), the lights whose
    /// shadow's edge the surfel is near (ascending), and whether any light's shadow falls
    /// on it.
    /// `face` is the unit normal of the surfel's triangle: where it faces away from a light
    /// that the interpolated normal faces, the triangle shadows its own surfel (the
    /// "shadow terminator" of a faceted surface), which no shadow map resolves, so that is an
    /// edge too.
    pub(super) fn visibility(
        &self,
        lights: &[LightState],
        s: &Surfel,
        face: DVec3,
        key: u32,
    ) -> (Vec<f64>, Vec<u32>, bool) {
        let mut visible = vec![1.0; lights.len()];
        let (mut edges, mut shadowed) = (Vec::new(), false);
        for &i in self.reach.at(s.position) {
            let (i, light) = (i as usize, &lights[i as usize]);
            let Some(shadow) = &self.views[i] else { continue };
            let Some((l, _)) = shading::to_light(light, s.position) else { continue };
            let n_dot_l = s.normal.dot(l);
            if n_dot_l <= 0.0 {
                continue; // no direct light to take away
            }
            let here = self.blocked(light, s.position, key);
            visible[i] = if here { 0.0 } else { 1.0 };
            shadowed |= here;
            if face.dot(l).abs() < TERMINATOR || face.dot(l) * n_dot_l < 0.0 {
                edges.push(i as u32);
                continue;
            }
            // The ring of points around the surfel, in its tangent plane, at the distance
            // the map may be off by.
            let view = shadow.view_for(s.position, light.position);
            let settings = shadow.settings;
            let texels = EDGE_TEXELS + settings.constant_bias + settings.slope();
            let radius = texels * view.texel_at(s.position) / n_dot_l.max(MIN_STRETCH);
            let u = s.normal.any_orthonormal_vector();
            let v = s.normal.cross(u);
            let near_edge = (0..8).any(|k| {
                let angle = k as f64 * std::f64::consts::FRAC_PI_4;
                let q = s.position + radius * (angle.cos() * u + angle.sin() * v);
                self.blocked(light, q, key) != here
            });
            if near_edge {
                edges.push(i as u32);
            }
        }
        (visible, edges, shadowed)
    }
}
