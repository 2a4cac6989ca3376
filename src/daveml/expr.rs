//! MathML-2 content markup, as DAVE-ML's `<calculation>` uses it, compiled to expressions
//! over variable indices. Evaluation is a walk of the tree: no allocation, no name lookup.

use roxmltree::Node;

use super::Ctx;
use crate::error::Result;
use crate::math::f;

/// Deepest nesting of `<apply>` a calculation may have (far beyond any real model, and
/// shallow enough that a hostile file cannot exhaust the stack).
const MAX_DEPTH: usize = 200;

/// One-argument functions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum F1 {
    Neg,
    Abs,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Sinh,
    Cosh,
    Tanh,
    Exp,
    Ln,
    Log10,
    Sqrt,
    Floor,
    Ceil,
    Not,
}

/// Two-argument functions and relations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum F2 {
    Sub,
    Div,
    Pow,
    Atan2,
    Rem,
    Quotient,
    Log,
    Root,
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
}

/// Functions of any number of arguments.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Fn {
    Add,
    Mul,
    Min,
    Max,
    And,
    Or,
    Xor,
}

/// A compiled expression.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Expr {
    Const(f64),
    Var(usize),
    F1(F1, Box<Expr>),
    F2(F2, Box<Expr>, Box<Expr>),
    Fn(Fn, Vec<Expr>),
    /// `(value, condition)` pieces, then the `otherwise` value. No true piece and no
    /// `otherwise` is NaN, which the simulation reports as a model fault naming the variable.
    Piecewise(Vec<(Expr, Expr)>, Option<Box<Expr>>),
}

fn truth(b: bool) -> f64 {
    if b {
        1.0
    } else {
        0.0
    }
}

/// A logical result: NaN when an operand is (`unknown`), else the truth of `value`.
fn logic(unknown: bool, value: impl FnOnce() -> bool) -> f64 {
    if unknown {
        f64::NAN
    } else {
        truth(value())
    }
}

/// `f(a, b)`, or NaN when either is NaN (`f64::min` and `max` drop a NaN argument, which
/// would hide a fault).
fn nan_in_nan_out(a: f64, b: f64, f: fn(f64, f64) -> f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        f(a, b)
    }
}

/// MathML truth of a number: non-zero and not NaN.
#[inline]
fn holds(x: f64) -> bool {
    x != 0.0 && !x.is_nan()
}

impl Expr {
    /// Value, reading variables from `v`.
    pub(crate) fn eval(&self, v: &[f64]) -> f64 {
        match self {
            Self::Const(c) => *c,
            Self::Var(i) => v[*i],
            Self::F1(op, a) => {
                let x = a.eval(v);
                match op {
                    F1::Neg => -x,
                    F1::Abs => x.abs(),
                    F1::Sin => f::sin(x),
                    F1::Cos => f::cos(x),
                    F1::Tan => f::tan(x),
                    F1::Asin => f::asin(x),
                    F1::Acos => libm::acos(x),
                    F1::Atan => f::atan(x),
                    F1::Sinh => libm::sinh(x),
                    F1::Cosh => libm::cosh(x),
                    F1::Tanh => libm::tanh(x),
                    F1::Exp => f::exp(x),
                    F1::Ln => f::log(x),
                    F1::Log10 => libm::log10(x),
                    F1::Sqrt => f::sqrt(x),
                    F1::Floor => libm::floor(x),
                    F1::Ceil => libm::ceil(x),
                    F1::Not => logic(x.is_nan(), || !holds(x)),
                }
            }
            Self::F2(op, a, b) => {
                let (x, y) = (a.eval(v), b.eval(v));
                let unknown = x.is_nan() || y.is_nan();
                match op {
                    F2::Sub => x - y,
                    F2::Div => x / y,
                    F2::Pow => f::pow(x, y),
                    F2::Atan2 => f::atan2(x, y),
                    F2::Rem => libm::fmod(x, y),
                    F2::Quotient => libm::trunc(x / y),
                    // (log base, argument) as MathML writes `<log/><logbase>b</logbase> x`.
                    F2::Log => f::log(y) / f::log(x),
                    // (degree, argument) as `<root/><degree>n</degree> x`.
                    // An odd whole degree has the real root of a negative number.
                    F2::Root if y < 0.0 && x.fract() == 0.0 && x % 2.0 != 0.0 => -f::pow(-y, 1.0 / x),
                    F2::Root => f::pow(y, 1.0 / x),
                    // A comparison with NaN is NaN, not false: a fault stays visible.
                    F2::Lt => logic(unknown, || x < y),
                    F2::Le => logic(unknown, || x <= y),
                    F2::Gt => logic(unknown, || x > y),
                    F2::Ge => logic(unknown, || x >= y),
                    F2::Eq => logic(unknown, || x == y),
                    F2::Ne => logic(unknown, || x != y),
                }
            }
            Self::Fn(op, args) => match op {
                Fn::Add => args.iter().map(|a| a.eval(v)).sum(),
                Fn::Mul => args.iter().map(|a| a.eval(v)).product(),
                Fn::Min => args
                    .iter()
                    .map(|a| a.eval(v))
                    .fold(f64::INFINITY, |m, x| nan_in_nan_out(m, x, f64::min)),
                Fn::Max => args
                    .iter()
                    .map(|a| a.eval(v))
                    .fold(f64::NEG_INFINITY, |m, x| nan_in_nan_out(m, x, f64::max)),
                Fn::And | Fn::Or | Fn::Xor => {
                    let (mut n, mut true_count) = (0, 0);
                    for a in args {
                        let x = a.eval(v);
                        if x.is_nan() {
                            return f64::NAN;
                        }
                        n += 1;
                        true_count += usize::from(holds(x));
                    }
                    truth(match op {
                        Fn::And => true_count == n,
                        Fn::Or => true_count > 0,
                        _ => true_count % 2 == 1,
                    })
                }
            },
            Self::Piecewise(pieces, otherwise) => {
                for (value, condition) in pieces {
                    let c = condition.eval(v);
                    if c.is_nan() {
                        // Neither true nor false: the value is unknown, not `otherwise`.
                        return f64::NAN;
                    }
                    if holds(c) {
                        return value.eval(v);
                    }
                }
                otherwise.as_ref().map_or(f64::NAN, |o| o.eval(v))
            }
        }
    }

    /// Every variable the expression reads.
    pub(crate) fn vars(&self, out: &mut Vec<usize>) {
        match self {
            Self::Const(_) => {}
            Self::Var(i) => out.push(*i),
            Self::F1(_, a) => a.vars(out),
            Self::F2(_, a, b) => {
                a.vars(out);
                b.vars(out);
            }
            Self::Fn(_, args) => args.iter().for_each(|a| a.vars(out)),
            Self::Piecewise(pieces, otherwise) => {
                for (a, b) in pieces {
                    a.vars(out);
                    b.vars(out);
                }
                if let Some(o) = otherwise {
                    o.vars(out);
                }
            }
        }
    }
}

/// Element children of a node (comments and whitespace skipped).
pub(crate) fn elements<'a, 'input>(n: Node<'a, 'input>) -> impl Iterator<Item = Node<'a, 'input>> {
    n.children().filter(Node::is_element)
}

/// The text nodes of `n` joined, each comment between them replaced by `comment`; the first
/// child that is neither (an element, a processing instruction) is the error, for the caller
/// to word: its content would otherwise be lost.
pub(crate) fn text_content<'a, 'i>(
    n: Node<'a, 'i>,
    comment: &str,
) -> std::result::Result<String, Node<'a, 'i>> {
    let mut text = String::new();
    for c in n.children() {
        if c.is_text() {
            text.push_str(c.text().unwrap_or(""));
        } else if c.is_comment() {
            text.push_str(comment);
        } else {
            return Err(c);
        }
    }
    Ok(text)
}

/// The text of a token element (`<ci>`, `<csymbol>`), comments dropped.
fn text_of(ctx: &Ctx, n: Node) -> Result<String> {
    text_content(n, "").map_err(|c| ctx.err(c, format!("<{}> holds text only", n.tag_name().name())))
}

/// Compile the content of a `<math>` element.
pub(crate) fn compile_math(ctx: &Ctx, math: Node) -> Result<Expr> {
    let mut kids = elements(math);
    let first = kids
        .next()
        .ok_or_else(|| ctx.err(math, "<math> is empty: a calculation needs an expression"))?;
    if let Some(extra) = kids.next() {
        return Err(ctx.err(extra, "<math> holds more than one expression"));
    }
    compile(ctx, first, 0)
}

fn compile(ctx: &Ctx, n: Node, depth: usize) -> Result<Expr> {
    if depth > MAX_DEPTH {
        return Err(ctx.err(n, format!("expression nested more than {MAX_DEPTH} levels deep")));
    }
    match n.tag_name().name() {
        "apply" => compile_apply(ctx, n, depth),
        "ci" => {
            let id = text_of(ctx, n)?;
            let id = id.trim();
            ctx.var(id)
                .map(Expr::Var)
                .ok_or_else(|| ctx.err(n, format!("<ci>{id}</ci> names no variableDef of this file")))
        }
        "cn" => compile_cn(ctx, n).map(Expr::Const),
        "piecewise" => {
            let mut pieces = Vec::new();
            let mut otherwise = None;
            for k in elements(n) {
                match k.tag_name().name() {
                    "piece" => {
                        let parts: Vec<Node> = elements(k).collect();
                        if parts.len() != 2 {
                            return Err(ctx.err(k, "<piece> needs a value and a condition"));
                        }
                        pieces.push((
                            compile(ctx, parts[0], depth + 1)?,
                            compile(ctx, parts[1], depth + 1)?,
                        ));
                    }
                    "otherwise" => {
                        let parts: Vec<Node> = elements(k).collect();
                        if parts.len() != 1 || otherwise.is_some() {
                            return Err(ctx.err(k, "<otherwise> needs exactly one value, once"));
                        }
                        otherwise = Some(Box::new(compile(ctx, parts[0], depth + 1)?));
                    }
                    other => {
                        return Err(ctx.err(
                            k,
                            format!("<{other}> inside <piecewise> (expected piece or otherwise)"),
                        ))
                    }
                }
            }
            if pieces.is_empty() && otherwise.is_none() {
                return Err(ctx.err(n, "<piecewise> is empty"));
            }
            Ok(Expr::Piecewise(pieces, otherwise))
        }
        "pi" => Ok(Expr::Const(core::f64::consts::PI)),
        "exponentiale" => Ok(Expr::Const(core::f64::consts::E)),
        "true" => Ok(Expr::Const(1.0)),
        "false" => Ok(Expr::Const(0.0)),
        "infinity" => Ok(Expr::Const(f64::INFINITY)),
        other => Err(ctx.err(n, format!("unsupported MathML element <{other}>"))),
    }
}

fn compile_cn(ctx: &Ctx, n: Node) -> Result<f64> {
    let kind = n.attribute("type").unwrap_or("real");
    if let Some(base) = n.attribute("base").filter(|b| b.trim() != "10") {
        return Err(ctx.err(
            n,
            format!("unsupported <cn base=\"{base}\"> (numbers in base 10 only)"),
        ));
    }
    // Text around <sep/> for e-notation (mantissa, exponent) and rational (numerator,
    // denominator); nothing else but comments may be in a number.
    let mut parts = vec![String::new()];
    for c in n.children() {
        if c.is_text() {
            parts
                .last_mut()
                .expect("one part")
                .push_str(c.text().unwrap_or(""));
        } else if c.is_element() && c.tag_name().name() == "sep" {
            parts.push(String::new());
        } else if !c.is_comment() {
            return Err(ctx.err(
                c,
                "<cn> holds a number (and <sep/> in e-notation or rational), nothing else",
            ));
        }
    }
    let parts: Vec<String> = parts.iter().map(|p| p.trim().to_string()).collect();
    let num = |s: &str| -> Result<f64> {
        s.parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| ctx.err(n, format!("<cn>{s}</cn> is not a finite number")))
    };
    match (kind, parts.as_slice()) {
        ("real" | "double", [one]) => num(one),
        ("integer", [one]) => one
            .parse::<i64>()
            .map(|i| i as f64)
            .map_err(|_| ctx.err(n, format!("<cn type=\"integer\">{one}</cn> is not an integer"))),
        // m × 10^e as the decimal number it is, rounded once, the same on every platform
        // (a product with 10^e would round twice, through the platform's pow).
        ("e-notation", [m, e]) => {
            num(m)?;
            let e: i32 = e.parse().map_err(|_| {
                ctx.err(
                    n,
                    format!("<cn type=\"e-notation\">: the exponent '{e}' is not an integer"),
                )
            })?;
            num(&format!("{m}e{e}"))
        }
        ("rational", [a, b]) => Some(num(a)? / num(b)?).filter(|x| x.is_finite()).ok_or_else(|| {
            ctx.err(
                n,
                format!("<cn type=\"rational\">{a}<sep/>{b}</cn> is not a finite number"),
            )
        }),
        _ => Err(ctx.err(
            n,
            format!("unsupported <cn type=\"{kind}\"> (or a malformed number)"),
        )),
    }
}

fn compile_apply(ctx: &Ctx, n: Node, depth: usize) -> Result<Expr> {
    let mut kids = elements(n);
    let op = kids.next().ok_or_else(|| ctx.err(n, "<apply> is empty"))?;
    // `<apply><piecewise>...</piecewise></apply>` (F16_aero writes it): an apply around one
    // value and no operator is that value.
    if matches!(op.tag_name().name(), "piecewise" | "ci" | "cn" | "apply") {
        if let Some(extra) = kids.next() {
            return Err(ctx.err(
                extra,
                format!(
                    "<apply> starts with <{}>, which is not an operator",
                    op.tag_name().name()
                ),
            ));
        }
        return compile(ctx, op, depth + 1);
    }
    let mut name = op.tag_name().name().to_string();
    if name == "csymbol" {
        let url = op.attribute("definitionURL").unwrap_or("");
        let text = text_of(ctx, op)?;
        let text = text.trim();
        // The definitionURL says what a csymbol is; without one, its text.
        name = if url.ends_with("#atan2") || (url.is_empty() && text == "atan2") {
            "atan2".to_string()
        } else {
            return Err(ctx.err(
                op,
                format!("unsupported csymbol '{text}' ({url}): aloft knows atan2"),
            ));
        };
    }
    // Qualifiers (<logbase> of <log>, <degree> of <root>) come before the arguments.
    let mut qualifier = None;
    let mut args = Vec::new();
    for k in kids {
        match k.tag_name().name() {
            q @ ("logbase" | "degree") => {
                let belongs = if q == "logbase" { "log" } else { "root" };
                if name != belongs {
                    return Err(ctx.err(k, format!("<{q}> qualifies <{belongs}>, not <{name}>")));
                }
                if qualifier.is_some() {
                    return Err(ctx.err(k, format!("<{name}> has more than one <{q}>")));
                }
                let inner: Vec<Node> = elements(k).collect();
                if inner.len() != 1 {
                    return Err(ctx.err(k, format!("<{q}> needs exactly one expression")));
                }
                qualifier = Some(compile(ctx, inner[0], depth + 1)?);
            }
            _ => args.push(compile(ctx, k, depth + 1)?),
        }
    }
    let arity = |lo: usize, hi: usize| -> Result<()> {
        if args.len() < lo || args.len() > hi {
            let want = if lo == hi {
                format!("{lo}")
            } else if hi == usize::MAX {
                format!("at least {lo}")
            } else {
                format!("{lo} to {hi}")
            };
            Err(ctx.err(
                op,
                format!("<{name}> takes {want} arguments, found {}", args.len()),
            ))
        } else {
            Ok(())
        }
    };
    let f1 = |op: F1, args: &mut Vec<Expr>| Expr::F1(op, Box::new(args.remove(0)));
    let f2 = |op: F2, args: &mut Vec<Expr>| {
        let b = args.remove(1);
        Expr::F2(op, Box::new(args.remove(0)), Box::new(b))
    };
    let e = match name.as_str() {
        "plus" => {
            arity(1, usize::MAX)?;
            Expr::Fn(Fn::Add, args)
        }
        "times" => {
            arity(1, usize::MAX)?;
            Expr::Fn(Fn::Mul, args)
        }
        "minus" => {
            arity(1, 2)?;
            if args.len() == 1 {
                f1(F1::Neg, &mut args)
            } else {
                f2(F2::Sub, &mut args)
            }
        }
        "divide" | "power" | "rem" | "quotient" | "lt" | "leq" | "gt" | "geq" | "eq" | "neq" | "atan2" => {
            arity(2, 2)?;
            let op = match name.as_str() {
                "divide" => F2::Div,
                "power" => F2::Pow,
                "rem" => F2::Rem,
                "quotient" => F2::Quotient,
                "lt" => F2::Lt,
                "leq" => F2::Le,
                "gt" => F2::Gt,
                "geq" => F2::Ge,
                "eq" => F2::Eq,
                "neq" => F2::Ne,
                _ => F2::Atan2,
            };
            f2(op, &mut args)
        }
        "min" | "max" | "and" | "or" | "xor" => {
            arity(1, usize::MAX)?;
            let op = match name.as_str() {
                "min" => Fn::Min,
                "max" => Fn::Max,
                "and" => Fn::And,
                "or" => Fn::Or,
                _ => Fn::Xor,
            };
            Expr::Fn(op, args)
        }
        "log" => {
            arity(1, 1)?;
            match qualifier.take() {
                Some(base) => Expr::F2(F2::Log, Box::new(base), Box::new(args.remove(0))),
                None => f1(F1::Log10, &mut args),
            }
        }
        "root" => {
            arity(1, 1)?;
            match qualifier.take() {
                Some(degree) => Expr::F2(F2::Root, Box::new(degree), Box::new(args.remove(0))),
                None => f1(F1::Sqrt, &mut args),
            }
        }
        other => {
            let op = match other {
                "abs" => F1::Abs,
                "sin" => F1::Sin,
                "cos" => F1::Cos,
                "tan" => F1::Tan,
                "arcsin" => F1::Asin,
                "arccos" => F1::Acos,
                "arctan" => F1::Atan,
                "sinh" => F1::Sinh,
                "cosh" => F1::Cosh,
                "tanh" => F1::Tanh,
                "exp" => F1::Exp,
                "ln" => F1::Ln,
                "floor" => F1::Floor,
                "ceiling" => F1::Ceil,
                "not" => F1::Not,
                _ => return Err(ctx.err(op, format!("unsupported MathML operator <{other}>"))),
            };
            arity(1, 1)?;
            f1(op, &mut args)
        }
    };
    if qualifier.is_some() {
        return Err(ctx.err(n, format!("<{name}> takes no <logbase> or <degree>")));
    }
    Ok(e)
}
