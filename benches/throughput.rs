//! Throughput of `footlight render` against two baselines.
//!
//!     cargo bench --bench throughput            (FOOTLIGHT_BENCH_QUICK=1: fewer cases;
//!                                                FOOTLIGHT_BENCH_INDEPENDENT_ONLY=1: only
//!                                                the first part)
//!
//! First, the independent baseline (benches/independent): the bench scene as an outsider
//! would write it from scratch, with its own shader, an sRGB 8-bit target and fast PNG
//! compression, against footlight's default `render`, on Vulkan and GL, 640x360 and
//! 1280x720; and in the same rounds footlight rendering the scene with its spheres exact
//! (scripts/bench_exact.rhai), against the baseline's 64x32 meshes.
//!
//! Then the cases, on Vulkan, against the mirror baseline: it is the least a program can do to produce the same files: it opens the
//! device, builds one pipeline from footlight's own shader specialized for the scene (the
//! same triangles, the same Phong code, the same light counts), uploads the meshes, and
//! per frame writes the uniforms, draws every object in the script's order, reads the
//! float target back, and encodes and writes the PNG on a second thread while the next
//! frame renders. It gets the frames' evaluated states for free (they are computed before
//! its clock starts); footlight's time is the whole `render` job: running the script,
//! evaluating the frames, opening the device, building its pipeline, rendering, writing.
//! Each case runs three times; the median is printed, as ms per frame and as the ratio
//! footlight / baseline.

mod common;
mod independent;

use std::path::{Path, PathBuf};
use std::sync::mpsc::sync_channel;
use std::time::Instant;

use footlight::image::ImageF32;
use footlight::job::{render, RenderJob};
use footlight::output::{encode, Compression, Format};
use footlight::render::gpu::gpu_types::{FrameRaw, LightRaw, MaterialRaw, ObjectRaw, VertexRaw};
use footlight::render::gpu::pipeline::LightBinding;
use footlight::render::gpu::{BackendChoice, GpuContext, Skips};
use footlight::scene::frame::{FrameState, LightType};
use footlight::scene::Scene;
use footlight::script::{load_scene, ScriptLimits};
use wgpu::util::DeviceExt;

const REPEATS: usize = 3;
/// Rounds of the independent comparison: more than the cases, because its ratio is read
/// against a 1.1x goal and a software rasterizer's run time moves by 5-15% between runs.
const INDEPENDENT_ROUNDS: usize = 7;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The bare program, from device to files; returns seconds.
fn baseline(scene: &Scene, states: &[FrameState], out: &Path) -> f64 {
    let started = Instant::now();
    let ctx = GpuContext::new(BackendChoice::Vulkan).expect("a Vulkan adapter");
    let (device, queue) = (&ctx.device, &ctx.queue);
    let (w, h) = (scene.settings.width, scene.settings.height);
    let first = &states[0];
    let count = |t: LightType| first.lights.iter().filter(|l| l.kind == t).count() as u32;
    let counts = [count(LightType::Directional), count(LightType::Point), count(LightType::Spot)];
    let lights_total = first.lights.len().max(1);
    let binding = LightBinding::Uniform(lights_total as u32);
    let source = binding.specialize(footlight::shader::BUILTIN_SHADER);
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: None,
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let uniform = |dynamic: bool| wgpu::BindGroupLayoutEntry {
        binding: 0,
        visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: dynamic,
            min_binding_size: None,
        },
        count: None,
    };
    let layout = |entries: &[wgpu::BindGroupLayoutEntry]| {
        device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: None, entries })
    };
    // The shader declares the light-culling tile lists; unused here (TILED is off).
    let tiles_entry = wgpu::BindGroupLayoutEntry {
        binding: 2,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only: true },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    };
    let frame_layout = layout(&[
        uniform(false),
        wgpu::BindGroupLayoutEntry { binding: 1, ..uniform(false) },
        tiles_entry,
    ]);
    // And the material's maps; unread here (HAS_DIFFUSE_MAPS and HAS_SPECULAR_MAPS are off), but bound: a 1x1 texture.
    let map_entry = |binding| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: true },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    };
    let sampler_entry = wgpu::BindGroupLayoutEntry {
        binding: 3,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
        count: None,
    };
    let material_layout = layout(&[uniform(true), map_entry(1), map_entry(2), sampler_entry]);
    let object_layout = layout(&[uniform(true)]);
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: None,
        bind_group_layouts: &[Some(&frame_layout), Some(&material_layout), Some(&object_layout)],
        immediate_size: 0,
    });
    let constants = [
        ("DIRECTIONAL_COUNT", counts[0] as f64),
        ("POINT_COUNT", counts[1] as f64),
        ("SPOT_COUNT", counts[2] as f64),
        ("HAS_TOON", if scene.materials.iter().any(|m| m.toon().is_some()) { 1.0 } else { 0.0 }),
    ];
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: None,
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs_plain"),
            compilation_options: Default::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: size_of::<VertexRaw>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &VertexRaw::ATTRIBUTES,
            })],
        },
        primitive: Default::default(),
        depth_stencil: Some(wgpu::DepthStencilState {
            format: wgpu::TextureFormat::Depth32Float,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Greater),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs_plain"),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants: &constants,
                ..Default::default()
            },
            targets: &[Some(wgpu::TextureFormat::Rgba32Float.into())],
        }),
        multiview_mask: None,
        cache: None,
    });
    let meshes: Vec<(wgpu::Buffer, wgpu::Buffer, u32)> = scene
        .meshes
        .iter()
        .map(|m| {
            let vertices = VertexRaw::of_mesh(m);
            let init = |contents: &[u8], usage| {
                device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: None,
                    contents,
                    usage,
                })
            };
            (
                init(bytemuck::cast_slice(&vertices), wgpu::BufferUsages::VERTEX),
                init(bytemuck::cast_slice(&m.indices), wgpu::BufferUsages::INDEX),
                m.indices.len() as u32,
            )
        })
        .collect();
    let align = device.limits().min_uniform_buffer_offset_alignment as usize;
    let stride = |size: usize| size.div_ceil(align) * align;
    let (material_stride, object_stride) =
        (stride(size_of::<MaterialRaw>()), stride(size_of::<ObjectRaw>()));
    let mut material_bytes = vec![0u8; material_stride * scene.materials.len().max(1)];
    for (i, m) in scene.materials.iter().enumerate() {
        material_bytes[i * material_stride..][..size_of::<MaterialRaw>()]
            .copy_from_slice(bytemuck::bytes_of(&MaterialRaw::from_material(m)));
    }
    let materials = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: None,
        contents: &material_bytes,
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let buffer = |size: usize, usage| {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: None,
            size: size as u64,
            usage: usage | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    };
    let objects = buffer(object_stride * first.objects.len().max(1), wgpu::BufferUsages::UNIFORM);
    let frame_buffer = buffer(size_of::<FrameRaw>(), wgpu::BufferUsages::UNIFORM);
    let light_buffer = buffer(size_of::<LightRaw>() * lights_total, wgpu::BufferUsages::UNIFORM);
    let tiles = buffer(8, wgpu::BufferUsages::STORAGE);
    fn sized(buffer: &wgpu::Buffer, size: usize) -> wgpu::BindingResource<'_> {
        wgpu::BindingResource::Buffer(wgpu::BufferBinding {
            buffer,
            offset: 0,
            size: wgpu::BufferSize::new(size as u64),
        })
    }
    let group = |layout: &wgpu::BindGroupLayout, entries: &[wgpu::BindGroupEntry]| {
        device.create_bind_group(&wgpu::BindGroupDescriptor { label: None, layout, entries })
    };
    let frame_group = group(
        &frame_layout,
        &[
            wgpu::BindGroupEntry { binding: 0, resource: frame_buffer.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: light_buffer.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 2, resource: tiles.as_entire_binding() },
        ],
    );
    let map = device
        .create_texture(&wgpu::TextureDescriptor {
            label: None,
            size: wgpu::Extent3d { width: 1, height: 1, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba16Float,
            usage: wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        })
        .create_view(&Default::default());
    let sampler = device.create_sampler(&Default::default());
    let material_group = group(
        &material_layout,
        &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: sized(&materials, size_of::<MaterialRaw>()),
            },
            wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(&map) },
            wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::TextureView(&map) },
            wgpu::BindGroupEntry { binding: 3, resource: wgpu::BindingResource::Sampler(&sampler) },
        ],
    );
    let object_group = group(
        &object_layout,
        &[wgpu::BindGroupEntry { binding: 0, resource: sized(&objects, size_of::<ObjectRaw>()) }],
    );
    let size = wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 };
    let texture = |format, usage| {
        device.create_texture(&wgpu::TextureDescriptor {
            label: None,
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats: &[],
        })
    };
    let color = texture(
        wgpu::TextureFormat::Rgba32Float,
        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
    );
    let color_view = color.create_view(&Default::default());
    let depth = texture(wgpu::TextureFormat::Depth32Float, wgpu::TextureUsages::RENDER_ATTACHMENT)
        .create_view(&Default::default());
    let row = footlight::render::gpu::readback::padded_bytes_per_row(w, 16);
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: (row * h) as u64,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });

    let (send, receive) = sync_channel::<(u32, ImageF32)>(2);
    std::thread::scope(|scope| {
        let encoding = scene.settings.encoding;
        scope.spawn(move || {
            for (index, image) in receive {
                let bytes = encode(&image, encoding, Format::Png, Compression::Fast).unwrap();
                std::fs::write(out.join(format!("frame_{index:04}.png")), bytes).unwrap();
            }
        });
        for state in states {
            let eye = state.camera.position;
            let view = glam::DMat4::from_quat(state.camera.rotation.inverse());
            let view_proj = state.camera.projection_reverse_z(w as f64 / h as f64) * view;
            let mut lights = Vec::new();
            for t in [LightType::Directional, LightType::Point, LightType::Spot] {
                lights.extend(
                    state
                        .lights
                        .iter()
                        .filter(|l| l.kind == t)
                        .map(|l| LightRaw::from_state(l, eye)),
                );
            }
            let frame = FrameRaw {
                view_proj: view_proj.as_mat4().to_cols_array_2d(),
                _reserved: [0.0; 3],
                directional_count: counts[0],
                scene_ambient: state.ambient.as_vec3().to_array(),
                point_count: counts[1],
                spot_count: counts[2],
                time: state.time as f32,
                tiles_x: 0,
                _pad: 0,
            };
            let mut object_bytes = vec![0u8; object_stride * state.objects.len()];
            for (i, o) in state.objects.iter().enumerate() {
                object_bytes[i * object_stride..][..size_of::<ObjectRaw>()]
                    .copy_from_slice(bytemuck::bytes_of(&ObjectRaw::from_model(&o.model, eye)));
            }
            queue.write_buffer(&frame_buffer, 0, bytemuck::bytes_of(&frame));
            if !lights.is_empty() {
                queue.write_buffer(&light_buffer, 0, bytemuck::cast_slice(&lights));
            }
            queue.write_buffer(&objects, 0, &object_bytes);
            let mut encoder = device.create_command_encoder(&Default::default());
            {
                let b = state.background;
                let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: None,
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view: &color_view,
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Clear(wgpu::Color {
                                r: b.x,
                                g: b.y,
                                b: b.z,
                                a: 1.0,
                            }),
                            store: wgpu::StoreOp::Store,
                        },
                    })],
                    depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                        view: &depth,
                        depth_ops: Some(wgpu::Operations {
                            load: wgpu::LoadOp::Clear(0.0),
                            store: wgpu::StoreOp::Discard,
                        }),
                        stencil_ops: None,
                    }),
                    timestamp_writes: None,
                    occlusion_query_set: None,
                    multiview_mask: None,
                });
                pass.set_pipeline(&pipeline);
                pass.set_bind_group(0, &frame_group, &[]);
                for (i, o) in state.objects.iter().enumerate() {
                    let (vertices, indices, n) = &meshes[o.mesh];
                    pass.set_bind_group(
                        1,
                        &material_group,
                        &[(o.material * material_stride) as u32],
                    );
                    pass.set_bind_group(2, &object_group, &[(i * object_stride) as u32]);
                    pass.set_vertex_buffer(0, vertices.slice(..));
                    pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
                    pass.draw_indexed(0..*n, 0, 0..1);
                }
            }
            encoder.copy_texture_to_buffer(
                color.as_image_copy(),
                wgpu::TexelCopyBufferInfo {
                    buffer: &readback,
                    layout: wgpu::TexelCopyBufferLayout {
                        offset: 0,
                        bytes_per_row: Some(row),
                        rows_per_image: Some(h),
                    },
                },
                size,
            );
            queue.submit(Some(encoder.finish()));
            let slice = readback.slice(..);
            slice.map_async(wgpu::MapMode::Read, |_| {});
            device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
            let pixels: Vec<[f32; 3]> = {
                let data = slice.get_mapped_range().unwrap();
                (0..h as usize)
                    .flat_map(|y| {
                        let line: &[f32] =
                            bytemuck::cast_slice(&data[y * row as usize..][..w as usize * 16]);
                        line.chunks_exact(4).map(|p| [p[0], p[1], p[2]]).collect::<Vec<_>>()
                    })
                    .collect()
            };
            readback.unmap();
            send.send((state.index, ImageF32 { width: w, height: h, pixels })).unwrap();
        }
        drop(send);
    });
    started.elapsed().as_secs_f64()
}

struct Case {
    name: String,
    script: PathBuf,
    width: u32,
    height: u32,
    frames: u32,
}

/// footlight's whole render job; returns seconds.
fn footlight(case: &Case, skips: Skips, out: &Path) -> f64 {
    let mut job = RenderJob::new(&case.script, out);
    job.frames = Some(0..case.frames);
    job.width = Some(case.width);
    job.height = Some(case.height);
    job.backend = BackendChoice::Vulkan;
    job.skips = skips;
    job.copy_identical = skips != Skips::none();
    let started = Instant::now();
    render(&job).expect("footlight renders the case");
    started.elapsed().as_secs_f64()
}

fn run(case: &Case, dir: &Path) {
    let mut scene = load_scene(&case.script, &ScriptLimits::default()).unwrap().scene;
    scene.settings.width = case.width;
    scene.settings.height = case.height;
    let states: Vec<FrameState> = (0..case.frames).map(|i| scene.frame(i).unwrap()).collect();
    let (out, base_out) = (dir.join("out"), dir.join("baseline"));
    for d in [&out, &base_out] {
        let _ = std::fs::remove_dir_all(d);
        std::fs::create_dir_all(d).unwrap();
    }
    let triangles: usize =
        states[0].objects.iter().map(|o| scene.meshes[o.mesh].triangle_count()).sum();
    let fl = median((0..REPEATS).map(|_| footlight(case, Skips::default(), &out)).collect());
    let base = median((0..REPEATS).map(|_| baseline(&scene, &states, &base_out)).collect());
    let per = |s: f64| s * 1e3 / case.frames as f64;
    // The baseline draws the same picture: its last frame against footlight's.
    let last = format!("frame_{:04}.png", case.frames - 1);
    let decode = |d: &Path| image::open(d.join(&last)).unwrap().to_rgb8().into_raw();
    let worst =
        decode(&out).iter().zip(decode(&base_out)).map(|(a, b)| a.abs_diff(b)).max().unwrap_or(0);
    // A baseline that draws something else times nothing: the pictures must agree.
    assert!(worst <= 1, "{}: the mirror baseline's frame differs by {worst} codes", case.name);
    println!(
        "{:<46} {:>5}x{:<5} {:>3} fr {:>9} tris {:>3} lights | footlight {:>8.1} ms/fr | baseline {:>8.1} ms/fr | ratio {:.2} | max code diff {worst}",
        case.name,
        case.width,
        case.height,
        case.frames,
        triangles,
        states[0].lights.len(),
        per(fl),
        per(base),
        fl / base
    );
}

/// A grid of 25 spheres (the bench scene's layout) with `segments` around and `lights`
/// point lights, as a script in `dir`.
fn generated(dir: &Path, name: &str, segments: u32, lights: u32) -> PathBuf {
    let mut s = String::from(
        "settings(#{ width: 640, height: 360, fps: 24, frames: 48 });\n\
         camera(#{ position: vec3(0, 3, 9), target: vec3(0, 0.5, 0), fov: 45 });\n\
         plane(#{ size: 20 });\n",
    );
    s += &format!(
        "for i in 0..5 {{ for j in 0..5 {{ sphere(#{{ radius: 0.4, segments: {segments}, rings: {}, \
         position: vec3(-4.0 + 2.0 * i.to_float(), 0.4, -4.0 + 2.0 * j.to_float()) }}); }} }}\n",
        (segments / 2).max(2)
    );
    s += &format!(
        "for k in 0..{lights} {{ let a = 6.283 * k.to_float() / {lights}.0; \
         let l = point_light(#{{ attenuation: vec3(1, 0.09, 0.032), diffuse: rgb(0.3, 0.3, 0.3) }}); \
         l.key(\"position\", 0.0, vec3(4.0 * a.cos(), 1.5, 4.0 * a.sin())); \
         l.key(\"position\", 2.0, vec3(4.0 * (a + 1.0).cos(), 1.5, 4.0 * (a + 1.0).sin())); }}\n"
    );
    let path = dir.join(format!("{name}.rhai"));
    std::fs::write(&path, s).unwrap();
    path
}

/// The process the independent baseline runs in: this bench, started again with
/// `FOOTLIGHT_INDEPENDENT_CHILD=backend:width:height:out[:tuned]`. It prints its times.
fn independent_child(spec: &str) {
    let parts: Vec<&str> = spec.split(':').collect();
    let backends = if parts[0] == "gl" { wgpu::Backends::GL } else { wgpu::Backends::VULKAN };
    if parts.get(4) == Some(&"tuned") {
        footlight::process::keep_freed_memory();
    }
    let (width, height) = (parts[1].parse().unwrap(), parts[2].parse().unwrap());
    let timing = independent::render(backends, width, height, Path::new(parts[3]));
    println!("{} {} {}", timing.total_s, timing.first_frame_s, timing.adapter);
}

/// Runs a command to its end; wall seconds, and the minor page faults of the children so
/// far (getrusage, cumulative).
fn timed(command: &mut std::process::Command) -> (f64, String, i64) {
    let started = Instant::now();
    let output = command.output().expect("the process starts");
    let seconds = started.elapsed().as_secs_f64();
    assert!(output.status.success(), "{command:?}: {}", String::from_utf8_lossy(&output.stderr));
    // SAFETY: getrusage writes the struct it is given.
    let faults = unsafe {
        let mut usage: libc::rusage = std::mem::zeroed();
        libc::getrusage(libc::RUSAGE_CHILDREN, &mut usage);
        usage.ru_minflt
    };
    (seconds, String::from_utf8_lossy(&output.stdout).into_owned(), faults)
}

/// footlight's default `render` of the bench scene against the independent baseline
/// (benches/independent), each a process of its own, whole-process wall time: the two
/// alternate, three rounds each, on each backend and size. The baseline runs as written
/// and again with footlight's allocator setting (`process::keep_freed_memory`), which
/// shows what of the difference is that setting. The frames of both are compared as a
/// check that they draw the same scene.
fn against_independent(root: &Path, dir: &Path) {
    let script = root.join("scripts/bench_scene.rhai");
    // The same scene with its spheres exact, timed in the same rounds: against the baseline
    // drawing the 64x32 meshes (docs/performance.md, "Exact spheres and cylinders").
    let exact_script = root.join("scripts/bench_exact.rhai");
    let exe = std::env::current_exe().unwrap();
    for backend in ["vulkan", "gl"] {
        for (width, height) in [(640, 360), (1280, 720)] {
            let (out, base_out) = (dir.join("fl"), dir.join("independent"));
            let exact_out = dir.join("fl_exact");
            let mut exact_times = Vec::new();
            let mut times: [Vec<f64>; 3] = Default::default();
            let mut faults = [0i64; 3];
            let (mut first, mut adapter) = (Vec::new(), String::new());
            for _ in 0..INDEPENDENT_ROUNDS {
                for d in [&out, &base_out] {
                    let _ = std::fs::remove_dir_all(d);
                    std::fs::create_dir_all(d).unwrap();
                }
                // footlight's default `render` of `script` into `out`.
                let render = |script: &Path, out: &Path| {
                    let mut command = std::process::Command::new(env!("CARGO_BIN_EXE_footlight"));
                    command
                        .args(["render", "-q", "--backend", backend])
                        .arg(script)
                        .args(["--width", &width.to_string(), "--height", &height.to_string()])
                        .arg("--out")
                        .arg(out);
                    command
                };
                let before = timed(&mut std::process::Command::new("true")).2;
                let (s, _, after) = timed(&mut render(&script, &out));
                times[0].push(s);
                faults[0] += after - before;
                let _ = std::fs::remove_dir_all(&exact_out);
                exact_times.push(timed(&mut render(&exact_script, &exact_out)).0);
                for (k, tuned) in [(1, ""), (2, ":tuned")] {
                    let spec = format!("{backend}:{width}:{height}:{}{tuned}", base_out.display());
                    let before = timed(&mut std::process::Command::new("true")).2;
                    let (s, printed, after) = timed(
                        std::process::Command::new(&exe)
                            .env("FOOTLIGHT_INDEPENDENT_CHILD", spec)
                            .arg("--bench"),
                    );
                    times[k].push(s);
                    faults[k] += after - before;
                    let mut words = printed.split_whitespace();
                    let _total = words.next();
                    if k == 1 {
                        first.push(words.next().unwrap().parse::<f64>().unwrap());
                    } else {
                        words.next();
                    }
                    adapter = words.collect::<Vec<_>>().join(" ");
                }
            }
            // The same scene drawn two ways: codes apart, over all 48 frames.
            let (mut worst, mut off, mut total) = (0u8, 0usize, 0usize);
            for f in 0..48 {
                let name = format!("frame_{f:04}.png");
                let a = image::open(out.join(&name)).unwrap().to_rgb8().into_raw();
                let b = image::open(base_out.join(&name)).unwrap().to_rgb8().into_raw();
                for (pa, pb) in a.chunks_exact(3).zip(b.chunks_exact(3)) {
                    let d = pa.iter().zip(pb).map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(0);
                    worst = worst.max(d);
                    off += usize::from(d > 1);
                    total += 1;
                }
            }
            let spread = |t: &[f64]| {
                let (lo, hi) = t.iter().fold((f64::MAX, 0.0f64), |(l, h), &x| (l.min(x), h.max(x)));
                format!("[{lo:.2}-{hi:.2}]")
            };
            let spreads = [spread(&times[0]), spread(&times[1]), spread(&times[2])];
            let [ours, theirs, tuned] = times.map(median);
            let per_run = |f: i64| f / INDEPENDENT_ROUNDS as i64;
            println!(
                "independent baseline, bench scene, 48 frames at {width}x{height} on {adapter}, \
                 median of {INDEPENDENT_ROUNDS} alternating rounds [fastest-slowest]: \
                 footlight {ours:.2} s {} ({} page faults), baseline {theirs:.2} s {} ({} page \
                 faults; first frame on disk after {:.2} s), ratio {:.2}; baseline with \
                 footlight's allocator setting {tuned:.2} s {} ({} page faults), ratio {:.2}; \
                 frames: {:.3}% of pixels more than one code apart, largest {worst}",
                spreads[0],
                per_run(faults[0]),
                spreads[1],
                per_run(faults[1]),
                median(first),
                ours / theirs,
                spreads[2],
                per_run(faults[2]),
                ours / tuned,
                100.0 * off as f64 / total.max(1) as f64,
            );
            let exact = median(exact_times.clone());
            println!(
                "  footlight with the spheres exact (scripts/bench_exact.rhai): {exact:.2} s {}; \
                 the baseline's 64x32 meshes take {:.2}x as long",
                spread(&exact_times),
                theirs / exact,
            );
        }
    }
}

/// How long the exact 8-bit encoding (`ImageF32::to_rgb8`) takes a frame, on values spread
/// as a lit frame's are hard to predict: a tenth negative, a fifth one dark value, a twentieth
/// above 1, the rest uniform in (0, 0.9); fixed seed.
fn encoding_speed() {
    for (width, height) in [(640u32, 360u32), (1280, 720)] {
        let mut image = ImageF32::new(width, height);
        let mut seed = 12345u64;
        for channel in image.pixels.iter_mut().flatten() {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let r = (seed >> 40) as f32 / (1u64 << 24) as f32;
            *channel = match r {
                r if r < 0.1 => -0.1,
                r if r < 0.3 => 0.02,
                r if r > 0.95 => 1.5,
                r => r * 0.9,
            };
        }
        let encoding = footlight::image::Encoding::Srgb;
        let mut times: Vec<f64> = (0..20)
            .map(|_| {
                let start = Instant::now();
                std::hint::black_box(image.to_rgb8(encoding));
                start.elapsed().as_secs_f64() * 1e3
            })
            .collect();
        times.sort_by(f64::total_cmp);
        println!(
            "exact 8-bit encoding of a {width}x{height} frame: {:.2} ms (median of 20)",
            times[10]
        );
    }
}

/// Whether the GPU's 8-bit target gives the PNG the same codes as footlight's float target
/// and exact encoder: every frame of every conformance scene, rendered both ways.
fn eight_bit_target_codes(root: &Path) {
    use footlight::render::gpu::{GpuRenderer, Precision, ShaderSource};
    for backend in [BackendChoice::Vulkan, BackendChoice::Gl] {
        let (mut differ, mut total, mut worst) = (0usize, 0usize, 0u8);
        let mut scenes = 0;
        let mut paths: Vec<PathBuf> = std::fs::read_dir(root.join("tests/scenes"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "rhai"))
            .collect();
        paths.sort();
        let mut adapter = String::new();
        for path in paths {
            let scene = load_scene(&path, &ScriptLimits::default()).unwrap().scene;
            let shader = ShaderSource::builtin();
            let ctx = GpuContext::new(backend).expect("an adapter");
            adapter = ctx.describe();
            let mut float =
                GpuRenderer::with_skips(ctx.clone(), &scene, &shader, Skips::default()).unwrap();
            let srgb = scene.settings.encoding == footlight::image::Encoding::Srgb;
            let mut eight = GpuRenderer::with_precision(
                ctx,
                &scene,
                &shader,
                Skips::default(),
                Precision::Unorm8 { srgb },
            )
            .unwrap();
            scenes += 1;
            for i in 0..scene.frame_count().min(4) {
                let state = scene.frame(i).unwrap();
                let encoding = scene.settings.encoding;
                let a = float.render(&scene, &state).unwrap().to_rgb8(encoding);
                let b = eight.render(&scene, &state).unwrap().to_rgb8(encoding);
                for (x, y) in a.iter().zip(&b) {
                    differ += usize::from(x != y);
                    worst = worst.max(x.abs_diff(*y));
                    total += 1;
                }
            }
        }
        println!(
            "8-bit target against the float target and exact encoder, {scenes} conformance \
             scenes on {adapter}: {differ} of {total} channel codes differ ({:.3}%), largest \
             difference {worst}",
            100.0 * differ as f64 / total.max(1) as f64
        );
    }
}

fn main() {
    if let Ok(spec) = std::env::var("FOOTLIGHT_INDEPENDENT_CHILD") {
        independent_child(&spec);
        return;
    }
    if !std::env::args().any(|a| a == "--bench") {
        println!("throughput: run it with `cargo bench --bench throughput`");
        return;
    }
    let quick = std::env::var_os("FOOTLIGHT_BENCH_QUICK").is_some();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    println!("machine: {}", common::machine());
    encoding_speed();
    eight_bit_target_codes(root);
    against_independent(root, dir.path());
    if std::env::var_os("FOOTLIGHT_BENCH_INDEPENDENT_ONLY").is_some() {
        return;
    }
    std::fs::write(dir.path().join("footlight.toml"), "").unwrap();
    let ctx = GpuContext::new(BackendChoice::Vulkan).expect("a Vulkan adapter");
    println!("adapter of the cases below: {}", ctx.describe());
    drop(ctx);
    let case = |name: &str, script: PathBuf, (width, height): (u32, u32), frames| Case {
        name: name.into(),
        script,
        width,
        height,
        frames,
    };
    let sizes: &[(u32, u32)] =
        if quick { &[(640, 360)] } else { &[(640, 360), (1280, 720), (1920, 1080)] };
    let mut cases = Vec::new();
    for &size in sizes {
        cases.push(case("demo", root.join("scripts/demo.rhai"), size, 8));
    }
    for &size in sizes {
        cases.push(case(
            "heavy (1 M triangles, 64 lights)",
            root.join("scripts/bench_heavy.rhai"),
            size,
            2,
        ));
    }
    cases.push(case("bench scene", root.join("scripts/bench_scene.rhai"), (640, 360), 24));
    cases.push(case(
        "one directional light",
        root.join("scripts/bench_one_light.rhai"),
        (640, 360),
        24,
    ));
    let segments: &[u32] = if quick { &[8, 64] } else { &[8, 24, 64, 200] };
    for &s in segments {
        let script = generated(dir.path(), &format!("tris_{s}"), s, 4);
        cases.push(case(&format!("triangles: 25 spheres of {s} segments"), script, (640, 360), 8));
    }
    let lights: &[u32] = if quick { &[1, 64] } else { &[1, 4, 16, 64, 256] };
    for &n in lights {
        let script = generated(dir.path(), &format!("lights_{n}"), 32, n);
        cases.push(case(&format!("lights: {n} point lights"), script, (640, 360), 8));
    }
    let frames: &[u32] = if quick { &[1, 24] } else { &[1, 8, 48] };
    for &n in frames {
        cases.push(case(
            &format!("frames: demo, {n} frame(s)"),
            root.join("scripts/demo.rhai"),
            (640, 360),
            n,
        ));
    }
    for c in &cases {
        run(c, dir.path());
    }

    // The exact skips against none, on the overdraw scene (footlight against itself).
    let overdraw = case("overdraw", root.join("scripts/bench_overdraw.rhai"), (640, 360), 48);
    let out = dir.path().join("out");
    let with = median((0..REPEATS).map(|_| footlight(&overdraw, Skips::default(), &out)).collect());
    let without = median((0..REPEATS).map(|_| footlight(&overdraw, Skips::none(), &out)).collect());
    println!(
        "overdraw scene, 48 frames at 640x360: all skips {:.2} s, --no-skip {:.2} s: {:.2}x faster",
        with,
        without,
        without / with
    );
}
