//! The FMU's icon: the system drawn to scale from the start values of the build's model
//! description, with a tiny anti-aliased rasteriser (coverage from the signed distance to each
//! shape). The build script writes it to `$OUT_DIR/fmu/icon.png`, where fmu-build finds a
//! model's generated assets (a variant's icon shows its own number of masses). Its tests run in
//! `tests/build_icon.rs` (a build script's own tests do not run).

use crate::png;
use fmi_codegen::Variable;

/// The icon's width and height in pixels.
pub const SIZE: u32 = 256;

/// The geometry drawn, read from the model description's start values ([`geometry`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    /// Horizontal distance of each anchor from the pivot [m].
    pub a: f64,
    /// Distance of the attachment D from the pivot [m].
    pub d: f64,
    /// Pendulum length [m].
    pub l: f64,
    /// Point masses per fibre.
    pub n_masses: u32,
}

/// The start values of `a`, `d`, `l` and `n_masses` among `variables`.
pub fn geometry(variables: &[Variable]) -> Result<Geometry, String> {
    let start = |name: &str| {
        variables
            .iter()
            .find(|v| v.name == name)
            .and_then(|v| v.start.as_deref()?.trim().parse::<f64>().ok())
            .filter(|x| x.is_finite())
            .ok_or_else(|| format!("no variable {name:?} with a numeric start value"))
    };
    let (a, d, l) = (start("a")?, start("d")?, start("l")?);
    if !(a > 0.0 && l > 0.0 && (0.0..=l).contains(&d)) {
        return Err(format!("cannot draw a = {a}, d = {d}, l = {l}"));
    }
    let n = start("n_masses")?;
    if !(0.0..=1000.0).contains(&n) || n.fract() != 0.0 {
        return Err(format!("cannot draw n_masses = {n}"));
    }
    Ok(Geometry { a, d, l, n_masses: n as u32 })
}

type Rgb = [f64; 3];

const BACKGROUND: Rgb = [0.97, 0.98, 1.0];
const GROUND: Rgb = [0.35, 0.37, 0.40];
const PENDULUM: Rgb = [0.11, 0.25, 0.52];
const FIBRE: Rgb = [0.85, 0.45, 0.10];
const MASS: Rgb = [0.55, 0.22, 0.04];
const JOINT: Rgb = [0.12, 0.12, 0.14];
const WHITE: Rgb = [1.0, 1.0, 1.0];

/// An RGB canvas of `f64` channels, `y` downwards.
struct Canvas {
    size: usize,
    pixels: Vec<Rgb>,
}

impl Canvas {
    fn new(size: u32, background: Rgb) -> Self {
        let size = size as usize;
        Self { size, pixels: vec![background; size * size] }
    }

    /// Blends `colour` into every pixel by the coverage `1/2 - distance` (clamped to [0, 1]),
    /// with `distance(x, y)` the signed distance in pixels from the pixel centre to the shape,
    /// evaluated within `[x0, x1] x [y0, y1]`.
    fn fill(&mut self, bounds: [f64; 4], colour: Rgb, distance: impl Fn(f64, f64) -> f64) {
        let clamp = |v: f64| (v.max(0.0) as usize).min(self.size);
        let [x0, y0, x1, y1] = bounds;
        for py in clamp(y0 - 1.0)..clamp(y1 + 2.0) {
            for px in clamp(x0 - 1.0)..clamp(x1 + 2.0) {
                let coverage = (0.5 - distance(px as f64 + 0.5, py as f64 + 0.5)).clamp(0.0, 1.0);
                if coverage > 0.0 {
                    let pixel = &mut self.pixels[py * self.size + px];
                    for (channel, target) in pixel.iter_mut().zip(colour) {
                        *channel += (target - *channel) * coverage;
                    }
                }
            }
        }
    }

    /// A line of `width` pixels with round caps.
    fn line(&mut self, p: [f64; 2], q: [f64; 2], width: f64, colour: Rgb) {
        let r = width / 2.0;
        let bounds =
            [p[0].min(q[0]) - r, p[1].min(q[1]) - r, p[0].max(q[0]) + r, p[1].max(q[1]) + r];
        self.fill(bounds, colour, |x, y| segment_distance([x, y], p, q) - r);
    }

    fn disc(&mut self, c: [f64; 2], r: f64, colour: Rgb) {
        let bounds = [c[0] - r, c[1] - r, c[0] + r, c[1] + r];
        self.fill(bounds, colour, |x, y| (x - c[0]).hypot(y - c[1]) - r);
    }

    /// A filled triangle (vertices in either orientation).
    fn triangle(&mut self, v: [[f64; 2]; 3], colour: Rgb) {
        let xs = v.map(|p| p[0]);
        let ys = v.map(|p| p[1]);
        let min = |a: [f64; 3]| a.into_iter().fold(f64::INFINITY, f64::min);
        let max = |a: [f64; 3]| a.into_iter().fold(f64::NEG_INFINITY, f64::max);
        let bounds = [min(xs), min(ys), max(xs), max(ys)];
        let area =
            (v[1][0] - v[0][0]) * (v[2][1] - v[0][1]) - (v[1][1] - v[0][1]) * (v[2][0] - v[0][0]);
        let sign = area.signum();
        // The largest signed distance to the three edge lines: exact inside and near the edges.
        self.fill(bounds, colour, |x, y| {
            (0..3)
                .map(|i| {
                    let (p, q) = (v[i], v[(i + 1) % 3]);
                    let (ex, ey) = (q[0] - p[0], q[1] - p[1]);
                    -sign * (ex * (y - p[1]) - ey * (x - p[0])) / ex.hypot(ey)
                })
                .fold(f64::NEG_INFINITY, f64::max)
        });
    }

    fn to_rgb8(&self) -> Vec<u8> {
        self.pixels
            .iter()
            .flat_map(|pixel| pixel.map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8))
            .collect()
    }
}

fn segment_distance(x: [f64; 2], p: [f64; 2], q: [f64; 2]) -> f64 {
    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
    let length2 = dx * dx + dy * dy;
    let t = if length2 > 0.0 {
        (((x[0] - p[0]) * dx + (x[1] - p[1]) * dy) / length2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (x[0] - p[0] - t * dx).hypot(x[1] - p[1] - t * dy)
}

/// Draws the system upright: ground, fibre anchors B = (a, 0) and C = (-a, 0), pivot A, the
/// pendulum of length `l`, the fibres D-B and D-C with their point masses, the attachment D.
pub fn render(geometry: &Geometry) -> Vec<u8> {
    let Geometry { a, d, l, n_masses } = *geometry;
    let size = f64::from(SIZE);
    let margin = 24.0;
    // Below the joints: supports (12 px), the ground's hatching and the excitation arrows (24 px).
    let below = 36.0;
    // Metres to pixels: the span between the anchors and the pendulum's height fit the margins.
    let scale = ((size - 2.0 * margin) / (2.0 * a))
        .min((size - 2.0 * margin - below) / l)
        .max(f64::MIN_POSITIVE);
    let level = (size + l * scale - below) / 2.0;
    let px = |x: f64, y: f64| [size / 2.0 + x * scale, level - y * scale];

    let mut canvas = Canvas::new(SIZE, BACKGROUND);
    let (pivot, top, attachment) = (px(0.0, 0.0), px(0.0, l), px(0.0, d));
    let anchors = [px(a, 0.0), px(-a, 0.0)];

    // Supports: a triangle under the pivot and under each anchor, standing on the ground line.
    let ground = level + 12.0;
    for [x, y] in [pivot, anchors[0], anchors[1]] {
        canvas.triangle([[x, y], [x - 9.0, ground], [x + 9.0, ground]], GROUND);
    }
    let (left, right) = (margin / 2.0, size - margin / 2.0);
    canvas.line([left, ground], [right, ground], 2.5, GROUND);
    let mut x = left + 8.0;
    while x < right {
        canvas.line([x, ground + 3.0], [x - 6.0, ground + 9.0], 1.5, GROUND);
        x += 8.0;
    }
    // The anchors' horizontal excitation: a double arrow under each.
    let arrow = ground + 18.0;
    for [x, _] in anchors {
        canvas.line([x - 11.0, arrow], [x + 11.0, arrow], 2.0, FIBRE);
        canvas.triangle([[x - 16.0, arrow], [x - 9.0, arrow - 4.5], [x - 9.0, arrow + 4.5]], FIBRE);
        canvas.triangle([[x + 16.0, arrow], [x + 9.0, arrow - 4.5], [x + 9.0, arrow + 4.5]], FIBRE);
    }
    // Fibres with their point masses, evenly spaced as at the start of a simulation.
    for anchor in anchors {
        canvas.line(attachment, anchor, 2.0, FIBRE);
        for i in 1..=n_masses {
            let t = f64::from(i) / f64::from(n_masses + 1);
            let point = [
                attachment[0] + t * (anchor[0] - attachment[0]),
                attachment[1] + t * (anchor[1] - attachment[1]),
            ];
            canvas.disc(point, 3.0, MASS);
        }
    }
    // The pendulum, a thick bar from A to its tip.
    canvas.line(pivot, top, 9.0, PENDULUM);
    // Joints: A, D, B and C as rings.
    for (centre, r) in [(pivot, 5.5), (attachment, 4.5), (anchors[0], 4.5), (anchors[1], 4.5)] {
        canvas.disc(centre, r, JOINT);
        canvas.disc(centre, r - 2.0, WHITE);
    }
    png::encode_rgb(SIZE, SIZE, &canvas.to_rgb8())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::png::decode::decode;

    const PAPER: Geometry = Geometry { a: 1.2, d: 0.75, l: 1.0, n_masses: 10 };

    fn pixel(image: &crate::png::decode::Image, x: usize, y: usize) -> [u8; 3] {
        let i = (y * image.width as usize + x) * 3;
        image.rgb[i..i + 3].try_into().unwrap()
    }

    #[test]
    fn draws_the_default_geometry_to_scale() {
        let image = decode(&render(&PAPER)).unwrap();
        assert_eq!((image.width, image.height), (SIZE, SIZE));
        let scale = (256.0 - 48.0) / 2.4;
        let ground = (256.0 + scale - 36.0) / 2.0;
        // The pendulum bar, halfway between D and its tip, in the middle column.
        let bar = pixel(&image, 128, (ground - 0.875 * scale) as usize);
        assert!(bar[2] > bar[0] + 60, "pendulum colour {bar:?}");
        // A corner stays background.
        assert_eq!(pixel(&image, 2, 2), [247, 250, 255]);
        // The fibre's midpoint (between masses 5 and 6 is a fibre pixel or a mass).
        let mid_x = 128.0 + 0.6 * scale;
        let mid_y = ground - 0.375 * scale;
        let fibre = pixel(&image, mid_x as usize, mid_y as usize);
        assert!(fibre[0] > fibre[2] + 60, "fibre colour {fibre:?}");
    }

    #[test]
    fn massless_fibres_have_no_masses_and_the_image_changes_with_the_geometry() {
        let massless = render(&Geometry { n_masses: 0, ..PAPER });
        assert_ne!(massless, render(&PAPER));
        assert_ne!(render(&Geometry { a: 0.5, ..PAPER }), render(&PAPER));
        assert!(decode(&massless).is_ok());
    }
}
