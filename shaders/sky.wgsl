// Background (after common.wgsl): a sky gradient and an endless ground grid at the scene's floor, drawn as one
// full-screen triangle at the far plane. Two ways: `fs_behind`, after the opaque meshes, shades only
// the pixels no mesh covers (the usual case: the grid lies below every mesh, so from above it a ray
// meets any mesh before the grid); `fs_main`, first, writes the grid's true depth so that from below
// the floor the grid hides the scene.


struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) ndc: vec2<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> VertexOut {
    let x = f32((i << 1u) & 2u) * 2.0 - 1.0;
    let y = f32(i & 2u) * 2.0 - 1.0;
    var out: VertexOut;
    out.clip = vec4<f32>(x, y, 1.0, 1.0);
    out.ndc = vec2<f32>(x, y);
    return out;
}

fn grid_line(coord: vec2<f32>, spacing: f32) -> f32 {
    let g = coord / spacing;
    let w = fwidth(g);
    let a = abs(fract(g - 0.5) - 0.5) / max(w, vec2<f32>(1e-6));
    return 1.0 - min(min(a.x, a.y), 1.0);
}

struct FragOut {
    @location(0) color: vec4<f32>,
    @builtin(frag_depth) depth: f32,
};

struct Background {
    color: vec3<f32>,
    depth: f32,
};

fn background(ndc: vec2<f32>) -> Background {
    let far_h = globals.inv_view_proj * vec4<f32>(ndc, 1.0, 1.0);
    let near_h = globals.inv_view_proj * vec4<f32>(ndc, 0.0, 1.0);
    let far_p = far_h.xyz / far_h.w;
    let near_p = near_h.xyz / near_h.w;
    let dir = normalize(far_p - near_p);
    var out: Background;
    out.color = sky_color(dir);
    out.depth = 1.0;
    let eye = globals.eye.xyz;
    let h = globals.grid.x;
    let t = (h - eye.y) / dir.y;
    // Derivatives must be taken in uniform control flow: compute the grid for every fragment.
    let hit = eye + dir * max(t, 0.0);
    let spacing = globals.grid.y;
    let lines = max(grid_line(hit.xz, spacing) * 0.5, grid_line(hit.xz, spacing * 10.0));
    if (t > 0.0 && abs(dir.y) > 1e-5) {
        let dist = length(hit - eye);
        let ground = vec3<f32>(0.46, 0.49, 0.47);
        let fade = exp(-dist / max(globals.grid.z, 1e-6));
        let g = mix(ground, vec3<f32>(0.2, 0.22, 0.22), lines * fade);
        out.color = mix(out.color, g, clamp(fade * 1.5, 0.0, 1.0));
        let clip = globals.view_proj * vec4<f32>(hit, 1.0);
        out.depth = clamp(clip.z / clip.w, 0.0, 1.0);
    }
    return out;
}

// First, before the meshes, with the grid's depth (a camera below the floor).
@fragment
fn fs_main(in: VertexOut) -> FragOut {
    let b = background(in.ndc);
    var out: FragOut;
    out.color = vec4<f32>(to_target(b.color), 1.0);
    out.depth = b.depth;
    return out;
}

// Last of the opaque draws, where the depth is still the cleared far plane. It writes no depth,
// so a software rasteriser tests depth before shading and skips the covered pixels.
@fragment
fn fs_behind(in: VertexOut) -> @location(0) vec4<f32> {
    return vec4<f32>(to_target(background(in.ndc).color), 1.0);
}
