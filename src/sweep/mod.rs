//! Collision sweeps of every movable joint (see `rules` for what they report).
pub mod rules;
