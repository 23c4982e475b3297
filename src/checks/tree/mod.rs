//! Checks on the link/joint graph: names, roots, parents, cycles.
pub mod duplicate_joint;
pub mod duplicate_link;
pub mod kinematic_loop;
pub mod multiple_parents;
pub mod multiple_roots;
pub mod no_links;
pub mod no_root;
pub mod unknown_joint_type;
pub mod unknown_link;
pub mod unsupported_joint_type;
