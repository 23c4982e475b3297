//! COLLADA (.dae) reader over roxmltree.
//!
//! Reads `library_geometries` meshes (triangles, polylist, polygons, trifans,
//! tristrips), places them through the chosen visual scene's node hierarchy,
//! then converts to metres (`<unit meter>`) and to Z up (`<up_axis>`).
use super::{Budget, LoadedMesh, MeshError, TriMesh};
use glam::{Affine3A, Mat3, Mat4, Vec3};
use roxmltree::{Document, Node};
use std::collections::HashMap;
use std::path::Path;

/// `instance_node` can form cycles in a broken file; real scenes are a few levels deep.
const MAX_DEPTH: usize = 64;

pub fn load(bytes: &[u8], path: &Path, budget: Budget) -> Result<LoadedMesh, MeshError> {
    let text = std::str::from_utf8(bytes)
        .map_err(|e| MeshError::malformed(path, None, format!("not UTF-8 text: {e}")))?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if text.trim().is_empty() {
        return Err(MeshError::malformed(path, None, "empty file"));
    }
    let options = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    let doc = Document::parse_with_options(text, options).map_err(|e| {
        MeshError::malformed(
            path,
            Some(e.pos().row as usize),
            format!("not valid XML: {e}"),
        )
    })?;
    let root = doc.root_element();
    if root.tag_name().name() != "COLLADA" {
        return Err(MeshError::malformed(
            path,
            None,
            format!(
                "root element is <{}>, not <COLLADA>",
                root.tag_name().name()
            ),
        ));
    }
    Reader::new(&doc, path, budget).read()
}

struct Reader<'a, 'input> {
    doc: &'a Document<'input>,
    path: &'a Path,
    /// Checked before every append: instancing can place one geometry millions of
    /// times from a few lines (`instance_node` twice per level, 20 levels deep).
    budget: Budget<'a>,
    /// Nodes placed so far, against [`super::MAX_PLACEMENTS`].
    placements: usize,
    /// Elements by id. Ids should be unique, but exporters reuse one for a
    /// node and its geometry: each url is resolved to an element of the kind
    /// its reference expects.
    ids: HashMap<&'a str, Vec<Node<'a, 'input>>>,
    geometries: HashMap<&'a str, TriMesh>,
    notes: Vec<String>,
}

impl<'a, 'input> Reader<'a, 'input> {
    fn new(doc: &'a Document<'input>, path: &'a Path, budget: Budget<'a>) -> Self {
        let mut ids: HashMap<&str, Vec<Node>> = HashMap::new();
        for n in doc.descendants() {
            if let Some(id) = n.attribute("id") {
                ids.entry(id).or_default().push(n);
            }
        }
        Reader {
            doc,
            path,
            budget,
            placements: 0,
            ids,
            geometries: HashMap::new(),
            notes: Vec::new(),
        }
    }

    fn read(mut self) -> Result<LoadedMesh, MeshError> {
        let root = self.doc.root_element();
        let mut mesh = TriMesh::default();
        match self.visual_scene(root) {
            Some(scene) => {
                for node in children(scene, "node") {
                    self.place_node(node, Affine3A::IDENTITY, 0, &mut mesh)?;
                }
            }
            None => {
                let geometries: Vec<_> = root
                    .descendants()
                    .filter(|n| {
                        is(n, "geometry")
                            && n.parent().is_some_and(|p| is(&p, "library_geometries"))
                    })
                    .collect();
                for g in geometries {
                    let geometry = self.geometry(g)?;
                    self.budget
                        .admit(mesh.triangle_count() + geometry.triangle_count())?;
                    mesh.append(&geometry);
                }
            }
        }
        let to_z_up = self.asset_transform(root);
        let mesh = mesh.transformed(&to_z_up);
        Ok(LoadedMesh {
            mesh,
            notes: self.notes,
        })
    }

    /// The scene named by `scene/instance_visual_scene`, else the first one.
    fn visual_scene(&self, root: Node<'a, 'input>) -> Option<Node<'a, 'input>> {
        let chosen = children(root, "scene")
            .flat_map(|s| children(s, "instance_visual_scene"))
            .find_map(|i| self.lookup(i.attribute("url")?, &["visual_scene"]));
        chosen.or_else(|| root.descendants().find(|n| is(n, "visual_scene")))
    }

    /// `<unit meter>` scale then the rotation that brings the file's up axis to +Z.
    fn asset_transform(&mut self, root: Node) -> Affine3A {
        let asset = children(root, "asset").next();
        let meter = asset
            .and_then(|a| children(a, "unit").next())
            .and_then(|u| u.attribute("meter"))
            .and_then(|m| m.trim().parse::<f32>().ok())
            .filter(|m| m.is_finite() && *m > 0.0)
            .unwrap_or(1.0);
        let up = asset
            .and_then(|a| children(a, "up_axis").next())
            .and_then(|u| u.text())
            .map(|t| t.trim().to_ascii_uppercase())
            .unwrap_or_else(|| "Y_UP".to_string());
        let rotation = match up.as_str() {
            "Z_UP" => Affine3A::IDENTITY,
            "X_UP" => super::x_up_to_z_up(),
            other => {
                if other != "Y_UP" {
                    self.notes
                        .push(format!("unknown up_axis {other:?}; assumed Y_UP"));
                }
                super::y_up_to_z_up()
            }
        };
        if meter != 1.0 || up != "Z_UP" {
            self.notes.push(format!(
                "converted unit meter={meter} and {up} to metres, Z up"
            ));
        }
        rotation * Affine3A::from_scale(Vec3::splat(meter))
    }

    fn place_node(
        &mut self,
        node: Node<'a, 'input>,
        parent: Affine3A,
        depth: usize,
        out: &mut TriMesh,
    ) -> Result<(), MeshError> {
        if depth > MAX_DEPTH {
            return Err(self.error(
                node,
                "node hierarchy deeper than 64 levels (instance_node cycle?)",
            ));
        }
        self.placements += 1;
        if self.placements > super::MAX_PLACEMENTS {
            return Err(self.error(
                node,
                &format!(
                    "the scene places more than {} nodes (instance_node reused at every level?)",
                    super::MAX_PLACEMENTS
                ),
            ));
        }
        let world = parent * self.local_transform(node)?;
        for child in node.children().filter(Node::is_element) {
            match child.tag_name().name() {
                "node" => self.place_node(child, world, depth + 1, out)?,
                "instance_node" => {
                    let target = self.resolve(child, "instance_node", "node")?;
                    self.place_node(target, world, depth + 1, out)?;
                }
                "instance_geometry" => {
                    let g = self.resolve(child, "instance_geometry", "geometry")?;
                    let mesh = self.geometry(g)?;
                    self.append_transformed(out, &mesh, &world)?;
                }
                "instance_controller" => self.place_controller(child, &world, out)?,
                _ => {}
            }
        }
        Ok(())
    }

    /// A skinned mesh at its bind pose: the skin's source geometry through `bind_shape_matrix`.
    fn place_controller(
        &mut self,
        instance: Node<'a, 'input>,
        world: &Affine3A,
        out: &mut TriMesh,
    ) -> Result<(), MeshError> {
        let controller = self.resolve(instance, "instance_controller", "controller")?;
        let Some(skin) = children(controller, "skin").next() else {
            self.notes.push("controller without <skin> skipped".into());
            return Ok(());
        };
        let geometry = match skin
            .attribute("source")
            .and_then(|u| self.lookup(u, &["geometry"]))
        {
            Some(g) => g,
            None => return Err(self.error(skin, "skin source geometry not found")),
        };
        let bind = match children(skin, "bind_shape_matrix").next() {
            Some(m) => self.matrix(m)?,
            None => Affine3A::IDENTITY,
        };
        let mesh = self.geometry(geometry)?;
        self.append_transformed(out, &mesh, &(*world * bind))
    }

    /// The node's transform elements composed in document order.
    fn local_transform(&mut self, node: Node) -> Result<Affine3A, MeshError> {
        let mut t = Affine3A::IDENTITY;
        for child in node.children().filter(Node::is_element) {
            let step = match child.tag_name().name() {
                "matrix" => self.matrix(child)?,
                "translate" => Affine3A::from_translation(Vec3::from_array(self.floats_n(child)?)),
                "scale" => Affine3A::from_scale(Vec3::from_array(self.floats_n(child)?)),
                "rotate" => {
                    let [x, y, z, degrees] = self.floats_n(child)?;
                    let axis = Vec3::new(x, y, z);
                    if axis.length_squared() == 0.0 || !axis.is_finite() {
                        continue;
                    }
                    Affine3A::from_axis_angle(axis.normalize(), degrees.to_radians())
                }
                "lookat" | "skew" => {
                    self.notes
                        .push(format!("<{}> transform ignored", child.tag_name().name()));
                    continue;
                }
                _ => continue,
            };
            t *= step;
        }
        Ok(t)
    }

    /// COLLADA matrices are written row by row.
    fn matrix(&self, node: Node) -> Result<Affine3A, MeshError> {
        let m: [f32; 16] = self.floats_n(node)?;
        Ok(Affine3A::from_mat4(Mat4::from_cols_array(&m).transpose()))
    }

    fn floats_n<const N: usize>(&self, node: Node) -> Result<[f32; N], MeshError> {
        let v = self.floats(node)?;
        v.try_into().map_err(|v: Vec<f32>| {
            self.error(
                node,
                &format!(
                    "<{}> needs {N} numbers, has {}",
                    node.tag_name().name(),
                    v.len()
                ),
            )
        })
    }

    fn floats(&self, node: Node) -> Result<Vec<f32>, MeshError> {
        parse_list(node.text().unwrap_or(""))
            .map_err(|w| self.error(node, &format!("not a number: {w:?}")))
    }

    fn ints(&self, node: Node) -> Result<Vec<u32>, MeshError> {
        parse_list(node.text().unwrap_or(""))
            .map_err(|w| self.error(node, &format!("not a non-negative integer: {w:?}")))
    }

    /// Parses a `<geometry>` once; repeated instances reuse it.
    fn geometry(&mut self, g: Node<'a, 'input>) -> Result<TriMesh, MeshError> {
        let id = g.attribute("id").unwrap_or("");
        if let Some(m) = self.geometries.get(id).filter(|_| !id.is_empty()) {
            return Ok(m.clone());
        }
        let mut mesh = TriMesh::default();
        for m in children(g, "mesh") {
            let part = self.mesh(m)?;
            self.budget
                .admit(mesh.triangle_count() + part.triangle_count())?;
            mesh.append(&part);
        }
        if children(g, "mesh").next().is_none() {
            let kind = g
                .children()
                .find(Node::is_element)
                .map(|c| c.tag_name().name())
                .unwrap_or("nothing");
            self.notes.push(format!(
                "geometry {id:?} holds <{kind}>, not <mesh>; skipped"
            ));
        }
        if !id.is_empty() {
            self.geometries.insert(id, mesh.clone());
        }
        Ok(mesh)
    }

    fn mesh(&mut self, mesh: Node<'a, 'input>) -> Result<TriMesh, MeshError> {
        let mut positions: Option<(Vec<Vec3>, &str)> = None;
        let mut triangles = Vec::new();
        for prim in mesh.children().filter(Node::is_element) {
            let name = prim.tag_name().name();
            let polygons = match name {
                "triangles" | "polylist" | "polygons" | "trifans" | "tristrips" => {
                    if children(prim, "ph").any(|ph| children(ph, "h").next().is_some()) {
                        self.notes
                            .push("holes in <polygons>/<ph> ignored (outer ring kept)".into());
                    }
                    self.primitive(prim)?
                }
                "lines" | "linestrips" => {
                    self.notes
                        .push(format!("<{name}> primitive skipped (not a surface)"));
                    continue;
                }
                _ => continue,
            };
            let Some(vertices_url) = input(prim, "VERTEX").and_then(|i| i.attribute("source"))
            else {
                return Err(self.error(prim, &format!("<{name}> has no VERTEX input")));
            };
            // All primitives of a mesh normally share one <vertices>; keep the first's positions.
            if positions
                .as_ref()
                .is_none_or(|(_, url)| *url != vertices_url)
            {
                if positions.is_some() {
                    return Err(self.error(prim, "primitives of one mesh use different <vertices>"));
                }
                positions = Some((self.positions(prim, vertices_url)?, vertices_url));
            }
            let count = positions.as_ref().map_or(0, |(p, _)| p.len());
            if let Some(bad) = polygons.iter().flatten().find(|&&i| i as usize >= count) {
                return Err(self.error(
                    prim,
                    &format!("vertex index {bad} out of range ({count} positions)"),
                ));
            }
            self.budget.admit(triangles.len() + polygons.len())?;
            triangles.extend(polygons.into_iter().map(|t| [t[0], t[1], t[2]]));
        }
        Ok(TriMesh {
            vertices: positions.map(|(p, _)| p).unwrap_or_default(),
            triangles,
        })
    }

    /// Triangles (as position indices) of one primitive element.
    fn primitive(&self, prim: Node) -> Result<Vec<[u32; 3]>, MeshError> {
        let inputs: Vec<Node> = children(prim, "input").collect();
        let offset_of = |i: &Node| {
            i.attribute("offset")
                .and_then(|o| o.parse::<usize>().ok())
                .unwrap_or(0)
        };
        let stride = inputs.iter().map(offset_of).max().map_or(1, |m| m + 1);
        let vertex_offset = inputs
            .iter()
            .find(|i| i.attribute("semantic") == Some("VERTEX"))
            .map_or(0, offset_of);
        // One position index per corner: every `stride`-th entry from the VERTEX offset.
        let corners = |p: Node| -> Result<Vec<u32>, MeshError> {
            let raw = self.ints(p)?;
            if raw.len() % stride != 0 {
                return Err(self.error(
                    p,
                    &format!(
                        "<p> length {} is not a multiple of {stride} inputs",
                        raw.len()
                    ),
                ));
            }
            Ok(raw.chunks_exact(stride).map(|c| c[vertex_offset]).collect())
        };
        let mut out = Vec::new();
        match prim.tag_name().name() {
            "triangles" => {
                for p in children(prim, "p") {
                    let c = corners(p)?;
                    out.extend(c.chunks_exact(3).map(|t| [t[0], t[1], t[2]]));
                }
            }
            "polylist" => {
                let counts = children(prim, "vcount")
                    .next()
                    .map(|v| self.ints(v))
                    .transpose()?
                    .unwrap_or_default();
                let Some(p) = children(prim, "p").next() else {
                    return Ok(out);
                };
                let c = corners(p)?;
                let mut start = 0usize;
                for &n in &counts {
                    let end = start.saturating_add(n as usize);
                    let Some(poly) = c.get(start..end) else {
                        return Err(self.error(p, "<vcount> sums to more corners than <p> holds"));
                    };
                    fan(poly, &mut out);
                    start = end;
                }
            }
            "polygons" => {
                for child in prim.children().filter(Node::is_element) {
                    match child.tag_name().name() {
                        "p" => fan(&corners(child)?, &mut out),
                        // A polygon with holes: triangulating around holes needs a real
                        // triangulator; the outer ring alone keeps the silhouette.
                        "ph" => {
                            if let Some(p) = children(child, "p").next() {
                                fan(&corners(p)?, &mut out);
                            }
                        }
                        _ => {}
                    }
                }
            }
            "trifans" => {
                for p in children(prim, "p") {
                    fan(&corners(p)?, &mut out);
                }
            }
            "tristrips" => {
                for p in children(prim, "p") {
                    strip(&corners(p)?, &mut out);
                }
            }
            _ => {}
        }
        Ok(out)
    }

    /// Positions behind a primitive's VERTEX input: `<vertices>` → POSITION `<source>` → accessor.
    fn positions(&self, prim: Node, vertices_url: &str) -> Result<Vec<Vec3>, MeshError> {
        let vertices = self
            .lookup(vertices_url, &["vertices", "source"])
            .ok_or_else(|| {
                self.error(prim, &format!("VERTEX source {vertices_url:?} not found"))
            })?;
        // Some exporters point VERTEX straight at a <source>.
        let source = if is(&vertices, "source") {
            vertices
        } else {
            let url = input(vertices, "POSITION")
                .and_then(|i| i.attribute("source"))
                .ok_or_else(|| self.error(vertices, "<vertices> has no POSITION input"))?;
            self.lookup(url, &["source"]).ok_or_else(|| {
                self.error(vertices, &format!("POSITION source {url:?} not found"))
            })?
        };
        self.source_vec3(source)
    }

    fn source_vec3(&self, source: Node) -> Result<Vec<Vec3>, MeshError> {
        let array = children(source, "float_array")
            .next()
            .ok_or_else(|| self.error(source, "position <source> has no <float_array>"))?;
        let data = self.floats(array)?;
        let accessor = children(source, "technique_common")
            .flat_map(|t| children(t, "accessor"))
            .next();
        let attr = |name: &str, default: usize| {
            accessor
                .and_then(|a| a.attribute(name))
                .and_then(|v| v.parse::<usize>().ok())
                .unwrap_or(default)
        };
        let stride = attr("stride", 3).max(1);
        let offset = attr("offset", 0);
        let count = attr("count", data.len() / stride);
        if stride < 3 {
            return Err(self.error(
                source,
                &format!("position accessor stride {stride} is below 3"),
            ));
        }
        let needed = count
            .checked_mul(stride)
            .and_then(|n| n.checked_add(offset));
        if needed.is_none_or(|n| n > data.len() + stride - 3) {
            return Err(self.error(
                source,
                &format!("accessor wants {count} × stride {stride} from offset {offset}, array has {} numbers", data.len()),
            ));
        }
        Ok((0..count)
            .map(|i| {
                let o = offset + i * stride;
                Vec3::new(data[o], data[o + 1], data[o + 2])
            })
            .collect())
    }

    /// The element `url` (`#id`) names, of one of `kinds`.
    fn lookup(&self, url: &str, kinds: &[&str]) -> Option<Node<'a, 'input>> {
        let named = self.ids.get(url.strip_prefix('#')?)?;
        named
            .iter()
            .copied()
            .find(|n| kinds.iter().any(|k| is(n, k)))
    }

    fn resolve(
        &self,
        instance: Node,
        what: &str,
        kind: &str,
    ) -> Result<Node<'a, 'input>, MeshError> {
        let url = instance.attribute("url").unwrap_or("");
        self.lookup(url, &[kind]).ok_or_else(|| {
            let others: Vec<String> = url
                .strip_prefix('#')
                .and_then(|id| self.ids.get(id))
                .into_iter()
                .flatten()
                .map(|n| format!("<{}>", n.tag_name().name()))
                .collect();
            let reason = match others.is_empty() {
                true => "not found".to_string(),
                false => format!("names {}, not a <{kind}>", others.join(", ")),
            };
            self.error(instance, &format!("<{what}> target {url:?} {reason}"))
        })
    }

    /// Appends `mesh` placed by `transform`, within the budget; a mirroring
    /// transform reverses the winding, so corners are swapped to keep faces
    /// pointing outward.
    fn append_transformed(
        &self,
        out: &mut TriMesh,
        mesh: &TriMesh,
        transform: &Affine3A,
    ) -> Result<(), MeshError> {
        self.budget
            .admit(out.triangle_count() + mesh.triangle_count())?;
        let mut placed = mesh.transformed(transform);
        if Mat3::from(transform.matrix3).determinant() < 0.0 {
            for t in &mut placed.triangles {
                t.swap(1, 2);
            }
        }
        out.append(&placed);
        Ok(())
    }

    fn error(&self, node: Node, reason: &str) -> MeshError {
        let line = self.doc.text_pos_at(node.range().start).row as usize;
        MeshError::malformed(self.path, Some(line), reason.to_string())
    }
}

fn fan(poly: &[u32], out: &mut Vec<[u32; 3]>) {
    if let Some((&first, rest)) = poly.split_first() {
        out.extend(rest.windows(2).map(|w| [first, w[0], w[1]]));
    }
}

/// Alternate triangles of a strip are flipped back to the strip's winding.
fn strip(s: &[u32], out: &mut Vec<[u32; 3]>) {
    for (k, w) in s.windows(3).enumerate() {
        out.push(if k % 2 == 0 {
            [w[0], w[1], w[2]]
        } else {
            [w[1], w[0], w[2]]
        });
    }
}

fn is(node: &Node, name: &str) -> bool {
    node.is_element() && node.tag_name().name() == name
}

fn children<'a, 'input: 'a>(
    node: Node<'a, 'input>,
    name: &'static str,
) -> impl Iterator<Item = Node<'a, 'input>> {
    node.children().filter(move |c| is(c, name))
}

fn input<'a, 'input: 'a>(node: Node<'a, 'input>, semantic: &str) -> Option<Node<'a, 'input>> {
    children(node, "input").find(|i| i.attribute("semantic") == Some(semantic))
}

fn parse_list<T: std::str::FromStr>(text: &str) -> Result<Vec<T>, String> {
    text.split_ascii_whitespace()
        .map(|w| w.parse().map_err(|_| w.to_string()))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::super::MeshErrorKind;
    use super::*;

    fn dae(body: &str, asset: &str) -> String {
        format!(
            r#"<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
<asset>{asset}</asset>
{body}
</COLLADA>"#
        )
    }

    const QUAD: &str = r##"<library_geometries><geometry id="g"><mesh>
<source id="pos"><float_array id="pa" count="13">9 0 0 0 1 0 0 1 1 0 0 1 0</float_array>
<technique_common><accessor source="#pa" count="4" offset="1" stride="3"/></technique_common></source>
<vertices id="v"><input semantic="POSITION" source="#pos"/></vertices>
<polylist count="1"><input semantic="VERTEX" source="#v" offset="0"/><input semantic="NORMAL" source="#n" offset="1"/>
<vcount>4</vcount><p>0 7 1 7 2 7 3 7</p></polylist>
<lines count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1</p></lines>
</mesh></geometry></library_geometries>"##;

    fn load_str(s: &str) -> Result<LoadedMesh, MeshError> {
        let path = Path::new("t.dae");
        load(s.as_bytes(), path, Budget::unlimited(path))
    }

    #[test]
    fn a_node_sharing_its_geometrys_id_still_places_the_geometry() {
        // Invalid XML ids, but exporters write them: the node `g` instancing geometry `g`.
        let scene = r##"<library_visual_scenes><visual_scene id="s"><node id="g">
<instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
<scene><instance_visual_scene url="#s"/></scene>"##;
        let l = load_str(&dae(&format!("{QUAD}{scene}"), "<up_axis>Z_UP</up_axis>")).unwrap();
        assert_eq!(l.mesh.triangle_count(), 2);
        // A url that names only an element of another kind says so.
        let wrong = scene.replace(r##"url="#g""##, r##"url="#s""##);
        let e = load_str(&dae(&format!("{QUAD}{wrong}"), "")).unwrap_err();
        assert!(
            e.to_string()
                .contains("names <visual_scene>, not a <geometry>"),
            "{e}"
        );
    }

    #[test]
    fn no_scene_takes_geometry_untransformed() {
        let l = load_str(&dae(QUAD, "<up_axis>Z_UP</up_axis>")).unwrap();
        assert_eq!(
            l.mesh.vertices,
            vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y]
        );
        assert_eq!(l.mesh.triangles, vec![[0, 1, 2], [0, 2, 3]]);
        assert!(l.notes.iter().any(|n| n.contains("lines")));
    }

    #[test]
    fn node_transforms_compose_in_document_order_then_units_and_up_axis() {
        let scene = r##"<library_nodes><node id="lib"><scale>2 2 2</scale><instance_geometry url="#g"/></node></library_nodes>
<library_visual_scenes>
<visual_scene id="other"/>
<visual_scene id="main"><node><translate>10 0 0</translate><rotate>0 0 1 90</rotate>
<node><instance_node url="#lib"/></node></node></visual_scene></library_visual_scenes>
<scene><instance_visual_scene url="#main"/></scene>"##;
        let l = load_str(&dae(
            &format!("{QUAD}{scene}"),
            r#"<unit meter="0.5"/><up_axis>Y_UP</up_axis>"#,
        ))
        .unwrap();
        // v → scale 2 → rotate 90° about Z → +10 x → × 0.5 m → Y-up to Z-up: (x, y, z) → (x, -z, y).
        let expect = |x: f32, y: f32| {
            let p = Vec3::new(-2.0 * y + 10.0, 2.0 * x, 0.0) * 0.5;
            Vec3::new(p.x, -p.z, p.y)
        };
        let want = [
            expect(0.0, 0.0),
            expect(1.0, 0.0),
            expect(1.0, 1.0),
            expect(0.0, 1.0),
        ];
        for (got, want) in l.mesh.vertices.iter().zip(want) {
            assert!(got.abs_diff_eq(want, 1e-5), "{got} vs {want}");
        }
    }

    #[test]
    fn polygons_triangles_and_strips_share_one_vertex_list() {
        let prims = r##"<polygons count="2"><input semantic="VERTEX" source="#v" offset="0"/><input semantic="TEXCOORD" source="#t" offset="2"/>
<p>0 5 5 1 5 5 2 5 5</p><ph><p>0 0 0 2 0 0 3 0 0</p><h>1 0 0</h></ph></polygons>
<triangles count="1"><input semantic="NORMAL" source="#n" offset="0"/><input semantic="VERTEX" source="#v" offset="1"/><p>9 3 9 2 9 1</p></triangles>
<tristrips count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 3 2</p></tristrips>
</mesh>"##;
        let l = load_str(&dae(
            &QUAD.replace("</mesh>", prims),
            "<up_axis>Z_UP</up_axis>",
        ))
        .unwrap();
        assert_eq!(l.mesh.vertices.len(), 4);
        assert_eq!(
            l.mesh.triangles[2..],
            [[0, 1, 2], [0, 2, 3], [3, 2, 1], [0, 1, 3], [3, 1, 2]]
        );
        assert!(l.notes.iter().any(|n| n.contains("holes")), "{:?}", l.notes);
    }

    #[test]
    fn x_up_maps_x_to_z() {
        let l = load_str(&dae(QUAD, r#"<unit meter="2"/><up_axis>X_UP</up_axis>"#)).unwrap();
        // (x, y, z) → (-z, y, x), then doubled.
        assert_eq!(l.mesh.vertices[1], Vec3::new(0.0, 0.0, 2.0));
        assert_eq!(l.mesh.vertices[3], Vec3::new(0.0, 2.0, 0.0));
    }

    #[test]
    fn mirrored_instance_keeps_outward_winding() {
        let scene = r##"<library_visual_scenes><visual_scene id="s"><node><scale>-1 1 1</scale><instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>"##;
        let l = load_str(&dae(&format!("{QUAD}{scene}"), "<up_axis>Z_UP</up_axis>")).unwrap();
        assert_eq!(l.mesh.triangles, vec![[0, 2, 1], [0, 3, 2]]);
    }

    #[test]
    fn malformed_inputs() {
        let not_xml = load_str("this is not xml <<<").unwrap_err();
        assert!(
            matches!(not_xml.kind, MeshErrorKind::Malformed { .. }),
            "{not_xml}"
        );
        let empty = load_str("").unwrap_err();
        assert!(matches!(
            empty.kind,
            MeshErrorKind::Malformed { line: None, .. }
        ));
        let bad_index = QUAD.replace("0 7 1 7 2 7 3 7", "0 7 1 7 2 7 9 7");
        let e = load_str(&dae(&bad_index, "")).unwrap_err();
        assert!(
            matches!(e.kind, MeshErrorKind::Malformed { line: Some(8), .. }),
            "{e}"
        );
        let e = load_str(&dae(&QUAD.replace("count=\"4\"", "count=\"5\""), "")).unwrap_err();
        assert!(matches!(e.kind, MeshErrorKind::Malformed { .. }), "{e}");
        let path = Path::new("t.dae");
        assert!(load(&[0xff, 0xfe, 0], path, Budget::unlimited(path)).is_err());
    }
}
