//! Linear functions of a point moving along one turn or one slide, for all
//! of the way at once.
//!
//! A point turning at unit rate about a fixed line is at `o + p cos δ + s sin δ`
//! after δ radians; one sliding along unit `t` is at `o + t δ`. Any linear
//! function of it (its signed distance from a plane, its side of an edge) is
//! then `a + b cos δ + c sin δ` or `a + b δ`, whose extremes and zeros have
//! closed forms. A sampled sweep asks where the point is at some δ; these
//! answer for every δ of an interval, which is what a certificate needs.

use glam::DVec3;
use std::f64::consts::TAU;

/// Where a point is after δ (radians of a turn, length of a slide).
#[derive(Clone, Copy, Debug)]
pub enum Track {
    Turn { o: DVec3, p: DVec3, s: DVec3 },
    Slide { o: DVec3, t: DVec3 },
}

impl Track {
    /// `x` turning the right-hand way about unit `u` through `c`.
    pub fn turn(x: DVec3, u: DVec3, c: DVec3) -> Track {
        let w = x - c;
        let along = u * u.dot(w);
        let p = w - along;
        Track::Turn {
            o: c + along,
            p,
            s: u.cross(p),
        }
    }

    /// `x` sliding along unit `t`.
    pub fn slide(x: DVec3, t: DVec3) -> Track {
        Track::Slide { o: x, t }
    }

    /// The same way, from where the point is after `d`.
    pub fn from(&self, d: f64) -> Track {
        match *self {
            Track::Turn { o, p, s } => {
                let (sin, cos) = d.sin_cos();
                Track::Turn {
                    o,
                    p: p * cos + s * sin,
                    s: s * cos - p * sin,
                }
            }
            Track::Slide { o, t } => Track::Slide { o: o + t * d, t },
        }
    }

    /// How fast the point moves per unit of δ.
    pub fn speed(&self) -> f64 {
        match *self {
            Track::Turn { p, .. } => p.length(),
            Track::Slide { t, .. } => t.length(),
        }
    }

    pub fn at(&self, d: f64) -> DVec3 {
        match *self {
            Track::Turn { o, p, s } => o + p * d.cos() + s * d.sin(),
            Track::Slide { o, t } => o + t * d,
        }
    }

    /// `n·x(δ) − h`.
    pub fn wave(&self, n: DVec3, h: f64) -> Wave {
        match *self {
            Track::Turn { o, p, s } => Wave::Turn {
                a: n.dot(o) - h,
                b: n.dot(p),
                c: n.dot(s),
            },
            Track::Slide { o, t } => Wave::Slide {
                a: n.dot(o) - h,
                b: n.dot(t),
            },
        }
    }

    /// The box `(min, max)` of the point's way over `stretch`.
    pub fn bounds(&self, stretch: &Stretch) -> (DVec3, DVec3) {
        let axes = [DVec3::X, DVec3::Y, DVec3::Z];
        let max = axes.map(|e| self.wave(e, 0.0).max_on(stretch));
        let min = axes.map(|e| self.wave(e, 0.0).min_on(stretch));
        (DVec3::from_array(min), DVec3::from_array(max))
    }
}

/// The way from δ = 0 to `end`, with what every [`Wave::max_on`] needs of it
/// computed once: asked per point and face, the extremes take no
/// trigonometry.
#[derive(Clone, Copy, Debug)]
pub struct Stretch {
    pub end: f64,
    cos_end: f64,
    sin_end: f64,
    /// [`pseudo_angle`] of `end`; past every angle for a whole revolution.
    turn_end: f64,
}

impl Stretch {
    pub fn new(end: f64) -> Stretch {
        let (sin_end, cos_end) = end.sin_cos();
        let turn_end = match end >= TAU {
            true => f64::INFINITY,
            false => pseudo_angle(cos_end, sin_end),
        };
        Stretch {
            end,
            cos_end,
            sin_end,
            turn_end,
        }
    }
}

/// A number that grows with the angle of the unit vector `(c, s)` from 0 to
/// 2π (0 to 4), for ordering angles without trigonometry.
pub fn pseudo_angle(c: f64, s: f64) -> f64 {
    if s >= 0.0 { 1.0 - c } else { 3.0 + c }
}

/// `a + b cos δ + c sin δ` (a turn) or `a + b δ` (a slide).
#[derive(Clone, Copy, Debug)]
pub enum Wave {
    Turn { a: f64, b: f64, c: f64 },
    Slide { a: f64, b: f64 },
}

impl Wave {
    pub fn at(&self, d: f64) -> f64 {
        match *self {
            Wave::Turn { a, b, c } => a + b * d.cos() + c * d.sin(),
            Wave::Slide { a, b } => a + b * d,
        }
    }

    /// The largest value on `stretch`.
    pub fn max_on(&self, stretch: &Stretch) -> f64 {
        match *self {
            Wave::Turn { a, b, c } => {
                let r = (b * b + c * c).sqrt();
                // The crest, where (cos δ, sin δ) points along (b, c).
                if r > 0.0 && pseudo_angle(b / r, c / r) <= stretch.turn_end {
                    a + r
                } else {
                    (a + b).max(a + b * stretch.cos_end + c * stretch.sin_end)
                }
            }
            Wave::Slide { a, b } => a.max(a + b * stretch.end),
        }
    }

    /// The smallest value on `stretch`.
    pub fn min_on(&self, stretch: &Stretch) -> f64 {
        -self.negated().max_on(stretch)
    }

    fn negated(&self) -> Wave {
        match *self {
            Wave::Turn { a, b, c } => Wave::Turn {
                a: -a,
                b: -b,
                c: -c,
            },
            Wave::Slide { a, b } => Wave::Slide { a: -a, b: -b },
        }
    }

    /// Pushes the zeros inside `(from, to)` onto `out`, unordered.
    pub fn zeros(&self, (from, to): (f64, f64), out: &mut Vec<f64>) {
        match *self {
            Wave::Turn { a, b, c } => {
                let r = (b * b + c * c).sqrt();
                if r == 0.0 || a.abs() > r {
                    return;
                }
                let base = c.atan2(b);
                let spread = (-a / r).clamp(-1.0, 1.0).acos();
                for root in [base + spread, base - spread] {
                    let mut t = from + (root - from).rem_euclid(TAU);
                    while t < to {
                        if t > from {
                            out.push(t);
                        }
                        t += TAU;
                    }
                }
            }
            Wave::Slide { a, b } => {
                if b != 0.0 {
                    let t = -a / b;
                    if t > from && t < to {
                        out.push(t);
                    }
                }
            }
        }
    }
}

/// Whether some δ in `[from, to]` has `above(δ) > 0` and every one of
/// `inside` ≤ 0. Between consecutive zeros of all of them every sign is
/// fixed, so the zeros, the ends and one value between each two decide it.
/// `scratch` is reused for the zeros.
pub fn somewhere(
    (from, to): (f64, f64),
    above: Wave,
    inside: &[Wave],
    scratch: &mut Vec<f64>,
) -> bool {
    if from > to {
        return false;
    }
    scratch.clear();
    scratch.extend([from, to]);
    for w in std::iter::once(&above).chain(inside) {
        w.zeros((from, to), scratch);
    }
    scratch.sort_unstable_by(f64::total_cmp);
    let holds = |d: f64| above.at(d) > 0.0 && inside.iter().all(|w| w.at(d) <= 0.0);
    scratch
        .windows(2)
        .any(|w| holds(w[0]) || holds(0.5 * (w[0] + w[1])))
        || holds(to)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Dense samples of `[0, end]`, ends included.
    fn samples(end: f64) -> impl Iterator<Item = f64> {
        (0..=4000).map(move |i| end * i as f64 / 4000.0)
    }

    fn random(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    #[test]
    fn a_turns_box_and_crest_hold_every_sampled_point_and_are_reached() {
        let mut seed = 7;
        for _ in 0..300 {
            let mut v = || DVec3::new(random(&mut seed), random(&mut seed), random(&mut seed));
            let (x, u, c, n) = (v(), v().normalize(), v(), v().normalize());
            let end = 8.0 * (random(&mut seed) + 1.0);
            for track in [Track::turn(x, u, c), Track::slide(x, u)] {
                let stretch = Stretch::new(end);
                let (lo, hi) = track.bounds(&stretch);
                let wave = track.wave(n, 0.3);
                let crest = wave.max_on(&stretch);
                let mut seen = f64::NEG_INFINITY;
                for d in samples(end) {
                    let y = track.at(d);
                    assert!(y.cmpge(lo - 1e-12).all() && y.cmple(hi + 1e-12).all());
                    assert!((wave.at(d) - (n.dot(y) - 0.3)).abs() < 1e-12);
                    seen = seen.max(wave.at(d));
                }
                assert!(
                    seen <= crest + 1e-12 && seen >= crest - 1e-5,
                    "{seen} {crest}"
                );
                let later = track.from(0.7);
                assert!(later.at(0.3).distance(track.at(1.0)) < 1e-12);
            }
        }
    }

    #[test]
    fn somewhere_agrees_with_dense_sampling() {
        let mut seed = 11;
        let mut scratch = Vec::new();
        let (mut yes, mut no) = (0, 0);
        for _ in 0..2000 {
            let turn = random(&mut seed) > 0.0;
            let mut w = |turn: bool| {
                let (a, b, c) = (random(&mut seed), random(&mut seed), random(&mut seed));
                if turn {
                    Wave::Turn { a, b, c }
                } else {
                    Wave::Slide { a, b }
                }
            };
            let (above, inside) = (w(turn), [w(turn), w(turn)]);
            let end = 7.0 * (random(&mut seed) + 1.0);
            let found = somewhere((0.0, end), above, &inside, &mut scratch);
            let sampled =
                samples(end).any(|d| above.at(d) > 1e-9 && inside.iter().all(|i| i.at(d) <= -1e-9));
            // Dense samples can only miss a sliver, never see what is not there.
            assert!(found || !sampled);
            if found { yes += 1 } else { no += 1 }
        }
        assert!(yes > 100 && no > 100, "{yes} {no}");
    }

    #[test]
    fn the_zeros_of_a_turn_repeat_every_revolution() {
        // cos δ − ½: zeros at ±π/3 + 2πk.
        let w = Wave::Turn {
            a: -0.5,
            b: 1.0,
            c: 0.0,
        };
        let mut out = Vec::new();
        w.zeros((0.0, 2.0 * TAU), &mut out);
        out.sort_unstable_by(f64::total_cmp);
        let third = std::f64::consts::FRAC_PI_3;
        let want = [third, TAU - third, TAU + third, 2.0 * TAU - third];
        assert_eq!(out.len(), 4);
        for (g, w) in out.iter().zip(want) {
            assert!((g - w).abs() < 1e-12);
        }
        out.clear();
        w.zeros((1.5, 9.0), &mut out);
        let first = out.iter().copied().reduce(f64::min).unwrap();
        assert!((first - (TAU - third)).abs() < 1e-12);
    }
}
