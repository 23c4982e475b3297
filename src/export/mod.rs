//! Writers that hand an asset to other tools.

pub mod asset;
pub mod glb;
