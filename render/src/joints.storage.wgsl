// Joints from a storage buffer: adapters whose vertex stage has storage buffers.
@group(0) @binding(1) var<storage, read> joints: array<vec4<f32>>;

fn joint(index: u32) -> vec4<f32> {
    return joints[index];
}
