//! The CMSDK APB UART of the MPS2 boards (UART0 at 0x4000_4000), polled:
//! the PIL link's byte stream. QEMU connects it to a socket on the host;
//! on a real board it is the debug UART or a USB-CDC bridge.

use core::ptr::{read_volatile, write_volatile};

const UART0: usize = 0x4000_4000;
const DATA: usize = 0x00;
const STATE: usize = 0x04;
const CTRL: usize = 0x08;
const BAUDDIV: usize = 0x10;
const TX_FULL: u32 = 1 << 0;
const RX_FULL: u32 = 1 << 1;
const TX_ENABLE: u32 = 1 << 0;
const RX_ENABLE: u32 = 1 << 1;

pub struct Uart {
    base: usize,
}

impl Uart {
    /// UART0, transmitter and receiver on. The divider is the smallest the
    /// CMSDK UART takes (16); QEMU does not pace the bytes by it.
    pub fn uart0() -> Self {
        let u = Uart { base: UART0 };
        u.write_reg(BAUDDIV, 16);
        u.write_reg(CTRL, TX_ENABLE | RX_ENABLE);
        u
    }

    fn read_reg(&self, offset: usize) -> u32 {
        // SAFETY: `base + offset` is a register of the CMSDK UART in the
        // MPS2 memory map, 4-byte aligned; a volatile read of it has no
        // effect on memory the program owns.
        unsafe { read_volatile((self.base + offset) as *const u32) }
    }

    fn write_reg(&self, offset: usize, value: u32) {
        // SAFETY: as in `read_reg`; the UART's registers are not memory
        // the program uses otherwise.
        unsafe { write_volatile((self.base + offset) as *mut u32, value) }
    }

    pub fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            while self.read_reg(STATE) & TX_FULL != 0 {}
            self.write_reg(DATA, u32::from(b));
        }
    }

    pub fn read_byte(&mut self) -> u8 {
        while self.read_reg(STATE) & RX_FULL == 0 {}
        self.read_reg(DATA) as u8
    }

    /// The next frame's bytes up to its 0x00 delimiter into `buf`: their
    /// number, or `None` when the frame was longer than `buf` (its bytes
    /// are dropped up to the delimiter).
    pub fn read_frame(&mut self, buf: &mut [u8]) -> Option<usize> {
        let mut n = 0;
        let mut overflow = false;
        loop {
            let b = self.read_byte();
            if b == 0 {
                return (!overflow).then_some(n);
            }
            if n < buf.len() {
                buf[n] = b;
                n += 1;
            } else {
                overflow = true;
            }
        }
    }
}
