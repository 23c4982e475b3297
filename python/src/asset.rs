//! `load`: a loaded asset for Python, with its forward kinematics and link meshes as numpy
//! arrays.

use crate::arrays::array;
use crate::errors::{load_error, must_exist, unusable};
use crate::options;
use articheck::model::Asset;
use articheck::model::urdf::GeometryRole;
use articheck::report::{AssetReport, Gate, Timing};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::collections::{BTreeMap, HashMap};
use std::path::PathBuf;
use std::sync::Arc;

/// A loaded URDF and its meshes (wrapped by `articheck.Asset`).
#[pyclass(frozen, module = "articheck._articheck")]
pub struct NativeAsset {
    asset: Arc<Asset>,
    /// `{"links": [...], "joints": [...]}` as in the report's `links` / `joints`.
    info: String,
}

/// Loads `path`; fails with `FileNotFoundError` if it does not exist, and with `LoadError`
/// if it holds no usable robot (the first error diagnostic's code leads the message).
#[pyfunction]
#[pyo3(signature = (path, *, packages = None, sandbox = false, asset_root = None))]
pub fn load(
    py: Python<'_>,
    path: PathBuf,
    packages: Option<BTreeMap<String, PathBuf>>,
    sandbox: bool,
    asset_root: Option<PathBuf>,
) -> PyResult<NativeAsset> {
    must_exist(&path)?;
    let load = options::load_options(packages, sandbox, asset_root);
    let loaded = py.detach(|| {
        Asset::load(&path, &load).map(|a| {
            let problem = (a.kinematics.is_none()).then(|| unusable(&a, "no robot could be read"));
            (a, problem)
        })
    });
    let asset = match loaded {
        Err(e) => return Err(load_error(py, "E000", &e.to_string())),
        Ok((_, Some((code, message)))) => return Err(load_error(py, &code, &message)),
        Ok((a, None)) => a,
    };
    let info = py.detach(|| {
        let r = AssetReport::new(&asset, Vec::new(), Gate::default(), Timing::default());
        serde_json::json!({ "links": r.links, "joints": r.joints }).to_string()
    });
    Ok(NativeAsset {
        asset: Arc::new(asset),
        info,
    })
}

#[pymethods]
impl NativeAsset {
    /// The report's `links` and `joints` lists, as JSON.
    fn info(&self) -> &str {
        &self.info
    }

    fn path(&self) -> PathBuf {
        self.asset.path.clone()
    }

    /// 4×4 world pose of every link reachable from a root, with the named joints at the given
    /// values (rad or m; mimic followers follow their leaders) and every other joint at 0.
    fn link_poses<'py>(
        &self,
        py: Python<'py>,
        q: HashMap<String, f64>,
    ) -> PyResult<BTreeMap<String, Bound<'py, PyAny>>> {
        let kin = self.kinematics()?;
        let mut values = vec![0.0; kin.joints.len()];
        for (name, v) in &q {
            let ji = *kin.joint_index.get(name).ok_or_else(|| {
                PyValueError::new_err(format!(
                    "no joint `{name}` in {} (movable joints: {})",
                    self.asset.path.display(),
                    movable_names(kin).join(", ")
                ))
            })?;
            let joint = kin.joints[ji].as_ref().ok_or_else(|| {
                PyValueError::new_err(format!(
                    "joint `{name}` is not part of the kinematic tree (see articheck.check)"
                ))
            })?;
            if let Some((leader, ..)) = joint.mimic {
                return Err(PyValueError::new_err(format!(
                    "joint `{name}` mimics `{}`: give the leader's value",
                    kin.joints[leader].as_ref().map_or("?", |j| j.name.as_str())
                )));
            }
            if !articheck::render::asset::is_movable(&joint.kind) {
                return Err(PyValueError::new_err(format!(
                    "joint `{name}` is {}: it takes no value",
                    joint.kind.name()
                )));
            }
            if !v.is_finite() {
                return Err(PyValueError::new_err(format!(
                    "joint `{name}`: value {v} is not finite"
                )));
            }
            values[ji] = *v;
        }
        let poses = kin.link_poses(&values);
        poses
            .iter()
            .enumerate()
            .filter_map(|(li, p)| p.map(|p| (kin.link_names[li].clone(), p)))
            .map(|(name, p)| {
                // Row-major: the transpose's columns are the pose's rows.
                let rows = glam::DMat4::from(p).transpose().to_cols_array();
                Ok((name, array(py, &rows, &[4, 4])?))
            })
            .collect()
    }

    /// The link's `kind` ("collision" or "visual") triangles in the link frame: vertices
    /// (N×3 float64) and faces (M×3 int64 vertex indices).
    #[pyo3(signature = (link, kind = "collision"))]
    fn mesh<'py>(
        &self,
        py: Python<'py>,
        link: &str,
        kind: &str,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let kin = self.kinematics()?;
        let role = match options::choice("kind", kind, &["collision", "visual"])? {
            "collision" => GeometryRole::Collision,
            _ => GeometryRole::Visual,
        };
        let li = *kin.link_index.get(link).ok_or_else(|| {
            PyValueError::new_err(format!(
                "no link `{link}` in {} (links: {})",
                self.asset.path.display(),
                kin.link_names.join(", ")
            ))
        })?;
        let m = py.detach(|| self.asset.link_mesh(li, role));
        let vertices: Vec<f64> = m
            .vertices
            .iter()
            .flat_map(|v| v.to_array().map(f64::from))
            .collect();
        let faces: Vec<i64> = m.triangles.iter().flat_map(|t| t.map(i64::from)).collect();
        Ok((
            array(py, &vertices, &[m.vertices.len(), 3])?,
            array(py, &faces, &[m.triangles.len(), 3])?,
        ))
    }
}

impl NativeAsset {
    fn kinematics(&self) -> PyResult<&articheck::model::Kinematics> {
        self.asset
            .kinematics
            .as_ref()
            .ok_or_else(|| PyValueError::new_err("the asset has no kinematic tree"))
    }
}

fn movable_names(kin: &articheck::model::Kinematics) -> Vec<String> {
    kin.joints
        .iter()
        .flatten()
        .filter(|j| j.mimic.is_none() && articheck::render::asset::is_movable(&j.kind))
        .map(|j| j.name.clone())
        .collect()
}
