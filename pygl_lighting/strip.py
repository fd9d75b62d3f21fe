"""One variant's shader, readable: its ``#if`` branches resolved and its unused declarations gone.
No OpenGL here.

``strip_shader`` takes a pair's text with the variant's defines written in (``shaders.with_defines``)
and does what the preprocessor would, for that variant only: an exact evaluator of the pack's own
directive subset (``#define`` of objects and functions, ``#ifdef``, ``#ifndef``, ``#if``, ``#elif``,
``#else``, ``#endif``, ``#error``, ``#line``; integer expressions with C's operators; an identifier
that is no macro in ``#if`` is an error, as GLSL and GLSL ES say) keeps the live lines and drops
the directives. Counted loops that run no time (constant bounds, e.g. over no spotlights) go.
Then the declarations nothing reaches from ``main`` go: functions, structs and
uniforms (``in``/``out`` declarations stay: they are the interface), and the ``#define``s no kept
line names. Comments stay with what they describe: a comment block goes with the line it leads into.
``#line`` directives go too: the result's compiler messages point at its own lines.
"""

from __future__ import annotations

import operator
import re
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

from .errors import ShaderError

_TOKEN = re.compile(r"\s*(?:(0[xX][0-9a-fA-F]+|\d+)[uU]?|([A-Za-z_]\w*)"
                    r"|(&&|\|\||<<|>>|<=|>=|==|!=|[-+*/%<>&|^!~?:(),]))")
_IDENTIFIER = re.compile(r"[A-Za-z_]\w*")
_DIRECTIVE = re.compile(r"\s*#\s*(\w+)\s*(.*?)\s*$")
_DEFINE = re.compile(r"([A-Za-z_]\w*)(\([^)]*\))?\s*(.*)$")
_COMMENT = re.compile(r"//.*$")
_PART_END = re.compile(r"\s*// -+ end of ")  # the line that closes an #included part: it describes what went


@dataclass(frozen=True)
class Macro:
    """A ``#define``: its parameters (None for an object-like macro) and its body."""

    params: tuple[str, ...] | None
    body: str


def _divide(a: int, b: int) -> int:
    """a / b as C divides integers: the quotient truncated towards 0."""
    quotient = abs(a) // abs(b)
    return quotient if (a < 0) == (b < 0) else -quotient


# C's binary operators on integers, by token: (precedence, higher binds tighter; the function).
_BINARY: dict[str, tuple[int, Callable[[int, int], int]]] = {
    "||": (1, lambda a, b: int(bool(a) or bool(b))), "&&": (2, lambda a, b: int(bool(a) and bool(b))),
    "|": (3, operator.or_), "^": (4, operator.xor), "&": (5, operator.and_),
    "==": (6, lambda a, b: int(a == b)), "!=": (6, lambda a, b: int(a != b)),
    "<": (7, lambda a, b: int(a < b)), ">": (7, lambda a, b: int(a > b)),
    "<=": (7, lambda a, b: int(a <= b)), ">=": (7, lambda a, b: int(a >= b)),
    "<<": (8, operator.lshift), ">>": (8, operator.rshift), "+": (9, operator.add), "-": (9, operator.sub),
    "*": (10, operator.mul), "/": (10, _divide), "%": (10, lambda a, b: a - b * _divide(a, b)),
}

_UNARY: dict[str, Callable[[int], int]] = {"-": operator.neg, "+": operator.pos, "!": lambda a: int(not a),
                                           "~": operator.invert}


class _Expression:
    """An ``#if`` expression after macro expansion, evaluated as C does integers (Pratt parser)."""

    def __init__(self, tokens: list[str], where: str) -> None:
        self.tokens, self.at, self.where = tokens, 0, where

    def _fail(self, why: str) -> ShaderError:
        return ShaderError(f"{self.where}: #if: {why} in {' '.join(self.tokens)!r}")

    def _next(self) -> str:
        if self.at >= len(self.tokens):
            raise self._fail("unexpected end")
        self.at += 1
        return self.tokens[self.at - 1]

    def value(self) -> int:
        result = self._parse(0)
        if self.at != len(self.tokens):
            raise self._fail(f"unexpected {self.tokens[self.at]!r}")
        return result

    def _primary(self) -> int:
        token = self._next()
        if token == "(":
            result = self._parse(0)
            if self._next() != ")":
                raise self._fail("a ( without its )")
            return result
        if token in _UNARY:
            return _UNARY[token](self._primary())
        if token[0].isdigit():
            return int(token, 0) if not token.startswith("0") or token[1:2] in ("x", "X", "") else int(token, 8)
        raise self._fail(f"{token!r} is no macro" if _IDENTIFIER.fullmatch(token) else f"unexpected {token!r}")

    def _parse(self, floor: int) -> int:
        """The expression from here whose binary operators bind at least as tightly as ``floor``
        (0: any, and the conditional operator)."""
        left = self._primary()
        while self.at < len(self.tokens):
            token = self.tokens[self.at]
            if token == "?" and floor == 0:
                self.at += 1
                then = self._parse(0)
                if self._next() != ":":
                    raise self._fail("a ? without its :")
                otherwise = self._parse(0)
                left = then if left else otherwise
            elif token in _BINARY and _BINARY[token][0] >= floor:
                precedence, apply = _BINARY[token]
                self.at += 1
                right = self._parse(precedence + 1)
                if token in ("/", "%") and right == 0:
                    raise self._fail("division by zero")
                left = apply(left, right)
            else:
                break
        return left


def _tokens(text: str, where: str) -> list[str]:
    tokens, at = [], 0
    text = text.rstrip()
    while at < len(text):
        match = _TOKEN.match(text, at)
        if match is None:
            raise ShaderError(f"{where}: cannot read {text[at:].strip()!r}")
        tokens.append(match.group(match.lastindex or 0))
        at = match.end()
    return tokens


def _arguments(tokens: list[str], at: int, where: str) -> tuple[list[list[str]], int]:
    """The comma-separated arguments of a macro call whose ``(`` is ``tokens[at]``, and the index after its ``)``."""
    args: list[list[str]] = [[]]
    depth = 0
    for i in range(at + 1, len(tokens)):
        token = tokens[i]
        if token == ")" and depth == 0:
            return args, i + 1
        depth += {"(": 1, ")": -1}.get(token, 0)
        if token == "," and depth == 0:
            args.append([])
        else:
            args[-1].append(token)
    raise ShaderError(f"{where}: a macro call without its )")


def expand(tokens: list[str], macros: dict[str, Macro], where: str, hidden: frozenset[str] = frozenset()
           ) -> list[str]:
    """``tokens`` with every macro replaced by its body, recursively (a macro is not expanded in its own body)."""
    out: list[str] = []
    at = 0
    while at < len(tokens):
        token = tokens[at]
        macro = macros.get(token) if token not in hidden else None
        if macro is None or (macro.params is not None and tokens[at + 1:at + 2] != ["("]):
            out.append(token)
            at += 1
            continue
        body = _tokens(macro.body, where)
        if macro.params is None:
            at += 1
        else:
            args, at = _arguments(tokens, at + 1, where)
            if len(args) != len(macro.params) and macro.params:
                raise ShaderError(f"{where}: {token} takes {len(macro.params)} argument(s), not {len(args)}")
            values = dict(zip(macro.params, (expand(a, macros, where, hidden) for a in args)))
            body = [t for b in body for t in values.get(b, [b])]
        out += expand(body, macros, where, hidden | {token})
    return out


@dataclass
class _Branch:
    """An open conditional: whether the lines under it are live, and whether one of its branches was taken."""

    parent_live: bool
    live: bool
    taken: bool
    line: int


@dataclass
class _Resolved:
    """The live lines of a text (directives other than ``#version`` and ``#define`` dropped), each
    with its number in the input; the live ``#define``s by line; the macros at the end."""

    lines: list[tuple[int, str]] = field(default_factory=list)
    defines: dict[int, str] = field(default_factory=dict)  # line number -> macro name
    macros: dict[str, Macro] = field(default_factory=dict)


def resolve(text: str, name: str) -> _Resolved:
    """Run the directives of ``text`` (file ``name``, for messages): the live lines, each with its line number."""
    out = _Resolved()
    stack: list[_Branch] = []
    pending: list[tuple[int, str]] = []  # comment and blank lines waiting for the line they lead into

    def live() -> bool:
        return not stack or stack[-1].live

    for number, line in enumerate(text.splitlines(), 1):
        where = f"{name}:{number}"
        directive = _DIRECTIVE.match(line)
        if directive is None:
            if live() and not _PART_END.match(line):
                if line.strip() == "" or line.lstrip().startswith("//"):
                    pending.append((number, line))
                else:
                    out.lines += [*pending, (number, line)]
                    pending = []
            continue
        keyword, rest = directive.group(1), _COMMENT.sub("", directive.group(2)).strip()
        if keyword in ("if", "ifdef", "ifndef"):
            outer = live()
            truth = outer and _condition(keyword, rest, out.macros, where)
            stack.append(_Branch(outer, truth, truth, number))
        elif keyword in ("elif", "else"):
            if not stack:
                raise ShaderError(f"{where}: #{keyword} without #if")
            branch = stack[-1]
            truth = branch.parent_live and not branch.taken and (
                keyword == "else" or _condition("if", rest, out.macros, where))
            branch.live, branch.taken = truth, branch.taken or truth
        elif keyword == "endif":
            if not stack:
                raise ShaderError(f"{where}: #endif without #if")
            stack.pop()
        elif not live():
            continue
        elif keyword == "define":
            match = _DEFINE.match(rest)
            if match is None:
                raise ShaderError(f"{where}: cannot read #define {rest!r}")
            params = match.group(2)
            out.macros[match.group(1)] = Macro(
                None if params is None else tuple(p.strip() for p in params[1:-1].split(",") if p.strip()),
                match.group(3))
            out.defines[number] = match.group(1)
            out.lines += [*pending, (number, line)]
            pending = []
        elif keyword == "version":
            out.lines += [*pending, (number, line)]
            pending = []
        elif keyword == "error":
            raise ShaderError(f"{where}: #error {rest}")
        elif keyword != "line":
            raise ShaderError(f"{where}: #{keyword} is not a directive the pack uses")
        if not live():
            pending = []  # a comment that leads into a dead branch goes with it
    if stack:
        raise ShaderError(f"{name}:{stack[-1].line}: #if without #endif")
    out.lines += pending
    return out


def _condition(keyword: str, rest: str, macros: dict[str, Macro], where: str) -> bool:
    if keyword == "ifdef":
        return rest in macros
    if keyword == "ifndef":
        return rest not in macros
    return _Expression(expand(_tokens(rest, where), macros, where), where).value() != 0


# ---- the declarations: what main reaches ----------------------------------------------------

_KEEP = re.compile(r"^\s*(?:layout\s*\([^)]*\)\s*)?(?:flat\s+|smooth\s+|noperspective\s+)?(?:in|out|precision)\b")


@dataclass
class _Declaration:
    """Top-level lines of the kept text: the names they declare and the identifiers they use."""

    lines: list[int]  # indices into the resolved lines
    declares: set[str]
    uses: set[str]
    always: bool  # the interface (in, out, precision), #version, main


def _code(line: str) -> str:
    return _COMMENT.sub("", line)


def _declared_name(text: str) -> set[str]:
    """The names a top-level declaration (comments removed, on one line) declares."""
    head = text.split("{", 1)[0]
    words = _IDENTIFIER.findall(head)
    if words[:1] == ["struct"]:
        return {words[1]}
    if "(" in head and not re.match(r"\s*(uniform|layout)\b", head):  # a function
        return {head.split("(", 1)[0].split()[-1]}
    if "{" in text:  # a uniform block: its members
        members = text.split("{", 1)[1].rsplit("}", 1)[0].split(";")
        return {_IDENTIFIER.findall(re.sub(r"\[[^]]*\]", "", m))[-1] for m in members if m.strip()}
    return {_IDENTIFIER.findall(re.sub(r"\[[^]]*\]", "", text.split("=", 1)[0]))[-1]}


def _declarations(lines: list[str], defines: dict[int, Macro]) -> Iterator[_Declaration]:
    """The resolved ``lines`` cut into top-level declarations; comment and blank lines go with the
    declaration that follows them; a ``#define`` (``defines``, by index) is one of its own, named
    ``#NAME``, using what its body names."""
    current: list[int] = []
    depth = 0
    for i, line in enumerate(lines):
        current.append(i)
        code = _code(line).strip()
        if i in defines:
            name = _DEFINE.match(code.split(None, 1)[1])
            assert name is not None  # resolve read it
            yield _Declaration(current, {"#" + name.group(1)}, set(_IDENTIFIER.findall(defines[i].body)), False)
        elif code.startswith("#"):  # #version
            yield _Declaration(current, set(), set(), True)
        elif not code:
            continue
        else:
            depth += code.count("{") - code.count("}")
            if depth or not code.endswith((";", "}")):
                continue
            text = " ".join(_code(lines[j]) for j in current)
            declares = _declared_name(text)
            yield _Declaration(current, declares, set(_IDENTIFIER.findall(text)) - declares,
                               bool(_KEEP.match(text)) or "main" in declares)
        current = []
    if current:  # trailing comments
        yield _Declaration(current, set(), set(), True)


def _reached(declarations: list[_Declaration]) -> list[_Declaration]:
    """The declarations main and the interface reach, through the names they use (macros as ``#NAME``)."""
    by_name: dict[str, list[_Declaration]] = {}
    for d in declarations:
        for declared in d.declares:
            by_name.setdefault(declared, []).append(d)
    kept = [d for d in declarations if d.always]
    seen = {id(d) for d in kept}
    work = list(kept)
    while work:
        for used in work.pop().uses:
            for d in by_name.get(used, []) + by_name.get("#" + used, []):
                if id(d) not in seen:
                    seen.add(id(d))
                    work.append(d)
    return [d for d in declarations if id(d) in seen]


_COUNTED_LOOP = re.compile(r"(\s*)for \(int (\w+) = ([^;]+); \2 < ([^;]+); \+\+\2\) \{\s*$")


def _constant(text: str, macros: dict[str, Macro], where: str) -> int | None:
    """The value of ``text`` when it is an integer constant expression (macros expanded), else None."""
    try:
        return _Expression(expand(_tokens(text, where), macros, where), where).value()
    except ShaderError:  # it names a variable (or is no expression of the preprocessor's)
        return None


def _without_empty_loops(lines: list[tuple[int, str]], macros: dict[str, Macro], name: str
                         ) -> list[tuple[int, str]]:
    """``lines`` less each counted loop ``for (int i = A; i < B; ++i) {`` whose bounds are constants
    with A >= B (e.g. over the spotlights of a variant with none): it runs no time, and so changes
    nothing. The comment lines leading into it go with it."""
    out: list[tuple[int, str]] = []
    closing: str | None = None  # the line that ends the loop being left out
    for number, line in lines:
        if closing is not None:
            closing = None if line.rstrip() == closing else closing
            continue
        loop = _COUNTED_LOOP.match(line)
        if loop is not None:
            where = f"{name}:{number}"
            first, end = _constant(loop.group(3), macros, where), _constant(loop.group(4), macros, where)
            if first is not None and end is not None and first >= end:
                closing = loop.group(1) + "}"
                while out and out[-1][1].lstrip().startswith("//"):
                    out.pop()
                continue
        out.append((number, line))
    return out


def strip_shader(text: str, name: str, header: list[str]) -> str:
    """``text`` (with its defines written in) preprocessed for its variant alone, ``header`` (comment
    lines) after its ``#version`` line; blank lines collapsed. ShaderError (file:line) for an
    ``#error`` that fires or a directive outside the pack's subset."""
    resolved = resolve(text, name)
    live = _without_empty_loops(resolved.lines, resolved.macros, name)
    lines = [line for _, line in live]
    defines = {i: resolved.macros[resolved.defines[number]] for i, (number, _) in enumerate(live)
               if number in resolved.defines}
    kept = sorted(i for d in _reached(list(_declarations(lines, defines))) for i in d.lines)
    out: list[str] = []
    for i in kept:
        line = lines[i].rstrip()
        if line or (out and out[-1]):
            out.append(line)
        if len(out) == 1:
            out += header
    while out and not out[-1]:
        out.pop()
    return "\n".join(out) + "\n"
