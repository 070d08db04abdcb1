//! Warnings of a run: what limits a result without making it meaningless (issue 15's rule: a
//! run is right, says what limits it, or refuses). Each is a typed value a program can match on;
//! its [`Display`](std::fmt::Display) is the sentence the command-line program prints, and
//! `summary.json` stores both: `{"kind": "coarse_step_for_mode", ...the fields..., "message":
//! "..."}`.

use serde::{Deserialize, Serialize, Serializer};

/// A warning of a transit run. Times in s, frequencies in Hz, lengths in m, speeds in km/h.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Warning {
    /// An output got no DIF or impact factor (e.g. its static extreme is zero).
    NoImpactMetrics {
        /// The output's name.
        output: String,
        /// Why, in words.
        reason: String,
    },
    /// An acceleration output got no whole-record vibration levels.
    NoVibrationLevels {
        /// The output's name.
        output: String,
        /// Why, in words.
        reason: String,
    },
    /// An acceleration output got no running levels (MTVV, maximum VL).
    NoRunningLevels {
        /// The output's name.
        output: String,
        /// Why, in words.
        reason: String,
    },
    /// The time step resolves the highest retained mode with fewer than
    /// [`ADVISED_STEPS`](crate::transit_run::ADVISED_STEPS) steps per period.
    CoarseStepForMode {
        /// The step used (s).
        time_step_s: f64,
        /// The highest retained mode (Hz).
        highest_mode_hz: f64,
        /// The largest step that would resolve it (s).
        advised_step_s: f64,
    },
    /// The time step resolves the passage of the shortest bump with fewer than
    /// [`ADVISED_STEPS`](crate::transit_run::ADVISED_STEPS) steps.
    CoarseStepForBump {
        /// The step used (s).
        time_step_s: f64,
        /// Steps over the passage.
        steps_per_passage: f64,
        /// The bump's length (m).
        bump_length_m: f64,
        /// The highest speed of any vehicle (km/h).
        speed_kmh: f64,
        /// The largest step that would resolve it (s).
        advised_step_s: f64,
    },
    /// With the linear contact, a tyre's wheel load went into tension (it would have lifted off).
    TyreTension {
        /// The vehicle's name.
        vehicle: String,
        /// The tyre's name.
        tyre: String,
        /// Steps in tension.
        steps: usize,
    },
    /// The unilateral contact's passes did not settle in some steps.
    UnsettledContact {
        /// Steps that did not settle.
        steps: usize,
        /// The first such step's time (s).
        first_time_s: Option<f64>,
        /// The passes tried per step.
        passes: usize,
    },
    /// The retained modes miss part of an output's static response: the static extreme from
    /// the retained modes differs from the exact static solution by more than
    /// [`MODAL_STATIC_TOLERANCE`](crate::transit_run::MODAL_STATIC_TOLERANCE).
    ModalTruncation {
        /// The output's name.
        output: String,
        /// The modal static extreme over the exact one (1 when no mode is missed).
        ratio: f64,
        /// The modes retained.
        modes: usize,
        /// The highest retained frequency (Hz).
        highest_mode_hz: f64,
    },
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NoImpactMetrics { output, reason } => write!(f, "output `{output}`: no impact metrics ({reason})"),
            Self::NoVibrationLevels { output, reason } => {
                write!(f, "output `{output}`: no vibration levels ({reason})")
            }
            Self::NoRunningLevels { output, reason } => {
                write!(f, "output `{output}`: no running vibration levels ({reason})")
            }
            Self::CoarseStepForMode { time_step_s, highest_mode_hz, advised_step_s } => write!(
                f,
                "time step {time_step_s} s is more than 1/10 of the period of the highest retained mode \
                 ({highest_mode_hz:.2} Hz): its response is distorted; use at most {advised_step_s:.2e} s or fewer modes"
            ),
            Self::CoarseStepForBump { time_step_s, steps_per_passage, bump_length_m, speed_kmh, advised_step_s } => {
                write!(
                    f,
                    "time step {time_step_s} s gives {steps_per_passage:.2} steps over the passage of the shortest bump \
                     ({bump_length_m} m at {speed_kmh:.2} km/h): its pulse is resolved inaccurately; use at most \
                     {advised_step_s:.2e} s"
                )
            }
            Self::TyreTension { vehicle, tyre, steps } => write!(
                f,
                "vehicle `{vehicle}` tyre `{tyre}`: the wheel load went into tension in {steps} steps (the tyre would \
                 lift off; the linear model kept it in contact, so every figure of this run is marked \
                 affected_by_tension; rerun with [analysis] tyre_contact = \"unilateral\")"
            ),
            Self::UnsettledContact { steps, first_time_s, passes } => {
                write!(f, "the unilateral contact did not settle in {steps} steps")?;
                if let Some(time) = first_time_s {
                    write!(f, " (first at t = {time:.4} s)")?;
                }
                write!(f, " within {passes} passes: those steps keep the last contact set; a smaller time step helps")
            }
            Self::ModalTruncation { output, ratio, modes, highest_mode_hz } => write!(
                f,
                "output `{output}`: the {modes} retained modes (up to {highest_mode_hz:.2} Hz) give {:.1} % of its \
                 exact static response (modal_static_ratio {ratio:.4}, off by more than {:.0} %): the modes misrepresent \
                 its static shape and its dynamic figures with it; retain more modes ([modes] count or up_to_hz)",
                100.0 * ratio,
                100.0 * crate::transit_run::MODAL_STATIC_TOLERANCE
            ),
        }
    }
}

/// Serialises warnings as `summary.json` stores them: each as its tagged fields plus `message`.
pub fn serialize_warnings<S: Serializer>(warnings: &[Warning], serializer: S) -> Result<S::Ok, S::Error> {
    #[derive(Serialize)]
    struct Record<'a> {
        #[serde(flatten)]
        warning: &'a Warning,
        message: String,
    }
    serializer.collect_seq(warnings.iter().map(|warning| Record { warning, message: warning.to_string() }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_warning_is_stored_as_its_kind_its_fields_and_its_message() {
        #[derive(Serialize)]
        struct Holder {
            #[serde(serialize_with = "serialize_warnings")]
            warnings: Vec<Warning>,
        }
        let holder = Holder {
            warnings: vec![Warning::TyreTension { vehicle: "truck".into(), tyre: "rear left".into(), steps: 12 }],
        };
        let value = serde_json::to_value(&holder).expect("serialisable");
        let record = &value["warnings"][0];
        assert_eq!(record["kind"], "tyre_tension");
        assert_eq!(record["vehicle"], "truck");
        assert_eq!(record["steps"], 12);
        assert!(record["message"].as_str().is_some_and(|m| m.contains("12 steps") && m.contains("rear left")));
    }
}
