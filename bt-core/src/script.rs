//! BehaviorTree.CPP 4's scripting language, the subset trees use: statements separated
//! by `;`, assignment (`:=` creates, `=` needs an existing entry, `+= -= *= /=`),
//! arithmetic (`+ - * /`), comparison (`== != < <= > >=`), `&&`, `||`, `!`, unary `-`,
//! `cond ? a : b`, string concatenation `..`, numbers (`42`, `0x1f`, `1.5e2`), strings in
//! single quotes, `true` / `false`, and blackboard entries by name (`@name`: the root's).
//! Anything else (bitwise operators, `%`, enums) is refused when the tree loads.
//!
//! Results follow BT.CPP: literals keep their type, arithmetic and comparisons give
//! doubles (1.0 for true), and an entry keeps the type it was created with.

use crate::blackboard::{Blackboard, Layout, Value};

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(Value),
    Str(String),
    Ident(String),
    Op(&'static str),
}

const OPS: &[&str] = &[
    ":=", "+=", "-=", "*=", "/=", "==", "!=", "<=", ">=", "&&", "||", "..", "=", "<", ">", "+",
    "-", "*", "/", "!", "?", ":", "(", ")", ";",
];

fn lex(code: &str) -> Result<Vec<Tok>, String> {
    let mut out = Vec::new();
    let b = code.as_bytes();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c.is_ascii_whitespace() {
            i += 1;
        } else if c.is_ascii_digit() || (c == b'.' && b.get(i + 1).is_some_and(u8::is_ascii_digit))
        {
            let start = i;
            if c == b'0' && matches!(b.get(i + 1), Some(b'x' | b'X')) {
                i += 2;
                while i < b.len() && b[i].is_ascii_hexdigit() {
                    i += 1;
                }
                let v = i64::from_str_radix(&code[start + 2..i], 16)
                    .map_err(|_| format!("bad hexadecimal number '{}'", &code[start..i]))?;
                out.push(Tok::Num(Value::Int(v)));
                continue;
            }
            let mut real = false;
            while i < b.len() {
                match b[i] {
                    b'0'..=b'9' => i += 1,
                    b'.' if b.get(i + 1) != Some(&b'.') && !real => {
                        real = true;
                        i += 1;
                    }
                    b'e' | b'E' => {
                        real = true;
                        i += 1;
                        if matches!(b.get(i), Some(b'+' | b'-')) {
                            i += 1;
                        }
                    }
                    _ => break,
                }
            }
            let text = &code[start..i];
            out.push(Tok::Num(if real {
                Value::Double(text.parse().map_err(|_| format!("bad number '{text}'"))?)
            } else {
                Value::Int(text.parse().map_err(|_| format!("bad number '{text}'"))?)
            }));
        } else if c.is_ascii_alphabetic() || c == b'_' || c == b'@' {
            let start = i;
            i += 1;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            out.push(Tok::Ident(code[start..i].to_string()));
        } else if c == b'\'' {
            let end = code[i + 1..]
                .find('\'')
                .ok_or("a string without its closing quote")?;
            out.push(Tok::Str(code[i + 1..i + 1 + end].to_string()));
            i += end + 2;
        } else if let Some(op) = OPS.iter().find(|op| code[i..].starts_with(**op)) {
            out.push(Tok::Op(op));
            i += op.len();
        } else {
            let ch = code[i..].chars().next().unwrap_or('?');
            return Err(format!("'{ch}' is not part of the supported script syntax"));
        }
    }
    Ok(out)
}

#[derive(Debug, Clone)]
enum Expr {
    Lit(Value),
    Var(String),
    Not(Box<Expr>),
    Neg(Box<Expr>),
    Bin(&'static str, Box<Expr>, Box<Expr>),
    Cond(Box<Expr>, Box<Expr>, Box<Expr>),
}

#[derive(Debug, Clone)]
enum Stmt {
    Assign(String, &'static str, Expr),
    Expr(Expr),
}

/// A parsed script, ready to run against a blackboard.
#[derive(Debug, Clone)]
pub(crate) struct Script {
    statements: Vec<Stmt>,
}

struct Parser {
    toks: Vec<Tok>,
    at: usize,
}

impl Parser {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.at)
    }
    fn eat(&mut self, op: &str) -> bool {
        if matches!(self.peek(), Some(Tok::Op(o)) if *o == op) {
            self.at += 1;
            true
        } else {
            false
        }
    }
    fn op_in(&mut self, ops: &[&'static str]) -> Option<&'static str> {
        match self.peek() {
            Some(Tok::Op(o)) if ops.contains(o) => {
                let o = *o;
                self.at += 1;
                Some(o)
            }
            _ => None,
        }
    }
    fn statement(&mut self) -> Result<Stmt, String> {
        if let (Some(Tok::Ident(name)), Some(Tok::Op(op))) =
            (self.toks.get(self.at), self.toks.get(self.at + 1))
        {
            if matches!(*op, ":=" | "=" | "+=" | "-=" | "*=" | "/=") {
                let (name, op) = (name.clone(), *op);
                self.at += 2;
                return Ok(Stmt::Assign(name, op, self.expr()?));
            }
        }
        Ok(Stmt::Expr(self.expr()?))
    }
    fn expr(&mut self) -> Result<Expr, String> {
        let c = self.binary(0)?;
        if self.eat("?") {
            let a = self.expr()?;
            if !self.eat(":") {
                return Err("'?' without its ':'".into());
            }
            let b = self.expr()?;
            return Ok(Expr::Cond(Box::new(c), Box::new(a), Box::new(b)));
        }
        Ok(c)
    }
    fn binary(&mut self, level: usize) -> Result<Expr, String> {
        const LEVELS: &[&[&str]] = &[
            &["||"],
            &["&&"],
            &["==", "!=", "<", "<=", ">", ">="],
            &[".."],
            &["+", "-"],
            &["*", "/"],
        ];
        if level == LEVELS.len() {
            return self.unary();
        }
        let mut lhs = self.binary(level + 1)?;
        while let Some(op) = self.op_in(LEVELS[level]) {
            let rhs = self.binary(level + 1)?;
            lhs = Expr::Bin(op, Box::new(lhs), Box::new(rhs));
        }
        Ok(lhs)
    }
    fn unary(&mut self) -> Result<Expr, String> {
        if self.eat("!") {
            return Ok(Expr::Not(Box::new(self.unary()?)));
        }
        if self.eat("-") {
            return Ok(Expr::Neg(Box::new(self.unary()?)));
        }
        match self.toks.get(self.at).cloned() {
            Some(Tok::Num(v)) => {
                self.at += 1;
                Ok(Expr::Lit(v))
            }
            Some(Tok::Str(s)) => {
                self.at += 1;
                Ok(Expr::Lit(Value::Str(s)))
            }
            Some(Tok::Ident(name)) => {
                self.at += 1;
                Ok(match name.as_str() {
                    "true" => Expr::Lit(Value::Bool(true)),
                    "false" => Expr::Lit(Value::Bool(false)),
                    _ => Expr::Var(name),
                })
            }
            Some(Tok::Op("(")) => {
                self.at += 1;
                let e = self.expr()?;
                if !self.eat(")") {
                    return Err("'(' without its ')'".into());
                }
                Ok(e)
            }
            Some(t) => Err(format!("unexpected {t:?}")),
            None => Err("the script ends early".into()),
        }
    }
}

/// Deepest expression nesting accepted (a parser recursion bound).
const MAX_DEPTH: usize = 64;

impl Script {
    /// Parses `code`; any syntax outside the supported subset is an error.
    pub(crate) fn parse(code: &str) -> Result<Script, String> {
        let toks = lex(code)?;
        let depth = toks
            .iter()
            .filter(|t| matches!(t, Tok::Op("(" | "!" | "-" | "?")))
            .count();
        if depth > MAX_DEPTH {
            return Err(format!("more than {MAX_DEPTH} nested operators"));
        }
        let mut p = Parser { toks, at: 0 };
        let mut statements = Vec::new();
        while p.peek().is_some() {
            if p.eat(";") {
                continue;
            }
            statements.push(p.statement()?);
            if p.peek().is_some() && !p.eat(";") {
                return Err(format!(
                    "unexpected {:?} after a statement",
                    p.peek().cloned().unwrap_or(Tok::Op(";"))
                ));
            }
        }
        if statements.is_empty() {
            return Err("an empty script".into());
        }
        Ok(Script { statements })
    }

    /// Runs the script in `scope`; the value of its last statement.
    pub(crate) fn run(
        &self,
        layout: &Layout,
        scope: usize,
        bb: &mut Blackboard,
    ) -> Result<Value, String> {
        let mut last = Value::Bool(true);
        for s in &self.statements {
            last = match s {
                Stmt::Expr(e) => eval(e, layout, scope, bb)?,
                Stmt::Assign(name, op, e) => {
                    let rhs = eval(e, layout, scope, bb)?;
                    let value = match *op {
                        ":=" => rhs,
                        "=" => {
                            if layout.value(bb, scope, name).is_none() {
                                return Err(format!(
                                    "'{name}' is not on the blackboard (create it with :=)"
                                ));
                            }
                            rhs
                        }
                        compound => {
                            let old = layout
                                .value(bb, scope, name)
                                .ok_or_else(|| format!("'{name}' is not on the blackboard"))?;
                            arithmetic(&compound[..1], &old, &rhs)?
                        }
                    };
                    layout.set_value(bb, scope, name, value.clone())?;
                    value
                }
            };
        }
        Ok(last)
    }

    /// Runs the script and reads its result as a condition.
    pub(crate) fn test(
        &self,
        layout: &Layout,
        scope: usize,
        bb: &mut Blackboard,
    ) -> Result<bool, String> {
        truthy(&self.run(layout, scope, bb)?)
    }
}

fn truthy(v: &Value) -> Result<bool, String> {
    match v {
        Value::Str(s) => match s.as_str() {
            "true" => Ok(true),
            "false" => Ok(false),
            _ => s
                .trim()
                .parse::<f64>()
                .map(|x| x != 0.0)
                .map_err(|_| format!("'{s}' is not a boolean")),
        },
        v => Ok(v.as_f64().unwrap_or(0.0) != 0.0),
    }
}

fn number(v: &Value) -> Result<f64, String> {
    match v {
        Value::Str(s) => Err(format!("'{s}' is text, not a number")),
        v => Ok(v.as_f64().unwrap_or(f64::NAN)),
    }
}

fn arithmetic(op: &str, a: &Value, b: &Value) -> Result<Value, String> {
    let (x, y) = (number(a)?, number(b)?);
    Ok(Value::Double(match op {
        "+" => x + y,
        "-" => x - y,
        "*" => x * y,
        _ => x / y,
    }))
}

fn flag(b: bool) -> Value {
    Value::Double(if b { 1.0 } else { 0.0 })
}

fn compare(op: &str, a: &Value, b: &Value) -> Result<Value, String> {
    use std::cmp::Ordering;
    let ord = match (a, b) {
        (Value::Str(x), Value::Str(y)) => Some(x.cmp(y)),
        // Text against a number: the text is read as a number (BT.CPP's conversion).
        (Value::Str(s), n) | (n, Value::Str(s)) => {
            let t = s
                .trim()
                .parse::<f64>()
                .map_err(|_| format!("cannot compare '{s}' with a number"))?;
            let n = n.as_f64().unwrap_or(f64::NAN);
            let (x, y) = if matches!(a, Value::Str(_)) {
                (t, n)
            } else {
                (n, t)
            };
            x.partial_cmp(&y)
        }
        _ => number(a)?.partial_cmp(&number(b)?),
    };
    Ok(flag(match op {
        "==" => ord == Some(Ordering::Equal),
        "!=" => ord != Some(Ordering::Equal),
        "<" => ord == Some(Ordering::Less),
        "<=" => matches!(ord, Some(Ordering::Less | Ordering::Equal)),
        ">" => ord == Some(Ordering::Greater),
        _ => matches!(ord, Some(Ordering::Greater | Ordering::Equal)),
    }))
}

fn eval(e: &Expr, layout: &Layout, scope: usize, bb: &mut Blackboard) -> Result<Value, String> {
    Ok(match e {
        Expr::Lit(v) => v.clone(),
        Expr::Var(name) => layout
            .value(bb, scope, name)
            .ok_or_else(|| format!("'{name}' is not on the blackboard"))?,
        Expr::Not(x) => flag(!truthy(&eval(x, layout, scope, bb)?)?),
        Expr::Neg(x) => Value::Double(-number(&eval(x, layout, scope, bb)?)?),
        Expr::Cond(c, a, b) => {
            if truthy(&eval(c, layout, scope, bb)?)? {
                eval(a, layout, scope, bb)?
            } else {
                eval(b, layout, scope, bb)?
            }
        }
        Expr::Bin(op, a, b) => {
            let x = eval(a, layout, scope, bb)?;
            match *op {
                "&&" => flag(truthy(&x)? && truthy(&eval(b, layout, scope, bb)?)?),
                "||" => flag(truthy(&x)? || truthy(&eval(b, layout, scope, bb)?)?),
                _ => {
                    let y = eval(b, layout, scope, bb)?;
                    match *op {
                        ".." => Value::Str(x.to_text() + &y.to_text()),
                        "+" | "-" | "*" | "/" => arithmetic(op, &x, &y)?,
                        cmp => compare(cmp, &x, &y)?,
                    }
                }
            }
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(code: &str) -> (Result<Value, String>, Blackboard) {
        let layout = Layout {
            scopes: vec![Default::default()],
        };
        let mut bb = Blackboard::new();
        let r = Script::parse(code).and_then(|s| s.run(&layout, 0, &mut bb));
        (r, bb)
    }

    #[test]
    fn values_have_btcpp_types() {
        let (_, bb) = run("x := 7; y := x * 2 + 1; s := 'hi' .. ' there'; t := true; n := !t");
        assert_eq!(bb.value("x"), Some(Value::Int(7)));
        assert_eq!(bb.value("y"), Some(Value::Double(15.0)));
        assert_eq!(bb.value("s"), Some(Value::Str("hi there".into())));
        assert_eq!(bb.value("t"), Some(Value::Bool(true)));
        assert_eq!(bb.value("n"), Some(Value::Double(0.0)));
        // Compound assignment keeps the entry's int type.
        let (_, bb) = run("x := 1; x += 2; x *= 3");
        assert_eq!(bb.value("x"), Some(Value::Int(9)));
        let (_, bb) = run("x := 2 > 1 ? 10 : 20; h := 0x10; e := 1.5e2; q := 7 / 2");
        assert_eq!(bb.value("x"), Some(Value::Int(10)));
        assert_eq!(bb.value("h"), Some(Value::Int(16)));
        assert_eq!(bb.value("e"), Some(Value::Double(150.0)));
        assert_eq!(bb.value("q"), Some(Value::Double(3.5)));
    }

    #[test]
    fn errors_are_reported_not_panicked() {
        for code in [
            "x = 5",
            "x := 5; x = 'a'",
            "x := '3' + 1",
            "y := zz == 1",
            "x := 5 % 2",
            "x := 1 & 3",
            "(",
            "x := ",
            "'open",
            "",
        ] {
            assert!(run(code).0.is_err(), "{code}");
        }
        let deep = format!("x := {}1{}", "(".repeat(1000), ")".repeat(1000));
        assert!(run(&deep).0.is_err());
    }

    #[test]
    fn logic_and_comparison() {
        assert_eq!(run("3 > 2 && 1 == 1").0, Ok(Value::Double(1.0)));
        assert_eq!(run("'a' == 'a' || false").0, Ok(Value::Double(1.0)));
        assert_eq!(run("v := '42'; v == 42").0, Ok(Value::Double(1.0)));
        assert_eq!(run("-3 + 1").0, Ok(Value::Double(-2.0)));
    }
}
