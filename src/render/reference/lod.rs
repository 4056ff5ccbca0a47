//! Texture level of detail: a material's maps sampled over a surfel's analytic footprint,
//! and the levels another renderer, estimating the footprint its own way, may sample.

use std::sync::Arc;

use glam::{DVec2, DVec3};

use super::context::Knowledge;
use crate::scene::{Material, Texture};

/// How much a texture's level of detail may differ between the reference's analytic
/// footprint and the GPU's estimate before the two may sample different levels: levels of
/// detail within this of magnification (0) or of the last level count as deciding.
const LOD_MARGIN: f64 = 0.5;

/// How a texture coordinate changes across the screen at a surfel: its derivatives along
/// x and y, per pixel (the analytic footprint the maps are filtered over).
#[derive(Clone, Copy, Debug)]
pub(super) struct Footprint {
    pub(super) du_dx: DVec2,
    pub(super) du_dy: DVec2,
}

/// A material with its maps applied at a surfel.
pub(super) struct Textured {
    pub(super) material: Material,
    /// Where a texture's level of detail decides the colour (another renderer may choose
    /// another level): the material at the levels it may choose instead
    /// ([`lod_shifts`]), none unless the render keeps them.
    pub(super) levels: Option<Vec<Material>>,
    /// Whether a nearest-filtered map was read at a texel's edge (another renderer may
    /// read the texel beside).
    pub(super) texel_edge: bool,
}

/// `material` with its maps sampled at `uv` over `footprint`.
pub(super) fn textured<K: Knowledge>(
    material: &Material,
    textures: &[Arc<Texture>],
    uv: DVec2,
    footprint: Footprint,
) -> Textured {
    let (m, lod, texel_edge) = mapped(material, textures, uv, footprint, 0.0);
    let levels = lod.map(|lod| match K::KEEPS {
        true => lod_shifts(lod)
            .into_iter()
            .map(|shift| mapped(material, textures, uv, footprint, shift).0)
            .collect(),
        false => Vec::new(),
    });
    Textured { material: m, levels, texel_edge }
}

/// The shifts of level of detail from the reference's `lod` that another renderer may
/// sample at: a level either way (a GPU estimates the footprint from 2x2-pixel
/// differences), and the whole levels between, where trilinear filtering's colour turns.
fn lod_shifts(lod: f64) -> Vec<f64> {
    let whole = ((lod - 1.0).ceil() as i64..=(lod + 1.0).floor() as i64).map(|k| k as f64 - lod);
    [-1.0, 1.0].into_iter().chain(whole).filter(|&s| s != 0.0).collect()
}

/// `material` with its maps applied at the surfel (docs/shading-notes.md, "Textures": the
/// diffuse map's colour multiplies ambient and diffuse, the specular map's the specular),
/// sampled over the footprint scaled by `2^shift` (`shift` levels of detail up); and the
/// level of detail of its first map whose level decides the colour, and whether a
/// nearest-filtered map was read at a texel's edge.
fn mapped(
    material: &Material,
    textures: &[Arc<Texture>],
    uv: DVec2,
    footprint: Footprint,
    shift: f64,
) -> (Material, Option<f64>, bool) {
    let Footprint { du_dx, du_dy } = footprint;
    let mut m = material.clone();
    let st = m.map_uv(uv);
    let scale = shift.exp2();
    let (dx, dy) = (m.map_uv_vector(du_dx) * scale, m.map_uv_vector(du_dy) * scale);
    let mut deciding: Option<f64> = None;
    let mut texel_edge = false;
    let mut sample = |map: Option<usize>| {
        map.map(|i| {
            let texture = &textures[i];
            let s = texture.sample_filtered(st, (dx, dy), material.wrap, material.filter);
            texel_edge |= s.near_texel_edge;
            let last = (texture.levels.len() - 1) as f64;
            if s.lod > -LOD_MARGIN && s.lod < last + LOD_MARGIN && last > 0.0 {
                deciding.get_or_insert(s.lod);
            }
            s.color
        })
    };
    // A metallic-roughness map replaces the colours and exponent first (its texels as
    // stored: the texture is data).
    if let Some(mr) = material.metal_rough {
        let texel = sample(Some(mr.map)).unwrap_or(DVec3::ONE);
        mr.apply(&mut m, texel);
    }
    let (diffuse, specular) = (sample(material.diffuse_map), sample(material.specular_map));
    if let Some(t) = sample(material.emissive_map) {
        m.emissive *= t;
    }
    if let Some(t) = diffuse {
        m.ambient *= t;
        m.diffuse *= t;
    }
    if let Some(t) = specular {
        m.specular *= t;
    }
    (m, deciding, texel_edge)
}
