//! Prescribed functions of time f(t) with their first and second derivatives: joint drivers
//! (theta(t), s(t) in the constraint Phi = coordinate - f(t) of Eq. (6)) and tabulated loads.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A function of time t (s). The unit of the value is that of the quantity it prescribes (rad for a
/// revolute driver, m for a prismatic driver, N or N m for a load).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Profile {
    /// f = value.
    Constant {
        /// The constant value.
        value: f64,
    },
    /// f = sum_k `coeffs[k]` t^k (e.g. `[theta0, omega]` for a crank at constant speed omega, rad/s).
    Polynomial {
        /// Coefficients c_0, c_1, ... (unit of f per s^k).
        coeffs: Vec<f64>,
    },
    /// The spin-up manoeuvre of Simo & Vu-Quoc (1987): f = (W/T)[t^2/2 + (T/2pi)^2 (cos(2 pi t/T) - 1)]
    /// for t < T, W (t - T/2) afterwards.
    SpinUp {
        /// Final angular speed W, rad/s (typ. 6).
        omega: f64,
        /// Ramp duration T, s (typ. 15).
        ramp_time: f64,
    },
    /// f = offset + amplitude sin(omega t + phase).
    Sine {
        /// Amplitude (unit of f).
        amplitude: f64,
        /// Angular frequency, rad/s.
        omega: f64,
        /// Phase, rad.
        #[serde(default)]
        phase: f64,
        /// Offset (unit of f).
        #[serde(default)]
        offset: f64,
    },
    /// Piecewise-linear table through (`t[k]`, `value[k]`); constant beyond the ends.
    Table {
        /// Strictly increasing sample times, s.
        t: Vec<f64>,
        /// Sample values (unit of f).
        value: Vec<f64>,
    },
}

impl Profile {
    /// (f, df/dt, d2f/dt2) at time t (s).
    #[must_use]
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        match self {
            Profile::Constant { value } => (*value, 0.0, 0.0),
            Profile::Polynomial { coeffs } => {
                let (mut f, mut d, mut dd) = (0.0, 0.0, 0.0);
                for c in coeffs.iter().rev() {
                    dd = dd * t + 2.0 * d;
                    d = d * t + f;
                    f = f * t + c;
                }
                (f, d, dd)
            }
            Profile::SpinUp { omega, ramp_time } => {
                let (w, tt) = (*omega, *ramp_time);
                if t < tt {
                    let k = 2.0 * PI / tt;
                    let f = w / tt * (t * t / 2.0 + ((k * t).cos() - 1.0) / (k * k));
                    let d = w / tt * (t - (k * t).sin() / k);
                    let dd = w / tt * (1.0 - (k * t).cos());
                    (f, d, dd)
                } else {
                    (w * (t - tt / 2.0), w, 0.0)
                }
            }
            Profile::Sine {
                amplitude,
                omega,
                phase,
                offset,
            } => {
                let (s, c) = (omega * t + phase).sin_cos();
                (
                    offset + amplitude * s,
                    amplitude * omega * c,
                    -amplitude * omega * omega * s,
                )
            }
            Profile::Table { t: ts, value } => {
                let n = ts.len();
                if n == 0 {
                    return (0.0, 0.0, 0.0);
                }
                if t <= ts[0] {
                    return (value[0], 0.0, 0.0);
                }
                if t >= ts[n - 1] {
                    return (value[n - 1], 0.0, 0.0);
                }
                let k = ts.partition_point(|&x| x <= t).saturating_sub(1).min(n - 2);
                let slope = (value[k + 1] - value[k]) / (ts[k + 1] - ts[k]);
                (value[k] + slope * (t - ts[k]), slope, 0.0)
            }
        }
    }

    /// Checks the table shape; returns the reason on failure.
    pub fn validate(&self) -> Result<(), String> {
        if let Profile::Table { t, value } = self {
            if t.len() != value.len() || t.is_empty() {
                return Err("table needs equally many (>= 1) `t` and `value` entries".into());
            }
            if t.windows(2).any(|w| w[1] <= w[0]) {
                return Err("table times `t` must increase strictly".into());
            }
        }
        if let Profile::SpinUp { ramp_time, .. } = self
            && *ramp_time <= 0.0
        {
            return Err("`ramp_time` must be positive".into());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fd_check(p: &Profile, t: f64) {
        let h = 1e-5;
        let (_, d, dd) = p.eval(t);
        let d_fd = (p.eval(t + h).0 - p.eval(t - h).0) / (2.0 * h);
        let dd_fd = (p.eval(t + h).1 - p.eval(t - h).1) / (2.0 * h);
        assert!((d - d_fd).abs() < 1e-6 * (1.0 + d.abs()), "{p:?} d");
        assert!((dd - dd_fd).abs() < 1e-6 * (1.0 + dd.abs()), "{p:?} dd");
    }

    #[test]
    fn derivatives_match_finite_differences_and_spin_up_is_continuous() {
        fd_check(
            &Profile::Polynomial {
                coeffs: vec![0.3, 150.0, -2.0, 0.5],
            },
            0.7,
        );
        let s = Profile::SpinUp {
            omega: 6.0,
            ramp_time: 15.0,
        };
        fd_check(&s, 3.0);
        fd_check(&s, 20.0);
        // continuity at t = T: value W T / 2, speed W, acceleration 0 (closed form)
        let (f, d, dd) = s.eval(15.0 - 1e-12);
        assert!((f - 45.0).abs() < 1e-9 && (d - 6.0).abs() < 1e-9 && dd.abs() < 1e-9);
        fd_check(
            &Profile::Sine {
                amplitude: 2.0,
                omega: 3.0,
                phase: 0.1,
                offset: 1.0,
            },
            0.4,
        );
        let tab = Profile::Table {
            t: vec![0.0, 1.0, 2.0],
            value: vec![0.0, 2.0, 1.0],
        };
        assert_eq!(tab.eval(0.5), (1.0, 2.0, 0.0));
        assert_eq!(tab.eval(1.5), (1.5, -1.0, 0.0));
        assert_eq!(tab.eval(3.0).0, 1.0);
    }
}
