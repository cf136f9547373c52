//! What a foot's camera sees: the shipped model with foot A held 40 mm out over socket s0 — the
//! pre-approach pose — 2 mm aside and turned 1°; its camera's image, the socket's tag found in
//! it and outlined, and the socket's pose estimated from the tag against the truth.
//!
//! `cargo run --example foot_camera -- [OUT.png]` writes the image (default
//! `foot_camera.png`; an existing file is never replaced).

use std::io::Write;
use std::path::PathBuf;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use plotters::prelude::*;
use stationarm::model::Foot;
use stationarm::sensing::FootView;
use stationarm::sim::Sim;

fn main() -> anyhow::Result<()> {
    let out = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "foot_camera.png".into()),
    );
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut sim = Sim::load(&root.join("models/stationarm.xml"))?;
    let s0 = sim.socket_index("s0")?;
    let turn = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 1f64.to_radians());
    let foot = sim.socket_pose(s0)
        * Translation3::new(0.002, 0.0, 0.04)
        * Isometry3::from_parts(Translation3::identity(), turn);
    let home = sim.arm().home(Foot::A).clone();
    sim.set_configuration(&foot, &home);
    let (w, h) = (640, 480);
    let mut view = FootView::new(sim.model(), sim.station(), w, h)?;
    let mut rgb = view.image(sim.qpos(), Foot::A)?;
    let seen = view.find(&rgb, Foot::A, s0)?;
    let truth = sim.foot_pose(Foot::A).inverse() * sim.socket_pose(s0);
    let error_mm =
        (seen.socket_in_foot.translation.vector - truth.translation.vector).norm() * 1000.0;
    let error_deg = (seen.socket_in_foot.rotation.inverse() * truth.rotation)
        .angle()
        .to_degrees();
    outline(&mut rgb, (w, h), &seen.tag.corners)?;
    let png = stationarm::media::encode_png(&rgb, w, h, png::Compression::High)?;
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&out)
        .and_then(|mut f| f.write_all(&png))
        .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", out.display()))?;
    println!(
        "found tag {} of s0 ({:.3} px reprojection error); socket estimated {error_mm:.3} mm and \
         {error_deg:.3} deg off the truth; wrote {}",
        seen.tag.id,
        seen.tag.reprojection_px,
        out.display()
    );
    Ok(())
}

/// The tag's found outline drawn on the image, with a dot on its first corner.
fn outline(rgb: &mut [u8], size: (u32, u32), corners: &[[f64; 2]; 4]) -> anyhow::Result<()> {
    let area = BitMapBackend::with_buffer(rgb, size).into_drawing_area();
    let px = |c: &[f64; 2]| (c[0].round() as i32, c[1].round() as i32);
    let mut path: Vec<(i32, i32)> = corners.iter().map(px).collect();
    path.push(px(&corners[0]));
    let green = RGBColor(40, 230, 60);
    area.draw(&PathElement::new(path, green.stroke_width(3)))?;
    area.draw(&Circle::new(px(&corners[0]), 6, green.filled()))?;
    area.present()?;
    Ok(())
}
