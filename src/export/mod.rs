//! Writers that hand an asset to other tools.

pub mod glb;
pub mod asset;
