// The workspace ring and the section plane, translucent, coloured by the field texture
// (sRGB-encoded colour-mapped field over the task section's grid coordinates (u, w)).
// Diffuse lighting is computed per vertex: the walls are smooth and the light is
// directional, and it keeps the per-pixel work to one texture fetch.

// `Globals`, `globals` and the colour helpers come from globals.wgsl.

@group(1) @binding(0) var field_tex: texture_2d<f32>;
@group(1) @binding(1) var field_sampler: sampler;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) alpha: f32,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
    // x: brightness, applied to the sRGB-encoded colour (k^(1/2.2) for a linear factor k);
    // y: opacity.
    @location(1) shade: vec2<f32>,
    @location(2) world: vec3<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = globals.view_proj * vec4<f32>(v.position, 1.0);
    // Texel centres sit on the grid nodes: u = 0 and u = 1 are the first and last texels.
    let size = vec2<f32>(textureDimensions(field_tex));
    out.uv = (v.uv * (size - 1.0) + 0.5) / size;
    let n = normalize(v.normal);
    let view = normalize(globals.eye.xyz - v.position);
    let nv = select(-n, n, dot(n, view) >= 0.0);
    let diffuse = max(dot(nv, normalize(globals.light_dir.xyz)), 0.0);
    out.shade = vec2<f32>(pow(0.55 + 0.45 * diffuse, 1.0 / 2.2), v.alpha);
    out.world = v.position;
    return out;
}

fn field_colour(in: VertexOut) -> vec4<f32> {
    let c = textureSample(field_tex, field_sampler, in.uv);
    return vec4<f32>(srgb_to_target(c.rgb * in.shade.x), c.a * in.shade.y);
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    return field_colour(in);
}

// The field's section plane (at θ0) and the ring's cut faces with a section cut: removed
// only where they lie beyond the cut by more than half a millimetre (a cut face lies in it,
// and the plane at θ0 does when the cut is there).
@fragment
fn fs_section_plane(in: VertexOut) -> @location(0) vec4<f32> {
    if (dot(globals.clip.xyz, in.world) > globals.clip.w + 0.5) {
        discard;
    }
    return field_colour(in);
}

// The ring's walls with a section cut: the removed side discarded.
@fragment
fn fs_section(in: VertexOut) -> @location(0) vec4<f32> {
    if (clipped(in.world)) {
        discard;
    }
    return field_colour(in);
}
