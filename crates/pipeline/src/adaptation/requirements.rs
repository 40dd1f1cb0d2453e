//! Requirements P = (h_p, w_p) from the command line: a preset name
//! (`speed`, `balanced-friction`, `balanced-slope`) or a TOML file with
//! `hierarchy = [...]` and `weights = [...]`, checked against D_s (every
//! feature must be in it; weights in (0, 1]).

use std::path::Path;

use analysis::{Requirements, RequirementsFile, SensitivityData};

use crate::error::Error;

/// Requirements with the name they were given by.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedRequirements {
    /// The preset's name or the file's path, as given.
    pub name: String,
    pub requirements: Requirements,
}

impl NamedRequirements {
    /// `v_mean×1` or `tau_mean×0.8 > v_mean×0.7 > …`: the hierarchy and its weights.
    pub fn describe(&self) -> String {
        self.requirements
            .stages()
            .iter()
            .map(|s| format!("{}×{}", s.feature, s.weight))
            .collect::<Vec<_>>()
            .join(" > ")
    }
}

/// The requirements named by `arg`, valid for `data`.
pub fn parse(arg: &str, data: &SensitivityData) -> Result<NamedRequirements, Error> {
    let presets = Requirements::preset_names();
    let requirements = if presets.contains(&arg) {
        let requirements = Requirements::preset(arg).map_err(|e| Error::usage(e.to_string()))?;
        requirements
            .feature_indices(data)
            .map_err(|e| Error::usage(format!("--requirements {arg}: {e}")))?;
        requirements
    } else if arg.ends_with(".toml") || Path::new(arg).is_file() {
        let text = std::fs::read_to_string(arg).map_err(|e| {
            Error::usage(format!("--requirements {arg}: cannot read the file: {e}"))
        })?;
        let file: RequirementsFile = toml::from_str(&text).map_err(|e| {
            let line = e.span().map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1);
            let at = line.map_or(String::new(), |l| format!("line {l}: "));
            Error::usage(format!(
                "{arg}: {at}{}; a requirements file has `hierarchy = [\"feature\", ...]` and `weights = [w, ...]`, \
                 one weight in (0, 1] per feature",
                e.message().trim().replace('\n', " ")
            ))
        })?;
        Requirements::from_file(file, data).map_err(|e| Error::usage(format!("{arg}: {e}")))?
    } else {
        return Err(Error::usage(format!(
            "--requirements {arg}: unknown requirements preset; allowed: {}, or a TOML file (.toml) with \
             hierarchy = [...] and weights = [...]",
            presets.join(", ")
        )));
    };
    Ok(NamedRequirements { name: arg.to_owned(), requirements })
}

#[cfg(test)]
mod tests {
    use super::*;
    use analysis::{ContextKey, Row};

    fn data() -> SensitivityData {
        let features =
            [("v_mean".to_owned(), Some(0.1)), ("tau_mean".to_owned(), Some(2.0))].into();
        let rows =
            vec![Row { solution: 0, context: ContextKey::new(0.0), success: true, features }];
        SensitivityData::new(vec!["v_mean".into(), "tau_mean".into()], rows).unwrap()
    }

    #[test]
    fn presets_files_and_their_errors() {
        let data = data();
        assert_eq!(parse("speed", &data).unwrap().describe(), "v_mean×1");
        let missing = parse("balanced-slope", &data).unwrap_err().to_string();
        assert!(
            missing.contains("--requirements balanced-slope") && missing.contains("'traj_mse'"),
            "{missing}"
        );
        let unknown = parse("fastest", &data).unwrap_err().to_string();
        assert!(
            unknown.contains("allowed: speed, balanced-friction, balanced-slope, or a TOML file"),
            "{unknown}"
        );

        let dir =
            std::env::temp_dir().join(format!("pipeline-requirements-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let write = |name: &str, text: &str| {
            let path = dir.join(name);
            std::fs::write(&path, text).unwrap();
            path.display().to_string()
        };
        let good =
            write("good.toml", "hierarchy = [\"tau_mean\", \"v_mean\"]\nweights = [0.8, 1.0]\n");
        assert_eq!(parse(&good, &data).unwrap().describe(), "tau_mean×0.8 > v_mean×1");
        let typo = write("typo.toml", "hierarchy = [\"v_mean\"]\nweight = [1.0]\n");
        let message = parse(&typo, &data).unwrap_err().to_string();
        assert!(message.contains("typo.toml: line 2") && message.contains("weight"), "{message}");
        let heavy = write("heavy.toml", "hierarchy = [\"v_mean\"]\nweights = [1.5]\n");
        assert!(
            parse(&heavy, &data)
                .unwrap_err()
                .to_string()
                .contains("weight 1.5 for 'v_mean' is outside (0, 1]")
        );
        let absent =
            parse(&dir.join("absent.toml").display().to_string(), &data).unwrap_err().to_string();
        assert!(absent.contains("cannot read the file"), "{absent}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
