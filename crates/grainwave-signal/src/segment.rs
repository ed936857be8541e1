//! Cutting a continuous recording into triggered records the way the oscilloscope did
//! (PicoScope block mode, as the thesis's acquisition used it): a trigger is the first
//! sample at which the trigger channel crosses `level` in the chosen direction
//! (rising: `x[i−1] < level ≤ x[i]`; falling: `x[i−1] > level ≥ x[i]`); the record is the
//! `n_pre` samples before it and `n_post` samples from it on (the trigger sample is index
//! `n_pre`, as in the SDK's `nPreTriggerSamples`/`nPostTriggerSamples`); the scope re-arms
//! only after the record's last sample plus `holdoff` samples, so triggers inside a record
//! or its hold-off are ignored. Triggers too close to either end of the stream for a full
//! record are counted and skipped.
use crate::error::{Result, SignalError};
use crate::record::SensorRecord;
use serde::{Deserialize, Serialize};

/// Trigger direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Slope {
    /// crossing upwards
    Rising,
    /// crossing downwards
    Falling,
    /// either direction
    Either,
}

/// How to trigger.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TriggerSpec {
    /// index of the trigger channel
    pub channel: usize,
    /// level in the channel's unit
    pub level: f64,
    /// direction
    pub slope: Slope,
    /// samples before the trigger
    pub n_pre: usize,
    /// samples from the trigger on (the trigger sample included)
    pub n_post: usize,
    /// samples after a record's end before the next trigger is accepted
    pub holdoff: usize,
}

/// Where triggers fell.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Triggers {
    /// trigger samples that produced records
    pub accepted: Vec<usize>,
    /// triggers without room for the pre-trigger samples
    pub too_early: usize,
    /// triggers without room for the post-trigger samples
    pub too_late: usize,
}

/// Finds the accepted triggers in `x`.
pub fn find_triggers(x: &[f64], spec: &TriggerSpec) -> Triggers {
    let mut t = Triggers {
        accepted: vec![],
        too_early: 0,
        too_late: 0,
    };
    let mut armed_from = 1usize;
    let mut i = 1;
    while i < x.len() {
        if i >= armed_from {
            let (a, b) = (x[i - 1], x[i]);
            let up = a < spec.level && b >= spec.level;
            let down = a > spec.level && b <= spec.level;
            let hit = match spec.slope {
                Slope::Rising => up,
                Slope::Falling => down,
                Slope::Either => up || down,
            };
            if hit {
                if i < spec.n_pre {
                    t.too_early += 1;
                    armed_from = i + 1;
                } else if i + spec.n_post > x.len() {
                    t.too_late += 1;
                    break;
                } else {
                    t.accepted.push(i);
                    armed_from = i + spec.n_post + spec.holdoff;
                }
            }
        }
        i += 1;
    }
    t
}

/// Cuts `stream` into records. Each record's `start_unix_s` is the stream's start plus the
/// trigger sample's time.
pub fn segment(stream: &SensorRecord, spec: &TriggerSpec) -> Result<(Vec<SensorRecord>, Triggers)> {
    if spec.channel >= stream.n_channels() {
        return Err(SignalError::invalid(
            format!(
                "trigger channel {} does not exist ({} channels)",
                spec.channel,
                stream.n_channels()
            ),
            None,
        ));
    }
    if spec.n_pre + spec.n_post < 2 || spec.n_post == 0 {
        return Err(SignalError::invalid(
            "a record needs at least one post-trigger sample and two samples in all",
            Some("e.g. --pre 5000 --post 20000"),
        ));
    }
    let t = find_triggers(&stream.channels[spec.channel], spec);
    let mut out = Vec::with_capacity(t.accepted.len());
    for &i in &t.accepted {
        let r = i - spec.n_pre..i + spec.n_post;
        let mut rec = SensorRecord::new(
            stream.dt_s,
            spec.n_pre,
            stream.channel_names.clone(),
            stream.units.clone(),
            stream.channels.iter().map(|c| c[r.clone()].to_vec()).collect(),
        )?;
        rec.sensor_positions_m = stream.sensor_positions_m.clone();
        rec.start_unix_s = stream.start_unix_s.map(|s| s + stream.t_s[i]);
        out.push(rec);
    }
    Ok((out, t))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rising_triggers_with_holdoff() {
        let mut x = vec![0.0; 100];
        for &p in &[10usize, 15, 40, 95] {
            x[p] = 1.0;
        }
        let spec = TriggerSpec {
            channel: 0,
            level: 0.5,
            slope: Slope::Rising,
            n_pre: 5,
            n_post: 10,
            holdoff: 2,
        };
        let t = find_triggers(&x, &spec);
        // 15 lies inside the record of 10 (10..20); 95 has no room after it
        assert_eq!(t.accepted, vec![10, 40]);
        assert_eq!(t.too_late, 1);
        let f = find_triggers(
            &x,
            &TriggerSpec {
                slope: Slope::Falling,
                ..spec.clone()
            },
        );
        assert_eq!(f.accepted, vec![11, 41]);
        let e = find_triggers(&x, &TriggerSpec { n_pre: 12, ..spec });
        assert_eq!(e.too_early, 1);
        assert_eq!(e.accepted, vec![15, 40]);
    }
}
