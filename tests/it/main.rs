//! The integration tests of stationarm, one binary (it links MuJoCo once): one module per
//! behaviour, named after it, and `support`, what they share. The tests run as threads of one
//! process, so none changes what the process shares (its environment, its current folder) or
//! writes to a fixed path; each works in a temporary folder of its own and gives a child process
//! its own environment.
//!
//! Run one module with `cargo test --test it MODULE::`, e.g.
//! `cargo test --test it trust::hangs_of_children::`.

// Test code unwraps: a panic is a failing test with its message.
#![allow(clippy::unwrap_used)]

mod support;

mod arm_never_dropped;
mod bring_your_own_arm;
mod clearance_and_contacts;
mod cluttered_station;
mod code_map_is_true;
mod code_stays_small;
mod command_line;
mod composes_a_model;
mod container_recipe;
mod docks_by_camera;
mod examples_run;
mod executor_refuses_unsafe_steps;
mod failures_end_cleanly;
mod fk_matches_mujoco;
mod frames_pipeline;
mod frames_show_the_arm;
mod ik_roundtrip;
mod landing_within_tolerance;
#[cfg(feature = "viewer")]
mod live_viewer;
mod module_layers_hold;
mod one_foot_always_latched;
mod one_run_per_folder;
mod planner_never_panics;
mod refusals_explain_themselves;
mod report_pages_load_in_a_browser;
mod runaway_settings_refused;
mod runs_keep_what_they_did_not_write;
mod same_seed_same_telemetry;
mod scenario_files;
mod servos_and_sensors_as_on_orbit;
mod sharded_sweeps_merge_byte_for_byte;
mod sweeps_land_within_tolerance;
mod sweeps_resume_merge_and_replay;
mod trust;
mod video_is_an_mp4_or_an_animated_png;
mod walks_anywhere_on_the_station;
mod walks_the_chinese_space_station;
