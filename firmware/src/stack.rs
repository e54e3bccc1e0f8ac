//! The stack's high-water mark, by painting: at boot every word between the
//! end of the static data and the current stack pointer gets a pattern; the
//! lowest word that lost it is the deepest the stack has been.

use core::ptr::{addr_of, read_volatile, write_volatile};

const PAINT: u32 = 0xA5A5_A5A5;
/// Words below the stack pointer at painting time left alone: the frame of
/// the painting function itself.
const MARGIN: usize = 64;

extern "C" {
    // cortex-m-rt's link.x: the end of .bss and .uninit (where a heap would
    // start) and the initial stack pointer, the top of RAM.
    static __sheap: u32;
    static _stack_start: u32;
}

pub struct Stack {
    bottom: usize,
    top: usize,
}

impl Stack {
    /// Paints the free stack. Called first thing in `main`.
    pub fn paint() -> Self {
        let bottom = addr_of!(__sheap) as usize;
        let top = addr_of!(_stack_start) as usize;
        let sp = cortex_m::register::msp::read() as usize;
        let mut p = bottom;
        while p + 4 <= sp - MARGIN * 4 {
            // SAFETY: [__sheap, sp - MARGIN words) is RAM that no static
            // and no live stack frame occupies: the stack grows down from
            // `_stack_start` and is above `sp` now.
            unsafe { write_volatile(p as *mut u32, PAINT) };
            p += 4;
        }
        Stack { bottom, top }
    }

    /// Bytes of the stack region.
    pub fn size(&self) -> u32 {
        (self.top - self.bottom) as u32
    }

    /// Bytes of stack ever used: from the top down to the lowest word that
    /// lost its paint.
    pub fn peak(&self) -> u32 {
        let mut p = self.bottom;
        // SAFETY: reads of the painted region, which is RAM (see `paint`).
        while p < self.top && unsafe { read_volatile(p as *const u32) } == PAINT {
            p += 4;
        }
        (self.top - p) as u32
    }
}
