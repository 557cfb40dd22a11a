fn main() -> std::process::ExitCode {
    uvlab::cli::main()
}
