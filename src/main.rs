fn main() {
    std::process::exit(derivcheck::cli::run(std::env::args_os()));
}
