//! Formula text into an [`Ast`]: syn parses the expression; a small lexer over the same text
//! gives every node its position.
//!
//! syn's own spans carry positions only with proc-macro2's `span-locations`, which keeps every
//! parsed string in a thread-global map for the life of the thread (a fuzzer's worth of
//! formulas) and cannot be cleared inside a procedural macro. The tokens of the text come in
//! the order syn's tree visits them, so each leaf takes the next token of its kind.

use super::{Ast, AstKind, BinOp, FormulaError, Span};

/// Parses formula text (Rust expression syntax, through `syn`) into an [`Ast`] whose spans are
/// char offsets into `text`.
pub fn parse_formula(text: &str) -> Result<Ast, FormulaError> {
    if text.trim().is_empty() {
        return Err(FormulaError::Empty);
    }
    // Every pass over a formula (syn's parser, the conversion below, lowering, printing,
    // dropping) recurses once per level of its tree: bound the tree before any of them runs.
    if let Some(at) = too_deep(text) {
        return Err(FormulaError::TooDeep { at, limit: MAX_DEPTH });
    }
    let expr: syn::Expr = syn::parse_str(text).map_err(|e| {
        let open = text.matches(['(', '[']).count();
        let close = text.matches([')', ']']).count();
        FormulaError::Syntax { message: e.to_string(), unbalanced: open != close }
    })?;
    let mut tokens = Tokens { toks: lex(text), at: 0 };
    tokens.ast(&expr)
}

/// The deepest formula tree accepted: brackets, calls and operators nested, each operator of
/// a chain (`a + b + c`) one level. Deeper formulas are split into definitions.
pub const MAX_DEPTH: usize = 200;

/// The char offset where an upper bound of the formula's tree depth first exceeds
/// [`MAX_DEPTH`], if it does. The bound, per bracket level and argument: one level per operator
/// or method call, one for the operand, plus the deepest bracketed group in it; linear in the
/// text and without recursion, so it is safe on any input.
fn too_deep(text: &str) -> Option<u32> {
    /// One bracket level: operators in the current argument, the deepest closed group in it,
    /// and the deepest argument before it.
    #[derive(Default)]
    struct Level {
        ops: usize,
        group: usize,
        args: usize,
    }
    impl Level {
        fn current(&self) -> usize {
            self.ops + 1 + self.group
        }
    }
    let mut levels = vec![Level::default()];
    // Where the path from the root first runs past the limit, for the message.
    let (mut path, mut first) = (1usize, None);
    for (i, c) in text.chars().enumerate() {
        match c {
            '(' | '[' => {
                levels.push(Level::default());
                path += 1;
            }
            ')' | ']' if levels.len() > 1 => {
                let closed = levels.pop()?;
                path -= 1 + closed.ops;
                let outer = levels.last_mut()?;
                outer.group = outer.group.max(closed.args.max(closed.current()) + 1);
            }
            ',' => {
                let l = levels.last_mut()?;
                l.args = l.args.max(l.current());
                path -= l.ops;
                (l.ops, l.group) = (0, 0);
            }
            '+' | '-' | '*' | '/' | '.' | '!' | '%' | '&' | '|' | '^' | '<' | '>' | '=' => {
                levels.last_mut()?.ops += 1;
                path += 1;
            }
            _ => {}
        }
        if first.is_none() && path > MAX_DEPTH {
            first = Some(i as u32);
        }
    }
    // Brackets left open (a syntax error syn reports) close at the end.
    while levels.len() > 1 {
        let closed = levels.pop()?;
        let outer = levels.last_mut()?;
        outer.group = outer.group.max(closed.args.max(closed.current()) + 1);
    }
    let bound = levels.first().map_or(0, |root| root.args.max(root.current()));
    (bound > MAX_DEPTH).then(|| first.unwrap_or(text.chars().count().saturating_sub(1) as u32))
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Ident,
    Number,
    Punct(char),
}

#[derive(Debug, Clone, Copy)]
struct Tok {
    kind: Kind,
    span: Span,
}

/// Identifiers, numbers and single-char punctuation with their char offsets. Only positions
/// are wanted: syn has already accepted or rejected the text.
fn lex(text: &str) -> Vec<Tok> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let start = i;
        let kind = if c.is_whitespace() {
            i += 1;
            continue;
        } else if c.is_alphabetic() || c == '_' {
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            Kind::Ident
        } else if c.is_ascii_digit() {
            // Digits, a fraction (not `1.powi`: a `.` before a name is a method call), an
            // exponent with its sign, and any suffix.
            while i < chars.len() {
                let d = chars[i];
                let exponent_sign = (d == '+' || d == '-') && matches!(chars[i - 1], 'e' | 'E');
                let fraction = d == '.' && chars.get(i + 1).is_none_or(|n| !(n.is_alphabetic() || *n == '_'));
                if d.is_alphanumeric() || d == '_' || exponent_sign || fraction {
                    i += 1;
                } else {
                    break;
                }
            }
            Kind::Number
        } else {
            i += 1;
            Kind::Punct(c)
        };
        out.push(Tok { kind, span: Span { start: start as u32, end: i as u32 } });
    }
    out
}

struct Tokens {
    toks: Vec<Tok>,
    at: usize,
}

impl Tokens {
    /// The span of the next token of `kind`, consuming it (a default span if the lexer and
    /// syn ever disagree: positions are for messages only).
    fn next(&mut self, kind: Kind) -> Span {
        match self.toks[self.at..].iter().position(|t| t.kind == kind) {
            Some(k) => {
                self.at += k + 1;
                self.toks[self.at - 1].span
            }
            None => Span::default(),
        }
    }

    fn node(kind: AstKind, span: Span) -> Result<Ast, FormulaError> {
        Ok(Ast { kind, span })
    }

    fn list(&mut self, items: impl Iterator<Item = syn::Expr>) -> Result<Vec<Ast>, FormulaError> {
        items.map(|e| self.ast(&e)).collect()
    }

    fn ast(&mut self, e: &syn::Expr) -> Result<Ast, FormulaError> {
        use syn::Expr as E;
        match e {
            E::Lit(l) => {
                let span = self.next(Kind::Number);
                Self::node(AstKind::Num(literal(&l.lit)?), span)
            }
            E::Path(p) if p.qself.is_none() && p.path.get_ident().is_some() => {
                let span = self.next(Kind::Ident);
                Self::node(AstKind::Var(p.path.get_ident().map(|i| i.to_string()).unwrap_or_default()), span)
            }
            E::Paren(p) => {
                let open = self.next(Kind::Punct('('));
                let inner = self.ast(&p.expr)?;
                let close = self.next(Kind::Punct(')'));
                Ok(Ast { span: open.to(close), ..inner })
            }
            E::Group(g) => self.ast(&g.expr),
            E::Unary(u) => match u.op {
                syn::UnOp::Neg(_) => {
                    let minus = self.next(Kind::Punct('-'));
                    let inner = self.ast(&u.expr)?;
                    let span = minus.to(inner.span);
                    Self::node(AstKind::Neg(Box::new(inner)), span)
                }
                _ => Err(FormulaError::UnaryOperator),
            },
            E::Binary(b) => {
                let op = match b.op {
                    syn::BinOp::Add(_) => BinOp::Add,
                    syn::BinOp::Sub(_) => BinOp::Sub,
                    syn::BinOp::Mul(_) => BinOp::Mul,
                    syn::BinOp::Div(_) => BinOp::Div,
                    _ => return Err(FormulaError::Operator),
                };
                let left = self.ast(&b.left)?;
                self.next(Kind::Punct(op.symbol()));
                let right = self.ast(&b.right)?;
                let span = left.span.to(right.span);
                Self::node(AstKind::Bin(op, Box::new(left), Box::new(right)), span)
            }
            E::Call(c) => {
                let E::Path(p) = &*c.func else {
                    return Err(FormulaError::NotCallable);
                };
                let Some(name) = p.path.get_ident() else {
                    return Err(FormulaError::NotCallable);
                };
                let start = self.next(Kind::Ident);
                let args = self.list(c.args.iter().cloned())?;
                let end = self.next(Kind::Punct(')'));
                Self::node(AstKind::Call(name.to_string(), args), start.to(end))
            }
            E::MethodCall(m) => {
                let receiver = self.ast(&m.receiver)?;
                self.next(Kind::Punct('.'));
                let name = self.next(Kind::Ident);
                let mut args = vec![receiver];
                args.extend(self.list(m.args.iter().cloned())?);
                let end = self.next(Kind::Punct(')'));
                let span = args[0].span.to(end);
                // The method's span, not the receiver's: `x.powi(n)` is about `powi`.
                let span = Span { start: name.start.min(span.end), ..span };
                Self::node(AstKind::Call(m.method.to_string(), args), span)
            }
            E::Array(a) => {
                let open = self.next(Kind::Punct('['));
                let items = self.list(a.elems.iter().cloned())?;
                let close = self.next(Kind::Punct(']'));
                Self::node(AstKind::List(items), open.to(close))
            }
            _ => Err(FormulaError::Unsupported),
        }
    }
}

/// Whether `v` is 0 or a normal f32 magnitude: kernels are generic over f32 and f64, and an
/// f32 kernel would read anything else as ∞, 0 or a subnormal.
pub fn f32_range(v: f64) -> bool {
    v == 0.0 || (f64::from(f32::MIN_POSITIVE)..=f64::from(f32::MAX)).contains(&v.abs())
}

fn literal(l: &syn::Lit) -> Result<f64, FormulaError> {
    let v = match l {
        syn::Lit::Int(i) if i.suffix().is_empty() => i.base10_digits().parse::<f64>(),
        syn::Lit::Float(f) if f.suffix().is_empty() => f.base10_digits().parse::<f64>(),
        _ => return Err(FormulaError::Literal),
    }
    .map_err(|_| FormulaError::Literal)?;
    let text = || quote::quote!(#l).to_string();
    if !v.is_finite() {
        return Err(FormulaError::NotFinite(text()));
    }
    if !f32_range(v) {
        return Err(FormulaError::OutOfRange(text()));
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formulas_parse_as_rust_expressions() {
        let a = parse_formula("-(x_C2 * S2).powi(2) + cross(a, [1, 2.5, 0])").unwrap();
        let AstKind::Bin(BinOp::Add, l, r) = a.kind else { panic!() };
        assert!(matches!(l.kind, AstKind::Neg(_)));
        assert!(matches!(r.kind, AstKind::Call(ref n, ref args) if n == "cross" && args.len() == 2));
    }

    #[test]
    fn every_node_knows_where_it_is() {
        let text = "a + lenght * sin(q2)";
        let a = parse_formula(text).unwrap();
        let AstKind::Bin(_, _, r) = &a.kind else { panic!() };
        let AstKind::Bin(_, name, call) = &r.kind else { panic!() };
        let at = |s: Span| &text[s.start as usize..s.end as usize];
        assert_eq!(at(name.span), "lenght");
        assert_eq!(at(call.span), "sin(q2)");
        assert_eq!(at(a.span), text);
        let p = parse_formula("(x_C4).powi(2) - 1e-3").unwrap();
        let AstKind::Bin(_, pow, num) = &p.kind else { panic!() };
        assert_eq!(at_in("(x_C4).powi(2) - 1e-3", num.span), "1e-3");
        assert_eq!(at_in("(x_C4).powi(2) - 1e-3", pow.span), "powi(2)");
    }

    fn at_in(text: &str, s: Span) -> &str {
        &text[s.start as usize..s.end as usize]
    }

    #[test]
    fn bad_formulas_are_errors() {
        assert!(parse_formula("a +").is_err());
        assert_eq!(parse_formula("a % b"), Err(FormulaError::Operator));
        assert_eq!(parse_formula("1e999"), Err(FormulaError::NotFinite("1e999".into())));
        assert_eq!(parse_formula("x[0]"), Err(FormulaError::Unsupported));
        assert_eq!(parse_formula("  "), Err(FormulaError::Empty));
        assert_eq!(parse_formula("1e39 * a"), Err(FormulaError::OutOfRange("1e39".into())));
        assert_eq!(parse_formula("a * 1e-300"), Err(FormulaError::OutOfRange("1e-300".into())));
    }

    #[test]
    fn depth_is_bounded_before_parsing() {
        // Long chains, deep brackets and unary minus runs are refused where they pass the limit;
        // wide lists and sums in separate arguments are not deep.
        let deep = |t: &str| matches!(parse_formula(t), Err(FormulaError::TooDeep { .. }));
        let n = MAX_DEPTH + 5;
        assert!(deep(&vec!["a"; n].join(" + ")));
        assert!(deep(&format!("{}a{}", "(".repeat(n), ")".repeat(n))));
        assert!(deep(&format!("{}a", "-".repeat(n))));
        assert!(deep(&format!("{}a{}", "sin(".repeat(n), ")".repeat(n))));
        let wide = format!("[{}]", vec!["a + b * c"; 5000].join(", "));
        assert!(parse_formula(&wide).is_ok());
        assert!(parse_formula(&vec!["a"; MAX_DEPTH / 2].join(" * ")).is_ok());
        // Unbalanced closing brackets cannot underflow the scan.
        assert!(!deep(")))a((("));
    }
}
