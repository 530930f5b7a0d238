//! The firmware: flies `thesis-single` (seed 1) with the `thesis` and the `default` preset,
//! and with the `thesis` preset and injected outliers, on a Cortex-M4F; prints every step
//! over semihosting, measures the work of every LOB
//! update and plan step and the stack high-water mark, then exits the emulator.
//!
//! Output (one line each, see `lob_firmware::report` for `STEP`/`FINAL`):
//!
//! ```text
//! CALIBRATION instr=… ticks=… instr_per_tick=…
//! OPCOST op=… instr_per_call=…             f64 add/mul/div, sqrt, sin_cos, atan2
//! CAPACITY region_vertices=N lob_history=L
//! SIZE bytes=… what=…                      size_of the mission state's parts
//! STEP …                                   one per LOB
//! COST mission=M lob=I update_instr=U plan_instr=Q|-
//! FINAL …
//! STACK mission=M peak_bytes=S stack_bytes=T
//! RAM static_bytes=… stack_region_bytes=…
//! END ok
//! ```
#![cfg_attr(target_os = "none", no_std, no_main)]

#[cfg(not(target_os = "none"))]
fn main() {
    eprintln!(
        "lob-firmware runs on thumbv7em-none-eabihf (see crates/lob-firmware/.cargo/config.toml);\n\
         the host program is `cargo run --target x86_64-unknown-linux-gnu --features host --bin lob-firmware-host`"
    );
    std::process::exit(2);
}

#[cfg(target_os = "none")]
mod firmware {
    use core::sync::atomic::{AtomicU32, Ordering};

    use cortex_m::peripheral::syst::SystClkSource;
    use cortex_m::peripheral::SYST;
    use cortex_m_rt::{entry, exception};
    use cortex_m_semihosting::{debug, hprintln};

    use lob_firmware::onboard_loop::{
        fly, state_sizes, Counter, Event, LOB_HISTORY, REGION_VERTICES,
    };
    use lob_firmware::report::{FinalLine, StepLine};
    use lob_firmware::{MISSIONS, SEED};

    /// SysTick reload: the full 24-bit range.
    const RELOAD: u32 = 0x00FF_FFFF;

    /// SysTick wraps so far (the exception counts them).
    static WRAPS: AtomicU32 = AtomicU32::new(0);

    #[exception]
    fn SysTick() {
        WRAPS.fetch_add(1, Ordering::Relaxed);
    }

    /// Emulated instructions, from SysTick ticks on the core clock. Under `-icount shift=0`
    /// QEMU advances virtual time by 1 ns per instruction; the MPS2's core clock ticks at
    /// 25 MHz, so one tick is a fixed number of instructions (measured at start-up by
    /// [`calibrate`] against a loop of known length).
    struct SysTickCounter {
        syst: SYST,
        instr_per_tick: u64,
    }

    impl SysTickCounter {
        /// Ticks since the counter was started (wraps included).
        fn ticks(&self) -> u64 {
            loop {
                let before = WRAPS.load(Ordering::SeqCst);
                let current = SYST::get_current();
                let after = WRAPS.load(Ordering::SeqCst);
                if before == after {
                    return u64::from(before) * (u64::from(RELOAD) + 1)
                        + u64::from(RELOAD - current);
                }
            }
        }
    }

    impl Counter for SysTickCounter {
        fn now(&mut self) -> u64 {
            self.ticks() * self.instr_per_tick
        }
    }

    /// Instructions per SysTick tick: `cortex_m::asm::delay(n)` runs n + 1 iterations of a
    /// two-instruction loop (`subs`, `bne`).
    fn calibrate(counter: &mut SysTickCounter) {
        const N: u32 = 10_000_000;
        let instr = 2 * (u64::from(N) + 1);
        let t0 = counter.ticks();
        cortex_m::asm::delay(N);
        let ticks = counter.ticks() - t0;
        // Round to the nearest integer: the calibration's own overhead is a few instructions.
        counter.instr_per_tick = (instr + ticks / 2) / ticks.max(1);
        hprintln!(
            "CALIBRATION instr={} ticks={} instr_per_tick={}",
            instr,
            ticks,
            counter.instr_per_tick
        );
    }

    /// Instructions per call of the float operations that dominate the core's work on a
    /// Cortex-M4F (its FPU is single precision: every `f64` operation is a software
    /// routine), net of the loop around them.
    fn op_costs(counter: &mut SysTickCounter) {
        use core::hint::black_box;
        use lob_core::math;
        const CALLS: u32 = 2000;
        let mut measure = |f: &dyn Fn(f64) -> f64| {
            let t0 = counter.now();
            for i in 0..CALLS {
                black_box(f(black_box(0.5 + f64::from(i) * 1e-3)));
            }
            counter.now() - t0
        };
        let base = measure(&|x| x);
        let ops: [(&str, &dyn Fn(f64) -> f64); 6] = [
            ("f64_add", &|x| x + 1.25),
            ("f64_mul", &|x| x * 1.25),
            ("f64_div", &|x| 1.25 / x),
            ("sqrt", &math::sqrt),
            ("sin_cos", &|x| {
                let (s, c) = math::sin_cos(x);
                s + c
            }),
            ("atan2", &|x| math::atan2(x, 0.75)),
        ];
        for (name, f) in ops {
            let net = measure(f).saturating_sub(base);
            hprintln!(
                "OPCOST op={} instr_per_call={}",
                name,
                net / u64::from(CALLS)
            );
        }
    }

    /// The value cortex-m-rt paints the stack with at reset (`paint-stack`).
    const PAINT: u32 = 0xCCCC_CCCC;

    extern "C" {
        static _stack_start: u32;
        static _stack_end: u32;
        static __sdata: u32;
    }

    /// (lowest stack address, top of stack, start of RAM) from the linker script.
    fn stack_bounds() -> (usize, usize, usize) {
        let end = &raw const _stack_end as usize;
        let start = &raw const _stack_start as usize;
        let ram = &raw const __sdata as usize;
        (end, start, ram)
    }

    /// Bytes of stack ever used: from the top down to the lowest word whose paint is gone.
    #[allow(unsafe_code)]
    fn stack_high_water() -> usize {
        let (end, start, _) = stack_bounds();
        let mut addr = end;
        while addr < start {
            // SAFETY: `addr` is a word-aligned address inside the stack region
            // [_stack_end, _stack_start) that the linker script reserves in RAM.
            let word = unsafe { core::ptr::read_volatile(addr as *const u32) };
            if word != PAINT {
                break;
            }
            addr += 4;
        }
        start - addr
    }

    /// Paint again everything below the current stack pointer (less a margin for an
    /// exception frame), so the next mission's high-water mark is its own.
    #[allow(unsafe_code)]
    fn repaint_below_sp() {
        let (end, _, _) = stack_bounds();
        let sp = cortex_m::register::msp::read() as usize;
        let limit = (sp.saturating_sub(256)) & !3;
        let mut addr = end;
        while addr < limit {
            // SAFETY: [_stack_end, sp − 256) is below every live frame: nothing reads it
            // until it is pushed again (an exception frame takes 104 bytes at most).
            unsafe { core::ptr::write_volatile(addr as *mut u32, PAINT) };
            addr += 4;
        }
    }

    #[entry]
    fn main() -> ! {
        let Some(peripherals) = cortex_m::Peripherals::take() else {
            hprintln!("END error=peripherals");
            finish(false);
        };
        let mut syst = peripherals.SYST;
        syst.set_clock_source(SystClkSource::Core);
        syst.set_reload(RELOAD);
        syst.clear_current();
        syst.enable_interrupt();
        syst.enable_counter();
        // The counter holds 0 until the first tick loads the reload value.
        while SYST::get_current() == 0 {}
        let mut counter = SysTickCounter {
            syst,
            instr_per_tick: 1,
        };
        calibrate(&mut counter);
        op_costs(&mut counter);
        hprintln!(
            "CAPACITY region_vertices={} lob_history={}",
            REGION_VERTICES,
            LOB_HISTORY
        );
        for (what, bytes) in state_sizes() {
            hprintln!("SIZE bytes={} what={}", bytes, what);
        }

        let (end, start, ram) = stack_bounds();
        let mut ok = true;
        for (i, mission) in MISSIONS.into_iter().enumerate() {
            if i > 0 {
                repaint_below_sp();
            }
            let name = mission.name;
            let mut update_cost = 0u64;
            let mut last = 0u32;
            let result = fly(mission, SEED, &mut counter, &mut |event| match *event {
                Event::Lob { step, cost } => {
                    hprintln!(
                        "{}",
                        StepLine {
                            mission,
                            step: &step
                        }
                    );
                    update_cost = cost;
                    last = step.index;
                }
                Event::Plan { index, cost } => {
                    hprintln!(
                        "COST mission={} lob={} update_instr={} plan_instr={}",
                        name,
                        index,
                        update_cost,
                        cost
                    );
                }
            });
            match result {
                Ok(end_state) => {
                    hprintln!(
                        "COST mission={} lob={} update_instr={} plan_instr=-",
                        name,
                        last,
                        update_cost
                    );
                    hprintln!(
                        "{}",
                        FinalLine {
                            mission,
                            end: &end_state
                        }
                    );
                }
                Err(e) => {
                    hprintln!("FINAL mission={} error={}", name, e);
                    ok = false;
                }
            }
            hprintln!(
                "STACK mission={} peak_bytes={} stack_bytes={}",
                name,
                stack_high_water(),
                start - end
            );
        }
        hprintln!(
            "RAM static_bytes={} stack_region_bytes={}",
            end - ram,
            start - end
        );
        // A stack that reached the bottom of its region has overwritten static data.
        if stack_high_water() >= start - end {
            hprintln!("END error=stack-overflow");
            ok = false;
        }
        let _ = &counter.syst;
        hprintln!("{}", if ok { "END ok" } else { "END error" });
        finish(ok)
    }

    /// Exit the emulator (semihosting) with success or failure; on a board without a
    /// debugger attached, sleep.
    fn finish(ok: bool) -> ! {
        debug::exit(if ok {
            debug::EXIT_SUCCESS
        } else {
            debug::EXIT_FAILURE
        });
        loop {
            cortex_m::asm::wfi();
        }
    }

    #[exception]
    #[allow(unsafe_code)]
    unsafe fn HardFault(frame: &cortex_m_rt::ExceptionFrame) -> ! {
        hprintln!("END error=hardfault pc={:#010x}", frame.pc());
        finish(false)
    }

    #[panic_handler]
    fn panic(info: &core::panic::PanicInfo) -> ! {
        hprintln!("END error=panic {}", info);
        finish(false)
    }
}
