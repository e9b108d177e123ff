//! The safe [`Instance`] driven in-process (no C), for the FMUs' tests of bad inputs and
//! long runs.

use super::host::Captured;
use super::hosted::vr;
use fmi_export::instance::Instance;
use fmi_export::model::Model;

/// A co-simulation instance of `M` with a capturing logger, set up from t = 0 and in
/// initialization mode, with these Real variables set (panics on a refusal).
pub fn initializing<M: Model>(reals: &[(&str, f64)]) -> (Instance<M>, Captured) {
    let log = Captured::default();
    let mut i = Instance::<M>::new("test", Box::new(log.clone()), false);
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    for (n, x) in reals {
        i.set_real(&[vr::<M>(n)], &[*x])
            .unwrap_or_else(|f| panic!("{n}: {}", f.message));
    }
    (i, log)
}

/// The Real variables `names` (panics on a refusal).
pub fn get_reals<M: Model>(i: &mut Instance<M>, names: &[&str]) -> Vec<f64> {
    let vrs: Vec<u32> = names.iter().map(|n| vr::<M>(n)).collect();
    let mut v = vec![0.0; vrs.len()];
    i.get_real(&vrs, &mut v)
        .unwrap_or_else(|f| panic!("{}", f.message));
    v
}
