//! Free runs: joints released from rest at given values, the trajectory recorded.

use super::build::SimModel;

/// q(t) of the simulated joints, in their own units (rad, m).
#[derive(Clone, Debug, Default)]
pub struct Trace {
    /// Joint indices and names of the columns.
    pub joints: Vec<(usize, String)>,
    pub rows: Vec<(f64, Vec<f64>)>,
}

impl Trace {
    pub fn new(model: &SimModel) -> Trace {
        Trace {
            joints: model
                .joints
                .iter()
                .flatten()
                .map(|j| (j.joint, j.name.clone()))
                .collect(),
            rows: Vec::new(),
        }
    }

    /// Records the columns' values out of `q` (per joint index).
    pub fn push(&mut self, t: f64, q: &[f64]) {
        let row = self.joints.iter().map(|&(ji, _)| q[ji]).collect();
        self.rows.push((t, row));
    }

    /// The column of joint `name`.
    pub fn column(&self, name: &str) -> Option<Vec<(f64, f64)>> {
        let k = self.joints.iter().position(|(_, n)| n == name)?;
        Some(self.rows.iter().map(|(t, r)| (*t, r[k])).collect())
    }

    /// `t,<joint>,…` then one row per step.
    pub fn to_csv(&self) -> String {
        let mut s = String::from("t");
        for (_, n) in &self.joints {
            s.push(',');
            s.push_str(&csv_field(n));
        }
        s.push('\n');
        for (t, row) in &self.rows {
            s.push_str(&format!("{t}"));
            for v in row {
                s.push_str(&format!(",{v}"));
            }
            s.push('\n');
        }
        s
    }
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Runs `model` for `duration` seconds at `rate` steps per second with the motors of
/// `released` joints off (every joint's when `free`), from the pose it was built in.
pub fn release(
    model: &mut SimModel,
    released: &[usize],
    free: bool,
    duration: f64,
    rate: f64,
) -> Trace {
    let dt = 1.0 / rate;
    model.world.integration_parameters.dt = dt as f32;
    let all: Vec<usize> = model.joints.iter().flatten().map(|j| j.joint).collect();
    for ji in all {
        if free || released.contains(&ji) {
            model.set_motor(ji, None, 0.0, 0.0);
        }
    }
    let mut trace = Trace::new(model);
    trace.push(0.0, &model.joint_values());
    let steps = (duration * rate).round() as usize;
    for step in 1..=steps {
        model.world.step();
        let q = model.joint_values();
        let finite = q.iter().all(|v| !v.is_infinite());
        trace.push(step as f64 * dt, &q);
        if !finite {
            break;
        }
    }
    trace
}
