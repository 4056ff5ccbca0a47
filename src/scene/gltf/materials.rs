//! glTF's `pbrMetallicRoughness` materials as footlight Phong materials, by the rule of
//! docs/scripting.md, "glTF materials":
//!
//! - `Kd = base * (1 - metallic)`, `Ka = Kd` (the scene's `ambient` lights it as an
//!   environment would); the base colour texture is `diffuse_map`;
//! - `F0 = 0.04 * (1 - metallic) + base * metallic`; with `alpha = roughness^2`, the
//!   Blinn-Phong exponent that matches that roughness is `2 / alpha^2 - 2`, and the Phong
//!   exponent (R.V spans twice the angle of N.H) a quarter of it, at most 1000;
//!   `Ks = F0 * (n + 2) / 2`, the normalized Phong lobe's peak in footlight's light units;
//! - `Ke = emissiveFactor * emissive_strength`;
//! - alphaMode MASK: `alpha_cutoff = alphaCutoff / baseColorFactor.a` on the texture's alpha.
//!
//! The base colour and emissive textures are the material's maps; the metallic-roughness
//! texture gives each texel its own metallic and roughness, by the same rule
//! ([`MetalRough`]).

use std::collections::BTreeSet;
use std::sync::Arc;

use glam::{DVec2, DVec3};

use super::buffers::{image_data, ImageData};
use super::error::GltfError;
use super::source::Source;
use crate::scene::material::{Material, MetalRough, Sides, TextureId};
use crate::scene::{Filter, Filters, Texture, Wrap, Wraps};

/// The texture coordinate set a material's maps read (its base colour texture's).
pub(super) fn uv_set(material: &gltf::Material) -> u32 {
    material.pbr_metallic_roughness().base_color_texture().map_or(0, |info| {
        info.texture_transform().and_then(|t| t.tex_coord()).unwrap_or(info.tex_coord())
    })
}

/// The footlight material of glTF material `source` (`None`: the spec's default material),
/// and its diffuse colour, which a primitive's vertex colours are multiplied by.
pub(super) fn material(
    loader: &mut Source,
    source: Option<&gltf::Material>,
) -> Result<(Material, DVec3), GltfError> {
    let Some(m) = source else {
        // footlight's own default material, not the spec's rough white metal, which has no
        // diffuse colour and is black without an environment to reflect.
        return Ok((Material::default(), DVec3::ONE));
    };
    let place = format!("materials[{}]", m.index().unwrap_or(0));
    let pbr = m.pbr_metallic_roughness();
    let [r, g, b, alpha] = pbr.base_color_factor().map(f64::from);
    let base = finite_colour(DVec3::new(r, g, b));
    let (factor_m, factor_r) = (pbr.metallic_factor() as f64, pbr.roughness_factor() as f64);
    let (mut metallic, mut roughness) = (factor_m, factor_r);
    let mut metal_rough = None;
    if let Some(info) = pbr.metallic_roughness_texture() {
        // The factors' colours stand for the texture's mean where one colour is needed (the
        // vertex colours'); the map gives each texel its own.
        let mean = raw_mean(loader, &info.texture().source(), &place)?;
        (metallic, roughness) = (metallic * mean.z, roughness * mean.y);
        let map = data_texture(loader, &info.texture().source(), &place)?;
        metal_rough = Some(MetalRough { map, base, metallic: factor_m, roughness: factor_r });
        if info.tex_coord() != uv_set(m) {
            loader.unsupported.insert(
                "a metallic-roughness texture on another uv set (read on the base colour's)".into(),
            );
        }
    }
    let (metallic, roughness) = (clamp01(metallic), clamp01(roughness));
    let (diffuse, specular, shininess) = MetalRough::phong(base, metallic, roughness);
    let mut out = Material { ambient: diffuse, diffuse, specular, shininess, ..Default::default() };
    out.metal_rough = metal_rough;
    out.emissive = emission(m);
    if let Some(info) = m.emissive_texture() {
        out.emissive_map = Some(texture(loader, &info.texture().source())?);
        // Its sampler, unless a base colour texture's (below) is the material's.
        (out.wrap, out.filter) =
            (wraps(&info.texture().sampler()), filters(&info.texture().sampler()));
        if info.tex_coord() != uv_set(m) {
            loader
                .unsupported
                .insert("an emissive texture on another uv set (read on the base colour's)".into());
        }
    }
    if let Some(info) = pbr.base_color_texture() {
        out.diffuse_map = Some(texture(loader, &info.texture().source())?);
        out.wrap = wraps(&info.texture().sampler());
        out.filter = filters(&info.texture().sampler());
        if let Some(t) = info.texture_transform() {
            (out.uv_scale, out.uv_offset, out.uv_rotation) = uv_transform(&t);
        }
    }
    if m.alpha_mode() == gltf::material::AlphaMode::Mask {
        // alpha = factor * texel < cutoff, as footlight's test on the texel alone.
        let cutoff = m.alpha_cutoff().map_or(0.5, f64::from);
        out.alpha_cutoff = Some(if alpha > 0.0 { (cutoff / alpha).min(2.0) } else { 2.0 });
    }
    out.sides = if m.double_sided() { Sides::Two } else { Sides::Front };
    note_unsupported(m, &mut loader.unsupported);
    Ok((out, diffuse))
}

/// `emissiveFactor` times `KHR_materials_emissive_strength`.
fn emission(m: &gltf::Material) -> DVec3 {
    let [r, g, b] = m.emissive_factor().map(f64::from);
    let strength = m.emissive_strength().map_or(1.0, f64::from);
    finite_colour(DVec3::new(r, g, b) * strength)
}

fn note_unsupported(m: &gltf::Material, notes: &mut BTreeSet<String>) {
    if m.normal_texture().is_some() {
        notes.insert("normal maps".into());
    }
    if m.occlusion_texture().is_some() {
        notes.insert("occlusion maps".into());
    }
    match m.alpha_mode() {
        gltf::material::AlphaMode::Blend => notes.insert("alphaMode BLEND (drawn opaque)".into()),
        gltf::material::AlphaMode::Mask | gltf::material::AlphaMode::Opaque => false,
    };
}

fn clamp01(x: f64) -> f64 {
    if x.is_finite() {
        x.clamp(0.0, 1.0)
    } else {
        0.0
    }
}

fn finite_colour(c: DVec3) -> DVec3 {
    if c.is_finite() {
        c.clamp(DVec3::ZERO, DVec3::splat(1e6))
    } else {
        DVec3::ZERO
    }
}

/// footlight's wraps for a sampler, axis by axis.
fn wraps(sampler: &gltf::texture::Sampler) -> Wraps {
    use gltf::texture::WrappingMode::{ClampToEdge, MirroredRepeat, Repeat};
    let wrap = |mode| match mode {
        Repeat => Wrap::Repeat,
        ClampToEdge => Wrap::Clamp,
        MirroredRepeat => Wrap::Mirror,
    };
    Wraps { u: wrap(sampler.wrap_s()), v: wrap(sampler.wrap_t()) }
}

/// A sampler's filters (unset: footlight's trilinear, which glTF leaves to the viewer):
/// magFilter NEAREST or LINEAR; minFilter NEAREST or LINEAR on level 0 alone, or with
/// `_MIPMAP_NEAREST` (the nearest level) or `_MIPMAP_LINEAR` (a blend of two).
fn filters(sampler: &gltf::texture::Sampler) -> Filters {
    use gltf::texture::{MagFilter, MinFilter};
    let mag = match sampler.mag_filter() {
        Some(MagFilter::Nearest) => Filter::Nearest,
        Some(MagFilter::Linear) | None => Filter::Linear,
    };
    let (min, mipmap) = match sampler.min_filter() {
        Some(MinFilter::Nearest) => (Filter::Nearest, None),
        Some(MinFilter::Linear) => (Filter::Linear, None),
        Some(MinFilter::NearestMipmapNearest) => (Filter::Nearest, Some(Filter::Nearest)),
        Some(MinFilter::LinearMipmapNearest) => (Filter::Linear, Some(Filter::Nearest)),
        Some(MinFilter::NearestMipmapLinear) => (Filter::Nearest, Some(Filter::Linear)),
        Some(MinFilter::LinearMipmapLinear) | None => (Filter::Linear, Some(Filter::Linear)),
    };
    Filters { mag, min, mipmap }
}

/// `KHR_texture_transform` in footlight's uv (v up). glTF's `t = O + R(r) S g` on its v-down
/// uv `g = F(f)`, `F(x, y) = (x, 1 - y)`, read where footlight reads `F(st)`, makes
/// `st = F(O + R(r) S F(f))`: conjugating by the reflection turns `R(r)` into `R(-r)`, so
/// `uv_scale = S`, `uv_rotation = -r`, `uv_offset = (O.x - S.y sin r, 1 - O.y - S.y cos r)`;
/// glTF gives `r` in radians, the scene holds degrees.
fn uv_transform(t: &gltf::texture::TextureTransform) -> (DVec2, DVec2, f64) {
    let scale = DVec2::from_array(t.scale().map(f64::from));
    let offset = DVec2::from_array(t.offset().map(f64::from));
    let rotation = t.rotation() as f64;
    if !scale.is_finite() || !offset.is_finite() || !rotation.is_finite() {
        return (DVec2::ONE, DVec2::ZERO, 0.0);
    }
    let (s, c) = rotation.sin_cos();
    let uv_offset = DVec2::new(offset.x - scale.y * s, 1.0 - offset.y - scale.y * c);
    (scale, uv_offset, (-rotation).to_degrees())
}

/// The texture of image `image`, decoded once per file.
pub(super) fn texture(loader: &mut Source, image: &gltf::Image) -> Result<TextureId, GltfError> {
    if let Some(&id) = loader.texture_of_image.get(&image.index()) {
        return Ok(id);
    }
    let at = |m: String| GltfError::at(format!("images[{}]", image.index()), m);
    let texture: Arc<Texture> =
        match image_data(image, &loader.buffers, &loader.folder, loader.resolve)? {
            ImageData::File(path) => {
                let t = Texture::load(&path).map_err(|e| at(format!("{}: {e}", path.display())))?;
                loader.files.push(path);
                t
            }
            ImageData::Bytes(bytes) => {
                let name = format!("{}#images[{}]", loader.file.display(), image.index());
                Arc::new(Texture::from_bytes(name.into(), &bytes).map_err(at)?)
            }
        };
    loader.textures.push(texture);
    let id = loader.textures.len() - 1;
    loader.texture_of_image.insert(image.index(), id);
    Ok(id)
}

/// The texture of image `image` read as data (its channels as stored, not sRGB-decoded: a
/// metallic-roughness texture holds linear values), decoded once per file.
fn data_texture(
    loader: &mut Source,
    image: &gltf::Image,
    place: &str,
) -> Result<TextureId, GltfError> {
    if let Some(&id) = loader.data_texture_of_image.get(&image.index()) {
        return Ok(id);
    }
    let bytes = image_bytes(loader, image)?;
    let at = |m: String| GltfError::at(format!("{place}: images[{}]", image.index()), m);
    let rgba = crate::scene::texture::decode_limited(&bytes).map_err(at)?.to_rgba32f();
    let (w, h) = rgba.dimensions();
    let name = format!("{}#images[{}] (data)", loader.file.display(), image.index());
    let pixels = rgba.pixels().map(|p| p.0).collect();
    loader.textures.push(Arc::new(Texture::from_linear_rgba(name.into(), w, h, pixels)));
    let id = loader.textures.len() - 1;
    loader.data_texture_of_image.insert(image.index(), id);
    Ok(id)
}

/// An image's bytes, from its file (then one the scene depends on) or its buffer view.
fn image_bytes(loader: &mut Source, image: &gltf::Image) -> Result<Vec<u8>, GltfError> {
    Ok(match image_data(image, &loader.buffers, &loader.folder, loader.resolve)? {
        ImageData::File(path) => {
            let bytes = super::buffers::read_file(&path, "the image")?;
            if !loader.files.contains(&path) {
                loader.files.push(path);
            }
            bytes
        }
        ImageData::Bytes(bytes) => bytes,
    })
}

/// The mean of an image's channels as stored (not sRGB-decoded: a metallic-roughness
/// texture holds linear values), each in [0, 1].
fn raw_mean(loader: &mut Source, image: &gltf::Image, place: &str) -> Result<DVec3, GltfError> {
    if let Some(&mean) = loader.mean_of_image.get(&image.index()) {
        return Ok(mean);
    }
    let at = |m: String| GltfError::at(format!("{place}: images[{}]", image.index()), m);
    let bytes = image_bytes(loader, image)?;
    let decoded = crate::scene::texture::decode_limited(&bytes).map_err(at)?;
    let rgb = decoded.to_rgb32f();
    let n = (rgb.width() as f64 * rgb.height() as f64).max(1.0);
    let sum = rgb
        .pixels()
        .fold(DVec3::ZERO, |s, p| s + DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64));
    loader.mean_of_image.insert(image.index(), sum / n);
    Ok(sum / n)
}
