// A full-viewport background at the far plane, for drawing inside a pass that was not
// cleared to the scene's background (the app's egui pass).

// `Globals`, `globals` and the colour helpers come from globals.wgsl.

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let x = f32((i << 1u) & 2u) * 2.0 - 1.0;
    let y = f32(i & 2u) * 2.0 - 1.0;
    return vec4<f32>(x, y, 1.0, 1.0);
}

@fragment
fn fs_main() -> @location(0) vec4<f32> {
    return globals.background;
}
