//! The report pages, what a user shares: `report.html` of a walk ([`walk_page`], or
//! [`walk_folder_page`] from a walk's folder) and the HTML and SVG pieces of a sweep's or a
//! merge's (`crate::sweep::page`). Each is one self-contained file — inline style and inline
//! SVG, nothing from the network; a walk's page carries its 3D replay's script and three.js
//! inline too, and the rest works without script — that reads as a lab report and prints;
//! frames, video and plots are referenced relative to the page. The HTML is written with `maud`
//! templates: every text spliced in (from a model, a report, `runs.jsonl`, a user's file
//! names) is escaped by construction.
//!
//! Owns: the pages' HTML. Must not touch: MuJoCo, planning, the output folder (callers write
//! the page through it).

pub(crate) mod histogram;
pub(crate) mod html;
mod outline;
mod replay_section;
mod station_section;
mod step_table;
pub(crate) mod svg;
mod walk_files;
mod walk_page;

pub use walk_files::{feet_track, key_frames, walk_folder_page, TRACK_POINTS};
pub use walk_page::{walk_page, WalkPageInput};
