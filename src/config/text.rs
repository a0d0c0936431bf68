//! Words for people: "did you mean" suggestions from the list of valid names at hand,
//! lists and numbers written as a YAML file would write them.

/// The optimal-string-alignment distance (Damerau-Levenshtein without repeated edits of a
/// substring): insertions, deletions, substitutions and swaps of two neighbours each
/// count 1, so `oter` is 1 from `otter` and `defualt` 1 from `default`.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    // Three rows of the table: i-2, i-1, i.
    let mut before: Vec<usize> = vec![0; b.len() + 1];
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut row: Vec<usize> = vec![0; b.len() + 1];
    for i in 1..=a.len() {
        row[0] = i;
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut d = (prev[j] + 1).min(row[j - 1] + 1).min(prev[j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                d = d.min(before[j - 2] + 1);
            }
            row[j] = d;
        }
        std::mem::swap(&mut before, &mut prev);
        std::mem::swap(&mut prev, &mut row);
    }
    prev[b.len()]
}

/// The candidate closest to `word`, if close enough to be what was meant: within one edit
/// for words of 2 to 5 characters, two from 6, three from 12 (case ignored); the first of
/// equally close ones; failing that, the first name that begins with a word of 3 letters
/// or more. An exact match, or a word of one letter, gets no suggestion.
pub fn closest<'a, I, S>(word: &str, candidates: I) -> Option<&'a str>
where
    I: IntoIterator<Item = &'a S>,
    S: AsRef<str> + ?Sized + 'a,
{
    let w = word.to_lowercase();
    let allowed = match w.chars().count() {
        // One letter is one edit from every other letter: no suggestion.
        0 | 1 => return None,
        2..=5 => 1,
        6..=11 => 2,
        _ => 3,
    };
    let mut best: Option<(usize, &str)> = None;
    let mut extends: Option<&str> = None;
    for c in candidates {
        let c = c.as_ref();
        if c == word {
            return None;
        }
        let lower = c.to_lowercase();
        let d = edit_distance(&w, &lower);
        if d <= allowed && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
        if extends.is_none() && w.chars().count() >= 3 && lower.starts_with(&w) {
            extends = Some(c);
        }
    }
    // Failing that, a name the word begins (`remus` for `remus100`).
    best.map(|(_, c)| c).or(extends)
}

/// `; did you mean 'x'?` when a candidate is close to `word`, else nothing.
pub fn did_you_mean<'a, I, S>(word: &str, candidates: I) -> String
where
    I: IntoIterator<Item = &'a S>,
    S: AsRef<str> + ?Sized + 'a,
{
    match closest(word, candidates) {
        Some(c) => format!("; did you mean '{c}'?"),
        None => String::new(),
    }
}

/// What follows "no X named 'word'": a suggestion and the valid names, `; did you mean
/// 'port'? (the vessel's thrusters: [port, starboard])`, or the names alone when nothing
/// is close (`names` is what `intro` introduces).
pub fn hint_and_list<S: AsRef<str>>(word: &str, names: &[S], intro: &str) -> String {
    let list = flow_list(names);
    match closest(word, names) {
        Some(c) => format!("; did you mean '{c}'? ({intro}: {list})"),
        None => format!("; {intro}: {list}"),
    }
}

/// For a file that is not there: a file of the same folder whose name is close to its
/// name (`otter_wave.yaml` -> `otter_waves.yaml`), as a path written like `path`.
pub fn nearby_file(path: &std::path::Path) -> Option<std::path::PathBuf> {
    let name = path.file_name()?.to_str()?;
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty());
    let entries = std::fs::read_dir(dir.unwrap_or(std::path::Path::new("."))).ok()?;
    let names: Vec<String> = entries
        .filter_map(|e| e.ok())
        .filter(|e| e.path().is_file())
        .filter_map(|e| e.file_name().into_string().ok())
        .collect();
    let found = closest(name, &names)?;
    Some(match dir {
        Some(d) => d.join(found),
        None => found.into(),
    })
}

/// Names as a YAML flow list: `[port, starboard]` (`[]` for none).
pub fn flow_list<S: AsRef<str>>(names: &[S]) -> String {
    let items: Vec<&str> = names.iter().map(AsRef::as_ref).collect();
    format!("[{}]", items.join(", "))
}

/// A number as a YAML file would hold it: the shortest text that reads back the same, but
/// rounded to 12 significant digits when that only drops float noise (`784.8`, not
/// `784.8000000000001`), and 1e200 rather than two hundred digits.
pub fn number(x: f64) -> String {
    if !x.is_finite() {
        return if x.is_nan() {
            ".nan".into()
        } else if x > 0.0 {
            ".inf".into()
        } else {
            "-.inf".into()
        };
    }
    let x = {
        let rounded: f64 = format!("{x:.11e}").parse().unwrap_or(x);
        if (rounded - x).abs() <= 1e-14 * x.abs() {
            rounded
        } else {
            x
        }
    };
    if x != 0.0 && !(1e-4..1e7).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// `x` to `digits` significant digits, written as `number` writes it (a limit computed
/// from a vessel's data, 101.737 rather than 101.73666550381692).
pub fn rounded(x: f64, digits: usize) -> String {
    let digits = digits.max(1);
    number(format!("{x:.*e}", digits - 1).parse().unwrap_or(x))
}

/// Numbers as a YAML flow list: `[1, 2.5, .nan]`.
pub fn numbers(values: &[f64]) -> String {
    let items: Vec<String> = values.iter().map(|&x| number(x)).collect();
    flow_list(&items)
}

/// `n thing` or `n things` (`1 thruster`, `2 thrusters`).
pub fn count(n: usize, thing: &str) -> String {
    if n == 1 {
        format!("1 {thing}")
    } else {
        format!("{n} {thing}s")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_count_each_edit_and_each_swap_once() {
        assert_eq!(edit_distance("otter", "otter"), 0);
        assert_eq!(edit_distance("oter", "otter"), 1);
        assert_eq!(edit_distance("defualt", "default"), 1);
        assert_eq!(edit_distance("hss_m", "hs_m"), 1);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("ca", "abc"), 3);
    }

    #[test]
    fn suggests_only_what_is_close() {
        let keys = ["spectrum", "hs_m", "tp_s", "gamma"];
        assert_eq!(closest("hss_m", &keys), Some("hs_m"));
        assert_eq!(closest("HS_M", &keys), Some("hs_m"));
        assert_eq!(closest("tp", &keys), None);
        assert_eq!(closest("x", &["y", "z"]), None);
        assert_eq!(closest("colour", &keys), None);
        assert_eq!(closest("gamma", &keys), None);
        let vessels = vec!["otter".to_string(), "remus100".to_string()];
        assert_eq!(did_you_mean("oter", &vessels), "; did you mean 'otter'?");
        assert_eq!(did_you_mean("dinghy", &vessels), "");
        assert_eq!(
            hint_and_list("remus", &vessels, "the catalogue"),
            "; did you mean 'remus100'? (the catalogue: [otter, remus100])"
        );
        assert_eq!(
            hint_and_list("dinghy", &vessels, "the catalogue"),
            "; the catalogue: [otter, remus100]"
        );
    }

    #[test]
    fn numbers_read_back_and_drop_float_noise() {
        assert_eq!(number(80.0 * 9.81), "784.8");
        assert_eq!(number(0.1 + 0.2), "0.3");
        assert_eq!(number(100.0), "100");
        assert_eq!(number(-2.5), "-2.5");
        assert_eq!(number(1e200), "1e200");
        assert_eq!(number(1.0 / 3.0), "0.3333333333333333");
        assert_eq!(number(0.0), "0");
        assert_eq!(number(f64::INFINITY), ".inf");
        for x in [784.8, 0.1, 12.345, 1e-3, 6.02e23, 123456.789] {
            assert_eq!(number(x).parse::<f64>().unwrap(), x);
        }
        assert_eq!(flow_list(&["port", "starboard"]), "[port, starboard]");
        assert_eq!(numbers(&[1.0, 0.1 + 0.2, f64::NAN]), "[1, 0.3, .nan]");
        assert_eq!(rounded(101.73666550381692, 6), "101.737");
        assert_eq!(rounded(6.24132679298834e7, 6), "6.24133e7");
        assert_eq!(rounded(-15.000000000000002, 6), "-15");
        assert_eq!(count(1, "thruster"), "1 thruster");
        assert_eq!(count(2, "fin"), "2 fins");
    }
}
