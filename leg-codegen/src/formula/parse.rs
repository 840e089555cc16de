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
    let expr: syn::Expr = syn::parse_str(text).map_err(|e| {
        let open = text.matches(['(', '[']).count();
        let close = text.matches([')', ']']).count();
        FormulaError::Syntax { message: e.to_string(), unbalanced: open != close }
    })?;
    let mut tokens = Tokens { toks: lex(text), at: 0 };
    tokens.ast(&expr)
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

fn literal(l: &syn::Lit) -> Result<f64, FormulaError> {
    let v = match l {
        syn::Lit::Int(i) if i.suffix().is_empty() => i.base10_digits().parse::<f64>(),
        syn::Lit::Float(f) if f.suffix().is_empty() => f.base10_digits().parse::<f64>(),
        _ => return Err(FormulaError::Literal),
    }
    .map_err(|_| FormulaError::Literal)?;
    if !v.is_finite() {
        return Err(FormulaError::NotFinite(quote::quote!(#l).to_string()));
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
    }
}
