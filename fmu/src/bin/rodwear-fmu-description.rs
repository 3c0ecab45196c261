//! Writes the FMU's modelDescription.xml (generated from the variable table the library
//! uses) to the path given as the one argument, or to stdout. A write that fails (a full disk,
//! a closed stdout) is an error message and exit status 1, never a panic.

use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
    let xml = rodwear_fmu::model_description_xml();
    let (result, target) = match std::env::args_os().nth(1) {
        Some(path) => (
            std::fs::write(&path, &xml),
            std::path::Path::new(&path).display().to_string(),
        ),
        None => {
            let mut out = std::io::stdout().lock();
            (
                out.write_all(xml.as_bytes()).and_then(|()| out.flush()),
                "standard output".to_string(),
            )
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // stderr may be closed too: nothing more to do then.
            let _ = writeln!(std::io::stderr(), "error: {target}: {e}");
            ExitCode::FAILURE
        }
    }
}
