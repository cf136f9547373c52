//! Trust: a results folder from someone else never reaches outside itself, a child process
//! never hangs a run, a sweep is identified by its content, and a user's model is checked when
//! it loads. One module per behaviour; each test is named after the symptom it guards against.

mod errors_that_mislead;
mod hangs_of_children;
mod identity_of_a_sweep;
mod losing_a_users_results;
mod model_checked_at_load;
mod model_path_errors;
mod reaching_outside_the_folder;
mod sweep_reads;
mod unbounded_reads;
mod video_reported_only_when_written;
