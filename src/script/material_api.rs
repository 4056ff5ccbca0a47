//! `material(#{..})` and material properties.

use rhai::{Dynamic, Engine, Map, NativeCallContext, Position};

use super::options::{
    in_range, runtime_error, value_to_color, value_to_number, Fallible, Options, MAX_SHININESS,
};
use super::{Builder, MaterialHandle, Shared};
use crate::numbers::Decimal;
use crate::scene::{Material, MaterialShader, Shading};
use crate::shader::{self, ShaderSource};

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
];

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
        "vertex_colors" => {
            m.vertex_colors =
                value.as_bool().map_err(|_| "`vertex_colors` must be true or false".to_string())?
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
    let mut m = Material::default();
    for (key, value) in o.remaining() {
        let set = match key.as_str() {
            "shader" => shader(b, &value).map(|index| m.shader = Some(index)),
            _ => set(&mut m, &key, &value),
        };
        set.map_err(|e| runtime_error(pos, format!("material: {e}")))?;
    }
    b.scene.materials.push(m);
    Ok(MaterialHandle { id: b.scene.materials.len() - 1 })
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
    let b = builder.clone();
    engine.register_fn(
        "set$shader",
        move |ctx: NativeCallContext, h: &mut MaterialHandle, value: Dynamic| -> Fallible<()> {
            let mut b = b.borrow_mut();
            not_in_update(&b, ctx.call_position())?;
            let index = shader(&mut b, &value)
                .map_err(|e| runtime_error(ctx.call_position(), format!("material: {e}")))?;
            b.scene.materials[h.id].shader = Some(index);
            Ok(())
        },
    );
    // Every option but `shader` (registered above, since it reads a file) is set the same way.
    for &prop in OPTIONS.iter().filter(|&&p| p != "shader") {
        let b = builder.clone();
        engine.register_fn(
            format!("set${prop}"),
            move |ctx: NativeCallContext, h: &mut MaterialHandle, value: Dynamic| -> Fallible<()> {
                let mut b = b.borrow_mut();
                not_in_update(&b, ctx.call_position())?;
                set(&mut b.scene.materials[h.id], prop, &value)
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
}
