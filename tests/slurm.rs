//! A 4-task Slurm job array through a private single-node cluster on loopback:
//! each task checks its `--shard`, `articheck merge` joins them, and the merge
//! equals the unsharded run. Skipped unless Slurm (`slurmctld`, `slurmd`,
//! `sbatch`; Debian's `slurm-wlm`) is installed and the test runs as root.
//! The cluster uses `auth/none`, private ports and a temporary state folder,
//! and is stopped when the test ends.

mod common;

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

fn on_path(name: &str) -> bool {
    std::env::var_os("PATH")
        .is_some_and(|p| std::env::split_paths(&p).any(|d| d.join(name).is_file()))
        || Path::new("/usr/sbin").join(name).is_file()
}

fn is_root() -> bool {
    Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0")
}

/// Kills the daemons this test started (by the pids in their pid files).
struct Cluster {
    dir: PathBuf,
    conf: PathBuf,
}

impl Drop for Cluster {
    fn drop(&mut self) {
        for f in ["slurmd.pid", "slurmctld.pid"] {
            if let Ok(pid) = std::fs::read_to_string(self.dir.join(f)) {
                let _ = Command::new("kill").arg(pid.trim()).status();
            }
        }
        std::thread::sleep(Duration::from_millis(300));
    }
}

fn daemon(name: &str) -> Command {
    let path = Path::new("/usr/sbin").join(name);
    Command::new(if path.is_file() {
        path
    } else {
        PathBuf::from(name)
    })
}

fn start(dir: &Path) -> Option<Cluster> {
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname").ok()?;
    let host = host.trim();
    let port = 20000 + (std::process::id() % 20000) as u16;
    for sub in ["state", "spool"] {
        std::fs::create_dir_all(dir.join(sub)).ok()?;
    }
    let d = dir.display();
    let conf = format!(
        "ClusterName=articheck-test\nSlurmctldHost={host}(127.0.0.1)\nSlurmctldPort={port}\nSlurmdPort={}\n\
         AuthType=auth/none\nCredType=cred/none\nSlurmUser=root\nSlurmdUser=root\n\
         StateSaveLocation={d}/state\nSlurmdSpoolDir={d}/spool\n\
         SlurmctldPidFile={d}/slurmctld.pid\nSlurmdPidFile={d}/slurmd.pid\n\
         SlurmctldLogFile={d}/slurmctld.log\nSlurmdLogFile={d}/slurmd.log\n\
         ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\nSelectType=select/cons_tres\n\
         SelectTypeParameters=CR_Core\nReturnToService=2\nMpiDefault=none\n\
         JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n\
         JobCompType=jobcomp/none\n\
         NodeName={host} NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN\n\
         PartitionName=test Nodes={host} Default=YES MaxTime=INFINITE State=UP\n",
        port + 1
    );
    let conf_path = dir.join("slurm.conf");
    std::fs::write(&conf_path, conf).ok()?;
    let cluster = Cluster {
        dir: dir.to_path_buf(),
        conf: conf_path.clone(),
    };
    let ok = |c: &mut Command| {
        c.env("SLURM_CONF", &conf_path)
            .status()
            .is_ok_and(|s| s.success())
    };
    if !ok(daemon("slurmctld").arg("-c")) || !ok(&mut daemon("slurmd")) {
        eprintln!("SKIP: slurmctld/slurmd did not start (see {d}/*.log)");
        return None;
    }
    let t0 = Instant::now();
    while t0.elapsed() < Duration::from_secs(30) {
        let idle = Command::new("sinfo")
            .args(["-h", "-o", "%t"])
            .env("SLURM_CONF", &conf_path)
            .output()
            .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "idle");
        if idle {
            return Some(cluster);
        }
        std::thread::sleep(Duration::from_millis(250));
    }
    eprintln!("SKIP: the test cluster's node never became idle (see {d}/*.log)");
    None
}

fn untimed(v: &Value) -> Value {
    match v {
        Value::Object(m) => Value::Object(
            m.iter()
                .filter(|(k, _)| !matches!(k.as_str(), "timing_ms" | "time_ms"))
                .map(|(k, v)| (k.clone(), untimed(v)))
                .collect(),
        ),
        Value::Array(a) => Value::Array(a.iter().map(untimed).collect()),
        other => other.clone(),
    }
}

fn assets_of(stdout: &[u8]) -> Vec<Value> {
    let doc: Value = serde_json::from_slice(stdout).expect("a JSON report");
    doc["assets"]
        .as_array()
        .unwrap()
        .iter()
        .map(untimed)
        .collect()
}

#[test]
fn slurm_job_array_of_four_shards() {
    if !(on_path("sbatch") && on_path("slurmctld") && on_path("slurmd") && on_path("sinfo")) {
        eprintln!("SKIP: Slurm not installed (Debian: apt-get install slurm-wlm)");
        return;
    }
    if !is_root() {
        eprintln!("SKIP: the private test cluster needs root");
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let assets = tmp.path().join("assets");
    common::small_cabinets(&assets, 40);
    articheck::scenario::generate("broken", &assets, 0).unwrap();
    let results = tmp.path().join("results");
    std::fs::create_dir_all(&results).unwrap();
    let Some(cluster) = start(&tmp.path().join("slurm")) else {
        return;
    };
    let bin = env!("CARGO_BIN_EXE_articheck");
    let script = tmp.path().join("articheck-array.sh");
    std::fs::write(
        &script,
        format!(
            "#!/bin/bash\n#SBATCH --job-name=articheck\n#SBATCH --array=0-3\n#SBATCH --cpus-per-task=1\n\
             #SBATCH --output={r}/task-%a.log\nset -euo pipefail\n\
             {bin} check {a} --no-sweep \\\n  --shard \"${{SLURM_ARRAY_TASK_ID}}/${{SLURM_ARRAY_TASK_COUNT}}\" \\\n  \
             --jobs 1 --jsonl \"{r}/shard-${{SLURM_ARRAY_TASK_ID}}.jsonl\" --resume \\\n  \
             --format json -o \"{r}/shard-${{SLURM_ARRAY_TASK_ID}}.json\" --quiet \\\n  || [ $? -eq 1 ]\n",
            r = results.display(),
            a = assets.display()
        ),
    )
    .unwrap();
    let mut child = Command::new("sbatch")
        .args(["--wait", "--parsable"])
        .arg(&script)
        .current_dir(tmp.path())
        .env("SLURM_CONF", &cluster.conf)
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if t0.elapsed() > Duration::from_secs(180) {
            let _ = child.kill();
            panic!("the job array did not finish in 180 s");
        }
        std::thread::sleep(Duration::from_millis(200));
    };
    assert!(
        status.success(),
        "a task failed; logs in {}",
        results.display()
    );
    let shards: Vec<PathBuf> = (0..4)
        .map(|k| results.join(format!("shard-{k}.jsonl")))
        .collect();
    let mut lines = 0;
    for s in &shards {
        let text = std::fs::read_to_string(s).expect("each task wrote its shard");
        lines += text.lines().count();
    }
    let whole = Command::new(bin)
        .args(["check", "--no-sweep", "--format", "json", "--quiet"])
        .arg(&assets)
        .output()
        .unwrap();
    let whole = assets_of(&whole.stdout);
    assert_eq!(lines, whole.len(), "the four shards cover every asset once");
    let merged = Command::new(bin)
        .args(["merge", "--format", "json"])
        .args(&shards)
        .output()
        .unwrap();
    assert_eq!(assets_of(&merged.stdout), whole);
    drop(cluster);
}
