//! Shading a surfel: its attributes interpolated on its triangle, its material's vertex
//! colours and maps, and the light that reaches it (the lighting model itself is in
//! `shading`), with what another correct renderer may show there instead.

use glam::{DVec2, DVec3};

use super::context::{Knowledge, SceneFrame};
use super::geometry::{barycentrics, faces_eye, ScreenTriangle, Triangles};
use super::image::ColorRange;
use super::lod::{textured, Footprint};
use super::shading::{self, safe_normalize, Surfel};
use super::shadows::Shadows;
use crate::scene::LightState;
use crate::scene::Material;

/// What one surfel's shading found besides its colour.
#[derive(Clone, Copy, Default)]
pub(super) struct Shaded {
    pub(super) color: DVec3,
    pub(super) near_discontinuity: bool,
    pub(super) lod_dependent: bool,
    pub(super) shadow_edge: bool,
    pub(super) shadowed: bool,
    /// The colours another correct renderer may give the surfel, where it may give
    /// another: near a shadow's edge, from the lights whose edge it is taken off to them
    /// on; where a texture's level decides, at the other levels it may sample.
    pub(super) range: Option<ColorRange>,
}

/// Shades screen triangle `tri` at screen point `p` (perspective-correct attributes); also
/// says whether the surfel is near a discontinuity of the lighting, and whether a
/// texture's level of detail decides it.
pub(super) fn shade_at<K: Knowledge>(
    at: SceneFrame,
    triangles: Triangles,
    tri: &ScreenTriangle,
    p: DVec2,
    shadows: &Shadows,
) -> Shaded {
    let SceneFrame { scene, frame } = at;
    let material = &scene.materials[frame.objects[tri.object as usize].material];
    let (key, world) = (triangles.key(tri.object, tri.triangle), triangles.of(tri));
    let eye = frame.camera.position;
    let (bary, bary_dx, bary_dy) = barycentrics(tri, p);
    let interpolate = |v: &[DVec3; 3]| v[0] * bary.x + v[1] * bary.y + v[2] * bary.z;
    let position = interpolate(&world.position);
    let [p0, p1, p2] = world.position;
    let face = safe_normalize((p1 - p0).cross(p2 - p0), DVec3::Y);
    let normal = safe_normalize(interpolate(&world.normal), face);
    // A double-sided material lights a back face with the flipped normal.
    let model = &frame.objects[tri.object as usize].model;
    let flip = material.sides == crate::scene::Sides::Two && !faces_eye(world, eye, model);
    let normal = if flip { -normal } else { normal };
    let view = safe_normalize(eye - position, normal);
    let surfel = Surfel { position, normal, view };
    // Vertex colours replace the diffuse colour, interpolated like the normal.
    let vertex_colored;
    let material = if material.vertex_colors {
        vertex_colored = Material { diffuse: interpolate(&world.color), ..material.clone() };
        &vertex_colored
    } else {
        material
    };
    let uv_of = |b: DVec3| world.uv[0] * b.x + world.uv[1] * b.y + world.uv[2] * b.z;
    let maps = || (uv_of(bary), Footprint { du_dx: uv_of(bary_dx), du_dy: uv_of(bary_dy) });
    shade_surfel::<K>(at, material, &surfel, Face { normal: face, key }, shadows, maps)
}

/// `material` lit at `surfel` on `face`; its maps, where it has any, sampled at the
/// texture coordinate and over the footprint `maps` gives (asked only then).
pub(super) fn shade_surfel<K: Knowledge>(
    at: SceneFrame,
    material: &Material,
    surfel: &Surfel,
    face: Face,
    shadows: &Shadows,
    maps: impl FnOnce() -> (DVec2, Footprint),
) -> Shaded {
    let frame = at.frame;
    let lit = Lit { lights: &frame.lights, ambient: frame.ambient, shadows };
    if !material.is_textured() {
        return lighting(lit, Surface { material, levels: None }, surfel, face);
    }
    let (uv, footprint) = maps();
    let mapped = textured::<K>(material, &at.scene.textures, uv, footprint);
    let surface = Surface { material: &mapped.material, levels: mapped.levels.as_deref() };
    let mut shaded = lighting(lit, surface, surfel, face);
    shaded.near_discontinuity |= mapped.texel_edge;
    shaded
}

/// The lights a surfel is lit by: the frame's lights, the scene's ambient term, the traced
/// shadows (which also say which lights can reach it).
#[derive(Clone, Copy)]
pub(super) struct Lit<'a> {
    pub(super) lights: &'a [LightState],
    pub(super) ambient: DVec3,
    pub(super) shadows: &'a Shadows,
}

/// A surfel's material with its maps applied, and where a texture's level of detail
/// decides the colour, the material at the other levels another renderer may sample (none
/// where the render does not keep them).
#[derive(Clone, Copy)]
pub(super) struct Surface<'a> {
    pub(super) material: &'a Material,
    pub(super) levels: Option<&'a [Material]>,
}

/// The triangle a surfel lies on: its unit face normal, and its key among the frame's
/// triangles (`u32::MAX` for an exact surface, which is its own face).
#[derive(Clone, Copy)]
pub(super) struct Face {
    pub(super) normal: DVec3,
    pub(super) key: u32,
}

/// The light at a surfel of `surface` on `face`: its colour, whether it is near a
/// discontinuity of the lighting or a shadow's edge, and whether it is in a shadow. Only
/// the lights that can reach the surfel are visited.
pub(super) fn lighting(lit: Lit, surface: Surface, surfel: &Surfel, face: Face) -> Shaded {
    let Lit { lights, ambient: scene_ambient, shadows } = lit;
    let Surface { material, levels } = surface;
    let Face { normal: face, key } = face;
    let reaching = shadows.reach.at(surfel.position);
    let near = shading::near_edge(material, surfel)
        || reaching
            .iter()
            .any(|&i| shading::near_discontinuity(&lights[i as usize], material, surfel));
    let (visible, edges, shadowed) = shadows.visibility(lights, surfel, face, key);
    let shade = |v: &[f64], m| shading::shade(lights, reaching, v, scene_ambient, m, surfel);
    let color = shade(&visible, material);
    let mut range = ColorRange { low: color, high: color };
    // The colour is linear in each light's visibility, so whatever share of those lights a
    // GPU's (filtered) map lets through, its colour lies between these two.
    if !edges.is_empty() {
        let (mut off, mut on) = (visible.clone(), visible.clone());
        for &i in &edges {
            (off[i as usize], on[i as usize]) = (0.0, 1.0);
        }
        range = range.with(shade(&off, material)).with(shade(&on, material));
    }
    for other in levels.into_iter().flatten() {
        range = range.with(shade(&visible, other));
    }
    Shaded {
        color,
        near_discontinuity: near,
        lod_dependent: levels.is_some(),
        shadow_edge: !edges.is_empty(),
        shadowed,
        range: (range.low != color || range.high != color).then_some(range),
    }
}
