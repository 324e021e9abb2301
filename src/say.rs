//! Printing to standard output that a reader gone away does not stop: `hexopt compare ... | head
//! -1` closes the pipe after the first line, and the command still finishes its work and writes
//! its results, where `println!` would panic.

use std::io::Write;

/// Writes one line to standard output as `println!` does, through [`text`].
pub fn line(args: std::fmt::Arguments<'_>) {
    text(format_args!("{args}\n"));
}

/// Writes to standard output as `print!` does. A closed pipe drops the text silently; any other
/// write error is reported on standard error, and the command goes on.
pub fn text(args: std::fmt::Arguments<'_>) {
    if let Err(e) = std::io::stdout().lock().write_fmt(args) {
        if e.kind() != std::io::ErrorKind::BrokenPipe {
            eprintln!("warning: could not write to standard output: {e}");
        }
    }
}

/// `println!` for command output, through [`line`].
#[macro_export]
macro_rules! say {
    ($($arg:tt)*) => {
        $crate::say::line(format_args!($($arg)*))
    };
}
