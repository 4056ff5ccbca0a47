//! `render --video`: every kind read back by a decoder that is not footlight's writer (the
//! `png` and `gif` crates' readers, ffprobe and ffmpeg) and compared with the PNG frames
//! of the same render; a missing or failing ffmpeg loses nothing and leaves no partial file.

mod common;

use std::path::Path;

use common::{run_footlight, stderr_of, TestProject};

/// A sphere crossing the view in 12 frames at 24 fps.
fn moving_scene(width: u32, height: u32) -> String {
    format!(
        "settings(#{{ width: {width}, height: {height}, frames: 12, fps: 24, background: rgb(0.1, 0.1, 0.2) }});\n\
         let s = sphere(#{{ radius: 0.6, material: material(#{{ diffuse: rgb(0.8, 0.4, 0.2) }}) }});\n\
         s.key(\"position\", 0, vec3(-1.5, 0, 0));\ns.key(\"position\", 0.5, vec3(1.5, 0, 0));\n\
         point_light(#{{ position: vec3(2, 2, 3) }});\n\
         camera(#{{ position: vec3(0, 0, 4), target: vec3(0, 0, 0) }});\n"
    )
}

/// Renders `s.rhai` on the test backend with `args` added; fails the test on exit != 0.
fn render(project: &TestProject, args: &[&str]) {
    let backend = format!("{:?}", common::test_backend()).to_lowercase();
    let mut all = vec!["render", "s.rhai", "-q", "--backend", &backend];
    all.extend_from_slice(args);
    let out = run_footlight(&all, project.root(), &[]);
    assert!(out.status.success(), "footlight {all:?}: {}", stderr_of(&out));
}

/// The PNG frames of a render in `dir`, as 8-bit RGB.
fn png_frames(dir: &Path, n: usize) -> Vec<Vec<u8>> {
    (0..n)
        .map(|k| image::open(dir.join(format!("frame_{k:04}.png"))).unwrap().to_rgb8().into_raw())
        .collect()
}

/// Peak signal-to-noise ratio of `b` against `a` (8-bit), in dB.
fn psnr(a: &[u8], b: &[u8]) -> f64 {
    assert_eq!(a.len(), b.len());
    let mse =
        a.iter().zip(b).map(|(x, y)| (*x as f64 - *y as f64).powi(2)).sum::<f64>() / a.len() as f64;
    if mse == 0.0 {
        f64::INFINITY
    } else {
        10.0 * (255.0f64 * 255.0 / mse).log10()
    }
}

#[test]
fn an_animated_png_holds_exactly_the_png_frames_at_the_scenes_rate() {
    let project = TestProject::new();
    project.write("s.rhai", &moving_scene(64, 36));
    common::on_each_gpu("video apng", |_| {
        render(&project, &["--video", "a.apng", "--out", "frames", "--video-loop", "3"]);
        let frames = png_frames(&project.path("frames"), 12);
        let file = std::fs::File::open(project.path("a.apng")).unwrap();
        let mut reader = png::Decoder::new(std::io::BufReader::new(file)).read_info().unwrap();
        let control = reader.info().animation_control.expect("an animated PNG");
        assert_eq!((control.num_frames, control.num_plays), (12, 3));
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        for (k, expected) in frames.iter().enumerate() {
            let info = reader.next_frame(&mut buf).unwrap();
            let fc = reader.info().frame_control.expect("a frame control");
            assert_eq!((fc.delay_num, fc.delay_den), (1, 24), "frame {k}: 1/24 s");
            assert_eq!(&buf[..info.buffer_size()], &expected[..], "frame {k} is the PNG frame");
        }
        let pngs: u64 = (0..12)
            .map(|k| {
                std::fs::metadata(project.path(&format!("frames/frame_{k:04}.png"))).unwrap().len()
            })
            .sum();
        let apng = std::fs::metadata(project.path("a.apng")).unwrap().len();
        assert!(
            apng as f64 <= 1.05 * pngs as f64,
            "{apng} bytes against {pngs} for the PNG frames"
        );
    });
}

#[test]
fn a_gif_has_one_palette_close_frames_and_the_whole_duration() {
    let project = TestProject::new();
    project.write("s.rhai", &moving_scene(64, 36));
    common::on_each_gpu("video gif", |_| {
        render(&project, &["--video", "a.gif", "--out", "frames"]);
        let frames = png_frames(&project.path("frames"), 12);
        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::RGBA);
        let file = std::fs::File::open(project.path("a.gif")).unwrap();
        let mut decoder = options.read_info(file).unwrap();
        assert!(decoder.global_palette().is_some(), "one palette for the animation");
        let (mut k, mut centiseconds) = (0, 0u32);
        while let Some(frame) = decoder.read_next_frame().unwrap() {
            assert!(frame.palette.is_none(), "frame {k} has no palette of its own");
            let rgb: Vec<u8> = frame.buffer.chunks(4).flat_map(|p| [p[0], p[1], p[2]]).collect();
            let db = psnr(&frames[k], &rgb);
            assert!(db >= 30.0, "frame {k}: PSNR {db:.1} dB");
            centiseconds += frame.delay as u32;
            k += 1;
        }
        assert_eq!(k, 12);
        assert_eq!(centiseconds, 50, "12 frames at 24 fps last 0.5 s");
        assert_eq!(decoder.repeat(), gif::Repeat::Infinite, "loops for ever by default");
    });
}

/// `ffprobe`'s `key=value` lines for the first video stream of `file`.
fn probe(file: &Path) -> String {
    let out = std::process::Command::new("ffprobe")
        .args(["-v", "error", "-select_streams", "v:0", "-count_frames", "-show_entries"])
        .arg("stream=codec_name,width,height,pix_fmt,r_frame_rate,nb_read_frames")
        .args(["-of", "default=noprint_wrappers=1"])
        .arg(file)
        .output()
        .unwrap();
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The frames of `file` decoded by ffmpeg to 8-bit RGB (by the colour matrix the file is
/// tagged with), cropped to `width` x `height`.
fn decoded(file: &Path, width: u32, height: u32) -> Vec<Vec<u8>> {
    let out = std::process::Command::new("ffmpeg")
        .args(["-v", "error", "-i"])
        .arg(file)
        // To RGB first: a crop of yuv420p rounds odd sizes down.
        .args(["-vf", &format!("format=rgb24,crop={width}:{height}:0:0")])
        .args(["-f", "rawvideo", "-pix_fmt", "rgb24", "-"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    out.stdout.chunks((width * height * 3) as usize).map(<[u8]>::to_vec).collect()
}

#[test]
fn mp4_and_webm_come_from_ffmpeg_at_the_exact_rate_padded_to_even_sizes() {
    if common::ffmpeg("video mp4 webm").is_none() {
        return;
    }
    let project = TestProject::new();
    project.write("s.rhai", &moving_scene(65, 37));
    common::on_each_gpu("video mp4 webm", |_| {
        render(&project, &["--video", "a.mp4", "--out", "frames"]);
        render(&project, &["--video", "a.webm", "--video-quality", "20"]);
        let frames = png_frames(&project.path("frames"), 12);
        for (file, codec) in [("a.mp4", "h264"), ("a.webm", "vp9")] {
            let said = probe(&project.path(file));
            for line in [
                format!("codec_name={codec}"),
                "width=66".into(),
                "height=38".into(),
                "pix_fmt=yuv420p".into(),
                "r_frame_rate=24/1".into(),
                "nb_read_frames=12".into(),
            ] {
                assert!(said.lines().any(|l| l == line), "{file}: no {line} in\n{said}");
            }
            for (k, (got, expected)) in
                decoded(&project.path(file), 65, 37).iter().zip(&frames).enumerate()
            {
                let db = psnr(expected, got);
                assert!(db >= 30.0, "{file} frame {k}: PSNR {db:.1} dB");
            }
        }
    });
}

#[test]
fn without_out_a_video_render_writes_no_frame_files() {
    let project = TestProject::new();
    project.write("s.rhai", &moving_scene(32, 18));
    common::on_each_gpu("video without --out", |_| {
        render(&project, &["--video", "only.gif"]);
        assert!(project.path("only.gif").is_file());
        assert!(!project.path("out").exists(), "no frame folder without --out");
    });
}

#[test]
fn a_missing_or_failing_ffmpeg_stops_before_or_leaves_nothing_behind() {
    let project = TestProject::new();
    project.write("s.rhai", &moving_scene(32, 18));
    let out = run_footlight(
        &["render", "s.rhai", "--video", "a.mp4", "--ffmpeg", "/nonexistent/ffmpeg"],
        project.root(),
        &[],
    );
    let said = stderr_of(&out);
    assert_eq!(out.status.code(), Some(1), "{said}");
    assert!(
        said.contains("/nonexistent/ffmpeg") && said.contains("apt-get install ffmpeg"),
        "{said}"
    );
    assert!(!project.path("out").exists() && !project.path("a.mp4").exists(), "nothing rendered");
    let sharded = run_footlight(
        &["render", "s.rhai", "--video", "a.gif", "--shard", "0/2"],
        project.root(),
        &[],
    );
    assert_eq!(sharded.status.code(), Some(1));
    assert!(stderr_of(&sharded).contains("footlight encode"), "{}", stderr_of(&sharded));
    let unknown = run_footlight(&["render", "s.rhai", "--video", "a.avi"], project.root(), &[]);
    assert_eq!(unknown.status.code(), Some(1));
    assert!(stderr_of(&unknown).contains(".webm"), "{}", stderr_of(&unknown));
    // An ffmpeg that answers -version and then fails: the error says what it said, and
    // neither the video nor a temporary file is left.
    let fake = project.write(
        "fake-ffmpeg",
        "#!/bin/sh\nfor a in \"$@\"; do [ \"$a\" = -version ] && exit 0; done\necho 'no encoder here' >&2\nexit 1\n",
    );
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&fake, std::fs::Permissions::from_mode(0o755)).unwrap();
    common::on_each_gpu("video failing ffmpeg", |_| {
        let backend = format!("{:?}", common::test_backend()).to_lowercase();
        let args = ["render", "s.rhai", "--backend", &backend, "--video", "b.mp4", "--ffmpeg"];
        let mut args: Vec<&str> = args.to_vec();
        let fake = fake.to_string_lossy().into_owned();
        args.push(&fake);
        let failed = run_footlight(&args, project.root(), &[]);
        let said = stderr_of(&failed);
        assert_eq!(failed.status.code(), Some(1), "{said}");
        assert!(said.contains("ffmpeg") && said.contains("no encoder here"), "{said}");
        let left: Vec<String> = std::fs::read_dir(project.root())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.contains("b.mp4"))
            .collect();
        assert!(left.is_empty(), "left behind: {left:?}");
    });
    // An ffmpeg killed by a signal (out of memory, the node going down): the machine's
    // failure, exit 3, so a scheduler retries it.
    let killed = project.write(
        "killed-ffmpeg",
        "#!/bin/sh\nfor a in \"$@\"; do [ \"$a\" = -version ] && exit 0; done\nkill -9 $$\n",
    );
    std::fs::set_permissions(&killed, std::fs::Permissions::from_mode(0o755)).unwrap();
    common::on_each_gpu("video killed ffmpeg", |_| {
        let backend = common::test_backend().name();
        let killed = killed.to_string_lossy().into_owned();
        let args =
            ["render", "s.rhai", "--backend", backend, "--video", "c.mp4", "--ffmpeg", &killed];
        let failed = run_footlight(&args, project.root(), &[]);
        let said = stderr_of(&failed);
        assert_eq!(failed.status.code(), Some(3), "{said}");
        assert!(said.contains("ffmpeg was killed by signal 9"), "{said}");
        assert!(!project.path("c.mp4").exists());
    });
}

#[test]
fn encode_makes_the_same_video_from_frames_on_disk_and_refuses_gaps() {
    let project = TestProject::new();
    project.write("s.rhai", &moving_scene(32, 18));
    common::on_each_gpu("encode", |_| {
        let _ = std::fs::remove_file(project.path("gap.gif"));
        render(&project, &["--video", "direct.apng", "--out", "frames"]);
        let encode = |args: &[&str]| {
            let mut all = vec!["encode", "frames"];
            all.extend_from_slice(args);
            run_footlight(&all, project.root(), &[])
        };
        let done = encode(&["--video", "again.apng", "-q"]);
        assert!(done.status.success(), "{}", stderr_of(&done));
        assert_eq!(
            std::fs::read(project.path("again.apng")).unwrap(),
            std::fs::read(project.path("direct.apng")).unwrap(),
            "the frames on disk make the same file, at the manifest's rate"
        );
        std::fs::remove_file(project.path("frames/frame_0005.png")).unwrap();
        let refused = encode(&["--video", "gap.gif"]);
        let said = stderr_of(&refused);
        assert_eq!(refused.status.code(), Some(1), "{said}");
        assert!(said.contains("frame 5") && said.contains("--allow-gaps"), "{said}");
        assert!(!project.path("gap.gif").exists());
        let allowed = encode(&["--video", "gap.gif", "--allow-gaps", "--fps", "12"]);
        assert!(allowed.status.success(), "{}", stderr_of(&allowed));
        let file = std::fs::File::open(project.path("gap.gif")).unwrap();
        let mut decoder = gif::DecodeOptions::new().read_info(file).unwrap();
        let mut delays = Vec::new();
        while let Some(frame) = decoder.read_next_frame().unwrap() {
            delays.push(frame.delay);
        }
        assert_eq!(delays.len(), 11, "the 11 frames there");
        assert_eq!(delays.iter().map(|&d| d as u32).sum::<u32>(), 92, "11 frames at 12 fps");
    });
}
