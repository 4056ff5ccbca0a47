//! Render farms without the farm: each frame's hash in the manifest, `--skip-existing`
//! going on where a job stopped, `footlight verify` on a gathered folder, and a signal
//! stopping a render with its manifest true (tests/slurm.rs runs them on a real Slurm).

mod common;

use std::collections::BTreeMap;
use std::path::Path;

use common::{run_footlight, stderr_of, TestProject};
use sha2::{Digest, Sha256};

/// 12 frames of a sphere crossing the view at 64x36.
const ANIMATION: &str = r#"
settings(#{ width: 64, height: 36, frames: 12 });
let s = sphere(#{ radius: 0.5 });
key(s, "position", 0.0, vec3(-1, 0, 0));
key(s, "position", 0.5, vec3(1, 0, 0));
point_light(#{ position: vec3(1, 2, 3) });
"#;

fn backend() -> &'static str {
    common::test_backend().name()
}

fn render(project: &TestProject, out: &str, extra: &[&str]) -> std::process::Output {
    let mut args = vec!["render", "anim.rhai", "--out", out, "--backend", backend()];
    args.extend_from_slice(extra);
    run_footlight(&args, project.root(), &[])
}

fn frames(dir: &Path) -> BTreeMap<String, (u64, Vec<u8>)> {
    common::frame_files(dir)
}

fn manifest(dir: &Path, name: &str) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join(name)).unwrap()).unwrap()
}

fn hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

#[test]
fn the_manifest_records_each_frames_sha256_and_the_inputs() {
    common::on_each_gpu("manifest hashes", |_| {
        let project = TestProject::new();
        project.write("anim.rhai", ANIMATION);
        let o = render(&project, "a", &["-q"]);
        assert!(o.status.success(), "{}", stderr_of(&o));
        let dir = project.path("a");
        let m = manifest(&dir, "manifest.json");
        let on_disk = frames(&dir);
        assert_eq!(m["frames"].as_array().unwrap().len(), 12);
        for frame in m["frames"].as_array().unwrap() {
            let file = frame["file"].as_str().unwrap();
            assert_eq!(frame["sha256"].as_str().unwrap(), hex(&on_disk[file].1), "{file}");
        }
        assert_eq!(m["inputs"]["script"]["sha256"], hex(ANIMATION.as_bytes()));
        assert_eq!(m["job"]["frames"], "0-11");
    });
}

#[test]
fn skip_existing_renders_only_the_frames_missing_or_changed_on_disk() {
    common::on_each_gpu("skip existing", |_| {
        let project = TestProject::new();
        project.write("anim.rhai", ANIMATION);
        for out in ["a", "whole"] {
            assert!(render(&project, out, &["-q"]).status.success());
        }
        let (dir, whole) = (project.path("a"), frames(&project.path("whole")));
        let before = frames(&dir);
        let o = render(&project, "a", &["--skip-existing"]);
        assert!(o.status.success(), "{}", stderr_of(&o));
        assert!(stderr_of(&o).contains("12 of 12 frame(s) already in a as recorded; rendering 0"));
        assert_eq!(frames(&dir), before, "nothing rewritten");

        // One frame gone, one truncated, one with a byte changed: those three again.
        std::fs::remove_file(dir.join("frame_0002.png")).unwrap();
        let five = dir.join("frame_0005.png");
        std::fs::write(&five, &before["frame_0005.png"].1[..100]).unwrap();
        let eight = dir.join("frame_0008.png");
        let mut altered = before["frame_0008.png"].1.clone();
        let last = altered.len() - 20;
        altered[last] ^= 1;
        std::fs::write(&eight, altered).unwrap();
        let o = render(&project, "a", &["--skip-existing"]);
        assert!(o.status.success(), "{}", stderr_of(&o));
        assert!(stderr_of(&o).contains("9 of 12 frame(s) already in a as recorded; rendering 3"));
        let after = frames(&dir);
        assert_eq!(after.len(), 12);
        for (name, (inode, bytes)) in &after {
            assert_eq!(bytes, &whole[name].1, "{name}: the bytes of a whole render");
            // (The deleted frame's new file may reuse its old inode: not compared.)
            match name.as_str() {
                "frame_0002.png" => {}
                "frame_0005.png" | "frame_0008.png" => assert_ne!(*inode, before[name].0, "{name}"),
                _ => assert_eq!(*inode, before[name].0, "{name} is not rewritten"),
            }
        }

        // Another script: nothing on disk stands for its frames.
        project.write("anim.rhai", &ANIMATION.replace("vec3(1, 2, 3)", "vec3(1, 2, 2)"));
        let o = render(&project, "a", &["--skip-existing"]);
        let text = stderr_of(&o);
        assert!(text.contains("0 of 12 frame(s) already"), "{text}");
        assert!(text.contains("not using manifest.json") && text.contains("script"), "{text}");
    });
}

#[test]
fn verify_accepts_a_gathered_folder_and_names_what_is_missing_or_wrong() {
    common::on_each_gpu("verify", |_| {
        let project = TestProject::new();
        project.write("anim.rhai", ANIMATION);
        for i in 0..3 {
            assert!(render(&project, "farm", &["-q", "--shard", &format!("{i}/3")])
                .status
                .success());
        }
        assert!(render(&project, "whole", &["-q"]).status.success());
        let dir = project.path("farm");
        let verify = || run_footlight(&["verify", "farm"], project.root(), &[]);
        let o = verify();
        assert_eq!(o.status.code(), Some(0), "{}", stderr_of(&o));
        assert!(stderr_of(&o).contains("12 of the job's 12 frame(s) (0-11)"), "{}", stderr_of(&o));
        let bytes = |m: BTreeMap<String, (u64, Vec<u8>)>| -> Vec<Vec<u8>> {
            m.into_values().map(|(_, b)| b).collect()
        };
        assert_eq!(bytes(frames(&dir)), bytes(frames(&project.path("whole"))));

        let shard1 = dir.join("manifest.shard-1-of-3.json");
        let kept = std::fs::read(&shard1).unwrap();
        std::fs::remove_file(&shard1).unwrap();
        let o = verify();
        let text = stderr_of(&o);
        assert_eq!(o.status.code(), Some(1), "{text}");
        assert!(text.contains("manifest.shard-1-of-3.json is missing"), "{text}");
        assert!(text.contains("4 frame(s) of the job are not recorded") && text.contains("1-10:3"));
        std::fs::write(&shard1, kept).unwrap();

        std::fs::remove_file(dir.join("frame_0004.png")).unwrap();
        std::fs::write(dir.join("frame_0007.png"), b"not a png").unwrap();
        let o = verify();
        let text = stderr_of(&o);
        assert_eq!(o.status.code(), Some(1), "{text}");
        assert!(text.contains("frame_0004.png: missing (recorded by manifest.shard-1-of-3.json)"));
        assert!(text.contains("frame_0007.png: its bytes are not those"), "{text}");

        // A shard of another script into the same folder.
        project.write("anim.rhai", &ANIMATION.replace("radius: 0.5", "radius: 0.4"));
        assert!(render(&project, "farm", &["-q", "--shard", "2/3"]).status.success());
        let o = verify();
        let text = stderr_of(&o);
        let other =
            "manifest.shard-2-of-3.json: not from the same inputs as manifest.shard-0-of-3.json: \
                     the script anim.rhai was another";
        assert!(text.contains(other), "{text}");

        std::fs::create_dir(project.path("empty")).unwrap();
        let o = run_footlight(&["verify", "empty"], project.root(), &[]);
        assert_eq!(o.status.code(), Some(1));
        assert!(stderr_of(&o).contains("no manifest"), "{}", stderr_of(&o));
    });
}

#[test]
fn a_farms_chunks_keep_manifests_of_their_own_and_verify_against_the_whole_job() {
    common::on_each_gpu("chunks", |_| {
        let project = TestProject::new();
        project.write("anim.rhai", ANIMATION);
        for chunk in ["0-5", "6-9"] {
            assert!(render(&project, "farm", &["-q", "--frames", chunk]).status.success());
        }
        for name in ["manifest.frames-0-5.json", "manifest.frames-6-9.json"] {
            assert!(project.path("farm").join(name).is_file(), "{name}");
        }
        let verify = |extra: &[&str]| {
            let mut args = vec!["verify", "farm"];
            args.extend_from_slice(extra);
            run_footlight(&args, project.root(), &[])
        };
        let o = verify(&[]);
        assert!(o.status.success(), "the chunks rendered are whole: {}", stderr_of(&o));
        assert!(stderr_of(&o).contains("10 of the job's 10 frame(s) (0-9)"), "{}", stderr_of(&o));
        let o = verify(&["--frames", "0-11"]);
        let text = stderr_of(&o);
        assert_eq!(o.status.code(), Some(1), "{text}");
        assert!(
            text.contains("2 frame(s) of the job are not recorded") && text.contains(": 10-11")
        );
        assert!(render(&project, "farm", &["-q", "--frames", "10-11"]).status.success());
        let o = verify(&["--frames", "0-11"]);
        assert!(o.status.success(), "{}", stderr_of(&o));
    });
}

/// A render long enough to stop part-way: 300 lights without a range, 400 frames.
const SLOW: &str = r#"
settings(#{ width: 160, height: 90, frames: 400 });
let s = sphere(#{ radius: 0.5 });
key(s, "position", 0.0, vec3(-1, 0, 0));
key(s, "position", 4.0, vec3(1, 0, 0));
for k in 0..300 { point_light(#{ position: vec3(k.to_float() * 0.01, 2, 3), color: rgb(0.003, 0.003, 0.003) }); }
"#;

#[test]
fn a_signal_stops_a_render_leaving_a_manifest_true_for_the_frames_on_disk() {
    common::on_each_gpu("signal stop", |_| {
        let project = TestProject::new();
        project.write("anim.rhai", SLOW);
        let dir = project.path("out");
        let child = std::process::Command::new(env!("CARGO_BIN_EXE_footlight"))
            .args(["render", "anim.rhai", "--out", "out", "-q", "--backend", backend()])
            .current_dir(project.root())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let started = std::time::Instant::now();
        while !dir.join("frame_0003.png").exists() {
            assert!(started.elapsed().as_secs() < 120, "no frames after two minutes");
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        // SAFETY: a signal to our own child.
        unsafe { libc::kill(child.id() as i32, libc::SIGTERM) };
        let o = child.wait_with_output().unwrap();
        let text = stderr_of(&o);
        assert_eq!(o.status.code(), Some(130), "stopped by the signal: {text}");
        assert!(text.contains("--skip-existing renders the rest"), "{text}");
        let on_disk = frames(&dir);
        assert!(on_disk.len() < 400, "the render finished before the signal: make it slower");
        let m = manifest(&dir, "manifest.json");
        let recorded: BTreeMap<String, String> = m["frames"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| (f["file"].as_str().unwrap().into(), f["sha256"].as_str().unwrap().into()))
            .collect();
        let hashes: BTreeMap<String, String> =
            on_disk.iter().map(|(name, (_, bytes))| (name.clone(), hex(bytes))).collect();
        assert_eq!(recorded, hashes, "the manifest lists exactly the frames on disk");
        let stray: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".tmp"))
            .collect();
        assert!(stray.is_empty(), "no half-written file: {stray:?}");

        let o = render(&project, "out", &["--skip-existing"]);
        let text = stderr_of(&o);
        assert!(o.status.success(), "{text}");
        let kept = format!("{} of 400 frame(s) already in out as recorded", on_disk.len());
        assert!(text.contains(&kept), "{text}");
        let after = frames(&dir);
        assert!(
            on_disk.iter().all(|(name, (inode, _))| after[name].0 == *inode),
            "kept as they were"
        );
        let o = run_footlight(&["verify", "out"], project.root(), &[]);
        assert!(o.status.success(), "{}", stderr_of(&o));
    });
}

#[test]
fn skip_existing_with_a_video_is_refused_before_any_work() {
    let project = TestProject::new();
    project.write("anim.rhai", ANIMATION);
    let o = run_footlight(
        &["render", "anim.rhai", "--out", "a", "--skip-existing", "--video", "a.gif"],
        project.root(),
        &[],
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr_of(&o).contains("footlight encode DIR --video FILE"), "{}", stderr_of(&o));
    assert!(!project.path("a").exists(), "nothing written");
}
