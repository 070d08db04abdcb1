//! Progress bars on standard error for the engine's long phases (hidden when standard error is
//! not a terminal, so logs and pipes stay clean).

use hashi_engine::progress::{Control, Observer, Phase, Progress};

/// An [`Observer`] drawing one bar per phase: the bar is replaced when the phase changes
/// (assembly, eigen-analysis, static solutions, transit steps, ...).
pub struct Bars {
    bar: indicatif::ProgressBar,
    phase: Option<Phase>,
    visible: bool,
}

impl Bars {
    /// Bars on standard error, drawn only if it is a terminal.
    pub fn new() -> Self {
        let visible = std::io::IsTerminal::is_terminal(&std::io::stderr());
        Bars { bar: hidden(), phase: None, visible }
    }

    /// Removes the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

impl Default for Bars {
    fn default() -> Self {
        Self::new()
    }
}

/// Runs `work` with [`Bars`] drawing its progress, and removes the bar when it returns.
pub fn with_bars<T>(work: impl FnOnce(&mut Bars) -> T) -> T {
    let mut bars = Bars::new();
    let result = work(&mut bars);
    bars.finish();
    result
}

fn hidden() -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(0);
    bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    bar
}

impl Observer for Bars {
    fn report(&mut self, progress: Progress) -> Control {
        if !self.visible {
            return Control::Continue;
        }
        if self.phase != Some(progress.phase) {
            self.bar.finish_and_clear();
            self.bar = match progress.total {
                Some(total) => indicatif::ProgressBar::new(total),
                None => indicatif::ProgressBar::new_spinner(),
            };
            let template = match progress.total {
                Some(_) => format!("{{bar:40}} {{pos}}/{{len}} {}, {{eta}} left", progress.phase.label()),
                None => format!("{{spinner}} {}", progress.phase.label()),
            };
            self.bar.set_style(
                indicatif::ProgressStyle::with_template(&template)
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            self.phase = Some(progress.phase);
        }
        // Cheap enough per transit step: indicatif rate-limits the drawing.
        if let Some(total) = progress.total {
            self.bar.set_length(total);
        }
        self.bar.set_position(progress.done);
        Control::Continue
    }
}
