//! `granular trace …`: record a golden trajectory, verify it with this build, diff
//! two traces, compare another code's collision log, export the initial state.
//! Exit status 0 when the runs agree, 1 on a divergence (the report on stdout, JSON
//! with `--json`), 2 on bad input.

use crate::output::atomic::AtomicFile;
use crate::{plan, scene_file};
use granular::trace::foreign::{self, Disagreement, LogReport, Verdict};
use granular::trace::{
    self, Detail, Divergence, Options, Recorder, Report, Seen, Sink, Trace, VerifyOptions,
};
use granular::{Outcome, Precision, Simulation};
use serde_json::{json, Value};
use std::ffi::OsString;
use std::io::Write;
use std::path::{Path, PathBuf};

pub const USAGE: &str = "\
usage: granular trace record SCENE -o FILE [--collisions N] [--every-collision | --every-event]
                                    [--hash-every K] [--checkpoint-every M] [--precision P]
       granular trace verify FILE [--max-events N] [--from EVENT] [--json]
       granular trace diff A B [--max-events N] [--tolerance REL] [--json]
       granular trace info FILE [--json]
       granular trace upgrade FILE -o OUT
       granular trace compare-log FILE LOG [--tolerance REL] [--json]
       granular trace export-log FILE -o OUT
       granular trace export-initial SCENE|FILE -o OUT
       granular trace --help

record          runs the scene file (its [run] collisions, or N) and writes a trace: the
                initial state, the trace hash every K events (default 1000), a checkpoint
                every M events (default 1000000), every collision or every event if asked,
                and the final state hash. P is f32, f64 (default) or double-double.
verify          replays FILE with this build and compares everything recorded; first every
                checkpoint in it is restored and checked, and its length against what its
                records account for (its hashes every K events, its checkpoints every M):
                a longer claim is refused unless --max-events N allows it (a trace longer
                than N is refused); --from EVENT replays from the checkpoint recorded
                after EVENT (a divergence report names the last agreeing one)
diff            checks both traces as verify does, compares what the runs were asked to do
                (header and stored scene, field by field), then their trajectories, and
                finds their first divergence; runs of different precisions are compared
                collision by collision, with --tolerance REL their times up to a relative
                difference REL, and the report says how far the pairs agree and how the
                time difference grew
upgrade         rewrites FILE (any trace format this build reads) in the format it writes,
                after checking that the rewrite holds the same records and verifies with
                the same verdict
info            the trace's header and length: library version, format, precision, N,
                detail, K, M, the scene, events, collisions, size
compare-log     compares LOG, another code's collisions (lines `t i j`, 0-based) from the
                initial state of FILE (a trace or a scene file) as export-initial writes
                it, with this build's run from that state; --tolerance REL: times that
                differ by up to REL relative are no jump (a log of another precision)
export-log      writes the collisions a trace recorded (--every-collision or --every-event)
                as `t i j` lines, the format compare-log reads (times read back exactly)
export-initial  writes the initial state as text: `N Lx Ly`, then `x y vx vy sigma m` lines (and
                omega for rough disks), every number in the shortest digits that read
                back to its bits; compare-log runs from exactly that state

Exit status: 0 the runs agree (or part by chaos only, for compare-log), 1 a divergence
(reported on stdout), 2 bad input.";

/// What a command ended with: agreement, divergence, or an error message.
pub enum Ended {
    Agree,
    Diverged,
}

struct FileSink(AtomicFile);

impl Sink for FileSink {
    fn write_bytes(&mut self, bytes: &[u8]) -> Result<(), String> {
        self.0.write_all(bytes).map_err(|e| e.to_string())
    }
}

/// Runs `granular trace ARGS…`; writes its report to `out`.
pub fn run(args: &[OsString], out: &mut dyn Write) -> Result<Ended, String> {
    let args: Vec<String> = args
        .iter()
        .map(|a| {
            a.to_str()
                .map(str::to_string)
                .ok_or_else(|| format!("argument {a:?} is not UTF-8"))
        })
        .collect::<Result<_, _>>()?;
    let (cmd, rest) = args
        .split_first()
        .ok_or_else(|| format!("give a trace command\n\n{USAGE}"))?;
    if matches!(cmd.as_str(), "--help" | "-h" | "help") {
        say(out, &format!("{USAGE}\n"))?;
        return Ok(Ended::Agree);
    }
    let mut json = false;
    let mut free = Vec::new();
    let mut opts: Vec<(String, String)> = Vec::new();
    let mut flags = Vec::new();
    let mut it = rest.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--json" => json = true,
            "--every-collision" | "--every-event" => flags.push(a.clone()),
            "-o" | "--output" | "--collisions" | "--hash-every" | "--checkpoint-every"
            | "--precision" | "--max-events" | "--tolerance" | "--from" => {
                let v = it
                    .next()
                    .ok_or_else(|| format!("{a} needs a value\n\n{USAGE}"))?;
                opts.push((a.clone(), v.clone()));
            }
            "--help" | "-h" => {
                say(out, USAGE)?;
                return Ok(Ended::Agree);
            }
            s if s.starts_with('-') => return Err(format!("unknown option {s}\n\n{USAGE}")),
            _ => free.push(PathBuf::from(a)),
        }
    }
    let opt = |name: &str| {
        opts.iter()
            .rev()
            .find(|(k, _)| k == name || (name == "-o" && k == "--output"))
            .map(|(_, v)| v.as_str())
    };
    let count = |name: &str| -> Result<Option<u64>, String> {
        opt(name)
            .map(|v| {
                v.parse::<u64>()
                    .map_err(|_| format!("{name} {v:?}: must be a whole number >= 0"))
            })
            .transpose()
    };
    let tolerance = || -> Result<Option<f64>, String> {
        opt("--tolerance")
            .map(|v| match v.parse::<f64>() {
                Ok(x) if x.is_finite() && x >= 0.0 => Ok(x),
                _ => Err(format!(
                    "--tolerance {v:?}: must be a relative time difference >= 0 (e.g. 1e-6)"
                )),
            })
            .transpose()
    };
    let files = |k: usize| -> Result<&[PathBuf], String> {
        if free.len() == k {
            Ok(&free)
        } else {
            Err(format!(
                "`trace {cmd}` takes {k} file(s), {} given\n\n{USAGE}",
                free.len()
            ))
        }
    };
    match cmd.as_str() {
        "record" => {
            let scene = files(1)?;
            let dest = opt("-o").ok_or_else(|| format!("trace record needs -o FILE\n\n{USAGE}"))?;
            if flags.len() > 1 {
                return Err("give one of --every-collision and --every-event".into());
            }
            let detail = match flags.first().map(String::as_str) {
                Some("--every-collision") => Detail::Collisions,
                Some(_) => Detail::Events,
                None => Detail::Hashes,
            };
            let precision = match opt("--precision") {
                None | Some("f64") => Precision::F64,
                Some("f32") => Precision::F32,
                Some("double-double") | Some("dd") => Precision::DoubleDouble,
                Some(p) => {
                    return Err(format!(
                        "--precision {p:?}: must be f32, f64 or double-double"
                    ))
                }
            };
            let options = Options {
                detail,
                hash_every: count("--hash-every")?.unwrap_or(1000),
                checkpoint_every: count("--checkpoint-every")?.unwrap_or(1_000_000),
            };
            record(
                &scene[0],
                Path::new(dest),
                count("--collisions")?,
                options,
                precision,
                out,
            )
        }
        "verify" => {
            let f = files(1)?;
            let bytes = read(&f[0])?;
            let t = parse(&f[0], &bytes)?;
            let o = VerifyOptions {
                max_events: count("--max-events")?,
                from: count("--from")?,
                ..VerifyOptions::default()
            };
            let r = trace::verify_with_options(&t, &o)
                .map_err(|e| format!("{}: {e}", f[0].display()))?;
            let name = f[0].display().to_string();
            let again = |c: u64| format!("granular trace verify {} --from {c}", quote(&name));
            report(&name, &r, json, &[&again], out)
        }
        "diff" => {
            let f = files(2)?;
            let (ba, bb) = (read(&f[0])?, read(&f[1])?);
            let (ta, tb) = (parse(&f[0], &ba)?, parse(&f[1], &bb)?);
            let o = VerifyOptions {
                max_events: count("--max-events")?,
                tolerance: tolerance()?,
                ..VerifyOptions::default()
            };
            // Each checked on its own first, so that a refusal names its file.
            for (p, t) in [(&f[0], &ta), (&f[1], &tb)] {
                trace::validate(t, &o).map_err(|e| format!("{}: {e}", p.display()))?;
            }
            let r = trace::diff_with_options(&ta, &tb, &o)
                .map_err(|e| format!("{} and {}: {e}", f[0].display(), f[1].display()))?;
            let (na, nb) = (f[0].display().to_string(), f[1].display().to_string());
            let again_a = |c: u64| format!("granular trace verify {} --from {c}", quote(&na));
            // The same checkpoint in the second trace exists only at a common interval.
            let has_b = |c: u64| {
                tb.records()
                    .any(|r| matches!(r, Ok((_, trace::Record::Checkpoint { at, .. })) if at == c))
            };
            let again_b = |c: u64| {
                if has_b(c) {
                    format!("granular trace verify {} --from {c}", quote(&nb))
                } else {
                    String::new()
                }
            };
            report(
                &format!("{na} and {nb}"),
                &r,
                json,
                &[&again_a, &again_b],
                out,
            )
        }
        "compare-log" => {
            let f = files(2)?;
            let sim = initial(&f[0], None)?;
            let text = read_text(&f[1])?;
            let log = foreign::parse_log(&text, sim.n())
                .map_err(|e| format!("{}: {e}", f[1].display()))?;
            let r = foreign::compare_log_within(&sim, &log, tolerance()?.unwrap_or(0.0));
            if json {
                say(
                    out,
                    &format!(
                        "{}\n",
                        serde_json::to_string_pretty(&log_json(&r)).unwrap_or_default()
                    ),
                )?;
            } else {
                say(out, &format!("{r}\n"))?;
            }
            Ok(match r.verdict {
                Verdict::Disagreement { .. } => Ended::Diverged,
                _ => Ended::Agree,
            })
        }
        "info" => {
            let f = files(1)?;
            let bytes = read(&f[0])?;
            let t = parse(&f[0], &bytes)?;
            info(&f[0], &t, json, out)
        }
        "upgrade" => {
            let f = files(1)?;
            let dest = opt("-o").ok_or_else(|| format!("trace upgrade needs -o OUT\n\n{USAGE}"))?;
            let bytes = read(&f[0])?;
            let t = parse(&f[0], &bytes)?;
            let name = f[0].display().to_string();
            let o = VerifyOptions {
                max_events: count("--max-events")?,
                ..VerifyOptions::default()
            };
            let u = trace::upgrade(&t, &o).map_err(|e| format!("{name}: {e}"))?;
            crate::output::atomic::write(Path::new(dest), &u.bytes)?;
            let how = if u.from == trace::FORMAT_VERSION {
                "already in it: the copy is byte for byte the same".to_string()
            } else {
                format!("rewritten from format {}", u.from)
            };
            let verdict = match &u.verdict.divergence {
                None => "the runs agree, as before".to_string(),
                Some(d) => format!(
                    "the same divergence as before, at event {} ({})",
                    d.event,
                    d.field.name()
                ),
            };
            say(
                out,
                &format!(
                    "wrote {dest}: trace format {} ({how}), {} bytes; verdict kept: {verdict}\n",
                    trace::FORMAT_VERSION,
                    u.bytes.len()
                ),
            )?;
            Ok(Ended::Agree)
        }
        "export-log" => {
            let f = files(1)?;
            let dest =
                opt("-o").ok_or_else(|| format!("trace export-log needs -o OUT\n\n{USAGE}"))?;
            let bytes = read(&f[0])?;
            let t = parse(&f[0], &bytes)?;
            let name = f[0].display().to_string();
            if t.header().detail == Detail::Hashes {
                return Err(format!(
                    "{name}: the trace records hashes only, no collisions to export (record it \
                     with --every-collision)"
                ));
            }
            // Shortest digits that read back to the same bits.
            let mut body = String::from("# t i j: the collisions of ");
            body += &format!("{name}, 0-based disks\n");
            let mut n = 0u64;
            for r in t.records() {
                let (_, rec) = r.map_err(|e| format!("{name}: {e}"))?;
                if let trace::Record::Event {
                    event: granular::Event::Collision { a, b },
                    time,
                    ..
                } = rec
                {
                    body += &format!("{time:e} {a} {b}\n");
                    n += 1;
                }
            }
            crate::output::atomic::write(Path::new(dest), body.as_bytes())?;
            say(out, &format!("wrote {dest}: {n} collisions\n"))?;
            Ok(Ended::Agree)
        }
        "export-initial" => {
            let f = files(1)?;
            let dest =
                opt("-o").ok_or_else(|| format!("trace export-initial needs -o OUT\n\n{USAGE}"))?;
            let sim = initial(&f[0], None)?;
            crate::output::atomic::write(
                Path::new(dest),
                foreign::export_initial(&sim).as_bytes(),
            )?;
            say(
                out,
                &format!("wrote {dest}: the initial state of {} disks\n", sim.n()),
            )?;
            Ok(Ended::Agree)
        }
        other => Err(format!("unknown trace command {other:?}\n\n{USAGE}")),
    }
}

fn say(out: &mut dyn Write, s: &str) -> Result<(), String> {
    // A reader that has gone ends the output quietly, as for the main program.
    let _ = out.write_all(s.as_bytes()).and_then(|()| out.flush());
    Ok(())
}

/// A regular file's bytes, read in blocks up to the size it had when opened: a
/// FIFO, a device or a directory is refused before anything is read from it.
fn read(path: &Path) -> Result<Vec<u8>, String> {
    use std::io::Read;
    let name = path.display();
    let io = |e: std::io::Error| format!("{name}: cannot read: {e}");
    let regular = |m: &std::fs::Metadata| {
        if m.file_type().is_file() {
            Ok(())
        } else {
            Err(format!(
                "{name}: cannot read: not a regular file ({})",
                if m.is_dir() {
                    "a directory"
                } else {
                    "a FIFO, a device or a socket"
                }
            ))
        }
    };
    regular(&std::fs::metadata(path).map_err(io)?)?;
    let mut o = std::fs::OpenOptions::new();
    o.read(true);
    // Non-blocking, so that opening a FIFO without a writer returns at once (its
    // type is then refused).
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        o.custom_flags(libc::O_NONBLOCK);
    }
    let file = o.open(path).map_err(io)?;
    let m = file.metadata().map_err(io)?;
    regular(&m)?;
    let mut bytes = Vec::new();
    let n = usize::try_from(m.len()).map_err(|_| format!("{name}: too large to read"))?;
    bytes
        .try_reserve_exact(n)
        .map_err(|_| format!("{name}: cannot read: {n} bytes do not fit in memory"))?;
    file.take(m.len()).read_to_end(&mut bytes).map_err(io)?;
    Ok(bytes)
}

fn read_text(path: &Path) -> Result<String, String> {
    String::from_utf8(read(path)?).map_err(|_| format!("{}: not UTF-8 text", path.display()))
}

fn parse<'a>(path: &Path, bytes: &'a [u8]) -> Result<Trace<'a>, String> {
    Trace::parse(bytes).map_err(|e| format!("{}: {e}", path.display()))
}

/// The simulation a scene file builds, at `precision`.
fn build(path: &Path, precision: Option<Precision>) -> Result<(Simulation, String, u64), String> {
    let text = read_text(path)?;
    let f = scene_file::parse(&text, &path.display().to_string())?;
    let plan = plan::validate(f, Some(PathBuf::from("unused")))?;
    let mut scene = plan.scene.clone();
    if let Some(p) = precision {
        scene = scene.precision(p);
    }
    let sim = Simulation::new(&scene)
        .map_err(|e| format!("{}: {}", path.display(), plan::library_error(&e)))?;
    Ok((sim, text, plan.collisions))
}

/// The initial state of a trace, or of a scene file.
fn initial(path: &Path, precision: Option<Precision>) -> Result<Simulation, String> {
    let bytes = read(path)?;
    if bytes.starts_with(b"GRTRACE\0") {
        let t = parse(path, &bytes)?;
        t.initial().map_err(|e| format!("{}: {e}", path.display()))
    } else {
        Ok(build(path, precision)?.0)
    }
}

fn record(
    scene: &Path,
    dest: &Path,
    collisions: Option<u64>,
    options: Options,
    precision: Precision,
    out: &mut dyn Write,
) -> Result<Ended, String> {
    let (sim, text, planned) = build(scene, Some(precision))?;
    let n = collisions.unwrap_or(planned);
    let file = AtomicFile::create(dest)?;
    let name = dest.display().to_string();
    let mut rec =
        Recorder::new(sim, options, &text, FileSink(file)).map_err(|e| format!("{name}: {e}"))?;
    let outcome = rec
        .advance_collisions(n)
        .map_err(|e| format!("{name}: {e}"))?;
    let events = rec.events();
    let (sim, FileSink(file)) = rec.finish().map_err(|e| format!("{name}: {e}"))?;
    file.commit()?;
    let bytes = read(dest)?;
    let t = parse(dest, &bytes)?;
    let collisions = sim.collisions()
        - t.initial()
            .map_err(|e| format!("{name}: {e}"))?
            .collisions();
    let mut msg = format!(
        "wrote {name}: {events} events, {collisions} collisions to t = {:e}, {} bytes ({} of header \
         and initial state)",
        sim.time(),
        bytes.len(),
        bytes.len() - t.record_bytes()
    );
    if collisions > 0 {
        msg += &format!(
            "; records {:.2} bytes per collision",
            t.record_bytes() as f64 / collisions as f64
        );
    }
    if outcome != Outcome::Reached {
        msg += &format!("; the run stopped early: {outcome:?}");
    }
    say(out, &(msg + "\n"))?;
    Ok(Ended::Agree)
}

/// A file name as a shell word (quoted when it holds anything but safe characters).
fn quote(s: &str) -> String {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "/._-+=:,@".contains(c))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

/// `again[k](c)`: the command that replays the k-th trace from its checkpoint after
/// event c (empty where it has none there).
fn report(
    what: &str,
    r: &Report,
    json: bool,
    again: &[&dyn Fn(u64) -> String],
    out: &mut dyn Write,
) -> Result<Ended, String> {
    let commands: Vec<String> = match (&r.divergence, r.last_agreeing_checkpoint) {
        (Some(_), Some(c)) if c > 0 => again
            .iter()
            .map(|f| f(c))
            .filter(|s| !s.is_empty())
            .collect(),
        _ => Vec::new(),
    };
    if json {
        let mut v = report_json(r);
        v["replay_from_checkpoint"] = json!(commands);
        say(
            out,
            &format!("{}\n", serde_json::to_string_pretty(&v).unwrap_or_default()),
        )?;
    } else {
        let mut s = format!(
            "{what}: {} events compared ({} event records, {} trace hashes, {} state hashes)\n",
            r.events, r.event_records, r.hashes, r.state_hashes
        );
        for n in &r.notes {
            s += &format!("note: {n}\n");
        }
        if let Some(t) = &r.tolerance {
            s += &format!(
                "with tolerance {:e}: {} leading collisions have the same pairs; largest relative \
                 time difference over the first k:\n",
                t.tolerance, t.pairs_agreeing
            );
            for (k, m) in &t.growth {
                s += &format!("  k = {k:>9}  {m:.3e}\n");
            }
            s += &format!(
                "largest one-collision growth: {:.3e} ({})\n",
                t.largest_step,
                if t.largest_step > foreign::JUMP {
                    "a jump: more than chaos explains"
                } else {
                    "smooth, as chaos grows"
                }
            );
        }
        match &r.divergence {
            None => s += "the runs agree\n",
            Some(d) => {
                s += &format!("{d}\n");
                match r.last_agreeing_checkpoint {
                    Some(c) if c > 0 => {
                        s += &format!(
                            "  last agreeing checkpoint: after event {c}; replay from it:\n"
                        );
                        for cmd in &commands {
                            s += &format!("    {cmd}\n");
                        }
                    }
                    Some(_) if d.event > 0 => {
                        s +=
                            "  last agreeing checkpoint: the initial state (no recorded checkpoint \
                              agreed before the divergence)\n"
                    }
                    _ => {}
                }
            }
        }
        if let Some(e) = r.explanation() {
            s += &format!("{e}\n");
        }
        say(out, &s)?;
    }
    Ok(if r.divergence.is_some() {
        Ended::Diverged
    } else {
        Ended::Agree
    })
}

/// `trace info`: what the header says and how long the trace is.
fn info(path: &Path, t: &Trace<'_>, json: bool, out: &mut dyn Write) -> Result<Ended, String> {
    let h = t.header();
    let sim = t
        .initial()
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let detail = match h.detail {
        Detail::Hashes => "hashes only",
        Detail::Collisions => "every collision",
        Detail::Events => "every event",
    };
    let precision = match h.precision {
        Precision::F32 => "f32",
        Precision::F64 => "f64",
        Precision::DoubleDouble => "double-double",
    };
    let collisions = t.collision_records();
    if json {
        let v = json!({
            "file": path.display().to_string(),
            "library": h.library,
            "format": t.format_version(),
            "precision": precision,
            "n": sim.n(),
            "detail": detail,
            "hash_every": h.hash_every,
            "checkpoint_every": h.checkpoint_every,
            "start_time": sim.time(),
            "events": t.events(),
            "collision_records": collisions,
            "provable_events": t.provable_events(),
            "bytes": t.len(),
            "scene": h.scene,
        });
        say(
            out,
            &format!("{}\n", serde_json::to_string_pretty(&v).unwrap_or_default()),
        )?;
        return Ok(Ended::Agree);
    }
    let every = |k: u64| {
        if k == 0 {
            "never".to_string()
        } else {
            format!("every {k} events")
        }
    };
    let mut s = format!(
        "{}\n  recorded by libgranular {} (trace format {})\n  precision {precision}, N = {}, \
         starting at t = {:e}\n  detail: {detail}; trace hash {}, checkpoint {}\n  {} events \
         ({} collision records), {} bytes\n",
        path.display(),
        h.library,
        t.format_version(),
        sim.n(),
        sim.time(),
        every(h.hash_every),
        every(h.checkpoint_every),
        t.events(),
        collisions,
        t.len()
    );
    if h.scene.trim().is_empty() {
        s += "  scene: (none stored)\n";
    } else {
        s += "  scene:\n";
        for l in h.scene.lines() {
            s += &format!("    {l}\n");
        }
    }
    say(out, &s)?;
    Ok(Ended::Agree)
}

fn seen_json(s: &Seen) -> Value {
    json!({
        "kind": s.kind.name(),
        "disks": s.disks.iter().flatten().collect::<Vec<_>>(),
        "time": s.time,
        "value": s.value,
    })
}

fn divergence_json(d: &Divergence) -> Value {
    json!({
        "event": d.event,
        "exact": d.exact,
        "collision": d.collision,
        "last_agreeing": d.last_agreeing,
        "field": d.field.name(),
        "disk": d.disk,
        "component": d.component,
        "expected": seen_json(&d.expected),
        "actual": seen_json(&d.actual),
        "difference": d.difference,
        "ulps": d.ulps,
    })
}

fn report_json(r: &Report) -> Value {
    let explained: Vec<Value> = r
        .explained
        .iter()
        .map(|c| json!({"version": c.version, "affects": c.affects, "reason": c.reason}))
        .collect();
    let tolerance = r.tolerance.as_ref().map(|t| {
        json!({
            "tolerance": t.tolerance,
            "pairs_agreeing": t.pairs_agreeing,
            "growth": t.growth.iter().map(|(k, m)| json!([k, m])).collect::<Vec<_>>(),
            "largest_step": t.largest_step,
        })
    });
    json!({
        "explained_by": explained,
        "last_agreeing_checkpoint": r.last_agreeing_checkpoint,
        "tolerance": tolerance,
        "agree": r.divergence.is_none(),
        "events": r.events,
        "event_records": r.event_records,
        "trace_hashes": r.hashes,
        "state_hashes": r.state_hashes,
        "notes": r.notes,
        "divergence": r.divergence.as_ref().map(divergence_json),
    })
}

fn log_json(r: &LogReport) -> Value {
    let verdict = match &r.verdict {
        Verdict::Agree => json!({"verdict": "agree"}),
        Verdict::Chaos => json!({"verdict": "chaos"}),
        Verdict::Disagreement { event, why } => match why {
            Disagreement::TimeJump { relative, before } => json!({
                "verdict": "disagreement", "event": event, "reason": "time jump",
                "relative": relative, "before": before,
            }),
            Disagreement::NotInContact {
                pair,
                expected,
                time_to_contact,
                allowed,
            } => json!({
                "verdict": "disagreement", "event": event, "reason": "not in contact",
                "pair": [pair.0, pair.1],
                "expected": if expected.0 == usize::MAX { Value::Null } else { json!([expected.0, expected.1]) },
                "time_to_contact": time_to_contact, "allowed": allowed,
            }),
        },
    };
    json!({
        "start": match r.start {
            foreign::Start::Exported => "exported",
            foreign::Start::Recorded => "recorded",
        },
        "n": r.n,
        "logged": r.logged,
        "agreeing": r.agreeing,
        "per_particle": r.per_particle,
        "growth": r.growth.iter().map(|(k, m)| json!([k, m])).collect::<Vec<_>>(),
        "rate": r.rate,
        "largest_step": r.largest_step,
        "result": verdict,
    })
}
