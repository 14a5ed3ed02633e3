"""A small, whitelisted grammar for the formulas students type; no ``eval``, no sympy parser.

The text a student types is hostile until proven otherwise (a lecture server is shared by a class), so
it is read by this hand-written tokenizer and recursive-descent parser, which knows numbers, the names of
``lessons.names``, ``+ - * / ^ **``, parentheses and a few functions of one argument, and nothing else.
Every limit is checked while reading, before anything is built:

- the length of the text (checked first, so a 10 MB string costs nothing),
- the nesting depth and the number of nodes,
- exponents: a small number (``^2``, ``^-1``, ``^(1/2)``), never an expression, so ``9**9**9**9`` is
  refused; and the growth of nested powers (``((x^6)^6)^6``) is bounded,
- number literals: at most 15 digits and a magnitude of 10⁶.

The result is a tree of :class:`Node` (plain tuples, no sympy), which ``lessons.build`` turns into a
sympy expression node by node. This module imports neither sympy nor the derivation, so refusing a
hostile text takes microseconds even on a cold server.

Conveniences for students, so that what the lessons print can be typed back: ``^`` or ``**`` for powers,
``θ1``, ``θ̇1``, ``π``, ``½``, superscripts (``θ̇1²``, ``10⁻⁴``), ``·``, ``×`` and ``−`` are understood,
multiplication may be implicit (``2 l1 mx2 cos(theta2)``), ``[ ]`` group like ``( )``, ``sin^2(x)`` is
``sin(x)^2``, and a function may take a single name without parentheses, as the lessons write it:
``l1 mx2 sin θ2 θ̇1²`` is ``l1 mx2 sin(θ2) θ̇1²`` (``sin θ2²`` is refused: say which you mean).
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Collection, Mapping
from dataclasses import dataclass
from fractions import Fraction
from typing import Literal, NamedTuple

from dynamics.model.text import N_, Text

from .names import ALIASES, CONSTANTS, FUNCTIONS, typed_of, unicode_of

ErrorKind = Literal["syntax", "refused", "name"]


class InputError(Exception):
    """The text was not accepted; ``kind`` says why and ``message`` says it politely, for a student.

    ``message`` is English (a ``dynamics.model.text.Text``: the checker shows it in the page's language
    through ``lessons.i18n.Translator.text``)."""

    def __init__(self, kind: ErrorKind, message: str) -> None:
        super().__init__(message)
        self.kind: ErrorKind = kind
        self.message = message


def _refusal(kind: ErrorKind, template: str, /, **fields: object) -> InputError:
    return InputError(kind, Text(template, **fields))


@dataclass(frozen=True)
class Limits:
    """What a typed formula may be. The defaults fit every answer of the course with room to spare."""

    max_length: int = 500
    max_depth: int = 30
    max_nodes: int = 250
    max_exponent: Fraction = Fraction(6)
    max_growth: int = 64  # a bound on the degree of the expanded formula, through nested powers
    max_digits: int = 15
    max_literal: Fraction = Fraction(10**6)


LIMITS = Limits()


class Node(NamedTuple):
    """One node of a parsed formula.

    op: "num" (args: Fraction), "sym" (canonical name), "const" ("pi"), "neg" (node), "add", "sub",
    "mul", "div" (two nodes), "pow" (node, Fraction), "call" (function name, node).
    growth: a bound on the degree of the node once expanded (numbers and names count 1).
    """

    op: str
    args: tuple
    growth: int


# Unicode a student may paste, mapped to what the grammar reads. Combining dots first.
_NORMALISE = (
    ("θ\u0307", "thd"),
    ("θ\u0308", "thdd"),
    ("q\u0307", "qd"),
    ("q\u0308", "qdd"),
    ("e\u0307", "ed"),  # the control lab's ė, ë, combining or precomposed, and ω, ζ
    ("e\u0308", "edd"),
    ("\u0117", "ed"),
    ("\u00eb", "edd"),
    ("ω", "omega"),
    ("ζ", "zeta"),
    ("θ", "th"),
    ("ϑ", "th"),
    ("π", "pi"),
    ("½", "(1/2)"),
    ("¼", "(1/4)"),
    ("−", "-"),
    ("–", "-"),
    ("·", "*"),
    ("⋅", "*"),
    ("∙", "*"),
    ("×", "*"),
    ("∗", "*"),
    ("\u00a0", " "),
)
_SUPERSCRIPTS = str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹⁻⁺", "0123456789-+")
_SUPERSCRIPT_RUN = re.compile("[⁰¹²³⁴⁵⁶⁷⁸⁹⁻⁺]+")
_SUBSCRIPTS = str.maketrans("₀₁₂₃₄₅₆₇₈₉", "0123456789")

_TOKEN = re.compile(
    r"(?P<ws>\s+)"
    r"|(?P<num>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)"
    r"|(?P<name>[A-Za-z][A-Za-z0-9]*)"
    r"|(?P<op>\*\*|[-+*/^()\[\]])"
)
_CLOSE = {"(": ")", "[": "]"}
_CODE_CHARS = set("_'\"`.,:;=@!#$%&|\\~{}<>?")


class Token(NamedTuple):
    kind: str  # "num", "name", "op", "end"
    text: str
    pos: int


def _describe_char(ch: str) -> str:
    if ch.isprintable() and not ch.isspace():
        return f"'{ch}'"
    return f"U+{ord(ch):04X}"


def tokenize(text: str, limits: Limits = LIMITS) -> list[Token]:
    """The tokens of ``text`` (already length-checked and normalised)."""
    tokens: list[Token] = []
    pos = 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:
            ch = text[pos]
            if ch == "," and text[pos - 1 : pos].isdigit() and text[pos + 1 : pos + 2].isdigit():
                raise decimal_comma(text, pos)  # no function here takes two arguments: 1,5 is 1.5
            if ch in _CODE_CHARS or not ch.isprintable():
                raise _refusal(
                    "refused",
                    N_(
                        "{char} is not part of a formula here (position {pos}): this box takes only a "
                        "formula; type a formula with numbers, names such as theta1 or thd1, + - * / ^ "
                        "and parentheses."
                    ),
                    char=_describe_char(ch),
                    pos=pos + 1,
                )
            raise _refusal(
                "syntax",
                N_(
                    "{char} is not understood (position {pos}); type a formula with numbers, names such "
                    "as theta1 or thd1, + - * / ^ and parentheses."
                ),
                char=_describe_char(ch),
                pos=pos + 1,
            )
        kind = m.lastgroup or ""
        if kind != "ws":
            tokens.append(Token(kind, m.group(), pos))
        pos = m.end()
    tokens.append(Token("end", "", len(text)))
    return tokens


def decimal_comma(text: str, pos: int) -> InputError:
    """A decimal comma (``1,5``, as French and German write it): the number with a point, not a guess.

    >>> decimal_comma("0,25*m2", 1).message
    'write decimals with a point: 0.25, not 0,25.'
    """
    start, end = pos, pos + 1
    while start > 0 and text[start - 1].isdigit():
        start -= 1
    while end < len(text) and text[end].isdigit():
        end += 1
    comma = text[start:end][:20]
    return _refusal(
        "syntax",
        N_("write decimals with a point: {point}, not {comma}."),
        point=comma.replace(",", "."),
        comma=comma,
    )


def _number(text: str, pos: int, limits: Limits) -> Fraction:
    mantissa, _, exponent = text.lower().partition("e")
    digits = sum(ch.isdigit() for ch in mantissa)
    if digits > limits.max_digits:
        raise _refusal(
            "refused",
            N_("the number at position {pos} has too many digits (at most {digits})."),
            pos=pos + 1,
            digits=limits.max_digits,
        )
    if exponent and abs(int(exponent)) > 6:
        raise _refusal("refused", N_("the number at position {pos} is too large or too small."), pos=pos + 1)
    value = Fraction(text)  # a decimal string of bounded size: exact and cheap
    if abs(value) > limits.max_literal:
        raise _refusal(
            "refused", N_("the number at position {pos} is too large (at most 10^6)."), pos=pos + 1
        )
    return value


class _Parser:
    def __init__(
        self,
        tokens: list[Token],
        accept: Collection[str] | None,
        extra: Mapping[str, str],
        limits: Limits,
    ) -> None:
        self.tokens = tokens
        self.i = 0
        self.accept = accept
        self.extra = extra
        self.limits = limits
        self.depth = 0
        self.nodes = 0

    # -- helpers ---------------------------------------------------------------------------------------
    def peek(self) -> Token:
        return self.tokens[self.i]

    def take(self) -> Token:
        tok = self.tokens[self.i]
        self.i += 1
        return tok

    def node(self, op: str, args: tuple, growth: int) -> Node:
        self.nodes += 1
        if self.nodes > self.limits.max_nodes:
            raise _refusal("refused", N_("this formula is too long for this box; the answer is shorter."))
        if growth > self.limits.max_growth:
            raise _refusal(
                "refused", N_("the powers in this formula are too large; the answer needs only small powers.")
            )
        return Node(op, args, growth)

    def enter(self) -> None:
        self.depth += 1
        if self.depth > self.limits.max_depth:
            raise _refusal("refused", N_("this formula is nested too deeply (too many parentheses)."))

    def leave(self) -> None:
        self.depth -= 1

    # -- grammar ---------------------------------------------------------------------------------------
    def parse(self) -> Node:
        if self.peek().kind == "end":
            raise _refusal("syntax", N_("type a formula first."))
        tree = self.expr()
        tok = self.peek()
        if tok.kind != "end":
            where = {"pos": tok.pos + 1, "token": tok.text[:20]}
            if tok.text in (")", "]"):
                raise _refusal("syntax", N_("unbalanced '{token}' at position {pos}."), **where)
            raise _refusal("syntax", N_("an operator is missing at position {pos} ('{token}')."), **where)
        return tree

    def expr(self) -> Node:
        self.enter()
        left = self.term()
        while self.peek().text in ("+", "-") and self.peek().kind == "op":
            op = "add" if self.take().text == "+" else "sub"
            right = self.term()
            left = self.node(op, (left, right), max(left.growth, right.growth))
        self.leave()
        return left

    def term(self) -> Node:
        left = self.factor()
        while True:
            tok = self.peek()
            if tok.kind == "op" and tok.text in ("*", "/"):
                self.take()
                right = self.factor()
                op = "mul" if tok.text == "*" else "div"
            elif tok.kind == "name" or (tok.kind == "op" and tok.text in ("(", "[")):
                right = self.factor()  # implicit multiplication: 2 l1 mx2, l1 sin(theta1), (a)(b)
                op = "mul"
            else:
                return left
            left = self.node(op, (left, right), left.growth + right.growth)

    def factor(self) -> Node:
        tok = self.peek()
        if tok.kind == "op" and tok.text in ("-", "+"):
            self.take()
            self.enter()
            inner = self.factor()
            self.leave()
            return inner if tok.text == "+" else self.node("neg", (inner,), inner.growth)
        return self.power()

    def power(self) -> Node:
        base = self.atom()
        if self.peek().text in ("^", "**") and self.peek().kind == "op":
            self.take()
            exponent = self.exponent()
            base = self.node("pow", (base, exponent), max(1, base.growth * _ceil_abs(exponent)))
            if self.peek().text in ("^", "**") and self.peek().kind == "op":
                raise _refusal(
                    "refused",
                    N_("a power of a power needs parentheses, (a^2)^3, and exponents must be small numbers."),
                )
        return base

    def exponent(self) -> Fraction:
        """A small constant exponent: 2, -1, (1/2), (-3/2). Never an expression."""
        refuse = _refusal(
            "refused", N_("exponents must be small numbers, such as ^2, ^-1 or ^(1/2), at most 6 in size.")
        )
        sign = 1
        while self.peek().kind == "op" and self.peek().text in ("-", "+"):
            if self.take().text == "-":
                sign = -sign
        tok = self.take()
        if tok.kind == "num":
            value = _number(tok.text, tok.pos, self.limits)
        elif tok.kind == "op" and tok.text in _CLOSE:
            inner_sign = 1
            while self.peek().kind == "op" and self.peek().text in ("-", "+"):
                if self.take().text == "-":
                    inner_sign = -inner_sign
            num = self.take()
            if num.kind != "num":
                raise refuse
            value = inner_sign * _number(num.text, num.pos, self.limits)
            if self.peek().text == "/":
                self.take()
                den = self.take()
                if den.kind != "num":
                    raise refuse
                d = _number(den.text, den.pos, self.limits)
                if d == 0:
                    raise _refusal("syntax", N_("division by zero in an exponent."))
                value = value / d
            close = self.take()
            if close.text != _CLOSE[tok.text]:
                raise refuse
        else:
            raise refuse
        value = sign * value
        if abs(value) > self.limits.max_exponent or value.denominator > 2:
            raise refuse
        return value

    def atom(self) -> Node:
        tok = self.take()
        if tok.kind == "num":
            return self.node("num", (_number(tok.text, tok.pos, self.limits),), 1)
        if tok.kind == "op" and tok.text in _CLOSE:
            self.enter()
            inner = self.expr()
            self.leave()
            close = self.take()
            if close.text != _CLOSE[tok.text]:
                raise _refusal(
                    "syntax",
                    N_("'{token}' at position {pos} is not closed."),
                    token=tok.text,
                    pos=tok.pos + 1,
                )
            return inner
        if tok.kind == "name":
            return self.name(tok)
        if tok.kind == "end":
            raise _refusal("syntax", N_("the formula ends too early: something is missing at the end."))
        raise _refusal(
            "syntax",
            N_("something is missing before '{token}' at position {pos}."),
            token=tok.text,
            pos=tok.pos + 1,
        )

    def name(self, tok: Token) -> Node:
        word = tok.text
        low = word.lower()
        if low in FUNCTIONS:
            func = FUNCTIONS[low]
            power = None
            if self.peek().text in ("^", "**"):  # sin^2(x) is sin(x)^2
                self.take()
                power = self.exponent()
            if self.peek().kind == "name" and self.peek().text.lower() not in FUNCTIONS:
                arg = self.bare_argument(low)
            else:
                opening = self.take()
                if opening.text not in _CLOSE:
                    raise _refusal("syntax", N_("write {f}(...) with parentheses, e.g. {f}(theta1)."), f=low)
                self.enter()
                arg = self.expr()
                self.leave()
                if self.take().text != _CLOSE[opening.text]:
                    raise _refusal("syntax", N_("the parenthesis after {f} is not closed."), f=low)
            node = self.node("call", (func, arg), 1)
            if power is not None:
                node = self.node("pow", (node, power), _ceil_abs(power))
            return node
        if low in CONSTANTS:
            return self.node("const", (CONSTANTS[low],), 1)
        if word in self.extra:
            return self.node("sym", (self.extra[word],), 1)
        canonical = ALIASES.get(low)
        if canonical is None:
            near = self.suggest(low)
            if not near:
                raise _refusal(
                    "name", N_("unknown name '{word}'; {accepted}."), word=word[:20], accepted=self.accepted()
                )
            if len(near) == 1:
                raise _refusal(
                    "name",
                    N_("unknown name '{word}' (did you mean {name}?); {accepted}."),
                    word=word[:20],
                    name=near[0],
                    accepted=self.accepted(),
                )
            raise _refusal(
                "name",
                N_("unknown name '{word}' (did you mean {name} or {other}?); {accepted}."),
                word=word[:20],
                name=near[0],
                other=near[1],
                accepted=self.accepted(),
            )
        if self.accept is not None and canonical not in self.accept:
            raise _refusal(
                "name",
                N_("'{word}' ({symbol}) is not used in this exercise; {accepted}."),
                word=word[:20],
                symbol=unicode_of(canonical),
                accepted=self.accepted(),
            )
        return self.node("sym", (canonical,), 1)

    def bare_argument(self, func: str) -> Node:
        """The single name a function takes without parentheses, as the lessons print ``sin θ2``.

        A power right after it (``sin θ2²``) could be of the name or of the sine: refused, with both
        readings spelt out.
        """
        tok = self.take()
        arg = self.name(tok)
        if self.peek().kind == "op" and self.peek().text in ("^", "**"):
            word = unicode_of(arg.args[0]) if arg.op == "sym" else tok.text[:20]
            raise _refusal(
                "syntax",
                N_(
                    "'{f} {word}^…' could be {f}({word})^… or {f}({word}^…): "
                    "write the parentheses where you mean them."
                ),
                f=func,
                word=word,
            )
        return arg

    def suggest(self, low: str) -> list[str]:
        """The (at most two) accepted names a near miss may have meant: ``['thd1']``, else none."""
        pool = {alias: c for alias, c in ALIASES.items() if self.accept is None or c in self.accept}
        pool.update({f: f for f in FUNCTIONS})
        shown: list[str] = []
        for hit in difflib.get_close_matches(low[:20], list(pool), n=4, cutoff=0.75):
            name = hit if hit in FUNCTIONS else typed_of(pool[hit])
            if name not in shown:
                shown.append(name)
        return sorted(shown[:2])

    def accepted(self) -> Text:
        """The clause that says which names this box takes (a sentence's second half, after ';')."""
        if self.accept is None:
            return Text(N_("see the list of names"))
        if not self.accept:
            return Text(N_("this answer is a number"))
        shown = []
        for c in self.accept:
            typed, uni = typed_of(c), unicode_of(c)
            shown.append(typed if typed == uni else f"{typed} ({uni})")
        return Text(N_("accepted here: {names}"), names=", ".join(shown))


def _ceil_abs(value: Fraction) -> int:
    return max(1, -(-abs(value.numerator) // value.denominator))


def normalise(text: str) -> str:
    """The text with the Unicode a student may paste (θ, θ̇, π, ½, ², ⁻⁴, ·, −) mapped to the grammar's.

    >>> normalise("½ Ia1 (n1 θ̇1)² + 10⁻⁴")
    '(1/2) Ia1 (n1 thd1)^(2) + 10^(-4)'
    """
    for old, new in _NORMALISE:
        text = text.replace(old, new)
    text = _SUPERSCRIPT_RUN.sub(lambda m: f"^({m.group().translate(_SUPERSCRIPTS)})", text)
    return text.translate(_SUBSCRIPTS)


def parse(
    text: object,
    accept: Collection[str] | None = None,
    *,
    extra: Mapping[str, str] | None = None,
    limits: Limits = LIMITS,
) -> Node:
    """Parse a typed formula into a :class:`Node` tree, or raise :class:`InputError`.

    ``accept``: the canonical names allowed (None: every known name); ``extra``: more names mapped to
    canonical ones (used for the references in answer keys, never for students' text).

    >>> parse("2*l1*sin(theta1)", accept={"l1", "q1"}).op
    'mul'
    >>> parse("9**9**9**9")
    Traceback (most recent call last):
    ...
    lessons.parse.InputError: exponents must be small numbers, such as ^2, ^-1 or ^(1/2), at most 6 in size.
    """
    if not isinstance(text, str):
        raise _refusal("refused", N_("the answer must be text."))
    if len(text) > limits.max_length:
        raise _refusal(
            "refused",
            N_("this answer is too long ({length} characters; at most {limit})."),
            length=len(text),
            limit=limits.max_length,
        )
    text = normalise(text)
    if len(text) > 2 * limits.max_length:
        raise _refusal("refused", N_("this answer is too long."))
    tokens = tokenize(text, limits)
    return _Parser(tokens, accept, extra or {}, limits).parse()


def names_in(node: Node) -> set[str]:
    """The canonical names a parsed formula uses."""
    out: set[str] = set()
    stack = [node]
    while stack:
        n = stack.pop()
        if n.op == "sym":
            out.add(n.args[0])
        else:
            stack.extend(a for a in n.args if isinstance(a, Node))
    return out
