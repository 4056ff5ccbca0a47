//! The independent baseline: bench-scene version 1 (scripts/bench_scene.rhai) as a graphics
//! programmer would write it from scratch with wgpu, sharing nothing with footlight but
//! the scene's description. Its own sphere tessellation (the bench scene's formula), its
//! own short Phong shader with the scene's four lights written out, an `Rgba8UnormSrgb`
//! target (the GPU does the sRGB encoding), one readback buffer, and one thread that
//! encodes each frame as an RGB PNG at `fast` compression and writes it. No skips of any
//! kind: every object drawn every frame in the scene's order.

use std::path::Path;
use std::sync::mpsc::sync_channel;
use std::time::Instant;

use glam::{Mat4, Vec3};
use wgpu::util::DeviceExt;

const SHADER: &str = r#"
struct Globals {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    // Directional light: direction it travels, ambient, colour (diffuse = specular).
    sun_direction: vec4<f32>,
    sun_ambient: vec4<f32>,
    sun_color: vec4<f32>,
    // Point lights: position (w unused), colour; attenuation kc, kl, kq.
    warm_position: vec4<f32>,
    warm_color: vec4<f32>,
    cold_position: vec4<f32>,
    cold_color: vec4<f32>,
    point_attenuation: vec4<f32>,
    // Spot: position, direction, colour, attenuation, (cos inner, cos outer).
    spot_position: vec4<f32>,
    spot_direction: vec4<f32>,
    spot_color: vec4<f32>,
    spot_attenuation: vec4<f32>,
    spot_cone: vec4<f32>,
};

struct Object {
    model: mat4x4<f32>,
    ambient: vec4<f32>,
    diffuse: vec4<f32>,
    // rgb specular, w shininess.
    specular: vec4<f32>,
};

@group(0) @binding(0) var<uniform> g: Globals;
@group(1) @binding(0) var<uniform> o: Object;

struct Out {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
};

@vertex
fn vs(@location(0) position: vec3<f32>, @location(1) normal: vec3<f32>) -> Out {
    let world = o.model * vec4<f32>(position, 1.0);
    var out: Out;
    out.clip = g.view_proj * world;
    out.world = world.xyz;
    out.normal = (o.model * vec4<f32>(normal, 0.0)).xyz;
    return out;
}

fn phong(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, color: vec3<f32>) -> vec3<f32> {
    let n_dot_l = dot(n, l);
    var c = max(n_dot_l, 0.0) * color * o.diffuse.rgb;
    if (n_dot_l > 0.0) {
        let r = 2.0 * n_dot_l * n - l;
        c += pow(clamp(dot(r, v), 0.0, 1.0), o.specular.w) * color * o.specular.rgb;
    }
    return c;
}

fn attenuation(k: vec4<f32>, d: f32) -> f32 {
    return 1.0 / (k.x + k.y * d + k.z * d * d);
}

fn point(position: vec3<f32>, color: vec3<f32>, p: vec3<f32>, n: vec3<f32>, v: vec3<f32>) -> vec3<f32> {
    let to = position - p;
    let d = length(to);
    return attenuation(g.point_attenuation, d) * phong(n, v, to / d, color);
}

@fragment
fn fs(in: Out) -> @location(0) vec4<f32> {
    let n = normalize(in.normal);
    let v = normalize(g.eye.xyz - in.world);
    var c = g.sun_ambient.rgb * o.ambient.rgb + phong(n, v, -g.sun_direction.xyz, g.sun_color.rgb);
    c += point(g.warm_position.xyz, g.warm_color.rgb, in.world, n, v);
    c += point(g.cold_position.xyz, g.cold_color.rgb, in.world, n, v);
    let to = g.spot_position.xyz - in.world;
    let d = length(to);
    let l = to / d;
    let cone = clamp((dot(-l, g.spot_direction.xyz) - g.spot_cone.y) / (g.spot_cone.x - g.spot_cone.y), 0.0, 1.0);
    c += attenuation(g.spot_attenuation, d) * cone * phong(n, v, l, g.spot_color.rgb);
    return vec4<f32>(c, 1.0);
}
"#;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    vectors: [[f32; 4]; 15],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Object {
    model: [[f32; 4]; 4],
    ambient: [f32; 4],
    diffuse: [f32; 4],
    specular: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Vertex {
    position: [f32; 3],
    normal: [f32; 3],
}

/// The bench scene's UV sphere: 64 segments, 32 rings, radius 0.4, smooth normals.
fn sphere() -> (Vec<Vertex>, Vec<u32>) {
    let (segments, rings, radius) = (64u32, 32u32, 0.4f32);
    let mut vertices = Vec::new();
    for iy in 0..=rings {
        let theta = std::f32::consts::PI * iy as f32 / rings as f32;
        for ix in 0..=segments {
            let phi = 2.0 * std::f32::consts::PI * ix as f32 / segments as f32;
            let n = [-phi.cos() * theta.sin(), theta.cos(), phi.sin() * theta.sin()];
            vertices.push(Vertex { position: n.map(|c| c * radius), normal: n });
        }
    }
    let at = |iy: u32, ix: u32| iy * (segments + 1) + ix;
    let mut indices = Vec::new();
    for iy in 0..rings {
        for ix in 0..segments {
            let (a, b, c, d) = (at(iy, ix + 1), at(iy, ix), at(iy + 1, ix), at(iy + 1, ix + 1));
            if iy != 0 {
                indices.extend([a, b, d]);
            }
            if iy != rings - 1 {
                indices.extend([b, c, d]);
            }
        }
    }
    (vertices, indices)
}

/// The ground: 20 x 20 at y = 0, normal +Y.
fn ground() -> (Vec<Vertex>, Vec<u32>) {
    let corner = |x: f32, z: f32| Vertex { position: [x, 0.0, z], normal: [0.0, 1.0, 0.0] };
    let vertices =
        vec![corner(-10.0, 10.0), corner(10.0, 10.0), corner(10.0, -10.0), corner(-10.0, -10.0)];
    (vertices, vec![0, 1, 2, 0, 2, 3])
}

/// What one run took: all frames on disk, and the first one.
pub struct Timing {
    pub total_s: f64,
    pub first_frame_s: f64,
    pub adapter: String,
}

/// Renders the bench scene's 48 frames at `width` x `height` on `backends` into `out`
/// (`frame_0000.png` ...), from opening the device to the last file written.
// Written in one piece, as a graphics programmer's first program is: the baseline is an
// outsider's code, not footlight's, and the house's function length is not its rule.
#[allow(clippy::too_many_lines)]
pub fn render(backends: wgpu::Backends, width: u32, height: u32, out: &Path) -> Timing {
    let started = Instant::now();
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = backends;
    let instance = wgpu::Instance::new(desc);
    let adapter = pollster::block_on(instance.request_adapter(&Default::default()))
        .expect("an adapter on the chosen backend");
    let info = adapter.get_info();
    let (device, queue) =
        pollster::block_on(adapter.request_device(&Default::default())).expect("a device");

    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("independent phong"),
        source: wgpu::ShaderSource::Wgsl(SHADER.into()),
    });
    let uniform_layout = |dynamic| {
        device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: None,
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: dynamic,
                    min_binding_size: None,
                },
                count: None,
            }],
        })
    };
    let (globals_layout, object_layout) = (uniform_layout(false), uniform_layout(true));
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: None,
        bind_group_layouts: &[Some(&globals_layout), Some(&object_layout)],
        immediate_size: 0,
    });
    let format = wgpu::TextureFormat::Rgba8UnormSrgb;
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: None,
        layout: Some(&layout),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs"),
            compilation_options: Default::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: size_of::<Vertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3],
            })],
        },
        primitive: Default::default(),
        depth_stencil: Some(wgpu::DepthStencilState {
            format: wgpu::TextureFormat::Depth32Float,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs"),
            compilation_options: Default::default(),
            targets: &[Some(format.into())],
        }),
        multiview_mask: None,
        cache: None,
    });

    // Meshes: the ground, then one sphere shared by the 25 objects.
    let buffers = |(vertices, indices): (Vec<Vertex>, Vec<u32>)| {
        let init = |contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: None,
                contents,
                usage,
            })
        };
        (
            init(bytemuck::cast_slice(&vertices), wgpu::BufferUsages::VERTEX),
            init(bytemuck::cast_slice(&indices), wgpu::BufferUsages::INDEX),
            indices.len() as u32,
        )
    };
    let meshes = [buffers(ground()), buffers(sphere())];
    let mut objects = vec![(
        0usize,
        Object {
            model: Mat4::IDENTITY.to_cols_array_2d(),
            ambient: [0.2, 0.2, 0.2, 0.0],
            diffuse: [0.8, 0.8, 0.8, 0.0],
            specular: [0.2, 0.2, 0.2, 8.0],
        },
    )];
    for i in 0..5 {
        for j in 0..5 {
            let (fi, fj) = (i as f32, j as f32);
            let kd = [0.15 + 0.175 * fi, 0.15 + 0.175 * fj, 0.85 - 0.0875 * (fi + fj)];
            let position = Vec3::new(-4.0 + 2.0 * fi, 0.4, -4.0 + 2.0 * fj);
            objects.push((
                1,
                Object {
                    model: Mat4::from_translation(position).to_cols_array_2d(),
                    ambient: [0.25 * kd[0], 0.25 * kd[1], 0.25 * kd[2], 0.0],
                    diffuse: [kd[0], kd[1], kd[2], 0.0],
                    specular: [1.0, 1.0, 1.0, 64.0],
                },
            ));
        }
    }
    let stride = (size_of::<Object>() as u64)
        .div_ceil(device.limits().min_uniform_buffer_offset_alignment as u64)
        * device.limits().min_uniform_buffer_offset_alignment as u64;
    let mut object_bytes = vec![0u8; stride as usize * objects.len()];
    for (k, (_, object)) in objects.iter().enumerate() {
        object_bytes[k * stride as usize..][..size_of::<Object>()]
            .copy_from_slice(bytemuck::bytes_of(object));
    }
    let object_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: None,
        contents: &object_bytes,
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let object_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &object_layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                buffer: &object_buffer,
                offset: 0,
                size: wgpu::BufferSize::new(size_of::<Object>() as u64),
            }),
        }],
    });
    let globals_buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: size_of::<Globals>() as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let globals_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &globals_layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: globals_buffer.as_entire_binding(),
        }],
    });

    let size = wgpu::Extent3d { width, height, depth_or_array_layers: 1 };
    let target = |format, usage| {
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
    let color =
        target(format, wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC);
    let color_view = color.create_view(&Default::default());
    let depth = target(wgpu::TextureFormat::Depth32Float, wgpu::TextureUsages::RENDER_ATTACHMENT)
        .create_view(&Default::default());
    let row = (width * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
        * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: row as u64 * height as u64,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });

    let eye = Vec3::new(0.0, 3.0, 9.0);
    let view = Mat4::look_at_rh(eye, Vec3::new(0.0, 0.5, 0.0), Vec3::Y);
    let projection =
        Mat4::perspective_rh(45f32.to_radians(), width as f32 / height as f32, 0.1, 100.0);
    let view_proj = (projection * view).to_cols_array_2d();
    let v4 = |v: Vec3| [v.x, v.y, v.z, 0.0];
    let orbit = |p: Vec3, f: u32| {
        let th = 2.0 * std::f32::consts::PI * f as f32 / 48.0;
        Vec3::new(p.x * th.cos() + p.z * th.sin(), p.y, -p.x * th.sin() + p.z * th.cos())
    };

    let (send, receive) = sync_channel::<(u32, Vec<u8>)>(2);
    let mut first_frame_s = 0.0;
    std::thread::scope(|scope| {
        let writer = scope.spawn(move || {
            let mut first = None;
            for (f, rgb) in receive {
                let mut png = Vec::new();
                image::ImageEncoder::write_image(
                    image::codecs::png::PngEncoder::new_with_quality(
                        &mut png,
                        image::codecs::png::CompressionType::Fast,
                        image::codecs::png::FilterType::Adaptive,
                    ),
                    &rgb,
                    width,
                    height,
                    image::ExtendedColorType::Rgb8,
                )
                .expect("PNG encoding");
                std::fs::write(out.join(format!("frame_{f:04}.png")), png)
                    .expect("writing a frame");
                first.get_or_insert(started.elapsed().as_secs_f64());
            }
            first.unwrap_or(0.0)
        });
        for f in 0..48u32 {
            let globals = Globals {
                view_proj,
                vectors: [
                    [eye.x, eye.y, eye.z, 1.0],
                    v4(Vec3::new(-1.0, -2.0, -1.0).normalize()),
                    [0.05, 0.05, 0.05, 0.0],
                    [0.4, 0.4, 0.4, 0.0],
                    v4(orbit(Vec3::new(3.0, 1.5, 2.0), f)),
                    [0.9, 0.5, 0.15, 0.0],
                    v4(orbit(Vec3::new(-3.0, 1.5, 2.0), f)),
                    [0.15, 0.4, 0.9, 0.0],
                    [1.0, 0.09, 0.032, 0.0],
                    [0.0, 6.0, 0.0, 0.0],
                    [0.0, -1.0, 0.0, 0.0],
                    [0.6, 0.6, 0.6, 0.0],
                    [1.0, 0.045, 0.0075, 0.0],
                    [15f32.to_radians().cos(), 25f32.to_radians().cos(), 0.0, 0.0],
                    [0.0; 4],
                ],
            };
            queue.write_buffer(&globals_buffer, 0, bytemuck::bytes_of(&globals));
            let mut encoder = device.create_command_encoder(&Default::default());
            {
                let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: None,
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view: &color_view,
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                            store: wgpu::StoreOp::Store,
                        },
                    })],
                    depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                        view: &depth,
                        depth_ops: Some(wgpu::Operations {
                            load: wgpu::LoadOp::Clear(1.0),
                            store: wgpu::StoreOp::Discard,
                        }),
                        stencil_ops: None,
                    }),
                    timestamp_writes: None,
                    occlusion_query_set: None,
                    multiview_mask: None,
                });
                pass.set_pipeline(&pipeline);
                pass.set_bind_group(0, &globals_group, &[]);
                for (k, (mesh, _)) in objects.iter().enumerate() {
                    let (vertices, indices, count) = &meshes[*mesh];
                    pass.set_bind_group(1, &object_group, &[(k as u64 * stride) as u32]);
                    pass.set_vertex_buffer(0, vertices.slice(..));
                    pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
                    pass.draw_indexed(0..*count, 0, 0..1);
                }
            }
            encoder.copy_texture_to_buffer(
                color.as_image_copy(),
                wgpu::TexelCopyBufferInfo {
                    buffer: &readback,
                    layout: wgpu::TexelCopyBufferLayout {
                        offset: 0,
                        bytes_per_row: Some(row),
                        rows_per_image: Some(height),
                    },
                },
                size,
            );
            queue.submit(Some(encoder.finish()));
            let slice = readback.slice(..);
            slice.map_async(wgpu::MapMode::Read, |_| {});
            device.poll(wgpu::PollType::wait_indefinitely()).expect("the frame finishes");
            let rgb: Vec<u8> = {
                let data = slice.get_mapped_range().expect("mapped");
                data.chunks(row as usize)
                    .flat_map(|line| {
                        line[..width as usize * 4].chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]])
                    })
                    .collect()
            };
            readback.unmap();
            send.send((f, rgb)).expect("the writer is running");
        }
        drop(send);
        first_frame_s = writer.join().expect("the writer thread");
    });
    Timing {
        total_s: started.elapsed().as_secs_f64(),
        first_frame_s,
        adapter: format!("{} ({:?})", info.name, info.backend),
    }
}
