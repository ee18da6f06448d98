//! Printing that a closed pipe cannot stop: `mesoshock status | head` or a study piped
//! into `head` must not panic (Rust's `println!` does, on EPIPE) nor end the work. Once
//! a stream is found closed, what would go to it is dropped quietly and the program
//! carries on: a study still runs every run and writes its summary.
//!
//! [`out!`](crate::out) is `println!` to stdout, [`note!`](crate::note) is `eprintln!`
//! to stderr. Runs of a study computed at once each print under their own prefix
//! ([`with_prefix`]), so their interleaved lines still say which run they are from.

use std::cell::RefCell;
use std::fmt;
use std::io::{self, Write};
use std::sync::atomic::{AtomicBool, Ordering};

static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);
static STDERR_CLOSED: AtomicBool = AtomicBool::new(false);

thread_local! {
    /// What this thread's lines start with ("" but inside [`with_prefix`]).
    static PREFIX: RefCell<String> = const { RefCell::new(String::new()) };
}

/// Run `f` with every line this thread prints starting with `prefix` (the prefix
/// before it is restored afterwards, whatever `f` returns).
pub fn with_prefix<R>(prefix: &str, f: impl FnOnce() -> R) -> R {
    struct Restore(String);
    impl Drop for Restore {
        fn drop(&mut self) {
            PREFIX.with(|p| *p.borrow_mut() = std::mem::take(&mut self.0));
        }
    }
    let _restore = Restore(PREFIX.with(|p| p.replace(prefix.to_string())));
    f()
}

fn line(stream: &mut dyn Write, closed: &AtomicBool, args: fmt::Arguments) {
    if closed.load(Ordering::Relaxed) {
        return;
    }
    let prefix = PREFIX.with(|p| p.borrow().clone());
    let written = stream
        .write_all(prefix.as_bytes())
        .and_then(|()| stream.write_fmt(args))
        .and_then(|()| stream.write_all(b"\n"))
        .and_then(|()| stream.flush());
    if written.is_err() {
        // EPIPE or any other failure of the terminal or log: stop trying, keep working.
        closed.store(true, Ordering::Relaxed);
    }
}

/// One line to stdout (see [`out!`](crate::out)).
pub fn out(args: fmt::Arguments) {
    line(&mut io::stdout().lock(), &STDOUT_CLOSED, args);
}

/// Text as it is (a table that ends its own lines) to stdout.
pub fn out_text(text: &str) {
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return;
    }
    let mut s = io::stdout().lock();
    if s.write_all(text.as_bytes())
        .and_then(|()| s.flush())
        .is_err()
    {
        STDOUT_CLOSED.store(true, Ordering::Relaxed);
    }
}

/// One line to stderr (see [`note!`](crate::note)).
pub fn note(args: fmt::Arguments) {
    line(&mut io::stderr().lock(), &STDERR_CLOSED, args);
}

/// `println!` that a closed stdout cannot stop.
#[macro_export]
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::console::out(format_args!($($arg)*))
    };
}

/// `eprintln!` that a closed stderr cannot stop.
#[macro_export]
macro_rules! note {
    ($($arg:tt)*) => {
        $crate::console::note(format_args!($($arg)*))
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Closed;
    impl Write for Closed {
        fn write(&mut self, _: &[u8]) -> io::Result<usize> {
            Err(io::ErrorKind::BrokenPipe.into())
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn a_closed_stream_is_dropped_quietly_after_the_first_failure() {
        let closed = AtomicBool::new(false);
        line(&mut Closed, &closed, format_args!("one"));
        assert!(closed.load(Ordering::Relaxed));
        let mut sink = Vec::new();
        line(&mut sink, &closed, format_args!("two"));
        assert!(sink.is_empty());
        let open = AtomicBool::new(false);
        line(&mut sink, &open, format_args!("three {}", 3));
        assert_eq!(sink, b"three 3\n");
    }

    #[test]
    fn a_prefix_starts_this_threads_lines_until_it_ends() {
        let open = AtomicBool::new(false);
        let mut sink = Vec::new();
        with_prefix("run 2/4: ", || {
            line(&mut sink, &open, format_args!("impact"));
            with_prefix("inner ", || line(&mut sink, &open, format_args!("x")));
            line(&mut sink, &open, format_args!("again"));
        });
        line(&mut sink, &open, format_args!("after"));
        assert_eq!(
            String::from_utf8(sink).unwrap(),
            "run 2/4: impact\ninner x\nrun 2/4: again\nafter\n"
        );
    }
}
