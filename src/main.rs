//! The `remous` command line: run, sweep, validate, bench, info. It parses (crate::cli) and
//! hands each command to its function (crate::commands).

use clap::Parser;
use std::process::ExitCode;

mod cli;
mod commands;
use cli::*;
use commands::*;

/// The system allocator, but a failed allocation ends the process with a message and exit
/// status 1 instead of an abort and its backtrace (the memory check before a run weighs every
/// limit it can see; this is for what it cannot).
struct Allocator;

unsafe impl std::alloc::GlobalAlloc for Allocator {
    unsafe fn alloc(&self, layout: std::alloc::Layout) -> *mut u8 {
        let p = unsafe { std::alloc::System.alloc(layout) };
        if p.is_null() {
            out_of_memory(layout.size());
        }
        p
    }
    unsafe fn alloc_zeroed(&self, layout: std::alloc::Layout) -> *mut u8 {
        let p = unsafe { std::alloc::System.alloc_zeroed(layout) };
        if p.is_null() {
            out_of_memory(layout.size());
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: std::alloc::Layout) {
        unsafe { std::alloc::System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: std::alloc::Layout, new_size: usize) -> *mut u8 {
        let p = unsafe { std::alloc::System.realloc(ptr, layout, new_size) };
        if p.is_null() {
            out_of_memory(new_size);
        }
        p
    }
}

#[global_allocator]
static GLOBAL: Allocator = Allocator;

/// Say that `bytes` could not be had and leave (no allocation here: the message is formatted
/// into a buffer on the stack).
fn out_of_memory(bytes: usize) -> ! {
    let mut buf = [0u8; 256];
    let mut at = 0;
    let mut put = |b: &[u8]| {
        let n = b.len().min(buf.len() - at);
        buf[at..at + n].copy_from_slice(&b[..n]);
        at += n;
    };
    put(b"error: out of memory: an allocation of ");
    let mut digits = [0u8; 20];
    let (mut k, mut v) = (digits.len(), bytes);
    loop {
        k -= 1;
        digits[k] = b'0' + (v % 10) as u8;
        v /= 10;
        if v == 0 {
            break;
        }
    }
    put(&digits[k..]);
    put(b" bytes failed; use a larger dr, or give the process more memory (ulimit -v, the cgroup's limit)\n");
    unsafe {
        libc::write(2, buf.as_ptr() as *const libc::c_void, at);
        libc::_exit(1)
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.cmd {
        Cmd::Info(a) => {
            let case = match a.case {
                None => None,
                Some(path) => match (CaseArgs { case: path, over: a.over }).load() {
                    Ok(c) => Some(c),
                    Err(e) => {
                        eprintln!("error: {e}");
                        return ExitCode::from(2);
                    }
                },
            };
            info(case.as_ref())
        }
        Cmd::Bench(a) => bench(a),
        Cmd::Validate(a) => validate(a),
        Cmd::Run(a) => run(a),
        Cmd::Sweep(a) => sweep(a),
    }
}
