//! One slice of a sweep for a batch scheduler: the runs whose index `i` has
//! `i % count == index`, from `--shard I/N`, a Slurm job array or a Kubernetes Indexed Job.

use serde::{Deserialize, Serialize};

/// A shard of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard, from 0.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parses `I/N` (0 ≤ I < N ≤ 100000).
    pub fn parse(text: &str) -> Result<Shard, String> {
        let (i, n) = text
            .split_once('/')
            .ok_or_else(|| format!("shard `{text}` is not I/N"))?;
        let index: usize = i
            .trim()
            .parse()
            .map_err(|_| format!("shard index `{i}` is not a number"))?;
        let count: usize = n
            .trim()
            .parse()
            .map_err(|_| format!("shard count `{n}` is not a number"))?;
        if count == 0 || index >= count || count > 100_000 {
            return Err(format!(
                "shard {index}/{count}: the index must be below the count (at most 100000 shards)"
            ));
        }
        Ok(Shard { index, count })
    }

    /// The shard a batch scheduler assigned through the environment: a Slurm job array
    /// (`SLURM_ARRAY_TASK_ID` − `SLURM_ARRAY_TASK_MIN`, of `SLURM_ARRAY_TASK_COUNT`), or a
    /// Kubernetes Indexed Job (`JOB_COMPLETION_INDEX`, with the count from `shards`).
    pub fn from_env(shards: Option<usize>) -> Result<Option<Shard>, String> {
        Self::from_vars(shards, |name| {
            std::env::var(name).ok().filter(|v| !v.is_empty())
        })
    }

    fn from_vars(
        shards: Option<usize>,
        var: impl Fn(&str) -> Option<String>,
    ) -> Result<Option<Shard>, String> {
        if let (Some(i), Some(n)) = (var("SLURM_ARRAY_TASK_ID"), var("SLURM_ARRAY_TASK_COUNT")) {
            let id: usize = i
                .parse()
                .map_err(|_| format!("SLURM_ARRAY_TASK_ID `{i}` is not a number"))?;
            let min: usize = match var("SLURM_ARRAY_TASK_MIN") {
                Some(m) => m
                    .parse()
                    .map_err(|_| format!("SLURM_ARRAY_TASK_MIN `{m}` is not a number"))?,
                None => 0,
            };
            let index = id.checked_sub(min).ok_or_else(|| {
                format!("SLURM_ARRAY_TASK_ID {id} is below SLURM_ARRAY_TASK_MIN {min}")
            })?;
            return Shard::parse(&format!("{index}/{n}")).map(Some);
        }
        if let Some(i) = var("JOB_COMPLETION_INDEX") {
            let n = shards
                .ok_or("JOB_COMPLETION_INDEX is set: give the number of shards with --shards")?;
            return Shard::parse(&format!("{i}/{n}")).map(Some);
        }
        Ok(None)
    }

    /// Whether run `run` is in this shard.
    pub fn contains(&self, run: u64) -> bool {
        run % self.count as u64 == self.index as u64
    }

    /// Runs of a sweep of `runs` in this shard.
    pub fn size(&self, runs: u64) -> u64 {
        (runs + (self.count - 1 - self.index) as u64) / self.count as u64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_runs() {
        let shards: Vec<Shard> = (0..3)
            .map(|i| Shard::parse(&format!("{i}/3")).unwrap())
            .collect();
        for run in 0..20 {
            assert_eq!(shards.iter().filter(|s| s.contains(run)).count(), 1);
        }
        for runs in [0u64, 1, 2, 3, 7, 40] {
            let total: u64 = shards.iter().map(|s| s.size(runs)).sum();
            assert_eq!(total, runs);
            for s in &shards {
                assert_eq!(
                    s.size(runs),
                    (0..runs).filter(|&r| s.contains(r)).count() as u64
                );
            }
        }
        assert!(
            Shard::parse("3/3").is_err()
                && Shard::parse("x").is_err()
                && Shard::parse("1/0").is_err()
        );
    }

    #[test]
    fn a_slurm_array_starting_at_one_gives_shards_from_zero() {
        let vars = |id: &'static str| {
            move |name: &str| match name {
                "SLURM_ARRAY_TASK_ID" => Some(id.to_string()),
                "SLURM_ARRAY_TASK_COUNT" => Some("4".to_string()),
                "SLURM_ARRAY_TASK_MIN" => Some("1".to_string()),
                _ => None,
            }
        };
        assert_eq!(
            Shard::from_vars(None, vars("1")).unwrap(),
            Some(Shard { index: 0, count: 4 })
        );
        assert_eq!(
            Shard::from_vars(None, vars("4")).unwrap(),
            Some(Shard { index: 3, count: 4 })
        );
        let k8s = |name: &str| (name == "JOB_COMPLETION_INDEX").then(|| "2".to_string());
        assert!(Shard::from_vars(None, k8s).is_err());
        assert_eq!(
            Shard::from_vars(Some(3), k8s).unwrap(),
            Some(Shard { index: 2, count: 3 })
        );
    }
}
