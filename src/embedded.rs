//! The controllers' cost on the target (docs/embedded.md): every
//! controller loop of build/ run with its law in the firmware on each core,
//! checked against the FMU loop, and its cost per update.

use std::path::Path;

use crate::firmware::{self, Core, ImageSize};
use crate::master::{self, PilCost, PilTarget, SimOptions};
use crate::ssp::{self, loops::LoopKind};

/// The loops of the cost table: one per controller law and variant (the
/// torque baseline's drives share its law, so it is measured once, on the
/// ideal drive).
pub const COST_LOOPS: [LoopKind; 5] = [
    LoopKind::Voltage,
    LoopKind::VoltageFeedForward,
    LoopKind::Torque,
    LoopKind::JointPid,
    LoopKind::ComputedTorque,
];

/// One controller on one core.
#[derive(Debug, Clone)]
pub struct CostRow {
    pub kind: LoopKind,
    pub cost: PilCost,
    /// Rows of the run, every one equal to the FMU loop's to the bit.
    pub rows: usize,
}

/// The cost table, and the firmware image of each core.
#[derive(Debug, Clone)]
pub struct CostTable {
    pub seconds: f64,
    pub rows: Vec<CostRow>,
    pub images: Vec<(Core, ImageSize)>,
}

/// Runs `kind`'s loop of build/ for `seconds` with its law on `core` and
/// checks it against the FMU loop to the bit. The firmware must be built.
pub fn pil_loop(root: &Path, kind: LoopKind, core: Core, seconds: f64) -> Result<CostRow, String> {
    let path = root.join("build").join(kind.ssp_name());
    let loaded = ssp::load(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let system = loaded.system.clone();
    let opts = SimOptions {
        stop: seconds,
        pil: Some(PilTarget::of(root, core)),
        ..SimOptions::default()
    };
    let on_target = master::simulate(&system, &opts)
        .map_err(|e| format!("{} on the {core}: {e}", system.name))?;
    let fmu = master::simulate(
        &system,
        &SimOptions {
            pil: None,
            ..opts.clone()
        },
    )
    .map_err(|e| format!("{}, the FMU loop: {e}", system.name))?;
    if let Some(d) = on_target.first_difference(&fmu)? {
        return Err(format!(
            "{} on the {core} parts from the FMU loop at {d} (target against FMU)",
            system.name
        ));
    }
    let [cost] = <[PilCost; 1]>::try_from(on_target.pil).map_err(|v| {
        format!(
            "{}: {} controllers ran on the target, not one",
            system.name,
            v.len()
        )
    })?;
    Ok(CostRow {
        kind,
        cost,
        rows: fmu.time.len(),
    })
}

/// Every loop of [`COST_LOOPS`] on both cores, for `seconds` each. The
/// firmware must be built (`afsmc firmware`).
pub fn cost_table(root: &Path, seconds: f64) -> Result<CostTable, String> {
    cost_of(root, &COST_LOOPS, seconds)
}

/// The loops `kinds` on both cores, for `seconds` each.
pub fn cost_of(root: &Path, kinds: &[LoopKind], seconds: f64) -> Result<CostTable, String> {
    let mut rows = Vec::new();
    let mut images = Vec::new();
    for core in Core::ALL {
        images.push((core, firmware::image_size(&core.elf(root))?));
        for &kind in kinds {
            rows.push(pil_loop(root, kind, core, seconds)?);
        }
    }
    Ok(CostTable {
        seconds,
        rows,
        images,
    })
}

impl CostTable {
    /// The cost of `kind`'s law on `core`.
    pub fn of(&self, kind: LoopKind, core: Core) -> Option<&PilCost> {
        self.rows
            .iter()
            .find(|r| r.kind == kind && r.cost.core == core)
            .map(|r| &r.cost)
    }
}

/// Clock rates at which the budget share is shown: a slow part of either
/// core (80 MHz), a Cortex-M4F of the STM32F4 class (168 MHz) and a
/// Cortex-M7 of the STM32H7 class (480 MHz).
pub const CLOCKS_MHZ: [f64; 3] = [80.0, 168.0, 480.0];

/// The table as markdown: instructions per update (mean and largest),
/// the share of a 1 kHz period at [`CLOCKS_MHZ`] if each instruction took
/// one cycle, the law's data and the stack's high-water mark.
pub fn cost_markdown(t: &CostTable) -> String {
    let mut s = String::new();
    s.push_str(&format!(
        "Each loop of build/ for {} s with the law on the target, equal to the FMU loop to the bit.\n\n",
        t.seconds
    ));
    s.push_str("| controller | core | instructions per update, mean | largest |");
    for mhz in CLOCKS_MHZ {
        s.push_str(&format!(" 1 kHz share at {mhz:.0} MHz |"));
    }
    s.push_str(" law data (bytes) | stack peak (bytes) |\n");
    s.push_str("| --- | --- | --- | --- |");
    for _ in CLOCKS_MHZ {
        s.push_str(" --- |");
    }
    s.push_str(" --- | --- |\n");
    for r in &t.rows {
        let c = &r.cost;
        s.push_str(&format!(
            "| {} | {} | {:.0} | {:.0} |",
            r.kind.system_name(),
            c.core,
            c.instructions_mean(),
            c.instructions_max()
        ));
        for mhz in CLOCKS_MHZ {
            // One period of 1 ms is mhz * 1000 cycles.
            s.push_str(&format!(
                " {:.1} % |",
                100.0 * c.instructions_max() / (mhz * 1000.0)
            ));
        }
        s.push_str(&format!(" {} | {} |\n", c.law_size, c.report.stack_peak));
    }
    s.push('\n');
    for (core, size) in &t.images {
        s.push_str(&format!(
            "- {core}: the image with every law, {} bytes of flash, {} bytes of static RAM\n",
            size.flash, size.ram
        ));
    }
    s
}
