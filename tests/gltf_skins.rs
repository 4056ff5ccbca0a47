//! glTF skins and morph targets: posed vertices where the spec's formulas put them (the
//! expected values computed here with glam from the spec, not from footlight's code), the
//! mesh node's own transform ignored under a skin, morph weights keyed by a clip in each
//! interpolation, the skips kept honest (a renderer that drew one pose draws the next as a
//! fresh one does, shadows included, and two poses are never the same picture), and
//! broken skins as errors.

mod common;

use base64::Engine as _;
use footlight::render::{GpuRenderer, ReferenceRenderer, ShaderSource};
use footlight::scene::{FrameState, Scene};
use glam::{DMat4, DQuat, DVec3};

use common::TestProject;

/// One accessor's data: its bytes, glTF type, count, component type.
struct Data {
    bytes: Vec<u8>,
    kind: &'static str,
    count: usize,
    component: u32,
}

fn f32s(values: &[f32], kind: &'static str, count: usize) -> Data {
    Data {
        bytes: values.iter().flat_map(|v| v.to_le_bytes()).collect(),
        kind,
        count,
        component: 5126,
    }
}

fn mat4(m: DMat4) -> Vec<f32> {
    m.to_cols_array().iter().map(|&v| v as f32).collect()
}

/// `json` (the file's nodes, meshes, skins and animations, as JSON members) with one
/// base64 buffer holding `data`, accessor `k` reading `data[k]`.
fn file_with(json: &str, data: &[Data]) -> String {
    let (mut bin, mut views, mut accessors) = (Vec::new(), Vec::new(), Vec::new());
    for (k, d) in data.iter().enumerate() {
        let start = bin.len();
        bin.extend_from_slice(&d.bytes);
        while bin.len() % 4 != 0 {
            bin.push(0);
        }
        views
            .push(format!(r#"{{"buffer":0,"byteOffset":{start},"byteLength":{}}}"#, d.bytes.len()));
        // POSITION accessors need their bounds; the first accessor is always one here.
        let bounds = if k == 0 { r#","min":[-9,-9,-9],"max":[9,9,9]"# } else { "" };
        accessors.push(format!(
            r#"{{"bufferView":{k},"componentType":{},"count":{},"type":"{}"{bounds}}}"#,
            d.component, d.count, d.kind
        ));
    }
    let uri = format!(
        "data:application/octet-stream;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(&bin)
    );
    format!(
        r#"{{"asset":{{"version":"2.0"}},{json},
"buffers":[{{"byteLength":{},"uri":"{uri}"}}],"bufferViews":[{}],"accessors":[{}]}}"#,
        bin.len(),
        views.join(","),
        accessors.join(",")
    )
}

const TRIANGLE: [f32; 9] = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 2.0, 0.0];

/// The inverse bind matrices of the skin file: each joint's bind-pose world inverted.
fn inverse_binds() -> [DMat4; 2] {
    let root = DMat4::from_translation(DVec3::new(0.5, 0.0, 0.0));
    let tip = root * DMat4::from_translation(DVec3::Y);
    [root.inverse(), tip.inverse()]
}

/// A triangle skinned to joints `root` (translated (0.5, 0, 0), then keyed to (1.5, 0, 0)
/// over 1 s) and its child `tip` (one up, keyed from no turn to 90 degrees about Z); the
/// mesh node `skinned` has a translation of its own, which a skin ignores. `joints`:
/// each vertex's two joints (u8); `ibm_count`: how many inverse bind matrices.
fn skin_file(joints: [u8; 6], ibm_count: usize) -> String {
    let [ibm0, ibm1] = inverse_binds();
    let quarter = (45f64).to_radians();
    let joints: Vec<u8> = joints.chunks(2).flat_map(|j| [j[0], j[1], 0, 0]).collect();
    let ibms: Vec<f32> = [mat4(ibm0), mat4(ibm1)].concat()[..16 * ibm_count].to_vec();
    let data = [
        f32s(&TRIANGLE, "VEC3", 3),
        f32s(&[0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0], "VEC3", 3),
        Data { bytes: joints, kind: "VEC4", count: 3, component: 5121 },
        f32s(&[1.0, 0.0, 0.0, 0.0, 0.25, 0.75, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0], "VEC4", 3),
        f32s(&ibms, "MAT4", ibm_count),
        f32s(&[0.0, 1.0], "SCALAR", 2),
        f32s(&[0.5, 0.0, 0.0, 1.5, 0.0, 0.0], "VEC3", 2),
        f32s(
            &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, quarter.sin() as f32, quarter.cos() as f32],
            "VEC4",
            2,
        ),
    ];
    file_with(
        r#""scenes":[{"nodes":[0,2]}],
"nodes":[{"name":"root","translation":[0.5,0,0],"children":[1]},{"name":"tip","translation":[0,1,0]},
 {"name":"skinned","mesh":0,"skin":0,"translation":[7,7,7]}],
"skins":[{"joints":[0,1],"inverseBindMatrices":4}],
"meshes":[{"primitives":[{"attributes":{"POSITION":0,"NORMAL":1,"JOINTS_0":2,"WEIGHTS_0":3}}]}],
"animations":[{"samplers":[{"input":5,"output":6},{"input":5,"output":7}],
 "channels":[{"sampler":0,"target":{"node":0,"path":"translation"}},{"sampler":1,"target":{"node":1,"path":"rotation"}}]}]"#,
        &data,
    )
}

/// The posed positions of the one object drawing a deformed mesh, in world space.
fn posed_world(scene: &Scene, frame: &FrameState) -> Vec<DVec3> {
    let (id, _) = frame.posed.first().expect("a posed mesh");
    let object = frame.objects.iter().find(|o| o.mesh == *id).expect("its object");
    let mesh = frame.mesh(&scene.meshes, *id);
    mesh.positions
        .iter()
        .map(|p| object.model.transform_point3(DVec3::from(p.map(f64::from))))
        .collect()
}

fn close(a: DVec3, b: DVec3, what: &str) {
    assert!((a - b).length() < 1e-5, "{what}: {a}, the spec gives {b}");
}

#[test]
fn skinned_vertices_move_by_their_joints_weighted_matrices_as_the_spec_writes() {
    let project = TestProject::new();
    project.write("skin.gltf", &skin_file([0, 0, 0, 1, 1, 0], 2));
    let scene = project.load("s.rhai", "settings(#{ fps: 10 });\ngltf(\"skin.gltf\");").unwrap();
    let [ibm0, ibm1] = inverse_binds();
    for (frame, t) in [(0, 0.0), (5, 0.5), (10, 1.0)] {
        let root = DMat4::from_translation(DVec3::new(0.5 + t, 0.0, 0.0));
        let angle = (90.0 * t).to_radians();
        let tip = root
            * DMat4::from_translation(DVec3::Y)
            * DMat4::from_quat(DQuat::from_rotation_z(angle));
        let (j0, j1) = (root * ibm0, tip * ibm1);
        let v: Vec<DVec3> =
            TRIANGLE.chunks(3).map(|c| DVec3::new(c[0].into(), c[1].into(), c[2].into())).collect();
        let expected = [
            j0.transform_point3(v[0]),
            (j0 * 0.25 + j1 * 0.75).transform_point3(v[1]),
            j1.transform_point3(v[2]),
        ];
        let state = scene.frame(frame).unwrap();
        let posed = posed_world(&scene, &state);
        for (k, (a, b)) in posed.iter().zip(expected).enumerate() {
            close(*a, b, &format!("frame {frame}, vertex {k}"));
        }
    }
    // At the bind pose the vertices are where the file put them: the mesh node's own
    // translation (7, 7, 7) moves nothing.
    let state = scene.frame(0).unwrap();
    close(posed_world(&scene, &state)[2], DVec3::new(0.0, 2.0, 0.0), "bind pose");
}

/// A triangle with two morph targets (vertex 0 moved along +Z by the first, vertex 2
/// along +X by the second), the mesh's default weights (0.5, 0), and a clip keying both
/// weights over 2 s with `interpolation` and `output` (the weights, key after key).
fn morph_file(interpolation: &str, output: &[f32]) -> String {
    let zero = [0.0f32; 9];
    let mut first = zero;
    first[2] = 1.0;
    let mut second = zero;
    second[6] = 1.0;
    let data = [
        f32s(&TRIANGLE, "VEC3", 3),
        f32s(&first, "VEC3", 3),
        f32s(&second, "VEC3", 3),
        f32s(&[0.0, 2.0], "SCALAR", 2),
        f32s(output, "SCALAR", output.len()),
    ];
    file_with(
        &format!(
            r#""scenes":[{{"nodes":[0]}}],"nodes":[{{"name":"m","mesh":0}}],
"meshes":[{{"weights":[0.5,0],"primitives":[{{"attributes":{{"POSITION":0}},"targets":[{{"POSITION":1}},{{"POSITION":2}}]}}]}}],
"animations":[{{"samplers":[{{"input":3,"output":4,"interpolation":"{interpolation}"}}],
 "channels":[{{"sampler":0,"target":{{"node":0,"path":"weights"}}}}]}}]"#
        ),
        &data,
    )
}

/// Vertex 0's z and vertex 2's x: the two targets' weights.
fn morph_weights(scene: &Scene, frame: u32) -> (f64, f64) {
    let state = scene.frame(frame).unwrap();
    let p = posed_world(scene, &state);
    (p[0].z, p[2].x)
}

#[test]
fn morph_weights_come_from_the_mesh_and_from_clips_in_each_interpolation() {
    let project = TestProject::new();
    let near = |a: (f64, f64), b: (f64, f64), what: &str| {
        assert!(
            (a.0 - b.0).abs() < 1e-6 && (a.1 - b.1).abs() < 1e-6,
            "{what}: {a:?}, the spec gives {b:?}"
        );
    };
    // Without the clip: the mesh's own weights.
    project.write("m.gltf", &morph_file("LINEAR", &[0.0, 0.0, 1.0, 0.5]));
    let still = project.load("a.rhai", "gltf(\"m.gltf\", #{ animation: false });").unwrap();
    near(morph_weights(&still, 0), (0.5, 0.0), "the mesh's weights");
    assert_eq!(still.frame_count(), 1, "nothing moves");
    // LINEAR from (0, 0) to (1, 0.5) over 2 s: at 1 s, half way.
    let source = "settings(#{ fps: 4 });\ngltf(\"m.gltf\");";
    let linear = project.load("b.rhai", source).unwrap();
    near(morph_weights(&linear, 4), (0.5, 0.25), "LINEAR at 1 s");
    near(morph_weights(&linear, 8), (1.0, 0.5), "LINEAR at the last key");
    // STEP holds the first key's weights until the second.
    project.write("m.gltf", &morph_file("STEP", &[0.0, 0.0, 1.0, 0.5]));
    let step = project.load("c.rhai", source).unwrap();
    near(morph_weights(&step, 7), (0.0, 0.0), "STEP before the last key");
    // CUBICSPLINE: per key, the in tangents, the weights, the out tangents, each one a
    // target. Key 0: weights (0, 0), out tangents (1, 0); key 1: weights (1, 0.5), in
    // tangents (0, 0.5). The spec's Hermite form over h = 2 s at s = 0.5.
    let cubic = [0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.5, 1.0, 0.5, 0.0, 0.0];
    project.write("m.gltf", &morph_file("CUBICSPLINE", &cubic));
    let spline = project.load("d.rhai", source).unwrap();
    let hermite = |v0: f64, out0: f64, v1: f64, in1: f64| {
        let (h, s) = (2.0, 0.5);
        v0 * (2.0 * s * s * s - 3.0 * s * s + 1.0)
            + out0 * h * (s * s * s - 2.0 * s * s + s)
            + v1 * (-2.0 * s * s * s + 3.0 * s * s)
            + in1 * h * (s * s * s - s * s)
    };
    near(
        morph_weights(&spline, 4),
        (hermite(0.0, 1.0, 1.0, 0.0), hermite(0.0, 0.0, 0.5, 0.5)),
        "CUBICSPLINE at 1 s",
    );
}

/// A skinned triangle over a ground square, lit by a directional light that casts shadows.
fn shadowed_skin_scene(project: &TestProject) -> Scene {
    project.write("skin.gltf", &skin_file([0, 0, 0, 1, 1, 0], 2));
    project
        .load(
            "shadow.rhai",
            "settings(#{ width: 160, height: 90, fps: 10, ambient: rgb(0.2, 0.2, 0.2) });\n\
             gltf(\"skin.gltf\", #{ position: vec3(-1, 0, 0) });\n\
             plane(#{ size: 8, position: vec3(0, -0.5, 0) });\n\
             directional_light(#{ direction: vec3(0.3, -1, -0.6), cast_shadows: true });\n\
             camera(#{ position: vec3(0, 2, 6), target: vec3(0, 0.5, 0) });",
        )
        .unwrap()
}

#[test]
fn a_renderer_draws_each_pose_and_its_shadow_as_a_fresh_one_and_the_reference_do() {
    let project = TestProject::new();
    let scene = shadowed_skin_scene(&project);
    let [first, later] = [0, 10].map(|i| scene.frame(i).unwrap());
    assert!(!first.same_picture(&later), "two poses are two pictures");
    assert!(later.same_picture(&scene.frame(10).unwrap()), "one pose is one picture");
    let reference = ReferenceRenderer::render(&scene, &later);
    common::on_each_gpu("skinned pose and shadows", |ctx| {
        let builtin = ShaderSource::builtin();
        let mut warm = GpuRenderer::new(ctx.clone(), &scene, &builtin).unwrap();
        warm.render(&scene, &first).unwrap();
        let after = warm.render(&scene, &later).unwrap();
        let fresh = GpuRenderer::new(ctx.clone(), &scene, &builtin)
            .unwrap()
            .render(&scene, &later)
            .unwrap();
        assert_eq!(
            common::largest_difference(&after, &fresh),
            0.0,
            "the pose and the shadow maps drawn after another pose are a fresh renderer's"
        );
        common::assert_matches_reference("the posed frame", &after, &reference, (&scene, &later));
    });
}

#[test]
fn broken_skins_and_weights_are_errors_that_name_the_place() {
    let project = TestProject::new();
    let cases = [
        (
            skin_file([0, 0, 0, 2, 1, 0], 2),
            "nodes[2]: its mesh's JOINTS name joint 2, but skins[0] has 2 joints",
        ),
        (
            skin_file([0, 0, 0, 1, 1, 0], 1),
            "skins[0].inverseBindMatrices: has 1 matrices for 2 joints",
        ),
        (
            morph_file("LINEAR", &[0.0, 0.0, 1.0]),
            "animations[0].samplers[0].output: 3 weights for 2 keys",
        ),
        (
            skin_file([0, 0, 0, 1, 1, 0], 2)
                .replace(r#""scenes":[{"nodes":[0,2]}]"#, r#""scenes":[{"nodes":[2]}]"#),
            "skins[0]: its joint nodes[0] is not in the scene loaded",
        ),
    ];
    common::each_gltf_error(&project, &cases);
}

#[test]
fn a_camera_framing_a_skinned_model_frames_its_pose_not_the_mesh_nodes_place() {
    let project = TestProject::new();
    project.write("skin.gltf", &skin_file([0, 0, 0, 1, 1, 0], 2));
    let scene =
        project.load("f.rhai", "let g = gltf(\"skin.gltf\");\ncamera(#{ frame: g });").unwrap();
    let camera = scene.frame(0).unwrap().camera;
    // The bind pose's box is (0, 0, 0) to (1, 2, 0); the mesh node's (7, 7, 7) is ignored.
    let centre = DVec3::new(0.5, 1.0, 0.0);
    let forward = camera.rotation * DVec3::NEG_Z;
    let towards = (centre - camera.position).normalize();
    assert!(
        forward.dot(towards) > 1.0 - 1e-9,
        "the camera at {} looks along {forward}, not at {centre}",
        camera.position
    );
    assert!(
        (centre - camera.position).length() < 10.0,
        "the camera stands near the model: {}",
        camera.position
    );
}
