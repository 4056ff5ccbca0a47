//! Meshes whose vertices move with the frame: glTF skins (vertices moved by joints) and
//! morph targets (vertices moved by weighted offsets). Each frame, a deformed object's mesh
//! is posed on the CPU, once, and both renderers draw that posed mesh
//! (docs/architecture.md, "Skins and morph targets"): so the GPU and the reference draw
//! the same triangles, and `--verify` compares shading, not two skinning codes.
//!
//! The order is glTF's: the morph targets' weighted offsets are added to the base shape,
//! then the skin moves the result. A skinned mesh's vertices are posed in world space (the
//! node that holds it does not move it: the glTF rule), so its object's model matrix is the
//! identity; a mesh with morph targets only stays in its node's space.

use std::sync::Arc;

use glam::{DMat4, Mat3, Mat4, Vec3};

use super::keys::Animated;
use super::mesh::Mesh;
use super::node::{MeshId, NodeId};

/// What moves the vertices of one mesh, vertex by vertex (in the mesh's vertex order).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Shape {
    /// Joint influences a vertex has: 0 (no skin), 4 (JOINTS_0) or 8 (and JOINTS_1).
    pub influences: usize,
    /// `influences` joints a vertex: indices into the skin's joints.
    pub joints: Vec<u16>,
    /// Their weights, summing to 1 for each vertex (or all 0: the vertex is not skinned
    /// and follows the node that holds the mesh).
    pub weights: Vec<f32>,
    pub targets: Vec<MorphTarget>,
    /// The mesh's normals are its faces' (a glTF primitive without NORMAL): they are made
    /// again from the posed triangles.
    pub flat: bool,
}

/// One morph target: an offset for each vertex's position and, when given, its normal.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MorphTarget {
    pub positions: Vec<[f32; 3]>,
    /// Empty when the target moves no normal.
    pub normals: Vec<[f32; 3]>,
}

/// A skin: the nodes that are its joints, and the inverse bind matrix of each (the matrix
/// that takes the mesh's vertices into the joint's space at the bind pose).
#[derive(Clone, Debug, PartialEq)]
pub struct Skin {
    pub joints: Vec<NodeId>,
    pub inverse_bind: Vec<DMat4>,
}

/// An object drawn with a deformed mesh. `mesh` is its own slot of the scene's meshes
/// (the base shape, in the bind pose), so no other object draws it.
#[derive(Clone, Debug, PartialEq)]
pub struct Deformed {
    /// The object node.
    pub node: NodeId,
    pub mesh: MeshId,
    pub shape: Arc<Shape>,
    pub skin: Option<Skin>,
    /// One weight for each morph target, keyed by a clip's `weights` channel.
    pub weights: Vec<Animated<f64>>,
    /// `(start, period)` of a clip played with `repeat: true`, as
    /// [`super::Transform::looping`].
    pub looping: Option<(f64, f64)>,
}

impl Deformed {
    /// Whether its morph weights are keyed.
    pub fn is_animated(&self) -> bool {
        self.weights.iter().any(Animated::is_animated)
    }

    /// The earliest and the latest time a weight is keyed at.
    pub fn key_span(&self) -> Option<(f64, f64)> {
        self.weights
            .iter()
            .filter_map(|w| w.track.span())
            .reduce(|a, b| (a.0.min(b.0), a.1.max(b.1)))
    }

    /// The morph weights at scene time `time`.
    pub fn weights_at(&self, time: f64) -> Vec<f64> {
        let time = super::transform::looped_time(self.looping, time);
        self.weights.iter().map(|w| w.at(time)).collect()
    }

    /// The mesh `base` posed at `time`, given every node's world matrix: in world space
    /// when skinned (see the module's comment), else in the node's space.
    pub fn pose(&self, base: &Mesh, world: &[DMat4], time: f64) -> Mesh {
        let weights = self.weights_at(time);
        let mut mesh = base.clone();
        morph(&mut mesh, &self.shape.targets, &weights);
        if let Some(skin) = &self.skin {
            let joints: Vec<Mat4> = skin
                .joints
                .iter()
                .zip(&skin.inverse_bind)
                .map(|(&j, ibm)| (world[j] * *ibm).as_mat4())
                .collect();
            let holder = world[self.node].as_mat4();
            skin_vertices(&mut mesh, &self.shape, &joints, holder);
        }
        if self.shape.flat {
            flat_normals(&mut mesh);
        }
        mesh
    }
}

/// Adds each target's offsets, times its weight, to the positions and normals; normals are
/// made unit again.
fn morph(mesh: &mut Mesh, targets: &[MorphTarget], weights: &[f64]) {
    let moving: Vec<(&MorphTarget, f32)> = targets
        .iter()
        .zip(weights)
        .filter(|(_, &w)| w != 0.0)
        .map(|(t, &w)| (t, w as f32))
        .collect();
    if moving.is_empty() {
        return;
    }
    for (i, p) in mesh.positions.iter_mut().enumerate() {
        let mut v = Vec3::from_array(*p);
        for (t, w) in &moving {
            v += Vec3::from_array(t.positions[i]) * *w;
        }
        *p = v.to_array();
    }
    if moving.iter().any(|(t, _)| !t.normals.is_empty()) {
        for (i, n) in mesh.normals.iter_mut().enumerate() {
            let mut v = Vec3::from_array(*n);
            for (t, w) in moving.iter().filter(|(t, _)| !t.normals.is_empty()) {
                v += Vec3::from_array(t.normals[i]) * *w;
            }
            *n = v.normalize_or_zero().to_array();
        }
    }
}

/// Moves each vertex by the weighted sum of its joints' matrices (`joints`: each joint's
/// world matrix times its inverse bind matrix); its normal by that sum's cofactor matrix
/// (the inverse transpose up to a positive scale), made unit. A vertex with no weight
/// follows `holder`, the world matrix of the node that holds the mesh.
fn skin_vertices(mesh: &mut Mesh, shape: &Shape, joints: &[Mat4], holder: Mat4) {
    let k = shape.influences;
    for i in 0..mesh.positions.len() {
        let mut m = Mat4::ZERO;
        for j in 0..k {
            let w = shape.weights[i * k + j];
            if w != 0.0 {
                m += joints[shape.joints[i * k + j] as usize] * w;
            }
        }
        if m == Mat4::ZERO {
            m = holder;
        }
        mesh.positions[i] = m.transform_point3(Vec3::from_array(mesh.positions[i])).to_array();
        if let Some(n) = mesh.normals.get_mut(i) {
            *n = (cofactor(m) * Vec3::from_array(*n)).normalize_or_zero().to_array();
        }
    }
}

/// The cofactor matrix of `m`'s upper 3x3 (its inverse transpose times its determinant),
/// with the determinant's sign taken out, so a mirroring matrix keeps normals outward.
fn cofactor(m: Mat4) -> Mat3 {
    let (a, b, c) = (m.x_axis.truncate(), m.y_axis.truncate(), m.z_axis.truncate());
    let cof = Mat3::from_cols(b.cross(c), c.cross(a), a.cross(b));
    if a.dot(b.cross(c)) < 0.0 {
        -cof
    } else {
        cof
    }
}

/// Each triangle's vertices get its face normal (the mesh's vertices are not shared
/// between triangles: the flat meshes glTF's loader makes).
fn flat_normals(mesh: &mut Mesh) {
    for t in mesh.indices.chunks_exact(3) {
        let p = |k: usize| Vec3::from_array(mesh.positions[t[k] as usize]);
        let n = (p(1) - p(0)).cross(p(2) - p(0)).normalize_or_zero().to_array();
        for &i in t {
            mesh.normals[i as usize] = n;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DQuat, DVec3};

    /// A point moved by weighted joint matrices, in f64, as the spec writes it.
    fn skinned_point(joints: &[(DMat4, f64)], p: DVec3) -> DVec3 {
        let m = joints.iter().fold(DMat4::ZERO, |acc, (j, w)| acc + *j * *w);
        m.transform_point3(p)
    }

    fn strip() -> Mesh {
        Mesh {
            name: "strip".into(),
            positions: vec![[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]],
            normals: vec![[0.0, 0.0, 1.0]; 3],
            indices: vec![0, 1, 2],
            ..Default::default()
        }
    }

    #[test]
    fn a_vertex_moves_by_its_joints_weighted_matrices() {
        // Two joints: one still, one turned 90 degrees about Z at the origin; the bind
        // pose is the identity. A vertex half on each moves to the mean of both images.
        let turn = DMat4::from_quat(DQuat::from_rotation_z(std::f64::consts::FRAC_PI_2));
        let world = vec![DMat4::IDENTITY, DMat4::IDENTITY, turn];
        let shape = Shape {
            influences: 4,
            joints: [[0, 1, 0, 0], [0, 1, 0, 0], [1, 0, 0, 0]].concat(),
            weights: [[1.0, 0.0, 0.0, 0.0], [0.5, 0.5, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]].concat(),
            ..Default::default()
        };
        let skin = Skin { joints: vec![1, 2], inverse_bind: vec![DMat4::IDENTITY; 2] };
        let d = Deformed {
            node: 0,
            mesh: 0,
            shape: Arc::new(shape),
            skin: Some(skin),
            weights: Vec::new(),
            looping: None,
        };
        let posed = d.pose(&strip(), &world, 0.0);
        // (0, 1, 0) half still, half turned to (-1, 0, 0); (1, 1, 0) turned to (-1, 1, 0).
        assert_eq!(posed.positions[1], [-0.5, 0.5, 0.0]);
        let p = posed.positions[2];
        assert!((p[0] + 1.0).abs() < 1e-6 && (p[1] - 1.0).abs() < 1e-6, "{p:?}");
        let expected = skinned_point(&[(DMat4::IDENTITY, 0.5), (turn, 0.5)], DVec3::Y);
        assert!((DVec3::new(-0.5, 0.5, 0.0) - expected).length() < 1e-12);
        // Rotations about Z keep the normal (0, 0, 1).
        assert_eq!(posed.normals[2], [0.0, 0.0, 1.0]);
    }

    #[test]
    fn morph_weights_add_their_targets_offsets() {
        let target = MorphTarget {
            positions: vec![[0.0, 0.0, 2.0], [0.0; 3], [0.0; 3]],
            normals: Vec::new(),
        };
        let shape = Shape { targets: vec![target], flat: true, ..Default::default() };
        let d = Deformed {
            node: 0,
            mesh: 0,
            shape: Arc::new(shape),
            skin: None,
            weights: vec![Animated::new(0.25)],
            looping: None,
        };
        let posed = d.pose(&strip(), &[DMat4::IDENTITY], 0.0);
        assert_eq!(posed.positions[0], [0.0, 0.0, 0.5]);
        // Flat normals are made again from the moved triangle: (0,0,.5) (0,1,0) (1,1,0).
        let n = Vec3::from_array(posed.normals[0]);
        let expected = Vec3::new(0.0, 1.0, -0.5).cross(Vec3::new(1.0, 1.0, -0.5)).normalize();
        assert!((n - expected).length() < 1e-6, "{n:?}");
    }

    #[test]
    fn a_mirroring_joint_keeps_normals_on_the_side_it_mirrors_them_to() {
        let mirror = Mat4::from_scale(Vec3::new(1.0, 1.0, -1.0));
        let n = cofactor(mirror) * Vec3::Z;
        assert_eq!(n, -Vec3::Z);
        let stretch = Mat4::from_scale(Vec3::new(2.0, 1.0, 1.0));
        // A normal of the plane x = y under x stretched by 2: (1, -1) -> (1/2, -1).
        let n = (cofactor(stretch) * Vec3::new(1.0, -1.0, 0.0)).normalize();
        assert!((n - Vec3::new(0.5, -1.0, 0.0).normalize()).length() < 1e-6);
    }
}
