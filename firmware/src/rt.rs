//! The bare-metal run time: vector table, reset (FPU on, .bss zeroed, .data
//! copied), semihosting output and exit, the board's cycle counter, and
//! stack painting.

use core::fmt::Write;

// Reset runs before any Rust code: it turns the FPU on (CPACR, CP10 and
// CP11 full access) before the first floating-point instruction, zeroes
// .bss and copies .data's initial values from flash, then calls `fw_main`.
core::arch::global_asm!(
    ".section .text.Reset,\"ax\",%progbits",
    ".global Reset",
    ".type Reset,%function",
    ".thumb_func",
    "Reset:",
    "  ldr r0, =0xE000ED88",
    "  ldr r1, [r0]",
    "  orr r1, r1, #0xF00000",
    "  str r1, [r0]",
    "  dsb",
    "  isb",
    "  ldr r0, =__sbss",
    "  ldr r1, =__ebss",
    "  movs r2, #0",
    "1:",
    "  cmp r0, r1",
    "  bhs 2f",
    "  str r2, [r0], #4",
    "  b 1b",
    "2:",
    "  ldr r0, =__sdata",
    "  ldr r1, =__edata",
    "  ldr r2, =__sidata",
    "3:",
    "  cmp r0, r1",
    "  bhs 4f",
    "  ldr r3, [r2], #4",
    "  str r3, [r0], #4",
    "  b 3b",
    "4:",
    "  bl fw_main",
    "  b .",
    ".size Reset, . - Reset",
);

unsafe extern "C" {
    fn Reset() -> !;
    static mut __sbss: u32;
    static mut __ebss: u32;
}

/// Any fault or unexpected interrupt: report and fail.
extern "C" fn fault() -> ! {
    let _ = writeln!(Out::new(), "firmware: FAULT (exception taken)");
    exit(false)
}

#[unsafe(link_section = ".vector_table.reset")]
#[unsafe(no_mangle)]
static RESET_VECTOR: unsafe extern "C" fn() -> ! = Reset;

/// NMI, HardFault, MemManage, BusFault, UsageFault, 4 reserved, SVCall,
/// DebugMonitor, reserved, PendSV, SysTick.
#[unsafe(link_section = ".vector_table.exceptions")]
#[unsafe(no_mangle)]
static EXCEPTIONS: [extern "C" fn() -> !; 14] = [fault; 14];

const SYS_WRITE0: u32 = 0x04;
const SYS_EXIT: u32 = 0x18;
/// ADP_Stopped_ApplicationExit: qemu exits with status 0.
const EXIT_OK: u32 = 0x2_0026;
/// ADP_Stopped_RunTimeErrorUnknown: qemu exits with status 1.
const EXIT_FAIL: u32 = 0x2_0023;

/// One semihosting call (ARM's `bkpt 0xab` convention on M profile).
fn semihost(op: u32, arg: usize) -> usize {
    let r: usize;
    // SAFETY: the semihosting trap reads `arg` as the call's parameter
    // (a NUL-terminated string, or the exit reason) and touches nothing
    // else of ours.
    unsafe {
        core::arch::asm!("bkpt #0xab", inout("r0") op as usize => r, in("r1") arg, options(nostack));
    }
    r
}

/// Ends the program: qemu exits with status 0 when `ok`, 1 otherwise.
pub fn exit(ok: bool) -> ! {
    semihost(SYS_EXIT, (if ok { EXIT_OK } else { EXIT_FAIL }) as usize);
    loop {
        core::hint::spin_loop();
    }
}

/// The debug console (semihosting SYS_WRITE0), buffered a line at a time.
pub struct Out {
    buf: [u8; 128],
    len: usize,
}

impl Out {
    pub const fn new() -> Self {
        Self {
            buf: [0; 128],
            len: 0,
        }
    }

    fn flush(&mut self) {
        if let Some(end) = self.buf.get_mut(self.len) {
            *end = 0;
            semihost(SYS_WRITE0, self.buf.as_ptr() as usize);
        }
        self.len = 0;
    }
}

impl Write for Out {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        for b in s.bytes() {
            if let Some(slot) = self.buf.get_mut(self.len) {
                *slot = b;
                self.len += 1;
            }
            if b == b'\n' || self.len + 1 >= self.buf.len() {
                self.flush();
            }
        }
        Ok(())
    }
}

impl Drop for Out {
    fn drop(&mut self) {
        if self.len > 0 {
            self.flush();
        }
    }
}

/// The MPS2 FPGA's free-running counter (FPGAIO COUNTER), clocked at the
/// boards' 25 MHz system clock.
const FPGAIO_COUNTER: *const u32 = 0x4002_8018 as *const u32;
/// Instructions per counter tick under `qemu -icount shift=0` (one
/// instruction per nanosecond of virtual time, 40 ns per 25 MHz tick).
pub const INSNS_PER_TICK: u32 = 40;

/// The counter now.
pub fn ticks() -> u32 {
    // SAFETY: a read-only device register, always mapped on these boards.
    unsafe { FPGAIO_COUNTER.read_volatile() }
}

const MAGIC: u32 = 0x5AA5_C33C;
/// Bytes just below the painting frame left alone (its own locals).
const SKIP: usize = 256;

/// Paints the stack from the top of .bss up to just below this frame.
#[inline(never)]
pub fn paint_stack() {
    let marker = 0u32;
    let top = (core::ptr::addr_of!(marker) as usize & !3) - SKIP;
    let mut p = core::ptr::addr_of!(__ebss) as usize;
    while p < top {
        // SAFETY: between the end of .bss and the live frames: free stack.
        unsafe { (p as *mut u32).write_volatile(MAGIC) };
        p += 4;
    }
}

/// Peak stack since reset, in bytes: from the top of RAM down to the
/// lowest word that no longer holds the paint.
#[inline(never)]
pub fn peak_stack() -> usize {
    unsafe extern "C" {
        static _stack_start: u32;
    }
    let top = core::ptr::addr_of!(_stack_start) as usize;
    let mut p = core::ptr::addr_of!(__ebss) as usize;
    // SAFETY: the region `paint_stack` wrote, read back below the live frame.
    while p < top && unsafe { (p as *const u32).read_volatile() } == MAGIC {
        p += 4;
    }
    top - p
}

/// Bytes of .bss (the statics' RAM), for the report.
pub fn bss_bytes() -> usize {
    core::ptr::addr_of!(__ebss) as usize - core::ptr::addr_of!(__sbss) as usize
}
