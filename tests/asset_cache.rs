//! The models a script loads, kept from one run to the next (`footlight watch`): a run
//! after an edit of the script reuses what did not change (the same meshes, so the GPU
//! keeps their buffers), and reads again what did, even when a file keeps its length and
//! is rewritten at once (the cache compares bytes, not times).

mod common;

use std::sync::Arc;
use std::time::Duration;

use common::TestProject;
use footlight::scene::Scene;
use footlight::script::{load_scene_cached, load_scene_from_source, AssetCache, ScriptLimits};

const SCRIPT: &str = "mesh(\"tri.obj\"); gltf(\"tri.gltf\");";

/// A triangle as glTF, its positions in `tri.bin` (x of the second corner `x`).
fn write_gltf(project: &TestProject, x: f32) {
    let bin: Vec<u8> =
        [0f32, 0.0, 0.0, x, 0.0, 0.0, 0.0, 1.0, 0.0].iter().flat_map(|c| c.to_le_bytes()).collect();
    std::fs::write(project.path("tri.bin"), bin).unwrap();
    project.write(
        "tri.gltf",
        r#"{"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
"buffers":[{"byteLength":36,"uri":"tri.bin"}],
"bufferViews":[{"buffer":0,"byteLength":36}],
"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[3,1,0]}]}"#,
    );
}

fn run(project: &TestProject, cache: &AssetCache) -> Scene {
    let path = project.path("s.rhai");
    load_scene_cached(&path, SCRIPT, &ScriptLimits::default(), Some(cache)).unwrap().scene
}

/// The x of each mesh's second vertex, and whether each mesh is the one of `other`.
fn second_x_and_shared(scene: &Scene, other: &Scene) -> Vec<(f32, bool)> {
    let max_x = |m: &footlight::scene::Mesh| m.positions.iter().map(|p| p[0]).fold(0.0, f32::max);
    scene.meshes.iter().zip(&other.meshes).map(|(a, b)| (max_x(a), Arc::ptr_eq(a, b))).collect()
}

#[test]
fn a_run_reuses_the_models_whose_files_did_not_change_and_reads_the_others_again() {
    let project = TestProject::new();
    project.write("s.rhai", SCRIPT);
    project.write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    write_gltf(&project, 1.0);
    // Files written in the last moments are not kept (their bytes may still be changing).
    std::thread::sleep(Duration::from_millis(150));
    let cache = AssetCache::default();
    let first = run(&project, &cache);
    assert_eq!(cache.len(), 2, "the OBJ and the glTF kept");
    let second = run(&project, &cache);
    assert_eq!(second_x_and_shared(&second, &first), [(1.0, true), (1.0, true)]);
    // Without the cache each run reads the files again.
    let path = project.path("s.rhai");
    let uncached = load_scene_from_source(&path, SCRIPT, &ScriptLimits::default()).unwrap().scene;
    assert_eq!(second_x_and_shared(&uncached, &first), [(1.0, false), (1.0, false)]);
    // The OBJ and the glTF's .bin rewritten with the same lengths, at once: both read again.
    project.write("tri.obj", "v 0 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\n");
    write_gltf(&project, 3.0);
    let third = run(&project, &cache);
    assert_eq!(second_x_and_shared(&third, &second), [(2.0, false), (3.0, false)]);
    // A run that no longer loads a model lets it go.
    std::thread::sleep(Duration::from_millis(150));
    let only_obj = "mesh(\"tri.obj\");";
    load_scene_cached(&path, only_obj, &ScriptLimits::default(), Some(&cache)).unwrap();
    load_scene_cached(&path, only_obj, &ScriptLimits::default(), Some(&cache)).unwrap();
    assert_eq!(cache.len(), 1, "the glTF dropped");
}

/// The diffuse colour of each object's material.
fn diffuse_colors(scene: &Scene) -> Vec<[f64; 3]> {
    scene
        .nodes
        .iter()
        .filter_map(|n| match n.kind {
            footlight::scene::NodeKind::Object { material, .. } => {
                Some(scene.materials[material].diffuse.to_array())
            }
            _ => None,
        })
        .collect()
}

#[test]
fn a_material_library_that_was_missing_is_read_once_it_exists() {
    let project = TestProject::new();
    let script = "mesh(\"tri.obj\");";
    project.write("s.rhai", script);
    project.write("tri.obj", "mtllib tri.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n");
    std::thread::sleep(Duration::from_millis(150));
    let (path, limits, cache) =
        (project.path("s.rhai"), ScriptLimits::default(), AssetCache::default());
    let run = || load_scene_cached(&path, script, &limits, Some(&cache)).unwrap();
    let first = run();
    assert!(first.warnings.iter().any(|w| w.contains("material library not loaded")));
    let default = diffuse_colors(&first.scene);
    // Still missing: the load is reused, its warning again.
    let second = run();
    assert!(Arc::ptr_eq(&second.scene.meshes[0], &first.scene.meshes[0]), "reused");
    assert!(second.warnings.iter().any(|w| w.contains("material library not loaded")));
    // The library written: the next run reads the OBJ again and takes its colour.
    project.write("tri.mtl", "newmtl red\nKd 1 0 0\n");
    let third = run();
    assert!(third.warnings.is_empty(), "{:?}", third.warnings);
    assert_eq!(diffuse_colors(&third.scene), [[1.0, 0.0, 0.0]]);
    assert_ne!(default, [[1.0, 0.0, 0.0]]);
}
