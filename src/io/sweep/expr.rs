//! A small arithmetic language over the columns of a run, for sweep metrics:
//! `sqrt(N^2 + E^2)`, `deg(wrap(psi - rad(60)))`, `abs(port_thrust * u)`.
//!
//! Grammar (usual precedence; `^` binds tighter than unary minus and is right-associative,
//! so `-x^2` is `-(x^2)` and `2^3^2` is `2^9`):
//! ```text
//! expr  := term (("+" | "-") term)*
//! term  := unary (("*" | "/") unary)*
//! unary := "-" unary | power
//! power := atom ("^" unary)?
//! atom  := NUMBER | NAME | NAME "(" expr ("," expr)* ")" | "(" expr ")"
//! ```
//! A NAME is a column (`[A-Za-z_][A-Za-z0-9_]*`, or any text between backticks) or the
//! constant `pi`. Functions: sqrt abs sin cos tan asin acos atan exp ln log10 (one argument),
//! atan2(y, x), hypot(a, b), min(a, b), max(a, b), wrap(a) (an angle to [-pi, pi)),
//! deg(a) (rad to deg), rad(a) (deg to rad).

/// A compiled expression: a stack program over the columns of one row.
#[derive(Clone, Debug)]
pub struct Expr {
    ops: Vec<Op>,
    /// The text it was compiled from.
    pub text: String,
}

#[derive(Clone, Copy, Debug)]
enum Op {
    Const(f64),
    Column(usize),
    Neg,
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    F1(fn(f64) -> f64),
    F2(fn(f64, f64) -> f64),
}

type Function1 = (&'static str, fn(f64) -> f64);
type Function2 = (&'static str, fn(f64, f64) -> f64);

const FUNCTIONS_1: [Function1; 14] = [
    ("sqrt", f64::sqrt),
    ("abs", f64::abs),
    ("sin", f64::sin),
    ("cos", f64::cos),
    ("tan", f64::tan),
    ("asin", f64::asin),
    ("acos", f64::acos),
    ("atan", f64::atan),
    ("exp", f64::exp),
    ("ln", f64::ln),
    ("log10", f64::log10),
    ("wrap", wrap_pi),
    ("deg", f64::to_degrees),
    ("rad", f64::to_radians),
];
const FUNCTIONS_2: [Function2; 4] = [
    ("atan2", f64::atan2),
    ("hypot", f64::hypot),
    ("min", f64::min),
    ("max", f64::max),
];

/// An angle in [-pi, pi).
fn wrap_pi(a: f64) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    (a + std::f64::consts::PI).rem_euclid(two_pi) - std::f64::consts::PI
}

#[derive(Clone, Debug, PartialEq)]
enum Token {
    Number(f64),
    Name(String),
    Sym(char),
}

/// Tokens with their 1-based character positions.
fn tokenize(text: &str) -> Result<Vec<(Token, usize)>, String> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let at = i + 1;
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_digit()
            || (c == '.' && chars.get(i + 1).is_some_and(char::is_ascii_digit))
        {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_digit() || chars[i] == '.') {
                i += 1;
            }
            // An exponent: 1e-3, 2.5E+4.
            if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
                let mut j = i + 1;
                if j < chars.len() && (chars[j] == '+' || chars[j] == '-') {
                    j += 1;
                }
                if j < chars.len() && chars[j].is_ascii_digit() {
                    i = j;
                    while i < chars.len() && chars[i].is_ascii_digit() {
                        i += 1;
                    }
                }
            }
            let s: String = chars[start..i].iter().collect();
            let v: f64 = s
                .parse()
                .map_err(|_| format!("at character {at}: `{s}` is not a number"))?;
            out.push((Token::Number(v), at));
        } else if c.is_ascii_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            out.push((Token::Name(chars[start..i].iter().collect()), at));
        } else if c == '`' {
            let end = chars[i + 1..]
                .iter()
                .position(|&c| c == '`')
                .ok_or_else(|| format!("at character {at}: a backtick name is not closed"))?;
            out.push((Token::Name(chars[i + 1..i + 1 + end].iter().collect()), at));
            i += end + 2;
        } else if "+-*/^(),".contains(c) {
            out.push((Token::Sym(c), at));
            i += 1;
        } else {
            return Err(format!("at character {at}: unexpected `{c}`"));
        }
    }
    Ok(out)
}

struct Parser<'a> {
    tokens: Vec<(Token, usize)>,
    pos: usize,
    columns: &'a [String],
    ops: Vec<Op>,
    end: usize,
}

impl Parser<'_> {
    fn peek(&self) -> Option<&Token> {
        self.tokens.get(self.pos).map(|(t, _)| t)
    }
    fn at(&self) -> usize {
        self.tokens.get(self.pos).map_or(self.end, |(_, p)| *p)
    }
    fn eat(&mut self, c: char) -> bool {
        if self.peek() == Some(&Token::Sym(c)) {
            self.pos += 1;
            true
        } else {
            false
        }
    }
    fn expect(&mut self, c: char) -> Result<(), String> {
        if self.eat(c) {
            Ok(())
        } else {
            Err(format!(
                "at character {}: expected `{c}`{}",
                self.at(),
                self.found()
            ))
        }
    }
    fn found(&self) -> String {
        match self.peek() {
            None => ", found the end".into(),
            Some(Token::Number(v)) => format!(", found {v}"),
            Some(Token::Name(n)) => format!(", found `{n}`"),
            Some(Token::Sym(c)) => format!(", found `{c}`"),
        }
    }
    fn expr(&mut self) -> Result<(), String> {
        self.term()?;
        loop {
            if self.eat('+') {
                self.term()?;
                self.ops.push(Op::Add);
            } else if self.eat('-') {
                self.term()?;
                self.ops.push(Op::Sub);
            } else {
                return Ok(());
            }
        }
    }
    fn term(&mut self) -> Result<(), String> {
        self.unary()?;
        loop {
            if self.eat('*') {
                self.unary()?;
                self.ops.push(Op::Mul);
            } else if self.eat('/') {
                self.unary()?;
                self.ops.push(Op::Div);
            } else {
                return Ok(());
            }
        }
    }
    fn unary(&mut self) -> Result<(), String> {
        if self.eat('-') {
            self.unary()?;
            self.ops.push(Op::Neg);
            Ok(())
        } else {
            self.eat('+');
            self.power()
        }
    }
    fn power(&mut self) -> Result<(), String> {
        self.atom()?;
        if self.eat('^') {
            self.unary()?;
            self.ops.push(Op::Pow);
        }
        Ok(())
    }
    fn atom(&mut self) -> Result<(), String> {
        let at = self.at();
        match self.peek().cloned() {
            Some(Token::Number(v)) => {
                self.pos += 1;
                self.ops.push(Op::Const(v));
                Ok(())
            }
            Some(Token::Sym('(')) => {
                self.pos += 1;
                self.expr()?;
                self.expect(')')
            }
            Some(Token::Name(name)) => {
                self.pos += 1;
                if self.eat('(') {
                    let mut n = 1;
                    self.expr()?;
                    while self.eat(',') {
                        self.expr()?;
                        n += 1;
                    }
                    self.expect(')')?;
                    let op = match n {
                        1 => FUNCTIONS_1
                            .iter()
                            .find(|(f, _)| *f == name)
                            .map(|(_, f)| Op::F1(*f)),
                        2 => FUNCTIONS_2
                            .iter()
                            .find(|(f, _)| *f == name)
                            .map(|(_, f)| Op::F2(*f)),
                        _ => None,
                    };
                    return match op {
                        Some(op) => {
                            self.ops.push(op);
                            Ok(())
                        }
                        None => Err(format!(
                            "at character {at}: no function `{name}` of {n} argument(s); there are {} of one and {} of two",
                            FUNCTIONS_1.map(|(f, _)| f).join(", "),
                            FUNCTIONS_2.map(|(f, _)| f).join(", ")
                        )),
                    };
                }
                if let Some(i) = self.columns.iter().position(|c| *c == name) {
                    self.ops.push(Op::Column(i));
                } else if name == "pi" {
                    self.ops.push(Op::Const(std::f64::consts::PI));
                } else {
                    return Err(format!(
                        "at character {at}: no column `{name}`{}",
                        crate::config::text::hint_and_list(&name, self.columns, "the columns")
                    ));
                }
                Ok(())
            }
            _ => Err(format!(
                "at character {at}: expected a number, a column, a function or `(`{}",
                self.found()
            )),
        }
    }
}

impl Expr {
    /// Compile `text` against these column names.
    pub fn compile(text: &str, columns: &[String]) -> Result<Expr, String> {
        let tokens = tokenize(text)?;
        if tokens.is_empty() {
            return Err("the expression is empty".into());
        }
        let mut p = Parser {
            tokens,
            pos: 0,
            columns,
            ops: Vec::new(),
            end: text.chars().count() + 1,
        };
        p.expr()?;
        if p.pos < p.tokens.len() {
            return Err(format!(
                "at character {}: expected an operator or the end{}",
                p.at(),
                p.found()
            ));
        }
        Ok(Expr {
            ops: p.ops,
            text: text.to_string(),
        })
    }

    /// The value on one row (`row[i]` is column i); `stack` is scratch space.
    pub fn eval(&self, row: &[f64], stack: &mut Vec<f64>) -> f64 {
        stack.clear();
        for op in &self.ops {
            let v = match *op {
                Op::Const(v) => v,
                Op::Column(i) => row[i],
                Op::Neg => -stack.pop().unwrap_or(f64::NAN),
                Op::F1(f) => f(stack.pop().unwrap_or(f64::NAN)),
                binary => {
                    let b = stack.pop().unwrap_or(f64::NAN);
                    let a = stack.pop().unwrap_or(f64::NAN);
                    match binary {
                        Op::Add => a + b,
                        Op::Sub => a - b,
                        Op::Mul => a * b,
                        Op::Div => a / b,
                        Op::Pow => a.powf(b),
                        Op::F2(f) => f(a, b),
                        _ => unreachable!(),
                    }
                }
            };
            stack.push(v);
        }
        stack.pop().unwrap_or(f64::NAN)
    }

    /// The column indices the expression reads.
    pub fn columns_read(&self) -> Vec<usize> {
        self.ops
            .iter()
            .filter_map(|op| match op {
                Op::Column(i) => Some(*i),
                _ => None,
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cols() -> Vec<String> {
        ["t", "N", "E", "psi"]
            .iter()
            .map(|s| s.to_string())
            .collect()
    }
    fn value(text: &str, row: &[f64]) -> f64 {
        Expr::compile(text, &cols())
            .unwrap()
            .eval(row, &mut Vec::new())
    }

    #[test]
    fn precedence_and_functions() {
        let row = [1.0, 3.0, 4.0, 7.0];
        assert_eq!(value("sqrt(N^2+E^2)", &row), 5.0);
        assert_eq!(value("-N^2", &row), -9.0);
        assert_eq!(value("2^3^2", &row), 512.0);
        assert_eq!(value("N - E - t", &row), -2.0);
        assert_eq!(value("N / E * 8", &row), 6.0);
        assert_eq!(value("hypot(N, E) + max(t, -1e1)", &row), 6.0);
        assert_eq!(value("`N` * 2.5e-1", &row), 0.75);
        assert!((value("wrap(psi)", &row) - (7.0 - 2.0 * std::f64::consts::PI)).abs() < 1e-15);
        assert!((value("deg(pi)", &row) - 180.0).abs() < 1e-12);
    }

    #[test]
    fn errors_say_where_and_what() {
        let e = |t: &str| Expr::compile(t, &cols()).unwrap_err();
        assert!(
            e("sqrt(N^2+E^2").contains("expected `)`"),
            "{}",
            e("sqrt(N^2+E^2")
        );
        assert!(e("N + Q").contains("at character 5: no column `Q`"));
        assert!(e("foo(N)").contains("no function `foo`"));
        assert!(e("N E").contains("expected an operator"));
        assert!(e("N $ E").contains("unexpected `$`"));
        assert!(e("").contains("empty"));
        assert!(e("N +").contains("found the end"));
    }
}
