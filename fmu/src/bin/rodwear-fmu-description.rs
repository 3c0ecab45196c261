//! Writes the FMU's modelDescription.xml (generated from the variable table the library
//! uses) to the path given as the one argument, or to stdout.

use std::process::ExitCode;

fn main() -> ExitCode {
    let xml = rodwear_fmu::model_description_xml();
    match std::env::args_os().nth(1) {
        Some(path) => match std::fs::write(&path, xml) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("error: {}: {e}", std::path::Path::new(&path).display());
                ExitCode::FAILURE
            }
        },
        None => {
            print!("{xml}");
            ExitCode::SUCCESS
        }
    }
}
