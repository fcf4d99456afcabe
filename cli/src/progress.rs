//! Progress on stderr: a bar with collisions per second and an ETA for the long
//! phases, one line per step otherwise; nothing at all with `--quiet`. indicatif
//! hides the bar by itself when stderr is not a terminal.

use indicatif::{ProgressBar, ProgressState, ProgressStyle};

#[derive(Clone, Copy, Debug)]
pub struct Progress {
    pub quiet: bool,
}

impl Progress {
    /// A bar over `len` collisions.
    pub fn bar(&self, len: u64, what: &str) -> ProgressBar {
        if self.quiet {
            return ProgressBar::hidden();
        }
        let bar = ProgressBar::new(len);
        let style = ProgressStyle::with_template(
            "{msg:>24} [{bar:32.cyan/blue}] {human_pos}/{human_len} collisions, {rate}, ETA {eta}",
        )
        .expect("the template is valid")
        .with_key("rate", |s: &ProgressState, w: &mut dyn std::fmt::Write| {
            let _ = write!(w, "{:.2} M/s", s.per_sec() / 1e6);
        })
        .progress_chars("=> ");
        bar.set_style(style);
        bar.set_message(what.to_string());
        bar
    }

    /// A line of news.
    pub fn note(&self, text: &str) {
        if !self.quiet {
            eprintln!("{text}");
        }
    }
}
