//! Progress of long runs: a bar with an ETA on a terminal, plain lines otherwise.
