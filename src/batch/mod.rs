//! Batch mode: many assets in parallel, at dataset scale and in CI.
//!
//! - [`listing`]: paths and `--from-list` manifests to [`runner::Item`]s with shard keys.
//! - [`shard`]: `--shard K/N` (0-based K), a deterministic 1/N of the assets.
//! - [`hash`]: content hashes of a URDF and its meshes, for `--resume`.
//! - [`isolate`]: panics caught and timeouts abandoned, one asset at a time.
//! - [`runner`]: the worker threads; [`drive`]: a whole batch with its outputs.
//! - [`record`] / [`jsonl`]: the per-asset JSON lines (`--jsonl`).
//! - [`output`], [`junit`], [`sarif`]: report formats streamed in input order.
//! - [`summary`], [`progress`], [`merge`].
//!
//! # Scaling past one machine
//!
//! A shard is chosen by hashing each asset's path relative to the directory
//! given on the command line, so every task of a job array runs the *same*
//! command with its own index and gets a disjoint share; `articheck merge`
//! joins the shards' JSONL files into one report. `K` is 0-based.
//!
//! ## Slurm job array
//!
//! ```bash
//! #!/bin/bash
//! #SBATCH --job-name=articheck
//! #SBATCH --array=0-3
//! #SBATCH --cpus-per-task=4
//! #SBATCH --time=02:00:00
//! #SBATCH --output=logs/articheck-%A_%a.log
//! set -euo pipefail
//! mkdir -p results
//! # Exit code 1 only means some asset failed: keep the task successful.
//! articheck check /data/assets --no-sweep \
//!     --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" \
//!     --jobs "${SLURM_CPUS_PER_TASK}" \
//!     --jsonl "results/shard-${SLURM_ARRAY_TASK_ID}.jsonl" --resume \
//!     --format json -o "results/shard-${SLURM_ARRAY_TASK_ID}.json" --quiet \
//!     || [ $? -eq 1 ]
//! ```
//!
//! Submit, then merge once the array is done:
//!
//! ```bash
//! jobid=$(sbatch --parsable articheck-array.sh)
//! sbatch --dependency=afterany:${jobid} --wrap \
//!     'articheck merge results/shard-*.jsonl --format junit -o results/articheck.xml'
//! ```
//!
//! A task that was preempted or timed out can be resubmitted as is
//! (`sbatch --array=2 articheck-array.sh`): `--resume` skips the assets its
//! JSONL already holds with an unchanged content hash.
//!
//! ## Kubernetes Indexed Job
//!
//! ```yaml
//! apiVersion: batch/v1
//! kind: Job
//! metadata:
//!   name: articheck
//! spec:
//!   completions: 4
//!   parallelism: 4
//!   completionMode: Indexed
//!   backoffLimitPerIndex: 2
//!   template:
//!     spec:
//!       restartPolicy: Never
//!       containers:
//!         - name: articheck
//!           image: registry.example.com/articheck:latest
//!           resources:
//!             requests: {cpu: "4", memory: 2Gi}
//!           command: ["/bin/sh", "-c"]
//!           args:
//!             - >-
//!               articheck check /data/assets --no-sweep
//!               --shard "${JOB_COMPLETION_INDEX}/4"
//!               --jobs 4
//!               --jsonl "/results/shard-${JOB_COMPLETION_INDEX}.jsonl" --resume
//!               --format json -o "/results/shard-${JOB_COMPLETION_INDEX}.json" --quiet
//!               || [ $? -eq 1 ]
//!           volumeMounts:
//!             - {name: assets, mountPath: /data/assets, readOnly: true}
//!             - {name: results, mountPath: /results}
//!       volumes:
//!         - name: assets
//!           persistentVolumeClaim: {claimName: articheck-assets}
//!         - name: results
//!           persistentVolumeClaim: {claimName: articheck-results}
//! ```
//!
//! `JOB_COMPLETION_INDEX` runs from 0 to `completions - 1`; keep the `/4` equal
//! to `completions`. When the Job has completed, merge from any pod that
//! mounts the results volume:
//! `articheck merge /results/shard-*.jsonl --format sarif -o /results/articheck.sarif`.

pub mod drive;
pub mod hash;
pub mod isolate;
pub mod jsonl;
pub mod junit;
pub mod listing;
pub mod merge;
pub mod output;
pub mod progress;
pub mod record;
pub mod runner;
pub mod sarif;
pub mod shard;
mod sorted_json;
pub mod summary;
