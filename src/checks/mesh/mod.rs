//! Checks on referenced geometry: resolution, loading, triangle quality, units.
pub mod degenerate_triangles;
pub mod implausible_units;
pub mod invalid_geometry_size;
pub mod mesh_empty;
pub mod mesh_missing;
pub mod mesh_unreadable;
pub mod mesh_unresolved;
pub mod mesh_unsupported;
pub mod no_collision_geometry;
pub mod non_finite_vertices;
pub mod path_escapes_asset;
pub mod too_large;
