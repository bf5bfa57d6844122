// Joints from an RGBA32F texture, row after row: WebGL2-class adapters (GL, GLES) whose
// vertex stage has no storage buffers.
@group(0) @binding(1) var joints: texture_2d<f32>;

fn joint(index: u32) -> vec4<f32> {
    let width = textureDimensions(joints).x;
    return textureLoad(joints, vec2<u32>(index % width, index / width), 0);
}
