//! The GPU-side layouts of the shader's structs: the only `Pod` types in footlight. Each
//! mirrors a struct of shaders/phong.wgsl field for field, with explicit padding; a test
//! checks every size and offset against naga's layout of the shader itself.

use bytemuck::{Pod, Zeroable};
use glam::{DMat3, DMat4, DVec3};

use crate::scene::normal_matrix;
use crate::scene::LightState;
use crate::scene::LightType;
use crate::scene::{Material, Quadric, Sides};

fn v3(v: DVec3) -> [f32; 3] {
    v.as_vec3().to_array()
}

/// The order of the light types in the light array: the shader's loops read directional,
/// then point, then spot lights, their counts given as override constants. The one place
/// the order is defined.
pub const LIGHT_ORDER: [LightType; 3] = [LightType::Directional, LightType::Point, LightType::Spot];

/// A frame's lights in [`LIGHT_ORDER`], the order the light array holds them.
pub fn in_shader_order(lights: &[LightState]) -> impl Iterator<Item = &LightState> {
    LIGHT_ORDER.iter().flat_map(move |kind| lights.iter().filter(move |l| l.kind == *kind))
}

#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct FrameRaw {
    pub view_proj: [[f32; 4]; 4],
    /// Unused: positions are camera-relative, so the eye is the origin.
    pub _reserved: [f32; 3],
    pub directional_count: u32,
    pub scene_ambient: [f32; 3],
    pub point_count: u32,
    pub spot_count: u32,
    pub time: f32,
    pub tiles_x: u32,
    pub _pad: u32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct LightRaw {
    pub position: [f32; 3],
    pub cos_inner: f32,
    pub direction: [f32; 3],
    pub cos_outer: f32,
    pub ambient: [f32; 3],
    pub kc: f32,
    pub diffuse: [f32; 3],
    pub kl: f32,
    pub specular: [f32; 3],
    pub kq: f32,
    /// The light's first view in the shadow-view array, when it casts shadows.
    pub shadow_view: u32,
    /// 6 when its views are a cube's faces, 1 when one view, 0 when it casts none.
    pub shadow_faces: u32,
    /// Its shadow biases, texels (docs/shading-notes.md, "Shadows").
    pub shadow_constant: f32,
    pub shadow_slope: f32,
    /// `1 / range`, 0 without a range (the window is then 1).
    pub inv_range: f32,
    pub _pad: [f32; 3],
}

impl LightRaw {
    /// The light relative to the camera at `eye` (positions are camera-relative on the GPU).
    pub fn from_state(light: &LightState, eye: DVec3) -> Self {
        let (cos_inner, cos_outer) = match light.kind {
            LightType::Spot => (light.inner.cos(), light.outer.cos()),
            _ => (0.0, 0.0),
        };
        LightRaw {
            position: v3(light.position - eye),
            cos_inner: cos_inner as f32,
            direction: v3(light.direction.normalize()),
            cos_outer: cos_outer as f32,
            ambient: v3(light.ambient),
            kc: light.attenuation.x as f32,
            diffuse: v3(light.diffuse),
            kl: light.attenuation.y as f32,
            specular: v3(light.specular),
            kq: light.attenuation.z as f32,
            shadow_view: 0,
            shadow_faces: 0,
            shadow_constant: 0.0,
            shadow_slope: 0.0,
            inv_range: light.range.map_or(0.0, |r| (1.0 / r) as f32),
            _pad: [0.0; 3],
        }
    }
}

/// One shadow-map view as the shader reads it (`ShadowView` in phong.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct ShadowViewRaw {
    /// Camera-relative world position to the map's clip space (reverse depth).
    pub view_proj: [[f32; 4]; 4],
    /// World size of a texel (at unit clip w for perspective views).
    pub texel: f32,
    /// 1 for a perspective view, 0 for an orthographic one.
    pub perspective: f32,
    /// The view's share of the atlas layer's side (its resolution over the layer's).
    pub scale: f32,
    pub layer: u32,
}

/// One shadow pass's view as shaders/shadow.wgsl reads it (`ShadowPass`): the view's
/// matrices, where it looks from and its resolution, written once per view at a dynamic
/// offset.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct ShadowPassRaw {
    /// Camera-relative world position to the map's clip space (reverse depth).
    pub view_proj: [[f32; 4]; 4],
    /// Where the view looks from, camera-relative: a point (w = 1, perspective views) or the
    /// direction the light travels (w = 0, orthographic ones).
    pub eye: [f32; 4],
    /// The inverse of `view_proj`: the exact quadrics' rays from each texel.
    pub inverse_view_proj: [[f32; 4]; 4],
    /// The map's side, in texels.
    pub resolution: f32,
    pub _pad: [f32; 3],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct MaterialRaw {
    pub ambient: [f32; 3],
    pub shininess: f32,
    pub diffuse: [f32; 3],
    /// Toon bands; 0 for Phong shading.
    pub bands: f32,
    pub specular: [f32; 3],
    /// Toon: the N.V below which the colour is multiplied by `edge_color`.
    pub edge: f32,
    pub edge_color: [f32; 3],
    /// Bit 0: vertex colours replace `diffuse`; [`CULL_BACK`], [`TWO_SIDED`]: its sides.
    pub flags: u32,
    /// The maps' texture coordinate: `uv * uv_scale + uv_offset`.
    pub uv_scale: [f32; 2],
    pub uv_offset: [f32; 2],
    /// Added to the shaded colour, after toon shading's edge.
    pub emissive: [f32; 3],
    /// Fragments whose diffuse map's alpha is below this are discarded; -1: none are.
    pub alpha_cutoff: f32,
    /// The uv rotation's cosine and sine (applied after `uv_scale`, before `uv_offset`).
    pub uv_rotation: [f32; 2],
    pub _pad: [f32; 2],
    /// A metallic-roughness map's base colour factor and factors; `pbr` 1 with a map.
    pub pbr_base: [f32; 3],
    pub metallic: f32,
    pub roughness: f32,
    pub pbr: f32,
    pub _pad_pbr: [f32; 2],
}

/// `MaterialRaw::flags`: back faces are not drawn (glTF single-sided).
pub const CULL_BACK: u32 = 2;
/// `MaterialRaw::flags`: back faces are lit with the flipped normal (glTF double-sided).
pub const TWO_SIDED: u32 = 4;

impl MaterialRaw {
    pub fn from_material(m: &Material) -> Self {
        let (bands, edge, edge_color) = m.toon().unwrap_or((0, 0.0, DVec3::ONE));
        MaterialRaw {
            ambient: v3(m.ambient),
            shininess: m.shininess as f32,
            diffuse: v3(m.diffuse),
            bands: bands as f32,
            specular: v3(m.specular),
            edge: edge as f32,
            edge_color: v3(edge_color),
            flags: u32::from(m.vertex_colors)
                | match m.sides {
                    Sides::Both => 0,
                    Sides::Front => CULL_BACK,
                    Sides::Two => TWO_SIDED,
                },
            uv_scale: m.uv_scale.as_vec2().to_array(),
            uv_offset: m.uv_offset.as_vec2().to_array(),
            emissive: v3(m.emissive),
            alpha_cutoff: m.alpha_cutoff.map_or(-1.0, |c| c as f32),
            uv_rotation: {
                let (sin, cos) = m.uv_turn();
                [cos as f32, sin as f32]
            },
            _pad: [0.0; 2],
            pbr_base: v3(m.metal_rough.map_or(DVec3::ZERO, |mr| mr.base)),
            metallic: m.metal_rough.map_or(0.0, |mr| mr.metallic as f32),
            roughness: m.metal_rough.map_or(0.0, |mr| mr.roughness as f32),
            pbr: if m.metal_rough.is_some() { 1.0 } else { 0.0 },
            _pad_pbr: [0.0; 2],
        }
    }
}

#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct ObjectRaw {
    pub model: [[f32; 4]; 4],
    /// WGSL `mat3x3<f32>`: three columns, each padded to 16 bytes.
    pub normal_matrix: [[f32; 4]; 3],
    /// An exact sphere's or cylinder's: camera-relative position to the quadric's own
    /// coordinates (zero for other objects, and where `model` cannot be inverted).
    pub to_local: [[f32; 4]; 4],
    /// The quadric's radius and half height (a sphere's: its radius twice); zero otherwise.
    /// Then 1 where the sphere is drawn as its screen-space quad (`quad`), else 0.
    pub quadric: [f32; 4],
    /// An exact sphere's screen-space quad, when `quadric[2]` is 1: its corners in the
    /// sphere's own coordinates (`culling::sphere_quad`).
    pub quad: [[f32; 4]; 4],
}

impl ObjectRaw {
    /// `model` made camera-relative: the eye's translation is removed in f64, so large world
    /// coordinates never meet the GPU's f32. For an exact quadric, its inverse too, taken in
    /// f64 from the camera-relative model, so the ray's origin (the eye) is exact; left zero
    /// (the quadric draws nothing) where the model cannot be inverted.
    pub fn from_object(model: &DMat4, eye: DVec3, quadric: Option<Quadric>) -> Self {
        let relative = camera_relative(model, eye);
        let n = normal_matrix(model);
        // Normals are normalized in the shader; scaling the matrix to unit size keeps the
        // products well inside f32 range for tiny or huge objects.
        let largest = n.to_cols_array().iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let n = if largest > 0.0 { n * (1.0 / largest) } else { DMat3::ZERO };
        let col = |c: DVec3| [c.x as f32, c.y as f32, c.z as f32, 0.0];
        let mut raw = ObjectRaw {
            model: relative.as_mat4().to_cols_array_2d(),
            normal_matrix: [col(n.x_axis), col(n.y_axis), col(n.z_axis)],
            to_local: [[0.0; 4]; 4],
            quadric: [0.0; 4],
            quad: [[0.0; 4]; 4],
        };
        if quadric.is_none() && model.determinant() < 0.0 {
            // A mesh's `quadric.w`: -1 where the model mirrors, so its front faces wind
            // clockwise (an exact object's holds its index instead).
            raw.quadric[3] = -1.0;
        }
        if let Some(q) = quadric {
            let inverse = relative.inverse();
            if relative.determinant() != 0.0 && inverse.is_finite() {
                raw.to_local = inverse.as_mat4().to_cols_array_2d();
                let h = q.half_extent();
                raw.quadric = [h.x as f32, h.y as f32, 0.0, 0.0];
            }
        }
        raw
    }
}

/// `model` with the eye's translation removed in f64: what the GPU's camera-relative
/// view-projection applies to.
pub fn camera_relative(model: &DMat4, eye: DVec3) -> DMat4 {
    DMat4::from_translation(-eye) * *model
}

/// One interleaved vertex as every pipeline reads it: position, normal (vertex buffer 0).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct VertexRaw {
    pub position: [f32; 3],
    pub normal: [f32; 3],
}

impl VertexRaw {
    /// `@location(0) position`, `@location(1) normal` of the shader's `VertexIn`.
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 2] =
        wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];

    pub fn of_mesh(mesh: &crate::scene::Mesh) -> Vec<VertexRaw> {
        mesh.positions
            .iter()
            .zip(&mesh.normals)
            .map(|(&position, &normal)| VertexRaw { position, normal })
            .collect()
    }
}

/// What only some pipelines read, in vertex buffer 1: texture coordinate and colour (for
/// vertex colours and materials' own shaders). A scene that uses neither uploads none, so
/// the common case fetches 24 bytes a vertex, not 44.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct VertexExtraRaw {
    pub uv: [f32; 2],
    pub color: [f32; 3],
}

impl VertexExtraRaw {
    /// `@location(2) uv`, `@location(3) color` of the shader's `VertexExtra`.
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 2] =
        wgpu::vertex_attr_array![2 => Float32x2, 3 => Float32x3];

    /// The extras of `mesh`, with (0, 0) and white where it has no uvs or colours.
    pub fn of_mesh(mesh: &crate::scene::Mesh) -> Vec<VertexExtraRaw> {
        (0..mesh.positions.len())
            .map(|i| VertexExtraRaw { uv: mesh.uv(i), color: mesh.color(i) })
            .collect()
    }
}

/// One gizmo vertex: clip position (computed on the host, camera-relative, reverse Z like
/// the scene) and colour.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GizmoVertexRaw {
    pub clip: [f32; 4],
    pub color: [f32; 3],
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::mem::{offset_of, size_of};

    /// A struct's layout: (name, size, [(member, offset)]).
    type Layout = (String, u32, Vec<(String, u32)>);

    const PHONG: &str = include_str!("../../../shaders/phong.wgsl");
    const SHADOW: &str = include_str!("../../../shaders/shadow.wgsl");

    /// naga's layout of the structs of `shader` (with the quadric library appended).
    fn wgsl_layouts(shader: &str) -> Vec<Layout> {
        let source = crate::shader::with_library(shader);
        let module = naga::front::wgsl::parse_str(&source).expect("the shader parses");
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(module.to_ctx()).expect("layout");
        let mut out = Vec::new();
        for (handle, ty) in module.types.iter() {
            if let naga::TypeInner::Struct { members, .. } = &ty.inner {
                let members = members
                    .iter()
                    .map(|m| (m.name.clone().unwrap_or_default(), m.offset))
                    .collect();
                out.push((ty.name.clone().unwrap_or_default(), layouter[handle].size, members));
            }
        }
        out
    }

    fn check(name: &str, size: usize, offsets: &[(&str, usize)]) {
        check_in(PHONG, name, size, offsets);
    }

    /// Checks struct `name` of `shader` against a Rust struct's size and offsets.
    fn check_in(shader: &str, name: &str, size: usize, offsets: &[(&str, usize)]) {
        let layouts = wgsl_layouts(shader);
        let (_, wgsl_size, members) = layouts
            .iter()
            .find(|(n, ..)| n == name)
            .unwrap_or_else(|| panic!("struct {name} not in the shader"));
        assert_eq!(*wgsl_size as usize, size, "size of {name}");
        assert_eq!(members.len(), offsets.len(), "member count of {name}");
        for ((wgsl_name, wgsl_offset), (rust_name, rust_offset)) in members.iter().zip(offsets) {
            assert_eq!(wgsl_name, rust_name, "member order of {name}");
            assert_eq!(*wgsl_offset as usize, *rust_offset, "offset of {name}.{rust_name}");
        }
    }

    #[test]
    fn frame_layout_matches_wgsl() {
        check(
            "Frame",
            size_of::<FrameRaw>(),
            &[
                ("view_proj", offset_of!(FrameRaw, view_proj)),
                ("_reserved", offset_of!(FrameRaw, _reserved)),
                ("directional_count", offset_of!(FrameRaw, directional_count)),
                ("scene_ambient", offset_of!(FrameRaw, scene_ambient)),
                ("point_count", offset_of!(FrameRaw, point_count)),
                ("spot_count", offset_of!(FrameRaw, spot_count)),
                ("time", offset_of!(FrameRaw, time)),
                ("tiles_x", offset_of!(FrameRaw, tiles_x)),
                ("_pad", offset_of!(FrameRaw, _pad)),
            ],
        );
    }

    #[test]
    fn light_layout_matches_wgsl() {
        check(
            "Light",
            size_of::<LightRaw>(),
            &[
                ("position", offset_of!(LightRaw, position)),
                ("cos_inner", offset_of!(LightRaw, cos_inner)),
                ("direction", offset_of!(LightRaw, direction)),
                ("cos_outer", offset_of!(LightRaw, cos_outer)),
                ("ambient", offset_of!(LightRaw, ambient)),
                ("kc", offset_of!(LightRaw, kc)),
                ("diffuse", offset_of!(LightRaw, diffuse)),
                ("kl", offset_of!(LightRaw, kl)),
                ("specular", offset_of!(LightRaw, specular)),
                ("kq", offset_of!(LightRaw, kq)),
                ("shadow_view", offset_of!(LightRaw, shadow_view)),
                ("shadow_faces", offset_of!(LightRaw, shadow_faces)),
                ("shadow_constant", offset_of!(LightRaw, shadow_constant)),
                ("shadow_slope", offset_of!(LightRaw, shadow_slope)),
                ("inv_range", offset_of!(LightRaw, inv_range)),
            ],
        );
    }

    #[test]
    fn shadow_view_layout_matches_wgsl() {
        check(
            "ShadowView",
            size_of::<ShadowViewRaw>(),
            &[
                ("view_proj", offset_of!(ShadowViewRaw, view_proj)),
                ("texel", offset_of!(ShadowViewRaw, texel)),
                ("perspective", offset_of!(ShadowViewRaw, perspective)),
                ("scale", offset_of!(ShadowViewRaw, scale)),
                ("layer", offset_of!(ShadowViewRaw, layer)),
            ],
        );
    }

    #[test]
    fn shadow_pass_layout_matches_shadow_wgsl() {
        check_in(
            SHADOW,
            "ShadowPass",
            size_of::<ShadowPassRaw>(),
            &[
                ("view_proj", offset_of!(ShadowPassRaw, view_proj)),
                ("eye", offset_of!(ShadowPassRaw, eye)),
                ("inverse_view_proj", offset_of!(ShadowPassRaw, inverse_view_proj)),
                ("resolution", offset_of!(ShadowPassRaw, resolution)),
            ],
        );
    }

    /// The shadow pass reads the objects' uniform that the shading pass writes
    /// ([`ObjectRaw`]): its `Object` must be the same struct less the members it does not
    /// read, at the same offsets.
    #[test]
    fn the_shadow_pass_object_is_a_prefix_of_the_shading_pass_object() {
        let shadow = wgsl_layouts(SHADOW);
        let (_, _, members) = shadow.iter().find(|(n, ..)| n == "Object").expect("Object");
        let phong = wgsl_layouts(PHONG);
        let (_, _, full) = phong.iter().find(|(n, ..)| n == "Object").expect("Object");
        assert!(!members.is_empty());
        assert_eq!(members[..], full[..members.len()]);
    }

    #[test]
    fn material_layout_matches_wgsl() {
        check(
            "Material",
            size_of::<MaterialRaw>(),
            &[
                ("ambient", offset_of!(MaterialRaw, ambient)),
                ("shininess", offset_of!(MaterialRaw, shininess)),
                ("diffuse", offset_of!(MaterialRaw, diffuse)),
                ("bands", offset_of!(MaterialRaw, bands)),
                ("specular", offset_of!(MaterialRaw, specular)),
                ("edge", offset_of!(MaterialRaw, edge)),
                ("edge_color", offset_of!(MaterialRaw, edge_color)),
                ("flags", offset_of!(MaterialRaw, flags)),
                ("uv_scale", offset_of!(MaterialRaw, uv_scale)),
                ("uv_offset", offset_of!(MaterialRaw, uv_offset)),
                ("emissive", offset_of!(MaterialRaw, emissive)),
                ("alpha_cutoff", offset_of!(MaterialRaw, alpha_cutoff)),
                ("uv_rotation", offset_of!(MaterialRaw, uv_rotation)),
                ("pbr_base", offset_of!(MaterialRaw, pbr_base)),
                ("metallic", offset_of!(MaterialRaw, metallic)),
                ("roughness", offset_of!(MaterialRaw, roughness)),
                ("pbr", offset_of!(MaterialRaw, pbr)),
            ],
        );
    }

    #[test]
    fn object_layout_matches_wgsl() {
        check(
            "Object",
            size_of::<ObjectRaw>(),
            &[
                ("model", offset_of!(ObjectRaw, model)),
                ("normal_matrix", offset_of!(ObjectRaw, normal_matrix)),
                ("to_local", offset_of!(ObjectRaw, to_local)),
                ("quadric", offset_of!(ObjectRaw, quadric)),
                ("quad", offset_of!(ObjectRaw, quad)),
            ],
        );
    }

    /// Vertex inputs are not host-shareable memory (WGSL would pad `VertexIn`); what must
    /// agree is the attribute layout with the Rust vertex.
    #[test]
    fn vertex_attributes_match_the_vertex_struct() {
        let a = VertexRaw::ATTRIBUTES;
        assert_eq!(a[0].offset as usize, offset_of!(VertexRaw, position));
        assert_eq!(a[1].offset as usize, offset_of!(VertexRaw, normal));
        assert_eq!((a[0].shader_location, a[1].shader_location), (0, 1));
        assert_eq!(size_of::<VertexRaw>(), 24);
        let e = VertexExtraRaw::ATTRIBUTES;
        assert_eq!(e[0].offset as usize, offset_of!(VertexExtraRaw, uv));
        assert_eq!(e[1].offset as usize, offset_of!(VertexExtraRaw, color));
        assert_eq!((e[0].shader_location, e[1].shader_location), (2, 3));
        assert_eq!(size_of::<VertexExtraRaw>(), 20);
    }

    #[test]
    fn camera_relative_models_keep_precision_far_from_the_origin() {
        let model = DMat4::from_translation(DVec3::new(1e7 + 0.25, 0.0, 0.0));
        let raw = ObjectRaw::from_object(&model, DVec3::new(1e7, 0.0, 0.0), None);
        // 1e7 + 0.25 is not representable in f32 (spacing 1.0); the relative offset is.
        assert_eq!(raw.model[3][0], 0.25);
    }
}
