//! Lists of context values on the command line: `slope=0:12:1` (start, stop,
//! step; stop included), `slope=1,3,5`, or one value `slope=3`.

/// Most values one list may expand to (a typo like `0:12:0.0001` should be
/// an error, not a week of trials).
pub const MAX_VALUES: usize = 10_000;

/// `NAME=VALUES` → the variable's name and its values (in the order given,
/// repeats dropped). `flag` names the option in messages.
pub fn parse_named(text: &str, flag: &str) -> Result<(String, Vec<f64>), String> {
    let (name, values) = text.split_once('=').ok_or_else(|| {
        format!("{flag} {text}: expected NAME=VALUES, e.g. {flag} slope=0:12:1 (start:stop:step) or {flag} slope=1,3,5")
    })?;
    let name = name.trim();
    if name.is_empty() {
        return Err(format!("{flag} {text}: the context variable's name is missing before `=`"));
    }
    Ok((name.to_owned(), parse_values(values, &format!("{flag} {text}"))?))
}

/// `0:12:1`, `1,3,5` or `3` → the values. `what` prefixes messages.
pub fn parse_values(text: &str, what: &str) -> Result<Vec<f64>, String> {
    let number = |part: &str| -> Result<f64, String> {
        part.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            // −0 and +0 are one context.
            .map(|v| v + 0.0)
            .ok_or_else(|| format!("{what}: `{}` is not a number", part.trim()))
    };
    let mut values: Vec<f64> = if text.contains(':') {
        let parts: Vec<&str> = text.split(':').collect();
        let [start, stop, step] = parts[..] else {
            return Err(format!(
                "{what}: a range is start:stop:step, e.g. 0:12:0.5 (stop included)"
            ));
        };
        let (start, stop, step) = (number(start)?, number(stop)?, number(step)?);
        if step <= 0.0 {
            return Err(format!("{what}: the step {step} must be positive"));
        }
        if stop < start {
            return Err(format!("{what}: the range ends ({stop}) before it starts ({start})"));
        }
        // The small slack keeps the stop value when (stop − start)/step is a
        // whole number computed a hair short (0.3/0.1 = 2.9999999999999996).
        let steps = ((stop - start) / step + 1e-9).floor();
        if steps + 1.0 > MAX_VALUES as f64 {
            return Err(format!("{what}: {} values; at most {MAX_VALUES}", steps + 1.0));
        }
        // Rounded to 1e-9 so that 0.05 × 3 is 0.15, not 0.15000000000000002.
        (0..=steps as usize)
            .map(|i| ((start + i as f64 * step) * 1e9).round() / 1e9 + 0.0)
            .collect()
    } else {
        text.split(',').map(number).collect::<Result<_, _>>()?
    };
    if values.is_empty() {
        return Err(format!("{what}: no values"));
    }
    let mut seen: Vec<f64> = Vec::with_capacity(values.len());
    values.retain(|v| {
        let new = !seen.contains(v);
        seen.push(*v);
        new
    });
    Ok(values)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_include_their_stop_and_lists_keep_their_order() {
        assert_eq!(
            parse_named("slope=0:12:4", "--contexts").unwrap(),
            ("slope".into(), vec![0.0, 4.0, 8.0, 12.0])
        );
        assert_eq!(
            parse_values("0.05:0.3:0.05", "x").unwrap(),
            vec![0.05, 0.1, 0.15, 0.2, 0.25, 0.3]
        );
        assert_eq!(parse_values("0:1:0.3", "x").unwrap(), vec![0.0, 0.3, 0.6, 0.9]);
        assert_eq!(parse_values("5,1,3,1", "x").unwrap(), vec![5.0, 1.0, 3.0]);
        assert_eq!(parse_values("-0", "x").unwrap()[0].to_bits(), 0.0f64.to_bits());
        assert_eq!(parse_values("3", "x").unwrap(), vec![3.0]);
    }

    #[test]
    fn bad_lists_say_what_is_wrong() {
        let err = |text: &str| parse_named(text, "--unknown").unwrap_err();
        assert!(err("slope").contains("expected NAME=VALUES"));
        assert!(err("=1,2").contains("name is missing"));
        assert!(err("slope=1,x").contains("`x` is not a number"));
        assert!(err("slope=0:1").contains("start:stop:step"));
        assert!(err("slope=0:1:0").contains("must be positive"));
        assert!(err("slope=2:1:1").contains("ends (1) before it starts (2)"));
        assert!(err("slope=0:1:0.00001").contains("at most 10000"));
        assert!(err("slope=nan").contains("not a number"));
    }
}
