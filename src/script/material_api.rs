//! `material(#{..})` and material properties.

use rhai::{Dynamic, Engine, Map, NativeCallContext, Position};

use super::builder::{Builder, MaterialHandle, Shared};
use super::options::{in_range, value_to_color, value_to_number, Options, MAX_SHININESS};
use super::values::{runtime_error, Fallible};
use crate::numbers::Decimal;
use crate::scene::TextureId;
use crate::scene::{Material, MaterialShader, Shading, Wrap, Wraps};
use crate::shader::{self, ShaderSource};
use glam::DVec2;

const OPTIONS: &[&str] = &[
    "ambient",
    "diffuse",
    "specular",
    "shininess",
    "shading",
    "bands",
    "edge",
    "edge_color",
    "vertex_colors",
    "shader",
    "diffuse_map",
    "specular_map",
    "uv_scale",
    "uv_offset",
    "uv_rotation",
    "wrap",
    "emissive",
    "alpha_cutoff",
];

/// The options that read a file (registered apart from the others).
const FILE_OPTIONS: &[&str] = &["shader", "diffuse_map", "specular_map"];

/// The largest uv scale or offset magnitude: beyond it f32 uvs lose the texel.
const MAX_UV: f64 = 1e6;

/// Most toon bands.
const MAX_BANDS: f64 = 256.0;

fn set(m: &mut Material, prop: &str, value: &Dynamic) -> Result<(), String> {
    let what = |e: String| format!("`{prop}` {e}");
    match prop {
        "ambient" => m.ambient = value_to_color(value).map_err(what)?,
        "diffuse" => m.diffuse = value_to_color(value).map_err(what)?,
        "specular" => m.specular = value_to_color(value).map_err(what)?,
        "shininess" => {
            let s = value_to_number(value).map_err(what)?;
            in_range("shininess", s, Decimal::new(0.0, MAX_SHININESS))
                .map_err(|m| format!("{m} (0 is a flat highlight: pow(0, 0) = 1)"))?;
            m.shininess = s;
        }
        "shading" => match value.clone().into_string().as_deref() {
            Ok("phong") => m.shading = Shading::Phong,
            Ok("toon") => m.shading = Shading::Toon,
            _ => return Err("`shading` must be \"phong\" or \"toon\"".into()),
        },
        "bands" => {
            let n = value_to_number(value).map_err(what)?;
            if n.fract() != 0.0 || !(2.0..=MAX_BANDS).contains(&n) {
                return Err(format!("`bands` ({n}) must be a whole number from 2 to {MAX_BANDS}"));
            }
            m.bands = n as u32;
        }
        "edge" => {
            let e = value_to_number(value).map_err(what)?;
            in_range("edge", e, Decimal::new(0.0, 1.0)).map_err(|m| {
                format!("{m}: it is the N.V below which the colour is darkened (0: no edge)")
            })?;
            m.edge = e;
        }
        "edge_color" => m.edge_color = value_to_color(value).map_err(what)?,
        "emissive" => m.emissive = value_to_color(value).map_err(what)?,
        "vertex_colors" => {
            m.vertex_colors =
                value.as_bool().map_err(|_| "`vertex_colors` must be true or false".to_string())?
        }
        "uv_scale" => m.uv_scale = value_to_uv(value, true).map_err(what)?,
        "uv_offset" => m.uv_offset = value_to_uv(value, false).map_err(what)?,
        "uv_rotation" => {
            let degrees = value_to_number(value).map_err(what)?;
            in_range("uv_rotation", degrees, Decimal::new(-1e6, 1e6))?;
            m.uv_rotation = degrees;
        }
        "wrap" => m.wrap = value_to_wraps(value)?,
        "alpha_cutoff" => {
            let c = value_to_number(value).map_err(what)?;
            in_range("alpha_cutoff", c, Decimal::new(0.0, 1.0))?;
            m.alpha_cutoff = Some(c);
        }
        other => {
            return Err(format!(
                "a material has no property `{other}`; its properties are: {}",
                OPTIONS.join(", ")
            ))
        }
    }
    Ok(())
}

/// A uv scale (a number for both axes, or `[u, v]`) or offset (`[u, v]`, or a number).
fn value_to_uv(value: &Dynamic, scale: bool) -> Result<DVec2, String> {
    let pair = match value.clone().into_typed_array::<Dynamic>() {
        Ok(items) if items.len() == 2 => {
            let u = value_to_number(&items[0])?;
            let v = value_to_number(&items[1])?;
            DVec2::new(u, v)
        }
        Ok(items) => return Err(format!("must be a number or [u, v], not {} values", items.len())),
        Err(_) => DVec2::splat(value_to_number(value)?),
    };
    if !pair.is_finite() || pair.abs().max_element() > MAX_UV {
        return Err(format!("({}, {}) must be finite and within {MAX_UV:e}", pair.x, pair.y));
    }
    if scale && pair.min_element() <= 0.0 {
        return Err(format!(
            "({}, {}) must be above 0 (a repeat count; flip an image with uv_offset and a \
             mirrored file instead)",
            pair.x, pair.y
        ));
    }
    Ok(pair)
}

/// Reads the texture `value` names (relative to the script; a PNG or JPEG inside the
/// project), once per file.
fn texture(b: &mut Builder, key: &str, value: &Dynamic) -> Result<TextureId, String> {
    let path = value
        .clone()
        .into_string()
        .map_err(|_| format!("`{key}` must be the path of a PNG or JPEG file, as a string"))?;
    let resolved = b.resolve_path(&path)?;
    b.texture(&resolved).map_err(|e| format!("the texture `{path}` ({}): {e}", resolved.display()))
}

/// Sets a file option: the shader or a texture map.
fn set_file(b: &mut Builder, id: usize, key: &str, value: &Dynamic) -> Result<(), String> {
    match key {
        "shader" => {
            let index = shader(b, value)?;
            b.scene.materials[id].shader = Some(index);
        }
        "diffuse_map" => {
            let texture = texture(b, key, value)?;
            b.scene.materials[id].diffuse_map = Some(texture);
        }
        _ => {
            let texture = texture(b, key, value)?;
            b.scene.materials[id].specular_map = Some(texture);
        }
    }
    Ok(())
}

/// Sets option `key` of material `id`: a file option (which reads the file) or another.
fn set_option(b: &mut Builder, id: usize, key: &str, value: &Dynamic) -> Result<(), String> {
    if FILE_OPTIONS.contains(&key) {
        set_file(b, id, key, value)
    } else {
        set(&mut b.scene.materials[id], key, value)
    }
}

/// Materials are made and changed while the script runs, never per frame.
fn not_in_update(b: &Builder, pos: Position) -> Fallible<()> {
    match b.updating {
        Some(_) => Err(runtime_error(
            pos,
            "materials cannot be made or changed inside update(); make one material per look \
             when the script runs and switch objects between them (`h.material = m`)",
        )),
        None => Ok(()),
    }
}

fn material(b: &mut Builder, map: Map, pos: Position) -> Fallible<MaterialHandle> {
    not_in_update(b, pos)?;
    let o = Options::new("material", map, OPTIONS, pos)?;
    b.scene.materials.push(Material::default());
    let id = b.scene.materials.len() - 1;
    let result =
        o.remaining().into_iter().try_for_each(|(key, value)| set_option(b, id, &key, &value));
    if let Err(e) = result {
        b.scene.materials.pop();
        return Err(runtime_error(pos, format!("material: {e}")));
    }
    Ok(MaterialHandle { id })
}

/// Reads and checks the custom shader `value` names (relative to the script), once per
/// file, and returns its index in the scene's shaders.
fn shader(b: &mut Builder, value: &Dynamic) -> Result<usize, String> {
    let path = value
        .clone()
        .into_string()
        .map_err(|_| "`shader` must be the path of a WGSL file, as a string".to_string())?;
    let resolved = b.resolve_path(&path)?;
    if let Some(i) = b.scene.shaders.iter().position(|s| s.path == resolved) {
        return Ok(i);
    }
    let text = std::fs::read_to_string(&resolved)
        .map_err(|e| format!("cannot read the shader `{path}`: {e}"))?;
    let shader = MaterialShader::new(resolved.clone(), text);
    // Checked against the built-in shader now, so a mistake is reported where the script
    // names the file as well as in the file; the pipeline checks it again against the
    // shader in use.
    shader::check_material_shader(&shader, &ShaderSource::builtin())
        .map_err(|e| format!("the shader `{path}` does not compile:\n{e}"))?;
    b.scene.assets.push(resolved);
    b.scene.shaders.push(shader);
    Ok(b.scene.shaders.len() - 1)
}

pub fn register(engine: &mut Engine, builder: &Shared) {
    engine.register_type_with_name::<MaterialHandle>("Material");
    let b = builder.clone();
    engine.register_fn("material", move |ctx: NativeCallContext, map: Map| {
        material(&mut b.borrow_mut(), map, ctx.call_position())
    });
    let b = builder.clone();
    engine.register_fn("material", move |ctx: NativeCallContext| {
        material(&mut b.borrow_mut(), Map::new(), ctx.call_position())
    });
    // Every option is a property too (`m.diffuse_map = "wood.png"`), set the same way.
    for &prop in OPTIONS {
        let b = builder.clone();
        engine.register_fn(
            format!("set${prop}"),
            move |ctx: NativeCallContext, h: &mut MaterialHandle, value: Dynamic| -> Fallible<()> {
                let mut b = b.borrow_mut();
                not_in_update(&b, ctx.call_position())?;
                set_option(&mut b, h.id, prop, &value)
                    .map_err(|e| runtime_error(ctx.call_position(), format!("material: {e}")))
            },
        );
    }
    let b = builder.clone();
    engine.register_get("diffuse", move |h: &mut MaterialHandle| {
        super::values::Rgb(b.borrow().scene.materials[h.id].diffuse)
    });
    let b = builder.clone();
    engine.register_get("ambient", move |h: &mut MaterialHandle| {
        super::values::Rgb(b.borrow().scene.materials[h.id].ambient)
    });
    let b = builder.clone();
    engine.register_get("specular", move |h: &mut MaterialHandle| {
        super::values::Rgb(b.borrow().scene.materials[h.id].specular)
    });
    let b = builder.clone();
    engine.register_get("shininess", move |h: &mut MaterialHandle| {
        b.borrow().scene.materials[h.id].shininess
    });
    let b = builder.clone();
    engine.register_get("emissive", move |h: &mut MaterialHandle| {
        super::values::Rgb(b.borrow().scene.materials[h.id].emissive)
    });
    let b = builder.clone();
    engine.register_get("alpha_cutoff", move |h: &mut MaterialHandle| {
        b.borrow().scene.materials[h.id].alpha_cutoff.map_or(Dynamic::UNIT, Dynamic::from_float)
    });
}

/// `wrap`: one of "repeat", "clamp", "mirror" for both axes, or `[u, v]`, one for each.
fn value_to_wraps(value: &Dynamic) -> Result<Wraps, String> {
    let wrong =
        || "`wrap` must be \"repeat\", \"clamp\" or \"mirror\", or two of them, [u, v]".to_string();
    let one = |v: &Dynamic| match v.clone().into_string().as_deref() {
        Ok("repeat") => Ok(Wrap::Repeat),
        Ok("clamp") => Ok(Wrap::Clamp),
        Ok("mirror") => Ok(Wrap::Mirror),
        _ => Err(wrong()),
    };
    if let Some(pair) = value.clone().try_cast::<rhai::Array>() {
        return match pair.as_slice() {
            [u, v] => Ok(Wraps { u: one(u)?, v: one(v)? }),
            _ => Err(wrong()),
        };
    }
    one(value).map(Wraps::both)
}
