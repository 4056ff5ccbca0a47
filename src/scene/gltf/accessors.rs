//! glTF accessors checked before they are read, and primitives read into footlight meshes.
//! The `gltf` crate's readers trust the file (an accessor past its view, a component type
//! they do not expect, a count of zero can make them panic), so every accessor a primitive
//! uses is checked here first: its type for the attribute, and every byte it reads, sparse
//! parts included, inside its buffer view and the view inside its buffer.

use gltf::accessor::{DataType, Dimensions};
use gltf::mesh::Mode;

use super::buffers::view_bytes;
use super::error::{GltfError, Place};
use crate::scene::deform::{MorphTarget, Shape};
use crate::scene::Mesh;

/// What an accessor is read as.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Use {
    Position,
    Normal,
    TexCoord,
    Color,
    Index,
    /// An animation sampler's key times.
    Time,
    /// An animation's rotation values.
    Rotation,
    /// A skinned vertex's joints (JOINTS_n).
    Joints,
    /// A skinned vertex's joint weights (WEIGHTS_n), and morph weights keyed by a clip.
    Weights,
    /// A skin's inverse bind matrices.
    Matrix,
}

impl Use {
    /// The glTF spec's allowed (type, component type, normalized) for the attribute.
    fn allows(self, dims: Dimensions, data: DataType, normalized: bool) -> bool {
        use DataType::{F32, U16, U32, U8};
        match self {
            Use::Position | Use::Normal => dims == Dimensions::Vec3 && data == F32,
            Use::TexCoord => {
                dims == Dimensions::Vec2
                    && (data == F32 || (normalized && matches!(data, U8 | U16)))
            }
            Use::Color => {
                matches!(dims, Dimensions::Vec3 | Dimensions::Vec4)
                    && (data == F32 || (normalized && matches!(data, U8 | U16)))
            }
            Use::Index => {
                dims == Dimensions::Scalar && !normalized && matches!(data, U8 | U16 | U32)
            }
            Use::Time => dims == Dimensions::Scalar && data == F32,
            Use::Rotation => {
                use DataType::{I16, I8};
                dims == Dimensions::Vec4
                    && (data == F32 || (normalized && matches!(data, I8 | U8 | I16 | U16)))
            }
            Use::Joints => dims == Dimensions::Vec4 && !normalized && matches!(data, U8 | U16),
            Use::Weights => {
                matches!(dims, Dimensions::Vec4 | Dimensions::Scalar)
                    && (data == F32 || (normalized && matches!(data, U8 | U16)))
            }
            Use::Matrix => dims == Dimensions::Mat4 && data == F32,
        }
    }

    fn expected(self) -> &'static str {
        match self {
            Use::Position | Use::Normal => "VEC3 of FLOAT",
            Use::TexCoord => "VEC2 of FLOAT, or of normalized UNSIGNED_BYTE or UNSIGNED_SHORT",
            Use::Color => "VEC3 or VEC4 of FLOAT, or of normalized UNSIGNED_BYTE or UNSIGNED_SHORT",
            Use::Index => "SCALAR of UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT",
            Use::Time => "SCALAR of FLOAT",
            Use::Rotation => {
                "VEC4 of FLOAT, or of normalized BYTE, UNSIGNED_BYTE, SHORT or UNSIGNED_SHORT"
            }
            Use::Joints => "VEC4 of UNSIGNED_BYTE or UNSIGNED_SHORT",
            Use::Weights => {
                "VEC4 (SCALAR for morph weights) of FLOAT, or of normalized \
                             UNSIGNED_BYTE or UNSIGNED_SHORT"
            }
            Use::Matrix => "MAT4 of FLOAT",
        }
    }
}

/// Checks that `accessor` can be read as `what` without reading a byte outside its data.
pub(super) fn check(
    accessor: &gltf::Accessor,
    what: Use,
    buffers: &[Vec<u8>],
) -> Result<(), GltfError> {
    let place = Place::Accessor(accessor.index());
    let (dims, data) = (accessor.dimensions(), accessor.data_type());
    if !what.allows(dims, data, accessor.normalized()) {
        return Err(GltfError::at(
            place,
            format!(
                "is {dims:?} of {data:?}{}; as {what:?} glTF allows {}",
                if accessor.normalized() { " (normalized)" } else { "" },
                what.expected()
            ),
        ));
    }
    if accessor.count() == 0 {
        return Err(GltfError::at(place, "has a count of 0; glTF requires at least 1"));
    }
    let element = accessor.size();
    match (accessor.view(), accessor.sparse()) {
        (Some(view), _) => {
            check_span(place, &view, accessor.offset(), accessor.count(), element, buffers)?
        }
        (None, Some(_)) => {}
        (None, None) => {
            return Err(GltfError::at(place, "has no bufferView (all zeros); nothing to draw"));
        }
    }
    if let Some(sparse) = accessor.sparse() {
        if sparse.count() == 0 {
            return Err(GltfError::at(place, "has a sparse count of 0; glTF requires at least 1"));
        }
        let indices = sparse.indices();
        let size = indices.index_type().size();
        let (view, offset) = (indices.view(), indices.offset());
        check_span(
            Place::Text(&format!("{place}.sparse.indices")),
            &view,
            offset,
            sparse.count(),
            size,
            buffers,
        )?;
        let values = sparse.values();
        let (view, offset) = (values.view(), values.offset());
        check_span(
            Place::Text(&format!("{place}.sparse.values")),
            &view,
            offset,
            sparse.count(),
            element,
            buffers,
        )?;
    }
    Ok(())
}

/// That `count` elements of `element` bytes, `offset` into `view` at its stride, lie inside
/// the view, and the view inside its buffer.
fn check_span(
    place: Place<'_>,
    view: &gltf::buffer::View,
    offset: usize,
    count: usize,
    element: usize,
    buffers: &[Vec<u8>],
) -> Result<(), GltfError> {
    let bytes = view_bytes(view, buffers)?;
    let stride = view.stride().unwrap_or(element);
    if stride < element {
        return Err(GltfError::at(
            format!("bufferViews[{}]", view.index()),
            format!(
                "has a byteStride of {stride}, less than the {element}-byte elements of {place}"
            ),
        ));
    }
    // In u128, a count near 2^64 cannot wrap.
    let end = offset as u128 + stride as u128 * (count as u128 - 1) + element as u128;
    if end > bytes.len() as u128 {
        return Err(GltfError::at(
            place,
            format!(
                "reads {} bytes past bufferView {} ({count} elements of {element} bytes, stride \
                 {stride}, from byte {offset} of its {})",
                end - bytes.len() as u128,
                view.index(),
                bytes.len()
            ),
        ));
    }
    Ok(())
}

/// The vertex data of one primitive, as read.
pub(super) struct Attributes {
    pub positions: Vec<[f32; 3]>,
    pub normals: Vec<[f32; 3]>,
    pub uvs: Vec<[f32; 2]>,
    pub colors: Vec<[f32; 3]>,
    /// Joints and weights (influences 0 without), and morph targets.
    pub shape: Shape,
}

/// Which accessors a primitive's vertices come from (POSITION, NORMAL, the uv set read,
/// COLOR_0, JOINTS_0/WEIGHTS_0 and _1, each morph target's POSITION and NORMAL):
/// primitives with the same ones share what was read.
pub(super) type AttributeKey = Vec<Option<usize>>;

pub(super) fn attribute_key(prim: &gltf::Primitive, uv_set: u32) -> AttributeKey {
    use gltf::Semantic;
    let index = |s: Semantic| prim.get(&s).map(|a| a.index());
    let mut key = vec![
        index(Semantic::Positions),
        index(Semantic::Normals),
        index(Semantic::TexCoords(uv_set)),
        index(Semantic::Colors(0)),
        index(Semantic::Joints(0)),
        index(Semantic::Weights(0)),
        index(Semantic::Joints(1)),
        index(Semantic::Weights(1)),
    ];
    for target in prim.morph_targets() {
        key.push(target.positions().map(|a| a.index()));
        key.push(target.normals().map(|a| a.index()));
    }
    key
}

/// The triangle list of primitive `prim` (at `place`) over its `count` vertices: its
/// indices (each checked to be a vertex) or its vertices in order, strips and fans made
/// lists. `None` for a mode that is not triangles.
pub(super) fn read_triangles(
    prim: &gltf::Primitive,
    place: Place<'_>,
    count: usize,
    buffers: &[Vec<u8>],
) -> Result<Option<Vec<u32>>, GltfError> {
    if matches!(prim.mode(), Mode::Points | Mode::Lines | Mode::LineLoop | Mode::LineStrip) {
        return Ok(None);
    }
    let vertices: Vec<u32> = match prim.indices() {
        Some(accessor) => {
            check(&accessor, Use::Index, buffers)?;
            let reader = prim.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
            let indices: Vec<u32> = reader
                .read_indices()
                .ok_or_else(|| GltfError::at(place, "its indices cannot be read"))?
                .into_u32()
                .collect();
            if let Some((k, &i)) = indices.iter().enumerate().find(|(_, &i)| i as usize >= count) {
                return Err(GltfError::at(
                    format!("accessors[{}]", accessor.index()),
                    format!("index {k} is {i}, past the {count} vertices of {place}"),
                ));
            }
            indices
        }
        None => (0..count as u32).collect(),
    };
    Ok(Some(triangles(prim.mode(), vertices)))
}

/// The vertex attributes of `prim`, each checked before it is read, with equal counts.
pub(super) fn read_attributes(
    prim: &gltf::Primitive,
    place: Place<'_>,
    uv_set: u32,
    buffers: &[Vec<u8>],
) -> Result<Attributes, GltfError> {
    use gltf::Semantic;
    let accessor = |semantic: Semantic, what: Use| -> Result<bool, GltfError> {
        match prim.get(&semantic) {
            Some(a) => check(&a, what, buffers).map(|()| true),
            None => Ok(false),
        }
    };
    if !accessor(Semantic::Positions, Use::Position)? {
        return Err(GltfError::at(place, "has no POSITION attribute"));
    }
    let has_normals = accessor(Semantic::Normals, Use::Normal)?;
    let has_uvs = accessor(Semantic::TexCoords(uv_set), Use::TexCoord)?;
    let has_colors = accessor(Semantic::Colors(0), Use::Color)?;
    let reader = prim.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
    let missing = || GltfError::at(place, "an attribute cannot be read");
    let positions: Vec<[f32; 3]> = reader.read_positions().ok_or_else(missing)?.collect();
    if let Some(k) = positions.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        return Err(GltfError::at(place, format!("POSITION {k} is not a finite number")));
    }
    let normals: Vec<[f32; 3]> = match has_normals {
        true => reader.read_normals().ok_or_else(missing)?.map(unit_or_zero).collect(),
        false => Vec::new(),
    };
    let uvs: Vec<[f32; 2]> = match has_uvs {
        true => reader
            .read_tex_coords(uv_set)
            .ok_or_else(missing)?
            .into_f32()
            .map(|[u, v]| finite_or_zero([u, 1.0 - v]))
            .collect(),
        false => Vec::new(),
    };
    let colors: Vec<[f32; 3]> = match has_colors {
        true => {
            reader.read_colors(0).ok_or_else(missing)?.into_rgb_f32().map(finite_or_zero).collect()
        }
        false => Vec::new(),
    };
    for (name, n) in [("NORMAL", normals.len()), ("TEXCOORD", uvs.len()), ("COLOR_0", colors.len())]
    {
        if n != 0 && n != positions.len() {
            return Err(GltfError::at(
                place,
                format!(
                    "{name} has {n} values for {} positions; glTF needs one per vertex",
                    positions.len()
                ),
            ));
        }
    }
    let shape = Shape {
        targets: read_targets(prim, place, positions.len(), buffers)?,
        ..read_skin_weights(prim, place, positions.len(), buffers)?
    };
    Ok(Attributes { positions, normals, uvs, colors, shape })
}

type JointSet = (Vec<[u16; 4]>, Vec<[f32; 4]>);

/// JOINTS_0/WEIGHTS_0 (and _1, making 8 influences), checked and read, each vertex's
/// weights made to sum to 1 (all 0 stays 0: the vertex is not skinned).
fn read_skin_weights(
    prim: &gltf::Primitive,
    place: Place<'_>,
    count: usize,
    buffers: &[Vec<u8>],
) -> Result<Shape, GltfError> {
    use gltf::Semantic;
    let reader = prim.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
    // Each set's joints and weights.
    let mut sets: Vec<JointSet> = Vec::new();
    for set in 0..2 {
        let (Some(joints), Some(weights)) =
            (prim.get(&Semantic::Joints(set)), prim.get(&Semantic::Weights(set)))
        else {
            break;
        };
        check(&joints, Use::Joints, buffers)?;
        check(&weights, Use::Weights, buffers)?;
        let missing =
            || GltfError::at(place, format!("JOINTS_{set} or WEIGHTS_{set} cannot be read"));
        let j: Vec<[u16; 4]> = reader.read_joints(set).ok_or_else(missing)?.into_u16().collect();
        let w: Vec<[f32; 4]> = reader
            .read_weights(set)
            .ok_or_else(missing)?
            .into_f32()
            .map(|w| w.map(|x| if x.is_finite() && x > 0.0 { x } else { 0.0 }))
            .collect();
        if j.len() != count || w.len() != count {
            return Err(GltfError::at(
                place,
                format!(
                    "JOINTS_{set} has {} and WEIGHTS_{set} {} values for {count} positions; \
                     glTF needs one per vertex",
                    j.len(),
                    w.len()
                ),
            ));
        }
        sets.push((j, w));
    }
    let influences = 4 * sets.len();
    let mut shape = Shape { influences, ..Default::default() };
    for v in 0..if influences == 0 { 0 } else { count } {
        let sum: f32 = sets.iter().map(|(_, w)| w[v].iter().sum::<f32>()).sum();
        for (j, w) in &sets {
            shape.joints.extend_from_slice(&j[v]);
            shape.weights.extend(w[v].iter().map(|x| if sum > 0.0 { x / sum } else { 0.0 }));
        }
    }
    Ok(shape)
}

/// Each morph target's POSITION and NORMAL offsets (zeros for a target without one of
/// them when another target has it), checked and read.
fn read_targets(
    prim: &gltf::Primitive,
    place: Place<'_>,
    count: usize,
    buffers: &[Vec<u8>],
) -> Result<Vec<MorphTarget>, GltfError> {
    let mut targets = Vec::new();
    for (k, target) in prim.morph_targets().enumerate() {
        for accessor in [target.positions(), target.normals()].into_iter().flatten() {
            check(&accessor, Use::Position, buffers)
                .map_err(|e| e.within(&format!("{place}.targets[{k}]")))?;
        }
    }
    let reader = prim.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
    for (k, (positions, normals, _)) in reader.read_morph_targets().enumerate() {
        let offsets = |v: Option<_>| -> Vec<[f32; 3]> {
            v.map_or_else(Vec::new, |v: gltf::accessor::Iter<[f32; 3]>| {
                v.map(finite_or_zero).collect()
            })
        };
        let mut t = MorphTarget { positions: offsets(positions), normals: offsets(normals) };
        if t.positions.is_empty() {
            t.positions = vec![[0.0; 3]; count];
        }
        for (name, n) in [("POSITION", t.positions.len()), ("NORMAL", t.normals.len())] {
            if n != 0 && n != count {
                return Err(GltfError::at(
                    format!("{place}.targets[{k}]"),
                    format!(
                        "{name} has {n} offsets for {count} positions; glTF needs one per vertex"
                    ),
                ));
            }
        }
        targets.push(t);
    }
    if targets.iter().any(|t| !t.normals.is_empty()) {
        for t in targets.iter_mut().filter(|t| t.normals.is_empty()) {
            t.normals = vec![[0.0; 3]; count];
        }
    }
    Ok(targets)
}

fn unit_or_zero(n: [f32; 3]) -> [f32; 3] {
    let v = glam::Vec3::from_array(n);
    if v.is_finite() {
        v.normalize_or_zero().to_array()
    } else {
        [0.0; 3]
    }
}

fn finite_or_zero<const N: usize>(v: [f32; N]) -> [f32; N] {
    v.map(|c| if c.is_finite() { c } else { 0.0 })
}

/// The triangle list of `mode` over `vertices` (the spec's vertex order for strips and
/// fans, which keeps every triangle's winding). A list with a count that is not a multiple
/// of 3 drops its last one or two vertices.
fn triangles(mode: Mode, mut vertices: Vec<u32>) -> Vec<u32> {
    let n = vertices.len();
    match mode {
        Mode::TriangleStrip if n >= 3 => (0..n - 2)
            .flat_map(|i| {
                let odd = i % 2;
                [vertices[i], vertices[i + 1 + odd], vertices[i + 2 - odd]]
            })
            .collect(),
        Mode::TriangleFan if n >= 3 => {
            (1..n - 1).flat_map(|i| [vertices[i], vertices[i + 1], vertices[0]]).collect()
        }
        Mode::Triangles => {
            vertices.truncate(n - n % 3);
            vertices
        }
        _ => Vec::new(),
    }
}

/// The mesh of the triangles `indices` over `a`, with only the vertices they use (many
/// primitives may share one large vertex buffer). Without normals each triangle gets its
/// face normal (the spec's flat shading), its vertices split from its neighbours'.
pub(super) fn mesh_of(a: &Attributes, indices: &[u32]) -> (Mesh, Option<Shape>) {
    let (mesh, origin) = match a.normals.is_empty() {
        true => flat_mesh_of(a, indices),
        false => shared_mesh_of(a, indices),
    };
    let moves = a.shape.influences > 0 || !a.shape.targets.is_empty();
    let shape = moves.then(|| pick_shape(&a.shape, &origin, a.normals.is_empty()));
    (mesh, shape)
}

/// The shape of the vertices `origin` (each made vertex's vertex in `shape`).
fn pick_shape(shape: &Shape, origin: &[u32], flat: bool) -> Shape {
    let k = shape.influences;
    let pick = |v: &[[f32; 3]]| -> Vec<[f32; 3]> {
        if v.is_empty() {
            Vec::new()
        } else {
            origin.iter().map(|&i| v[i as usize]).collect()
        }
    };
    let per = |i: &u32| (*i as usize * k)..(*i as usize * k + k);
    Shape {
        influences: k,
        joints: origin.iter().flat_map(|i| shape.joints[per(i)].iter().copied()).collect(),
        weights: origin.iter().flat_map(|i| shape.weights[per(i)].iter().copied()).collect(),
        targets: shape
            .targets
            .iter()
            .map(|t| MorphTarget { positions: pick(&t.positions), normals: pick(&t.normals) })
            .collect(),
        flat,
    }
}

/// The mesh of triangles that share vertices, with each made vertex's origin.
fn shared_mesh_of(a: &Attributes, indices: &[u32]) -> (Mesh, Vec<u32>) {
    let mut used: Vec<u32> = indices.to_vec();
    used.sort_unstable();
    used.dedup();
    let slot = |i: u32| used.binary_search(&i).expect("a used vertex") as u32;
    let pick = |i: &u32| *i as usize;
    let mesh = Mesh {
        positions: used.iter().map(|i| a.positions[pick(i)]).collect(),
        normals: used.iter().map(|i| a.normals[pick(i)]).collect(),
        uvs: if a.uvs.is_empty() {
            Vec::new()
        } else {
            used.iter().map(|i| a.uvs[pick(i)]).collect()
        },
        colors: if a.colors.is_empty() {
            Vec::new()
        } else {
            used.iter().map(|i| a.colors[pick(i)]).collect()
        },
        indices: indices.iter().map(|&i| slot(i)).collect(),
        ..Default::default()
    };
    (mesh, used)
}

/// Each triangle with vertices of its own and its face normal, with each made vertex's
/// origin.
fn flat_mesh_of(a: &Attributes, indices: &[u32]) -> (Mesh, Vec<u32>) {
    let mut mesh = Mesh::default();
    let mut origin = Vec::with_capacity(indices.len());
    for triangle in indices.chunks_exact(3) {
        let p: Vec<glam::Vec3> =
            triangle.iter().map(|&i| glam::Vec3::from_array(a.positions[i as usize])).collect();
        let normal = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero().to_array();
        for &i in triangle {
            origin.push(i);
            mesh.indices.push(mesh.positions.len() as u32);
            mesh.positions.push(a.positions[i as usize]);
            mesh.normals.push(normal);
            if let Some(uv) = a.uvs.get(i as usize) {
                mesh.uvs.push(*uv);
            }
            if let Some(color) = a.colors.get(i as usize) {
                mesh.colors.push(*color);
            }
        }
    }
    (mesh, origin)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strips_and_fans_become_triangles_in_the_specs_order() {
        let v = vec![0, 1, 2, 3, 4];
        assert_eq!(triangles(Mode::TriangleStrip, v.clone()), [0, 1, 2, 1, 3, 2, 2, 3, 4]);
        assert_eq!(triangles(Mode::TriangleFan, v.clone()), [1, 2, 0, 2, 3, 0, 3, 4, 0]);
        assert_eq!(triangles(Mode::Triangles, v.clone()), [0, 1, 2]);
        assert!(triangles(Mode::TriangleStrip, v[..2].to_vec()).is_empty());
    }
}
