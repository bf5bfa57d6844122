//! The renderer: every fish instanced per species with GPU skinning from the runtime's
//! joint angles, the sandy floor, rocks, the box, and optional debug overlays, drawn into
//! a [`Frame`] (an offscreen colour + depth target) that tests read back and the editor
//! shows.

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3};
use shoal_runtime::World;
use wgpu::util::DeviceExt;

use super::camera::Camera;
use super::frame::Frame;
use super::gpu::{Caps, RenderError};
use super::meshes::{self, LineVertex, StaticVertex};
use crate::model::{FishModel, FishVertex, MAX_JOINTS};

/// What to draw on top of the scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[expect(clippy::struct_excessive_bools, reason = "independent switches")]
pub struct Overlays {
    /// Tint each fish with its state's `color`.
    pub state_colors: bool,
    /// A line along each fish's velocity.
    pub velocities: bool,
    /// The box's edges.
    pub box_edges: bool,
    /// Unlit, unfogged colours (for tests that read pixels).
    pub flat: bool,
    /// Draw this fish's perception cone.
    pub perception_of: Option<usize>,
}

/// The underwater colour: the clear colour and the fog.
pub const WATER: [f32; 3] = [0.015, 0.09, 0.16];

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    camera: [f32; 4],
    light: [f32; 4],
    fog: [f32; 4],
    flags: [f32; 4],
}

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct Instance {
    model: [[f32; 4]; 4],
    tint: [f32; 4],
    params: [f32; 4],
}

struct Mesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    count: u32,
}

struct SpeciesMesh {
    mesh: Mesh,
    model: FishModel,
    vertical: bool,
}

/// Where the vertex shader reads each fish's joints.
enum Joints {
    /// A storage buffer.
    Storage(wgpu::Buffer),
    /// An RGBA32F texture of [`JOINT_ROW`] texels a row, for adapters without storage
    /// buffers in the vertex stage.
    Texture(wgpu::Texture),
}

/// Texels per row of the joint texture: 128 fish of 16 joints, within WebGL2's 2048.
const JOINT_ROW: u32 = 2048;

impl Joints {
    fn new(device: &wgpu::Device, storage: bool, rows: u32) -> Self {
        if storage {
            return Self::Storage(buffer(
                device,
                "joints",
                1 << 16,
                wgpu::BufferUsages::STORAGE,
            ));
        }
        Self::Texture(device.create_texture(&wgpu::TextureDescriptor {
            label: Some("joints"),
            size: wgpu::Extent3d {
                width: JOINT_ROW,
                height: rows.max(1),
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba32Float,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        }))
    }

    fn layout_entry(&self) -> wgpu::BindingType {
        match self {
            Self::Storage(_) => wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Storage { read_only: true },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            Self::Texture(_) => wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: false },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
        }
    }

    /// The shader's `joint(index)` for this path.
    fn shader_prelude(&self) -> &'static str {
        match self {
            Self::Storage(_) => include_str!("joints.storage.wgsl"),
            Self::Texture(_) => include_str!("joints.texture.wgsl"),
        }
    }

    /// Uploads the joints (`[x, z, angle, rest x]` per joint); true when the binding
    /// changed (it grew).
    fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, chain: &[[f32; 4]]) -> bool {
        match self {
            Self::Storage(buf) => upload(
                device,
                queue,
                buf,
                bytemuck::cast_slice(chain),
                wgpu::BufferUsages::STORAGE,
            ),
            Self::Texture(texture) => {
                let row = JOINT_ROW as usize;
                let rows = u32::try_from(chain.len().div_ceil(row).max(1)).unwrap_or(u32::MAX);
                let grew = rows > texture.height();
                if grew {
                    *self = Self::new(device, false, rows.next_power_of_two());
                }
                let Self::Texture(texture) = self else {
                    return grew;
                };
                let mut padded = chain.to_vec();
                padded.resize(rows as usize * row, [0.0; 4]);
                queue.write_texture(
                    texture.as_image_copy(),
                    bytemuck::cast_slice(&padded),
                    wgpu::TexelCopyBufferLayout {
                        offset: 0,
                        bytes_per_row: Some(JOINT_ROW * 16),
                        rows_per_image: Some(rows),
                    },
                    wgpu::Extent3d {
                        width: JOINT_ROW,
                        height: rows,
                        depth_or_array_layers: 1,
                    },
                );
                grew
            }
        }
    }
}

/// GPU state for drawing one world.
pub struct Renderer {
    caps: Caps,
    globals: wgpu::Buffer,
    joints: Joints,
    layout: wgpu::BindGroupLayout,
    bind: wgpu::BindGroup,
    fish_pipeline: wgpu::RenderPipeline,
    static_pipeline: wgpu::RenderPipeline,
    line_pipeline: wgpu::RenderPipeline,
    species: Vec<SpeciesMesh>,
    floor: Mesh,
    rock: Mesh,
    rock_instances: wgpu::Buffer,
    rock_count: u32,
    static_instance: wgpu::Buffer,
    fish_instances: wgpu::Buffer,
    lines: wgpu::Buffer,
    draws: Vec<(usize, u32, u32)>,
    line_count: u32,
}

impl std::fmt::Debug for Renderer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Renderer")
            .field("species", &self.species.len())
            .finish_non_exhaustive()
    }
}

fn mesh<V: Pod>(device: &wgpu::Device, vertices: &[V], indices: &[u32]) -> Mesh {
    Mesh {
        vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("vertices"),
            contents: bytemuck::cast_slice(vertices),
            usage: wgpu::BufferUsages::VERTEX,
        }),
        indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("indices"),
            contents: bytemuck::cast_slice(indices),
            usage: wgpu::BufferUsages::INDEX,
        }),
        count: u32::try_from(indices.len()).unwrap_or(u32::MAX),
    }
}

fn buffer(
    device: &wgpu::Device,
    label: &str,
    size: u64,
    usage: wgpu::BufferUsages,
) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: size.max(256),
        usage: usage | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// Uploads `data`, growing `buf` when it is too small.
fn upload(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    buf: &mut wgpu::Buffer,
    data: &[u8],
    usage: wgpu::BufferUsages,
) -> bool {
    let grew = buf.size() < data.len() as u64;
    if grew {
        *buf = buffer(
            device,
            "grown",
            (data.len() as u64).next_power_of_two(),
            usage,
        );
    }
    queue.write_buffer(buf, 0, data);
    grew
}

const INSTANCE_ATTRS: [wgpu::VertexAttribute; 6] = wgpu::vertex_attr_array![
    5 => Float32x4, 6 => Float32x4, 7 => Float32x4, 8 => Float32x4, 9 => Float32x4, 10 => Float32x4
];
const FISH_ATTRS: [wgpu::VertexAttribute; 5] = wgpu::vertex_attr_array![
    0 => Float32x3, 1 => Float32x3, 2 => Float32x3, 3 => Uint32x4, 4 => Float32x4
];
const STATIC_ATTRS: [wgpu::VertexAttribute; 3] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x3];
const LINE_ATTRS: [wgpu::VertexAttribute; 2] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];

fn instance_layout() -> wgpu::VertexBufferLayout<'static> {
    wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<Instance>() as u64,
        step_mode: wgpu::VertexStepMode::Instance,
        attributes: &INSTANCE_ATTRS,
    }
}

struct PipelineSpec<'a> {
    entry: &'a str,
    fragment: &'a str,
    buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    topology: wgpu::PrimitiveTopology,
}

fn pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layout: &wgpu::PipelineLayout,
    format: wgpu::TextureFormat,
    spec: &PipelineSpec<'_>,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(spec.entry),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(spec.entry),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            buffers: spec.buffers,
        },
        primitive: wgpu::PrimitiveState {
            topology: spec.topology,
            // Fins are single sheets: draw both faces.
            cull_mode: None,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: Frame::DEPTH,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: wgpu::StencilState::default(),
            bias: wgpu::DepthBiasState::default(),
        }),
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(spec.fragment),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// The bind group layout and the three pipelines, built once per renderer.
struct Pipelines {
    layout: wgpu::BindGroupLayout,
    fish: wgpu::RenderPipeline,
    statics: wgpu::RenderPipeline,
    lines: wgpu::RenderPipeline,
}

impl Pipelines {
    fn new(device: &wgpu::Device, format: wgpu::TextureFormat, joints: &Joints) -> Self {
        let source = format!(
            "{}\n{}",
            joints.shader_prelude(),
            include_str!("shader.wgsl")
        );
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("shoal shader"),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::VERTEX,
                    ty: joints.layout_entry(),
                    count: None,
                },
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("shoal"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let fish_layout = wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<FishVertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &FISH_ATTRS,
        };
        let static_layout = wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<StaticVertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &STATIC_ATTRS,
        };
        let line_layout = wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<LineVertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &LINE_ATTRS,
        };
        let tri = wgpu::PrimitiveTopology::TriangleList;
        let fish_pipeline = pipeline(
            device,
            &module,
            &pipeline_layout,
            format,
            &PipelineSpec {
                entry: "vs_fish",
                fragment: "fs_lit",
                buffers: &[Some(fish_layout), Some(instance_layout())],
                topology: tri,
            },
        );
        let static_pipeline = pipeline(
            device,
            &module,
            &pipeline_layout,
            format,
            &PipelineSpec {
                entry: "vs_static",
                fragment: "fs_lit",
                buffers: &[Some(static_layout), Some(instance_layout())],
                topology: tri,
            },
        );
        let line_pipeline = pipeline(
            device,
            &module,
            &pipeline_layout,
            format,
            &PipelineSpec {
                entry: "vs_line",
                fragment: "fs_line",
                buffers: &[Some(line_layout)],
                topology: wgpu::PrimitiveTopology::LineList,
            },
        );
        Self {
            layout,
            fish: fish_pipeline,
            statics: static_pipeline,
            lines: line_pipeline,
        }
    }
}

fn orientation(pos: Vec3, vel: Vec3, up: Vec3, length: f32) -> Mat4 {
    // The model's nose points at −x: map −x to the heading, +y to the banked up.
    let axes = shoal_runtime::body::locomotion::body_axes(vel, up);
    let (x, y, z) = (axes.x_axis, axes.y_axis, axes.z_axis);
    // Centre the unit-length body on the fish's position.
    Mat4::from_cols(
        (x * length).extend(0.0),
        (y * length).extend(0.0),
        (z * length).extend(0.0),
        (pos - x * length * 0.5).extend(1.0),
    )
}

impl Renderer {
    /// Builds pipelines and uploads the tank and every species' model for `world`, on
    /// the paths an adapter with `caps` supports.
    ///
    /// # Errors
    /// A species model that cannot be loaded, or the device refused a pipeline or buffer.
    pub fn new(
        device: &wgpu::Device,
        caps: &Caps,
        format: wgpu::TextureFormat,
        world: &World,
    ) -> Result<Self, RenderError> {
        let mut species = Vec::new();
        for s in world.species() {
            let model = FishModel::for_species(s)?;
            species.push((model, s.file.look.shape.flukes));
        }
        caps.checked(device, "build the renderer", || {
            Self::build(device, caps, format, world, species)
        })
    }

    fn build(
        device: &wgpu::Device,
        caps: &Caps,
        format: wgpu::TextureFormat,
        world: &World,
        models: Vec<(FishModel, bool)>,
    ) -> Self {
        let joints = Joints::new(device, caps.vertex_storage, 1);
        let Pipelines {
            layout,
            fish: fish_pipeline,
            statics: static_pipeline,
            lines: line_pipeline,
        } = Pipelines::new(device, format, &joints);
        let globals = buffer(
            device,
            "globals",
            std::mem::size_of::<Globals>() as u64,
            wgpu::BufferUsages::UNIFORM,
        );
        let bind = Self::bind_group(device, &layout, &globals, &joints);
        let species = models
            .into_iter()
            .map(|(model, vertical)| SpeciesMesh {
                mesh: mesh(device, &model.vertices, &model.indices),
                model,
                vertical,
            })
            .collect();
        let (fv, fi) = meshes::floor(&world.tank);
        let (rv, ri) = meshes::sphere();
        let rocks: Vec<Instance> = world
            .tank
            .rocks
            .iter()
            .map(|r| Instance {
                model: (Mat4::from_translation(r.center) * Mat4::from_scale(Vec3::splat(r.radius)))
                    .to_cols_array_2d(),
                tint: [0.0; 4],
                params: [0.0; 4],
            })
            .collect();
        let identity = [Instance {
            model: Mat4::IDENTITY.to_cols_array_2d(),
            tint: [0.0; 4],
            params: [0.0; 4],
        }];
        let init = |label, contents: &[u8]| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage: wgpu::BufferUsages::VERTEX,
            })
        };
        let rock_instances = if rocks.is_empty() {
            init("rocks", bytemuck::cast_slice(&identity))
        } else {
            init("rocks", bytemuck::cast_slice(&rocks))
        };
        Self {
            caps: caps.clone(),
            globals,
            joints,
            bind,
            layout,
            fish_pipeline,
            static_pipeline,
            line_pipeline,
            species,
            floor: mesh(device, &fv, &fi),
            rock: mesh(device, &rv, &ri),
            rock_count: u32::try_from(rocks.len()).unwrap_or(0),
            rock_instances,
            static_instance: init("identity", bytemuck::cast_slice(&identity)),
            fish_instances: buffer(device, "fish", 1 << 16, wgpu::BufferUsages::VERTEX),
            lines: buffer(device, "lines", 1 << 12, wgpu::BufferUsages::VERTEX),
            draws: Vec::new(),
            line_count: 0,
        }
    }

    fn bind_group(
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        globals: &wgpu::Buffer,
        joints: &Joints,
    ) -> wgpu::BindGroup {
        let view;
        let joints = match joints {
            Joints::Storage(buffer) => buffer.as_entire_binding(),
            Joints::Texture(texture) => {
                view = texture.create_view(&wgpu::TextureViewDescriptor::default());
                wgpu::BindingResource::TextureView(&view)
            }
        };
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: globals.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: joints,
                },
            ],
        })
    }

    /// Uploads this frame's fish, joints, lines and camera.
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        world: &World,
        camera: &Camera,
        aspect: f32,
        overlays: &Overlays,
    ) {
        let mut instances = Vec::new();
        let mut chain = Vec::new();
        let mut angles = [0.0_f32; MAX_JOINTS];
        self.draws.clear();
        for (s, sm) in self.species.iter().enumerate() {
            let first = u32::try_from(instances.len()).unwrap_or(u32::MAX);
            let n = sm.model.joint_x.len().min(MAX_JOINTS);
            let states = &world.plan(s).species.file.states;
            for i in world.members(s) {
                world.joint_angles(i, &mut angles[..n]);
                let mut joints = sm.model.chain(&angles[..n]);
                joints.resize(MAX_JOINTS, [0.0; 4]);
                chain.extend(joints);
                let tint = states
                    .get_index(world.fish.state(i))
                    .and_then(|(_, st)| st.color)
                    .filter(|_| overlays.state_colors)
                    .map_or([0.0; 4], |c| {
                        let [r, g, b] = c.to_linear();
                        [r, g, b, 0.55]
                    });
                // Each at its own length: an individual may draw its radius.
                let length = 2.0 * world.individual_species(i).file.body.radius;
                instances.push(Instance {
                    model: orientation(
                        world.fish.pos(i),
                        world.fish.vel(i),
                        world.fish.get(i).up,
                        length,
                    )
                    .to_cols_array_2d(),
                    tint,
                    params: [if sm.vertical { 1.0 } else { 0.0 }, 0.0, 0.0, 0.0],
                });
            }
            let count = u32::try_from(instances.len()).unwrap_or(u32::MAX) - first;
            self.draws.push((s, first, count));
        }
        upload(
            device,
            queue,
            &mut self.fish_instances,
            bytemuck::cast_slice(&instances),
            wgpu::BufferUsages::VERTEX,
        );
        if self.joints.upload(device, queue, &chain) {
            self.bind = Self::bind_group(device, &self.layout, &self.globals, &self.joints);
        }
        let lines = Self::lines(world, overlays);
        self.line_count = u32::try_from(lines.len()).unwrap_or(0);
        upload(
            device,
            queue,
            &mut self.lines,
            bytemuck::cast_slice(&lines),
            wgpu::BufferUsages::VERTEX,
        );
        let globals = Globals {
            view_proj: camera.view_proj(aspect).to_cols_array_2d(),
            camera: camera.eye.extend(1.0).to_array(),
            light: [0.35, 1.0, 0.25, 0.0],
            fog: [WATER[0], WATER[1], WATER[2], 0.03],
            flags: [if overlays.flat { 1.0 } else { 0.0 }, 0.0, 0.0, 0.0],
        };
        queue.write_buffer(&self.globals, 0, bytemuck::bytes_of(&globals));
    }

    fn lines(world: &World, overlays: &Overlays) -> Vec<LineVertex> {
        let mut out = if overlays.box_edges {
            meshes::box_edges(&world.tank)
        } else {
            Vec::new()
        };
        let mut line = |a: Vec3, b: Vec3, color: [f32; 3]| {
            out.push(LineVertex {
                position: a.to_array(),
                color,
            });
            out.push(LineVertex {
                position: b.to_array(),
                color,
            });
        };
        if overlays.velocities {
            for i in 0..world.fish_count() {
                if world.fish.alive(i) {
                    let p = world.fish.pos(i);
                    line(p, p + world.fish.vel(i) * 0.5, [0.9, 0.8, 0.1]);
                }
            }
        }
        if let Some(i) = overlays.perception_of.filter(|&i| i < world.fish_count()) {
            let p = world.fish.pos(i);
            let plan = world.plan(world.fish.species(i));
            let perception = &plan.species.file.perception;
            let heading = world.fish.vel(i).normalize_or(Vec3::X);
            let side = heading.any_orthonormal_vector();
            let half = (perception.fov.min(359.0) / 2.0).to_radians();
            let mut rim = Vec::new();
            for k in 0..24 {
                let around = glam::Quat::from_axis_angle(
                    heading,
                    std::f32::consts::TAU * f32::from(u8::try_from(k).unwrap_or(0)) / 24.0,
                );
                let dir = around * (glam::Quat::from_axis_angle(side, half) * heading);
                rim.push(p + dir * perception.range);
            }
            for k in 0..rim.len() {
                line(p, rim[k], [0.3, 0.9, 0.5]);
                line(rim[k], rim[(k + 1) % rim.len()], [0.3, 0.9, 0.5]);
            }
        }
        out
    }

    /// Records the draw calls into a pass whose targets match [`Frame`]'s formats.
    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_bind_group(0, &self.bind, &[]);
        pass.set_pipeline(&self.static_pipeline);
        pass.set_vertex_buffer(0, self.floor.vertices.slice(..));
        pass.set_vertex_buffer(1, self.static_instance.slice(..));
        pass.set_index_buffer(self.floor.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..self.floor.count, 0, 0..1);
        if self.rock_count > 0 {
            pass.set_vertex_buffer(0, self.rock.vertices.slice(..));
            pass.set_vertex_buffer(1, self.rock_instances.slice(..));
            pass.set_index_buffer(self.rock.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..self.rock.count, 0, 0..self.rock_count);
        }
        pass.set_pipeline(&self.fish_pipeline);
        pass.set_vertex_buffer(1, self.fish_instances.slice(..));
        for &(s, first, count) in &self.draws {
            if count == 0 {
                continue;
            }
            let m = &self.species[s].mesh;
            pass.set_vertex_buffer(0, m.vertices.slice(..));
            pass.set_index_buffer(m.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..m.count, 0, first..first + count);
        }
        if self.line_count > 0 {
            pass.set_pipeline(&self.line_pipeline);
            pass.set_vertex_buffer(0, self.lines.slice(..));
            pass.draw(0..self.line_count, 0..1);
        }
    }

    /// Prepares and draws `world` into `frame`, then submits.
    ///
    /// # Errors
    /// The device rejected the frame's work.
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        frame: &Frame,
        world: &World,
        camera: &Camera,
        overlays: &Overlays,
    ) -> Result<(), RenderError> {
        let caps = self.caps.clone();
        caps.checked(device, "draw the frame", || {
            self.draw(device, queue, frame, world, camera, overlays);
        })
    }

    fn draw(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        frame: &Frame,
        world: &World,
        camera: &Camera,
        overlays: &Overlays,
    ) {
        #[expect(clippy::cast_precision_loss, reason = "image sizes")]
        let aspect = frame.width as f32 / frame.height as f32;
        self.prepare(device, queue, world, camera, aspect, overlays);
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("frame"),
        });
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("scene"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &frame.color_view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: f64::from(WATER[0]),
                            g: f64::from(WATER[1]),
                            b: f64::from(WATER[2]),
                            a: 1.0,
                        }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &frame.depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            self.paint(&mut pass);
        }
        frame.update_gamma(&mut encoder);
        queue.submit([encoder.finish()]);
    }
}
