// cross2: the z of the cross product of two 2D vectors; cross2(b - a, c - a) is twice the
// signed area of screen triangle abc (> 0 counter-clockwise).
fn cross2(a: vec2f, b: vec2f) -> f32 {
    return a.x * b.y - a.y * b.x;
}
