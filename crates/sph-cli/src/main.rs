use signal_hook::consts::{SIGINT, SIGTERM};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

fn main() -> ExitCode {
    // Ctrl-C (SIGINT) and SIGTERM (what `timeout`, Slurm and `docker stop`
    // send) stop a run at the end of its step, with a checkpoint from which
    // `--resume` continues bit for bit.
    let stop = Arc::new(AtomicBool::new(false));
    let terminated = Arc::new(AtomicBool::new(false));
    for (signal, flag) in [(SIGINT, &stop), (SIGTERM, &stop), (SIGTERM, &terminated)] {
        if let Err(e) = signal_hook::flag::register(signal, Arc::clone(flag)) {
            eprintln!("warning: signal {signal} will not stop runs cleanly: {e}");
        }
    }
    match sph_cli::run_until(std::env::args_os(), stop) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            if let Some(clap_err) = err.downcast_ref::<clap::Error>() {
                // --help and --version are "errors" to clap; let it print them.
                clap_err.exit();
            }
            eprintln!("error: {err:#}");
            if err.downcast_ref::<sph_cli::Interrupted>().is_some() {
                // The shell's convention: 128 + the signal's number.
                return ExitCode::from(if terminated.load(Ordering::Relaxed) {
                    143
                } else {
                    130
                });
            }
            ExitCode::FAILURE
        }
    }
}
