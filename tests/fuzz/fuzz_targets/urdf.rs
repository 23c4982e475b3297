//! Arbitrary bytes as a URDF: load (sandboxed, from a folder with no meshes) and
//! run every static check. Must never panic.
#![no_main]

use articheck::model::{Asset, LoadOptions};
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let options = LoadOptions {
        sandbox: true,
        ..Default::default()
    };
    let asset = Asset::from_bytes(Path::new("/nonexistent/fuzz/model.urdf"), data, &options);
    let _ = articheck::checks::run_all(&asset);
});
