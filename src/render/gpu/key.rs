//! What a pipeline is built from: the shader, the target, the scene's light counts and
//! binding, and the features it is specialized for. Equal keys give the same pipeline, so a
//! rebuilt renderer (watch) keeps each pipeline whose key did not change.

use std::num::NonZeroU64;

use super::context::{size_error, GpuContext};
use super::formats::{ColorTarget, Precision};
use super::gpu_types::{LightRaw, LIGHT_ORDER};
use crate::render::{ranged_lights, Hidden, Skips, RANGED_TILES_FROM};
use crate::scene::LightType;
use crate::scene::{MaterialShader, NodeKind, Quadric, Scene};
use crate::shader::ShaderSource;
use crate::Result;

/// Everything a pipeline is built from: equal keys give the same pipeline.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct PipelineKey {
    pub shader: ShaderSource,
    /// A material's own shader, compiled with `shader` (docs/shaders.md).
    pub material_shader: Option<MaterialShader>,
    pub samples: u32,
    pub target: ColorTarget,
    pub light_counts: LightCounts,
    pub light_binding: LightBinding,
    pub features: ShaderFeatures,
    pub hidden: Hidden,
}

impl PipelineKey {
    /// The main pipeline's key for `scene`: its target (checked for MSAA support), its
    /// light counts and binding, and the features it is specialized for.
    pub fn for_scene(
        ctx: &GpuContext,
        scene: &Scene,
        shader: &ShaderSource,
        skips: Skips,
        precision: Precision,
    ) -> Result<Self> {
        let settings = &scene.settings;
        let samples = settings.samples;
        let precision = match precision {
            // The codes of the scene's encoding.
            Precision::Unorm8 { .. } => {
                Precision::Unorm8 { srgb: settings.encoding == crate::image::Encoding::Srgb }
            }
            p => p,
        };
        let target = ColorTarget::choose(&ctx.adapter, samples, precision);
        if samples > 1 {
            let flags = ctx.adapter.get_texture_format_features(target.format()).flags;
            if !flags.sample_count_supported(samples)
                || !flags.contains(wgpu::TextureFormatFeatureFlags::MULTISAMPLE_RESOLVE)
            {
                return Err(size_error(
                    scene,
                    format!(
                        "settings: samples: {samples} (MSAA) is not supported by {}",
                        ctx.describe()
                    ),
                ));
            }
        }
        let light_counts = light_counts(scene);
        let light_binding =
            LightBinding::choose(light_counts.total(), &ctx.device.limits(), &shader.text);
        let materials = &scene.materials;
        let features = ShaderFeatures {
            tiled: light_counts.local() > 0
                && (skips.light_cutoff.is_some()
                    || (skips.light_ranges && ranged_lights(scene) >= RANGED_TILES_FROM)),
            vertex_extras: materials.iter().any(|m| m.vertex_colors || m.is_textured()),
            vertex_colors: materials.iter().any(|m| m.vertex_colors),
            diffuse_maps: materials.iter().any(|m| m.diffuse_map.is_some()),
            alpha_mask: materials.iter().any(|m| m.alpha_cutoff.is_some()),
            sides: materials.iter().any(|m| m.sides != crate::scene::Sides::Both),
            ranges: ranged_lights(scene) > 0,
            specular_maps: materials.iter().any(|m| m.specular_map.is_some()),
            emissive_maps: materials.iter().any(|m| m.emissive_map.is_some()),
            metal_rough_maps: materials.iter().any(|m| m.metal_rough.is_some()),
            specialized: skips.specialize,
            has_specular: !skips.specialize
                || materials.iter().any(|m| m.specular != glam::DVec3::ZERO),
            has_toon: !skips.specialize || materials.iter().any(|m| m.toon().is_some()),
            shadows: shadow_masks(scene)?,
            exact: ExactKinds::of(scene.meshes.iter().filter_map(|m| m.quadric)),
            // Object indices held in f32 without rounding (below 2^24).
            exact_front: skips.exact_front && samples == 1 && scene.nodes.len() < 1 << 24,
        };
        Ok(Self {
            shader: shader.clone(),
            material_shader: None,
            samples,
            target,
            light_counts,
            light_binding,
            features,
            hidden: skips.hidden,
        })
    }

    /// The key of a material's own shader's pipeline: this one, with that shader spliced in.
    pub fn with_material(&self, material: &MaterialShader) -> Self {
        Self { material_shader: Some(material.clone()), ..self.clone() }
    }
}

/// The scene's lights by type; fixed for a scene (lights are made by the script).
fn light_counts(scene: &Scene) -> LightCounts {
    let mut counts = LightCounts::default();
    for node in &scene.nodes {
        if let NodeKind::Light(light) = &node.kind {
            match light.kind.light_type() {
                LightType::Directional => counts.directional += 1,
                LightType::Point => counts.point += 1,
                LightType::Spot => counts.spot += 1,
            }
        }
    }
    counts
}

/// Which of the scene's lights cast shadows (a light's index among those of its type, in
/// the scene's order, which is the light array's).
fn shadow_masks(scene: &Scene) -> Result<ShadowMasks> {
    let mut masks = ShadowMasks::default();
    let mut seen = [0u32; 3];
    for node in &scene.nodes {
        let NodeKind::Light(light) = &node.kind else { continue };
        let t = LIGHT_ORDER.iter().position(|&k| k == light.kind.light_type()).unwrap_or(0);
        let k = seen[t];
        seen[t] += 1;
        if !light.cast_shadows {
            continue;
        }
        if k >= 32 {
            return Err(crate::Error::located(
                node.loc.clone(),
                format!(
                    "{}: only the first 32 lights of each type can cast shadows; this is \
                     number {}",
                    light.type_name(),
                    k + 1
                ),
            ));
        }
        masks.shadowed[t] |= 1 << k;
        if light.shadow.filter == crate::scene::ShadowFilter::Pcf {
            masks.soft[t] |= 1 << k;
        }
    }
    Ok(masks)
}

/// How many lights of each type a scene has: the shader's override constants.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LightCounts {
    pub directional: u32,
    pub point: u32,
    pub spot: u32,
}

impl LightCounts {
    pub fn total(&self) -> usize {
        (self.directional + self.point + self.spot) as usize
    }

    /// Point and spot lights: those with a position, which light culling can leave out.
    pub fn local(&self) -> usize {
        (self.point + self.spot) as usize
    }
}

/// What the pipeline is specialized for besides the light counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ShaderFeatures {
    /// Loop over exactly the scene's light counts (false: the generic pipeline, which
    /// loops to the counts in the frame uniform; `--no-skip`).
    pub specialized: bool,
    /// The specular term is compiled in: some material has a specular colour, or the
    /// pipeline is not specialized.
    pub has_specular: bool,
    /// Toon shading is compiled in: some material is toon-shaded, or the pipeline is not
    /// specialized.
    pub has_toon: bool,
    /// Point and spot lights come from per-tile light lists (light culling).
    pub tiled: bool,
    /// The main pipeline reads the second vertex buffer (uv, colour): some material uses
    /// vertex colours or a texture. Materials' own shaders always read it.
    pub vertex_extras: bool,
    /// Some material uses vertex colours (which only the full stages pass on).
    pub vertex_colors: bool,
    /// Diffuse maps are sampled: some material has one. Without, no sampling is compiled
    /// in (the white placeholder would give 1 anyway, at the cost of a sample).
    pub diffuse_maps: bool,
    /// Specular maps are sampled: some material has one.
    pub specular_maps: bool,
    /// Emissive maps are sampled: some material (a glTF's) has one.
    pub emissive_maps: bool,
    /// Metallic-roughness maps are sampled: some material (a glTF's) has one.
    pub metal_rough_maps: bool,
    /// Some material discards fragments whose diffuse map's alpha is below its
    /// `alpha_cutoff`; without, no discard is compiled in (it costs early depth tests).
    pub alpha_mask: bool,
    /// Some material shows one side, or lights back faces flipped (glTF materials): the
    /// facing test is compiled in.
    pub sides: bool,
    /// Some point or spot light has a range: its window is compiled in.
    pub ranges: bool,
    /// Which lights cast shadows, and with which filter.
    pub shadows: ShadowMasks,
    /// Which exact quadrics the scene has: the exact pipelines of each kind it has are
    /// built, with the intersection code (shaders/quadric.wgsl) appended to the shader.
    pub exact: ExactKinds,
    /// The exact front pre-pass: before the shading, the exact objects' proxies are drawn
    /// with the ray alone, writing the nearest exact object's index per pixel, and the
    /// shading pass shades only that object's exact fragments (one sample a pixel only).
    pub exact_front: bool,
}

/// Which kinds of exact quadric a scene has. A pipeline is built for each kind the scene
/// has and for no other: lavapipe compiles a pipeline when it is made, and the shading
/// pipeline of an unused kind cost `bench_exact.rhai`'s first frame 30 ms on Vulkan
/// (docs/performance.md, "Exact spheres and cylinders").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ExactKinds {
    pub spheres: bool,
    pub cylinders: bool,
}

impl ExactKinds {
    /// The kinds among `quadrics`.
    pub fn of(quadrics: impl IntoIterator<Item = Quadric>) -> Self {
        let mut kinds = Self::default();
        for q in quadrics {
            match q {
                Quadric::Sphere { .. } => kinds.spheres = true,
                Quadric::Cylinder { .. } => kinds.cylinders = true,
            }
        }
        kinds
    }

    pub fn any(self) -> bool {
        self.spheres || self.cylinders
    }
}

/// Which exact pipeline draws `q`: false for a sphere, true for a cylinder.
pub fn is_cylinder(q: Quadric) -> bool {
    matches!(q, Quadric::Cylinder { .. })
}

/// The lights that cast shadows, by type in [`LIGHT_ORDER`]: bit `k` of
/// `shadowed[t]` is the `k`-th light of type `t`; `soft` marks those filtered with PCF.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ShadowMasks {
    pub shadowed: [u32; 3],
    pub soft: [u32; 3],
}

impl ShadowMasks {
    pub fn any(&self) -> bool {
        self.shadowed.iter().any(|&m| m != 0)
    }
}

/// The override constants of a pipeline: the light counts and the features.
pub fn override_constants(
    counts: LightCounts,
    features: ShaderFeatures,
) -> [(&'static str, f64); 21] {
    let flag = |b: bool| if b { 1.0 } else { 0.0 };
    let masks = features.shadows;
    [
        ("HAS_SHADOWS", flag(masks.any())),
        ("SHADOWED_DIRECTIONAL", masks.shadowed[0] as f64),
        ("SHADOWED_POINT", masks.shadowed[1] as f64),
        ("SHADOWED_SPOT", masks.shadowed[2] as f64),
        ("SOFT_DIRECTIONAL", masks.soft[0] as f64),
        ("SOFT_POINT", masks.soft[1] as f64),
        ("SOFT_SPOT", masks.soft[2] as f64),
        ("DIRECTIONAL_COUNT", counts.directional as f64),
        ("POINT_COUNT", counts.point as f64),
        ("SPOT_COUNT", counts.spot as f64),
        ("SPECIALIZED", flag(features.specialized)),
        ("HAS_SPECULAR", flag(features.has_specular)),
        ("HAS_TOON", flag(features.has_toon)),
        ("TILED", flag(features.tiled)),
        ("HAS_DIFFUSE_MAPS", flag(features.diffuse_maps)),
        ("HAS_SPECULAR_MAPS", flag(features.specular_maps)),
        ("HAS_ALPHA_MASK", flag(features.alpha_mask)),
        ("HAS_SIDES", flag(features.sides)),
        ("HAS_EMISSIVE_MAPS", flag(features.emissive_maps)),
        ("HAS_METAL_ROUGH_MAPS", flag(features.metal_rough_maps)),
        ("HAS_RANGES", flag(features.ranges)),
    ]
}

/// The declaration of the light array in the shader source, which footlight specializes.
pub const STORAGE_LIGHTS: &str = "@group(0) @binding(1) var<storage, read> lights: array<Light>;";

/// Where the lights live on the GPU. A uniform array is read much faster than a storage
/// buffer by the software rasterizers (lavapipe: 72 against 108 ms a frame on the bench
/// scene), but it has a fixed size and a 64 KiB-ish limit; more lights use the storage
/// buffer, which has no practical limit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightBinding {
    /// `var<uniform> lights: array<Light, N>`.
    Uniform(u32),
    /// `var<storage, read> lights: array<Light>`.
    Storage,
}

impl LightBinding {
    /// The binding for `count` lights within `limits`, for `source` (a shader without the
    /// standard declaration keeps its storage buffer).
    pub fn choose(count: usize, limits: &wgpu::Limits, source: &str) -> Self {
        let size = size_of::<LightRaw>() as u64 * count.max(1) as u64;
        if source.contains(STORAGE_LIGHTS) && size <= limits.max_uniform_buffer_binding_size {
            LightBinding::Uniform(count.max(1) as u32)
        } else {
            LightBinding::Storage
        }
    }

    /// The shader source with its light array declared for this binding. One line is
    /// replaced by one line, so error positions stay those of the file.
    pub fn specialize(self, source: &str) -> String {
        match self {
            LightBinding::Uniform(n) => source.replace(
                STORAGE_LIGHTS,
                &format!("@group(0) @binding(1) var<uniform> lights: array<Light, {n}>;"),
            ),
            LightBinding::Storage => source.to_string(),
        }
    }

    pub fn buffer_usage(self) -> wgpu::BufferUsages {
        match self {
            LightBinding::Uniform(_) => wgpu::BufferUsages::UNIFORM,
            LightBinding::Storage => wgpu::BufferUsages::STORAGE,
        }
    }

    pub fn binding_type(self) -> wgpu::BindingType {
        let (ty, size) = match self {
            LightBinding::Uniform(n) => (wgpu::BufferBindingType::Uniform, n as u64),
            LightBinding::Storage => (wgpu::BufferBindingType::Storage { read_only: true }, 1),
        };
        wgpu::BindingType::Buffer {
            ty,
            has_dynamic_offset: false,
            min_binding_size: NonZeroU64::new(size_of::<LightRaw>() as u64 * size),
        }
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::shader::{check_wgsl, with_library, BUILTIN_SHADER, BUILTIN_SHADER_PATH};

    #[test]
    fn lights_use_a_uniform_array_while_it_fits_and_storage_beyond() {
        let limits = wgpu::Limits { max_uniform_buffer_binding_size: 11200, ..Default::default() };
        // 100 lights of 112 bytes fill 11200 bytes exactly.
        assert_eq!(LightBinding::choose(100, &limits, BUILTIN_SHADER), LightBinding::Uniform(100));
        assert_eq!(LightBinding::choose(101, &limits, BUILTIN_SHADER), LightBinding::Storage);
        assert_eq!(LightBinding::choose(0, &limits, BUILTIN_SHADER), LightBinding::Uniform(1));
        // A shader without the standard declaration keeps its storage buffer.
        assert_eq!(LightBinding::choose(3, &limits, "fn f() {}"), LightBinding::Storage);
    }

    #[test]
    fn both_specializations_of_the_builtin_shader_are_valid_wgsl() {
        for binding in [LightBinding::Uniform(7), LightBinding::Storage] {
            let source = binding.specialize(BUILTIN_SHADER);
            assert_eq!(source.lines().count(), BUILTIN_SHADER.lines().count());
            check_wgsl(&with_library(&source), Path::new(BUILTIN_SHADER_PATH)).unwrap();
        }
        assert!(LightBinding::Uniform(7).specialize(BUILTIN_SHADER).contains("array<Light, 7>"));
    }
}
