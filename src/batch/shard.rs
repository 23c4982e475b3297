//! `--shard K/N`: a deterministic 1/N of the assets, for job arrays.
//!
//! K is 0-based, in `0..N`, matching Slurm's `SLURM_ARRAY_TASK_ID` under
//! `--array=0-(N-1)` and Kubernetes' `JOB_COMPLETION_INDEX`. An asset belongs
//! to the shard `blake3(key) mod N`, where the key is its path relative to the
//! directory argument it was found under (or the path as given, for files
//! named directly; for `--from-list` entries, the entry joined to the list's
//! folder), with `/` separators. The
//! choice depends on the asset alone, never on the listing's order or size.

use std::path::Path;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    pub index: u64,
    pub count: u64,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Shard, String> {
        let bad = || format!("expected K/N with 0 <= K < N (0-based), got `{s}`");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let index: u64 = k.trim().parse().map_err(|_| bad())?;
        let count: u64 = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl Shard {
    /// The shard (`0..count`) that `key` falls in.
    pub fn of(key: &str, count: u64) -> u64 {
        let h = blake3::hash(key.as_bytes());
        let mut b = [0u8; 8];
        b.copy_from_slice(&h.as_bytes()[..8]);
        u64::from_le_bytes(b) % count.max(1)
    }

    pub fn contains(&self, key: &str) -> bool {
        Shard::of(key, self.count) == self.index
    }
}

/// The shard key of `path` found under `root` (`None`: given directly).
pub fn key(path: &Path, root: Option<&Path>) -> String {
    let rel = root.and_then(|r| path.strip_prefix(r).ok()).unwrap_or(path);
    let parts: Vec<String> = rel
        .components()
        .filter(|c| !matches!(c, std::path::Component::CurDir))
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    parts.join("/")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_zero_based() {
        assert_eq!(
            "0/4".parse::<Shard>().unwrap(),
            Shard { index: 0, count: 4 }
        );
        assert!("4/4".parse::<Shard>().is_err());
        assert!("1/0".parse::<Shard>().is_err());
        assert!("x".parse::<Shard>().is_err());
    }

    #[test]
    fn keys_are_relative_and_slashed() {
        let k = key(Path::new("data/a/b.urdf"), Some(Path::new("data")));
        assert_eq!(k, "a/b.urdf");
        assert_eq!(key(Path::new("./x/y.urdf"), None), "x/y.urdf");
    }

    #[test]
    fn every_key_in_exactly_one_shard() {
        for n in 1..=5 {
            for i in 0..200 {
                let k = format!("asset_{i}/robot.urdf");
                let hits = (0..n)
                    .filter(|&s| Shard { index: s, count: n }.contains(&k))
                    .count();
                assert_eq!(hits, 1);
            }
        }
    }
}
