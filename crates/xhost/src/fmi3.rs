//! The FMI 3.0 checks of afsmc-xhost (issue 15), through tests/fmi3_host:
//! each `build/fmi3/<Id>.fmu`'s library of this platform (FMI 3.0 platform
//! tuple) loaded as a plain C host does; a wrong token and a wrong nValues
//! refused; each FMU run alone for 2 s at 1 ms with its default inputs,
//! every Float64 output recorded every 100 steps (tag `fmi3-<Id>`), and the
//! second second run again from a serialized FMU state, which must give
//! the same bits. tests/cross_platform.rs compares the records across
//! platforms bit for bit.

use crate::fmi3_host::{load_fmu3, Inst3};
use afsmc_fmi3::ctypes::fmi3Error;
use std::path::Path;

const H: f64 = 1e-3;

/// Steps `k` in `from..to` of `inst`, reading the outputs every 100 steps.
fn run_steps(
    inst: &Inst3,
    (vrs, n): (&[u32], usize),
    from: usize,
    to: usize,
    mut each: impl FnMut(usize, &[f64]),
) -> Result<(), String> {
    let mut v = vec![0.0; n];
    for k in from..to {
        inst.step(k as f64 * H, H)?;
        if k % 100 == 99 {
            inst.get(vrs, &mut v)?;
            each(k + 1, &v);
        }
    }
    Ok(())
}

/// Runs the FMI 3.0 checks of `ids` and appends their records to `out`.
pub fn run(out: &mut String, build: &Path, ids: &[&str]) -> Result<(), String> {
    let scratch = std::env::temp_dir().join("afsmc-xhost-fmi3");
    std::fs::create_dir_all(&scratch).map_err(|e| e.to_string())?;
    for id in ids {
        let f = load_fmu3(&build.join("fmi3").join(format!("{id}.fmu")), &scratch)?;
        let bad = c"{00000000-0000-0000-0000-000000000000}";
        if Inst3::with_token(&f, "xhost3", bad)?.is_some() {
            return Err(format!("{id}: a wrong instantiation token was accepted"));
        }
        let (vrs, n) = f.float64_outputs();
        let inst = Inst3::new(&f, "xhost3")?;
        inst.init(0.0)?;
        if inst.get_status(&vrs, &mut vec![0.0; n + 1]) != fmi3Error {
            return Err(format!("{id}: a wrong nValues was not refused"));
        }
        // The refusal moved the instance to Terminated: a new run.
        inst.reset()?;
        inst.init(0.0)?;
        let tag = format!("fmi3-{id}");
        let mut second = Vec::new();
        run_steps(&inst, (&vrs, n), 0, 1000, |k, v| {
            crate::hex(out, &tag, k, v)
        })?;
        let state = inst.get_state()?;
        run_steps(&inst, (&vrs, n), 1000, 2000, |k, v| {
            crate::hex(out, &tag, k, v);
            second.extend(v.iter().map(|x| x.to_bits()));
        })?;
        // Back to t = 1 s through the serialized state: the same bits.
        let back = inst.deserialize(&inst.serialize(state)?)?;
        inst.set_state(back)?;
        let mut again = Vec::new();
        run_steps(&inst, (&vrs, n), 1000, 2000, |_, v| {
            again.extend(v.iter().map(|x| x.to_bits()))
        })?;
        if second != again {
            return Err(format!(
                "{id}: the restored state does not continue bit for bit"
            ));
        }
        inst.free_state(back)?;
        inst.free_state(state)?;
        inst.terminate()?;
        if inst.step_status(2.0, H) != fmi3Error {
            return Err(format!("{id}: fmi3DoStep in Terminated was not refused"));
        }
    }
    Ok(())
}
