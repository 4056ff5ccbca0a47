//! The scene's hierarchy: every object, group, light and the camera is a node, with its
//! transform keys, its parent and what it is.

use glam::DVec3;

use super::keys::Animated;
use super::light::Light;
use super::mesh::Part;
use super::transform::Transform;
use crate::SourceLoc;

pub type NodeId = usize;

pub type MeshId = usize;

pub type MaterialId = usize;

#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    /// Vertical field of view, degrees.
    pub fov: Animated<f64>,
    pub near: f64,
    pub far: f64,
    /// A world-space point to look at; when set it decides the camera's orientation.
    pub target: Option<Animated<DVec3>>,
    pub up: DVec3,
}

impl Default for Camera {
    fn default() -> Self {
        Self { fov: Animated::new(45.0), near: 0.1, far: 100.0, target: None, up: DVec3::Y }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum NodeKind {
    Group,
    /// `part`: which of the mesh's triangles (all, or one material's run of them).
    Object {
        mesh: MeshId,
        material: MaterialId,
        part: Part,
    },
    Light(Light),
    Camera(Camera),
}

/// A node of the hierarchy: every object, group, light and the camera is one.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// What made it, for messages: "sphere", "spot_light", ...
    pub name: String,
    /// Where the script made it.
    pub loc: SourceLoc,
    pub parent: Option<NodeId>,
    pub transform: Transform,
    pub kind: NodeKind,
    /// `shadows: false` on an object or group: neither it nor anything under it casts a
    /// shadow (it still receives them).
    pub casts_shadows: bool,
}

impl Node {
    /// The earliest and the latest key time over all the node's keyed properties.
    pub fn key_span(&self) -> Option<(f64, f64)> {
        let t = &self.transform;
        let mut spans =
            vec![t.position.track.span(), t.scale.track.span(), t.rotation.track.span()];
        match &self.kind {
            NodeKind::Light(l) => spans.extend(l.key_spans()),
            NodeKind::Camera(c) => {
                spans.push(c.fov.track.span());
                spans.extend(c.target.as_ref().map(|target| target.track.span()));
            }
            NodeKind::Group | NodeKind::Object { .. } => {}
        }
        spans.into_iter().flatten().reduce(|a, b| (a.0.min(b.0), a.1.max(b.1)))
    }
}

impl NodeKind {
    /// Whether its own parameters (a light's, the camera's) have keys.
    pub fn is_animated(&self) -> bool {
        match self {
            NodeKind::Light(l) => l.is_animated(),
            NodeKind::Camera(c) => {
                c.fov.is_animated() || c.target.as_ref().is_some_and(|t| t.is_animated())
            }
            _ => false,
        }
    }
}
