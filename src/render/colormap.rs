//! Colour maps for the heatmaps, in linear RGB.
//!
//! Sequential: viridis (van der Walt and Smith, matplotlib 2015), perceptually uniform and
//! readable with the common colour-vision deficiencies, for measures whose ideal is the low end.
//! Diverging: purple–white–orange (ColorBrewer PuOr, Brewer 2003, colour-blind safe), on a log
//! scale, for the area ratio, whose ideal 1 sits in the middle.

/// Viridis at nine evenly spaced stops, sRGB.
const VIRIDIS: [[f32; 3]; 9] = [
    [0.267, 0.005, 0.329],
    [0.283, 0.141, 0.458],
    [0.254, 0.265, 0.530],
    [0.207, 0.372, 0.553],
    [0.164, 0.471, 0.558],
    [0.128, 0.567, 0.551],
    [0.135, 0.659, 0.518],
    [0.478, 0.821, 0.320],
    [0.993, 0.906, 0.144],
];

/// ColorBrewer PuOr (11 classes), from purple (shrunk) through white to orange (grown), sRGB.
const PURPLE_ORANGE: [[f32; 3]; 11] = [
    [0.176, 0.000, 0.294],
    [0.329, 0.153, 0.533],
    [0.502, 0.451, 0.675],
    [0.698, 0.671, 0.824],
    [0.847, 0.855, 0.922],
    [0.969, 0.969, 0.969],
    [0.996, 0.878, 0.714],
    [0.992, 0.722, 0.388],
    [0.878, 0.510, 0.078],
    [0.702, 0.345, 0.024],
    [0.498, 0.231, 0.031],
];

/// The sRGB transfer function, decoded: an sRGB value in [0, 1] to linear.
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Piecewise-linear interpolation of `stops` (interpolated in sRGB, returned linear) at
/// `t` in [0, 1]; NaN maps to mid-grey.
fn sample(stops: &[[f32; 3]], t: f32) -> [f32; 3] {
    if t.is_nan() {
        return [0.2; 3];
    }
    let x = t.clamp(0.0, 1.0) * (stops.len() - 1) as f32;
    let i = (x.floor() as usize).min(stops.len() - 2);
    let f = x - i as f32;
    std::array::from_fn(|k| srgb_to_linear(stops[i][k] * (1.0 - f) + stops[i + 1][k] * f))
}

/// Sequential map: `t` = 0 dark purple, 1 yellow.
pub fn sequential(t: f32) -> [f32; 3] {
    sample(&VIRIDIS, t)
}

/// Diverging map: `t` = 0 purple, 0.5 white, 1 orange.
pub fn diverging(t: f32) -> [f32; 3] {
    sample(&PURPLE_ORANGE, t)
}

/// Beyond the top of a scale: magenta, a hue neither viridis nor PuOr has, so a clipped value
/// never passes for the end of the bar (sRGB).
const OVER_RANGE_SRGB: [f32; 3] = [0.933, 0.235, 0.667];
/// Below the bottom of the diverging scale: cyan, far from PuOr's purple (sRGB).
const UNDER_RANGE_SRGB: [f32; 3] = [0.0, 0.745, 0.851];

/// The colour of a value above a heatmap's range, linear.
pub fn over_range() -> [f32; 3] {
    OVER_RANGE_SRGB.map(srgb_to_linear)
}

/// The colour of a value below a diverging heatmap's range, linear.
pub fn under_range() -> [f32; 3] {
    UNDER_RANGE_SRGB.map(srgb_to_linear)
}

/// The 3D colour of chart `index`: well-separated hues by the golden angle, muted so overlays
/// stay visible, deterministic.
pub fn chart_color(index: u32) -> [f32; 3] {
    let hue = (index as f32 * 0.618_034).fract();
    let (s, v) = (0.55, 0.85);
    let h = hue * 6.0;
    let c = v * s;
    let x = c * (1.0 - ((h % 2.0) - 1.0).abs());
    let (r, g, b) = match h as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = v - c;
    [r + m, g + m, b + m].map(srgb_to_linear)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_and_middle() {
        let dark = sequential(0.0);
        let bright = sequential(1.0);
        assert!(dark.iter().sum::<f32>() < bright.iter().sum::<f32>());
        let white = diverging(0.5);
        assert!(white.iter().all(|&c| c > 0.9));
        assert_eq!(sequential(-3.0), sequential(0.0));
        assert_eq!(sequential(7.0), sequential(1.0));
    }

    #[test]
    fn neighbouring_charts_differ() {
        for i in 0..50 {
            let (a, b) = (chart_color(i), chart_color(i + 1));
            let d: f32 = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).sum();
            assert!(d > 0.1, "charts {i} and {} look alike", i + 1);
        }
    }
}
