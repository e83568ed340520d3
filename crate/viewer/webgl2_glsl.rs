//! The GLSL that wgpu's GL backend would write on WebGL2 for one entry point, with the reflection
//! it would take from naga's writer as a header that the patched wgpu-hal reads
//! (`patches/README.md`). `build.rs` writes it for every entry point, so the page runs no naga;
//! `tests/tests/shaders.rs` checks it against wgpu-hal's own path from the WGSL.

use std::fmt::Write as _;

use naga::back::glsl;
use naga::valid::{Capabilities, ValidationFlags, Validator};

/// The writer's options as wgpu-hal's GL backend sets them on WebGL2 (`create_pipeline_layout`):
/// GLSL ES 3.00 (what every WebGL2 context reports), clip space adjusted, point size always written.
/// Its other flags come from extensions (`TEXTURE_SHADOW_LOD`, `DRAW_PARAMETERS`); the test checks
/// that they change nothing in these shaders. Bindings are set by name after linking (GLSL ES 3.00
/// has no `binding` layout), so the binding map is not used.
pub fn options() -> glsl::Options {
    glsl::Options {
        version: glsl::Version::Embedded { version: 300, is_webgl: true },
        writer_flags: glsl::WriterFlags::ADJUST_COORDINATE_SPACE | glsl::WriterFlags::FORCE_POINT_SIZE,
        binding_map: glsl::BindingMap::default(),
        zero_initialize_workgroup_memory: true,
    }
}

/// The bounds checks wgpu-hal asks for on GLSL ES (none: GLSL gives its own or none exist there).
pub fn policies() -> naga::proc::BoundsCheckPolicies {
    let unchecked = naga::proc::BoundsCheckPolicy::Unchecked;
    naga::proc::BoundsCheckPolicies { index: unchecked, buffer: unchecked, image_load: unchecked, binding_array: unchecked }
}

/// `module` cut down to one of its entry points, as wgpu-hal cuts a module for a pipeline stage.
pub fn entry_point_module(module: &naga::Module, entry: &naga::EntryPoint) -> naga::Module {
    let mut one = module.clone();
    one.entry_points.retain(|e| e.stage == entry.stage && e.name == entry.name);
    naga::compact::compact(&mut one, naga::compact::KeepUnused::No);
    one
}

/// `module`'s entry point `entry` as GLSL with `options`, and the writer's reflection.
///
/// # Errors
/// The module does not validate, or naga cannot write it.
pub fn write(
    module: &naga::Module,
    stage: naga::ShaderStage,
    entry: &str,
    options: &glsl::Options,
) -> Result<(String, glsl::ReflectionInfo, naga::valid::ModuleInfo), String> {
    let info =
        Validator::new(ValidationFlags::all(), Capabilities::empty()).validate(module).map_err(|e| format!("{entry}: invalid: {e}"))?;
    let pipeline = glsl::PipelineOptions { shader_stage: stage, entry_point: entry.to_owned(), multiview: None };
    let mut out = String::new();
    let reflection = glsl::Writer::new(&mut out, module, &info, options, &pipeline, policies())
        .and_then(|mut w| w.write())
        .map_err(|e| format!("{entry}: naga could not write GLSL: {e}"))?;
    Ok((out, reflection, info))
}

/// The source wgpu-hal gets for `module`'s only entry point: the reflection header, then the GLSL.
///
/// # Errors
/// As [`write`]; or the entry point uses what WebGL2 cannot bind by name (storage buffers or
/// images, immediates, clip distances), which wgpu's own path would reject too.
pub fn passthrough_source(module: &naga::Module) -> Result<String, String> {
    let [ep] = module.entry_points.as_slice() else {
        return Err(format!("{} entry points: a passthrough module has one", module.entry_points.len()));
    };
    let (glsl, reflection, info) = write(module, ep.stage, &ep.name, &options())?;
    let name = &ep.name;
    if !reflection.immediates_items.is_empty() || reflection.clip_distance_count != 0 {
        return Err(format!("{name}: immediates and clip distances are not passed through"));
    }
    let binding = |handle: naga::Handle<naga::GlobalVariable>| {
        let var = &module.global_variables[handle];
        var.binding.as_ref().map(|b| (b.group, b.binding)).ok_or_else(|| format!("{name}: {:?} has no binding", var.name))
    };
    let used = info.get_entry_point(0);
    let mut lines = Vec::new();
    for (&handle, glsl_name) in &reflection.uniforms {
        let var = &module.global_variables[handle];
        if used[handle].is_empty() {
            continue;
        }
        if var.space != naga::AddressSpace::Uniform {
            return Err(format!("{name}: {:?} is in {:?}, which WebGL2 cannot bind by name", var.name, var.space));
        }
        let (group, index) = binding(handle)?;
        lines.push(format!("// reflection uniform {glsl_name} {group} {index}"));
    }
    for (glsl_name, mapping) in &reflection.texture_mapping {
        let var = &module.global_variables[mapping.texture];
        if matches!(module.types[var.ty].inner, naga::TypeInner::Image { class: naga::ImageClass::Storage { .. }, .. }) {
            return Err(format!("{name}: storage image {:?} is not passed through", var.name));
        }
        let (group, index) = binding(mapping.texture)?;
        let mut line = format!("// reflection texture {glsl_name} {group} {index}");
        if let Some(sampler) = mapping.sampler {
            let (group, index) = binding(sampler)?;
            let _ = write!(line, " {group} {index}");
        }
        lines.push(line);
    }
    for (glsl_name, location) in &reflection.varying {
        if location.index != 0 {
            return Err(format!("{name}: {glsl_name} has a blend index"));
        }
        lines.push(format!("// reflection varying {glsl_name} {}", location.location));
    }
    if !glsl.starts_with("#version") {
        return Err(format!("{name}: naga's GLSL does not start with #version"));
    }
    lines.sort();
    let mut source = format!("// {name}: written by physcam's build.rs (naga), for WebGL2\n");
    for line in lines {
        source.push_str(&line);
        source.push('\n');
    }
    source.push_str(&glsl);
    Ok(source)
}
