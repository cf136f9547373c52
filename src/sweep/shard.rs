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

    /// The most shards a sweep is cut into.
    pub const MAX_COUNT: usize = 100_000;

    /// Parses `I/N` (0 ≤ I < N ≤ [`Shard::MAX_COUNT`]).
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
        let shard = Shard { index, count };
        if !shard.is_valid() {
            return Err(format!(
                "shard {index}/{count}: the index must be below the count (at most {} shards)",
                Shard::MAX_COUNT
            ));
        }
        Ok(shard)
    }

    /// Whether `1 ≤ count ≤ MAX_COUNT` and `index < count`.
    pub fn is_valid(&self) -> bool {
        (1..=Shard::MAX_COUNT).contains(&self.count) && self.index < self.count
    }

    /// The shard from the command line (`--shard I/N`, `--shards N`) and the environment a
    /// batch scheduler set: all or nothing, so a cluster task never runs the whole sweep by
    /// mistake. See [`Shard::resolve`] for the rules.
    pub fn from_settings(flag: Option<&str>, shards: Option<usize>) -> Result<Shard, String> {
        Self::resolve(flag, shards, |name| {
            std::env::var(name).ok().filter(|v| !v.is_empty())
        })
    }

    /// The shard from `--shard` (`flag`), `--shards` and the variables `var` gives:
    ///
    /// - a Slurm job array sets `SLURM_ARRAY_TASK_ID` and `SLURM_ARRAY_TASK_COUNT` (and
    ///   `SLURM_ARRAY_TASK_MIN`) together: one without the other is an error naming them;
    /// - a Kubernetes Indexed Job sets `JOB_COMPLETION_INDEX`, whose count comes from
    ///   `--shards`; both schedulers' variables at once are an error;
    /// - `--shards N` without an index (`--shard`, `JOB_COMPLETION_INDEX`,
    ///   `SLURM_ARRAY_TASK_ID`) is an error, and so is an `N` that disagrees with
    ///   `SLURM_ARRAY_TASK_COUNT` (with or without `--shard`) or with `--shard`'s count;
    /// - `SLURM_ARRAY_TASK_ID` below `SLURM_ARRAY_TASK_MIN` is an error naming both;
    /// - `--shard I/N` inside a job names the job's own task: `I` must be
    ///   `JOB_COMPLETION_INDEX`, or `SLURM_ARRAY_TASK_ID` (that minus `SLURM_ARRAY_TASK_MIN`
    ///   also agrees); `N` may differ from the array's count, so some shards of a sweep can be
    ///   rerun by themselves;
    /// - nothing at all is the whole sweep.
    pub fn resolve(
        flag: Option<&str>,
        shards: Option<usize>,
        var: impl Fn(&str) -> Option<String>,
    ) -> Result<Shard, String> {
        let slurm = slurm_task(&var)?;
        let k8s = var("JOB_COMPLETION_INDEX")
            .map(|i| number("JOB_COMPLETION_INDEX", &i))
            .transpose()?;
        if slurm.is_some() && k8s.is_some() {
            return Err(
                "both SLURM_ARRAY_TASK_ID and JOB_COMPLETION_INDEX are set: \
                 the shard's index would be ambiguous; unset the one that is not this job's"
                    .into(),
            );
        }
        if let Some(text) = flag {
            let shard = Shard::parse(text)?;
            return shard.agrees(shards, slurm, k8s).map(|()| shard);
        }
        match (slurm, k8s, shards) {
            (Some(task), _, _) => task.shard(shards),
            (None, Some(i), Some(n)) => Shard::parse(&format!("{i}/{n}")),
            (None, Some(_), None) => {
                Err("JOB_COMPLETION_INDEX is set: give the number of shards with --shards".into())
            }
            (None, None, Some(n)) => Err(format!(
                "--shards {n} without a shard index: give --shard I/{n}, or run it as a task \
                 that sets JOB_COMPLETION_INDEX (Kubernetes) or SLURM_ARRAY_TASK_ID and \
                 SLURM_ARRAY_TASK_COUNT (Slurm)"
            )),
            (None, None, None) => Ok(Shard::ALL),
        }
    }

    /// Checks `--shard` against `--shards` and the job's variables.
    fn agrees(
        &self,
        shards: Option<usize>,
        slurm: Option<SlurmTask>,
        k8s: Option<usize>,
    ) -> Result<(), String> {
        let me = format!("--shard {}/{}", self.index, self.count);
        if let Some(n) = shards.filter(|&n| n != self.count) {
            return Err(format!("{me} disagrees with --shards {n}"));
        }
        if let Some(i) = k8s.filter(|&i| i != self.index) {
            return Err(format!("{me} disagrees with JOB_COMPLETION_INDEX {i}"));
        }
        if let Some(t) = slurm {
            t.agrees(shards)?;
        }
        if let Some(t) = slurm.filter(|t| t.id != self.index && t.index != self.index) {
            return Err(format!(
                "{me} disagrees with SLURM_ARRAY_TASK_ID {} (SLURM_ARRAY_TASK_MIN {}): \
                 each task of the array must run its own shard",
                t.id, t.min
            ));
        }
        Ok(())
    }

    /// Whether run `run` is in this shard (none is in a shard that is not valid).
    pub fn contains(&self, run: u64) -> bool {
        self.is_valid() && run % self.count as u64 == self.index as u64
    }

    /// Runs of a sweep of `runs` in this shard (0 for a shard that is not valid).
    pub fn size(&self, runs: u64) -> u64 {
        if !self.is_valid() {
            return 0;
        }
        let (count, index) = (self.count as u64, self.index as u64);
        runs / count + u64::from(runs % count > index)
    }
}

/// A Slurm array task's variables.
#[derive(Debug, Clone, Copy)]
struct SlurmTask {
    id: usize,
    min: usize,
    /// `id − min`, the task's place in the array.
    index: usize,
    count: usize,
}

impl SlurmTask {
    /// Its shard: `SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN` of `SLURM_ARRAY_TASK_COUNT`.
    fn shard(self, shards: Option<usize>) -> Result<Shard, String> {
        self.agrees(shards)?;
        Shard::parse(&format!("{}/{}", self.index, self.count))
    }

    /// Checks `--shards` against `SLURM_ARRAY_TASK_COUNT`.
    fn agrees(self, shards: Option<usize>) -> Result<(), String> {
        match shards.filter(|&n| n != self.count) {
            Some(n) => Err(format!(
                "--shards {n} disagrees with SLURM_ARRAY_TASK_COUNT {}: to run some shards of a \
                 sweep by themselves, give each task --shard $SLURM_ARRAY_TASK_ID/{n} \
                 without --shards",
                self.count
            )),
            None => Ok(()),
        }
    }
}

/// The Slurm array task's variables, all or none of them.
fn slurm_task(var: &impl Fn(&str) -> Option<String>) -> Result<Option<SlurmTask>, String> {
    let (id, count) = (var("SLURM_ARRAY_TASK_ID"), var("SLURM_ARRAY_TASK_COUNT"));
    let (id, count) = match (id, count) {
        (Some(i), Some(n)) => (i, n),
        (None, None) => return Ok(None),
        (Some(_), None) => {
            return Err(
                "SLURM_ARRAY_TASK_ID is set without SLURM_ARRAY_TASK_COUNT: \
                 a Slurm array task sets both; set the count, or unset the id"
                    .into(),
            )
        }
        (None, Some(_)) => {
            return Err(
                "SLURM_ARRAY_TASK_COUNT is set without SLURM_ARRAY_TASK_ID: \
                 a Slurm array task sets both; set the id, or unset the count"
                    .into(),
            )
        }
    };
    let min = match var("SLURM_ARRAY_TASK_MIN") {
        Some(m) => number("SLURM_ARRAY_TASK_MIN", &m)?,
        None => 0,
    };
    let id = number("SLURM_ARRAY_TASK_ID", &id)?;
    let index = id.checked_sub(min).ok_or_else(|| {
        format!(
            "SLURM_ARRAY_TASK_ID {id} is below SLURM_ARRAY_TASK_MIN {min}: \
             a Slurm array task's id is at least the array's first"
        )
    })?;
    Ok(Some(SlurmTask {
        id,
        min,
        index,
        count: number("SLURM_ARRAY_TASK_COUNT", &count)?,
    }))
}

/// A variable's value as a number, or an error naming it.
fn number(name: &str, value: &str) -> Result<usize, String> {
    value
        .trim()
        .parse()
        .map_err(|_| format!("{name} `{value}` is not a number"))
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
            Shard::resolve(None, None, vars("1")).unwrap(),
            Shard { index: 0, count: 4 }
        );
        assert_eq!(
            Shard::resolve(None, None, vars("4")).unwrap(),
            Shard { index: 3, count: 4 }
        );
        let k8s = |name: &str| (name == "JOB_COMPLETION_INDEX").then(|| "2".to_string());
        assert!(Shard::resolve(None, None, k8s).is_err());
        assert_eq!(
            Shard::resolve(None, Some(3), k8s).unwrap(),
            Shard { index: 2, count: 3 }
        );
    }

    /// An environment of the given variables only.
    fn env(vars: &'static [(&'static str, &'static str)]) -> impl Fn(&str) -> Option<String> {
        move |name| {
            vars.iter()
                .find(|(k, _)| *k == name)
                .map(|(_, v)| v.to_string())
        }
    }

    #[test]
    fn shards_without_an_index_is_an_error_naming_the_variables() {
        let err = Shard::resolve(None, Some(4), env(&[])).unwrap_err();
        for name in [
            "--shards 4",
            "--shard",
            "JOB_COMPLETION_INDEX",
            "SLURM_ARRAY_TASK_ID",
        ] {
            assert!(err.contains(name), "{name}: {err}");
        }
        assert_eq!(Shard::resolve(None, None, env(&[])).unwrap(), Shard::ALL);
    }

    #[test]
    fn a_slurm_array_id_without_its_count_and_the_reverse_are_errors() {
        for vars in [
            &[("SLURM_ARRAY_TASK_ID", "2")][..],
            &[("SLURM_ARRAY_TASK_COUNT", "4")][..],
        ] {
            let vars: &'static [_] = Box::leak(vars.to_vec().into_boxed_slice());
            for shards in [None, Some(4)] {
                let err = Shard::resolve(None, shards, env(vars)).unwrap_err();
                assert!(
                    err.contains("SLURM_ARRAY_TASK_ID") && err.contains("SLURM_ARRAY_TASK_COUNT"),
                    "{err}"
                );
            }
            let err = Shard::resolve(Some("2/4"), None, env(vars)).unwrap_err();
            assert!(err.contains("without"), "{err}");
        }
        let err = Shard::resolve(
            None,
            None,
            env(&[
                ("SLURM_ARRAY_TASK_ID", "1"),
                ("SLURM_ARRAY_TASK_COUNT", "2"),
                ("JOB_COMPLETION_INDEX", "1"),
            ]),
        )
        .unwrap_err();
        assert!(
            err.contains("SLURM_ARRAY_TASK_ID") && err.contains("JOB_COMPLETION_INDEX"),
            "{err}"
        );
    }

    #[test]
    fn an_index_from_the_environment_that_disagrees_with_a_flag_is_an_error() {
        let k8s = env(&[("JOB_COMPLETION_INDEX", "2")]);
        let err = Shard::resolve(Some("1/4"), None, &k8s).unwrap_err();
        assert!(
            err.contains("--shard 1/4") && err.contains("JOB_COMPLETION_INDEX 2"),
            "{err}"
        );
        assert_eq!(
            Shard::resolve(Some("2/4"), Some(4), &k8s).unwrap(),
            Shard { index: 2, count: 4 }
        );
        let err = Shard::resolve(Some("2/4"), Some(3), &k8s).unwrap_err();
        assert!(err.contains("--shards 3"), "{err}");
        let slurm = env(&[
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "2"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
        ]);
        // Rerunning shards 1 and 3 of 4 as an array of two tasks: the flag names the task.
        assert_eq!(
            Shard::resolve(Some("3/4"), None, &slurm).unwrap(),
            Shard { index: 3, count: 4 }
        );
        assert_eq!(
            Shard::resolve(Some("2/4"), None, &slurm).unwrap(),
            Shard { index: 2, count: 4 }
        );
        let err = Shard::resolve(Some("0/1"), None, &slurm).unwrap_err();
        assert!(
            err.contains("--shard 0/1") && err.contains("SLURM_ARRAY_TASK_ID 3"),
            "{err}"
        );
        let err = Shard::resolve(None, Some(4), &slurm).unwrap_err();
        assert!(
            err.contains("--shards 4") && err.contains("SLURM_ARRAY_TASK_COUNT 2"),
            "{err}"
        );
        let array = env(&[
            ("SLURM_ARRAY_TASK_ID", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "2"),
        ]);
        assert_eq!(
            Shard::resolve(None, Some(2), &array).unwrap(),
            Shard { index: 1, count: 2 }
        );
    }

    #[test]
    fn a_slurm_task_id_below_the_arrays_first_is_an_error_naming_both_not_a_panic() {
        let below = env(&[
            ("SLURM_ARRAY_TASK_ID", "0"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
        ]);
        for flag in [None, Some("1/4")] {
            let err = Shard::resolve(flag, None, &below).unwrap_err();
            assert!(
                err.contains("SLURM_ARRAY_TASK_ID 0 is below SLURM_ARRAY_TASK_MIN 1"),
                "{flag:?}: {err}"
            );
        }
    }

    #[test]
    fn shards_that_disagree_with_the_slurm_array_are_an_error_with_a_shard_flag_too() {
        let slurm = env(&[
            ("SLURM_ARRAY_TASK_ID", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "2"),
        ]);
        let err = Shard::resolve(Some("1/4"), Some(4), &slurm).unwrap_err();
        assert!(
            err.contains("--shards 4") && err.contains("SLURM_ARRAY_TASK_COUNT 2"),
            "{err}"
        );
        assert_eq!(
            Shard::resolve(Some("1/2"), Some(2), &slurm).unwrap(),
            Shard { index: 1, count: 2 }
        );
    }

    #[test]
    fn a_shard_that_is_not_valid_holds_no_run_and_does_not_divide_by_zero() {
        for shard in [Shard { index: 0, count: 0 }, Shard { index: 3, count: 3 }] {
            assert!(!shard.is_valid());
            assert!(!shard.contains(0) && !shard.contains(7));
            assert_eq!(shard.size(10), 0);
        }
        assert_eq!(Shard { index: 0, count: 1 }.size(u64::MAX), u64::MAX);
    }
}
