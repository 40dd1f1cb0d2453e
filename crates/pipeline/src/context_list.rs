//! Lists of context values on the command line: `slope=0:12:1` (start, stop,
//! step; stop included), `slope=1,3,5`, or one value `slope=3`; and grids
//! of several variables, `height=1.6:1.9:0.1,mass=60,80`: every
//! combination of their values.

use features::Context;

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

/// `NAME=VALUES[,NAME=VALUES…]` → the contexts of the grid: every
/// combination of the variables' values (the first variable's outermost).
/// A comma followed by `NAME=` starts the next variable; any other comma
/// separates values (`height=1.6,1.75,mass=70` is heights 1.6, 1.75 × mass 70).
pub fn parse_grid(text: &str, flag: &str) -> Result<Vec<Context>, String> {
    // Each variable's text: `NAME=VALUES`, its values possibly holding commas.
    let mut variables: Vec<String> = Vec::new();
    for part in text.split(',') {
        match variables.last_mut() {
            Some(last) if !part.contains('=') => {
                last.push(',');
                last.push_str(part);
            }
            _ => variables.push(part.to_owned()),
        }
    }
    let mut grid: Vec<Context> = vec![Context::new()];
    for variable in &variables {
        let (name, values) = parse_named(variable, flag)?;
        if grid[0].contains_key(&name) {
            return Err(format!("{flag} {text}: `{name}` is given twice"));
        }
        if grid.len() * values.len() > MAX_VALUES {
            return Err(format!(
                "{flag} {text}: {} contexts; at most {MAX_VALUES}",
                grid.len() * values.len()
            ));
        }
        let mut next = Vec::with_capacity(grid.len() * values.len());
        for context in &grid {
            for &v in &values {
                let mut point = context.clone();
                point.insert(name.clone(), v);
                next.push(point);
            }
        }
        grid = next;
    }
    Ok(grid)
}

/// `NAME=VALUE[,NAME=VALUE…]` → one context (a grid of one point).
pub fn one_context(text: &str, flag: &str) -> Result<Context, String> {
    let mut grid = parse_grid(text, flag)?;
    match grid.len() {
        1 => Ok(grid.remove(0)),
        n => Err(format!(
            "{flag} {text}: {n} contexts; give one value per variable, e.g. {flag} slope=4 or {flag} height=1.75,mass=76.5"
        )),
    }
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
    fn grids_combine_every_value_of_every_variable() {
        let grid = parse_grid("height=1.6:1.9:0.15,mass=60,80", "--unknown").unwrap();
        let points: Vec<(f64, f64)> = grid.iter().map(|c| (c["height"], c["mass"])).collect();
        assert_eq!(
            points,
            [(1.6, 60.0), (1.6, 80.0), (1.75, 60.0), (1.75, 80.0), (1.9, 60.0), (1.9, 80.0)]
        );
        let one = parse_grid("slope=1,3,5", "--unknown").unwrap();
        assert_eq!(one.iter().map(|c| c["slope"]).collect::<Vec<_>>(), [1.0, 3.0, 5.0]);
        assert_eq!(one[0].len(), 1);
        let err = |text: &str| parse_grid(text, "--unknown").unwrap_err();
        assert!(err("mass=60,mass=70").contains("`mass` is given twice"));
        assert!(err("height=1,mass=x").contains("`x` is not a number"));
        assert!(err("a=0:99:1,b=0:200:1").contains("at most 10000"));
        let point = one_context("height=1.75,mass=76.5", "--context").unwrap();
        assert_eq!((point["height"], point["mass"]), (1.75, 76.5));
        assert!(one_context("slope=1,2", "--context").unwrap_err().contains("2 contexts"));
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
