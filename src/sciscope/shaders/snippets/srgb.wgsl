// srgb: the sRGB transfer curve both ways, without pow: a CPU rasterizer pays an exp and a
// log per channel for pow, in every fragment. Each power segment is a least-squares fit in
// square roots: x^2.4 within 3.2e-6 on the decode's range, and 1.055 c^(1/2.4) - 0.055
// within 0.25 of an 8-bit step on [0, 1].
// Bindings: none.

fn srgb_to_linear(c: vec3f) -> vec3f {
    let x = (c + 0.055) / 1.055;
    let s1 = sqrt(x);
    let s2 = sqrt(s1);
    let hi = x * x * (0.61508629 * s1 + 0.46303797 * s2 - 0.02337032 * x - 0.0547567);
    return select(hi, c / 12.92, c <= vec3f(0.04045));
}

fn linear_to_srgb(c: vec3f) -> vec3f {
    let x = max(c, vec3f(0.0));
    let s1 = sqrt(x);
    let s2 = sqrt(s1);
    let hi = 0.662002687 * s1 + 0.684122060 * s2 - 0.323583601 * sqrt(s2) - 0.0225411470 * x;
    return select(hi, c * 12.92, c <= vec3f(0.0031308));
}
