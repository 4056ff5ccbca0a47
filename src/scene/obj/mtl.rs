//! An OBJ's material libraries (MTL files), read by tobj, and each MTL material as
//! footlight's Phong material with the texture files it names.

use std::path::{Path, PathBuf};

use glam::DVec3;

use crate::scene::Material;

/// The texture files of an MTL material, relative paths joined to the MTL's folder with
/// Windows `\` separators made `/`. Whether they exist is the caller's to check.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MtlMaps {
    pub diffuse: Option<PathBuf>,
    pub specular: Option<PathBuf>,
}

/// The materials of an OBJ's libraries, by name (a later library's definition of a name
/// wins, as does a later one within a library), with the files read and not found.
#[derive(Default)]
pub struct Libraries {
    /// Each material, with the library it came from.
    materials: Vec<(tobj::Material, PathBuf)>,
    by_name: std::collections::HashMap<String, usize>,
    /// Libraries that were read.
    pub files: Vec<PathBuf>,
    /// Libraries that could not be read: a load is as good only while they stay absent.
    pub missing: Vec<PathBuf>,
    /// What did not stop the load but the user should know.
    pub warnings: Vec<String>,
}

impl Libraries {
    /// Reads the libraries `names` (as the OBJ wrote them, relative to `folder`).
    pub fn read(names: &[String], folder: &Path) -> Self {
        let mut libraries = Libraries::default();
        for name in names {
            let full = folder.join(name);
            let text = match std::fs::read_to_string(&full) {
                Ok(text) => text,
                Err(e) => {
                    libraries.warnings.push(format!(
                        "material library not loaded ({}: {e}); using the default material",
                        full.display()
                    ));
                    libraries.missing.push(full);
                    continue;
                }
            };
            match tobj::load_mtl_buf(&mut text.as_bytes()) {
                Ok((materials, _)) => {
                    for material in materials {
                        libraries.by_name.insert(material.name.clone(), libraries.materials.len());
                        libraries.materials.push((material, full.clone()));
                    }
                }
                Err(e) => libraries.warnings.push(format!(
                    "material library not loaded ({}: {e}); using the default material",
                    full.display()
                )),
            }
            libraries.files.push(full);
        }
        libraries
    }

    /// The material named `name` and the texture files it names, or none when no library
    /// defines it.
    pub fn material(&self, name: &str) -> Option<(Material, MtlMaps)> {
        let (mtl, library) = &self.materials[*self.by_name.get(name)?];
        let folder = library.parent().unwrap_or(Path::new("."));
        let map =
            |value: &Option<String>| value.as_deref().and_then(map_file).map(|f| folder.join(f));
        let maps =
            MtlMaps { diffuse: map(&mtl.diffuse_texture), specular: map(&mtl.specular_texture) };
        Some((material_from_mtl(mtl), maps))
    }
}

/// The file of an MTL map statement's value: its options (`-s 2 2 1`, `-clamp on`, ...)
/// left out, the rest (which may hold spaces) with `\` made `/`.
pub fn map_file(value: &str) -> Option<String> {
    let mut tokens: Vec<&str> = value.split_whitespace().collect();
    while let Some(first) = tokens.first().filter(|t| t.starts_with('-')) {
        let args = match *first {
            "-o" | "-s" | "-t" => 3,
            "-mm" => 2,
            _ => 1,
        };
        tokens.drain(..(1 + args).min(tokens.len()));
    }
    let file = tokens.join(" ").replace('\\', "/");
    (!file.is_empty()).then_some(file)
}

/// An MTL material's `Ka`, `Kd`, `Ks`, `Ns` and `Ke` as the Phong material (a value that is
/// negative or not finite keeps the default).
fn material_from_mtl(m: &tobj::Material) -> Material {
    let default = Material::default();
    let color = |c: Option<[f32; 3]>, d: DVec3| {
        c.map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64))
            .filter(|c| c.is_finite() && c.min_element() >= 0.0)
            .unwrap_or(d)
    };
    Material {
        ambient: color(m.ambient, default.ambient),
        diffuse: color(m.diffuse, default.diffuse),
        specular: color(m.specular, default.specular),
        shininess: m
            .shininess
            .map(f64::from)
            .filter(|s| s.is_finite() && *s >= 0.0)
            .unwrap_or(default.shininess),
        emissive: color(m.emissive, default.emissive),
        ..default
    }
}
