fn main() {
    // Rust ignores SIGPIPE, so printing to a closed pipe panics; restore the default, under
    // which the process ends quietly as every Unix filter does.
    #[cfg(unix)]
    // SAFETY: setting a signal's disposition to its default before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    std::process::exit(derivcheck::cli::run(std::env::args_os()));
}
