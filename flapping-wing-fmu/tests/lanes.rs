//! The strip blocks compute in AVX lanes where the CPU has x86-64-v3 and in SSE2 lanes
//! elsewhere (src/model/aero/lanes.rs). Both must give the same bits: every output after the
//! 2 s default experiment, torque-driven and at prescribed speed, at 20 and at 7 strips per
//! wing (a partly filled last block), and the constant-speed cycle.

use flapping_wing::model::aero::{avx_in_use, use_avx};
use flapping_wing::model::cycle::{constant_speed_cycle, DEFAULT_SAMPLES};
use flapping_wing::model::{Params, Vehicle};
use flapping_wing_fmu::VehicleFmu;
use fmi_export::instance::{Instance, Quiet};

/// Value references 50..=83: every output and state derivative.
const OUTPUTS: std::ops::RangeInclusive<u32> = 50..=83;

/// Every real output after `steps` doSteps of 1 ms, as bits.
fn run(prescribed: bool, strips: i32, steps: u32) -> Vec<u64> {
    let mut i = Instance::<VehicleFmu>::new("lanes", Box::new(Quiet), false);
    i.setup_experiment(None, 0.0, None).unwrap();
    i.set_boolean(&[200], &[prescribed]).unwrap();
    i.set_integer(&[100], &[strips]).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    let mut bits = Vec::new();
    let vrs: Vec<u32> = OUTPUTS.filter(|vr| !(76..80).contains(vr)).collect();
    let mut out = vec![0.0; vrs.len()];
    for k in 0..steps {
        i.do_step(f64::from(k) * 1e-3, 1e-3).unwrap();
        if k % 100 == 99 {
            i.get_real(&vrs, &mut out).unwrap();
            bits.extend(out.iter().map(|x| x.to_bits()));
        }
    }
    bits
}

#[test]
fn avx_and_sse2_lanes_give_the_same_bits() {
    let wide = avx_in_use();
    // The AVX lanes need x86-64-v3 (AVX2, FMA, BMI1/2, LZCNT, ...): never without AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    assert!(
        !wide || (std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")),
        "AVX lanes on a CPU without AVX2 and FMA"
    );
    if !wide {
        eprintln!("no AVX lanes on this CPU: only the SSE2 lanes run (the comparison is vacuous)");
    }
    let v = Vehicle::new(Params::default()).unwrap();
    let mut runs = Vec::new();
    for allowed in [true, false] {
        use_avx(allowed);
        assert_eq!(avx_in_use(), wide && allowed);
        let cycle = constant_speed_cycle(&v, DEFAULT_SAMPLES);
        let loads: Vec<u64> = cycle
            .samples
            .iter()
            .map(|s| s.load.total.to_bits())
            .collect();
        runs.push((
            run(false, 20, 2000),
            run(true, 20, 2000),
            run(false, 7, 1000),
            loads,
            cycle.summary.mean_lift.to_bits(),
        ));
    }
    use_avx(true);
    assert!(runs[0].0.len() == 20 * 30 && runs[0].2.len() == 10 * 30);
    assert!(runs[0] == runs[1], "AVX and SSE2 lanes differ");
}
