//! A scene evaluated at one time: world transforms, the camera, and lights in world space.
//! This is everything a renderer needs for one frame, and two frames that compare equal
//! (ignoring their index and time) are the same picture.

use std::f64::consts::FRAC_PI_2;
use std::sync::Arc;

use glam::{DMat4, DQuat, DVec3};

use super::light::{Light, LightParams, LightType, ShadowSettings};
use super::mesh::{Mesh, Part};
use super::node::{MaterialId, MeshId, Node, NodeId, NodeKind};
use super::transform::look_at_rotation;
use crate::{Error, Result};

/// The largest magnitude of an element of a node's world matrix, where parent scales and
/// offsets multiply: it keeps every distance, and its square, finite in 32-bit floats.
pub const MAX_WORLD: f64 = 1e12;

#[derive(Clone, Debug, PartialEq)]
pub struct CameraState {
    /// World position of the eye.
    pub position: DVec3,
    /// World orientation: the camera looks down its local -Z.
    pub rotation: DQuat,
    /// Vertical field of view, radians.
    pub fov_y: f64,
    pub near: f64,
    pub far: f64,
}

impl CameraState {
    /// World to camera: the inverse of the camera's world matrix (rotation and translation).
    pub fn view(&self) -> DMat4 {
        DMat4::from_rotation_translation(self.rotation, self.position).inverse()
    }

    /// Perspective projection, depth range [0, 1] (glam `perspective_rh`): near -> 0.
    pub fn projection(&self, aspect: f64) -> DMat4 {
        DMat4::perspective_rh(self.fov_y, aspect, self.near, self.far)
    }

    /// The same projection with reversed depth (near -> 1, far -> 0), which the GPU uses
    /// for its even precision; it clips and places pixels exactly as [`Self::projection`].
    pub fn projection_reverse_z(&self, aspect: f64) -> DMat4 {
        DMat4::perspective_rh(self.fov_y, aspect, self.far, self.near)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct ObjectState {
    pub node: NodeId,
    pub mesh: MeshId,
    pub material: MaterialId,
    /// Which of the mesh's triangles it draws.
    pub part: Part,
    /// Object to world.
    pub model: DMat4,
    /// Whether it casts shadows: neither it nor an ancestor has `shadows: false`.
    pub casts_shadows: bool,
}

#[derive(Clone, Debug, PartialEq)]
pub struct LightState {
    pub node: NodeId,
    pub kind: LightType,
    /// World position (unused by directional lights).
    pub position: DVec3,
    /// Unit world direction the light travels (unused by point lights).
    pub direction: DVec3,
    pub ambient: DVec3,
    pub diffuse: DVec3,
    pub specular: DVec3,
    /// `(kc, kl, kq)`; `(1, 0, 0)` for directional lights.
    pub attenuation: DVec3,
    /// Half-angles in radians (spot lights; a right angle otherwise). The scene keeps the
    /// script's degrees, so a script reads back what it set; frames are in radians, and
    /// this is the one place they are converted.
    pub inner: f64,
    pub outer: f64,
    /// The light's shadow settings when it casts shadows.
    pub shadow: Option<ShadowSettings>,
    /// Point and spot lights: where their window reaches zero (none: they reach everywhere).
    pub range: Option<f64>,
}

impl LightState {
    /// A white point light at `position` (kc 1, kq 4, no range): the tests' light.
    #[cfg(test)]
    pub fn test_point(position: DVec3) -> Self {
        LightState {
            node: 0,
            kind: LightType::Point,
            position,
            direction: DVec3::NEG_Y,
            ambient: DVec3::ZERO,
            diffuse: DVec3::splat(0.8),
            specular: DVec3::splat(0.2),
            attenuation: DVec3::new(1.0, 0.0, 4.0),
            inner: std::f64::consts::FRAC_PI_2,
            outer: std::f64::consts::FRAC_PI_2,
            shadow: None,
            range: None,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct FrameState {
    pub index: u32,
    pub time: f64,
    pub camera: CameraState,
    pub objects: Vec<ObjectState>,
    pub lights: Vec<LightState>,
    pub ambient: DVec3,
    pub background: DVec3,
    /// Whether a shader of the scene reads the time, which then is part of the picture.
    pub time_matters: bool,
    /// The meshes posed for this frame (skins, morph targets: `deform.rs`), each standing
    /// for the scene's mesh of that id.
    pub posed: Vec<(MeshId, Arc<Mesh>)>,
}

impl FrameState {
    /// Whether two frames show the same picture (everything but their index, and their
    /// time unless a shader reads it).
    pub fn same_picture(&self, other: &FrameState) -> bool {
        (!(self.time_matters || other.time_matters) || self.time == other.time)
            && self.camera == other.camera
            && self.objects == other.objects
            && self.lights == other.lights
            && self.ambient == other.ambient
            && self.background == other.background
            && self.posed.len() == other.posed.len()
            && self.posed.iter().zip(&other.posed).all(|((a, m), (b, n))| {
                a == b
                    && (Arc::ptr_eq(m, n) || (m.positions == n.positions && m.normals == n.normals))
            })
    }

    /// The mesh `id` as this frame draws it: posed, or the scene's.
    pub fn mesh<'a>(&'a self, meshes: &'a [Arc<Mesh>], id: MeshId) -> &'a Mesh {
        match self.posed.iter().find(|(m, _)| *m == id) {
            Some((_, posed)) => posed,
            None => &meshes[id],
        }
    }
}

/// Whether node `id` casts shadows: no node from it up to the root says `shadows: false`.
fn casts_shadows(nodes: &[Node], id: NodeId) -> bool {
    let mut at = Some(id);
    while let Some(n) = at {
        if !nodes[n].casts_shadows {
            return false;
        }
        at = nodes[n].parent;
    }
    true
}

/// What [`evaluate`] gives: a frame's camera, objects and lights, and every node's world
/// matrix (which skins pose their meshes with).
pub struct Evaluated {
    pub camera: CameraState,
    pub objects: Vec<ObjectState>,
    pub lights: Vec<LightState>,
    pub world: Vec<DMat4>,
}

/// The camera, objects and lights of a frame at `time`, and every node's world matrix,
/// from its nodes (the script's, or those `update` gave for the frame) and the camera
/// node's index.
pub fn evaluate(nodes: &[Node], camera: NodeId, time: f64) -> Result<Evaluated> {
    let world = world_matrices(nodes, time);
    check_world(nodes, &world, time)?;
    let camera = camera_state(nodes, camera, time, &world)?;
    let mut objects = Vec::new();
    let mut lights = Vec::new();
    for (id, node) in nodes.iter().enumerate() {
        match &node.kind {
            NodeKind::Object { mesh, material, part } => objects.push(ObjectState {
                node: id,
                mesh: *mesh,
                material: *material,
                part: *part,
                model: world[id],
                casts_shadows: casts_shadows(nodes, id),
            }),
            NodeKind::Light(light) => lights.push(light_state(nodes, id, light, &world, time)?),
            NodeKind::Group | NodeKind::Camera(_) => {}
        }
    }
    Ok(Evaluated { camera, objects, lights, world })
}

/// Light node `id` at `time`, in world space; its angles in radians.
fn light_state(
    nodes: &[Node],
    id: NodeId,
    light: &Light,
    world: &[DMat4],
    time: f64,
) -> Result<LightState> {
    let position = world[id].w_axis.truncate();
    // The world direction is the world matrix applied to local -Z; with a scaled parent
    // the rotation alone would be wrong, so transform a vector. When its length underflows
    // (a scale of 1e-300) it is rescaled first; a zero scale falls back to the rotations
    // alone.
    let along = world[id].transform_vector3(DVec3::NEG_Z);
    let largest = along.abs().max_element();
    let direction = along
        .try_normalize()
        .or_else(|| (largest > 0.0).then(|| (along / largest).try_normalize())?)
        .unwrap_or_else(|| world_rotation(nodes, id, time) * DVec3::NEG_Z);
    let (kind, attenuation, inner, outer) = match &light.kind {
        LightParams::Directional => {
            (LightType::Directional, DVec3::new(1.0, 0.0, 0.0), FRAC_PI_2, FRAC_PI_2)
        }
        LightParams::Point { attenuation } => {
            (LightType::Point, attenuation.at(time), FRAC_PI_2, FRAC_PI_2)
        }
        LightParams::Spot { attenuation, inner, outer } => {
            let (inner, outer) = (inner.at(time), outer.at(time));
            if inner > outer {
                return Err(Error::located(
                    nodes[id].loc.clone(),
                    format!(
                        "spot_light: at t = {time} s its keys give inner ({inner}) larger than \
                         outer ({outer}); key them so inner <= outer at every time"
                    ),
                ));
            }
            (LightType::Spot, attenuation.at(time), inner.to_radians(), outer.to_radians())
        }
    };
    Ok(LightState {
        node: id,
        kind,
        position,
        direction,
        ambient: light.ambient.at(time),
        diffuse: light.diffuse.at(time),
        specular: light.specular.at(time),
        attenuation,
        inner,
        outer,
        shadow: light.cast_shadows.then_some(light.shadow),
        range: light.range.filter(|_| kind != LightType::Directional),
    })
}

/// The camera node `id` at `time`: where it is, where it looks (its target, else its
/// rotation), its field of view in radians.
fn camera_state(nodes: &[Node], id: NodeId, time: f64, world: &[DMat4]) -> Result<CameraState> {
    let node = &nodes[id];
    let NodeKind::Camera(camera) = &node.kind else {
        return Err(Error::Internal("the camera node is not a camera".into()));
    };
    let (_, rotation, position) = world[id].to_scale_rotation_translation();
    // A zero or vanishing scale on the camera or a parent leaves no rotation to read from
    // the matrix: then the rotations alone decide.
    let node_rotation = if rotation.is_finite() && rotation.is_normalized() {
        rotation
    } else {
        world_rotation(nodes, id, time)
    };
    let rotation = match &camera.target {
        Some(target) => {
            let target = target.at(time);
            look_at_rotation(position, target, camera.up).ok_or_else(|| {
                Error::located(
                    node.loc.clone(),
                    format!(
                        "camera: at t = {time} s the camera is at its target {target}, so it \
                         looks nowhere; move it or the target"
                    ),
                )
            })?
        }
        None => node_rotation,
    };
    Ok(CameraState {
        position,
        rotation,
        fov_y: camera.fov.at(time).to_radians(),
        near: camera.near,
        far: camera.far,
    })
}

/// Each node's world matrix within [`MAX_WORLD`]: every script value is bounded, but a
/// hierarchy multiplies parent scales and offsets, so the product is checked where it is
/// made, and the error names the node.
fn check_world(nodes: &[Node], world: &[DMat4], time: f64) -> Result<()> {
    for (node, m) in nodes.iter().zip(world) {
        let largest = m.to_cols_array().iter().fold(0.0f64, |a, e| a.max(e.abs()));
        // `max` skips NaN, so finiteness is asked separately.
        if !m.is_finite() || largest > MAX_WORLD {
            return Err(Error::located(
                node.loc.clone(),
                format!(
                    "{}: at t = {time} s its world transform (its own position and scale \
                     times its parents') reaches {largest:e}, beyond the {MAX_WORLD:e} \
                     footlight draws; make the parents' scales or the offsets smaller",
                    node.name
                ),
            ));
        }
    }
    Ok(())
}

/// The product of the rotations of a node and its ancestors, scales left out: the world
/// orientation when scales make the world matrix singular.
fn world_rotation(nodes: &[Node], id: NodeId, time: f64) -> DQuat {
    let mut rotation = DQuat::IDENTITY;
    let mut at = Some(id);
    while let Some(n) = at {
        let t = &nodes[n].transform;
        rotation = t.rotation.at(t.key_time(time)).quat * rotation;
        at = nodes[n].parent;
    }
    rotation.normalize()
}

/// World matrix of every node at `time`: parent world * local. Parent links never form
/// a cycle (the script layer refuses those).
pub fn world_matrices(nodes: &[Node], time: f64) -> Vec<DMat4> {
    let mut world: Vec<Option<DMat4>> = vec![None; nodes.len()];
    for id in 0..nodes.len() {
        world_of(nodes, id, time, &mut world);
    }
    world.into_iter().map(|m| m.unwrap_or(DMat4::IDENTITY)).collect()
}

fn world_of(nodes: &[Node], id: NodeId, time: f64, memo: &mut [Option<DMat4>]) -> DMat4 {
    if let Some(m) = memo[id] {
        return m;
    }
    let local = nodes[id].transform.matrix_at(time);
    let m = match nodes[id].parent {
        Some(parent) => world_of(nodes, parent, time, memo) * local,
        None => local,
    };
    memo[id] = Some(m);
    m
}
