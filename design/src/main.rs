fn main() {
    let out = std::path::Path::new("/tmp/cyc");
    let v = flapping_design::cmd::cycle::run(
        &flapping_wing::model::Params::default(),
        &flapping_design::cmd::cycle::Options { samples: 360, spring: None, plots: true },
        out,
    )
    .unwrap();
    println!("{v:#}");
}
