//! The renderer's shaders, and on WebGL2 the same shaders as naga IR parsed at build time
//! (`build.rs`).
//!
//! On WebGL2 wgpu translates every shader with naga in the browser; from WGSL that starts with
//! naga's WGSL front end, on the start's critical path (and V8 compiles the parser's code on its
//! first call then). Handing wgpu the IR (`ShaderSource::Naga`) skips it; validation and the GLSL
//! writer still run, as for WGSL. WebGPU gets the WGSL (the browser compiles it). Where the IR
//! cannot be read, the WGSL is used: the two are the same shader.

/// One shader: its WGSL and, in the WebGL2 build, its IR.
pub struct Shader {
    label: &'static str,
    wgsl: &'static str,
    #[cfg(feature = "webgl")]
    ir: &'static [u8],
}

/// The scene's meshes (`common.wgsl` + `scene.wgsl`).
pub const SCENE: Shader = Shader {
    label: "scene.wgsl",
    wgsl: concat!(include_str!("../../../shaders/common.wgsl"), include_str!("../../../shaders/scene.wgsl")),
    #[cfg(feature = "webgl")]
    ir: include_bytes!(concat!(env!("OUT_DIR"), "/scene.naga")),
};

/// The sky and ground grid (`common.wgsl` + `sky.wgsl`).
pub const SKY: Shader = Shader {
    label: "sky.wgsl",
    wgsl: concat!(include_str!("../../../shaders/common.wgsl"), include_str!("../../../shaders/sky.wgsl")),
    #[cfg(feature = "webgl")]
    ir: include_bytes!(concat!(env!("OUT_DIR"), "/sky.naga")),
};

impl Shader {
    /// Its module: from the IR where `gl` (wgpu runs on WebGL2) and the build has it, else from WGSL.
    pub fn module(&self, device: &wgpu::Device, gl: bool) -> wgpu::ShaderModule {
        #[cfg(feature = "webgl")]
        if gl && let Some(module) = ir_module(device, self.label, self.ir) {
            return module;
        }
        #[cfg(not(feature = "webgl"))]
        let _ = gl;
        device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(self.label),
            source: wgpu::ShaderSource::Wgsl(self.wgsl.into()),
        })
    }
}

#[cfg(feature = "webgl")]
fn ir_module(device: &wgpu::Device, label: &'static str, ir: &[u8]) -> Option<wgpu::ShaderModule> {
    let module: wgpu::naga::Module = postcard::from_bytes(ir)
        .map_err(|e| log::warn!("physcam: the prebuilt {label} could not be read ({e}); its WGSL is parsed instead"))
        .ok()?;
    Some(device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Naga(std::borrow::Cow::Owned(module)),
    }))
}

/// egui's shader as IR, for egui-wgpu's renderer on WebGL2 (our patch's `set_shader_module_hook`:
/// `patches/README.md`); `None` leaves it to egui-wgpu, from WGSL.
#[cfg(feature = "webgl")]
pub fn egui_module(device: &wgpu::Device) -> Option<wgpu::ShaderModule> {
    ir_module(device, "egui", include_bytes!(concat!(env!("OUT_DIR"), "/egui.naga")))
}
