//! `walk model compose`: the settings checked, the model composed, written to a file that did
//! not exist (once the file written loads back as a model), and what was made printed with the
//! command that walks it.

use std::path::Path;

use anyhow::{bail, Result};
use stationarm::compose::{compose, write_new, ComposeRequest};

use crate::cli::ComposeArgs;
use crate::say;

/// Runs `walk model compose`.
pub fn compose_cmd(args: ComposeArgs) -> Result<()> {
    let req = request(&args)?;
    refuse_existing(&args.out)?;
    let composed = compose(&req)?;
    write_new(&composed.xml, &args.out)?;
    let out = args.out.display();
    say!(
        "wrote {out}: {} hinges ({}), feet {} -> foot_a, {} -> foot_b, {} sockets ({}), foot A on {} at start",
        composed.joints.len(),
        composed.joints.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>().join(", "),
        args.feet[0],
        args.feet[1],
        composed.sockets.len(),
        composed.sockets.join(", "),
        composed.start,
    )?;
    let home: Vec<String> = composed
        .joints
        .iter()
        .map(|(_, q)| format!("{:.1}", q.to_degrees()))
        .collect();
    let how = match composed.home_found {
        None => "as given".to_string(),
        Some(0) => "all hinges at 0".to_string(),
        Some(k) => format!("draw {k}"),
    };
    let at_least = if composed.home_clearance_at_least {
        "at least "
    } else {
        ""
    };
    say!(
        "home (deg): {} ({how}), {at_least}{:.1} mm clear of the station and between the links",
        home.join(", "),
        composed.home_clearance_m * 1000.0
    )?;
    let next = composed
        .sockets
        .iter()
        .find(|s| **s != composed.start)
        .map_or_else(String::new, |s| format!(" --route {},{s}", composed.start));
    say!("walk it: walk --model {out}{next}")?;
    Ok(())
}

/// A file (or a link, even a dangling one) at `out` is the user's: never replaced.
fn refuse_existing(out: &Path) -> Result<()> {
    if std::fs::symlink_metadata(out).is_ok() {
        bail!(
            "{} exists: compose writes a new file and never replaces one",
            out.display()
        );
    }
    Ok(())
}

/// A finite number within `[lo, hi]`, or the error naming `flag`.
fn within(flag: &str, v: f64, lo: f64, hi: f64) -> Result<f64> {
    if !v.is_finite() || v < lo || v > hi {
        bail!("{flag} {v} is out of range [{lo}, {hi}]");
    }
    Ok(v)
}

fn offset(flag: &str, v: &Option<Vec<f64>>) -> Result<[f64; 3]> {
    let mut out = [0.0; 3];
    if let Some(v) = v {
        if v.len() != 3 {
            bail!("{flag} takes X,Y,Z (mm), three numbers; got {}", v.len());
        }
        for (o, x) in out.iter_mut().zip(v) {
            *o = within(flag, *x, -1000.0, 1000.0)? / 1000.0;
        }
    }
    Ok(out)
}

fn request(args: &ComposeArgs) -> Result<ComposeRequest> {
    if args.feet.len() != 2 {
        bail!(
            "--feet takes FOOT_A,FOOT_B, the arm's two end links; got {}",
            args.feet.join(",")
        );
    }
    if args.feet[0] == args.feet[1] {
        bail!(
            "--feet gives `{}` twice: FOOT_A and FOOT_B are the arm's two end links, two different links",
            args.feet[0]
        );
    }
    let home = match &args.home {
        Some(deg) => Some(
            deg.iter()
                .map(|d| within("--home", *d, -3600.0, 3600.0).map(f64::to_radians))
                .collect::<Result<Vec<f64>>>()?,
        ),
        None => None,
    };
    let out_dir = match args.out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    if !out_dir.is_dir() {
        bail!(
            "-o {}: the folder {} does not exist",
            args.out.display(),
            out_dir.display()
        );
    }
    Ok(ComposeRequest {
        arm: args.arm.clone(),
        station: args.station.clone(),
        feet: [args.feet[0].clone(), args.feet[1].clone()],
        start: args.start.clone(),
        latch_offset_m: [
            offset("--latch-offset-a", &args.latch_offset_a)?,
            offset("--latch-offset-b", &args.latch_offset_b)?,
        ],
        home,
        servo: (
            within("--kp", args.kp, 1e-6, 1e6)?,
            within("--kv", args.kv, 0.0, 1e6)?,
        ),
        armature: within("--armature", args.armature, 0.0, 10.0)?,
        margin_m: within("--margin-mm", args.margin_mm, 0.0, 1000.0)? / 1000.0,
        out_dir,
    })
}
