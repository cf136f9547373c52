//! Trust: a results folder from someone else never reaches outside itself, a child process
//! never hangs a run, a sweep is identified by its content, and a user's model is checked when
//! it loads. One module per behaviour; each test is named after the symptom it guards against.

#[path = "../common/mod.rs"]
mod common;

mod hangs_of_children;
mod video_reported_only_when_written;
