//! Random sequences of FMI calls with random arguments against every FMU
//! of the one list (first byte: which), see afsmc_fuzz::run_calls.
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

static TARGETS: OnceLock<Vec<afsmc_fuzz::Target>> = OnceLock::new();

fuzz_target!(|data: &[u8]| {
    let t = TARGETS.get_or_init(afsmc_fuzz::compiled_in);
    if let Some((&which, rest)) = data.split_first() {
        afsmc_fuzz::run_calls(&t[which as usize % t.len()], rest);
    }
});
