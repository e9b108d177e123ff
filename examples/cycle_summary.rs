//! Prints the constant-speed cycle summary and the strokes at the default parameters.
use flapping_wing::model::{cycle, Params, Vehicle};

fn main() {
    let v = Vehicle::new(Params::default()).expect("defaults are valid");
    let t = std::time::Instant::now();
    let c = cycle::constant_speed_cycle(&v, cycle::DEFAULT_SAMPLES);
    let dt = t.elapsed();
    println!("{:#?}", c.summary);
    for s in cycle::strokes(&v) {
        println!(
            "flap {:.3}..{:.3} deg, crank at min {:.2} max {:.2} deg, up {:.2} down {:.2} deg",
            s.flap_min.to_degrees(),
            s.flap_max.to_degrees(),
            s.crank_at_min.to_degrees(),
            s.crank_at_max.to_degrees(),
            s.upstroke_crank.to_degrees(),
            s.downstroke_crank.to_degrees()
        );
    }
    let [r, l] = cycle::strokes(&v);
    let lag = |a: f64, b: f64| (b - a).rem_euclid(2.0 * std::f64::consts::PI).to_degrees();
    println!(
        "left wing after right wing: top {:.2} deg, bottom {:.2} deg of crank",
        lag(r.crank_at_max, l.crank_at_max),
        lag(r.crank_at_min, l.crank_at_min)
    );
    println!(
        "mount {:.4} deg, cycle took {:?}",
        v.linkage().mount().to_degrees(),
        dt
    );
}
