//! A scene's meshes and glTF materials on the GPU: vertex and index buffers, each material's
//! uniform (layout of `Material` in `shaders/scene.wgsl`) and its five maps, each with its glTF sampler. Colour maps (base,
//! emissive) are uploaded as sRGB textures so sampling decodes them; data maps (metallic-roughness,
//! normal, occlusion) as linear ones. An image used both ways is uploaded twice.

use std::collections::HashMap;

use glam::Vec3;
use physcam_scene::{AlphaMode, Material, Sampler, Scene, TextureRef, Wrap};
use wgpu::util::DeviceExt as _;

/// One mesh ready to draw.
pub struct GpuMesh {
    pub vertices: wgpu::Buffer,
    pub indices: wgpu::Buffer,
    pub index_count: u32,
    pub material: wgpu::BindGroup,
    /// Its pipeline and its place in the frame's order.
    pub draw: Draw,
    /// Both faces drawn (no culling).
    pub double_sided: bool,
    /// Centre of the mesh's bounds (world m), for ordering the meshes by distance.
    pub centre: Vec3,
}

/// How a mesh's material draws (glTF `alphaMode`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Draw {
    /// With depth writes and a shader without `discard` (depth tested before shading).
    Opaque = 0,
    /// With depth writes, discarded below the alpha cutoff.
    Masked = 1,
    /// Blended after the opaque meshes and the sky, far to near, without depth writes.
    Blended = 2,
}

impl Draw {
    fn of(alpha: AlphaMode) -> Self {
        match alpha {
            AlphaMode::Opaque => Self::Opaque,
            AlphaMode::Mask(_) => Self::Masked,
            AlphaMode::Blend => Self::Blended,
        }
    }
}

/// What every material bind group shares.
pub struct MaterialShared {
    pub layout: wgpu::BindGroupLayout,
    /// 1×1 white, bound where a map is absent (the shader ignores it then).
    white: wgpu::TextureView,
}

impl MaterialShared {
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Self {
        let texture = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: true },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("material"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                texture(1),
                texture(2),
                texture(3),
                texture(4),
                texture(5),
                sampler(6),
                sampler(7),
                sampler(8),
                sampler(9),
                sampler(10),
            ],
        });
        let white = texture_view(device, queue, 1, 1, 1, &[255; 4], false);
        Self { layout, white }
    }
}

fn sampler(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
        count: None,
    }
}

/// The wgpu sampler for a glTF one.
fn gpu_sampler(device: &wgpu::Device, s: Sampler) -> wgpu::Sampler {
    let wrap = |w| match w {
        Wrap::Repeat => wgpu::AddressMode::Repeat,
        Wrap::Clamp => wgpu::AddressMode::ClampToEdge,
        Wrap::Mirror => wgpu::AddressMode::MirrorRepeat,
    };
    let filter = |linear| if linear { wgpu::FilterMode::Linear } else { wgpu::FilterMode::Nearest };
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("material map"),
        address_mode_u: wrap(s.wrap_u),
        address_mode_v: wrap(s.wrap_v),
        mag_filter: filter(s.mag_linear),
        min_filter: filter(s.min_linear),
        mipmap_filter: if s.mipmaps == Some(true) { wgpu::MipmapFilterMode::Linear } else { wgpu::MipmapFilterMode::Nearest },
        // Without mipmaps: the base level only.
        lod_max_clamp: if s.mipmaps.is_some() { 32.0 } else { 0.0 },
        ..Default::default()
    })
}

/// A texture with `levels` mip levels whose data `rgba` holds all levels, largest first.
fn texture_view(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    width: u32,
    height: u32,
    levels: u32,
    rgba: &[u8],
    srgb: bool,
) -> wgpu::TextureView {
    let tex = device.create_texture_with_data(
        queue,
        &wgpu::TextureDescriptor {
            label: Some(if srgb { "colour map" } else { "data map" }),
            size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
            mip_level_count: levels,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: if srgb { wgpu::TextureFormat::Rgba8UnormSrgb } else { wgpu::TextureFormat::Rgba8Unorm },
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        },
        wgpu::util::TextureDataOrder::LayerMajor,
        rgba,
    );
    tex.create_view(&wgpu::TextureViewDescriptor::default())
}

/// The material's uniform: 16 vec4s (see `Material` in `shaders/scene.wgsl`).
fn uniform(m: &Material, bound: [bool; 5]) -> [f32; 64] {
    let mut u = [0f32; 64];
    let on = |b: bool| if b { 1.0 } else { 0.0 };
    let (mode, cutoff) = match m.alpha {
        AlphaMode::Opaque => (0.0, 0.0),
        AlphaMode::Mask(c) => (1.0, c),
        AlphaMode::Blend => (2.0, 0.0),
    };
    u[0..4].copy_from_slice(&m.base_color);
    u[4..7].copy_from_slice(&m.emissive);
    u[8..12].copy_from_slice(&[m.metallic, m.roughness, m.normal_scale, m.occlusion_strength]);
    u[12..16].copy_from_slice(&[mode, cutoff, on(m.double_sided), 0.0]);
    u[16..20].copy_from_slice(&[on(bound[0]), on(bound[1]), on(bound[2]), on(bound[3])]);
    u[20] = on(bound[4]);
    let maps = [m.base_color_texture, m.metallic_roughness_texture, m.normal_texture, m.occlusion_texture, m.emissive_texture];
    for (i, t) in maps.iter().enumerate() {
        let rows = t.map_or(TextureRef::IDENTITY, |t| t.transform);
        u[24 + 8 * i..27 + 8 * i].copy_from_slice(&rows[0]);
        u[28 + 8 * i..31 + 8 * i].copy_from_slice(&rows[1]);
    }
    u
}

/// A scene's materials on the GPU (bind group, how it draws, double-sided), by material index,
/// and what its textures take.
pub struct GpuMaterials {
    groups: HashMap<usize, (wgpu::BindGroup, Draw, bool)>,
    pub texture_bytes: u64,
}

/// Uploads the materials `scene`'s meshes use, and their textures. Textures larger than the device
/// allows are left out (warnings say so).
pub fn upload_materials(device: &wgpu::Device, queue: &wgpu::Queue, shared: &MaterialShared, scene: &Scene) -> (GpuMaterials, Vec<String>) {
    let mut warnings = Vec::new();
    let mut texture_bytes = 0u64;
    let max_side = device.limits().max_texture_dimension_2d;
    // (texture index, sRGB) → view, made the first time a material needs it.
    let mut views: HashMap<(usize, bool), Option<wgpu::TextureView>> = HashMap::new();
    let mut view = |t: Option<TextureRef>, srgb: bool| -> Option<wgpu::TextureView> {
        let t = t?;
        views
            .entry((t.texture, srgb))
            .or_insert_with(|| {
                let image = scene.textures.get(t.texture)?;
                if image.width == 0 || image.height == 0 || image.width > max_side || image.height > max_side {
                    warnings.push(format!(
                        "texture {} ({}×{}) exceeds this device's limit of {max_side}; drawn without it",
                        t.texture, image.width, image.height
                    ));
                    return None;
                }
                let (levels, chain) = image.mip_chain();
                texture_bytes += chain.len() as u64;
                Some(texture_view(device, queue, image.width, image.height, levels, &chain, srgb))
            })
            .clone()
    };
    let mut samplers: HashMap<Sampler, wgpu::Sampler> = HashMap::new();
    let mut materials: HashMap<usize, (wgpu::BindGroup, Draw, bool)> = HashMap::new();
    for m in &scene.meshes {
        materials.entry(m.material).or_insert_with(|| {
            let material = scene.materials.get(m.material).cloned().unwrap_or_default();
            let refs = [
                (material.base_color_texture, true),
                (material.metallic_roughness_texture, false),
                (material.normal_texture, false),
                (material.occlusion_texture, false),
                (material.emissive_texture, true),
            ];
            let maps = refs.map(|(t, srgb)| view(t, srgb));
            let map_samplers: Vec<wgpu::Sampler> = refs
                .iter()
                .map(|(t, _)| {
                    let s = t.map_or_else(Sampler::default, |t| t.sampler);
                    samplers.entry(s).or_insert_with(|| gpu_sampler(device, s)).clone()
                })
                .collect();
            let data = uniform(&material, maps.each_ref().map(Option::is_some));
            let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("material"),
                contents: bytemuck::cast_slice(&data),
                usage: wgpu::BufferUsages::UNIFORM,
            });
            let maps = maps.map(|v| v.unwrap_or_else(|| shared.white.clone()));
            let mut entries = vec![wgpu::BindGroupEntry { binding: 0, resource: buffer.as_entire_binding() }];
            entries.extend(
                maps.iter()
                    .enumerate()
                    .map(|(i, v)| wgpu::BindGroupEntry { binding: 1 + i as u32, resource: wgpu::BindingResource::TextureView(v) }),
            );
            entries.extend(
                map_samplers
                    .iter()
                    .enumerate()
                    .map(|(i, s)| wgpu::BindGroupEntry { binding: 6 + i as u32, resource: wgpu::BindingResource::Sampler(s) }),
            );
            let group =
                device.create_bind_group(&wgpu::BindGroupDescriptor { label: Some("material"), layout: &shared.layout, entries: &entries });
            (group, Draw::of(material.alpha), material.double_sided)
        });
    }
    (GpuMaterials { groups: materials, texture_bytes }, warnings)
}

/// Uploads one mesh (`None` when it has no triangles).
pub fn upload_mesh(device: &wgpu::Device, materials: &GpuMaterials, m: &physcam_scene::Mesh) -> Option<GpuMesh> {
    if m.indices.is_empty() {
        return None;
    }
    let (group, draw, double_sided) = materials.groups.get(&m.material)?.clone();
    let mut verts: Vec<f32> = Vec::with_capacity(m.positions.len() * 8);
    let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for i in 0..m.positions.len() {
        verts.extend_from_slice(&m.positions[i]);
        verts.extend_from_slice(&m.normals[i]);
        verts.extend_from_slice(&m.uvs[i]);
        lo = lo.min(Vec3::from(m.positions[i]));
        hi = hi.max(Vec3::from(m.positions[i]));
    }
    Some(GpuMesh {
        vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("vertices"),
            contents: bytemuck::cast_slice(&verts),
            usage: wgpu::BufferUsages::VERTEX,
        }),
        indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("indices"),
            contents: bytemuck::cast_slice(&m.indices),
            usage: wgpu::BufferUsages::INDEX,
        }),
        index_count: m.indices.len() as u32,
        material: group,
        draw,
        double_sided,
        centre: (lo + hi) * 0.5,
    })
}
