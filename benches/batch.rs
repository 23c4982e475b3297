//! Batch throughput over `../shared/assets` (skipped when absent): one batch
//! per iteration with `--jobs 1` and `--jobs 2`, static checks only, and with
//! the collision sweep when `ARTICHECK_BENCH_SWEEP=1` (a swept pass over the
//! corpus takes tens of seconds, so ten samples of it take many minutes).
//! Throughput is reported in assets (elements) per second; times 60 for per minute.
use articheck::batch::isolate;
use articheck::batch::listing;
use articheck::batch::runner::{self, BatchOptions};
use articheck::pipeline::CheckOptions;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::path::PathBuf;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/assets");
    if !dir.is_dir() {
        eprintln!("SKIP: {} absent", dir.display());
        return;
    }
    let items = listing::collect(&[dir]).expect("list the shared assets");
    let checker = isolate::default_checker();
    let mut g = c.benchmark_group("batch_shared_assets");
    g.throughput(Throughput::Elements(items.len() as u64));
    g.sample_size(10);
    for (label, sweep) in [("no_sweep", false), ("sweep", true)] {
        if sweep && std::env::var("ARTICHECK_BENCH_SWEEP").as_deref() != Ok("1") {
            continue;
        }
        g.measurement_time(Duration::from_secs(if sweep { 60 } else { 20 }));
        for jobs in [1, 2] {
            let mut options = BatchOptions::new(CheckOptions {
                sweep: sweep.then(Default::default),
                ..Default::default()
            });
            options.jobs = jobs;
            g.bench_function(format!("{label}/jobs_{jobs}"), |b| {
                b.iter(|| {
                    let mut n = 0;
                    runner::run(&items, &options, &checker, &|_, _| String::new(), |_| {
                        n += 1
                    });
                    assert_eq!(n, items.len());
                })
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
