//! Writes loading cycles like the shipped operator's (`scenarios/commands/loading_cycles.csv`),
//! every lever's timing, duration and level drawn afresh (`hexopt::commands::varied_loading_cycles`):
//! command files on which to measure a model other than the one validation sequence (the
//! learned-model chapter's "Other cycles").
//!
//! ```sh
//! cargo run --release --example varied_loading_cycles -- OUT_DIR [FIRST_SEED] [COUNT] [--dumping]
//! ```
//!
//! writes `OUT_DIR/cycles_<seed>.csv` for `COUNT` seeds from `FIRST_SEED` (defaults 101 and 10),
//! each three cycles of spool commands in mm (`t` and `<joint>_spool` columns, every 50 ms), as
//! `hexopt simulate --commands` and `hexopt compare --commands` read them; with `--dumping`, a
//! `loaded` column too, the load leaving at each dump (`varied_loading_cycles_dumping`).

use std::path::{Path, PathBuf};

use hexopt::commands::{varied_loading_cycles, varied_loading_cycles_dumping};
use hexopt::core::output::write_text;

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: varied_loading_cycles OUT_DIR [FIRST_SEED] [COUNT] [--dumping]";
    let dumping = args.iter().any(|a| a == "--dumping");
    args.retain(|a| a != "--dumping");
    let Some(out) = args.first().map(PathBuf::from) else {
        eprintln!("{usage}");
        std::process::exit(2);
    };
    let number = |i: usize, default: u64, what: &str| -> u64 {
        args.get(i).map_or(default, |a| {
            a.parse().unwrap_or_else(|_| {
                eprintln!("{what} `{a}` is not a whole number >= 0; {usage}");
                std::process::exit(2)
            })
        })
    };
    let (first, count) = (number(1, 101, "FIRST_SEED"), number(2, 10, "COUNT"));
    if let Err(e) = std::fs::create_dir_all(&out) {
        eprintln!("{}: {e}", out.display());
        std::process::exit(1);
    }
    for seed in first..first + count {
        let path = out.join(format!("cycles_{seed}.csv"));
        let text = if dumping { varied_loading_cycles_dumping(seed) } else { varied_loading_cycles(seed) };
        if let Err(e) = write_text(Path::new(&path), &text) {
            eprintln!("{e}");
            std::process::exit(1);
        }
    }
    println!("{count} command files in {}", out.display());
}
