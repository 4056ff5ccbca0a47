//! Phong materials.

use glam::{DVec2, DVec3};

use super::texture::{Filters, Wraps};

/// A texture of the scene: an index into `Scene::textures`.
pub type TextureId = usize;

/// Which sides of a triangle a material shows, and how (docs/shading-notes.md, "Back
/// faces"). Front faces are counter-clockwise, or clockwise under a mirroring (negative
/// determinant) model matrix, as glTF defines them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Sides {
    /// footlight's own rule: both sides, each shaded with the normal as it is.
    #[default]
    Both,
    /// Front faces only; back faces are not drawn (glTF's `doubleSided: false`).
    Front,
    /// Both sides, a back face lit with its normal flipped (glTF's `doubleSided: true`).
    Two,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Shading {
    #[default]
    Phong,
    /// Cartoon shading (docs/shading-notes.md, "Toon shading"): banded diffuse, stepped specular and
    /// darkened silhouettes, with the material's `bands`, `edge` and `edge_color`.
    Toon,
}

/// `Ka, Kd, Ks` in linear RGB and the specular exponent (docs/shading-notes.md, "Lighting").
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub ambient: DVec3,
    pub diffuse: DVec3,
    pub specular: DVec3,
    /// Phong exponent, `>= 0`; `pow(0, 0) = 1`.
    pub shininess: f64,
    pub shading: Shading,
    /// Toon: how many diffuse bands (at least 2).
    pub bands: u32,
    /// Toon: where `N.V` is below this, the colour is multiplied by `edge_color`.
    pub edge: f64,
    pub edge_color: DVec3,
    /// The mesh's vertex colours replace `diffuse` (white where a mesh has none).
    pub vertex_colors: bool,
    /// A custom WGSL shader for this material: an index into the scene's `shaders`.
    pub shader: Option<usize>,
    /// A texture whose colour multiplies `ambient` and `diffuse` (docs/shading-notes.md,
    /// "Textures").
    pub diffuse_map: Option<TextureId>,
    /// A texture whose colour multiplies `specular`.
    pub specular_map: Option<TextureId>,
    /// A texture whose colour multiplies `emissive` (a glTF's emissiveTexture).
    pub emissive_map: Option<TextureId>,
    /// The texture coordinate the maps are read at: `rotate(uv * uv_scale) + uv_offset`,
    /// the rotation `uv_rotation` degrees counter-clockwise (v up); see [`Material::map_uv`].
    /// Degrees, as every angle of the scene (docs/architecture.md): its sine and cosine come
    /// from [`Material::uv_turn`], the one conversion, for both renderers.
    pub uv_scale: DVec2,
    pub uv_offset: DVec2,
    pub uv_rotation: f64,
    pub wrap: Wraps,
    /// How the maps are filtered (glTF's sampler filters; trilinear by default).
    pub filter: Filters,
    /// A glTF metallic-roughness texture: per texel, the colours and exponent of the
    /// metallic and roughness it gives replace `ambient`, `diffuse`, `specular` and
    /// `shininess` before the maps multiply them (docs/scripting.md, "glTF").
    pub metal_rough: Option<MetalRough>,
    /// Light the surface gives off (linear RGB), added to its shaded colour whatever the
    /// lights (docs/shading-notes.md, "Lighting"): a sun, a lamp's bulb, a screen.
    pub emissive: DVec3,
    /// A cut-out: where the diffuse map's alpha is below this, the surface is not there
    /// (docs/shading-notes.md, "Textures"; glTF's alphaMode MASK). Above 1, nowhere.
    pub alpha_cutoff: Option<f64>,
    pub sides: Sides,
}

impl Material {
    /// The toon parameters when the material is toon-shaded: (bands, edge, edge colour).
    pub fn toon(&self) -> Option<(u32, f64, DVec3)> {
        (self.shading == Shading::Toon).then_some((self.bands, self.edge, self.edge_color))
    }

    /// Where the maps are read for texture coordinate `uv`: `R(uv_rotation) * (uv *
    /// uv_scale) + uv_offset` (docs/shading-notes.md, "Textures").
    pub fn map_uv(&self, uv: DVec2) -> DVec2 {
        self.map_uv_vector(uv) + self.uv_offset
    }

    /// [`Material::map_uv`]'s linear part, for a difference of texture coordinates (a
    /// derivative).
    pub fn map_uv_vector(&self, d: DVec2) -> DVec2 {
        let scaled = d * self.uv_scale;
        if self.uv_rotation == 0.0 {
            return scaled;
        }
        let (s, c) = self.uv_turn();
        DVec2::new(c * scaled.x - s * scaled.y, s * scaled.x + c * scaled.y)
    }

    /// The sine and cosine of the maps' rotation, `uv_rotation` in radians: the one place
    /// the degrees are converted.
    pub fn uv_turn(&self) -> (f64, f64) {
        self.uv_rotation.to_radians().sin_cos()
    }

    /// Whether a texture is read: the surface needs its uv.
    pub fn is_textured(&self) -> bool {
        self.diffuse_map.is_some()
            || self.specular_map.is_some()
            || self.emissive_map.is_some()
            || self.metal_rough.is_some()
    }
}

/// A metallic-roughness map and the factors it multiplies: texel blue times `metallic`,
/// green times `roughness`; `base` is the base colour factor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MetalRough {
    pub map: TextureId,
    pub base: DVec3,
    pub metallic: f64,
    pub roughness: f64,
}

/// The largest Phong exponent a metallic-roughness surface becomes (a mirror's roughness 0
/// would be infinite).
pub const MAX_PBR_EXPONENT: f64 = 1000.0;

impl MetalRough {
    /// The Phong colours of metallic `m` and roughness `r` (each in [0, 1]) on base colour
    /// `base`: (diffuse, also the ambient; specular; exponent), by the rule of
    /// docs/scripting.md, "glTF": `Kd = base (1 - m)`, `F0 = 0.04 (1 - m) + base m`,
    /// `n = (2 / alpha^2 - 2) / 4` with `alpha = max(r^2, 0.001)`, at most 1000, and
    /// `Ks = F0 (n + 2) / 2`.
    pub fn phong(base: DVec3, m: f64, r: f64) -> (DVec3, DVec3, f64) {
        let alpha = (r * r).max(1e-3);
        let exponent = ((2.0 / (alpha * alpha) - 2.0) / 4.0).clamp(0.0, MAX_PBR_EXPONENT);
        let f0 = DVec3::splat(0.04 * (1.0 - m)) + base * m;
        (base * (1.0 - m), f0 * (exponent + 2.0) / 2.0, exponent)
    }

    /// `material` with texel `t` (linear, as stored) of the map applied.
    pub fn apply(&self, material: &mut Material, t: DVec3) {
        let clamp01 = |x: f64| if x.is_finite() { x.clamp(0.0, 1.0) } else { 0.0 };
        let (m, r) = (clamp01(self.metallic * t.z), clamp01(self.roughness * t.y));
        let (diffuse, specular, exponent) = Self::phong(self.base, m, r);
        if !material.vertex_colors {
            material.diffuse = diffuse;
        }
        material.ambient = diffuse;
        material.specular = specular;
        material.shininess = exponent;
    }
}

impl Default for Material {
    /// A light grey plastic: the material of objects given none.
    fn default() -> Self {
        Self {
            ambient: DVec3::splat(0.2),
            diffuse: DVec3::splat(0.8),
            specular: DVec3::splat(0.5),
            shininess: 32.0,
            shading: Shading::Phong,
            bands: 4,
            edge: 0.2,
            edge_color: DVec3::ZERO,
            vertex_colors: false,
            shader: None,
            diffuse_map: None,
            specular_map: None,
            emissive_map: None,
            uv_scale: DVec2::ONE,
            uv_offset: DVec2::ZERO,
            uv_rotation: 0.0,
            wrap: Wraps::both(super::texture::Wrap::Repeat),
            filter: Filters::default(),
            metal_rough: None,
            emissive: DVec3::ZERO,
            alpha_cutoff: None,
            sides: Sides::Both,
        }
    }
}
