//! Whether two posed triangle meshes can meet within some joint travel, for
//! conservative advancement: a pair whose surfaces are `d` apart cannot touch
//! before the points facing each other have moved `d`, so its exact test can
//! wait until then.
//!
//! The bound is local: a node of the moving mesh is charged only the speed of
//! its own points ([`Motion`]), so a hinge pin turning in its bore, a knob on
//! its shaft or a flap along its fold line earn long jumps even though the far
//! edge of the same part moves fast. Only node pairs that could meet within the
//! travel are opened, so the cost follows the geometry near the pair's closest
//! approach. Leaf pairs get the exact triangle–triangle distance in f64.
//!
//! Two bounds hold for any travel when one part stands still and the other
//! moves through one joint: a gap along a direction the motion does not cross
//! ([`Across`]), and, for a turn, a gap between the two parts' ranges of
//! distance from the axis and height along it ([`Revolve`]).

use super::exact::{BoxFrame, LeafTriangles, triangles_intersect};
use super::speed::{ChainJoint, point_speed};
use glam::{DAffine3, DVec3, Vec3};
use rapier3d::parry::bounding_volume::Aabb;
use rapier3d::parry::shape::TriMesh;

/// How a moving link's points move with the swept joint, in the link's own
/// frame (world units): the chain of joints that follow the sweep above it.
#[derive(Clone, Debug)]
pub struct Motion {
    pub chain: Vec<ChainJoint>,
    /// One asset unit in world units.
    pub unit: f64,
    /// Bound on the swept joint's travel.
    pub span: f64,
}

impl Motion {
    /// Bound on the speed of point `p` of the link (link frame, world units).
    pub fn point_speed(&self, p: DVec3) -> f64 {
        point_speed(&self.chain, p, self.unit, self.span)
    }

    /// Bound on the speed (world units per unit of joint travel) of every point
    /// of a box in the link frame. One joint: the speed is convex in the point,
    /// so its largest value is at a corner. Longer chains: the speed at the
    /// centre plus the half diagonal times the Lipschitz constant of
    /// [`point_speed`] (each revolute term is a distance, 1-Lipschitz, times its gain).
    fn box_speed(&self, mins: Vec3, maxs: Vec3) -> f64 {
        if let [joint] = self.chain.as_slice() {
            if !joint.rotational {
                return joint.gain * self.unit;
            }
            // The distance from the axis, squared, is convex: its largest value
            // over the box is at a corner, built from one corner's offset and
            // the three projected edges (one square root, not eight).
            let (lo, hi) = (mins.as_dvec3(), maxs.as_dvec3());
            let flat = |v: DVec3| v - joint.axis * v.dot(joint.axis);
            let base = flat(lo - joint.origin);
            let size = hi - lo;
            let [ex, ey, ez] = [
                flat(DVec3::X * size.x),
                flat(DVec3::Y * size.y),
                flat(DVec3::Z * size.z),
            ];
            let mut far: f64 = 0.0;
            for i in 0..8 {
                let mut w = base;
                if i & 1 != 0 {
                    w += ex;
                }
                if i & 2 != 0 {
                    w += ey;
                }
                if i & 4 != 0 {
                    w += ez;
                }
                far = far.max(w.length_squared());
            }
            return joint.gain * far.sqrt();
        }
        let centre = ((mins + maxs) * 0.5).as_dvec3();
        let half = ((maxs - mins) * 0.5).as_dvec3().length();
        let lipschitz: f64 = self
            .chain
            .iter()
            .filter(|j| j.rotational)
            .map(|j| j.gain)
            .sum();
        point_speed(&self.chain, centre, self.unit, self.span) + lipschitz * half
    }
}

/// For a pair where one mesh stands still and the other moves through one joint:
/// a moving point's motion along a direction `n` fixed with the still mesh is at
/// most `|n × axis|` of its speed for a turn, `|n · axis|` for a slide. A gap
/// along `n` that this motion cannot close keeps two parts apart however fast
/// they slide past each other: a flap's edge along its neighbour's side, a knob
/// turning flush on its panel, a drawer along its carcass. The directions tried
/// are the still mesh's frame axes (its boxes') and the still triangle's normal.
/// When the search goes one way only ([`Onward`]), a part moving away from one
/// it rests on (a door opening off its frame) is also apart for as long as its
/// own turn or slide does not bring it back across the gap.
struct Across {
    /// Whether `a` is the still mesh.
    still_a: bool,
    rotational: bool,
    /// The joint's unit axis, in `a`'s frame and in the still mesh's.
    axis_in_a: DVec3,
    axis_in_still: DVec3,
    /// The still mesh's frame axes, in `a`'s frame.
    still_axes_in_a: [DVec3; 3],
    /// When the joint moves one way only: the motion, for how far a point can
    /// move along a direction over the travel.
    onward: Option<Onward>,
}

/// The joint's motion one way (`sign` of joint travel, up to `travel`), with
/// its axis through `origin` in the mover's frame and in `a`'s; `unit`: how far
/// a slide moves per unit of travel.
struct Onward {
    sign: f64,
    travel: f64,
    unit: f64,
    origin: DVec3,
    axis: DVec3,
    origin_in_a: DVec3,
    /// The still mesh's frame axes in the mover's frame.
    still_axes_in_mover: [DVec3; 3],
    /// cos and sin of `travel`, for turns.
    end: (f64, f64),
}

impl Onward {
    /// How far the points `ps` reach along unit `n` over the travel beyond the
    /// farthest of them now: each point's farthest position along `n` is at
    /// most where it is plus its own [`Onward::advance`], and a box's points
    /// reach no farther than its corners do (the motion is linear in the point).
    fn beyond(&self, rotational: bool, ps: &[DVec3], frame: (DVec3, DVec3), n: DVec3) -> f64 {
        let (axis, origin) = frame;
        let now = ps
            .iter()
            .map(|p| p.dot(n))
            .fold(f64::NEG_INFINITY, f64::max);
        let then = ps
            .iter()
            .map(|&p| p.dot(n) + self.advance(rotational, p, axis, origin, n))
            .fold(f64::NEG_INFINITY, f64::max);
        (then - now).max(0.0)
    }

    /// The farthest point `p` (about `origin`, along `axis`) moves along unit
    /// `n` over the travel (0 when it only moves away).
    fn advance(&self, rotational: bool, p: DVec3, axis: DVec3, origin: DVec3, n: DVec3) -> f64 {
        if !rotational {
            return (self.sign * n.dot(axis)).max(0.0) * self.unit * self.travel;
        }
        // Turned by t: n·(R(t)w − w) = A(cos t − 1) + B sin t, whose peak, R − A,
        // comes at the angle of (A, B); short of it, the most is at the end.
        let w = p - origin;
        let (a, b) = (
            n.dot(w - axis * w.dot(axis)),
            self.sign * n.dot(axis.cross(w)),
        );
        let (c, s) = self.end;
        let peak_reached = if self.travel >= std::f64::consts::TAU {
            true
        } else if self.travel <= std::f64::consts::PI {
            // (A, B) within the turn from angle 0 to the travel (a convex wedge).
            b >= 0.0 && a * s - b * c >= 0.0
        } else {
            // Not within the wedge from the travel to a full turn.
            !(b < 0.0 && a * s - b * c < 0.0)
        };
        if peak_reached {
            a.hypot(b) - a
        } else {
            (a * (c - 1.0) + b * s).max(0.0)
        }
    }
}

/// A turn about one fixed line keeps every point at its distance from the
/// line and its height along it, so two sets whose ranges of those are apart
/// never meet, however far the turn goes: a knob in its bore, a wheel on its
/// axle, a pin in its knuckles. Boxes of either mesh are measured in their own
/// frame against the line there.
struct Revolve {
    /// The line (a point, a unit direction) in `a`'s frame and in `b`'s.
    lines: [(DVec3, DVec3); 2],
}

impl Revolve {
    fn new(ab: &DAffine3, motion: [Option<&Motion>; 2]) -> Option<Revolve> {
        let (mover, in_a) = match motion {
            [Some(m), None] => (m, true),
            [None, Some(m)] => (m, false),
            _ => return None,
        };
        let [joint] = mover.chain.as_slice() else {
            return None;
        };
        if !joint.rotational {
            return None;
        }
        let own = (joint.origin, joint.axis.try_normalize()?);
        // `ab` carries `b`'s frame into `a`'s.
        let other = match in_a {
            true => ab.inverse(),
            false => *ab,
        };
        let carried = (
            other.transform_point3(own.0),
            other.transform_vector3(own.1).try_normalize()?,
        );
        Some(Revolve {
            lines: match in_a {
                true => [own, carried],
                false => [carried, own],
            },
        })
    }

    /// The ranges of distance from the line and height along it of the points
    /// of box `bx` (a ball round it bounds the distance, its projection the height).
    fn ranges((o, u): (DVec3, DVec3), bx: &Aabb) -> [[f64; 2]; 2] {
        let (lo, hi) = (bx.mins.as_dvec3(), bx.maxs.as_dvec3());
        let (c, half) = ((lo + hi) * 0.5, (hi - lo) * 0.5);
        let w = c - o;
        let z = w.dot(u);
        let along = half.dot(u.abs());
        let rho = (w - u * z).length();
        let r = half.length();
        [[(rho - r).max(0.0), rho + r], [z - along, z + along]]
    }

    /// The same for triangle `t`, exactly: the distance is convex, so largest
    /// at a corner and smallest where the triangle laid flat along the line
    /// comes nearest to it.
    fn triangle_ranges((o, u): (DVec3, DVec3), t: &[DVec3; 3]) -> [[f64; 2]; 2] {
        let z = t.map(|c| (c - o).dot(u));
        let flat: [DVec3; 3] = std::array::from_fn(|k| t[k] - o - u * z[k]);
        let far = flat.iter().map(|f| f.length()).fold(0.0, f64::max);
        let near = flat_distance(&flat, u);
        [
            [near, far],
            [
                z.iter().copied().fold(f64::INFINITY, f64::min),
                z.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            ],
        ]
    }

    /// Whether boxes `ba` (of `a`) and `bb` (of `b`) stay more than `slack`
    /// apart through any turn.
    fn apart(&self, ba: &Aabb, bb: &Aabb, slack: f64) -> bool {
        ranges_apart(
            Self::ranges(self.lines[0], ba),
            Self::ranges(self.lines[1], bb),
            slack,
        )
    }

    /// The same for two triangles, both in `a`'s frame.
    fn triangles_apart(&self, ta: &[DVec3; 3], tb: &[DVec3; 3], slack: f64) -> bool {
        let line = self.lines[0];
        ranges_apart(
            Self::triangle_ranges(line, ta),
            Self::triangle_ranges(line, tb),
            slack,
        )
    }
}

/// Two points are at least as far apart as the hypotenuse of the gaps between
/// their distances from a line and between their heights along it.
fn ranges_apart([ra, za]: [[f64; 2]; 2], [rb, zb]: [[f64; 2]; 2], slack: f64) -> bool {
    let gap = |x: [f64; 2], y: [f64; 2]| (x[0] - y[1]).max(y[0] - x[1]).max(0.0);
    gap(ra, rb).hypot(gap(za, zb)) > slack
}

/// Distance from the origin to triangle `f`, which lies in the plane through
/// the origin normal to unit `u`.
fn flat_distance(f: &[DVec3; 3], u: DVec3) -> f64 {
    // Inside: the origin is on the same side of every edge (or the triangle
    // is degenerate, and its edges decide).
    let sides = [0, 1, 2].map(|k| u.dot(f[k].cross(f[(k + 1) % 3])));
    if sides.iter().all(|&s| s > 0.0) || sides.iter().all(|&s| s < 0.0) {
        return 0.0;
    }
    (0..3)
        .map(|k| {
            let (p, q) = (f[k], f[(k + 1) % 3]);
            let e = q - p;
            let s = (-p.dot(e) / e.length_squared().max(f64::MIN_POSITIVE)).clamp(0.0, 1.0);
            (p + e * s).length()
        })
        .fold(f64::INFINITY, f64::min)
}

impl Across {
    fn new(ab: &DAffine3, motion: [Option<&Motion>; 2], way: Option<(f64, f64)>) -> Option<Across> {
        let (still_a, mover) = match motion {
            [None, Some(m)] => (true, m),
            [Some(m), None] => (false, m),
            _ => return None,
        };
        let [joint] = mover.chain.as_slice() else {
            return None;
        };
        // Each Motion is in its own mesh's frame.
        let (axis_in_a, axis_in_still) = match still_a {
            true => (
                ab.transform_vector3(joint.axis),
                ab.transform_vector3(joint.axis),
            ),
            false => (joint.axis, ab.inverse().transform_vector3(joint.axis)),
        };
        let still_axes_in_a = match still_a {
            true => [DVec3::X, DVec3::Y, DVec3::Z],
            false => [DVec3::X, DVec3::Y, DVec3::Z].map(|e| ab.transform_vector3(e)),
        };
        let axis = joint.axis.normalize_or_zero();
        // One way only for the swept joint itself: a follower's turn can have
        // either sign.
        let onward = way.filter(|_| joint.gain == 1.0).map(|(sign, travel)| {
            let (to_a, still_to_mover) = match still_a {
                true => (*ab, ab.inverse()),
                false => (DAffine3::IDENTITY, *ab),
            };
            Onward {
                sign,
                travel,
                unit: mover.unit,
                origin: joint.origin,
                axis,
                origin_in_a: to_a.transform_point3(joint.origin),
                still_axes_in_mover: [DVec3::X, DVec3::Y, DVec3::Z]
                    .map(|e| still_to_mover.transform_vector3(e).normalize_or_zero()),
                end: (travel.cos(), travel.sin()),
            }
        });
        Some(Across {
            still_a,
            rotational: joint.rotational,
            axis_in_a: axis_in_a.normalize_or_zero(),
            axis_in_still: axis_in_still.normalize_or_zero(),
            still_axes_in_a,
            onward,
        })
    }

    /// The share of a point's speed that can move it along unit `n`, given with
    /// the axis `axis` in the same frame.
    fn share(&self, n: DVec3, axis: DVec3) -> f64 {
        match self.rotational {
            true => n.cross(axis).length(),
            false => n.dot(axis).abs(),
        }
    }

    /// Whether the node boxes `ba` (of `a`) and `bb` (of `b`) stay apart along an
    /// axis of the still mesh's frame while the mover's points travel at most
    /// `reach`, or, with [`Onward`], as far as their own turn or slide takes them.
    fn boxes_apart(
        &self,
        frames: (&BoxFrame, &BoxFrame),
        (ba, bb): (&Aabb, &Aabb),
        slack: f32,
        reach: f64,
    ) -> bool {
        let ((below, above), mover) = match self.still_a {
            true => (frames.0.signed_gaps(ba, bb), bb),
            false => (frames.1.signed_gaps(bb, ba), ba),
        };
        let unit = [DVec3::X, DVec3::Y, DVec3::Z];
        (0..3).any(|k| {
            // `below`: the mover lies below the still box along axis k, and closes
            // the gap moving up it.
            let (g, up) = match below[k] > 0.0 {
                true => (below[k] - slack, 1.0),
                false => (above[k] - slack, -1.0),
            };
            if g <= 0.0 {
                return false;
            }
            let g = g as f64;
            // Either way first: it costs a product, the way onward a turn per corner.
            g > reach * self.share(unit[k], self.axis_in_still)
                || self.onward.as_ref().is_some_and(|on| {
                    let n = up * on.still_axes_in_mover[k];
                    g > on.beyond(self.rotational, &corners(mover), (on.axis, on.origin), n)
                })
        })
    }

    /// Whether triangles `ta` (of `a`) and `tb` (of `b`, both in `a`'s frame) stay
    /// apart along the still triangle's normal or an axis of the still frame while
    /// the mover's points travel `reach` at most.
    fn triangles_apart(&self, ta: &[DVec3; 3], tb: &[DVec3; 3], reach: f64) -> bool {
        let still = if self.still_a { ta } else { tb };
        let normal = (still[1] - still[0])
            .cross(still[2] - still[0])
            .normalize_or_zero();
        let mover = if self.still_a { tb } else { ta };
        std::iter::once(normal)
            .chain(self.still_axes_in_a)
            .filter(|n| *n != DVec3::ZERO)
            .any(|n| {
                let (gap, b_above) = separation_sided(ta, tb, n);
                gap > reach * self.share(n, self.axis_in_a)
                    || self.onward.as_ref().is_some_and(|on| {
                        // The mover closes the gap moving towards the still triangle.
                        let toward = if b_above != self.still_a { n } else { -n };
                        let frame = (self.axis_in_a, on.origin_in_a);
                        gap > on.beyond(self.rotational, mover, frame, toward)
                    })
            })
    }
}

/// The eight corners of `b`.
fn corners(b: &Aabb) -> [DVec3; 8] {
    let (lo, hi) = (b.mins.as_dvec3(), b.maxs.as_dvec3());
    std::array::from_fn(|i| {
        DVec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        )
    })
}

/// How far apart the extents of two triangles are along unit `n` (negative when
/// they overlap), less the rounding of the projections, and whether `t2` lies on
/// the `+n` side of `t1`.
fn separation_sided(t1: &[DVec3; 3], t2: &[DVec3; 3], n: DVec3) -> (f64, bool) {
    let span = |t: &[DVec3; 3]| {
        let k = t.map(|p| p.dot(n));
        (k[0].min(k[1]).min(k[2]), k[0].max(k[1]).max(k[2]))
    };
    let ((a0, a1), (b0, b1)) = (span(t1), span(t2));
    let rounding = 1e-12 * (1.0 + a0.abs().max(a1.abs()).max(b0.abs()).max(b1.abs()));
    ((b0 - a1).max(a0 - b1) - rounding, b0 - a1 >= a0 - b1)
}

/// Whether `a` posed at `pa` and `b` at `pb` certainly stay apart while the
/// swept joint travels `travel` either way, or with `onward` (the sign of the
/// joint's motion) that way only, each mesh moving as its `Motion` says (`None`:
/// it does not move). Never true for meshes that touch.
pub fn meshes_apart(
    a: &TriMesh,
    pa: &DAffine3,
    b: &TriMesh,
    pb: &DAffine3,
    travel: f64,
    motion: [Option<&Motion>; 2],
    onward: Option<f64>,
) -> bool {
    let ab = pa.inverse() * *pb;
    let (b_in_a, a_in_b) = (BoxFrame::new(&ab), BoxFrame::new(&ab.inverse()));
    // The f32 box transforms round; shrinking every box gap by this keeps the
    // pruning conservative (as the slack does in `meshes_intersect`).
    let slack = 1e-3
        + 1e-6 * (a.local_aabb().half_extents().length() + b.local_aabb().half_extents().length());
    let reach = |ba: &Aabb, bb: &Aabb| {
        let speed =
            |m: Option<&Motion>, bx: &Aabb| m.map_or(0.0, |m| m.box_speed(bx.mins, bx.maxs));
        travel * (speed(motion[0], ba) + speed(motion[1], bb))
    };
    let across = Across::new(&ab, motion, onward.map(|sign| (sign, travel)));
    let revolve = Revolve::new(&ab, motion);
    let mut leaves = LeafTriangles::new(a, b, ab);
    let near = a.bvh().leaf_pairs(b.bvh(), |na, nb| {
        let (ba, bb) = (na.aabb(), nb.aabb());
        let gap = b_in_a.box_gap(&ba, &bb).max(a_in_b.box_gap(&bb, &ba)) - slack;
        let d = reach(&ba, &bb);
        // A large triangle's box meets much of a dense mesh; its plane keeps
        // only the band within reach (as in `meshes_intersect`).
        let (sa, sb) = (ba.extents().length_squared(), bb.extents().length_squared());
        // Cheapest first: the turn's ranges only for what the rest lets through.
        (gap as f64) < d
            && across
                .as_ref()
                .is_none_or(|x| !x.boxes_apart((&b_in_a, &a_in_b), (&ba, &bb), slack, d))
            && na
                .leaf_data()
                .filter(|_| sa > 4.0 * sb)
                .is_none_or(|ia| b_in_a.near_plane(&bb, a, ia, slack, d as f32))
            && nb
                .leaf_data()
                .filter(|_| sb > 4.0 * sa)
                .is_none_or(|ib| a_in_b.near_plane(&ba, b, ib, slack, d as f32))
            && revolve
                .as_ref()
                .is_none_or(|r| !r.apart(&ba, &bb, slack as f64))
    });
    for (ia, ib) in near {
        let ((ta, la, ha), (tb, lb, hb)) = leaves.get(ia, ib);
        let d = reach(&a.triangle(ia).local_aabb(), &b.triangle(ib).local_aabb());
        let box_gap = (la - hb).max(lb - ha).max(DVec3::ZERO).length();
        if box_gap < d
            && !triangles_apart(&ta, &tb, d)
            && across
                .as_ref()
                .is_none_or(|x| !x.triangles_apart(&ta, &tb, d))
            && revolve
                .as_ref()
                .is_none_or(|r| !r.triangles_apart(&ta, &tb, slack as f64))
        {
            return false;
        }
    }
    true
}

/// Whether `a` posed at `pa` and `b` at `pb` come within `d` of each other
/// (touching or crossing included): the rest-pair test, where parts a hair
/// apart (the shared refrigerator's door, 10 µm above its body) count as
/// touching, as fcl's own contact test reports them.
pub fn meshes_within(a: &TriMesh, pa: &DAffine3, b: &TriMesh, pb: &DAffine3, d: f64) -> bool {
    let ab = pa.inverse() * *pb;
    let (b_in_a, a_in_b) = (BoxFrame::new(&ab), BoxFrame::new(&ab.inverse()));
    let slack = 1e-3
        + 1e-6 * (a.local_aabb().half_extents().length() + b.local_aabb().half_extents().length());
    let mut leaves = LeafTriangles::new(a, b, ab);
    let near = a.bvh().leaf_pairs(b.bvh(), |na, nb| {
        let (ba, bb) = (na.aabb(), nb.aabb());
        let gap = b_in_a.box_gap(&ba, &bb).max(a_in_b.box_gap(&bb, &ba)) - slack;
        (gap as f64) <= d
    });
    for (ia, ib) in near {
        let ((ta, la, ha), (tb, lb, hb)) = leaves.get(ia, ib);
        let box_gap = (la - hb).max(lb - ha).max(DVec3::ZERO).length();
        if box_gap <= d && triangle_distance(&ta, &tb) <= d {
            return true;
        }
    }
    false
}

/// Whether two closed triangles are at least `d` apart. The gap between
/// their extents along either one's normal bounds the distance from below and
/// decides most neighbouring faces (flush panels, a part beside its frame)
/// without the fifteen feature distances.
pub fn triangles_apart(t1: &[DVec3; 3], t2: &[DVec3; 3], d: f64) -> bool {
    let separated_along = |n: DVec3| {
        let len = n.length();
        if len <= f64::MIN_POSITIVE || !len.is_finite() {
            return false;
        }
        separation_sided(t1, t2, n / len).0 >= d
    };
    let normal = |t: &[DVec3; 3]| (t[1] - t[0]).cross(t[2] - t[0]);
    separated_along(normal(t1)) || separated_along(normal(t2)) || triangle_distance(t1, t2) >= d
}

/// Distance between two closed triangles: 0 if they meet, else the least of the
/// six vertex–triangle and nine edge–edge distances (where disjoint triangles
/// attain their minimum).
pub fn triangle_distance(t1: &[DVec3; 3], t2: &[DVec3; 3]) -> f64 {
    if triangles_intersect(t1, t2) {
        return 0.0;
    }
    let mut d2 = f64::INFINITY;
    for p in t1 {
        d2 = d2.min((closest_on_triangle(*p, t2) - *p).length_squared());
    }
    for p in t2 {
        d2 = d2.min((closest_on_triangle(*p, t1) - *p).length_squared());
    }
    for i in 0..3 {
        for j in 0..3 {
            let (p, q) = segment_closest(t1[i], t1[(i + 1) % 3], t2[j], t2[(j + 1) % 3]);
            d2 = d2.min((p - q).length_squared());
        }
    }
    d2.sqrt()
}

/// The point of triangle `t` closest to `p` (by Voronoi regions of its vertices,
/// edges and face; degenerate triangles fall through to their edges).
fn closest_on_triangle(p: DVec3, t: &[DVec3; 3]) -> DVec3 {
    let [a, b, c] = *t;
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = va + vb + vc;
    if denom.abs() <= f64::MIN_POSITIVE || !denom.is_finite() {
        // No face to project on: the nearest of the three edges.
        return [(a, b), (b, c), (c, a)]
            .into_iter()
            .map(|(s, e)| segment_closest(p, p, s, e).1)
            .min_by(|x, y| {
                (*x - p)
                    .length_squared()
                    .total_cmp(&(*y - p).length_squared())
            })
            .unwrap_or(a);
    }
    a + ab * (vb / denom) + ac * (vc / denom)
}

/// Closest points of segments `p1 q1` and `p2 q2` (either may be a point).
fn segment_closest(p1: DVec3, q1: DVec3, p2: DVec3, q2: DVec3) -> (DVec3, DVec3) {
    let (d1, d2, r) = (q1 - p1, q2 - p2, p1 - p2);
    let (a, e, f) = (d1.length_squared(), d2.length_squared(), d2.dot(r));
    let tiny = 1e-300;
    let (s, t) = if a <= tiny && e <= tiny {
        (0.0, 0.0)
    } else if a <= tiny {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(r);
        if e <= tiny {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = d1.dot(d2);
            let denom = a * e - b * b;
            let mut s = if denom > 0.0 {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    (p1 + d1 * s, p2 + d2 * t)
}

#[cfg(test)]
mod tests {
    use super::super::exact::t;
    use super::*;

    #[test]
    fn triangle_distances_match_closed_forms() {
        let base = t([0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]);
        // Vertex above the face.
        let above = t([0.5, 0.5, 1.5], [0.5, 0.5, 3.0], [1.0, 0.2, 3.0]);
        assert!((triangle_distance(&base, &above) - 1.5).abs() < 1e-12);
        // Crossing edges 0.25 apart: x-axis edge vs a skew edge above it.
        let skew = t([1.0, -1.0, 0.25], [1.0, 1.0, 0.25], [1.0, 0.0, 5.0]);
        assert!((triangle_distance(&base, &skew) - 0.25).abs() < 1e-12);
        // Beside the hypotenuse, in plane: distance from (2,2,0) to x+y=2 is √2.
        let side = t([2.0, 2.0, 0.0], [3.0, 2.0, 0.0], [2.0, 3.0, 0.0]);
        assert!((triangle_distance(&base, &side) - 2f64.sqrt()).abs() < 1e-12);
        // Crossing triangles.
        let cross = t([0.5, 0.5, -1.0], [0.5, 0.5, 1.0], [1.0, 0.2, 1.0]);
        assert_eq!(triangle_distance(&base, &cross), 0.0);
    }

    #[test]
    fn within_is_distance_at_most_d_touching_included() {
        use crate::mesh::primitive::cuboid;
        let m = cuboid(glam::Vec3::splat(1.0));
        let a = TriMesh::new(m.vertices.clone(), m.triangles.clone()).unwrap();
        let b = TriMesh::new(m.vertices, m.triangles).unwrap();
        let pa = DAffine3::IDENTITY;
        for gap in [0.0, 1e-6, 0.01, 0.3] {
            let pb = DAffine3::from_translation(DVec3::new(1.0 + gap, 0.3, 0.0));
            assert!(
                meshes_within(&a, &pa, &b, &pb, gap * 1.001 + 1e-12),
                "gap {gap}"
            );
            if gap > 0.0 {
                assert!(!meshes_within(&a, &pa, &b, &pb, gap * 0.999), "gap {gap}");
            }
        }
    }

    #[test]
    fn boxes_are_apart_by_their_gap_and_no_more() {
        let (a, b) = (mesh(glam::Vec3::splat(2.0)), mesh(glam::Vec3::splat(1.0)));
        let pa = DAffine3::IDENTITY;
        // b slides along x at unit speed: `travel` is then a distance.
        let slide = one_joint(DVec3::ZERO, DVec3::X, false, 1.0);
        let moving = [None, Some(&slide)];
        for gap in [0.01, 0.3, 2.0] {
            let pb = DAffine3::from_translation(DVec3::new(1.5 + gap, 0.2, -0.1));
            assert!(
                meshes_apart(&a, &pa, &b, &pb, gap * 0.999, moving, None),
                "gap {gap}"
            );
            assert!(
                !meshes_apart(&a, &pa, &b, &pb, gap * 1.001, moving, None),
                "gap {gap}"
            );
        }
        let touching = DAffine3::from_translation(DVec3::new(1.5, 0.0, 0.0));
        assert!(!meshes_apart(&a, &pa, &b, &touching, 1e-9, moving, None));
        // Turned 45° about z, edge towards a: that edge is 0.5·√2 from b's centre,
        // and sliding along its own x it nears a's face at 1/√2 per unit of travel.
        let turn = DAffine3::from_translation(DVec3::new(2.0, 0.0, 0.0))
            * DAffine3::from_rotation_z(std::f64::consts::FRAC_PI_4);
        let gap = (1.0 - 0.5 * 2f64.sqrt()) * 2f64.sqrt();
        assert!(meshes_apart(&a, &pa, &b, &turn, gap * 0.999, moving, None));
        assert!(!meshes_apart(&a, &pa, &b, &turn, gap * 1.001, moving, None));
    }

    /// A box of edge lengths `size` about the origin.
    fn mesh(size: glam::Vec3) -> TriMesh {
        let m = crate::mesh::primitive::cuboid(size);
        TriMesh::new(m.vertices, m.triangles).unwrap()
    }

    /// One joint of gain 1 in asset units of 1 (a turn when `rotational`, else
    /// a slide), `origin` and `axis` in the moving link's frame.
    fn one_joint(origin: DVec3, axis: DVec3, rotational: bool, span: f64) -> Motion {
        Motion {
            chain: vec![ChainJoint {
                origin,
                axis,
                rotational,
                gain: 1.0,
            }],
            unit: 1.0,
            span,
        }
    }

    /// A 1 × 1 flap hinged on the x axis beside a wall whose face (normal x) is
    /// 0.01 from the flap's side: turning about x, the flap's points move in planes
    /// x = const, so no travel closes the gap, though its far edge moves at 1 per
    /// radian. Turned about z instead, the same gap lasts 0.01 rad; slid along y
    /// (a drawer along its carcass) it lasts any distance, slid along x 0.01.
    #[test]
    fn a_flap_turning_or_sliding_along_a_wall_is_apart_however_far_it_goes() {
        // The flap spans x in [-0.5, 0.5], y in [0, 1], z in [-0.01, 0.01].
        let flap = mesh(glam::Vec3::new(1.0, 1.0, 0.02));
        let flap_at = DAffine3::from_translation(DVec3::new(0.0, 0.5, 0.0));
        let wall = mesh(glam::Vec3::new(0.1, 3.0, 3.0));
        let wall_at = DAffine3::from_translation(DVec3::new(0.56, 0.0, 0.0));
        // The hinge, in the flap's frame: its edge at y = 0.
        let joint = |axis: DVec3, rotational: bool| {
            one_joint(DVec3::new(0.0, -0.5, 0.0), axis, rotational, 4.0)
        };
        let apart = |m: &Motion, travel: f64| {
            meshes_apart(
                &flap,
                &flap_at,
                &wall,
                &wall_at,
                travel,
                [Some(m), None],
                None,
            ) && meshes_apart(
                &wall,
                &wall_at,
                &flap,
                &flap_at,
                travel,
                [None, Some(m)],
                None,
            )
        };
        let along_x = joint(DVec3::X, true);
        assert!(apart(&along_x, 3.0));
        let about_z = joint(DVec3::Z, true);
        // The corner nearest the wall is √(0.5² + 1²) from the z axis.
        assert!(apart(&about_z, 0.0099 / 1.25f64.sqrt()));
        assert!(!apart(&about_z, 0.0101));
        assert!(apart(&joint(DVec3::Y, false), 3.0));
        assert!(apart(&joint(DVec3::X, false), 0.0099));
        assert!(!apart(&joint(DVec3::X, false), 0.0101));
    }

    /// A flap hinged on the z axis, x in [0, 1], its face 0.01 below a stop
    /// (y from 0.02): turning +z it meets the stop at once (its tip rises at
    /// 1 per radian), turning −z it swings away, and round the other side it
    /// comes back to the stop only past 3π/2. Either way at once, only
    /// the gap at the tip's speed is proven.
    #[test]
    fn a_flap_turning_away_from_its_stop_is_apart_until_it_comes_round() {
        let flap = mesh(glam::Vec3::new(1.0, 0.02, 0.5));
        let flap_at = DAffine3::from_translation(DVec3::new(0.5, 0.0, 0.0));
        let stop = mesh(glam::Vec3::new(1.0, 0.08, 0.5));
        let stop_at = DAffine3::from_translation(DVec3::new(0.5, 0.06, 0.0));
        let hinge = one_joint(DVec3::new(-0.5, 0.0, 0.0), DVec3::Z, true, 7.0);
        let apart = |travel: f64, onward: Option<f64>| {
            meshes_apart(
                &flap,
                &flap_at,
                &stop,
                &stop_at,
                travel,
                [Some(&hinge), None],
                onward,
            ) && meshes_apart(
                &stop,
                &stop_at,
                &flap,
                &flap_at,
                travel,
                [None, Some(&hinge)],
                onward,
            )
        };
        // Up to π the flap stays below the stop's underside; past π, above it but
        // beside it, which no one direction shows for its two large triangles: the
        // sweep proves that from later poses.
        assert!(apart(3.0, Some(-1.0)));
        // Past −3π/2 the flap points into the quarter the stop lies in.
        assert!(!apart(4.8, Some(-1.0)));
        assert!(!apart(0.011, Some(1.0)));
        assert!(apart(0.0099, Some(1.0)));
        assert!(!apart(0.011, None));
        assert!(apart(0.0099, None));
    }

    #[test]
    fn a_pin_turning_in_its_bore_is_charged_its_own_slow_speed() {
        // A 0.2-wide pin on the z axis, a plate 0.05 beyond its face at x = 0.1.
        let pin = mesh(glam::Vec3::new(0.2, 0.2, 1.0));
        let plate = mesh(glam::Vec3::new(0.1, 2.0, 2.0));
        let at = DAffine3::from_translation(DVec3::new(0.2, 0.0, 0.0));
        // About its own axis the pin's corners move at 0.1·√2 per radian: 0.05
        // of clearance lasts 0.35 rad. Hinged 10 away (beside the plate, so that
        // the turn carries the pin into it), the same gap lasts 5 mrad.
        let own = one_joint(DVec3::ZERO, DVec3::Z, true, 1.0);
        assert!(meshes_apart(
            &pin,
            &DAffine3::IDENTITY,
            &plate,
            &at,
            0.3,
            [Some(&own), None],
            None
        ));
        let far = one_joint(DVec3::new(0.0, -10.0, 0.0), DVec3::Z, true, 1.0);
        assert!(!meshes_apart(
            &pin,
            &DAffine3::IDENTITY,
            &plate,
            &at,
            0.3,
            [Some(&far), None],
            None
        ));
        assert!(meshes_apart(
            &pin,
            &DAffine3::IDENTITY,
            &plate,
            &at,
            0.004,
            [Some(&far), None],
            None
        ));
    }

    /// A square pin 0.2 wide turning about its own axis (its corners 0.141 from
    /// it) beside a wall: a wall 0.15 from the axis is never reached, however far
    /// it turns, though the speed bound alone would let it go only 0.06 rad; one
    /// 0.13 away is clear of the pin's faces but a corner comes round to it
    /// after 0.38 rad.
    #[test]
    fn a_pin_clears_a_wall_beyond_its_corners_circle_for_any_turn_and_no_other() {
        let pin = mesh(glam::Vec3::new(0.2, 0.2, 1.0));
        let wall = mesh(glam::Vec3::new(0.1, 2.0, 2.0));
        let own = one_joint(DVec3::ZERO, DVec3::Z, true, 1.0);
        let wall_at = |x: f64| DAffine3::from_translation(DVec3::new(x + 0.05, 0.0, 0.0));
        let apart = |x: f64, travel: f64| {
            meshes_apart(
                &pin,
                &DAffine3::IDENTITY,
                &wall,
                &wall_at(x),
                travel,
                [Some(&own), None],
                None,
            )
        };
        assert!(apart(0.15, std::f64::consts::TAU));
        assert!(apart(0.15, 100.0));
        // The same with the wall as the mover's partner the other way round.
        assert!(meshes_apart(
            &wall,
            &wall_at(0.15),
            &pin,
            &DAffine3::IDENTITY,
            100.0,
            [None, Some(&own)],
            None
        ));
        // The corner at -45° reaches x = 0.13 after 45° - acos(0.13 / 0.1414) = 0.38 rad.
        assert!(!apart(0.13, 0.4));
        assert!(apart(0.13, 0.2));
    }
}
