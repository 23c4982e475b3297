//! A lenient URDF reader that keeps source positions.
//!
//! Strict readers (urdf-rs, urdfdom) refuse files that real exporters write every
//! day: `<limit>` without effort/velocity, `<inertial mass="..."/>`. A gate has to
//! read them anyway and say what is wrong, so this reader never stops at the first
//! problem: it records a [`ParseIssue`] with the element's span and carries on with
//! the URDF default.

use super::source::Span;
use super::subject::Subject;
use glam::{DAffine3, DMat3, DQuat, DVec3};

#[derive(Clone, Debug, Default)]
pub struct Robot {
    pub name: Option<String>,
    pub span: Span,
    pub links: Vec<Link>,
    pub joints: Vec<Joint>,
}

#[derive(Clone, Debug, Default)]
pub struct Link {
    pub name: String,
    pub span: Span,
    pub inertial: Option<Inertial>,
    pub visuals: Vec<GeometryElement>,
    pub collisions: Vec<GeometryElement>,
}

#[derive(Clone, Debug, Default)]
pub struct Inertial {
    pub span: Span,
    pub origin: Pose,
    pub mass: Option<f64>,
    /// `[ixx, ixy, ixz, iyy, iyz, izz]`.
    pub inertia: Option<[f64; 6]>,
    /// Written as `<inertial mass="..."/>` (Infinigen) rather than a `<mass value>` child.
    pub mass_as_attribute: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum GeometryRole {
    Visual,
    Collision,
}

#[derive(Clone, Debug, Default)]
pub struct GeometryElement {
    pub span: Span,
    pub name: Option<String>,
    pub origin: Pose,
    pub geometry: Option<Geometry>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Geometry {
    Box {
        size: DVec3,
    },
    Cylinder {
        radius: f64,
        length: f64,
    },
    Sphere {
        radius: f64,
    },
    Capsule {
        radius: f64,
        length: f64,
    },
    Mesh {
        filename: String,
        scale: DVec3,
        span: Span,
    },
}

/// An `<origin xyz rpy>`: translation, then fixed-axis roll-pitch-yaw (Rz·Ry·Rx).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pose {
    pub xyz: DVec3,
    pub rpy: DVec3,
}

impl Pose {
    pub fn rotation(&self) -> DQuat {
        DQuat::from_rotation_z(self.rpy.z)
            * DQuat::from_rotation_y(self.rpy.y)
            * DQuat::from_rotation_x(self.rpy.x)
    }

    pub fn to_affine(&self) -> DAffine3 {
        DAffine3::from_rotation_translation(self.rotation(), self.xyz)
    }

    pub fn rotation_matrix(&self) -> DMat3 {
        DMat3::from_quat(self.rotation())
    }
}

#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum JointType {
    Fixed,
    Revolute,
    Continuous,
    Prismatic,
    Floating,
    Planar,
    #[serde(untagged)]
    Unknown(String),
}

impl JointType {
    fn parse(s: &str) -> JointType {
        match s {
            "fixed" => JointType::Fixed,
            "revolute" => JointType::Revolute,
            "continuous" => JointType::Continuous,
            "prismatic" => JointType::Prismatic,
            "floating" => JointType::Floating,
            "planar" => JointType::Planar,
            other => JointType::Unknown(other.to_string()),
        }
    }

    pub fn name(&self) -> &str {
        match self {
            JointType::Fixed => "fixed",
            JointType::Revolute => "revolute",
            JointType::Continuous => "continuous",
            JointType::Prismatic => "prismatic",
            JointType::Floating => "floating",
            JointType::Planar => "planar",
            JointType::Unknown(s) => s,
        }
    }

    /// One degree of freedom that the sweep and forward kinematics understand.
    pub fn is_single_dof(&self) -> bool {
        matches!(
            self,
            JointType::Revolute | JointType::Continuous | JointType::Prismatic
        )
    }

    pub fn is_rotational(&self) -> bool {
        matches!(self, JointType::Revolute | JointType::Continuous)
    }

    /// Types whose URDF definition requires a `<limit>` with lower/upper.
    pub fn needs_limits(&self) -> bool {
        matches!(self, JointType::Revolute | JointType::Prismatic)
    }
}

#[derive(Clone, Debug)]
pub struct Joint {
    pub name: String,
    pub span: Span,
    pub kind: JointType,
    pub parent: Option<String>,
    pub child: Option<String>,
    pub origin: Pose,
    /// The axis as written (URDF default 1 0 0); see [`Joint::unit_axis`].
    pub axis: DVec3,
    pub axis_span: Option<Span>,
    pub limit: Option<Limit>,
    pub mimic: Option<Mimic>,
    /// `<dynamics damping friction>` (viscous, N·m·s/rad or N·s/m; dry, N·m or N);
    /// URDF's default 0 for a missing attribute.
    pub dynamics: Option<Dynamics>,
}

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Dynamics {
    pub damping: f64,
    pub friction: f64,
}

impl Joint {
    /// The direction of motion. A non-unit axis is normalised, as KDL
    /// (robot_state_publisher, MoveIt) and MuJoCo do; `None` for a zero or
    /// non-finite axis.
    pub fn unit_axis(&self) -> Option<DVec3> {
        let n = self.axis.length();
        (n.is_finite() && n > 1e-12).then(|| self.axis / n)
    }

    /// `(lower, upper)` as declared, with URDF's default of 0 for a missing bound.
    pub fn declared_limits(&self) -> Option<(f64, f64)> {
        let l = self.limit.as_ref()?;
        Some((l.lower.unwrap_or(0.0), l.upper.unwrap_or(0.0)))
    }
}

#[derive(Clone, Debug, Default)]
pub struct Limit {
    pub span: Span,
    pub lower: Option<f64>,
    pub upper: Option<f64>,
    pub effort: Option<f64>,
    pub velocity: Option<f64>,
}

#[derive(Clone, Debug)]
pub struct Mimic {
    pub span: Span,
    pub joint: String,
    pub multiplier: f64,
    pub offset: f64,
}

/// Something the reader had to work around, located in the source.
#[derive(Clone, Debug, PartialEq)]
pub struct ParseIssue {
    pub kind: IssueKind,
    pub span: Span,
    pub subject: Subject,
}

#[derive(Clone, Debug, PartialEq)]
pub enum IssueKind {
    /// The document is not well-formed XML (or uses a DTD, which we refuse).
    Xml(String),
    /// The bytes are not text: not UTF-8, or binary.
    NotText(String),
    /// The root element is not `<robot>`.
    NotRobot(String),
    MissingAttribute {
        element: &'static str,
        attribute: &'static str,
    },
    MissingChild {
        element: &'static str,
        child: &'static str,
    },
    BadNumber {
        element: &'static str,
        attribute: &'static str,
        value: String,
        expected: usize,
    },
    NonFinite {
        element: &'static str,
        attribute: &'static str,
        value: String,
    },
    UnknownJointType(String),
    /// `<geometry>` without one of box/cylinder/sphere/mesh/capsule.
    EmptyGeometry,
    MassAsAttribute,
}

/// Documents nested deeper than this are refused before tree building: no real URDF
/// comes close, and it keeps recursion in every consumer bounded.
const MAX_DEPTH: usize = 256;

/// XML nodes read at most (elements, attributes' text, whitespace): about 26 per
/// link of a plain URDF, so some 190,000 links.
pub const NODES_LIMIT: u32 = 5_000_000;

pub fn parse(text: &str) -> (Option<Robot>, Vec<ParseIssue>) {
    let mut issues = Vec::new();
    if let Some(reason) = depth_exceeded(text) {
        issues.push(ParseIssue {
            kind: IssueKind::Xml(reason),
            span: Span::default(),
            subject: Subject::Robot,
        });
        return (None, issues);
    }
    let opts = roxmltree::ParsingOptions {
        allow_dtd: false,
        nodes_limit: NODES_LIMIT,
        ..roxmltree::ParsingOptions::default()
    };
    let doc = match roxmltree::Document::parse_with_options(text, opts) {
        Ok(d) => d,
        Err(e) => {
            let pos = e.pos();
            let offset = offset_of(text, pos.row as usize, pos.col as usize);
            let reason = match e {
                roxmltree::Error::DtdDetected => {
                    "document type declarations (DTD) are refused: they can expand entities without bound and URDF never needs them".to_string()
                }
                other => other.to_string(),
            };
            issues.push(ParseIssue {
                kind: IssueKind::Xml(reason),
                span: Span {
                    start: offset,
                    end: offset,
                },
                subject: Subject::Robot,
            });
            return (None, issues);
        }
    };
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        issues.push(ParseIssue {
            kind: IssueKind::NotRobot(root.tag_name().name().to_string()),
            span: span(&root),
            subject: Subject::Robot,
        });
        return (None, issues);
    }
    let mut r = Reader { issues };
    let robot = r.robot(root);
    (Some(robot), r.issues)
}

/// Cheap pre-scan for nesting depth (counts open/close tags, ignoring comments,
/// CDATA and processing instructions well enough for a bound).
fn depth_exceeded(text: &str) -> Option<String> {
    let b = text.as_bytes();
    let (mut depth, mut i) = (0usize, 0usize);
    while let Some(off) = memchr(b'<', &b[i..]) {
        i += off + 1;
        match b.get(i) {
            Some(b'/') => depth = depth.saturating_sub(1),
            Some(b'!') | Some(b'?') => {}
            Some(_) => {
                // Self-closing tags do not nest.
                let end = memchr(b'>', &b[i..]).map(|e| i + e).unwrap_or(b.len());
                if end == 0 || b.get(end - 1) != Some(&b'/') {
                    depth += 1;
                    if depth > MAX_DEPTH {
                        return Some(format!(
                            "elements are nested more than {MAX_DEPTH} levels deep; no URDF needs this"
                        ));
                    }
                }
            }
            None => {}
        }
    }
    None
}

fn memchr(c: u8, s: &[u8]) -> Option<usize> {
    s.iter().position(|&x| x == c)
}

fn offset_of(text: &str, row: usize, col: usize) -> usize {
    let mut off = 0;
    for (i, line) in text.split_inclusive('\n').enumerate() {
        if i + 1 == row {
            return off
                + line
                    .char_indices()
                    .nth(col.saturating_sub(1))
                    .map(|(o, _)| o)
                    .unwrap_or(0);
        }
        off += line.len();
    }
    text.len()
}

fn span(node: &roxmltree::Node) -> Span {
    let r = node.range();
    Span {
        start: r.start,
        end: r.end,
    }
}

pub(crate) fn children<'a, 'i>(
    node: roxmltree::Node<'a, 'i>,
    name: &'static str,
) -> impl Iterator<Item = roxmltree::Node<'a, 'i>> {
    node.children()
        .filter(move |c| c.is_element() && c.tag_name().name() == name)
}

fn child<'a, 'i>(
    node: roxmltree::Node<'a, 'i>,
    name: &'static str,
) -> Option<roxmltree::Node<'a, 'i>> {
    children(node, name).next()
}

struct Reader {
    issues: Vec<ParseIssue>,
}

impl Reader {
    fn issue(&mut self, kind: IssueKind, node: &roxmltree::Node, subject: &Subject) {
        self.issues.push(ParseIssue {
            kind,
            span: span(node),
            subject: subject.clone(),
        });
    }

    /// Reads `N` whitespace-separated numbers from an attribute. `None` when absent
    /// or unusable (an issue is recorded for the latter). Parsed into an array, not
    /// a `Vec`: a scene-scale URDF has millions of these attributes.
    fn numbers<const N: usize>(
        &mut self,
        node: &roxmltree::Node,
        element: &'static str,
        attribute: &'static str,
        subject: &Subject,
    ) -> Option<[f64; N]> {
        let raw = node.attribute(attribute)?;
        let mut v = [0.0; N];
        let mut count = 0usize;
        let mut parsed = true;
        for t in raw.split_whitespace() {
            match t.parse::<f64>() {
                Ok(x) if count < N => v[count] = x,
                Ok(_) => {}
                Err(_) => {
                    parsed = false;
                    break;
                }
            }
            count += 1;
        }
        if !parsed || count != N {
            self.issue(
                IssueKind::BadNumber {
                    element,
                    attribute,
                    value: raw.to_string(),
                    expected: N,
                },
                node,
                subject,
            );
            return None;
        }
        if !v.iter().all(|x| x.is_finite()) {
            self.issue(
                IssueKind::NonFinite {
                    element,
                    attribute,
                    value: raw.to_string(),
                },
                node,
                subject,
            );
            // Keep the value: a NaN axis must still be seen as unusable downstream.
        }
        Some(v)
    }

    fn number(
        &mut self,
        node: &roxmltree::Node,
        element: &'static str,
        attribute: &'static str,
        subject: &Subject,
    ) -> Option<f64> {
        self.numbers::<1>(node, element, attribute, subject)
            .map(|[x]| x)
    }

    fn vec3(
        &mut self,
        node: &roxmltree::Node,
        element: &'static str,
        attribute: &'static str,
        subject: &Subject,
    ) -> Option<DVec3> {
        self.numbers::<3>(node, element, attribute, subject)
            .map(DVec3::from_array)
    }

    fn required_name(
        &mut self,
        node: &roxmltree::Node,
        element: &'static str,
        subject: &Subject,
    ) -> String {
        match node.attribute("name") {
            Some(n) => n.to_string(),
            None => {
                self.issue(
                    IssueKind::MissingAttribute {
                        element,
                        attribute: "name",
                    },
                    node,
                    subject,
                );
                String::new()
            }
        }
    }

    fn robot(&mut self, node: roxmltree::Node) -> Robot {
        let mut robot = Robot {
            name: node.attribute("name").map(str::to_string),
            span: span(&node),
            ..Robot::default()
        };
        for l in children(node, "link") {
            let link = self.link(l);
            robot.links.push(link);
        }
        for j in children(node, "joint") {
            let joint = self.joint(j);
            robot.joints.push(joint);
        }
        robot
    }

    fn origin(&mut self, parent: roxmltree::Node, subject: &Subject) -> Pose {
        let Some(o) = child(parent, "origin") else {
            return Pose::default();
        };
        Pose {
            xyz: self.vec3(&o, "origin", "xyz", subject).unwrap_or_default(),
            rpy: self.vec3(&o, "origin", "rpy", subject).unwrap_or_default(),
        }
    }

    fn link(&mut self, node: roxmltree::Node) -> Link {
        let name = self.required_name(&node, "link", &Subject::Robot);
        let subject = Subject::Link(name.clone());
        let inertial = child(node, "inertial").map(|i| self.inertial(i, &subject));
        let visuals = children(node, "visual")
            .map(|v| self.geometry_element(v, &subject))
            .collect();
        let collisions = children(node, "collision")
            .map(|v| self.geometry_element(v, &subject))
            .collect();
        Link {
            name,
            span: span(&node),
            inertial,
            visuals,
            collisions,
        }
    }

    fn inertial(&mut self, node: roxmltree::Node, subject: &Subject) -> Inertial {
        let origin = self.origin(node, subject);
        let mut mass = child(node, "mass").and_then(|m| self.number(&m, "mass", "value", subject));
        let mut mass_as_attribute = false;
        if mass.is_none() && node.attribute("mass").is_some() {
            mass = self.number(&node, "inertial", "mass", subject);
            mass_as_attribute = true;
            self.issue(IssueKind::MassAsAttribute, &node, subject);
        }
        let inertia = child(node, "inertia").and_then(|i| {
            let names = ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"];
            let mut out = [0.0; 6];
            for (k, a) in names.iter().enumerate() {
                match self.number(&i, "inertia", a, subject) {
                    Some(v) => out[k] = v,
                    None => {
                        if i.attribute(*a).is_none() {
                            self.issue(
                                IssueKind::MissingAttribute {
                                    element: "inertia",
                                    attribute: a,
                                },
                                &i,
                                subject,
                            );
                        }
                        return None;
                    }
                }
            }
            Some(out)
        });
        Inertial {
            span: span(&node),
            origin,
            mass,
            inertia,
            mass_as_attribute,
        }
    }

    fn geometry_element(&mut self, node: roxmltree::Node, subject: &Subject) -> GeometryElement {
        let origin = self.origin(node, subject);
        let geometry = match child(node, "geometry") {
            None => {
                let element = if node.tag_name().name() == "visual" {
                    "visual"
                } else {
                    "collision"
                };
                self.issue(
                    IssueKind::MissingChild {
                        element,
                        child: "geometry",
                    },
                    &node,
                    subject,
                );
                None
            }
            Some(g) => self.geometry(g, subject),
        };
        GeometryElement {
            span: span(&node),
            name: node.attribute("name").map(str::to_string),
            origin,
            geometry,
        }
    }

    fn geometry(&mut self, g: roxmltree::Node, subject: &Subject) -> Option<Geometry> {
        let Some(shape) = g.children().find(|c| c.is_element()) else {
            self.issue(IssueKind::EmptyGeometry, &g, subject);
            return None;
        };
        let positive = |v: Option<f64>| v.unwrap_or(0.0);
        match shape.tag_name().name() {
            "box" => {
                let size = self.vec3(&shape, "box", "size", subject);
                if size.is_none() && shape.attribute("size").is_none() {
                    self.issue(
                        IssueKind::MissingAttribute {
                            element: "box",
                            attribute: "size",
                        },
                        &shape,
                        subject,
                    );
                }
                Some(Geometry::Box {
                    size: size.unwrap_or_default(),
                })
            }
            "cylinder" | "capsule" => {
                let is_cyl = shape.tag_name().name() == "cylinder";
                let element = if is_cyl { "cylinder" } else { "capsule" };
                let radius = self.number(&shape, element, "radius", subject);
                let length = self.number(&shape, element, "length", subject);
                for (attr, v) in [("radius", radius), ("length", length)] {
                    if v.is_none() && shape.attribute(attr).is_none() {
                        self.issue(
                            IssueKind::MissingAttribute {
                                element,
                                attribute: attr,
                            },
                            &shape,
                            subject,
                        );
                    }
                }
                let (radius, length) = (positive(radius), positive(length));
                Some(if is_cyl {
                    Geometry::Cylinder { radius, length }
                } else {
                    Geometry::Capsule { radius, length }
                })
            }
            "sphere" => {
                let radius = self.number(&shape, "sphere", "radius", subject);
                if radius.is_none() && shape.attribute("radius").is_none() {
                    self.issue(
                        IssueKind::MissingAttribute {
                            element: "sphere",
                            attribute: "radius",
                        },
                        &shape,
                        subject,
                    );
                }
                Some(Geometry::Sphere {
                    radius: positive(radius),
                })
            }
            "mesh" => {
                let Some(filename) = shape.attribute("filename") else {
                    self.issue(
                        IssueKind::MissingAttribute {
                            element: "mesh",
                            attribute: "filename",
                        },
                        &shape,
                        subject,
                    );
                    return None;
                };
                let scale = self
                    .vec3(&shape, "mesh", "scale", subject)
                    .unwrap_or(DVec3::ONE);
                Some(Geometry::Mesh {
                    filename: filename.to_string(),
                    scale,
                    span: span(&shape),
                })
            }
            _ => {
                self.issue(IssueKind::EmptyGeometry, &g, subject);
                None
            }
        }
    }

    fn joint(&mut self, node: roxmltree::Node) -> Joint {
        let name = self.required_name(&node, "joint", &Subject::Robot);
        let subject = Subject::Joint(name.clone());
        let kind = match node.attribute("type") {
            Some(t) => JointType::parse(t),
            None => {
                self.issue(
                    IssueKind::MissingAttribute {
                        element: "joint",
                        attribute: "type",
                    },
                    &node,
                    &subject,
                );
                JointType::Unknown(String::new())
            }
        };
        if let JointType::Unknown(t) = &kind
            && !t.is_empty()
        {
            self.issue(IssueKind::UnknownJointType(t.clone()), &node, &subject);
        }
        let link_ref = |r: &mut Reader, tag: &'static str| -> Option<String> {
            match child(node, tag) {
                None => {
                    r.issue(
                        IssueKind::MissingChild {
                            element: "joint",
                            child: tag,
                        },
                        &node,
                        &subject,
                    );
                    None
                }
                Some(c) => match c.attribute("link") {
                    Some(l) => Some(l.to_string()),
                    None => {
                        r.issue(
                            IssueKind::MissingAttribute {
                                element: tag,
                                attribute: "link",
                            },
                            &c,
                            &subject,
                        );
                        None
                    }
                },
            }
        };
        let parent = link_ref(self, "parent");
        let child_link = link_ref(self, "child");
        let origin = self.origin(node, &subject);
        let axis_node = child(node, "axis");
        let axis = axis_node
            .and_then(|a| self.vec3(&a, "axis", "xyz", &subject))
            .unwrap_or(DVec3::X);
        let limit = child(node, "limit").map(|l| Limit {
            span: span(&l),
            lower: self.number(&l, "limit", "lower", &subject),
            upper: self.number(&l, "limit", "upper", &subject),
            effort: self.number(&l, "limit", "effort", &subject),
            velocity: self.number(&l, "limit", "velocity", &subject),
        });
        let mimic = child(node, "mimic").and_then(|m| {
            let Some(joint) = m.attribute("joint") else {
                self.issue(
                    IssueKind::MissingAttribute {
                        element: "mimic",
                        attribute: "joint",
                    },
                    &m,
                    &subject,
                );
                return None;
            };
            Some(Mimic {
                span: span(&m),
                joint: joint.to_string(),
                multiplier: self
                    .number(&m, "mimic", "multiplier", &subject)
                    .unwrap_or(1.0),
                offset: self.number(&m, "mimic", "offset", &subject).unwrap_or(0.0),
            })
        });
        let dynamics = child(node, "dynamics").map(|d| Dynamics {
            damping: self
                .number(&d, "dynamics", "damping", &subject)
                .unwrap_or(0.0),
            friction: self
                .number(&d, "dynamics", "friction", &subject)
                .unwrap_or(0.0),
        });
        Joint {
            name,
            span: span(&node),
            kind,
            parent,
            child: child_link,
            origin,
            axis,
            axis_span: axis_node.map(|a| span(&a)),
            limit,
            mimic,
            dynamics,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_partnet_style_limits_without_effort_or_velocity() {
        let (robot, issues) = parse(
            r#"<robot name="r"><link name="a"/><link name="b"/>
            <joint name="j" type="prismatic"><parent link="a"/><child link="b"/>
            <axis xyz="0 0 0.1"/><limit lower="0" upper="0.88"/></joint></robot>"#,
        );
        let robot = robot.unwrap();
        assert!(issues.is_empty(), "{issues:?}");
        let j = &robot.joints[0];
        assert_eq!(j.declared_limits(), Some((0.0, 0.88)));
        assert!(j.limit.as_ref().unwrap().velocity.is_none());
        assert!((j.unit_axis().unwrap() - DVec3::Z).length() < 1e-12);
    }

    #[test]
    fn refuses_dtd_and_deep_nesting_without_recursing() {
        let bomb = r#"<?xml version="1.0"?><!DOCTYPE lolz [<!ENTITY lol "lol"><!ENTITY lol2 "&lol;&lol;">]><robot name="&lol2;"/>"#;
        let (r, issues) = parse(bomb);
        assert!(r.is_none());
        assert!(matches!(&issues[0].kind, IssueKind::Xml(m) if m.contains("DTD")));
        let deep =
            "<robot>".to_string() + &"<a>".repeat(100_000) + &"</a>".repeat(100_000) + "</robot>";
        let (r, issues) = parse(&deep);
        assert!(r.is_none());
        assert!(matches!(&issues[0].kind, IssueKind::Xml(m) if m.contains("nested")));
    }

    #[test]
    fn keeps_going_after_bad_numbers_and_records_where() {
        let text = "<robot name=\"r\">\n<link name=\"a\"><inertial mass=\"2\"/></link>\n<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><origin xyz=\"1 2\"/><axis xyz=\"nan 0 1\"/></joint></robot>";
        let (robot, issues) = parse(text);
        let robot = robot.unwrap();
        assert_eq!(robot.links[0].inertial.as_ref().unwrap().mass, Some(2.0));
        let kinds: Vec<_> = issues.iter().map(|i| &i.kind).collect();
        assert!(
            kinds
                .iter()
                .any(|k| matches!(k, IssueKind::MassAsAttribute))
        );
        assert!(kinds.iter().any(|k| matches!(
            k,
            IssueKind::BadNumber {
                attribute: "xyz",
                ..
            }
        )));
        assert!(kinds.iter().any(|k| matches!(
            k,
            IssueKind::NonFinite {
                element: "axis",
                ..
            }
        )));
        assert!(robot.joints[0].unit_axis().is_none());
    }
}
