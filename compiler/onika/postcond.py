"""Post-conditions ('until:' of a job): a grammar, parsed by lark.

    condition  := or
    or         := and ("or" and)*
    and        := not ("and" not)*
    not        := "not" not | "(" or ")" | comparison
    comparison := NAME [OP value]          OP: == != < <= > >=
    value      := NUMBER | true | false

A comparison is a term: a bool variable alone, or a variable compared with
a number (a bool with == or != and true or false). `never` alone is the
job that runs until the application ends. The result is the terms, in the
text's order, and the condition in postfix (term indices, "and", "or",
"not"): the constant table the runtime evaluates after each tick.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Union

from lark import Lark, Token, Transformer, UnexpectedInput, v_args

MAX_TERMS = 16     # comparisons in one condition (the runtime's table)
MAX_OPS = 64       # terms and operators, postfix

GRAMMAR = r"""
?start: or_
?or_: and_ ("or" and_)*          -> or_
?and_: not_ ("and" not_)*        -> and_
?not_: "not" not_                -> not_
     | "(" or_ ")"
     | comparison
comparison: NAME (OP value)?
?value: NUMBER | TRUE | FALSE
TRUE: "true"
FALSE: "false"
OP: "==" | "!=" | "<=" | ">=" | "<" | ">"
NAME: /(?!(and|or|not|true|false)\b)[A-Za-z][A-Za-z0-9_]*/
NUMBER: /[-+]?(\d+(\.\d*)?|\.\d+)([eE][-+]?\d+)?/
%import common.WS
%ignore WS
"""

_PARSER = Lark(GRAMMAR, parser="lalr", propagate_positions=True, maybe_placeholders=False)


@dataclass(frozen=True)
class Term:
    var: str
    var_at: int                      # offset of the name in the text
    op: Optional[str]
    value: Optional[Union[float, bool, str]]   # a str: the number as written (checked by the caller)
    value_at: int


@dataclass(frozen=True)
class Parsed:
    terms: tuple[Term, ...]
    rpn: tuple[Union[int, str], ...]


class ParseError(Exception):
    def __init__(self, at: int, message: str):
        super().__init__(message)
        self.at = at
        self.message = message


class _ToPostfix(Transformer):
    def __init__(self):
        super().__init__()
        self.terms: list[Term] = []

    @v_args(meta=True)
    def comparison(self, meta, children):
        name = children[0]
        op = value = None
        value_at = 0
        if len(children) == 3:
            op, tok = str(children[1]), children[2]
            value_at = tok.start_pos
            value = True if tok.type == "TRUE" else False if tok.type == "FALSE" else str(tok)
        self.terms.append(Term(str(name), name.start_pos, op, value, value_at))
        return [len(self.terms) - 1]

    def or_(self, children):
        return self._join(children, "or")

    def and_(self, children):
        return self._join(children, "and")

    def not_(self, children):
        return children[0] + ["not"]

    @staticmethod
    def _join(children, word):
        out = list(children[0])
        for c in children[1:]:
            out += c + [word]
        return out


_EXPECTED = {"NAME": "a variable", "NUMBER": "a number", "OP": "a comparison (== != < <= > >=)",
             "TRUE": "true", "FALSE": "false", "LPAR": "(", "RPAR": ")", "AND": "and", "OR": "or",
             "NOT": "not", "$END": "the end"}


def parse(text: str) -> Parsed:
    """The condition's terms and postfix form; ParseError(offset, message)."""
    try:
        tree = _PARSER.parse(text)
    except UnexpectedInput as e:
        at = getattr(e, "pos_in_stream", None)
        if at is None:
            at = len(text)
        expected = sorted({_EXPECTED.get(x, x.lower()) for x in getattr(e, "expected", None) or
                           getattr(e, "allowed", None) or ()})
        tok = getattr(e, "token", None)
        if (tok is not None and tok.type == "$END") or at >= len(text):
            at = len(text.rstrip())
        if at >= len(text.rstrip()):
            got = "the end"
        elif isinstance(tok, Token):
            got = repr(str(tok))
        else:   # a character no token starts with
            got = repr(text[at])
        msg = f"cannot read post-condition {text!r}: at {got}"
        if expected:
            msg += f", expected {' or '.join(expected)}"
        raise ParseError(at, msg) from None
    t = _ToPostfix()
    rpn = t.transform(tree)
    if len(t.terms) > MAX_TERMS or len(rpn) > MAX_OPS:
        raise ParseError(0, f"post-condition {text!r} has {len(t.terms)} comparisons and {len(rpn)} steps; "
                            f"at most {MAX_TERMS} and {MAX_OPS}")
    return Parsed(tuple(t.terms), tuple(rpn))


def stack_depth(rpn) -> int:
    depth = top = 0
    for x in rpn:
        top += 1 if isinstance(x, int) else (0 if x == "not" else -1)
        depth = max(depth, top)
    return depth


__all__ = ["MAX_OPS", "MAX_TERMS", "ParseError", "Parsed", "Term", "parse", "stack_depth", "Token"]
