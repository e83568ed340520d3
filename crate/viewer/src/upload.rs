//! A scene on its way to the GPU: its materials and textures at once, its meshes packed into
//! shared buffers (`geometry.rs`) a frame's budget at a time (a big file's would stall one frame for
//! hundreds of milliseconds); the previous scene is drawn until all of it is up.

use std::sync::Arc;

use eframe::egui_wgpu::RenderState;
use physcam_scene::Scene;

use crate::geometry::Packer;
use crate::materials::{self, GpuMaterials};
use crate::render::Gpu;

/// A scene going up.
pub struct Upload {
    scene: Arc<Scene>,
    /// Taken by the shown scene once all meshes are up.
    materials: Option<GpuMaterials>,
    next: usize,
    packer: Packer,
}

impl Upload {
    /// Meshes uploaded, of all.
    #[must_use]
    pub fn progress(&self) -> (usize, usize) {
        (self.next, self.scene.meshes.len())
    }
}

/// Starts uploading `scene`: its materials and textures now, its meshes in [`continue_upload`].
/// Textures larger than the device allows are drawn without (with a warning returned).
pub fn start_upload(rs: &RenderState, scene: Arc<Scene>) -> Result<(Upload, Vec<String>), String> {
    let renderer = rs.renderer.read();
    let gpu = renderer.callback_resources.get::<Gpu>().ok_or("renderer not initialised")?;
    let (materials, warnings) = materials::upload_materials(&rs.device, &rs.queue, gpu.materials(), &scene);
    Ok((Upload { scene, materials: Some(materials), next: 0, packer: Packer::default() }, warnings))
}

/// Uploads meshes until `budget_ms` has passed (one at least). When all are up, the scene replaces
/// the one drawn (its buffers are freed) and this returns true.
pub fn continue_upload(rs: &RenderState, upload: &mut Upload, budget_ms: f64) -> bool {
    let started = crate::stats::now_ms();
    while let Some(mesh) = upload.scene.meshes.get(upload.next) {
        if let Some(slot) = upload.materials.as_ref().and_then(|m| m.slot(mesh.material)) {
            upload.packer.add(&rs.device, mesh, slot);
        }
        upload.next += 1;
        if crate::stats::now_ms() - started >= budget_ms {
            break;
        }
    }
    if upload.next < upload.scene.meshes.len() {
        return false;
    }
    let (chunks, meshes, geometry_bytes) = std::mem::take(&mut upload.packer).finish(&rs.device);
    let mut renderer = rs.renderer.write();
    let Some(gpu) = renderer.callback_resources.get_mut::<Gpu>() else { return true };
    if let Some(materials) = upload.materials.take() {
        gpu.show(&rs.device, chunks, meshes, materials, geometry_bytes);
    }
    true
}
