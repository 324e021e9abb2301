//! Printing to standard output that a reader gone away does not stop: `hexopt compare ... | head
//! -1` closes the pipe after the first line, and the command still finishes its work and writes
//! its results, where `println!` would panic.

/// Writes one line to standard output as `println!` does. A closed pipe drops the line silently;
/// any other write error is reported on standard error, and the command goes on.
pub fn line(args: std::fmt::Arguments<'_>) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_fmt(args).and_then(|()| out.write_all(b"\n")) {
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
