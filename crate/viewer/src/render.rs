//! The 3D view, drawn inside egui's render pass through a paint callback (eframe's
//! `custom3d_wgpu` pattern): a sky and ground grid, then the scene's meshes with depth testing
//! (their materials: `materials.rs`; a scene going up: `upload.rs`).

use bytemuck::{Pod, Zeroable};
use eframe::egui_wgpu::{self, CallbackResources, CallbackTrait, RenderState, ScreenDescriptor};
use glam::{Mat4, Vec3};

use crate::geometry::{Chunk, GpuMesh};
use crate::materials::{Draw, GpuMaterials, MaterialShared};
use crate::prebuilt;

/// Depth buffer bits requested from eframe (Depth32Float).
pub const DEPTH_BITS: u8 = 32;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Per-frame values shared by both shaders (layout matches `Globals` in `shaders/common.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct Globals {
    view_proj: [[f32; 4]; 4],
    inv_view_proj: [[f32; 4]; 4],
    eye: [f32; 4],
    light: [f32; 4],
    field: [f32; 4],
    grid: [f32; 4],
}

/// What the view shows this frame.
#[derive(Clone, Copy, Debug)]
pub struct View {
    /// Camera position, world m.
    pub eye: Vec3,
    /// Camera orientation (body → world).
    pub orientation: glam::Quat,
    /// Vertical field of view, rad.
    pub fov_y: f32,
    /// Width / height.
    pub aspect: f32,
    /// Scene size, m (sets clip planes, fog and grid).
    pub scene_size: f32,
    /// Height of the ground grid, m.
    pub floor: f32,
    /// Viscosity field near and far distances in world m, and tint strength (0: off).
    pub field: [f32; 3],
}

/// How many views one frame draws at most: four cameras and the overview, and one to spare.
pub const MAX_VIEWS: usize = 6;

impl View {
    /// World → clip space for this view (the overlays project through it too).
    #[must_use]
    pub fn view_proj(&self) -> Mat4 {
        let size = self.scene_size.max(1e-4);
        let near = (size * 2e-4).max(1e-5);
        let far = size * 50.0;
        let proj = Mat4::perspective_rh(self.fov_y, self.aspect.max(1e-3), near, far);
        let view = Mat4::from_rotation_translation(self.orientation, self.eye).inverse();
        proj * view
    }

    /// Whether the eye is below the ground grid: the grid then hides the scene above it, so the
    /// background is drawn first, with the grid's depth.
    #[must_use]
    pub fn below_floor(&self) -> bool {
        self.eye.y < self.floor
    }

    fn globals(&self, srgb_target: bool) -> Globals {
        let size = self.scene_size.max(1e-4);
        let vp = self.view_proj();
        let spacing = 10f32.powf((size / 20.0).log10().round()); // 1 m grid at the reference size
        Globals {
            view_proj: vp.to_cols_array_2d(),
            inv_view_proj: vp.inverse().to_cols_array_2d(),
            eye: [self.eye.x, self.eye.y, self.eye.z, if srgb_target { 0.0 } else { 1.0 }],
            light: [0.45, 0.8, 0.35, 0.35],
            field: [self.field[0], self.field[1], self.field[2], size * 8.0],
            grid: [self.floor, spacing, size * 6.0, 0.0],
        }
    }
}

/// GPU resources, kept in egui's callback resources.
pub struct Gpu {
    /// The sky and grid where no opaque mesh is (drawn after them, the covered pixels are not
    /// shaded: the sky was ~15 % of a software GPU's frame, and this saves about half of it).
    sky_behind: wgpu::RenderPipeline,
    /// The sky and grid first, with the grid's depth: for a camera below the floor. Made when a
    /// view first needs it.
    sky_first: Option<wgpu::RenderPipeline>,
    sky_layout: wgpu::PipelineLayout,
    sky_modules: prebuilt::Modules,
    /// Mesh pipelines by ([`Draw`], double-sided): back faces culled unless double-sided; blended
    /// ones without depth writes. Made when a scene first needs one (each costs a shader compile
    /// before the first frame).
    mesh: [[Option<wgpu::RenderPipeline>; 2]; 3],
    mesh_layout: wgpu::PipelineLayout,
    scene_modules: prebuilt::Modules,
    target: wgpu::TextureFormat,
    /// One uniform buffer per view slot: each view's callback writes its own in `prepare`, so
    /// side-by-side views do not overwrite each other before the pass draws them.
    slots: Vec<(wgpu::Buffer, wgpu::BindGroup)>,
    materials: MaterialShared,
    /// The shown scene: its geometry, its meshes, their materials.
    shown: Option<Shown>,
    /// What the shown scene's buffers and textures take on the GPU.
    bytes: u64,
    srgb_target: bool,
}

/// Creates the pipelines. Returns `None` when eframe has no wgpu render state.
pub fn init(rs: &RenderState) -> Option<()> {
    let device = &rs.device;
    let globals_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("globals"),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer { ty: wgpu::BufferBindingType::Uniform, has_dynamic_offset: false, min_binding_size: None },
            count: None,
        }],
    });
    let materials = MaterialShared::new(device, &rs.queue);
    let slots = (0..MAX_VIEWS)
        .map(|_| {
            let globals = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("globals"),
                size: std::mem::size_of::<Globals>() as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("globals"),
                layout: &globals_layout,
                entries: &[wgpu::BindGroupEntry { binding: 0, resource: globals.as_entire_binding() }],
            });
            (globals, group)
        })
        .collect();
    let target = rs.target_format;
    let gl = rs.adapter.get_info().backend == wgpu::Backend::Gl;
    let sky_modules = prebuilt::SKY.modules(device, gl);
    let scene_modules = prebuilt::SCENE.modules(device, gl);
    let sky_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("sky"),
        bind_group_layouts: &[Some(&globals_layout)],
        immediate_size: 0,
    });
    let mesh_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("mesh"),
        bind_group_layouts: &[Some(&globals_layout), Some(&materials.maps_layout), Some(&materials.uniform_layout)],
        immediate_size: 0,
    });
    let sky_behind = sky_pipeline(device, &sky_layout, &sky_modules, target, false);
    let gpu = Gpu {
        sky_behind,
        sky_first: None,
        sky_layout,
        sky_modules,
        mesh: Default::default(),
        mesh_layout,
        scene_modules,
        target,
        slots,
        materials,
        shown: None,
        bytes: 0,
        srgb_target: target.is_srgb(),
    };
    rs.renderer.write().callback_resources.insert(gpu);
    Some(())
}

/// The background's pipeline: `first`, before the meshes with the grid's depth (`fs_main`); else
/// after the opaque meshes where the depth is still the cleared far plane (`fs_behind`).
fn sky_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    modules: &prebuilt::Modules,
    target: wgpu::TextureFormat,
    first: bool,
) -> wgpu::RenderPipeline {
    let color = [Some(wgpu::ColorTargetState { format: target, blend: None, write_mask: wgpu::ColorWrites::ALL })];
    let (vertex, fragment) = (modules.get("vs_main"), if first { "fs_main" } else { "fs_behind" });
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(if first { "sky first" } else { "sky behind" }),
        layout: Some(layout),
        vertex: wgpu::VertexState { module: vertex, entry_point: Some("vs_main"), compilation_options: Default::default(), buffers: &[] },
        fragment: Some(wgpu::FragmentState {
            module: modules.get(fragment),
            entry_point: Some(fragment),
            compilation_options: Default::default(),
            targets: &color,
        }),
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: depth_state(first, if first { wgpu::CompareFunction::Always } else { wgpu::CompareFunction::LessEqual }),
        multisample: wgpu::MultisampleState::default(),
        multiview_mask: None,
        cache: None,
    })
}

fn depth_state(write: bool, compare: wgpu::CompareFunction) -> Option<wgpu::DepthStencilState> {
    Some(wgpu::DepthStencilState {
        format: DEPTH_FORMAT,
        depth_write_enabled: Some(write),
        depth_compare: Some(compare),
        stencil: wgpu::StencilState::default(),
        bias: wgpu::DepthBiasState::default(),
    })
}

fn mesh_pipeline(device: &wgpu::Device, gpu: &Gpu, draw: Draw, double_sided: bool) -> wgpu::RenderPipeline {
    let blend = draw == Draw::Blended;
    let targets = [Some(wgpu::ColorTargetState {
        format: gpu.target,
        blend: blend.then_some(wgpu::BlendState::ALPHA_BLENDING),
        write_mask: wgpu::ColorWrites::ALL,
    })];
    let vertex_layout = wgpu::VertexBufferLayout {
        array_stride: 32,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2],
    };
    let fragment = if draw == Draw::Opaque { "fs_opaque" } else { "fs_main" };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("mesh"),
        layout: Some(&gpu.mesh_layout),
        vertex: wgpu::VertexState {
            module: gpu.scene_modules.get("vs_main"),
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[Some(vertex_layout)],
        },
        fragment: Some(wgpu::FragmentState {
            module: gpu.scene_modules.get(fragment),
            entry_point: Some(fragment),
            compilation_options: Default::default(),
            targets: &targets,
        }),
        primitive: wgpu::PrimitiveState { cull_mode: (!double_sided).then_some(wgpu::Face::Back), ..Default::default() },
        depth_stencil: depth_state(!blend, wgpu::CompareFunction::Less),
        multisample: wgpu::MultisampleState::default(),
        multiview_mask: None,
        cache: None,
    })
}

/// A scene on the GPU.
struct Shown {
    chunks: Vec<Chunk>,
    meshes: Vec<GpuMesh>,
    materials: GpuMaterials,
}

impl Gpu {
    /// The scene to draw from now on (the one before is freed), with the pipelines it needs.
    pub(crate) fn show(
        &mut self,
        device: &wgpu::Device,
        chunks: Vec<Chunk>,
        meshes: Vec<GpuMesh>,
        materials: GpuMaterials,
        geometry_bytes: u64,
    ) {
        for m in &meshes {
            let (a, d) = (m.draw() as usize, usize::from(m.material.double_sided));
            if self.mesh[a][d].is_none() {
                self.mesh[a][d] = Some(mesh_pipeline(device, self, m.draw(), m.material.double_sided));
            }
        }
        self.bytes = materials.bytes + geometry_bytes;
        self.shown = Some(Shown { chunks, meshes, materials });
    }

    /// What every scene's materials share.
    pub(crate) fn materials(&self) -> &MaterialShared {
        &self.materials
    }
}

/// Bytes of buffers and textures the shown scene holds on the GPU.
#[must_use]
pub fn gpu_bytes(rs: &RenderState) -> u64 {
    rs.renderer.read().callback_resources.get::<Gpu>().map_or(0, |g| g.bytes)
}

/// The paint callback for one frame of the 3D view.
pub struct ViewCallback {
    /// What to show.
    pub view: View,
    /// Which uniform slot it uses (0..[`MAX_VIEWS`]), unique among the frame's views.
    pub slot: usize,
}

impl CallbackTrait for ViewCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &ScreenDescriptor,
        _encoder: &mut wgpu::CommandEncoder,
        resources: &mut CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(gpu) = resources.get_mut::<Gpu>() else { return Vec::new() };
        if let Some((buffer, _)) = gpu.slots.get(self.slot) {
            queue.write_buffer(buffer, 0, bytemuck::bytes_of(&self.view.globals(gpu.srgb_target)));
        }
        if self.view.below_floor() && gpu.sky_first.is_none() {
            gpu.sky_first = Some(sky_pipeline(device, &gpu.sky_layout, &gpu.sky_modules, gpu.target, true));
        }
        Vec::new()
    }

    fn paint(&self, _info: egui::PaintCallbackInfo, pass: &mut wgpu::RenderPass<'static>, resources: &CallbackResources) {
        let Some(gpu) = resources.get::<Gpu>() else { return };
        let Some((_, group)) = gpu.slots.get(self.slot) else { return };
        pass.set_bind_group(0, group, &[]);
        let sky_first = gpu.sky_first.as_ref().filter(|_| self.view.below_floor());
        if let Some(sky) = sky_first {
            pass.set_pipeline(sky);
            pass.draw(0..3, 0..1);
        }
        // Opaque and masked meshes near to far (each mesh as a whole: what is hidden is mostly
        // not shaded), the sky where none is, then blended ones far to near: one sort, blended
        // last and by negated distance.
        let shown = gpu.shown.as_ref();
        let mut order: Vec<(bool, f32, &GpuMesh)> = shown
            .map_or(&[][..], |s| &s.meshes[..])
            .iter()
            .map(|m| {
                let (blended, d) = (m.draw() == Draw::Blended, m.centre.distance_squared(self.view.eye));
                (blended, if blended { -d } else { d }, m)
            })
            .collect();
        order.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
        let solid = order.partition_point(|(blended, ..)| !blended);
        if let Some(shown) = shown {
            draw_meshes(pass, gpu, shown, &order[..solid]);
        }
        if sky_first.is_none() {
            pass.set_pipeline(&gpu.sky_behind);
            pass.draw(0..3, 0..1);
        }
        if let Some(shown) = shown {
            draw_meshes(pass, gpu, shown, &order[solid..]);
        }
    }
}

/// What the pass has bound for the meshes so far: a draw sets only what differs (each set is a
/// few GL calls on WebGL2, and consecutive meshes mostly share a pipeline, chunk and maps).
#[derive(Default)]
struct Bound {
    pipeline: Option<(usize, usize)>,
    chunk: Option<usize>,
    maps: Option<usize>,
    uniform: Option<u32>,
}

/// Draws `meshes` in order, from a fresh [`Bound`] (the sky's pipeline may have come between).
fn draw_meshes(pass: &mut wgpu::RenderPass<'static>, gpu: &Gpu, shown: &Shown, meshes: &[(bool, f32, &GpuMesh)]) {
    let mut bound = Bound::default();
    for (_, _, m) in meshes {
        draw_mesh(pass, gpu, shown, &mut bound, m);
    }
}

fn draw_mesh(pass: &mut wgpu::RenderPass<'static>, gpu: &Gpu, shown: &Shown, bound: &mut Bound, m: &GpuMesh) {
    let key = (m.draw() as usize, usize::from(m.material.double_sided));
    let Some(pipeline) = &gpu.mesh[key.0][key.1] else { return };
    let (Some(chunk), Some(maps)) = (shown.chunks.get(m.chunk), shown.materials.maps.get(m.material.maps)) else { return };
    if bound.pipeline != Some(key) {
        pass.set_pipeline(pipeline);
        bound.pipeline = Some(key);
    }
    // The maps first: wgpu sets again every group after the one set (`shaders/scene.wgsl`).
    if bound.maps != Some(m.material.maps) {
        pass.set_bind_group(1, maps, &[]);
        bound.maps = Some(m.material.maps);
    }
    if bound.uniform != Some(m.material.offset) {
        pass.set_bind_group(2, &shown.materials.uniforms, &[m.material.offset]);
        bound.uniform = Some(m.material.offset);
    }
    if bound.chunk != Some(m.chunk) {
        pass.set_vertex_buffer(0, chunk.vertices.slice(..));
        pass.set_index_buffer(chunk.indices.slice(..), chunk.index_format);
        bound.chunk = Some(m.chunk);
    }
    pass.draw_indexed(m.first_index..m.first_index + m.index_count, 0, 0..1);
}

/// The egui shape that paints the view into `rect` with uniform slot `slot`.
pub fn paint_callback(rect: egui::Rect, view: View, slot: usize) -> egui::Shape {
    egui::Shape::Callback(egui_wgpu::Callback::new_paint_callback(rect, ViewCallback { view, slot: slot.min(MAX_VIEWS - 1) }))
}
