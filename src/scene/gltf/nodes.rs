//! The node tree of a glTF scene: transforms, and the meshes, lights
//! (`KHR_lights_punctual`) and cameras on its nodes, as footlight values.

use std::f64::consts::PI;

use glam::{DMat4, DQuat, DVec3};

use super::error::GltfError;
use crate::scene::keys::Animated;
use crate::scene::light::{Light, LightParams};
use crate::scene::transform::{Rotation, Transform};
use crate::scene::{CLIP, MAX_COORDINATE};

/// Which of the file's scenes to load.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum SceneChoice {
    /// The file's `scene`, else its first, else every node that is no node's child.
    #[default]
    Default,
    Index(usize),
    Name(String),
}

/// A camera of the file, as it is placed by the node that holds it.
#[derive(Clone, Debug, PartialEq)]
pub enum GltfCamera {
    /// Vertical field of view in degrees; near and far clip distances (far fitted when the
    /// file gives none: an infinite projection).
    Perspective { name: String, fov: f64, near: f64, far: f64 },
    /// footlight has no orthographic camera: choosing one is an error that names it.
    Orthographic { name: String },
}

impl GltfCamera {
    pub fn name(&self) -> &str {
        match self {
            GltfCamera::Perspective { name, .. } | GltfCamera::Orthographic { name } => name,
        }
    }
}

/// One node of the chosen scene.
#[derive(Clone, Debug)]
pub struct GltfNode {
    /// Its `name`, when it has one.
    pub name: Option<String>,
    /// Its index in the file's `nodes`.
    pub index: usize,
    /// An index into [`super::GltfLoad::nodes`] (always before this one); `None` for a root.
    pub parent: Option<usize>,
    pub transform: Transform,
    /// The index of its mesh in the file's `meshes`.
    pub mesh: Option<usize>,
    /// Indices into [`super::GltfLoad::primitives`].
    pub primitives: Vec<usize>,
    /// Its light, with the light's name.
    pub light: Option<(String, Light)>,
    pub camera: Option<GltfCamera>,
    /// Its skin: an index into [`super::GltfLoad::skins`].
    pub skin: Option<usize>,
    /// Its mesh's morph weights: the node's `weights`, else the mesh's, else none (zeros).
    pub weights: Vec<f64>,
}

/// A node's morph weights: its own, else its mesh's, each finite (else 0).
fn morph_weights(node: &gltf::Node) -> Vec<f64> {
    let weights = node.weights().or_else(|| node.mesh().and_then(|m| m.weights()));
    let finite = |w: &f32| if w.is_finite() { f64::from(*w) } else { 0.0 };
    weights.map_or_else(Vec::new, |w| w.iter().map(finite).collect())
}

/// The root nodes of the scene `choice` names.
pub(super) fn scene_roots(
    doc: &gltf::Document,
    choice: &SceneChoice,
) -> Result<Vec<usize>, GltfError> {
    let names = || {
        doc.scenes()
            .map(|s| format!("`{}`", s.name().unwrap_or("(unnamed)")))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let scene = match choice {
        SceneChoice::Default => doc.default_scene().or_else(|| doc.scenes().next()),
        SceneChoice::Index(i) => Some(doc.scenes().nth(*i).ok_or_else(|| {
            GltfError::file(format!(
                "it has {} scene(s); there is no scene {i}",
                doc.scenes().count()
            ))
        })?),
        SceneChoice::Name(name) => {
            Some(doc.scenes().find(|s| s.name() == Some(name)).ok_or_else(|| {
                GltfError::file(format!(
                    "it has no scene named `{name}`; its scenes are {}",
                    names()
                ))
            })?)
        }
    };
    Ok(match scene {
        Some(scene) => scene.nodes().map(|n| n.index()).collect(),
        None => {
            // No scenes: every node that is no node's child.
            let mut child = vec![false; doc.nodes().count()];
            doc.nodes().flat_map(|n| n.children()).for_each(|c| child[c.index()] = true);
            (0..child.len()).filter(|&i| !child[i]).collect()
        }
    })
}

/// Reads the tree under `roots`, parents before children. A node reached twice (a cycle,
/// or a node with two parents) is an error: glTF's nodes form trees.
pub(super) fn read_tree(
    doc: &gltf::Document,
    roots: &[usize],
    mesh_primitives: &mut dyn FnMut(&gltf::Mesh) -> Result<Vec<usize>, GltfError>,
) -> Result<(Vec<GltfNode>, Vec<String>), GltfError> {
    let mut warnings = Vec::new();
    let all: Vec<gltf::Node> = doc.nodes().collect();
    let mut seen = vec![false; all.len()];
    let mut out = Vec::new();
    let mut stack: Vec<(usize, Option<usize>)> = roots.iter().rev().map(|&r| (r, None)).collect();
    while let Some((index, parent)) = stack.pop() {
        let place = format!("nodes[{index}]");
        if std::mem::replace(&mut seen[index], true) {
            return Err(GltfError::at(
                place,
                "is reached twice (a node is its own ancestor, or has two parents); glTF nodes form trees",
            ));
        }
        let node = &all[index];
        let primitives = match node.mesh() {
            Some(mesh) => mesh_primitives(&mesh)?,
            None => Vec::new(),
        };
        out.push(GltfNode {
            name: node.name().map(str::to_owned),
            index,
            parent,
            transform: transform(node, &place, &mut warnings)?,
            mesh: node.mesh().map(|m| m.index()),
            primitives,
            light: node.light().map(|l| light(&l)).transpose()?,
            camera: node.camera().map(|c| camera(&c)).transpose()?,
            skin: node.skin().map(|s| s.index()),
            weights: morph_weights(node),
        });
        let me = out.len() - 1;
        stack.extend(
            node.children().map(|c| (c.index(), Some(me))).collect::<Vec<_>>().into_iter().rev(),
        );
    }
    Ok((out, warnings))
}

/// A node's `matrix` or TRS as footlight's translation, rotation and scale. A matrix is
/// decomposed (a negative determinant becomes a negative scale, which flips the winding as
/// the matrix does); one with shear loses it, with a warning.
fn transform(
    node: &gltf::Node,
    place: &str,
    warnings: &mut Vec<String>,
) -> Result<Transform, GltfError> {
    let (t, r, s) = match node.transform() {
        gltf::scene::Transform::Matrix { matrix } => {
            let m = DMat4::from_cols_array_2d(&matrix.map(|c| c.map(f64::from)));
            if !m.is_finite() {
                return Err(GltfError::at(
                    place,
                    "its matrix has a value that is not a finite number",
                ));
            }
            let (s, r, t) = m.to_scale_rotation_translation();
            // A matrix with a zero scale has no rotation to read (it draws nothing).
            let r = if r.is_finite() && r.is_normalized() { r } else { DQuat::IDENTITY };
            let back = DMat4::from_scale_rotation_translation(s, r, t);
            let scale = m.to_cols_array().iter().fold(1e-30f64, |a, v| a.max(v.abs()));
            let off = (back - m).to_cols_array().iter().fold(0.0f64, |a, v| a.max(v.abs()));
            if off > 1e-5 * scale {
                warnings.push(format!(
                    "{place} has a sheared matrix; footlight draws it without the shear"
                ));
            }
            (t, r, s)
        }
        gltf::scene::Transform::Decomposed { translation, rotation, scale } => {
            let [x, y, z, w] = rotation.map(f64::from);
            let q = DQuat::from_xyzw(x, y, z, w);
            let q = match q.is_finite() && q.length() > 1e-12 {
                true => q.normalize(),
                false => return Err(GltfError::at(place, "its rotation is not a unit quaternion")),
            };
            (
                DVec3::from_array(translation.map(f64::from)),
                q,
                DVec3::from_array(scale.map(f64::from)),
            )
        }
    };
    for (what, v) in [("translation", t), ("scale", s)] {
        if !v.is_finite() || v.abs().max_element() > MAX_COORDINATE {
            return Err(GltfError::at(place, format!("its {what} {v} is not a number within 1e9")));
        }
    }
    Ok(Transform {
        position: Animated::new(t),
        rotation: Animated::new(Rotation::from_quat(r)),
        scale: Animated::new(s),
        looping: None,
    })
}

/// A `KHR_lights_punctual` light as footlight's, by docs/scripting.md's rule: colour
/// `color * intensity / pi` (candela for point and spot lights, lux for directional ones,
/// so that a white Lambertian surface shows what a physically based viewer shows), the
/// inverse-square falloff `kq = 1`, the cone's angles as the smooth cone's.
fn light(l: &gltf::khr_lights_punctual::Light) -> Result<(String, Light), GltfError> {
    use gltf::khr_lights_punctual::Kind;
    let place = format!("KHR_lights_punctual.lights[{}]", l.index());
    let name = l.name().map_or_else(|| place.clone(), str::to_owned);
    let colour = DVec3::from_array(l.color().map(f64::from)) * l.intensity() as f64 / PI;
    if !colour.is_finite() || colour.min_element() < 0.0 || colour.max_element() > 1e6 {
        return Err(GltfError::at(
            place,
            format!("its colour times intensity ({colour}) is not within 0..1e6"),
        ));
    }
    let inverse_square = || Animated::new(DVec3::new(0.0, 0.0, 1.0));
    let params = match l.kind() {
        Kind::Directional => LightParams::Directional,
        Kind::Point => LightParams::Point { attenuation: inverse_square() },
        Kind::Spot { inner_cone_angle, outer_cone_angle } => {
            let (inner, outer) = (inner_cone_angle as f64, outer_cone_angle as f64);
            if !(0.0 <= inner && inner <= outer && outer <= PI / 2.0) {
                return Err(GltfError::at(
                    place,
                    format!("its cone angles (inner {inner}, outer {outer}) are not 0 <= inner <= outer <= pi/2"),
                ));
            }
            LightParams::Spot {
                attenuation: inverse_square(),
                inner: Animated::new(inner.to_degrees()),
                outer: Animated::new(outer.to_degrees()),
            }
        }
    };
    let range = l.range().map(f64::from);
    if range.is_some_and(|r| !(r > 0.0 && r <= crate::scene::MAX_COORDINATE)) {
        return Err(GltfError::at(place, format!("its range ({:?}) is not above 0", l.range())));
    }
    let mut light = Light::new(params);
    light.diffuse = Animated::new(colour);
    light.specular = Animated::new(colour);
    light.range = range.filter(|_| !matches!(l.kind(), Kind::Directional));
    Ok((name, light))
}

fn camera(c: &gltf::Camera) -> Result<GltfCamera, GltfError> {
    let place = format!("cameras[{}]", c.index());
    let name = c.name().map_or_else(|| place.clone(), str::to_owned);
    match c.projection() {
        gltf::camera::Projection::Orthographic(_) => Ok(GltfCamera::Orthographic { name }),
        gltf::camera::Projection::Perspective(p) => {
            let fov = (p.yfov() as f64).to_degrees();
            let near = p.znear() as f64;
            if !(fov > 0.0 && fov < 180.0) {
                return Err(GltfError::at(
                    place,
                    format!("its yfov ({} rad) is not between 0 and pi", p.yfov()),
                ));
            }
            if CLIP.check(near).is_err() {
                return Err(GltfError::at(
                    place,
                    format!("its znear ({near}) is not within 1e-6..1e9"),
                ));
            }
            let far = p.zfar().map_or(near * 1e6, f64::from).min(CLIP.max);
            if far.is_nan() || far <= near {
                return Err(GltfError::at(
                    place,
                    format!("its zfar ({far}) is not beyond znear ({near})"),
                ));
            }
            Ok(GltfCamera::Perspective { name, fov, near, far })
        }
    }
}
