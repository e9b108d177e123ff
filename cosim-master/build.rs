//! Compiles src/logger.c, the fmi2 logger that formats an FMU's variadic messages (vsnprintf).

fn main() {
    println!("cargo:rerun-if-changed=src/logger.c");
    cc::Build::new()
        .file("src/logger.c")
        .warnings(true)
        .extra_warnings(true)
        .warnings_into_errors(true)
        .compile("cosim_master_logger");
}
