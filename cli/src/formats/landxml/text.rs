//! Line numbers of byte offsets, and the whitespace-separated numbers of an element's
//! text, each with its offset.

/// Finds the line of a byte offset, counting newlines incrementally from the last offset
/// asked for (forwards or backwards), so that a pass through the file is linear.
pub struct Lines<'a> {
    text: &'a str,
    pos: usize,
    line: usize,
}

impl<'a> Lines<'a> {
    /// Lines of `text`, starting at line 1.
    pub fn new(text: &'a str) -> Self {
        Lines {
            text,
            pos: 0,
            line: 1,
        }
    }

    /// The 1-based line of byte `offset` (clamped to the text).
    pub fn at(&mut self, offset: usize) -> usize {
        let bytes = self.text.as_bytes();
        let offset = offset.min(bytes.len());
        let newlines = |a: usize, b: usize| {
            bytes
                .get(a..b)
                .map_or(0, |s| s.iter().filter(|&&c| c == b'\n').count())
        };
        if offset >= self.pos {
            self.line += newlines(self.pos, offset);
        } else {
            self.line -= newlines(offset, self.pos);
        }
        self.pos = offset;
        self.line
    }
}

/// A whitespace-separated token of a text and its byte offset in it.
pub fn tokens(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.split(|c: char| c.is_ascii_whitespace())
        .scan(0usize, |at, tok| {
            let start = *at;
            *at += tok.len() + 1;
            Some((start, tok))
        })
        .filter(|(_, tok)| !tok.is_empty())
}

/// A finite number, or why the token is not one.
pub fn number(tok: &str) -> std::result::Result<f64, String> {
    match tok.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(format!("{tok:?} is not a finite number")),
        Err(_) => Err(format!("{tok:?} is not a number")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_forwards_and_back() {
        let text = "a\nb\n\nc";
        let mut l = Lines::new(text);
        assert_eq!(l.at(0), 1);
        assert_eq!(l.at(6), 4);
        assert_eq!(l.at(2), 2);
        assert_eq!(l.at(99), 4);
    }

    #[test]
    fn tokens_with_offsets() {
        let t: Vec<(usize, &str)> = tokens("  1.5 2\n\t-3 ").collect();
        assert_eq!(t, vec![(2, "1.5"), (6, "2"), (9, "-3")]);
        assert!(number("1e3").is_ok());
        assert!(number("NaN").is_err());
        assert!(number("x").is_err());
    }
}
