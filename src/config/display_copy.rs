//! The pump definition as `gearpump check` prints it for a reader: the TOML text of
//! [`PumpDefinition::to_toml_string`] with every number the writer spelled out in full
//! digits (it writes 1e-300 as 0.000…1 with 300 digits) in exponent form, which reads back
//! to the same value, and every one-line text longer than [`ECHO_CHARS`] cut to its head
//! and length, as the messages echo text.
#![forbid(unsafe_code)]

use super::{clip_text, number, PumpDefinition, ECHO_CHARS};

/// Longest number kept as written (a double's shortest form has at most 17 significant
/// digits, so anything longer is padding of zeros).
const NUMBER_CHARS: usize = 24;

impl PumpDefinition {
    /// The definition as TOML for a reader (see the module).
    pub fn to_display_toml(&self) -> String {
        readable_toml(&self.to_toml_string())
    }
}

/// `text` (TOML) with long numbers in exponent form and long one-line strings cut.
pub fn readable_toml(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(c) = rest.chars().next() {
        let taken = if rest.starts_with("\"\"\"") || rest.starts_with("'''") {
            // Multi-line strings are kept as they are.
            let quote = &rest[..3];
            let end = rest[3..].find(quote).map_or(rest.len(), |i| i + 6);
            out.push_str(&rest[..end]);
            end
        } else if c == '"' || c == '\'' {
            let end = string_end(rest, c);
            out.push(c);
            out.push_str(&clip_string(&rest[1..end - 1], c));
            out.push(c);
            end
        } else if c == '#' {
            let end = rest.find('\n').unwrap_or(rest.len());
            out.push_str(&rest[..end]);
            end
        } else if c.is_ascii_digit() || c == '-' || c == '+' || c == '.' {
            let end = rest
                .find(|c: char| !(c.is_ascii_alphanumeric() || "+-._".contains(c)))
                .unwrap_or(rest.len());
            let token = &rest[..end];
            match token.parse::<f64>() {
                Ok(x) if token.len() > NUMBER_CHARS => out.push_str(&number(x)),
                _ => out.push_str(token),
            }
            end
        } else {
            out.push(c);
            c.len_utf8()
        };
        rest = &rest[taken..];
    }
    out
}

/// The byte index just past the closing quote of the one-line string that `s` opens.
fn string_end(s: &str, quote: char) -> usize {
    let mut escaped = false;
    for (i, c) in s.char_indices().skip(1) {
        match c {
            '\\' if quote == '"' && !escaped => escaped = true,
            c if c == quote && !escaped => return i + 1,
            _ => escaped = false,
        }
    }
    s.len()
}

/// A string's body, cut as the messages cut text; an escape sequence is not cut in two.
fn clip_string(body: &str, quote: char) -> String {
    if body.chars().count() <= ECHO_CHARS {
        return body.to_string();
    }
    let mut clipped = clip_text(body);
    if quote == '"' {
        let head: String = body.chars().take(ECHO_CHARS).collect();
        let trailing = head.chars().rev().take_while(|&c| c == '\\').count();
        if trailing % 2 == 1 {
            clipped = clipped.replacen(&head, &head[..head.len() - 1], 1);
        }
    }
    clipped
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_numbers_in_exponent_form_read_back_the_same_and_long_texts_are_cut() {
        let mut pump = PumpDefinition::reference();
        pump.gears.backlash_mm = 1e-300;
        pump.name = format!("a \\ \"b\" {}", "x".repeat(200_000));
        let text = pump.to_display_toml();
        assert!(text.contains("backlash_mm = 1e-300"), "{text}");
        assert!(!text.contains("0000000000"));
        assert!(
            text.lines().all(|l| l.len() < 200),
            "a line over 200 characters"
        );
        assert!(
            text.contains("characters)") && text.len() < 10_000,
            "{text}"
        );
        let back = PumpDefinition::from_toml_str(&text).unwrap();
        assert_eq!(back.gears.backlash_mm, 1e-300);
        // Everything else reads back as it was written.
        pump.name = back.name.clone();
        assert_eq!(back.to_toml_string(), pump.to_toml_string());
        // Ordinary numbers and comments stay as written.
        let plain = PumpDefinition::reference().to_toml_string();
        assert_eq!(readable_toml(&plain), plain);
    }
}
