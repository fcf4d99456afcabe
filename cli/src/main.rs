//! `granular`: the main job of libgranular. Runs a scene file (TOML or JSON), or
//! with no arguments the paper's study (scenes/paper.toml, built in), and writes
//! its data, figures, pictures, animation and configurations into the scene's
//! output folder.

use granular_cli::{
    folder, memory, output, plan, plot, progress::Progress, scene_file, signal, study, table,
    trace_cmd,
};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

const USAGE: &str = "\
usage: granular [SCENE.toml | SCENE.json] [-q | --quiet] [-o | --output DIR] [--force]
       granular --version
       granular trace record|verify|diff|compare-log|export-initial …  (granular trace --help)

Runs the scene file, or with no file the paper's study (scenes/paper.toml, built in:
N = 90000, rho* = 0.25, r_M = 0.9 for 4 million collisions, and Fig. 1's curves).
Writes CSV tables, PNG figures, configuration pictures, an animated GIF and
extended-XYZ files into the scene's output folder, and prints the final table.

  -q, --quiet       no progress on stderr (the final table still goes to stdout)
  -o, --output DIR  write into DIR instead of the scene's `output` (which may then
                    be left out of the scene file)
  --force           run a scene even when its estimated memory exceeds the memory
                    the machine has available
  -h, --help        this text
  --version         the program's version

Every output file is written under a temporary name and renamed when complete.
Errors exit with status 2; Ctrl-C (SIGINT) or SIGTERM removes the unfinished
files and exits with status 130 or 143.";

/// What the command line asks for.
enum Asked {
    Run(Args),
    Help,
    Version,
}

struct Args {
    scene: Option<PathBuf>,
    quiet: bool,
    force: bool,
    output: Option<PathBuf>,
}

fn parse_args() -> Result<Asked, String> {
    let mut args = Args {
        scene: None,
        quiet: false,
        force: false,
        output: None,
    };
    let mut it = std::env::args_os().skip(1);
    while let Some(a) = it.next() {
        match a.to_str() {
            Some("--help") | Some("-h") => return Ok(Asked::Help),
            Some("--version") | Some("-V") => return Ok(Asked::Version),
            Some("--quiet") | Some("-q") => args.quiet = true,
            Some("--force") => args.force = true,
            Some("--output") | Some("-o") => {
                let dir = it.next().ok_or("--output needs a folder")?;
                args.output = Some(PathBuf::from(dir));
            }
            Some(s) if s.starts_with('-') => return Err(format!("unknown option {s}\n\n{USAGE}")),
            _ => {
                if args.scene.is_some() {
                    return Err(format!("give at most one scene file\n\n{USAGE}"));
                }
                args.scene = Some(PathBuf::from(a));
            }
        }
    }
    Ok(Asked::Run(args))
}

fn run() -> Result<(), String> {
    let args = match parse_args()? {
        Asked::Run(args) => args,
        Asked::Help => {
            say(&format!("{USAGE}\n"));
            return Ok(());
        }
        Asked::Version => {
            say(&format!("granular {}\n", env!("CARGO_PKG_VERSION")));
            return Ok(());
        }
    };
    let progress = Progress { quiet: args.quiet };
    let plan = match &args.scene {
        Some(path) => plan::validate(scene_file::read(path)?, args.output)?,
        None => {
            let plan = plan::default_plan(args.output)?;
            // Said even with --quiet: a long study into the current folder is not
            // what a mistyped command line should start silently.
            eprintln!(
                "no scene file given: running the paper's study (the built-in {}, N = {}, \
                 several minutes) into {}",
                scene_file::DEFAULT_SCENE_NAME,
                plan.n,
                plan.output.display()
            );
            plan
        }
    };
    // Before anything is built: the memory the scene needs, and a folder that takes
    // the outputs.
    let need = memory::estimate(&plan);
    memory::check(&plan, need, memory::available(), args.force)?;
    let folder = folder::prepare(&plan.output, plan.output_from)?;
    let t0 = Instant::now();
    let outcome = match study::run(&plan, &progress) {
        Ok(o) => o,
        Err(e) => {
            // Folders this run created and left empty (a scene the library refused)
            // go again.
            folder.abandon();
            return Err(e);
        }
    };
    signal::check()?;
    let mut files = outcome.written;
    files.extend(output::tables::write_all(
        &plan,
        &outcome.results,
        &plan.output,
    )?);
    if plan.outputs.figures {
        signal::check()?;
        progress.note("drawing the figures…");
        files.extend(plot::figures::write_all(
            &plan,
            &outcome.results,
            &plan.output,
        )?);
    }
    say(&table::report(&plan, &outcome.results));
    say(&format!(
        "{} files in {}; main run {:.2} M collisions/s with its sampling; total {:.1} s\n",
        files.len(),
        folder.path().display(),
        outcome.rate / 1e6,
        t0.elapsed().as_secs_f64()
    ));
    if let Some(peak) = memory::peak() {
        say(&format!(
            "peak memory {} (estimated beforehand: at most {})\n",
            memory::human(peak),
            memory::human(need.bytes)
        ));
    }
    Ok(())
}

/// Writes to stdout. A reader that has gone (`granular --help | head`) ends the
/// output quietly: the files are written by then, and `println!` would panic.
fn say(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(text.as_bytes()).and_then(|()| out.flush());
}

/// The exit of a failed command: an interruption (whatever error it caused on
/// the way out) with 128 + the signal's number, any other error with 2.
fn failed(e: String) -> ExitCode {
    match signal::received() {
        Some(sig) => {
            eprintln!(
                "interrupted by {}: the unfinished files were removed",
                signal::name(sig)
            );
            ExitCode::from((128 + sig).clamp(0, 255) as u8)
        }
        None => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn main() -> ExitCode {
    signal::install();
    // `granular trace …`: golden trajectories (0 agree, 1 divergence, 2 bad input).
    let args: Vec<std::ffi::OsString> = std::env::args_os().skip(1).collect();
    if args.first().and_then(|a| a.to_str()) == Some("trace") {
        return match trace_cmd::run(&args[1..], &mut std::io::stdout().lock()) {
            Ok(_) if signal::received().is_some() => failed(String::new()),
            Ok(trace_cmd::Ended::Agree) => ExitCode::SUCCESS,
            Ok(trace_cmd::Ended::Diverged) => ExitCode::from(1),
            Err(e) => failed(e),
        };
    }
    match run() {
        Ok(()) if signal::received().is_some() => failed(String::new()),
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => failed(e),
    }
}
