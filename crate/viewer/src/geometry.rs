//! A scene's meshes packed into a few shared vertex and index buffers.
//!
//! One pair of buffers per mesh cost a buffer creation each and a vertex and index buffer bind per
//! draw: for a CAD export of hundreds of parts, on WebGL2 most of the first frame's work. Meshes
//! are appended to a chunk (indices rebased to the chunk's vertices, so every draw has base vertex
//! 0, which WebGL2 requires) until it holds about [`CHUNK_BYTES`]; a draw then names its chunk and
//! index range, and consecutive draws from one chunk bind nothing. A chunk of at most 65 536
//! vertices keeps its indices as `u16`: half the bytes to upload, hold and fetch.

use glam::Vec3;

use crate::materials::{Draw, MaterialSlot};

/// About how much a chunk holds before the next mesh starts another (a bigger mesh has a chunk of
/// its own: each is written in the frame that closes it, so this bounds what one frame uploads).
const CHUNK_BYTES: usize = 4 << 20;

/// Floats a vertex takes: position, normal, uv.
pub const VERTEX_FLOATS: usize = 8;

/// One shared pair of buffers.
pub struct Chunk {
    pub vertices: wgpu::Buffer,
    pub indices: wgpu::Buffer,
    pub index_format: wgpu::IndexFormat,
}

/// One mesh ready to draw: where its triangles are, and how.
#[derive(Clone, Copy, Debug)]
pub struct GpuMesh {
    /// Index into the scene's chunks.
    pub chunk: usize,
    /// Its indices in the chunk's index buffer.
    pub first_index: u32,
    pub index_count: u32,
    pub material: MaterialSlot,
    /// Centre of the mesh's bounds (world m), for ordering the meshes by distance.
    pub centre: Vec3,
}

impl GpuMesh {
    /// Its pipeline and its place in the frame's order.
    #[must_use]
    pub fn draw(&self) -> Draw {
        self.material.draw
    }
}

/// Packs meshes into chunks as they are added.
#[derive(Default)]
pub struct Packer {
    vertices: Vec<f32>,
    indices: Indices,
    chunks: Vec<Chunk>,
    meshes: Vec<GpuMesh>,
    bytes: u64,
}

/// The current chunk's indices, rebased to its vertices: `u16` while those fit them (written so as
/// the meshes come, rather than narrowed in a second pass over them when the chunk is written).
enum Indices {
    Narrow(Vec<u16>),
    Wide(Vec<u32>),
}

impl Default for Indices {
    fn default() -> Self {
        Self::Narrow(Vec::new())
    }
}

impl Indices {
    fn len(&self) -> usize {
        match self {
            Self::Narrow(v) => v.len(),
            Self::Wide(v) => v.len(),
        }
    }

    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Appends a mesh's `indices` rebased by `base`, once the chunk holds `vertices`: past what
    /// `u16` reaches, the chunk's indices so far are widened, once.
    fn extend_rebased(&mut self, indices: &[u32], base: u32, vertices: usize) {
        if vertices > 1 << 16
            && let Self::Narrow(narrow) = self
        {
            *self = Self::Wide(narrow.iter().map(|&i| u32::from(i)).collect());
        }
        match self {
            // (In range: the reader checked each index against its mesh's vertices.)
            Self::Narrow(v) => v.extend(indices.iter().map(|&i| u16::try_from(i + base).unwrap_or(u16::MAX))),
            Self::Wide(v) => v.extend(indices.iter().map(|&i| i + base)),
        }
    }

    /// Empty for the next chunk, which starts narrow (a narrow one keeps its allocation).
    fn clear(&mut self) {
        match self {
            Self::Narrow(v) => v.clear(),
            Self::Wide(_) => *self = Self::default(),
        }
    }
}

impl Packer {
    /// Appends `m` (nothing for a mesh without triangles), writing the current chunk first when
    /// `m` would take it past [`CHUNK_BYTES`].
    pub fn add(&mut self, device: &wgpu::Device, m: &physcam_scene::Mesh, material: MaterialSlot) {
        if m.indices.is_empty() {
            return;
        }
        let adds = m.positions.len() * VERTEX_FLOATS * 4 + m.indices.len() * 4;
        if !self.indices.is_empty() && self.pending_bytes() + adds > CHUNK_BYTES {
            self.flush(device);
        }
        let start = self.vertices.len();
        let base = u32::try_from(start / VERTEX_FLOATS).unwrap_or(u32::MAX);
        let first_index = u32::try_from(self.indices.len()).unwrap_or(u32::MAX);
        // One pass writing whole vertices: in the page this loop runs once, in V8's baseline code,
        // where a call per attribute (`extend_from_slice`) was most of its time.
        self.vertices.resize(start + m.positions.len() * VERTEX_FLOATS, 0.0);
        let (out, _) = self.vertices[start..].as_chunks_mut::<VERTEX_FLOATS>();
        let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        for (((v, p), n), uv) in out.iter_mut().zip(&m.positions).zip(&m.normals).zip(&m.uvs) {
            *v = [p[0], p[1], p[2], n[0], n[1], n[2], uv[0], uv[1]];
            lo = lo.min(Vec3::from(*p));
            hi = hi.max(Vec3::from(*p));
        }
        self.indices.extend_rebased(&m.indices, base, self.vertices.len() / VERTEX_FLOATS);
        self.meshes.push(GpuMesh {
            chunk: self.chunks.len(),
            first_index,
            index_count: u32::try_from(m.indices.len()).unwrap_or(u32::MAX),
            material,
            centre: (lo + hi) * 0.5,
        });
        if self.pending_bytes() >= CHUNK_BYTES {
            self.flush(device);
        }
    }

    /// The current chunk's size as the chunk budget counts it: each index at 4 bytes, narrowed or
    /// not, so that chunks are cut where they were before indices were written narrow.
    fn pending_bytes(&self) -> usize {
        (self.vertices.len() + self.indices.len()) * 4
    }

    /// Writes the current chunk's buffers (nothing when it is empty).
    fn flush(&mut self, device: &wgpu::Device) {
        use wgpu::util::DeviceExt as _;
        if self.indices.is_empty() {
            return;
        }
        let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("vertices"),
            contents: bytemuck::cast_slice(&self.vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let (contents, index_format) = match &self.indices {
            Indices::Narrow(n) => (bytemuck::cast_slice(n), wgpu::IndexFormat::Uint16),
            Indices::Wide(w) => (bytemuck::cast_slice(w), wgpu::IndexFormat::Uint32),
        };
        // (`create_buffer_init` pads an odd count of `u16` to the 4 bytes a buffer's size needs.)
        let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("indices"),
            contents,
            usage: wgpu::BufferUsages::INDEX,
        });
        self.bytes += vertices.size() + indices.size();
        self.chunks.push(Chunk { vertices, indices, index_format });
        self.vertices.clear();
        self.indices.clear();
    }

    /// The chunks and meshes, the last chunk written; and what the buffers take.
    pub fn finish(mut self, device: &wgpu::Device) -> (Vec<Chunk>, Vec<GpuMesh>, u64) {
        self.flush(device);
        (self.chunks, self.meshes, self.bytes)
    }
}
