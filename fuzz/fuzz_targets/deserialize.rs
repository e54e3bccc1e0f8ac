//! Bytes into fmi2DeSerializeFMUstate of every FMU of the one list (first byte:
//! which), see afsmc_fuzz::run_deserialize.
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

type Targets = (Vec<afsmc_fuzz::Target>, Vec<Vec<u8>>);
static TARGETS: OnceLock<Targets> = OnceLock::new();

fuzz_target!(|data: &[u8]| {
    let (t, valid) = TARGETS.get_or_init(|| {
        let t = afsmc_fuzz::compiled_in();
        let v = t.iter().map(afsmc_fuzz::valid_state_bytes).collect();
        (t, v)
    });
    if let Some((&which, rest)) = data.split_first() {
        let k = which as usize % t.len();
        afsmc_fuzz::run_deserialize(&t[k], &valid[k], rest);
    }
});
