//! mesoshock's entry point: parse, call, map the error to an exit code.

use clap::Parser;

fn main() {
    let cli = mesoshock::cli::Cli::parse();
    if let Err(f) = mesoshock::cli::run(cli) {
        mesoshock::note!("error: {}", f.message());
        std::process::exit(f.exit_code());
    }
}
