//! The collision law as scene files state it: a model by name and exactly the
//! values it takes, with the TC model's t_c. The schema lives here, beside the law,
//! so that every reader of scene files refuses the same shapes with the same words;
//! the ranges are the law's own (`Law::new`).

use crate::error::SceneError;
use crate::law::{Law, Restitution};
use alloc::format;
use alloc::string::String;
use serde::{Deserialize, Serialize};

/// `[restitution]` of a scene file: `model` (`"elastic"`, `"contact_velocity"`,
/// `"momentum_exchange"`, `"threshold"` or `"viscoelastic"`) and the values it
/// takes (`r`; `r_m`; `r` and `v0`; `delta`), plus `tc` (0: the TC model off).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LawForm {
    /// The model's name.
    #[serde(default = "elastic")]
    pub model: String,
    /// Contact-velocity restitution (`contact_velocity`, `threshold`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub r: Option<f64>,
    /// Momentum-exchange restitution (`momentum_exchange`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub r_m: Option<f64>,
    /// The threshold law's impact speed below which collisions are elastic.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub v0: Option<f64>,
    /// The viscoelastic law's δ = A κ^{2/5}.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delta: Option<f64>,
    /// The TC model's duration t_c (0: off).
    #[serde(default)]
    pub tc: f64,
}

impl Default for LawForm {
    fn default() -> LawForm {
        LawForm {
            model: elastic(),
            r: None,
            r_m: None,
            v0: None,
            delta: None,
            tc: 0.0,
        }
    }
}

fn elastic() -> String {
    String::from("elastic")
}

/// Why a [`LawForm`] is refused: its shape (a model unknown, a value missing or
/// not taken; the message starts with the key), or a value out of its range.
#[derive(Clone, Debug, PartialEq)]
pub enum LawFormError {
    /// `r: required by model = "contact_velocity"` and the like.
    Shape(String),
    /// A value the law refuses, named as the law names it.
    Range(SceneError),
}

/// Each model, the values it takes, in order.
const MODELS: [(&str, &[&str]); 5] = [
    ("elastic", &[]),
    ("contact_velocity", &["r"]),
    ("momentum_exchange", &["r_m"]),
    ("threshold", &["r", "v0"]),
    ("viscoelastic", &["delta"]),
];

impl LawForm {
    /// The law the form states, and its t_c, each value checked by the law's rules.
    pub fn law(&self) -> Result<(Restitution, f64), LawFormError> {
        let shape = |s: String| LawFormError::Shape(s);
        let name = self.model.as_str();
        let (_, wants) = MODELS.iter().find(|(m, _)| *m == name).ok_or_else(|| {
            shape(format!(
                "model = \"{name}\": unknown; the models are \"elastic\", \"contact_velocity\", \
                 \"momentum_exchange\", \"threshold\" and \"viscoelastic\""
            ))
        })?;
        let given = [
            ("r", self.r),
            ("r_m", self.r_m),
            ("v0", self.v0),
            ("delta", self.delta),
        ];
        for (key, v) in given {
            if v.is_some() && !wants.contains(&key) {
                let give = if wants.is_empty() {
                    String::from("remove it")
                } else {
                    let mut s = String::from("give ");
                    for (k, w) in wants.iter().enumerate() {
                        if k > 0 {
                            s.push_str(" and ");
                        }
                        s.push_str(&format!("`{w}`"));
                    }
                    s
                };
                return Err(shape(format!(
                    "{key}: not used by model = \"{name}\" ({give})"
                )));
            }
        }
        let value = |key: &str| -> Result<f64, LawFormError> {
            given
                .iter()
                .find(|(k, _)| *k == key)
                .and_then(|(_, v)| *v)
                .ok_or_else(|| shape(format!("{key}: required by model = \"{name}\"")))
        };
        let law = match name {
            "elastic" => Restitution::Elastic,
            "contact_velocity" => Restitution::ContactVelocity(value("r")?),
            "momentum_exchange" => Restitution::MomentumExchange(value("r_m")?),
            "threshold" => Restitution::Threshold {
                r: value("r")?,
                v0: value("v0")?,
            },
            _ => Restitution::Viscoelastic {
                delta: value("delta")?,
            },
        };
        Law::new(law, self.tc).map_err(LawFormError::Range)?;
        Ok((law, self.tc))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn form(model: &str) -> LawForm {
        LawForm {
            model: model.into(),
            ..LawForm::default()
        }
    }

    #[test]
    fn each_model_takes_exactly_its_values() {
        assert_eq!(LawForm::default().law(), Ok((Restitution::Elastic, 0.0)));
        let cv = LawForm {
            r: Some(0.8),
            tc: 1e-4,
            ..form("contact_velocity")
        };
        assert_eq!(cv.law(), Ok((Restitution::ContactVelocity(0.8), 1e-4)));
        let th = LawForm {
            r: Some(0.5),
            v0: Some(0.1),
            ..form("threshold")
        };
        assert_eq!(
            th.law(),
            Ok((Restitution::Threshold { r: 0.5, v0: 0.1 }, 0.0))
        );
        let missing = form("momentum_exchange").law();
        assert_eq!(
            missing,
            Err(LawFormError::Shape(
                "r_m: required by model = \"momentum_exchange\"".into()
            ))
        );
        let extra = LawForm {
            r: Some(0.9),
            ..form("elastic")
        }
        .law();
        assert_eq!(
            extra,
            Err(LawFormError::Shape(
                "r: not used by model = \"elastic\" (remove it)".into()
            ))
        );
        assert!(
            matches!(form("inelastic").law(), Err(LawFormError::Shape(m)) if m.starts_with("model = \"inelastic\": unknown"))
        );
    }

    #[test]
    fn ranges_are_the_laws() {
        let bad = LawForm {
            r_m: Some(0.3),
            ..form("momentum_exchange")
        }
        .law();
        assert!(
            matches!(
                bad,
                Err(LawFormError::Range(SceneError::InvalidParameter {
                    name: "momentum exchange r_M",
                    ..
                }))
            ),
            "{bad:?}"
        );
        let tc = LawForm {
            tc: -1.0,
            ..LawForm::default()
        }
        .law();
        assert!(
            matches!(
                tc,
                Err(LawFormError::Range(SceneError::InvalidParameter {
                    name: "tc",
                    ..
                }))
            ),
            "{tc:?}"
        );
    }
}
