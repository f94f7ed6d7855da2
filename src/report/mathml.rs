//! Presentation MathML of a printed line, from the reader's own tokens (`read::lex`), for the
//! HTML report: what the author wrote, laid out as a browser renders mathematics. It lays out
//! and never reads: a command it has no glyph for is shown as its LaTeX in `<mtext>`, and a
//! line that does not lex is shown as its source, so every equation has a non-empty box.
//! Tokens can be marked (the edit of a correction): a marked token is wrapped in
//! `<mrow class="edit">`.

use crate::read::lex::{Tok, Token, lex};

/// `<math display="block">` of `latex`; `marked[k]` marks the k-th token.
pub fn render(latex: &str, marked: &[bool]) -> String {
    let body = match lex(latex, 0) {
        Ok(toks) => {
            let mut r = Render { toks: &toks, src: latex, pos: 0, marked };
            let rows = r.rows();
            if rows.len() == 1 {
                rows.into_iter().next().unwrap_or_default()
            } else {
                let trs: String = rows.into_iter().map(|r| format!("<mtr><mtd>{r}</mtd></mtr>")).collect();
                format!("<mtable columnalign=\"left\">{trs}</mtable>")
            }
        }
        Err(_) => format!("<mtext>{}</mtext>", escape(latex)),
    };
    format!("<math display=\"block\"><mrow>{body}</mrow></math>")
}

/// Which tokens of `printed` and of `proposed` differ, by the longest common subsequence of
/// their texts (an edit is what the proposal adds, and what it takes away from the printed).
pub fn edit_marks(printed: &str, proposed: &str) -> (Vec<bool>, Vec<bool>) {
    let (Ok(a), Ok(b)) = (lex(printed, 0), lex(proposed, 0)) else { return (Vec::new(), Vec::new()) };
    let ta: Vec<&str> = a.iter().map(|t| &printed[t.span.start..t.span.end]).collect();
    let tb: Vec<&str> = b.iter().map(|t| &proposed[t.span.start..t.span.end]).collect();
    let (n, m) = (ta.len(), tb.len());
    let mut l = vec![vec![0usize; m + 1]; n + 1];
    for i in (0..n).rev() {
        for j in (0..m).rev() {
            l[i][j] = if ta[i] == tb[j] { l[i + 1][j + 1] + 1 } else { l[i + 1][j].max(l[i][j + 1]) };
        }
    }
    let (mut ma, mut mb) = (vec![true; n], vec![true; m]);
    let (mut i, mut j) = (0, 0);
    while i < n && j < m {
        if ta[i] == tb[j] {
            ma[i] = false;
            mb[j] = false;
            i += 1;
            j += 1;
        } else if l[i + 1][j] >= l[i][j + 1] {
            i += 1;
        } else {
            j += 1;
        }
    }
    (ma, mb)
}

pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

struct Render<'a> {
    toks: &'a [Token],
    src: &'a str,
    pos: usize,
    marked: &'a [bool],
}

const GREEK: [(&str, &str); 40] = [
    ("alpha", "α"),
    ("beta", "β"),
    ("gamma", "γ"),
    ("delta", "δ"),
    ("epsilon", "ϵ"),
    ("varepsilon", "ε"),
    ("zeta", "ζ"),
    ("eta", "η"),
    ("theta", "θ"),
    ("vartheta", "ϑ"),
    ("iota", "ι"),
    ("kappa", "κ"),
    ("lambda", "λ"),
    ("mu", "μ"),
    ("nu", "ν"),
    ("xi", "ξ"),
    ("pi", "π"),
    ("rho", "ρ"),
    ("sigma", "σ"),
    ("tau", "τ"),
    ("upsilon", "υ"),
    ("phi", "ϕ"),
    ("varphi", "φ"),
    ("chi", "χ"),
    ("psi", "ψ"),
    ("omega", "ω"),
    ("Gamma", "Γ"),
    ("Delta", "Δ"),
    ("Theta", "Θ"),
    ("Lambda", "Λ"),
    ("Xi", "Ξ"),
    ("Pi", "Π"),
    ("Sigma", "Σ"),
    ("Phi", "Φ"),
    ("Psi", "Ψ"),
    ("Omega", "Ω"),
    ("ell", "ℓ"),
    ("partial", "∂"),
    ("nabla", "∇"),
    ("infty", "∞"),
];

const OPERATORS: [(&str, &str); 14] = [
    ("cdot", "·"),
    ("times", "×"),
    ("pm", "±"),
    ("mp", "∓"),
    ("neq", "≠"),
    ("ne", "≠"),
    ("approx", "≈"),
    ("leq", "≤"),
    ("geq", "≥"),
    ("Box", "□"),
    ("square", "□"),
    ("to", "→"),
    ("rightarrow", "→"),
    ("propto", "∝"),
];

const FUNCTIONS: [&str; 9] = ["ln", "exp", "det", "log", "sin", "cos", "tan", "sinh", "cosh"];
const ACCENTS: [(&str, &str); 6] =
    [("tilde", "~"), ("hat", "^"), ("bar", "¯"), ("vec", "→"), ("dot", "˙"), ("ddot", "¨")];

impl Render<'_> {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos).map(|t| &t.tok)
    }

    fn text(&self, k: usize) -> &str {
        let s = self.toks[k].span;
        &self.src[s.start..s.end]
    }

    /// A leaf of token k, wrapped when the token is marked.
    fn leaf(&self, k: usize, ml: String) -> String {
        if self.marked.get(k).copied().unwrap_or(false) { format!("<mrow class=\"edit\">{ml}</mrow>") } else { ml }
    }

    /// The rows of the display (split at `\\`), each a sequence of atoms.
    fn rows(&mut self) -> Vec<String> {
        let mut rows = vec![String::new()];
        while self.pos < self.toks.len() {
            if matches!(self.peek(), Some(Tok::Newline)) {
                self.pos += 1;
                rows.push(String::new());
                continue;
            }
            let a = self.scripted();
            rows.last_mut().expect("one row at least").push_str(&a);
        }
        rows
    }

    /// Atoms up to the closing brace (consumed).
    fn group(&mut self) -> String {
        let mut out = String::new();
        while let Some(t) = self.peek() {
            if matches!(t, Tok::RBrace) {
                self.pos += 1;
                break;
            }
            out.push_str(&self.scripted());
        }
        format!("<mrow>{out}</mrow>")
    }

    /// A braced argument, or the next atom.
    fn argument(&mut self) -> String {
        if matches!(self.peek(), Some(Tok::LBrace)) {
            self.pos += 1;
            self.group()
        } else if self.pos < self.toks.len() {
            self.scripted()
        } else {
            "<mrow></mrow>".into()
        }
    }

    /// An atom with its scripts.
    fn scripted(&mut self) -> String {
        let big = matches!(self.peek(), Some(Tok::Cmd(c)) if c == "sum" || c == "prod");
        let base = self.atom();
        let (mut sub, mut sup) = (None, None);
        loop {
            match self.peek() {
                Some(Tok::Under) if sub.is_none() => {
                    self.pos += 1;
                    sub = Some(self.script());
                }
                Some(Tok::Caret) if sup.is_none() => {
                    self.pos += 1;
                    sup = Some(self.script());
                }
                _ => break,
            }
        }
        let (under, over, both) = if big { ("munder", "mover", "munderover") } else { ("msub", "msup", "msubsup") };
        match (sub, sup) {
            (None, None) => base,
            (Some(b), None) => format!("<{under}>{base}{b}</{under}>"),
            (None, Some(p)) => format!("<{over}>{base}{p}</{over}>"),
            (Some(b), Some(p)) => format!("<{both}>{base}{b}{p}</{both}>"),
        }
    }

    fn script(&mut self) -> String {
        if matches!(self.peek(), Some(Tok::LBrace)) {
            self.pos += 1;
            self.group()
        } else {
            self.atom()
        }
    }

    fn atom(&mut self) -> String {
        let k = self.pos;
        let Some(tok) = self.peek().cloned() else { return String::new() };
        self.pos += 1;
        let mo = |s: &str| format!("<mo>{}</mo>", escape(s));
        match tok {
            Tok::LBrace => self.group(),
            Tok::RBrace => String::new(),
            Tok::Letter('*') => self.leaf(k, mo("*")),
            Tok::Letter('\'') => self.leaf(k, mo("′")),
            Tok::Letter(c) => self.leaf(k, format!("<mi>{}</mi>", escape(&c.to_string()))),
            Tok::Num(_) => self.leaf(k, format!("<mn>{}</mn>", escape(self.text(k)))),
            Tok::Text(w) => self.leaf(k, format!("<mtext>{}</mtext>", escape(&w))),
            Tok::Amp => String::new(),
            Tok::Newline => String::new(),
            Tok::LCurly => self.leaf(k, mo("{")),
            Tok::RCurly => self.leaf(k, mo("}")),
            Tok::Define => self.leaf(k, mo("≡")),
            Tok::Minus => self.leaf(k, mo("−")),
            Tok::Eq | Tok::Plus | Tok::LParen | Tok::RParen | Tok::LBrack | Tok::RBrack | Tok::Bar | Tok::Comma => {
                let t = self.text(k).to_string();
                self.leaf(k, mo(&t))
            }
            Tok::Dot | Tok::Slash | Tok::Caret | Tok::Under => {
                let t = self.text(k).to_string();
                self.leaf(k, mo(&t))
            }
            Tok::Cmd(c) => self.command(k, &c),
        }
    }

    fn command(&mut self, k: usize, c: &str) -> String {
        if let Some((_, g)) = GREEK.iter().find(|(n, _)| *n == c) {
            let upright = g.chars().next().is_some_and(|ch| ch.is_uppercase()) || ["∂", "∇", "∞"].contains(g);
            let v = if upright { " mathvariant=\"normal\"" } else { "" };
            return self.leaf(k, format!("<mi{v}>{g}</mi>"));
        }
        if let Some((_, o)) = OPERATORS.iter().find(|(n, _)| *n == c) {
            return self.leaf(k, format!("<mo>{o}</mo>"));
        }
        if FUNCTIONS.contains(&c) {
            return self.leaf(k, format!("<mi mathvariant=\"normal\">{c}</mi>"));
        }
        if let Some((_, a)) = ACCENTS.iter().find(|(n, _)| *n == c) {
            let arg = self.argument();
            return format!("<mover accent=\"true\">{arg}<mo>{a}</mo></mover>");
        }
        match c {
            "frac" | "dfrac" | "tfrac" => {
                let num = self.argument();
                let den = self.argument();
                format!("<mfrac>{num}{den}</mfrac>")
            }
            "sqrt" => format!("<msqrt>{}</msqrt>", self.argument()),
            "mathbf" | "boldsymbol" | "bm" => format!("<mstyle mathvariant=\"bold\">{}</mstyle>", self.argument()),
            "mathrm" | "operatorname" | "textrm" => {
                format!("<mstyle mathvariant=\"normal\">{}</mstyle>", self.argument())
            }
            "mathcal" => format!("<mstyle mathvariant=\"script\">{}</mstyle>", self.argument()),
            "left" | "right" | "big" | "Big" | "bigg" | "Bigg" | "bigl" | "bigr" | "Bigl" | "Bigr" => {
                // The delimiter that follows (`.` is none).
                match self.peek() {
                    Some(Tok::Dot) => {
                        self.pos += 1;
                        String::new()
                    }
                    Some(_) => self.atom(),
                    None => String::new(),
                }
            }
            // `\begin{aligned}` … `\end{aligned}`: the rows are what is laid out.
            "begin" | "end" => {
                if matches!(self.peek(), Some(Tok::LBrace)) {
                    self.pos += 1;
                    self.group();
                }
                String::new()
            }
            "sum" => self.leaf(k, "<mo>∑</mo>".into()),
            "prod" => self.leaf(k, "<mo>∏</mo>".into()),
            "quad" => "<mspace width=\"1em\"/>".into(),
            "qquad" => "<mspace width=\"2em\"/>".into(),
            "langle" => self.leaf(k, "<mo>⟨</mo>".into()),
            "rangle" => self.leaf(k, "<mo>⟩</mo>".into()),
            "underbrace" => {
                let arg = self.argument();
                format!("<munder>{arg}<mo>⏟</mo></munder>")
            }
            _ => self.leaf(k, format!("<mtext>\\{}</mtext>", escape(c))),
        }
    }
}
